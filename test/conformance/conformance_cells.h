// The conformance matrix: routes x terrains x epoch rates x speeds, each cell one full bench run
// (zero-noise GNSS) checked against physical and bookkeeping invariants. The ctest suite runs a
// sample of it (every level of every factor at least once); conformance_matrix runs all of it and
// writes the Markdown table of docs/CONFORMANCE.md.
//
// Usage:
//   for (const Cell& cell : SampledMatrix()) {
//     CellResult r = RunCell(cell, scratch_dir);
//     if (!r.ok()) ... r.failures ...
//   }
#pragma once

#include <string>
#include <vector>

#include "bench/scenario.h"

namespace adt::conformance {

enum class RouteCase { kStatic180, kStraight0, kStraight90, kStraightMinus90, kStraight180, kCircleAtLimit, kFigure8,
                       kWaypointsAcross180 };
enum class TerrainCase { kFlat, kUp15, kDown15, kCrossfall25, kHeightfield };

struct Cell {
  RouteCase route = RouteCase::kFigure8;
  TerrainCase terrain = TerrainCase::kFlat;
  double rate_hz = 20.0;
  double speed_mps = 2.8;
  bool figures = false;  // also render every figure and check it
  std::string Name() const;
};

// What a cell must do: kHold = run to the end with every invariant; kHoldOrStop = the same, or a
// RunError naming the time (physics may forbid the command: grades beyond 15 %, the heightfield's
// 21 %, lateral acceleration beyond 0.3 g).
enum class Expectation { kHold, kHoldOrStop };
Expectation ExpectationOf(const Cell& cell);

std::vector<Cell> FullMatrix();
// A deterministic sample: every (route, terrain) pair once, rates and speeds cycled through so
// every level appears, figures rendered in every fifth cell.
std::vector<Cell> SampledMatrix();

bench::Scenario ScenarioOf(const Cell& cell);

struct CellResult {
  bool stopped = false;               // the run ended with a RunError
  std::string run_error;              // its message
  std::vector<std::string> failures;  // violated invariants, one sentence each
  // Measured, for the report (NaN when not applicable).
  double max_speed_error_pct = 0.0;   // after settling, against the command
  double max_joint_gap_m = 0.0;
  double max_abs_articulation_deg = 0.0;
  double max_estimate_error_m = 0.0;  // zero-noise control point, all methods
  double max_metric_mismatch = 0.0;   // |metrics.csv - recomputation|, relative
  double wall_sec = 0.0;
  bool ok() const { return failures.empty(); }
};

// Runs the cell's scenario into `out_dir` (created) and checks it.
CellResult RunCell(const Cell& cell, const std::string& out_dir);

}  // namespace adt::conformance
