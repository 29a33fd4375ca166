#include "bench/eval/report.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/csv.h"

namespace adt::eval {

namespace {

// The paper's Table 1 (std) and Table 2 (RMS): rows in PaperRow order; deg, deg, cm, cm, cm.
struct PaperColumn {
  std::string_view method;
  std::string_view label;
  std::array<double, kNumPaperRows> static_std;
  bool has_kinematic;
  std::array<double, kNumPaperRows> kinematic_rms;
};
constexpr std::array<PaperColumn, 3> kPaper = {{
    {"clas_only", "Only CLAS", {0.112, 0.183, 1.775, 2.279, 2.931}, true, {0.936, 1.029, 2.890, 3.631, 2.856}},
    {"proposed", "Proposed", {0.072, 0.063, 1.818, 2.331, 2.929}, true, {0.021, 0.027, 1.767, 1.253, 2.937}},
    {"rtk_reference", "RTK-GNSS", {0.072, 0.063, 0.145, 0.308, 0.566}, false, {}},
}};

const PaperColumn* FindPaper(std::string_view method) {
  for (const auto& c : kPaper) {
    if (c.method == method) return &c;
  }
  return nullptr;
}

std::string Fixed(double x, int decimals) {
  if (!std::isfinite(x)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, x);
  return buf;
}

// ---- tables -------------------------------------------------------------------------------

struct Table {
  std::string title;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::string note;
};

std::string RenderMarkdown(const Table& t) {
  std::vector<std::size_t> width(t.header.size(), 3);
  for (std::size_t c = 0; c < t.header.size(); ++c) width[c] = std::max(width[c], t.header[c].size());
  for (const auto& r : t.rows) {
    for (std::size_t c = 0; c < r.size(); ++c) width[c] = std::max(width[c], r[c].size());
  }
  auto line = [&](const std::vector<std::string>& cells) {
    std::string s = "|";
    for (std::size_t c = 0; c < cells.size(); ++c) {
      s += ' ' + cells[c] + std::string(width[c] - cells[c].size(), ' ') + " |";
    }
    return s + '\n';
  };
  std::string out = "### " + t.title + "\n\n" + line(t.header) + "|";
  for (std::size_t c = 0; c < t.header.size(); ++c) {
    out += c == 0 ? ' ' + std::string(width[c], '-') + " |" : ' ' + std::string(width[c] - 1, '-') + ": |";
  }
  out += '\n';
  for (const auto& r : t.rows) out += line(r);
  if (!t.note.empty()) out += "\n" + t.note + "\n";
  return out + "\n";
}

std::string RenderText(const Table& t) {
  std::vector<std::size_t> width(t.header.size(), 0);
  for (std::size_t c = 0; c < t.header.size(); ++c) width[c] = t.header[c].size();
  for (const auto& r : t.rows) {
    for (std::size_t c = 0; c < r.size(); ++c) width[c] = std::max(width[c], r[c].size());
  }
  auto line = [&](const std::vector<std::string>& cells) {
    std::string s;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const std::string pad(width[c] - cells[c].size(), ' ');
      s += c == 0 ? cells[c] + pad : "  " + pad + cells[c];
    }
    return s + '\n';
  };
  std::size_t total = 0;
  for (std::size_t w : width) total += w + 2;
  std::string out = t.title + "\n" + line(t.header) + std::string(total > 2 ? total - 2 : 0, '-') + "\n";
  for (const auto& r : t.rows) out += line(r);
  if (!t.note.empty()) out += t.note + "\n";
  return out + "\n";
}

Table PaperLayoutTable(const std::vector<MethodMetrics>& list, PaperTable table, const std::string& title) {
  Table t;
  t.title = title;
  t.header.push_back("Quantity");
  for (const auto& m : list) {
    const PaperColumn* paper = FindPaper(m.method);
    const std::string label = paper ? std::string(paper->label) : m.method;
    t.header.push_back(label + " ours");
    if (paper) {
      t.header.push_back(label + " paper");
      t.header.push_back(label + " ratio");
    }
  }
  for (int r = 0; r < kNumPaperRows; ++r) {
    const PaperRow row = static_cast<PaperRow>(r);
    std::vector<std::string> cells = {std::string(RowLabel(row))};
    for (const auto& m : list) {
      const std::optional<double> ours = OurValue(m, table, row);
      cells.push_back(ours ? Fixed(*ours, 3) : "n/a");
      if (FindPaper(m.method)) {
        const std::optional<double> paper = PaperValue(table, m.method, row);
        cells.push_back(paper ? Fixed(*paper, 3) : "-");
        cells.push_back(ours && paper && *paper != 0.0 ? Fixed(*ours / *paper, 2) : "-");
      }
    }
    t.rows.push_back(std::move(cells));
  }
  return t;
}

Table CompactTable(const std::vector<MethodMetrics>& list) {
  Table t;
  t.title = "Availability, 95th percentile, max |error| and NEES (against truth)";
  t.header = {"Method", "Quantity", "avail %", "p95 abs", "max abs", "NEES mean", "NEES dof", "in 95% bound %"};
  struct Row {
    const char* name;
    const QuantityMetrics MethodMetrics::*q;
    double scale;
    const NeesMetrics MethodMetrics::*nees;
  };
  const std::array<Row, 7> rows = {{
      {"Orientation deg", &MethodMetrics::heading_deg, 1.0, &MethodMetrics::heading_nees},
      {"Articulation deg", &MethodMetrics::articulation_deg, 1.0, &MethodMetrics::articulation_nees},
      {"East cm", &MethodMetrics::east_m, 100.0, nullptr},
      {"North cm", &MethodMetrics::north_m, 100.0, nullptr},
      {"Up cm", &MethodMetrics::up_m, 100.0, nullptr},
      {"Horizontal cm", &MethodMetrics::horizontal_m, 100.0, nullptr},
      {"3-D cm", &MethodMetrics::position_3d_m, 100.0, &MethodMetrics::control_point_nees},
  }};
  for (const auto& m : list) {
    for (const auto& r : rows) {
      const QuantityMetrics& q = m.*(r.q);
      const bool have = q.stats.count > 0;
      std::vector<std::string> cells = {m.method, r.name, Fixed(q.availability_pct, 1),
                                        have ? Fixed(r.scale * q.p95_abs, 3) : "n/a",
                                        have ? Fixed(r.scale * q.stats.max_abs, 3) : "n/a"};
      if (r.nees != nullptr && (m.*(r.nees)).count > 0) {
        const NeesMetrics& n = m.*(r.nees);
        cells.push_back(Fixed(n.mean, 3));
        cells.push_back(std::to_string(n.dof));
        cells.push_back(Fixed(n.inside_95_pct, 1));
      } else {
        cells.insert(cells.end(), {"-", "-", "-"});
      }
      t.rows.push_back(std::move(cells));
    }
  }
  t.note = "NEES: honest covariances give a mean equal to the dof and about 95% inside the bound.";
  return t;
}

// Open loop the road metrics stay in metrics.csv (and plots/road.png) only, so metrics.json and
// summary.md of an open-loop run are what `estimate --reference` reproduces from its logs.
bool ReportRoad(const RoadMetrics& r) { return r.epochs > 0 && r.feedback != "truth"; }

Table RoadTable(const RoadMetrics& r) {
  Table t;
  t.title = "Road (truth): the truck's axles against the route, follower on " + r.feedback;
  t.header = {"Quantity", "front axle", "rear bogie"};
  t.rows.push_back({"Cross-track RMS m", Fixed(r.front.rms_m, 3), Fixed(r.rear.rms_m, 3)});
  t.rows.push_back({"Cross-track p95 m", Fixed(r.front.p95_abs_m, 3), Fixed(r.rear.p95_abs_m, 3)});
  t.rows.push_back({"Cross-track max m", Fixed(r.front.max_abs_m, 3), Fixed(r.rear.max_abs_m, 3)});
  for (const auto& c : r.corridors) {
    t.rows.push_back({"Outside +-" + Fixed(c.half_width_m, 1) + " m: s / m / excursions",
                      Fixed(c.time_outside_sec, 2) + " / " + Fixed(c.distance_outside_m, 2) + " / " +
                          std::to_string(c.excursions), "(either axle)"});
  }
  t.rows.push_back({"Peak articulation-rate demand deg/s", Fixed(r.peak_articulation_rate_demand_deg_per_sec, 2), ""});
  t.rows.push_back({"Speed loss % (mean / route speed m/s)",
                    Fixed(r.speed_loss_pct, 2) + " (" + Fixed(r.mean_speed_mps, 3) + " / " + Fixed(r.route_speed_mps, 3) + ")", ""});
  t.rows.push_back({"Safety reactions / stops / longest time to stop s",
                    std::to_string(r.reaction_events) + " / " + std::to_string(r.stops) + " / " +
                        Fixed(r.max_time_to_stop_sec, 2), ""});
  return t;
}

Table InputTable(const InputRates& in) {
  Table t;
  t.title = "Input solution status";
  t.header = {"Input", "epochs", "fix %", "float %", "single %", "none %"};
  auto add = [&t](const std::string& name, const StatusRates& r) {
    t.rows.push_back({name, std::to_string(r.count), Fixed(r.fix_pct, 1), Fixed(r.float_pct, 1),
                      Fixed(r.single_pct, 1), Fixed(r.none_pct, 1)});
  };
  for (int i = 0; i < kNumAntennas; ++i) add("CLAS antenna " + std::to_string(i + 1), in.clas[i]);
  add("CLAS all", in.clas_all);
  for (int m = 0; m < kNumPairs; ++m) add("Moving base " + std::string(PairLabel(m)), in.moving_base[m]);
  add("Moving base all", in.moving_base_all);
  for (int i = 0; i < kNumAntennas; ++i) add("RTK antenna " + std::to_string(i + 1), in.rtk[i]);
  add("RTK all", in.rtk_all);
  return t;
}

std::vector<Table> SummaryTables(const Metrics& metrics, PaperTable table) {
  std::vector<Table> tables;
  if (table == PaperTable::kStatic) {
    tables.push_back(PaperLayoutTable(metrics.vs_truth, table,
                                      "Table 1 (static test): standard deviation of the errors against truth"));
  } else {
    tables.push_back(PaperLayoutTable(metrics.vs_truth, table, "Table 2 (kinematic test): RMS error against truth"));
    if (!metrics.vs_reference.empty()) {
      tables.push_back(PaperLayoutTable(
          metrics.vs_reference, table,
          "Table 2 (kinematic test): RMS error against rtk_reference (the paper's procedure)"));
    }
  }
  tables.push_back(CompactTable(metrics.vs_truth));
  tables.push_back(InputTable(metrics.inputs));
  if (ReportRoad(metrics.road)) tables.push_back(RoadTable(metrics.road));
  return tables;
}

// ---- JSON ----------------------------------------------------------------------------------

class JsonWriter {
 public:
  void BeginObject(std::string_view key = {}) { Open(key, '{'); }
  void EndObject() { Close('}'); }
  void BeginArray(std::string_view key = {}) { Open(key, '['); }
  void EndArray() { Close(']'); }
  void Number(std::string_view key, double x) { Value(key, std::isfinite(x) ? FormatDouble(x) : "null"); }
  void Count(std::string_view key, std::size_t n) { Value(key, std::to_string(n)); }
  void String(std::string_view key, std::string_view s) { Value(key, Quote(s)); }
  std::string Take() { return out_ + "\n"; }

 private:
  static std::string Quote(std::string_view s) {
    std::string q = "\"";
    for (char c : s) {
      if (c == '"' || c == '\\') {
        q += '\\';
        q += c;
      } else if (static_cast<unsigned char>(c) < 0x20) {
        char buf[8];
        std::snprintf(buf, sizeof(buf), "\\u%04x", static_cast<unsigned>(c));
        q += buf;
      } else {
        q += c;
      }
    }
    return q + "\"";
  }
  void Prefix(std::string_view key) {
    if (!first_.empty()) {
      if (!first_.back()) out_ += ',';
      first_.back() = false;
      out_ += '\n' + std::string(2 * first_.size(), ' ');
    }
    if (!key.empty()) out_ += Quote(key) + ": ";
  }
  void Value(std::string_view key, const std::string& text) {
    Prefix(key);
    out_ += text;
  }
  void Open(std::string_view key, char bracket) {
    Prefix(key);
    out_ += bracket;
    first_.push_back(true);
  }
  void Close(char bracket) {
    const bool empty = first_.back();
    first_.pop_back();
    if (!empty) out_ += '\n' + std::string(2 * first_.size(), ' ');
    out_ += bracket;
  }

  std::string out_;
  std::vector<bool> first_;  // per open container: no element written yet
};

void WriteQuantity(JsonWriter& j, std::string_view key, const QuantityMetrics& q) {
  j.BeginObject(key);
  j.Count("count", q.stats.count);
  j.Count("epochs", q.epochs);
  j.Number("availability_pct", q.availability_pct);
  j.Number("mean", q.stats.mean);
  j.Number("std", q.stats.std);
  j.Number("rms", q.stats.rms);
  j.Number("p50", q.stats.p50);
  j.Number("p95", q.stats.p95);
  j.Number("p95_abs", q.p95_abs);
  j.Number("max_abs", q.stats.max_abs);
  j.EndObject();
}

void WriteNees(JsonWriter& j, std::string_view key, const NeesMetrics& n) {
  j.BeginObject(key);
  j.Count("dof", static_cast<std::size_t>(n.dof));
  j.Count("count", n.count);
  j.Count("no_covariance", n.no_covariance);
  j.Number("mean", n.mean);
  j.Number("bound_95", n.bound_95);
  j.Number("inside_95_pct", n.inside_95_pct);
  j.EndObject();
}

void WriteMethod(JsonWriter& j, const MethodMetrics& m) {
  j.BeginObject();
  j.String("method", m.method);
  j.String("reference", m.reference);
  WriteQuantity(j, "heading_deg", m.heading_deg);
  WriteQuantity(j, "articulation_deg", m.articulation_deg);
  WriteQuantity(j, "east_m", m.east_m);
  WriteQuantity(j, "north_m", m.north_m);
  WriteQuantity(j, "up_m", m.up_m);
  WriteQuantity(j, "horizontal_m", m.horizontal_m);
  WriteQuantity(j, "position_3d_m", m.position_3d_m);
  WriteNees(j, "heading_nees", m.heading_nees);
  WriteNees(j, "articulation_nees", m.articulation_nees);
  WriteNees(j, "control_point_nees", m.control_point_nees);
  if (m.reference == "truth") {
    j.BeginObject("factor_reasons");  // factor-epochs per reason of exclusion / down-weighting
    for (int r = 1; r < kNumFactorReasons; ++r) j.Count(ToString(static_cast<FactorReason>(r)), m.factor_reasons[r]);
    j.EndObject();
    j.Count("degraded_epochs", m.degraded_epochs);
  }
  j.EndObject();
}

void WriteRates(JsonWriter& j, std::string_view key, const StatusRates& r, std::string_view name_key = {},
                std::string_view name = {}) {
  j.BeginObject(key);
  if (!name_key.empty()) j.String(name_key, name);
  j.Count("count", r.count);
  j.Number("fix_pct", r.fix_pct);
  j.Number("float_pct", r.float_pct);
  j.Number("single_pct", r.single_pct);
  j.Number("none_pct", r.none_pct);
  j.EndObject();
}

}  // namespace

std::string_view ToString(PaperTable table) { return table == PaperTable::kStatic ? "static" : "kinematic"; }

bool ParsePaperTable(std::string_view text, PaperTable* table) {
  if (text == "static") {
    *table = PaperTable::kStatic;
  } else if (text == "kinematic") {
    *table = PaperTable::kKinematic;
  } else {
    return false;
  }
  return true;
}

std::string_view RowLabel(PaperRow row) {
  static constexpr std::array<std::string_view, kNumPaperRows> kLabels = {
      "Orientation angle deg", "Articulation angle deg", "East cm", "North cm", "Up cm"};
  return kLabels[static_cast<int>(row)];
}

std::string_view PaperLabel(std::string_view method) {
  const PaperColumn* c = FindPaper(method);
  return c ? c->label : std::string_view();
}

std::optional<double> PaperValue(PaperTable table, std::string_view method, PaperRow row) {
  const PaperColumn* c = FindPaper(method);
  if (c == nullptr) return std::nullopt;
  const int r = static_cast<int>(row);
  if (table == PaperTable::kStatic) return c->static_std[r];
  if (!c->has_kinematic) return std::nullopt;
  return c->kinematic_rms[r];
}

std::optional<double> OurValue(const MethodMetrics& m, PaperTable table, PaperRow row) {
  const QuantityMetrics* q = nullptr;
  double scale = 1.0;
  switch (row) {
    case PaperRow::kOrientationDeg: q = &m.heading_deg; break;
    case PaperRow::kArticulationDeg: q = &m.articulation_deg; break;
    case PaperRow::kEastCm: q = &m.east_m; scale = 100.0; break;
    case PaperRow::kNorthCm: q = &m.north_m; scale = 100.0; break;
    case PaperRow::kUpCm: q = &m.up_m; scale = 100.0; break;
  }
  if (q->stats.count == 0) return std::nullopt;
  return scale * (table == PaperTable::kStatic ? q->stats.std : q->stats.rms);
}

std::string MetricsJson(const Metrics& metrics) {
  JsonWriter j;
  j.BeginObject();
  j.Count("epochs", metrics.epochs);
  j.BeginArray("methods");
  for (const auto& m : metrics.methods) j.String({}, m);
  j.EndArray();
  j.BeginArray("vs_truth");
  for (const auto& m : metrics.vs_truth) WriteMethod(j, m);
  j.EndArray();
  j.BeginArray("vs_reference");
  for (const auto& m : metrics.vs_reference) WriteMethod(j, m);
  j.EndArray();
  j.BeginObject("inputs");
  j.BeginArray("clas");
  for (int i = 0; i < kNumAntennas; ++i) WriteRates(j, {}, metrics.inputs.clas[i], "antenna", std::to_string(i + 1));
  j.EndArray();
  WriteRates(j, "clas_all", metrics.inputs.clas_all);
  j.BeginArray("moving_base");
  for (int m = 0; m < kNumPairs; ++m) WriteRates(j, {}, metrics.inputs.moving_base[m], "pair", PairLabel(m));
  j.EndArray();
  WriteRates(j, "moving_base_all", metrics.inputs.moving_base_all);
  j.BeginArray("rtk");
  for (int i = 0; i < kNumAntennas; ++i) WriteRates(j, {}, metrics.inputs.rtk[i], "antenna", std::to_string(i + 1));
  j.EndArray();
  WriteRates(j, "rtk_all", metrics.inputs.rtk_all);
  j.EndObject();
  if (ReportRoad(metrics.road)) {  // road metrics (road_metrics.h), under their flat names
    j.BeginObject("road");
    for (const auto& [key, v] : RoadMetricKeys(metrics.road)) j.Number(key, v);
    j.EndObject();
  }
  j.EndObject();
  return j.Take();
}

void WriteMetricsJson(const std::string& path, const Metrics& metrics) { WriteFileAtomic(path, MetricsJson(metrics)); }

std::string SummaryMarkdown(const Metrics& metrics, PaperTable table, std::string_view run_name) {
  std::string out = "# Run " + std::string(run_name) + ": accuracy summary\n\n" + std::to_string(metrics.epochs) +
                    " epochs, " + std::string(ToString(table)) +
                    " test layout. Paper: Suzuki et al., ION GNSS+ 2024; ratio = ours / paper.\n\n";
  for (const auto& t : SummaryTables(metrics, table)) out += RenderMarkdown(t);
  return out;
}

void WriteSummaryMarkdown(const std::string& path, const Metrics& metrics, PaperTable table,
                          std::string_view run_name) {
  WriteFileAtomic(path, SummaryMarkdown(metrics, table, run_name));
}

std::string SummaryText(const Metrics& metrics, PaperTable table, std::string_view run_name) {
  std::string out = "Run " + std::string(run_name) + ": " + std::to_string(metrics.epochs) + " epochs, " +
                    std::string(ToString(table)) + " layout (ratio = ours / paper)\n\n";
  for (const auto& t : SummaryTables(metrics, table)) out += RenderText(t);
  return out;
}

}  // namespace adt::eval
