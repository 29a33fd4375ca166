// Report writers: `metrics.json` (everything in Metrics, machine-readable) and `summary.md` /
// stdout text (for people) laid out like the paper's tables, our figures beside the paper's with
// the ratio ours/paper.
//
// Which paper table applies is the caller's choice (the scenario knows whether the truck moved):
//  - PaperTable::kStatic    -> Table 1, standard deviation of the errors against truth (for a
//    standing truck this equals the std of the estimates, which is what the paper reported);
//  - PaperTable::kKinematic -> Table 2, RMS error against truth, and a second Table 2 against the
//    rtk_reference method when it ran (the paper's own procedure: it had no truth while driving).
// Rows: Orientation angle deg, Articulation angle deg, East cm, North cm, Up cm (control point).
// Columns: per method "<label> ours", and for methods the paper reported (clas_only -> Only CLAS,
// proposed -> Proposed, rtk_reference -> RTK-GNSS) also "<label> paper" and "ratio". Further
// methods get an "ours" column only. Cells without data read "n/a", cells without a paper figure
// "-". Figures are printed with three decimals (as in the paper), ratios with two.
// A compact table follows with availability, p95, max |error| and NEES, then the input fix rates.
//
// metrics.json: keys in a fixed order (struct order), numbers in shortest round-trip form,
// non-finite numbers as null. No dependency: the writer is hand-written.
//
// Usage:
//   eval::WriteMetricsJson(dir + "/metrics.json", metrics);
//   eval::WriteSummaryMarkdown(dir + "/summary.md", metrics, eval::PaperTable::kKinematic, "figure8");
//   std::fputs(eval::SummaryText(metrics, eval::PaperTable::kKinematic, "figure8").c_str(), stdout);
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "bench/eval/metrics.h"

namespace adt::eval {

enum class PaperTable { kStatic, kKinematic };
std::string_view ToString(PaperTable table);  // "static" / "kinematic"
bool ParsePaperTable(std::string_view text, PaperTable* table);

enum class PaperRow { kOrientationDeg = 0, kArticulationDeg, kEastCm, kNorthCm, kUpCm };
inline constexpr int kNumPaperRows = 5;
std::string_view RowLabel(PaperRow row);  // "Orientation angle deg", ..., "Up cm"

// The paper's label of a method ("Only CLAS", "Proposed", "RTK-GNSS"), empty for other methods.
std::string_view PaperLabel(std::string_view method);
// The paper's figure for (table, method, row): Table 1 std or Table 2 RMS, in deg or cm.
// Empty when the paper has none (other methods, RTK-GNSS in Table 2).
std::optional<double> PaperValue(PaperTable table, std::string_view method, PaperRow row);
// Our figure for the same cell (std for kStatic, RMS for kKinematic; deg or cm). Empty if the
// quantity never was available.
std::optional<double> OurValue(const MethodMetrics& m, PaperTable table, PaperRow row);

std::string MetricsJson(const Metrics& metrics);
void WriteMetricsJson(const std::string& path, const Metrics& metrics);

// Markdown summary (tables with `|` cells, one header separator line per table).
std::string SummaryMarkdown(const Metrics& metrics, PaperTable table, std::string_view run_name);
void WriteSummaryMarkdown(const std::string& path, const Metrics& metrics, PaperTable table,
                          std::string_view run_name);
// The same content as aligned plain text for a terminal.
std::string SummaryText(const Metrics& metrics, PaperTable table, std::string_view run_name);

}  // namespace adt::eval
