// Progress on a terminal for long work: "figure8  42%  t=252/600 s  31x real time  ETA 11 s".
// Quiet when stderr is not a terminal, and for work that finishes within the first couple of
// seconds (nothing is printed before `delay_sec` has passed).
#pragma once

#include <chrono>
#include <string>

namespace adt::bench {

class Progress {
 public:
  // `enabled` false => never prints. `label` prefixes every line.
  Progress(std::string label, bool enabled, double interval_sec = 0.5, double delay_sec = 2.0);
  ~Progress();
  // Reports `done` of `total` units; `detail` is appended (e.g. "t=252/600 s").
  void Update(double done, double total, const std::string& detail = "");
  // Clears the line (if anything was printed).
  void Finish();
  // True if stderr is a terminal (and TERM is not "dumb").
  static bool StderrIsTerminal();

 private:
  std::string label_;
  bool enabled_;
  double interval_sec_;
  double delay_sec_;
  bool printed_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace adt::bench
