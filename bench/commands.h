// The subcommands of `adtbench`, callable from tests: each returns the process exit code
// (0 ok, 1 failure, 2 bad input) and throws InputError / RunError for main to report.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

namespace adt::bench {

struct RunArgs {
  std::string scenario;
  std::string out_dir;                 // empty: <output.dir>/<name>
  std::uint64_t seed = 0;              // overrides the scenario's when seed_given
  bool seed_given = false;
  std::vector<std::string> overrides;  // key.path=value
  bool no_plots = false;
  bool no_report = false;
  bool quiet = false;
  int jobs = 1;  // parallel rnx2rtkp processes (observation-level moving base)
  bool force = false;          // write into a non-empty directory the bench did not write
  bool wait_for_lock = false;  // wait for another writer of the directory instead of failing
};
int CommandRun(const RunArgs& args, const std::atomic<bool>* cancel);

int CommandValidate(const std::string& path, const std::vector<std::string>& overrides, bool print_resolved);
int CommandSchema();

struct EstimateArgs {
  std::string gnss_csv;
  std::string truck_yaml;  // a scenario file; its truck.antennas and estimator blocks are used
  std::string out_dir = "results/estimate";
  bool force = false;  // a layout mismatch is a warning instead of an error
  // Evaluate like a run against: "rtk" (the log's own rtk1..rtk4), a gnss.csv (its rtk groups) or a
  // truth.csv, on the log's t_sec axis (bench/import.h LoadReference).
  std::string reference;
};
int CommandEstimate(const EstimateArgs& args);

int CommandPlot(const std::string& results_dir);

// Writes <dir>/report.html from what a run, sweep merge, study or regression directory holds.
int CommandReport(const std::string& dir);

// `adtbench calibrate-obs`: solution-level vs observation-level moving base on one trajectory.
struct CalibrateObsArgs {
  std::string scenario;
  std::string out_dir;  // empty: <output.dir>/<name>_calibration
  std::vector<std::string> overrides;
  int jobs = 1;
};
int CommandCalibrateObs(const CalibrateObsArgs& args);
// A seed given on the command line: a decimal integer in [0, 2^64-1], nothing else (InputError).
std::uint64_t ParseSeedArgument(const std::string& text);
// Flushes stdout and throws RunError if anything written to it was lost (disk full, closed pipe).
void CheckStdoutWritten();

}  // namespace adt::bench
