// Absurd-but-valid scenarios, end to end: every numeric scenario key is set, one at a time, to
// the extremes its declared range allows (the bound itself, or the nearest allowed value for an
// open bound; 1e6 x the default for keys without an upper bound), on a 2-second figure-8 run
// without files. Each must end cleanly: either the loader rejects the combination (InputError,
// e.g. a cross-field IsValid) or the run throws RunError with a message, or it returns the right
// number of epochs and a run.json. A crash, an abort, any other exception, a hang (60 s) or a
// memory blow-up (4 GiB) fails, naming the key; each case runs in a forked child for that.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "bench/pipeline.h"
#include "bench/scenario.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/fields.h"
#include "test/support/test_files.h"

namespace adt::bench {
namespace {

namespace fs = std::filesystem;

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ADT_HAS_ASAN 1
#endif
#endif
#ifndef ADT_HAS_ASAN
#define ADT_HAS_ASAN 0
#endif

constexpr unsigned kCaseSeconds = 60;                  // a 2-second run takes well under 1 s in Release
constexpr rlim_t kCaseBytes = rlim_t{4} << 30;         // 4 GiB of address space per case

struct Case {
  std::string key;
  std::string value;
};

// Collects "key=value" extremes for every double / int leaf of the scenario.
struct ExtremeCollector {
  std::string prefix;
  std::vector<Case>* out;

  static std::vector<double> Extremes(double def, const FieldInfo& info) {
    std::vector<double> v;
    const double inf = std::numeric_limits<double>::infinity();
    if (info.min > -inf) {
      v.push_back(info.min_exclusive ? (info.min == 0.0 ? 1e-9 : std::nextafter(info.min, inf)) : info.min);
    } else {
      v.push_back(-1e6 * std::max(1.0, std::abs(def)));
    }
    if (info.max < inf) {
      v.push_back(info.max_exclusive ? std::nextafter(info.max, -inf) : info.max);
    } else {
      v.push_back(1e6 * std::max(1.0, std::abs(def)));
    }
    return v;
  }

  template <class U>
  void operator()(std::string_view key, U& field, const FieldInfo& info) {
    const std::string path = prefix.empty() ? std::string(key) : prefix + "." + std::string(key);
    if constexpr (HasVisitFields<U>::value) {
      ExtremeCollector nested{path, out};
      field.VisitFields(nested);
    } else if constexpr (std::is_same_v<U, double>) {
      for (double x : Extremes(field, info)) out->push_back({path, FormatDouble(x)});
    } else if constexpr (std::is_same_v<U, int>) {
      for (double x : Extremes(field, info)) {
        const double clamped = std::clamp(std::ceil(x), -2147483647.0, 2147483647.0);
        out->push_back({path, std::to_string(static_cast<long long>(clamped))});
      }
    }
  }
};

// Keys whose extremes are a different question than "does it end cleanly": the run length itself
// (a day-long run is the benchmark's business) and the wall-time progress interval (no effect).
bool Skipped(const std::string& key) { return key == "duration_sec" || key == "output.progress_interval_sec"; }

// Outcome of one case, as the exit code of the child process that ran it.
enum CaseOutcome { kFinished = 0, kRejected = 1, kRunError = 2, kUnexpected = 3 };

// Runs one case in its own process, so that a crash, an abort, a hang (alarm) or a memory blow-up
// (address-space limit, when not under ASan, which reserves terabytes of it) is reported as this
// case's failure instead of taking the whole test down.
int RunCaseInChild(const Case& c, const fs::path& dir) {
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::alarm(kCaseSeconds);
#if !defined(__SANITIZE_ADDRESS__) && !ADT_HAS_ASAN
    const rlimit limit{kCaseBytes, kCaseBytes};
    ::setrlimit(RLIMIT_AS, &limit);
#endif
    int code = kUnexpected;
    try {
      Scenario s;
      try {
        s = LoadScenarioText("name: absurd\nroute: {kind: figure8}\n", "absurd.yaml",
                             {"duration_sec=2", "output.plots=false", "output.write_truth=false",
                              "output.write_gnss=false", "output.write_estimates=false", c.key + "=" + c.value});
      } catch (const InputError& e) {
        // A rejection must name the file.
        std::_Exit(std::string(e.what()).find("absurd.yaml") != std::string::npos ? kRejected : kUnexpected);
      }
      RunConfig config;
      config.out_dir = dir.string();
      try {
        const RunResult r = RunScenario(s, config);
        const std::size_t expected = static_cast<std::size_t>(std::floor(2.0 * s.gnss.rate_hz + 1e-9)) + 1;
        code = (r.epochs == expected && fs::exists(dir / kRunMarkerFile)) ? kFinished : kUnexpected;
      } catch (const RunError& e) {
        code = (std::string(e.what()).size() > 10 && !fs::exists(dir / kRunMarkerFile)) ? kRunError : kUnexpected;
      } catch (const InputError& e) {
        code = std::string(e.what()).size() > 10 ? kRejected : kUnexpected;  // a module's own check
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "unexpected exception: %s\n", e.what());
    }
    std::fflush(nullptr);
    std::_Exit(code);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 100 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);  // killed: crash, abort, alarm
}

TEST(AbsurdScenario, EveryNumericKeyAtItsExtremesEndsCleanly) {
  Scenario defaults;
  std::vector<Case> cases;
  ExtremeCollector collector{"", &cases};
  defaults.VisitFields(collector);
  ASSERT_GT(cases.size(), 100u);  // the walk reached the nested option structs

  const fs::path root = adt::test::FreshTempDir("adt-hardening-absurd");
  const bool verbose = std::getenv("ADT_HARDENING_VERBOSE") != nullptr;
  int counts[4] = {0, 0, 0, 0};
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    if (Skipped(c.key)) continue;
    const int outcome = RunCaseInChild(c, root / std::to_string(i));
    if (verbose) std::fprintf(stderr, "case %s=%s -> %d\n", c.key.c_str(), c.value.c_str(), outcome);
    if (outcome >= 0 && outcome <= kRunError) {
      ++counts[outcome];
    } else {
      ADD_FAILURE() << c.key << "=" << c.value << ": "
                    << (outcome == 100 + SIGALRM ? "no result within " + std::to_string(kCaseSeconds) + " s (hang)"
                        : outcome > 100          ? "killed by signal " + std::to_string(outcome - 100)
                                                 : "unexpected exception or wrong epoch count / run.json");
    }
  }
  std::printf("absurd scenarios: %zu cases, %d finished, %d rejected, %d run errors\n", cases.size(), counts[0],
              counts[1], counts[2]);
  fs::remove_all(root);
}

}  // namespace
}  // namespace adt::bench
