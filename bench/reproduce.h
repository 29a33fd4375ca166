// `adtbench reproduce paper`: the paper's Tables 1 and 2 over many seeds. Runs the kinematic test
// (figure8.yaml, Table 2, RMS) and the static test (static.yaml, Table 1, std) as two sweeps of N
// seeds each (bench/sweep: one process per run, resumable, shardable), then writes one report:
// every cell as the mean over seeds with its 95 % Student interval and the 2.5-97.5 % spread of
// the seeds, beside the paper's value (bench/eval/report.h) and the ratio, for both evaluation
// procedures (against truth, and against rtk_reference as the paper did), with each cell marked
// as a calibration target or a prediction (scenarios/README.md, "Calibration").
//
// Output directory:
//   kinematic/, static/         the two sweeps (runs/run-NNNNNN/, summary.csv, ...)
//   kinematic.sweep.yaml, ...   the generated sweep files
//   paper_tables.md / .json     the report
//   paper_distributions.png     per-seed ratios ours / paper of every cell
//
// Usage:
//   adt::bench::ReproduceArgs args;  args.seeds = 50;  args.jobs = 2;
//   int rc = adt::bench::CommandReproduce(args, &cancel_flag);
#pragma once

#include <atomic>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "bench/eval/report.h"
#include "core/stats.h"

namespace adt::bench {

struct ReproduceArgs {
  std::string what = "paper";                     // the only reproduction so far
  int seeds = 50;                                 // runs per test (a 600 s run with a 120 s
                                                  // correlation time holds few independent samples)
  std::string out_dir = "results/reproduce_paper";
  std::string scenario_dir = "scenarios";         // figure8.yaml and static.yaml
  std::vector<std::string> overrides;             // key=value for every run (e.g. duration_sec=5)
  int jobs = 1;
  std::string shard;                              // k/N or auto (bench/sweep.h); empty: all
  std::uint64_t base_seed = 1;                    // sweep seed; run i's seed = hash(base, i)
  bool quiet = false;
};

// Whether the paper's value of a cell was used to set emulator parameters.
enum class CellRole { kCalibrated, kPrediction, kNoPaperValue };
std::string_view ToString(CellRole role);
// CLAS parameters are tuned on Only CLAS, RTK's on the RTK-GNSS positions; the RTK-GNSS angles
// come from the moving base (tuned to RTKLIB, not the paper) and Proposed is never tuned.
CellRole RoleOf(eval::PaperTable table, std::string_view method, eval::PaperRow row);

// One cell over the seeds (deg or cm).
struct CellSummary {
  MeanInterval mean;          // mean and 95 % Student interval of the mean
  double spread_lo = 0.0;     // 2.5 % and 97.5 % points of the per-seed values (type 7)
  double spread_hi = 0.0;
  std::optional<double> paper;
  double ratio = 0.0;         // mean / paper and its interval (NaN without a paper value)
  double ratio_lo = 0.0;
  double ratio_hi = 0.0;
};
// Non-finite values are dropped before summarising.
CellSummary SummariseCell(std::span<const double> per_seed, std::optional<double> paper);

int CommandReproduce(const ReproduceArgs& args, const std::atomic<bool>* cancel);

}  // namespace adt::bench
