#include "io/gnss_csv.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>

#include "core/error.h"
#include "core/fields.h"

namespace adt::io {

namespace {

constexpr const char* kAxes[3] = {"e", "n", "u"};
// Unique covariance entries in file order: ee, en, eu, nn, nu, uu.
constexpr int kCovRow[6] = {0, 0, 0, 1, 1, 2};
constexpr int kCovCol[6] = {0, 1, 2, 1, 2, 2};
constexpr const char* kErrorParts[6] = {"true", "common", "independent", "white", "fault", "total"};

std::string ClasPrefix(int i) { return "clas" + std::to_string(i + 1); }
std::string RtkPrefix(int i) { return "rtk" + std::to_string(i + 1); }
std::string PairPrefix(int m) {
  return "mb" + std::to_string(kPairs[m].base + 1) + std::to_string(kPairs[m].rover + 1);
}

std::vector<std::string> VectorAndCovColumns(const std::string& p) {
  std::vector<std::string> c;
  for (const char* a : kAxes) c.push_back(p + "_" + a + "_m");
  for (int k = 0; k < 6; ++k) {
    c.push_back(p + "_cov_" + kAxes[kCovRow[k]] + kAxes[kCovCol[k]] + "_m2");
  }
  c.push_back(p + "_status");
  return c;
}

std::vector<std::string> PositionColumns(const std::string& p) {
  auto c = VectorAndCovColumns(p);
  c.push_back(p + "_age_sec");
  return c;
}
// Optional columns of a group (absent = not reported): satellites used.
std::vector<std::string> PositionOptionalColumns(const std::string& p) { return {p + "_ns"}; }

std::vector<std::string> BaselineColumns(const std::string& p) {
  auto c = VectorAndCovColumns(p);
  c.push_back(p + "_ratio");
  return c;
}
// Optional: satellites used and the base age (RTKLIB 'ns' and 'age').
std::vector<std::string> BaselineOptionalColumns(const std::string& p) { return {p + "_ns", p + "_age_sec"}; }

std::vector<std::string> ErrorColumns(const std::string& p) {
  std::vector<std::string> c;
  for (const char* part : kErrorParts) {
    for (const char* a : kAxes) c.push_back(p + "_" + part + "_" + a + "_m");
  }
  c.push_back(p + "_wrong_fix");
  return c;
}
// Optional in files written before faults were stamped: absent = no fault id.
std::vector<std::string> ErrorOptionalColumns(const std::string& p) { return {p + "_fault_id", p + "_fault_kind"}; }

template <class F>
std::vector<std::string> Concat(std::vector<std::string> a, F more) {
  for (auto& n : more) a.push_back(n);
  return a;
}

void AppendVector(const Eigen::Vector3d& v, CsvRow* row) {
  for (int k = 0; k < 3; ++k) row->Number(v[k]);
}

void AppendCov(const Eigen::Matrix3d& cov, CsvRow* row) {
  for (int k = 0; k < 6; ++k) row->Number(cov(kCovRow[k], kCovCol[k]));
}

void AppendPosition(const PositionSolution& s, CsvRow* row) {
  AppendVector(s.p_W, row);
  AppendCov(s.cov_W, row);
  row->Text(ToString(s.status));
  row->Number(s.age_sec);
  row->Integer(s.num_satellites);
}

void AppendError(const InjectedError& e, CsvRow* row) {
  for (const Eigen::Vector3d* v : {&e.true_value, &e.common, &e.independent, &e.white, &e.fault, &e.total}) {
    AppendVector(*v, row);
  }
  row->Integer(e.is_wrong_fix ? 1 : 0);
  row->Integer(e.fault_id);
  row->Text(ToString(e.fault_kind));
}

// A table plus the header's line number, for errors about the header itself.
struct Loaded {
  CsvTable table;
  std::size_t header_line;
};

Loaded Load(const std::string& path) {
  CsvTable table = CsvTable::Read(path);  // a directory is an error, not an empty file
  const std::size_t header_line = table.HeaderLine();
  return {std::move(table), header_line};
}

std::string Where(const CsvTable& t, std::size_t row, const std::string& column) {
  return t.source() + ":" + std::to_string(t.LineOf(row)) + ": column '" + column + "'";
}

// Column indices of one group, or nullopt if the group is absent altogether.
std::optional<std::vector<std::size_t>> GroupColumns(const Loaded& f, const std::vector<std::string>& names) {
  std::size_t present = 0;
  for (const auto& n : names) present += f.table.HasColumn(n);
  if (present == 0) return std::nullopt;
  std::vector<std::size_t> idx;
  for (const auto& n : names) {
    if (!f.table.HasColumn(n)) {
      throw InputError(f.table.source() + ":" + std::to_string(f.header_line) + ": missing column '" + n + "'");
    }
    idx.push_back(f.table.Column(n));
  }
  return idx;
}

FixStatus Status(const CsvTable& t, std::size_t row, std::size_t col, bool baseline) {
  FixStatus s;
  const std::string& text = t.Text(row, col);
  if (!ParseFixStatus(text, &s) || (baseline && s == FixStatus::kSingle)) {
    throw InputError(Where(t, row, t.header()[col]) + ": '" + text + "' is not a status (" +
                     (baseline ? "none, float, fix" : "none, single, float, fix") + ")");
  }
  return s;
}

void ReadVectorCov(const CsvTable& t, std::size_t row, const std::vector<std::size_t>& c, Eigen::Vector3d* v,
                   Eigen::Matrix3d* cov) {
  for (int k = 0; k < 3; ++k) (*v)[k] = t.Number(row, c[k]);
  for (int k = 0; k < 6; ++k) {
    const double x = t.Number(row, c[3 + k]);
    (*cov)(kCovRow[k], kCovCol[k]) = x;
    (*cov)(kCovCol[k], kCovRow[k]) = x;
  }
}

void SetNone(PositionSolution* s) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  s->p_W.setConstant(nan);
  s->cov_W.setConstant(nan);
  s->status = FixStatus::kNone;
  s->age_sec = 0.0;
}

// t_sec of every row, checked finite and strictly increasing.
std::vector<double> Times(const Loaded& f) {
  const CsvTable& t = f.table;
  if (!t.HasColumn("t_sec")) {
    throw InputError(t.source() + ":" + std::to_string(f.header_line) + ": missing column 't_sec'");
  }
  const std::size_t c = t.Column("t_sec");
  std::vector<double> times;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const double x = t.Number(r, c);
    if (!std::isfinite(x)) throw InputError(Where(t, r, "t_sec") + ": time must be finite, got '" + t.Text(r, c) + "'");
    if (!times.empty() && !(x > times.back())) {
      throw InputError(Where(t, r, "t_sec") + ": time " + t.Text(r, c) + " does not increase (previous row " +
                       FormatDouble(times.back()) + ")");
    }
    times.push_back(x);
  }
  return times;
}

// The group prefix of a column name ("mb21" of "mb21_e_m"), or empty.
std::string GroupOf(const std::string& name) {
  const std::size_t u = name.find('_');
  return u == std::string::npos ? std::string() : name.substr(0, u);
}

// Why an unknown header name is unknown and what was probably meant. Group-aware first, because
// plain edit distance is misleading for group names: 'mb21_e_m' is one edit from 'mb23_e_m' but
// means pair 1-2, and 'clas5_e_m' is one edit from every other antenna's column.
std::string UnknownColumnHint(const std::string& name, const std::vector<std::string>& known) {
  // No column is this long: not a typo, and edit distances on it would cost for nothing.
  if (name.size() > 64) return "not a column of this format (see io/GNSS_CSV.md)";
  const std::string group = GroupOf(name);
  const std::string suffix = group.empty() ? std::string() : name.substr(group.size());
  auto known_name = [&](const std::string& n) { return std::find(known.begin(), known.end(), n) != known.end(); };
  // The suggestion for `g` + this suffix: the exact name, else the closest column of group g.
  auto in_group = [&](const std::string& g) {
    const std::string exact = g + suffix;
    if (known_name(exact)) return exact;
    std::vector<std::string> of_group;
    for (const auto& k : known) {
      if (GroupOf(k) == g) of_group.push_back(k);
    }
    return ClosestMatch(exact, of_group);
  };
  auto digits = [](const std::string& g, std::size_t from) {
    for (std::size_t i = from; i < g.size(); ++i) {
      if (g[i] < '0' || g[i] > '9') return false;
    }
    return g.size() > from;
  };
  bool group_known = false;
  for (const auto& k : known) group_known |= !group.empty() && GroupOf(k) == group;
  if (group_known) {
    const std::string m = in_group(group);
    return m.empty() ? "group '" + group + "_' has no such column (its columns are listed in io/GNSS_CSV.md)"
                     : "did you mean '" + m + "'?";
  }
  if (group.rfind("mb", 0) == 0 && digits(group, 2)) {
    const std::string ab = group.substr(2);
    if (ab.size() == 2 && ab[0] != ab[1] && ab[0] >= '1' && ab[0] <= '4' && ab[1] >= '1' && ab[1] <= '4') {
      const std::string swapped = std::string("mb") + ab[1] + ab[0];
      const std::string m = in_group(swapped);
      return "pairs are named with the lower antenna number first (" + swapped + " is antenna " + ab[0] + " minus antenna " +
             ab[1] + "; negate a baseline from " + ab[0] + " to " + ab[1] + ")" +
             (m.empty() ? std::string() : "; did you mean '" + m + "'?");
    }
    return "there is no pair '" + group + "': the pairs are mb12, mb13, mb14, mb23, mb24 and mb34";
  }
  for (const char* role : {"clas", "rtk"}) {
    if (group.rfind(role, 0) == 0 && digits(group, std::string(role).size())) {
      return "there is no antenna " + group.substr(std::string(role).size()) + ": antennas are numbered 1 to " +
             std::to_string(kNumAntennas) + " (" + role + "1_ .. " + role + std::to_string(kNumAntennas) + "_)";
    }
  }
  const std::string m = ClosestMatch(name, known);
  return m.empty() ? "not a column of this format (see io/GNSS_CSV.md)" : "did you mean '" + m + "'?";
}

// Every header column must be one the format knows: a misspelt optional column would otherwise
// read as "not reported" without a word, and a misnamed group as status none throughout.
void RejectUnknownColumns(const Loaded& f, const std::vector<std::string>& known) {
  f.table.RejectUnknownColumns(known, [&](const std::string& name) { return UnknownColumnHint(name, known); });
}

// Index of an optional column, or -1.
long Optional(const CsvTable& t, const std::string& name) {
  return t.HasColumn(name) ? static_cast<long>(t.Column(name)) : -1;
}

// An integer cell (ns, fault id) >= lo.
long Integer(const CsvTable& t, std::size_t row, std::size_t col, long lo) {
  const double x = t.Number(row, col);
  if (!(x >= static_cast<double>(lo)) || x != std::floor(x) || x > 4294967295.0) {
    throw InputError(Where(t, row, t.header()[col]) + ": '" + t.Text(row, col) + "' is not a whole number >= " +
                     std::to_string(lo));
  }
  return static_cast<long>(x);
}

}  // namespace

std::vector<std::string> GnssCsvColumns() {
  std::vector<std::string> c = {"t_sec"};
  for (int i = 0; i < kNumAntennas; ++i) {
    for (auto& n : Concat(PositionColumns(ClasPrefix(i)), PositionOptionalColumns(ClasPrefix(i)))) c.push_back(n);
  }
  for (int m = 0; m < kNumPairs; ++m) {
    for (auto& n : Concat(BaselineColumns(PairPrefix(m)), BaselineOptionalColumns(PairPrefix(m)))) c.push_back(n);
  }
  for (int i = 0; i < kNumAntennas; ++i) {
    for (auto& n : Concat(PositionColumns(RtkPrefix(i)), PositionOptionalColumns(RtkPrefix(i)))) c.push_back(n);
  }
  return c;
}

std::vector<std::string> GnssErrorCsvColumns() {
  std::vector<std::string> c = {"t_sec"};
  for (int i = 0; i < kNumAntennas; ++i) {
    for (auto& n : Concat(ErrorColumns(ClasPrefix(i)), ErrorOptionalColumns(ClasPrefix(i)))) c.push_back(n);
  }
  for (int m = 0; m < kNumPairs; ++m) {
    for (auto& n : Concat(ErrorColumns(PairPrefix(m)), ErrorOptionalColumns(PairPrefix(m)))) c.push_back(n);
  }
  for (int i = 0; i < kNumAntennas; ++i) {
    for (auto& n : Concat(ErrorColumns(RtkPrefix(i)), ErrorOptionalColumns(RtkPrefix(i)))) c.push_back(n);
  }
  return c;
}

GnssCsvWriter::GnssCsvWriter(std::string path) : csv_(std::move(path), GnssCsvColumns()) {}

void GnssCsvWriter::Write(const GnssEpoch& epoch) {
  // One stream: covariances, statuses and ages repeat from epoch to epoch.
  CsvRow row = csv_.NewRow(0);
  row.Number(epoch.t_sec);
  for (const auto& s : epoch.clas) AppendPosition(s, &row);
  for (const auto& b : epoch.moving_base) {
    AppendVector(b.b_W, &row);
    AppendCov(b.cov_W, &row);
    row.Text(ToString(b.status));
    row.Number(b.ratio);
    row.Integer(b.num_satellites);
    row.Number(b.age_sec);
  }
  for (const auto& s : epoch.rtk) AppendPosition(s, &row);
  csv_.EndRow(row);
}

GnssErrorCsvWriter::GnssErrorCsvWriter(std::string path) : csv_(std::move(path), GnssErrorCsvColumns()) {}

void GnssErrorCsvWriter::Write(const GnssErrorTruth& errors) {
  CsvRow row = csv_.NewRow();  // noise and truth: nothing repeats
  row.Number(errors.t_sec);
  for (const auto& e : errors.clas) AppendError(e, &row);
  for (const auto& e : errors.moving_base) AppendError(e, &row);
  for (const auto& e : errors.rtk) AppendError(e, &row);
  csv_.EndRow(row);
}

std::vector<GnssEpoch> ReadGnssCsv(const std::string& path) {
  const Loaded f = Load(path);
  const CsvTable& t = f.table;
  RejectUnknownColumns(f, GnssCsvColumns());
  const std::vector<double> times = Times(f);
  std::vector<GnssEpoch> out(t.rows());
  auto read_positions = [&](auto prefix, auto member) {
    for (int i = 0; i < kNumAntennas; ++i) {
      const auto cols = GroupColumns(f, PositionColumns(prefix(i)));
      const long ns_col = Optional(t, prefix(i) + "_ns");
      if (!cols && ns_col >= 0) {
        throw InputError(t.source() + ":" + std::to_string(f.header_line) + ": column '" + prefix(i) +
                         "_ns' without the rest of its group (e.g. '" + prefix(i) + "_e_m')");
      }
      for (std::size_t r = 0; r < t.rows(); ++r) {
        PositionSolution& s = (out[r].*member)[i];
        if (!cols) {
          SetNone(&s);
          continue;
        }
        ReadVectorCov(t, r, *cols, &s.p_W, &s.cov_W);
        s.status = Status(t, r, (*cols)[9], false);
        s.age_sec = t.Number(r, (*cols)[10]);
        s.num_satellites = ns_col >= 0 ? static_cast<int>(Integer(t, r, ns_col, -1)) : -1;
      }
    }
  };
  for (std::size_t r = 0; r < t.rows(); ++r) out[r].t_sec = times[r];
  read_positions(ClasPrefix, &GnssEpoch::clas);
  read_positions(RtkPrefix, &GnssEpoch::rtk);
  for (int m = 0; m < kNumPairs; ++m) {
    const auto cols = GroupColumns(f, BaselineColumns(PairPrefix(m)));
    const long ns_col = Optional(t, PairPrefix(m) + "_ns");
    const long age_col = Optional(t, PairPrefix(m) + "_age_sec");
    if (!cols && (ns_col >= 0 || age_col >= 0)) {
      throw InputError(t.source() + ":" + std::to_string(f.header_line) + ": columns of '" + PairPrefix(m) +
                       "_' without the rest of its group (e.g. '" + PairPrefix(m) + "_e_m')");
    }
    for (std::size_t r = 0; r < t.rows(); ++r) {
      BaselineSolution& b = out[r].moving_base[m];
      if (!cols) {
        b.b_W.setConstant(std::numeric_limits<double>::quiet_NaN());
        b.cov_W.setConstant(std::numeric_limits<double>::quiet_NaN());
        b.status = FixStatus::kNone;
        b.ratio = 0.0;
        continue;
      }
      ReadVectorCov(t, r, *cols, &b.b_W, &b.cov_W);
      b.status = Status(t, r, (*cols)[9], true);
      b.ratio = t.Number(r, (*cols)[10]);
      b.num_satellites = ns_col >= 0 ? static_cast<int>(Integer(t, r, ns_col, -1)) : -1;
      b.age_sec = age_col >= 0 ? t.Number(r, age_col) : std::numeric_limits<double>::quiet_NaN();
    }
  }
  return out;
}

std::vector<GnssErrorTruth> ReadGnssErrorCsv(const std::string& path) {
  const Loaded f = Load(path);
  const CsvTable& t = f.table;
  RejectUnknownColumns(f, GnssErrorCsvColumns());
  const std::vector<double> times = Times(f);
  std::vector<GnssErrorTruth> out(t.rows());
  for (std::size_t r = 0; r < t.rows(); ++r) out[r].t_sec = times[r];
  auto read_group = [&](const std::string& prefix, auto get) {
    // The side stream is our own output: every group is required.
    std::vector<std::size_t> cols;
    for (const auto& n : ErrorColumns(prefix)) {
      if (!t.HasColumn(n)) {
        throw InputError(t.source() + ":" + std::to_string(f.header_line) + ": missing column '" + n + "'");
      }
      cols.push_back(t.Column(n));
    }
    const long id_col = Optional(t, prefix + "_fault_id");
    const long kind_col = Optional(t, prefix + "_fault_kind");
    if ((id_col >= 0) != (kind_col >= 0)) {
      throw InputError(t.source() + ":" + std::to_string(f.header_line) + ": missing column '" + prefix +
                       (id_col >= 0 ? "_fault_kind'" : "_fault_id'") + " (fault id and kind come together)");
    }
    for (std::size_t r = 0; r < t.rows(); ++r) {
      InjectedError& e = get(out[r]);
      Eigen::Vector3d* parts[6] = {&e.true_value, &e.common, &e.independent, &e.white, &e.fault, &e.total};
      for (int p = 0; p < 6; ++p) {
        for (int k = 0; k < 3; ++k) (*parts[p])[k] = t.Number(r, cols[3 * p + k]);
      }
      const std::string& flag = t.Text(r, cols[18]);
      if (flag != "0" && flag != "1") {
        throw InputError(Where(t, r, t.header()[cols[18]]) + ": '" + flag + "' is not 0 or 1");
      }
      e.is_wrong_fix = flag == "1";
      if (id_col >= 0) {
        e.fault_id = static_cast<std::uint32_t>(Integer(t, r, id_col, 0));
        const std::string& kind = t.Text(r, kind_col);
        if (!ParseFaultKind(kind, &e.fault_kind)) {
          throw InputError(Where(t, r, t.header()[kind_col]) + ": '" + kind + "' is not a fault kind");
        }
        if ((e.fault_id == 0) != (e.fault_kind == FaultKind::kNone)) {
          throw InputError(Where(t, r, t.header()[kind_col]) + ": fault kind '" + kind + "' with fault id " +
                           std::to_string(e.fault_id) + " (id 0 goes with none and only with none)");
        }
      }
    }
  };
  for (int i = 0; i < kNumAntennas; ++i) {
    read_group(ClasPrefix(i), [i](GnssErrorTruth& g) -> InjectedError& { return g.clas[i]; });
    read_group(RtkPrefix(i), [i](GnssErrorTruth& g) -> InjectedError& { return g.rtk[i]; });
  }
  for (int m = 0; m < kNumPairs; ++m) {
    read_group(PairPrefix(m), [m](GnssErrorTruth& g) -> InjectedError& { return g.moving_base[m]; });
  }
  return out;
}

}  // namespace adt::io
