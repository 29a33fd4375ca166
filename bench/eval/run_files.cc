#include "bench/eval/run_files.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "core/error.h"

namespace adt::eval {

namespace {

constexpr std::array<std::string_view, 3> kAxis = {"e", "n", "u"};

// Column names are made only for visitors that read them (header, reader): a writer visits every
// field of every row, and building ~100 strings per row cost more than formatting its numbers.
template <class F, class... Parts>
std::string Name(const Parts&... parts) {
  if constexpr (F::kNeedsNames) {
    std::string name;
    (name.append(std::string_view(parts)), ...);
    return name;
  } else {
    return {};
  }
}

std::string_view Digit(int d) { return std::string_view("0123456789").substr(static_cast<std::size_t>(d), 1); }
std::string_view Axis(int k) { return kAxis[static_cast<std::size_t>(k)]; }

// "a1" .. "a4" and "mb12" .. "mb34" as name parts.
struct AntennaName {
  char text[2];
  explicit AntennaName(int i) : text{'a', Digit(i + 1)[0]} {}
  operator std::string_view() const { return {text, 2}; }
};
struct PairName {
  char text[4];
  explicit PairName(int m) : text{'m', 'b', Digit(kPairs[m].base + 1)[0], Digit(kPairs[m].rover + 1)[0]} {}
  operator std::string_view() const { return {text, 4}; }
};

template <class F, class Prefix>
void VisitVector(const Prefix& prefix, std::string_view unit, Eigen::Vector3d& v, F& f) {
  for (int k = 0; k < 3; ++k) f(Name<F>(prefix, "_", Axis(k), "_", unit), v[k]);
}

template <class F>
void VisitPose(std::string_view prefix, Eigen::Isometry3d& X, F& f) {
  for (int k = 0; k < 3; ++k) f(Name<F>(prefix, "_", Axis(k), "_m"), X.translation()[k]);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) f(Name<F>(prefix, "_r", Digit(r), Digit(c)), X.matrix()(r, c));
  }
}

// The stored columns of truth.csv, in file order (the people-only yaw/pitch/roll columns follow).
template <class F>
void VisitTruth(TruthSample& s, F& f) {
  f(Name<F>("t_sec"), s.t_sec);
  VisitPose("f", s.X_WF, f);
  VisitPose("r", s.X_WR, f);
  f(Name<F>("articulation_rad"), s.articulation_rad);
  f(Name<F>("heading_rad"), s.heading_rad);
  f(Name<F>("heading_rear_rad"), s.heading_rear_rad);
  for (int i = 0; i < kNumAntennas; ++i) VisitVector(AntennaName(i), "m", s.p_WA_W[i], f);
  VisitVector(std::string_view("c"), "m", s.p_WC_W, f);
  VisitVector(std::string_view("v_wf"), "mps", s.v_WF_W, f);
  f(Name<F>("speed_mps"), s.speed_mps);
  f(Name<F>("antenna_azimuth_12_rad"), s.antenna_azimuth_12_rad);
  f(Name<F>("antenna_azimuth_diff_rad"), s.antenna_azimuth_diff_rad);
}

constexpr std::array<std::string_view, 6> kYprColumns = {"f_yaw_rad", "f_pitch_rad", "f_roll_rad",
                                                          "r_yaw_rad", "r_pitch_rad", "r_roll_rad"};

// Z-Y-X (yaw, pitch, roll) of a rotation matrix, for people reading the file.
Eigen::Vector3d YawPitchRoll(const Eigen::Matrix3d& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  return {std::atan2(R(1, 0), R(0, 0)), pitch, std::atan2(R(2, 1), R(2, 2))};
}

// The columns of estimates.csv after `method`, in file order.
template <class F>
void VisitEstimate(StateEstimate& e, F& f) {
  f(Name<F>("t_sec"), e.t_sec);
  for (int i = 0; i < kNumAntennas; ++i) {
    f(Name<F>(AntennaName(i), "_valid"), e.antenna_valid[i]);
    VisitVector(AntennaName(i), "m", e.p_WA_W[i], f);
  }
  f(Name<F>("heading_valid"), e.heading_valid);
  f(Name<F>("heading_rad"), e.heading_rad);
  f(Name<F>("heading_var_rad2"), e.heading_var_rad2);
  f(Name<F>("articulation_valid"), e.articulation_valid);
  f(Name<F>("articulation_rad"), e.articulation_rad);
  f(Name<F>("articulation_var_rad2"), e.articulation_var_rad2);
  f(Name<F>("control_point_valid"), e.control_point_valid);
  VisitVector(std::string_view("c"), "m", e.p_WC_W, f);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) f(Name<F>("cov_c_", Axis(r), Axis(c), "_m2"), e.cov_WC_W(r, c));
  }
  f(Name<F>("iterations"), e.report.iterations);
  f(Name<F>("initial_cost"), e.report.initial_cost);
  f(Name<F>("final_cost"), e.report.final_cost);
  f(Name<F>("termination"), e.report.termination);
  for (int i = 0; i < kNumAntennas; ++i) f(Name<F>("clas", Digit(i + 1), "_verdict"), e.clas_verdict[i]);
  for (int m = 0; m < kNumPairs; ++m) f(Name<F>(PairName(m), "_verdict"), e.moving_base_verdict[m]);
  f(Name<F>("len12_verdict"), e.length_verdict[0]);
  f(Name<F>("len34_verdict"), e.length_verdict[1]);
  for (int i = 0; i < kNumAntennas; ++i) f(Name<F>("rtk", Digit(i + 1), "_verdict"), e.rtk_verdict[i]);
  f(Name<F>("antenna_azimuth_12_rad"), e.antenna_azimuth_12_rad);
  f(Name<F>("antenna_azimuth_diff_rad"), e.antenna_azimuth_diff_rad);
  // Why a factor was excluded, down-weighted or altered (words of ToString(FactorReason)).
  for (int i = 0; i < kNumAntennas; ++i) f(Name<F>("clas", Digit(i + 1), "_reason"), e.clas_reason[i]);
  for (int m = 0; m < kNumPairs; ++m) f(Name<F>(PairName(m), "_reason"), e.moving_base_reason[m]);
  f(Name<F>("len12_reason"), e.length_reason[0]);
  f(Name<F>("len34_reason"), e.length_reason[1]);
  for (int i = 0; i < kNumAntennas; ++i) f(Name<F>("rtk", Digit(i + 1), "_reason"), e.rtk_reason[i]);
  f(Name<F>("degraded"), e.degraded);
  f(Name<F>("hinge_verdict"), e.hinge_verdict);
  f(Name<F>("hinge_reason"), e.hinge_reason);
}

struct NameCollector {
  static constexpr bool kNeedsNames = true;
  std::vector<std::string>* names;
  template <class T>
  void operator()(const std::string& name, T&) {
    names->push_back(name);
  }
};

// Appends the visited fields as cells of one CSV row (CsvRow: the bytes CsvWriter::TextRow
// writes for the cells one by one).
struct LineFormatter {
  static constexpr bool kNeedsNames = false;
  CsvRow* row;
  void operator()(const std::string&, double& x) { row->Number(x); }
  void operator()(const std::string&, bool& b) { row->Integer(b ? 1 : 0); }
  void operator()(const std::string&, int& n) { row->Integer(n); }
  void operator()(const std::string&, FactorVerdict& v) { row->Text(ToString(v)); }
  void operator()(const std::string&, SolveTermination& t) { row->Text(ToString(t)); }
  void operator()(const std::string&, FactorReason& r) { row->Text(ToString(r)); }
};

// Parses one row of a CsvTable into the visited fields, with errors naming file, line, column.
struct CellParser {
  static constexpr bool kNeedsNames = true;
  const CsvTable* table;
  std::size_t row;

  [[noreturn]] void Fail(std::size_t column, const std::string& expected) const {
    throw InputError(table->source() + ":" + std::to_string(table->LineOf(row)) + ": column '" +
                     table->header()[column] + "': '" + table->Text(row, column) + "' is not " + expected);
  }
  void operator()(const std::string& name, double& x) { x = table->Number(row, table->Column(name)); }
  void operator()(const std::string& name, bool& b) {
    const std::size_t c = table->Column(name);
    const std::string& cell = table->Text(row, c);
    if (cell == "1") {
      b = true;
    } else if (cell == "0") {
      b = false;
    } else {
      Fail(c, "0 or 1");
    }
  }
  void operator()(const std::string& name, int& n) {
    const std::size_t c = table->Column(name);
    const std::string& cell = table->Text(row, c);
    auto result = std::from_chars(cell.data(), cell.data() + cell.size(), n);
    if (cell.empty() || result.ec != std::errc() || result.ptr != cell.data() + cell.size()) Fail(c, "an integer");
  }
  void operator()(const std::string& name, FactorVerdict& v) {
    const std::size_t c = table->Column(name);
    for (FactorVerdict candidate : {FactorVerdict::kAbsent, FactorVerdict::kUsed, FactorVerdict::kDownWeighted,
                                    FactorVerdict::kRejected}) {
      if (table->Text(row, c) == ToString(candidate)) {
        v = candidate;
        return;
      }
    }
    Fail(c, "a verdict (absent, used, down-weighted, rejected)");
  }
  void operator()(const std::string& name, FactorReason& r) {
    const std::size_t c = table->Column(name);
    if (!ParseFactorReason(table->Text(row, c), &r)) Fail(c, "a factor reason (none, bad_data, sigma_floor, ...)");
  }
  void operator()(const std::string& name, SolveTermination& t) {
    const std::size_t c = table->Column(name);
    for (SolveTermination candidate : {SolveTermination::kConverged, SolveTermination::kMaxIterations,
                                       SolveTermination::kFailed, SolveTermination::kNotRun}) {
      if (table->Text(row, c) == ToString(candidate)) {
        t = candidate;
        return;
      }
    }
    Fail(c, "a termination (converged, max_iterations, failed, not_run)");
  }
};

// Checks the header up front: a file missing a column fails before any row is parsed, and so
// does one with a column this version does not write (another version's file, or a typo), which
// would otherwise be ignored without a word.
void RequireColumns(const CsvTable& table, const std::vector<std::string>& required,
                    const std::vector<std::string>& known) {
  for (const auto& name : required) table.Column(name);
  table.RejectUnknownColumns(known);
}

}  // namespace

std::vector<std::string> TruthColumns() {
  std::vector<std::string> names;
  NameCollector collect{&names};
  TruthSample dummy;
  VisitTruth(dummy, collect);
  for (auto c : kYprColumns) names.emplace_back(c);
  return names;
}

std::vector<std::string> EstimatesColumns() {
  std::vector<std::string> names = {"method"};
  NameCollector collect{&names};
  StateEstimate dummy;
  VisitEstimate(dummy, collect);
  return names;
}

TruthCsvWriter::TruthCsvWriter(std::string path) : csv_(std::move(path), TruthColumns()) {}

void TruthCsvWriter::Write(const TruthSample& sample) {
  TruthSample copy = sample;
  CsvRow row = csv_.NewRow();  // truth moves every epoch: nothing to remember
  LineFormatter format{&row};
  VisitTruth(copy, format);
  for (const Eigen::Isometry3d* X : {&sample.X_WF, &sample.X_WR}) {
    const Eigen::Vector3d ypr = YawPitchRoll(X->linear());
    for (int k = 0; k < 3; ++k) row.Number(ypr[k]);
  }
  csv_.EndRow(row);
}

EstimatesCsvWriter::EstimatesCsvWriter(std::string path) : csv_(std::move(path), EstimatesColumns()) {}

void EstimatesCsvWriter::Write(std::string_view method, const StateEstimate& estimate) {
  ADT_CHECK(!method.empty() && method.find_first_of(",\"\r\n #") == std::string_view::npos);
  // One column memory per method (rows interleave methods): variances and verdicts repeat.
  std::size_t stream = 0;
  while (stream < methods_.size() && methods_[stream] != method) ++stream;
  if (stream == methods_.size()) methods_.emplace_back(method);
  StateEstimate copy = estimate;
  CsvRow row = csv_.NewRow(stream);
  row.Text(method);
  LineFormatter format{&row};
  VisitEstimate(copy, format);
  csv_.EndRow(row);
}

namespace {

std::vector<TruthSample> TruthFromTable(const CsvTable& table) {
  std::vector<std::string> stored;
  NameCollector collect{&stored};
  TruthSample dummy;
  VisitTruth(dummy, collect);
  RequireColumns(table, stored, TruthColumns());
  std::vector<TruthSample> samples(table.rows());
  for (std::size_t row = 0; row < table.rows(); ++row) {
    CellParser parse{&table, row};
    VisitTruth(samples[row], parse);
  }
  return samples;
}

MethodEstimates EstimatesFromTable(const CsvTable& table) {
  const std::vector<std::string> columns = EstimatesColumns();
  RequireColumns(table, columns, columns);
  const std::size_t method_column = table.Column("method");
  MethodEstimates out;
  for (std::size_t row = 0; row < table.rows(); ++row) {
    const std::string& method = table.Text(row, method_column);
    if (method.empty()) {
      throw InputError(table.source() + ":" + std::to_string(table.LineOf(row)) +
                       ": column 'method': empty method name");
    }
    std::size_t k = 0;
    while (k < out.methods.size() && out.methods[k] != method) ++k;
    if (k == out.methods.size()) {
      out.methods.push_back(method);
      out.estimates.emplace_back();
    }
    StateEstimate e;
    CellParser parse{&table, row};
    VisitEstimate(e, parse);
    out.estimates[k].push_back(e);
  }
  return out;
}

}  // namespace

std::vector<TruthSample> ParseTruthCsv(std::string_view text, const std::string& source_name) {
  return TruthFromTable(CsvTable::Parse(text, source_name));
}

std::vector<TruthSample> ReadTruthCsv(const std::string& path) { return TruthFromTable(CsvTable::Read(path)); }

MethodEstimates ParseEstimatesCsv(std::string_view text, const std::string& source_name) {
  return EstimatesFromTable(CsvTable::Parse(text, source_name));
}

MethodEstimates ReadEstimatesCsv(const std::string& path) { return EstimatesFromTable(CsvTable::Read(path)); }

void ReadRunFiles(const std::string& dir, RunData* run) {
  const std::string truth_path = dir + "/" + std::string(kTruthFileName);
  const std::string estimates_path = dir + "/" + std::string(kEstimatesFileName);
  std::vector<TruthSample> truth = ReadTruthCsv(truth_path);
  MethodEstimates est = ReadEstimatesCsv(estimates_path);
  for (std::size_t k = 0; k < est.methods.size(); ++k) {
    const auto& rows = est.estimates[k];
    if (rows.size() != truth.size()) {
      throw InputError(estimates_path + ": method '" + est.methods[k] + "' has " + std::to_string(rows.size()) +
                       " epochs, " + truth_path + " has " + std::to_string(truth.size()));
    }
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (rows[i].t_sec != truth[i].t_sec) {
        throw InputError(estimates_path + ": method '" + est.methods[k] + "' epoch " + std::to_string(i) +
                         " has t_sec " + FormatDouble(rows[i].t_sec) + ", truth has " +
                         FormatDouble(truth[i].t_sec));
      }
    }
  }
  run->truth = std::move(truth);
  run->methods = std::move(est.methods);
  run->estimates = std::move(est.estimates);
}

}  // namespace adt::eval
