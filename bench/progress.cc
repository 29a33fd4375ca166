#include "bench/progress.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace adt::bench {

Progress::Progress(std::string label, bool enabled, double interval_sec, double delay_sec)
    : label_(std::move(label)),
      enabled_(enabled),
      interval_sec_(interval_sec),
      delay_sec_(delay_sec),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

Progress::~Progress() { Finish(); }

bool Progress::StderrIsTerminal() {
  const char* term = std::getenv("TERM");
  return isatty(STDERR_FILENO) != 0 && !(term != nullptr && std::strcmp(term, "dumb") == 0);
}

void Progress::Update(double done, double total, const std::string& detail) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (elapsed < delay_sec_ || std::chrono::duration<double>(now - last_).count() < interval_sec_) return;
  last_ = now;
  const double fraction = total > 0 ? done / total : 0.0;
  const double eta = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
  std::fprintf(stderr, "\r\033[K%s %3.0f%%  %s  ETA %.0f s", label_.c_str(), 100.0 * fraction, detail.c_str(), eta);
  std::fflush(stderr);
  printed_ = true;
}

void Progress::Finish() {
  if (printed_) {
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
    printed_ = false;
  }
}

}  // namespace adt::bench
