// The run files evaluation reads and writes: `truth.csv` (one row per GNSS epoch, what the truck
// really did) and `estimates.csv` (one row per method per epoch, what each estimator concluded).
// Writers stream (one sample at a time, constant memory) through core/csv.h's AtomicFile, so a
// run interrupted before Commit() leaves no file that looks complete. Readers are strict: every
// column must be present and every cell must parse, otherwise an InputError names the file, the
// line and the column. Numbers are written with the shortest round-trip text, so writing and
// re-reading reproduces TruthSample / StateEstimate bit for bit.
//
// Layout decisions:
//  - truth.csv stores each frame pose as position (E, N, U m) plus the rotation matrix row-major
//    (f_r00 .. f_r22): a matrix survives text exactly, a quaternion or Euler angles would not.
//    Yaw/pitch/roll columns (f_yaw_rad ..., ZYX convention) are written for people and plotting
//    tools; readers ignore them.
//  - estimates.csv is ONE file for all methods with a text column `method`; rows are written in
//    epoch order, methods interleaved in the order the caller writes them. Validity flags are
//    0/1, statuses and verdicts are words ("converged", "down-weighted"). The wall-clock
//    solve time is deliberately not written (files must be byte-identical across runs); it reads
//    back as 0. The covariance of the control point is written as all nine entries so a matrix
//    that is not bit-symmetric also round-trips.
//  - heading_rad / articulation_rad are the truck's (core/truck_state.h); the columns
//    antenna_azimuth_12_rad (theta12) and antenna_azimuth_diff_rad (theta12 - theta34) keep the
//    paper's raw antenna angles in both files, equal to them only for pairs along the x axes.
//
// Usage:
//   eval::TruthCsvWriter truth_out(dir + "/truth.csv");
//   eval::EstimatesCsvWriter est_out(dir + "/estimates.csv");
//   for (...) { truth_out.Write(truth); est_out.Write("proposed", estimate); }
//   truth_out.Commit(); est_out.Commit();
//   std::vector<TruthSample> truth = eval::ReadTruthCsv(dir + "/truth.csv");
//   eval::MethodEstimates est = eval::ReadEstimatesCsv(dir + "/estimates.csv");
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/csv.h"
#include "core/run_data.h"
#include "core/types.h"

namespace adt::eval {

inline constexpr std::string_view kTruthFileName = "truth.csv";
inline constexpr std::string_view kEstimatesFileName = "estimates.csv";

// Column names of truth.csv, in file order.
std::vector<std::string> TruthColumns();
// Column names of estimates.csv, in file order.
std::vector<std::string> EstimatesColumns();

class TruthCsvWriter {
 public:
  // Opens `path`.tmp; throws RunError if it cannot be created.
  explicit TruthCsvWriter(std::string path);
  void Write(const TruthSample& sample);
  // Renames into place; without it the destructor removes the temporary file.
  void Commit() { csv_.Commit(); }

 private:
  CsvWriter csv_;
};

class EstimatesCsvWriter {
 public:
  explicit EstimatesCsvWriter(std::string path);
  // `method` must be a non-empty name without commas, quotes or line breaks (ADT_CHECK).
  void Write(std::string_view method, const StateEstimate& estimate);
  void Commit() { csv_.Commit(); }

 private:
  CsvWriter csv_;
  std::vector<std::string> methods_;  // in order of first Write: the CSV row stream of each
};

// All estimates of one file, grouped by method in order of first appearance.
struct MethodEstimates {
  std::vector<std::string> methods;
  std::vector<std::vector<StateEstimate>> estimates;  // [method][epoch], epoch order of the file
};

// Strict readers; throw InputError "<file>:<line>: column '<name>': <what>" on any bad cell and
// "<file>: missing column '<name>'" when a column is absent.
std::vector<TruthSample> ReadTruthCsv(const std::string& path);
std::vector<TruthSample> ParseTruthCsv(std::string_view text, const std::string& source_name);
MethodEstimates ReadEstimatesCsv(const std::string& path);
MethodEstimates ParseEstimatesCsv(std::string_view text, const std::string& source_name);

// Fills run->truth, run->methods and run->estimates from `dir`/truth.csv and `dir`/estimates.csv
// and checks that every method has one estimate per truth epoch at the same t_sec. GNSS fields
// (gnss.csv, gnss_errors.csv) belong to adt::io and are left untouched.
void ReadRunFiles(const std::string& dir, RunData* run);

}  // namespace adt::eval
