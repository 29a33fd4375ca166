#include "bench/eval/html_report.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"
#include "test/support/test_files.h"

namespace adt::eval {
namespace {

namespace fs = std::filesystem;

void Write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

// The smallest valid PNG: 1x1, one red pixel.
const std::string kPng = std::string(
    "\x89\x50\x4e\x47\x0d\x0a\x1a\x0a\x00\x00\x00\x0d\x49\x48\x44\x52\x00\x00\x00\x01\x00\x00\x00\x01"
    "\x08\x02\x00\x00\x00\x90\x77\x53\xde\x00\x00\x00\x0c\x49\x44\x41\x54\x78\x9c\x63\xf8\xcf\xc0\x00"
    "\x00\x03\x01\x01\x00\xc9\xfe\x92\xef\x00\x00\x00\x00\x49\x45\x4e\x44\xae\x42\x60\x82",
    69);

TEST(HtmlReport, Base64MatchesTheRfc4648Vectors) {
  EXPECT_EQ(Base64(""), "");
  EXPECT_EQ(Base64("f"), "Zg==");
  EXPECT_EQ(Base64("fo"), "Zm8=");
  EXPECT_EQ(Base64("foo"), "Zm9v");
  EXPECT_EQ(Base64("foob"), "Zm9vYg==");
  EXPECT_EQ(Base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(Base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(Base64(std::string("\xff\x00\xfe", 3)), "/wD+");
}

TEST(HtmlReport, MarkdownTablesHeadingsListsAndCodeBecomeHtml) {
  const std::string html = MarkdownToHtml(
      "# Title\n\nSome **bold** and `code`.\n\n| a | b |\n|---|--:|\n| x | 1.5 |\n| y | 2 |\n\n- one\n- two\n\n"
      "```\nraw <text>\n```\n");
  EXPECT_NE(html.find("<h2>Title</h2>"), std::string::npos) << html;
  EXPECT_NE(html.find("<strong>bold</strong>"), std::string::npos);
  EXPECT_NE(html.find("<code>code</code>"), std::string::npos);
  EXPECT_NE(html.find("<table class=\"sortable\"><thead><tr><th>a</th><th>b</th></tr>"), std::string::npos);
  EXPECT_NE(html.find("<tr><td>x</td><td>1.5</td></tr>"), std::string::npos);
  EXPECT_NE(html.find("<tr><td>y</td><td>2</td></tr>"), std::string::npos);
  EXPECT_NE(html.find("<li>one</li>\n<li>two</li>"), std::string::npos);
  EXPECT_NE(html.find("<pre>raw &lt;text&gt;\n</pre>"), std::string::npos);
}

TEST(HtmlReport, TextFromFilesIsEscapedNotInterpreted) {
  const std::string html = MarkdownToHtml("| name |\n|---|\n| <script>alert(1)</script> |\n");
  EXPECT_EQ(html.find("<script>"), std::string::npos) << html;
  EXPECT_NE(html.find("&lt;script&gt;alert(1)&lt;/script&gt;"), std::string::npos);
  EXPECT_EQ(EscapeHtml("a&b\"'<>"), "a&amp;b&quot;&#39;&lt;&gt;");
}

TEST(HtmlReport, RunDirectoryGivesEveryMetricEveryFigureAndTheInputs) {
  const fs::path dir = test::FreshTempDir("html_report_run");
  Write(dir / "run.json", "{\"status\": \"complete\", \"scenario\": \"demo\"}\n");
  Write(dir / "summary.md", "# Run demo\n\n| Quantity | ours |\n|---|---|\n| Heading deg | 0.125 |\n");
  Write(dir / "metrics.json", "{\"truth\": {\"proposed\": {\"heading_deg\": {\"rms\": 0.0123456789, \"n\": 600}}}}\n");
  Write(dir / "resolved_scenario.yaml", "name: demo\nseed: 7\n");
  Write(dir / "plots" / "errors.png", kPng);
  const HtmlReportSummary s = WriteHtmlReport(dir.string());
  EXPECT_EQ(s.path, (dir / "report.html").string());
  EXPECT_EQ(s.figures, 1u);
  EXPECT_EQ(s.tables, 2u);  // the summary table and the metrics table
  const std::string html = test::ReadFileText(s.path);
  EXPECT_EQ(html.size(), s.bytes);
  EXPECT_NE(html.find("<title>Run demo</title>"), std::string::npos);
  EXPECT_NE(html.find("<td>truth.proposed.heading_deg.rms</td><td>0.0123457</td>"), std::string::npos);
  EXPECT_NE(html.find("<td>truth.proposed.heading_deg.n</td><td>600</td>"), std::string::npos);
  EXPECT_NE(html.find("src=\"data:image/png;base64," + Base64(kPng) + "\""), std::string::npos);
  EXPECT_NE(html.find("seed: 7"), std::string::npos);
  // Self-contained: no reference to anything outside the page.
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_EQ(html.find("src=\"plots/"), std::string::npos);
  EXPECT_EQ(html.find("no run.json"), std::string::npos);
}

TEST(HtmlReport, UnfinishedRunIsSaidToBeUnfinished) {
  const fs::path dir = test::FreshTempDir("html_report_unfinished");
  Write(dir / "summary.md", "# Run demo\n");
  const std::string html = test::ReadFileText(WriteHtmlReport(dir.string()).path);
  EXPECT_NE(html.find("has no run.json"), std::string::npos);
}

TEST(HtmlReport, RegressionVerdictsMarkFailuresAndErrors) {
  const fs::path dir = test::FreshTempDir("html_report_regress");
  Write(dir / "junit.xml",
        "<?xml version=\"1.0\"?>\n<testsuites><testsuite name=\"s\">\n"
        "<testcase classname=\"figure8\" name=\"heading &lt; 0.2\" time=\"1.5\"/>\n"
        "<testcase classname=\"figure8\" name=\"up\" time=\"1.5\"><failure message=\"3.1 &gt; 2.9\" "
        "type=\"band\">body</failure></testcase>\n"
        "<testcase classname=\"blowup\" name=\"run\" time=\"0.2\"><error message=\"physics\"/></testcase>\n"
        "</testsuite></testsuites>\n");
  const std::string html = test::ReadFileText(WriteHtmlReport(dir.string()).path);
  EXPECT_NE(html.find("3 criteria, 2 not passed."), std::string::npos) << html;
  EXPECT_NE(html.find("<tr><td>figure8</td><td>heading &lt; 0.2</td><td>pass</td><td>1.5</td>"), std::string::npos);
  EXPECT_NE(html.find("<tr class=\"fail\"><td>figure8</td><td>up</td><td>fail</td><td>1.5</td><td>3.1 &gt; 2.9</td>"),
            std::string::npos);
  EXPECT_NE(html.find("<tr class=\"error\"><td>blowup</td><td>run</td><td>error</td>"), std::string::npos);
}

TEST(HtmlReport, MergedSweepShowsEveryRunAndCapsHugeTables) {
  const fs::path dir = test::FreshTempDir("html_report_sweep");
  std::string csv = "index,seed,status,truth.proposed.heading_deg.rms\n";
  for (int i = 0; i < 12; ++i) csv += std::to_string(i) + "," + std::to_string(100 + i) + ",ok,0." + std::to_string(i + 1) + "\n";
  Write(dir / "summary.csv", csv);
  HtmlReportOptions options;
  options.max_table_rows = 10;
  const std::string html = test::ReadFileText(WriteHtmlReport(dir.string(), options).path);
  EXPECT_NE(html.find("<td>9</td><td>109</td><td>ok</td><td>0.10</td>"), std::string::npos) << html;
  EXPECT_EQ(html.find("<td>10</td><td>110</td>"), std::string::npos);
  EXPECT_NE(html.find("2 more rows are in the file"), std::string::npos);
}

// The page keeps max_table_rows of each table and counts the rest without holding them: a table
// after a capped one is whole, a quoted cell with a line break is one record, and a CSV row
// count is records, not lines.
TEST(HtmlReport, CappedTablesCountTheRestAndKeepWhatFollows) {
  const fs::path dir = test::FreshTempDir("html_report_capped");
  std::string md = "# Sweep s\n\n| index | v |\n|---|---|\n";
  for (int i = 0; i < 25; ++i) md += "| " + std::to_string(i) + " | x |\n";
  md += "\n## Mean\n\n| p | mean |\n|---|---|\n| a | 1.5 |\n| b | 2.5 |\n\n- done\n";
  Write(dir / "summary.md", md);
  std::string csv = "index,note\n0,\"two\nlines\"\n";
  for (int i = 1; i < 8; ++i) csv += std::to_string(i) + ",n" + std::to_string(i) + "\n";
  Write(dir / "summary.csv", csv);
  HtmlReportOptions options;
  options.max_table_rows = 5;
  const std::string html = test::ReadFileText(WriteHtmlReport(dir.string(), options).path);
  EXPECT_NE(html.find("<td>4</td><td>x</td>"), std::string::npos) << html;
  EXPECT_EQ(html.find("<td>5</td><td>x</td>"), std::string::npos);
  EXPECT_NE(html.find("20 more rows are in the file"), std::string::npos) << html;
  EXPECT_NE(html.find("<td>b</td><td>2.5</td>"), std::string::npos) << html;
  EXPECT_NE(html.find("<li>done</li>"), std::string::npos);
  EXPECT_NE(html.find("<td>4</td><td>n4</td>"), std::string::npos) << html;
  EXPECT_EQ(html.find("<td>5</td><td>n5</td>"), std::string::npos);
  EXPECT_NE(html.find("3 more rows are in the file"), std::string::npos) << html;
  // Truncated inside a quoted cell past the page's rows: an error naming that record's line.
  Write(dir / "summary.csv", csv + "8,\"cut off\n");
  try {
    WriteHtmlReport(dir.string(), options);
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("summary.csv:11: unclosed quote"), std::string::npos) << e.what();
  }
}

TEST(HtmlReport, BadDirectoriesAndFilesAreInputErrors) {
  const fs::path empty = test::FreshTempDir("html_report_empty");
  EXPECT_THROW(WriteHtmlReport(empty.string()), InputError);
  EXPECT_FALSE(fs::exists(empty / "report.html"));
  EXPECT_THROW(WriteHtmlReport((empty / "missing").string()), InputError);
  Write(empty / "file.txt", "x");
  EXPECT_THROW(WriteHtmlReport((empty / "file.txt").string()), InputError);

  const fs::path bad = test::FreshTempDir("html_report_bad_json");
  Write(bad / "metrics.json", "{\"a\": 1,");
  try {
    WriteHtmlReport(bad.string());
    FAIL() << "a truncated metrics.json was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("metrics.json: not valid JSON"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(bad / "report.html"));
  HtmlReportOptions options;
  options.max_table_rows = 0;
  EXPECT_THROW(WriteHtmlReport(bad.string(), options), InputError);
}

}  // namespace
}  // namespace adt::eval
