// A std::chrono clock on the calling thread's CPU time (CLOCK_THREAD_CPUTIME_ID), for the solve
// benchmarks: on a machine shared with other jobs, wall time counts the time the thread waited
// for a core; CPU time does not (it still includes cache effects of the neighbours).
//
// Usage:
//   const auto start = adt::est::ThreadCpuClock::now();
//   ...;
//   double us = std::chrono::duration<double, std::micro>(adt::est::ThreadCpuClock::now() - start).count();
#pragma once

#include <time.h>

#include <chrono>

namespace adt::est {

struct ThreadCpuClock {
  using duration = std::chrono::nanoseconds;
  using rep = duration::rep;
  using period = duration::period;
  using time_point = std::chrono::time_point<ThreadCpuClock>;
  static constexpr bool is_steady = true;
  static time_point now() noexcept {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return time_point(duration(static_cast<rep>(ts.tv_sec) * 1000000000 + ts.tv_nsec));
  }
};

}  // namespace adt::est
