// One self-contained page for a results directory: `report.html` beside the files it shows, to be
// opened in any browser without a network (no CDN, no external file: figures are inlined as
// base64 PNG, the few lines of table sorting and filtering are inline script).
//
// What it shows depends on what the directory holds, so one writer serves runs, sweep merges,
// studies and regression suites:
//   summary.md / report.md  rendered (headings, paragraphs, lists, pipe tables -> sortable tables)
//   metrics.json, faults.json  every number as a filterable key/value table
//   summary.csv             the per-combination table of a merged sweep
//   junit.xml               the verdict of every regression criterion
//   plots/*.png, figures/*.png  every figure
//   resolved_scenario.yaml, run.json, sweep_manifest.yaml  folded at the end
//
// Usage:
//   adt::eval::HtmlReportSummary s = adt::eval::WriteHtmlReport("results/figure8");
//   std::printf("%s\n", s.BriefReport().c_str());
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace adt::eval {

struct HtmlReportOptions {
  // Rows kept per table (a 1e5-run sweep would otherwise make a page no browser opens); the page
  // says when rows were left out.
  std::size_t max_table_rows = 5000;
  // Figures larger than this are linked instead of inlined.
  std::uintmax_t max_inline_image_bytes = 16u << 20;
  std::string title;  // empty: from run.json / the manifest / the directory name
  // Set by a run writing its own report just before run.json (so the missing marker is expected).
  bool run_finishing = false;

  bool IsValid(std::string* why) const;
};

struct HtmlReportSummary {
  std::string path;  // the report written
  std::size_t tables = 0;
  std::size_t figures = 0;
  std::size_t bytes = 0;
  std::string BriefReport() const;
};

// Writes `<dir>/report.html` atomically from what the directory holds. Throws InputError when
// `dir` is not a directory or holds nothing a bench command writes (one sentence naming it), and
// InputError naming file and reason when metrics.json or faults.json does not parse.
HtmlReportSummary WriteHtmlReport(const std::string& dir, const HtmlReportOptions& options = {});

// The Markdown subset the bench writes (ATX headings, paragraphs, '-' lists, pipe tables,
// fenced code, `code` and **bold**) as HTML; everything else is escaped text. Exposed for tests.
std::string MarkdownToHtml(std::string_view markdown);

// Text with &, <, >, " and ' escaped for HTML element content and attribute values.
std::string EscapeHtml(std::string_view text);

// RFC 4648 base64 of bytes.
std::string Base64(std::string_view bytes);

}  // namespace adt::eval
