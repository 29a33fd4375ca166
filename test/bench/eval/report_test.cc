#include "bench/eval/report.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>
#include <map>
#include <sstream>

namespace adt::eval {
namespace {

// ---- a tiny Markdown table reader ------------------------------------------------------------

struct MdTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  // Cell at (row label in column 0, column header); "" if absent.
  std::string Cell(const std::string& row, const std::string& column) const {
    std::size_t c = 0;
    while (c < header.size() && header[c] != column) ++c;
    if (c == header.size()) return "<no column " + column + ">";
    for (const auto& r : rows) {
      if (r[0] == row) return r[c];
    }
    return "<no row " + row + ">";
  }
};

std::vector<std::string> SplitRow(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  for (std::size_t i = 1; i < line.size(); ++i) {
    if (line[i] == '|') {
      const auto b = cell.find_first_not_of(' ');
      const auto e = cell.find_last_not_of(' ');
      cells.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
      cell.clear();
    } else {
      cell += line[i];
    }
  }
  return cells;
}

// Tables by their "### " title.
std::map<std::string, MdTable> ParseMarkdown(const std::string& text) {
  std::map<std::string, MdTable> tables;
  std::istringstream in(text);
  std::string line, title;
  int table_line = 0;
  while (std::getline(in, line)) {
    if (line.rfind("### ", 0) == 0) {
      title = line.substr(4);
      table_line = 0;
    } else if (!line.empty() && line[0] == '|' && !title.empty()) {
      auto cells = SplitRow(line);
      if (table_line == 0) {
        tables[title].header = cells;
      } else if (table_line > 1) {
        EXPECT_EQ(cells.size(), tables[title].header.size()) << line;
        tables[title].rows.push_back(cells);
      }
      ++table_line;
    }
  }
  return tables;
}

// ---- fixtures -------------------------------------------------------------------------------

QuantityMetrics Q(double std_value, double rms, double p95 = 0.0, std::size_t count = 100) {
  QuantityMetrics q;
  q.stats.count = count;
  q.stats.std = std_value;
  q.stats.rms = rms;
  q.stats.p95 = p95;
  q.p95_abs = p95;
  q.stats.max_abs = 2.0 * p95;
  q.stats.mean = rms / 3.0;
  q.epochs = 100;
  q.availability_pct = static_cast<double>(count);
  return q;
}

MethodMetrics Method(const std::string& name, double scale) {
  MethodMetrics m;
  m.method = name;
  m.reference = "truth";
  m.heading_deg = Q(0.0712 * scale, 0.0234 * scale, 0.15 * scale);
  m.articulation_deg = Q(0.0634 * scale, 0.0311 * scale);
  m.east_m = Q(0.01820 * scale, 0.01700 * scale);
  m.north_m = Q(0.02330 * scale, 0.01300 * scale);
  m.up_m = Q(0.02930 * scale, 0.02900 * scale);
  m.horizontal_m = Q(0.01, 0.02);
  m.position_3d_m = Q(0.01, 0.03, 0.05);
  m.heading_nees.count = 100;
  m.heading_nees.mean = 1.0376 * scale;
  m.heading_nees.inside_95_pct = 94.26;
  m.control_point_nees.dof = 3;
  m.control_point_nees.count = 100;
  m.control_point_nees.mean = 3.5;
  return m;
}

Metrics Fixture() {
  Metrics m;
  m.epochs = 100;
  m.methods = {"clas_only", "proposed", "rtk_reference", "robust"};
  m.vs_truth = {Method("clas_only", 10.0), Method("proposed", 1.0), Method("rtk_reference", 0.5),
                Method("robust", 2.0)};
  m.vs_truth[3].up_m = Q(0, 0, 0, 0);  // never available
  m.vs_reference = {Method("clas_only", 20.0), Method("proposed", 3.0), Method("robust", 4.0)};
  for (auto& r : m.vs_reference) r.reference = "rtk_reference";
  m.inputs.clas[2].count = 100;
  m.inputs.clas[2].fix_pct = 87.5;
  m.inputs.moving_base[4].float_pct = 12.26;
  return m;
}

std::string Fixed(double x, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, x);
  return buf;
}

TEST(Report, StaticTableHasOurStdBesideThePapersWithRatio) {
  const auto tables = ParseMarkdown(SummaryMarkdown(Fixture(), PaperTable::kStatic, "static"));
  ASSERT_EQ(tables.count("Table 1 (static test): standard deviation of the errors against truth"), 1u);
  EXPECT_EQ(tables.count("Table 2 (kinematic test): RMS error against truth"), 0u);
  const MdTable& t = tables.at("Table 1 (static test): standard deviation of the errors against truth");
  ASSERT_EQ(t.rows.size(), 5u);
  // Proposed East: ours 1.820 cm, paper 1.818, ratio 1.00.
  EXPECT_EQ(t.Cell("East cm", "Proposed ours"), "1.820");
  EXPECT_EQ(t.Cell("East cm", "Proposed paper"), "1.818");
  EXPECT_EQ(t.Cell("East cm", "Proposed ratio"), Fixed(1.820 / 1.818, 2));
  // Only CLAS orientation: 10 x 0.0712 = 0.712 deg against 0.112 -> ratio 6.36.
  EXPECT_EQ(t.Cell("Orientation angle deg", "Only CLAS ours"), "0.712");
  EXPECT_EQ(t.Cell("Orientation angle deg", "Only CLAS paper"), "0.112");
  EXPECT_EQ(t.Cell("Orientation angle deg", "Only CLAS ratio"), Fixed(0.712 / 0.112, 2));
  // RTK-GNSS Up: 0.5 x 2.930 cm = 1.465 against 0.566.
  EXPECT_EQ(t.Cell("Up cm", "RTK-GNSS ours"), "1.465");
  EXPECT_EQ(t.Cell("Up cm", "RTK-GNSS paper"), "0.566");
  EXPECT_EQ(t.Cell("Articulation angle deg", "RTK-GNSS paper"), "0.063");
  // A method the paper does not have: an "ours" column only; no data reads n/a.
  EXPECT_EQ(t.Cell("North cm", "robust ours"), Fixed(2.0 * 2.330, 3));
  EXPECT_EQ(t.Cell("Up cm", "robust ours"), "n/a");
  EXPECT_EQ(t.Cell("Up cm", "robust paper"), "<no column robust paper>");
}

TEST(Report, KinematicTablesUseRmsAgainstTruthAndAgainstTheReference) {
  const auto tables = ParseMarkdown(SummaryMarkdown(Fixture(), PaperTable::kKinematic, "figure8"));
  const MdTable& truth = tables.at("Table 2 (kinematic test): RMS error against truth");
  EXPECT_EQ(truth.Cell("Orientation angle deg", "Proposed ours"), "0.023");  // 0.0234 rounded
  EXPECT_EQ(truth.Cell("Orientation angle deg", "Proposed paper"), "0.021");
  EXPECT_EQ(truth.Cell("Orientation angle deg", "Proposed ratio"), Fixed(0.0234 / 0.021, 2));
  EXPECT_EQ(truth.Cell("North cm", "Only CLAS ours"), "13.000");
  EXPECT_EQ(truth.Cell("North cm", "Only CLAS paper"), "3.631");
  EXPECT_EQ(truth.Cell("Up cm", "RTK-GNSS paper"), "-");  // Table 2 has no RTK-GNSS column
  EXPECT_EQ(truth.Cell("Up cm", "RTK-GNSS ratio"), "-");
  const MdTable& ref = tables.at("Table 2 (kinematic test): RMS error against rtk_reference (the paper's procedure)");
  EXPECT_EQ(ref.Cell("Articulation angle deg", "Proposed ours"), Fixed(3.0 * 0.0311, 3));
  EXPECT_EQ(ref.Cell("Articulation angle deg", "Proposed paper"), "0.027");
  EXPECT_EQ(ref.Cell("East cm", "Only CLAS ours"), Fixed(20.0 * 1.7, 3));
  EXPECT_EQ(ref.Cell("East cm", "RTK-GNSS ours"), "<no column RTK-GNSS ours>");
}

TEST(Report, CompactAndInputTables) {
  const auto tables = ParseMarkdown(SummaryMarkdown(Fixture(), PaperTable::kKinematic, "figure8"));
  const MdTable& c = tables.at("Availability, 95th percentile, max |error| and NEES (against truth)");
  ASSERT_EQ(c.rows.size(), 4u * 7u);
  // Rows are (method, quantity); proposed orientation is the 8th row.
  const auto& row = c.rows[7];
  EXPECT_EQ(row[0], "proposed");
  EXPECT_EQ(row[1], "Orientation deg");
  EXPECT_EQ(row[2], "100.0");
  EXPECT_EQ(row[3], "0.150");
  EXPECT_EQ(row[4], "0.300");
  EXPECT_EQ(row[5], "1.038");
  EXPECT_EQ(row[7], "94.3");
  EXPECT_EQ(c.rows[13][1], "3-D cm");
  EXPECT_EQ(c.rows[13][3], "5.000");
  EXPECT_EQ(c.rows[13][6], "3");
  const MdTable& in = tables.at("Input solution status");
  EXPECT_EQ(in.Cell("CLAS antenna 3", "fix %"), "87.5");
  EXPECT_EQ(in.Cell("Moving base 2-4", "float %"), "12.3");
}

TEST(Report, PlainTextCarriesTheSameFigures) {
  const std::string text = SummaryText(Fixture(), PaperTable::kStatic, "static");
  EXPECT_NE(text.find("Table 1 (static test)"), std::string::npos);
  std::istringstream in(text);
  std::string line;
  bool found = false;
  while (std::getline(in, line)) {
    if (line.rfind("East cm", 0) == 0) {
      found = true;
      EXPECT_NE(line.find("1.820"), std::string::npos) << line;
      EXPECT_NE(line.find("1.818"), std::string::npos) << line;
      break;
    }
  }
  EXPECT_TRUE(found);
}

TEST(Report, MetricsJsonParsesBackWithExactNumbersAndStableKeys) {
  Metrics m = Fixture();
  m.vs_truth[1].east_m.stats.rms = 0.1 + 0.2;  // not a short decimal
  m.vs_truth[1].east_m.stats.mean = std::numeric_limits<double>::quiet_NaN();
  // Read back with the bench's one parser (nlohmann), keys in file order.
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(MetricsJson(m));
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j["epochs"].get<double>(), 100.0);
  EXPECT_TRUE(j["epochs"].is_number_integer());
  ASSERT_EQ(j["methods"].size(), 4u);
  EXPECT_EQ(j["methods"][3].get<std::string>(), "robust");
  const auto& proposed = j["vs_truth"][1];
  EXPECT_EQ(proposed["method"].get<std::string>(), "proposed");
  EXPECT_EQ(proposed["east_m"]["rms"].get<double>(), 0.1 + 0.2);
  EXPECT_TRUE(proposed["east_m"]["mean"].is_null());
  EXPECT_EQ(proposed["heading_deg"]["std"].get<double>(), 0.0712);
  EXPECT_EQ(proposed["heading_nees"]["mean"].get<double>(), 1.0376);
  EXPECT_EQ(proposed["control_point_nees"]["dof"].get<double>(), 3.0);
  EXPECT_EQ(j["vs_reference"][2]["reference"].get<std::string>(), "rtk_reference");
  EXPECT_EQ(j["vs_reference"][2]["up_m"]["rms"].get<double>(), 4.0 * 0.029);
  EXPECT_EQ(j["inputs"]["clas"][2]["fix_pct"].get<double>(), 87.5);
  EXPECT_EQ(j["inputs"]["moving_base"][4]["pair"].get<std::string>(), "2-4");
  EXPECT_EQ(j["inputs"]["moving_base"][4]["float_pct"].get<double>(), 12.26);
  std::vector<std::string> keys;
  for (const auto& item : proposed.items()) keys.push_back(item.key());
  const std::vector<std::string> expected = {"method", "reference", "heading_deg", "articulation_deg", "east_m",
                                             "north_m", "up_m", "horizontal_m", "position_3d_m", "heading_nees",
                                             "articulation_nees", "control_point_nees", "factor_reasons",
                                             "degraded_epochs"};
  EXPECT_EQ(keys, expected);
  EXPECT_EQ(proposed["factor_reasons"]["sigma_floor"].get<double>(), 0.0);  // one count per reason
  // Stable: an equal Metrics built independently gives the same bytes.
  Metrics again = Fixture();
  again.vs_truth[1].east_m.stats.rms = 0.1 + 0.2;
  again.vs_truth[1].east_m.stats.mean = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(MetricsJson(again), MetricsJson(m));
  // The layout the exact-tier hashes depend on: two-space indent, integers and short decimals as
  // FormatDouble writes them ("100", not "100.0").
  const std::string text = MetricsJson(m);
  EXPECT_EQ(text.rfind("{\n  \"epochs\": 100,\n  \"methods\": [\n    \"", 0), 0u) << text.substr(0, 80);
  EXPECT_NE(text.find("\"fix_pct\": 87.5,"), std::string::npos);
}

TEST(Report, PaperFiguresAndLabels) {
  EXPECT_EQ(PaperLabel("proposed"), "Proposed");
  EXPECT_EQ(PaperLabel("rtk_reference"), "RTK-GNSS");
  EXPECT_EQ(PaperLabel("mine"), "");
  EXPECT_EQ(PaperValue(PaperTable::kStatic, "clas_only", PaperRow::kUpCm), 2.931);
  EXPECT_EQ(PaperValue(PaperTable::kKinematic, "clas_only", PaperRow::kArticulationDeg), 1.029);
  EXPECT_FALSE(PaperValue(PaperTable::kKinematic, "rtk_reference", PaperRow::kEastCm).has_value());
  PaperTable t;
  EXPECT_TRUE(ParsePaperTable("kinematic", &t));
  EXPECT_EQ(t, PaperTable::kKinematic);
  EXPECT_FALSE(ParsePaperTable("dynamic", &t));
}

}  // namespace
}  // namespace adt::eval
