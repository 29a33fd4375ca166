// One run of the bench: truck simulation -> GNSS emulation -> every estimation method ->
// metrics, report and figures, streamed epoch by epoch.
//
//   Scenario s = LoadScenarioFile("scenarios/figure8.yaml");
//   RunConfig config;
//   config.out_dir = "results/figure8";
//   RunResult r = RunScenario(s, config);     // throws RunError (physics blow-up, I/O)
//   std::cout << r.summary_text;
//
// Files (all written atomically; `run.json` last, so a directory without it is not a finished
// run): resolved_scenario.yaml, truth.csv, gnss.csv, gnss_errors.csv, estimates.csv,
// metrics.json, faults.json, metrics.csv, summary.md, plots/*.png, run.json. The run holds the
// directory's lock (bench/run_dir.h) from before its first write; run.json lists every file
// with its size and checksum, and a rerun removes only files the bench writes.
#pragma once

#include <atomic>
#include <functional>
#include <string>

#include "bench/eval/fault_metrics.h"
#include "bench/eval/metrics.h"
#include "bench/scenario.h"
#include "core/run_data.h"

namespace adt::bench {

struct RunConfig {
  std::string out_dir;                        // the run's own directory (created if missing)
  bool progress = false;                      // terminal progress on stderr
  bool allow_plots = true;                    // false disables plots whatever the scenario says
  bool html_report = false;                   // write report.html (interactive runs; not sweep runs)
  const std::atomic<bool>* cancel = nullptr;  // polled every epoch (Ctrl-C); cancelling throws RunError
  int jobs = 1;  // parallel rnx2rtkp processes (observation-level moving base); outputs do not depend on it
  // Called at every epoch after estimation (studies that need per-epoch values); estimates are in
  // the order of scenario.estimator.methods.
  std::function<void(const TruthSample&, const GnssEpoch&, const GnssErrorTruth&, const std::vector<StateEstimate>&)>
      on_epoch;
  bool force = false;               // write into a non-empty directory the bench did not write
  bool wait_for_lock = false;       // another writer holds the directory: wait instead of failing
  bool caller_holds_lock = false;   // the caller (a sweep) already holds the directory's RunDirLock
  std::string sweep_manifest_hash;  // recorded in run.json for merge (sweep runs only)
  // Also measure each stage's CPU time (RunTiming::*_cpu_sec): two thread-CPU clock reads per
  // stage and epoch, which cost a system call each; off for ordinary runs.
  bool stage_cpu_time = false;
};

// Time breakdown of a run (seconds): wall time, and the CPU time of the running thread.
struct RunTiming {
  double total_sec = 0.0;
  double simulate_sec = 0.0;
  double gnss_sec = 0.0;
  double estimate_sec = 0.0;
  double write_sec = 0.0;
  double plot_sec = 0.0;
  double realtime_factor = 0.0;  // simulated seconds per wall second, whole run
  // Observation-level moving base (inside gnss_sec): emulation, RINEX writing, rnx2rtkp, parsing.
  double obs_emulate_sec = 0.0;
  double obs_rinex_sec = 0.0;
  double obs_rtklib_sec = 0.0;
  double obs_parse_sec = 0.0;
  // CPU time of this thread: the whole run always, the stages only with RunConfig::stage_cpu_time.
  double total_cpu_sec = 0.0;
  double simulate_cpu_sec = 0.0;
  double gnss_cpu_sec = 0.0;
  double estimate_cpu_sec = 0.0;
  double write_cpu_sec = 0.0;
  double plot_cpu_sec = 0.0;
};

struct RunResult {
  eval::Metrics metrics;
  eval::FaultMetrics faults;  // per injected fault: detection, delay, exclusion, errors
  std::string summary_text;  // the paper-style tables, for stdout
  std::size_t epochs = 0;
  RunTiming timing;
  std::string scenario_hash;  // hash of the resolved scenario (hex), also in run.json
  std::string observation_report;  // observation-level moving base summary (empty when emulated)
  std::string smoother_report;     // one line per smoother method (empty without smoothers)
};

// Names of the files a run writes, relative to its directory (the plots directory excluded).
const std::vector<std::string>& RunOutputFiles();
inline constexpr const char* kRunMarkerFile = "run.json";
// Every flat metric of a run (FlattenMetrics) as key,value rows: what sweeps and scripts read.
inline constexpr const char* kFlatMetricsFile = "metrics.csv";

// Runs the scenario. Throws RunError (blow-up, cancelled, unwritable directory — checked before any
// work) and InputError (options the modules reject).
RunResult RunScenario(const Scenario& scenario, const RunConfig& config);

// The estimation methods of a scenario run on logged GNSS epochs: `adtbench estimate`. `log_name`
// names the log in messages. Writes estimates.csv and availability.md (per method: share of
// epochs with a valid heading, articulation and control point) into out_dir; returns the number
// of epochs estimated.
// With `reference` (bench/import.h LoadReference: a truth.csv or reference-station RTK, on the
// log's t_sec axis) it evaluates like a run: the log epochs that have a reference row within 1 ms
// are estimated and written with metrics.json, metrics.csv, summary.md (printed to
// `summary_text`), resolved_scenario.yaml, truth.csv (the reference), gnss.csv, gnss_errors.csv
// (zeros: nothing injected is known) and plots/, so `adtbench plot` works on it. Without one,
// `summary_text` gets the availability table and plots/ the figures that need no truth
// (bench/log_outputs.h).
std::size_t EstimateFromLog(std::vector<GnssEpoch> log, const std::string& log_name, const Scenario& scenario,
                            const std::string& out_dir, const std::vector<TruthSample>* reference = nullptr,
                            std::string* summary_text = nullptr);

// Hex FNV-1a hash of a text (resolved scenarios, for resumable sweeps).
std::string HashText(const std::string& text);

// Creates `dir` (and parents) and checks that a file can be written in it (RunError). A
// non-empty directory the bench did not write is refused with InputError unless `force`.
void PrepareOutputDirectory(const std::string& dir, bool force = false);

// Bytes a run of this scenario is expected to write (CSV outputs, from the epoch count), and a
// RunError before any work if the file system of `dir` has less free space than that.
std::uint64_t EstimatedOutputBytes(const Scenario& scenario);
void CheckFreeSpace(const std::string& dir, std::uint64_t needed_bytes, const std::string& what = "the run");

}  // namespace adt::bench
