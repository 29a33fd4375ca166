#include "bench/eval/run_files.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "core/error.h"

namespace adt::eval {

namespace {

constexpr std::array<std::string_view, 3> kAxis = {"e", "n", "u"};

// Built by appending: GCC 12 warns falsely (-Wrestrict) on "literal" + std::to_string(...).
std::string AntennaName(int i) {
  std::string name = "a";
  name += std::to_string(i + 1);
  return name;
}
std::string PairName(int m) {
  std::string name = "mb";
  name += std::to_string(kPairs[m].base + 1);
  name += std::to_string(kPairs[m].rover + 1);
  return name;
}

template <class F>
void VisitVector(const std::string& prefix, const std::string& unit, Eigen::Vector3d& v, F& f) {
  for (int k = 0; k < 3; ++k) f(prefix + "_" + std::string(kAxis[k]) + "_" + unit, v[k]);
}

template <class F>
void VisitPose(const std::string& prefix, Eigen::Isometry3d& X, F& f) {
  for (int k = 0; k < 3; ++k) f(prefix + "_" + std::string(kAxis[k]) + "_m", X.translation()[k]);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) f(prefix + "_r" + std::to_string(r) + std::to_string(c), X.matrix()(r, c));
  }
}

// The stored columns of truth.csv, in file order (the people-only yaw/pitch/roll columns follow).
template <class F>
void VisitTruth(TruthSample& s, F& f) {
  f(std::string("t_sec"), s.t_sec);
  VisitPose("f", s.X_WF, f);
  VisitPose("r", s.X_WR, f);
  f(std::string("articulation_rad"), s.articulation_rad);
  f(std::string("heading_rad"), s.heading_rad);
  f(std::string("heading_rear_rad"), s.heading_rear_rad);
  for (int i = 0; i < kNumAntennas; ++i) VisitVector(AntennaName(i), "m", s.p_WA_W[i], f);
  VisitVector("c", "m", s.p_WC_W, f);
  VisitVector("v_wf", "mps", s.v_WF_W, f);
  f(std::string("speed_mps"), s.speed_mps);
  f(std::string("antenna_azimuth_12_rad"), s.antenna_azimuth_12_rad);
  f(std::string("antenna_azimuth_diff_rad"), s.antenna_azimuth_diff_rad);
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
  f(std::string("t_sec"), e.t_sec);
  for (int i = 0; i < kNumAntennas; ++i) {
    f(AntennaName(i) + "_valid", e.antenna_valid[i]);
    VisitVector(AntennaName(i), "m", e.p_WA_W[i], f);
  }
  f(std::string("heading_valid"), e.heading_valid);
  f(std::string("heading_rad"), e.heading_rad);
  f(std::string("heading_var_rad2"), e.heading_var_rad2);
  f(std::string("articulation_valid"), e.articulation_valid);
  f(std::string("articulation_rad"), e.articulation_rad);
  f(std::string("articulation_var_rad2"), e.articulation_var_rad2);
  f(std::string("control_point_valid"), e.control_point_valid);
  VisitVector("c", "m", e.p_WC_W, f);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      f("cov_c_" + std::string(kAxis[r]) + std::string(kAxis[c]) + "_m2", e.cov_WC_W(r, c));
    }
  }
  f(std::string("iterations"), e.report.iterations);
  f(std::string("initial_cost"), e.report.initial_cost);
  f(std::string("final_cost"), e.report.final_cost);
  f(std::string("termination"), e.report.termination);
  for (int i = 0; i < kNumAntennas; ++i) f("clas" + std::to_string(i + 1) + "_verdict", e.clas_verdict[i]);
  for (int m = 0; m < kNumPairs; ++m) f(PairName(m) + "_verdict", e.moving_base_verdict[m]);
  f(std::string("len12_verdict"), e.length_verdict[0]);
  f(std::string("len34_verdict"), e.length_verdict[1]);
  for (int i = 0; i < kNumAntennas; ++i) f("rtk" + std::to_string(i + 1) + "_verdict", e.rtk_verdict[i]);
  f(std::string("antenna_azimuth_12_rad"), e.antenna_azimuth_12_rad);
  f(std::string("antenna_azimuth_diff_rad"), e.antenna_azimuth_diff_rad);
  // Why a factor was excluded, down-weighted or altered (words of ToString(FactorReason)).
  for (int i = 0; i < kNumAntennas; ++i) f("clas" + std::to_string(i + 1) + "_reason", e.clas_reason[i]);
  for (int m = 0; m < kNumPairs; ++m) f(PairName(m) + "_reason", e.moving_base_reason[m]);
  f(std::string("len12_reason"), e.length_reason[0]);
  f(std::string("len34_reason"), e.length_reason[1]);
  for (int i = 0; i < kNumAntennas; ++i) f("rtk" + std::to_string(i + 1) + "_reason", e.rtk_reason[i]);
  f(std::string("degraded"), e.degraded);
}

struct NameCollector {
  std::vector<std::string>* names;
  template <class T>
  void operator()(const std::string& name, T&) {
    names->push_back(name);
  }
};


// Appends the visited fields as CSV cells to a row buffer, counting them (no string per cell:
// the same bytes CsvWriter::TextRow writes for the cells one by one).
struct LineFormatter {
  std::string* line;
  std::size_t count = 0;
  void Sep() {
    if (count++ != 0) line->push_back(',');
  }
  void operator()(const std::string&, double& x) {
    Sep();
    AppendDouble(line, x);
  }
  void operator()(const std::string&, bool& b) {
    Sep();
    line->push_back(b ? '1' : '0');
  }
  void operator()(const std::string&, int& n) {
    Sep();
    char buf[16];
    line->append(buf, std::to_chars(buf, buf + sizeof(buf), n).ptr);
  }
  void Text(std::string_view s) {
    Sep();
    AppendCsvCell(line, s);
  }
  void operator()(const std::string&, FactorVerdict& v) { Text(ToString(v)); }
  void operator()(const std::string&, SolveTermination& t) { Text(ToString(t)); }
  void operator()(const std::string&, FactorReason& r) { Text(ToString(r)); }
};

// Parses one row of a CsvTable into the visited fields, with errors naming file, line, column.
struct CellParser {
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

// Checks every column up front so a file missing one fails before any row is parsed.
void RequireColumns(const CsvTable& table, const std::vector<std::string>& columns) {
  for (const auto& name : columns) table.Column(name);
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
  LineFormatter format{&csv_.BeginRow()};
  VisitTruth(copy, format);
  for (const Eigen::Isometry3d* X : {&sample.X_WF, &sample.X_WR}) {
    const Eigen::Vector3d ypr = YawPitchRoll(X->linear());
    for (int k = 0; k < 3; ++k) {
      format.Sep();
      AppendDouble(format.line, ypr[k]);
    }
  }
  csv_.EndRow(format.count);
}

EstimatesCsvWriter::EstimatesCsvWriter(std::string path) : csv_(std::move(path), EstimatesColumns()) {}

void EstimatesCsvWriter::Write(std::string_view method, const StateEstimate& estimate) {
  ADT_CHECK(!method.empty() && method.find_first_of(",\"\r\n #") == std::string_view::npos);
  StateEstimate copy = estimate;
  LineFormatter format{&csv_.BeginRow()};
  format.Text(method);
  VisitEstimate(copy, format);
  csv_.EndRow(format.count);
}

namespace {

std::vector<TruthSample> TruthFromTable(const CsvTable& table) {
  std::vector<std::string> stored;
  NameCollector collect{&stored};
  TruthSample dummy;
  VisitTruth(dummy, collect);
  RequireColumns(table, stored);
  std::vector<TruthSample> samples(table.rows());
  for (std::size_t row = 0; row < table.rows(); ++row) {
    CellParser parse{&table, row};
    VisitTruth(samples[row], parse);
  }
  return samples;
}

MethodEstimates EstimatesFromTable(const CsvTable& table) {
  RequireColumns(table, EstimatesColumns());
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
