// What `adtbench estimate` writes about a receiver log when no reference is given: the share of
// epochs each method delivers (availability.md, with or without a reference) and the figures that
// need no truth (plots/log_*.png): the estimated control-point trajectory, heading and
// articulation over time, and each receiver output's status over time.
//
//   AvailabilityCounter a(methods);
//   for (...) a.Add(estimates_of_this_epoch);      // in the order of `methods`
//   WriteFileAtomic("availability.md", a.Markdown());
//   RenderLogFigures(run, "out/plots");              // run.methods, run.estimates, run.gnss
#pragma once

#include <string>
#include <vector>

#include "core/run_data.h"
#include "core/types.h"

namespace adt::bench {

class AvailabilityCounter {
 public:
  explicit AvailabilityCounter(std::vector<std::string> methods);
  void Add(const std::vector<StateEstimate>& estimates);
  // | method | epochs | heading % | articulation % | control point % | degraded % |
  std::string Markdown() const;

 private:
  struct Counts {
    std::size_t heading = 0, articulation = 0, control_point = 0, degraded = 0;
  };
  std::vector<std::string> methods_;
  std::vector<Counts> counts_;
  std::size_t epochs_ = 0;
};

// Names of the files RenderLogFigures writes into its directory.
std::vector<std::string> LogFigureFileNames();

// Draws from run.methods, run.estimates[m][k] and run.gnss[k] (same k, ascending t_sec; run.truth
// is not read). Returns the paths written. Throws InputError if the lengths disagree or the
// log is empty.
std::vector<std::string> RenderLogFigures(const RunData& run, const std::string& out_dir);

}  // namespace adt::bench
