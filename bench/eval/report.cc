#include "bench/eval/report.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "bench/eval/json.h"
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

Json Quantity(const QuantityMetrics& q) {
  return Json{{"count", q.stats.count},    {"epochs", q.epochs},           {"availability_pct", q.availability_pct},
              {"mean", q.stats.mean},      {"std", q.stats.std},           {"rms", q.stats.rms},
              {"p50", q.stats.p50},        {"p95", q.stats.p95},           {"p95_abs", q.p95_abs},
              {"max_abs", q.stats.max_abs}};
}

Json Nees(const NeesMetrics& n) {
  return Json{{"dof", static_cast<std::size_t>(n.dof)}, {"count", n.count},       {"no_covariance", n.no_covariance},
              {"mean", n.mean},                          {"bound_95", n.bound_95}, {"inside_95_pct", n.inside_95_pct}};
}

Json Method(const MethodMetrics& m) {
  Json j;
  j["method"] = m.method;
  j["reference"] = m.reference;
  j["heading_deg"] = Quantity(m.heading_deg);
  j["articulation_deg"] = Quantity(m.articulation_deg);
  j["east_m"] = Quantity(m.east_m);
  j["north_m"] = Quantity(m.north_m);
  j["up_m"] = Quantity(m.up_m);
  j["horizontal_m"] = Quantity(m.horizontal_m);
  j["position_3d_m"] = Quantity(m.position_3d_m);
  j["heading_nees"] = Nees(m.heading_nees);
  j["articulation_nees"] = Nees(m.articulation_nees);
  j["control_point_nees"] = Nees(m.control_point_nees);
  if (m.reference == "truth") {
    Json reasons = Json::object();  // factor-epochs per reason of exclusion / down-weighting
    for (int r = 1; r < kNumFactorReasons; ++r) {
      reasons[std::string(ToString(static_cast<FactorReason>(r)))] = m.factor_reasons[r];
    }
    j["factor_reasons"] = std::move(reasons);
    j["degraded_epochs"] = m.degraded_epochs;
  }
  return j;
}

Json Rates(const StatusRates& r, std::string_view name_key = {}, const std::string& name = {}) {
  Json j = Json::object();
  if (!name_key.empty()) j[std::string(name_key)] = name;
  j["count"] = r.count;
  j["fix_pct"] = r.fix_pct;
  j["float_pct"] = r.float_pct;
  j["single_pct"] = r.single_pct;
  j["none_pct"] = r.none_pct;
  return j;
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
  Json j;
  j["epochs"] = metrics.epochs;
  j["methods"] = metrics.methods;
  j["vs_truth"] = Json::array();
  for (const auto& m : metrics.vs_truth) j["vs_truth"].push_back(Method(m));
  j["vs_reference"] = Json::array();
  for (const auto& m : metrics.vs_reference) j["vs_reference"].push_back(Method(m));
  Json in;
  in["clas"] = Json::array();
  for (int i = 0; i < kNumAntennas; ++i) in["clas"].push_back(Rates(metrics.inputs.clas[i], "antenna", std::to_string(i + 1)));
  in["clas_all"] = Rates(metrics.inputs.clas_all);
  in["moving_base"] = Json::array();
  for (int m = 0; m < kNumPairs; ++m) {
    in["moving_base"].push_back(Rates(metrics.inputs.moving_base[m], "pair", std::string(PairLabel(m))));
  }
  in["moving_base_all"] = Rates(metrics.inputs.moving_base_all);
  in["rtk"] = Json::array();
  for (int i = 0; i < kNumAntennas; ++i) in["rtk"].push_back(Rates(metrics.inputs.rtk[i], "antenna", std::to_string(i + 1)));
  in["rtk_all"] = Rates(metrics.inputs.rtk_all);
  j["inputs"] = std::move(in);
  if (ReportRoad(metrics.road)) {  // road metrics (road_metrics.h), under their flat names
    Json road = Json::object();
    for (const auto& [key, v] : RoadMetricKeys(metrics.road)) road[key] = v;
    j["road"] = std::move(road);
  }
  return JsonText(j);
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
