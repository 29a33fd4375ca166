// report.html of a real run, opened in headless Chromium (Debian's `chromium`; tools/bootstrap.sh
// installs it): the page loads without a console message, renders to a non-blank screenshot,
// its tables hold the numbers of metrics.json, and its sorting and filtering work in the browser.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <unistd.h>

#include "bench/pipeline.h"
#include "bench/scenario.h"
#include "render/image.h"
#include "test/support/test_files.h"

namespace adt::bench {
namespace {

namespace fs = std::filesystem;

std::string ChromiumPath() {
  const char* env = std::getenv("ADT_CHROMIUM");
  return env != nullptr ? env : "/usr/bin/chromium";
}

struct BrowserRun {
  int status = -1;
  std::string dom;  // --dump-dom output
  std::string log;  // stderr, with console messages as "INFO:CONSOLE"
};

// One headless Chromium run on a local file: the DOM after load (or a screenshot to `png`).
BrowserRun OpenInChromium(const fs::path& page, const fs::path& scratch, const std::string& png = {}) {
  static int count = 0;
  const fs::path profile = scratch / ("profile" + std::to_string(++count));
  const fs::path dom = scratch / ("dom" + std::to_string(count) + ".html");
  const fs::path log = scratch / ("log" + std::to_string(count) + ".txt");
  std::string cmd = "timeout 120 '" + ChromiumPath() +
                    "' --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
                    "--disable-background-networking --disable-component-update --disable-sync "
                    "--enable-logging=stderr --v=0 --window-size=1300,2000 --user-data-dir='" +
                    profile.string() + "' ";
  cmd += png.empty() ? "--dump-dom " : "--screenshot='" + png + "' ";
  cmd += "'file://" + fs::absolute(page).string() + "' > '" + dom.string() + "' 2> '" + log.string() + "'";
  BrowserRun r;
  r.status = std::system(cmd.c_str());
  r.dom = test::ReadFileText(dom.string());
  r.log = test::ReadFileText(log.string());
  return r;
}

// Console messages (errors, warnings, logs) the page produced.
std::vector<std::string> ConsoleMessages(const std::string& log) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while ((pos = log.find("INFO:CONSOLE", pos)) != std::string::npos) {
    const auto end = log.find('\n', pos);
    out.push_back(log.substr(pos, end - pos));
    pos = end;
  }
  return out;
}

class HtmlReportBrowser : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ASSERT_TRUE(fs::exists(ChromiumPath())) << ChromiumPath() << " is missing: tools/bootstrap.sh install chromium";
    // One directory per test process: ctest runs these in parallel processes.
    dir_ = new fs::path(test::FreshTempDir("html_report_browser_" + std::to_string(::getpid())));
    const Scenario s =
        LoadScenarioFile(std::string(ADT_SOURCE_DIR) + "/scenarios/figure8.yaml", {"duration_sec=10", "gnss.rate_hz=10"});
    RunConfig config;
    config.out_dir = (*dir_ / "run").string();
    config.html_report = true;
    RunScenario(s, config);
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(*dir_, ec);
    delete dir_;
  }
  static fs::path* dir_;
};
fs::path* HtmlReportBrowser::dir_ = nullptr;

TEST_F(HtmlReportBrowser, ConsoleMessagesAreDetected) {
  // The detector itself: a page that logs must be caught, or the test below proves nothing.
  const fs::path bad = *dir_ / "bad.html";
  std::ofstream(bad) << "<html><body><script>console.error('planted'); notDefined();</script></body></html>";
  const BrowserRun r = OpenInChromium(bad, *dir_);
  ASSERT_EQ(r.status, 0) << r.log;
  EXPECT_EQ(ConsoleMessages(r.log).size(), 2u) << r.log;
}

TEST_F(HtmlReportBrowser, LoadsCleanlyAndHoldsTheNumbersOfMetricsJson) {
  const fs::path page = *dir_ / "run" / "report.html";
  ASSERT_TRUE(fs::exists(page));
  const BrowserRun r = OpenInChromium(page, *dir_);
  ASSERT_EQ(r.status, 0) << r.log;
  EXPECT_TRUE(ConsoleMessages(r.log).empty()) << r.log;
  ASSERT_NE(r.dom.find("<h1>Run figure8</h1>"), std::string::npos);

  // Every numeric leaf of metrics.json, by its dotted path, must be a row of the metrics table.
  const auto metrics = nlohmann::json::parse(test::ReadFileText((*dir_ / "run" / "metrics.json").string()));
  std::size_t checked = 0;
  const nlohmann::json flat = metrics.flatten();  // items() does not extend a temporary's life
  for (const auto& [pointer, value] : flat.items()) {
    if (!value.is_number()) continue;
    std::string key;
    for (std::size_t i = 1; i < pointer.size(); ++i) {
      const char c = pointer[i];
      if (c != '/') {
        key += c;
        continue;
      }
      const auto next = pointer.find('/', i + 1);
      const std::string part = pointer.substr(i + 1, next == std::string::npos ? std::string::npos : next - i - 1);
      const bool index = !part.empty() && part.find_first_not_of("0123456789") == std::string::npos;
      key += index ? "[" + part + "]" : "." + part;
      i += part.size();
    }
    char text[40];
    std::snprintf(text, sizeof(text), "%.6g", value.get<double>());
    ASSERT_NE(r.dom.find("<td>" + key + "</td><td>" + text + "</td>"), std::string::npos) << key << " = " << text;
    ++checked;
  }
  EXPECT_GT(checked, 100u) << "metrics.json has fewer numbers than a run writes";
}

TEST_F(HtmlReportBrowser, ScreenshotIsNotBlank) {
  const fs::path png = *dir_ / "shot.png";
  const BrowserRun r = OpenInChromium(*dir_ / "run" / "report.html", *dir_, png.string());
  ASSERT_EQ(r.status, 0) << r.log;
  const render::Image img = render::ReadPng(png.string());
  ASSERT_EQ(img.width, 1300);
  std::size_t ink = 0;
  for (const auto& p : img.pixels) ink += (p.r < 200 || p.g < 200 || p.b < 200);
  // Text, table borders and figures: several percent of the first screen is not background.
  EXPECT_GT(static_cast<double>(ink) / img.pixels.size(), 0.02);
}

TEST_F(HtmlReportBrowser, HeadersSortNumericallyAndTheFilterHidesRows) {
  // The page as written plus a probe that clicks and types as a person would, then records
  // what it sees in the DOM.
  std::string html = test::ReadFileText((*dir_ / "run" / "report.html").string());
  const std::string probe = R"(<script>
document.addEventListener('DOMContentLoaded', () => {
  const table = document.getElementById('metrics-table');
  table.tHead.rows[0].cells[1].click();
  const values = Array.from(table.tBodies[0].rows).map(r => parseFloat(r.cells[1].textContent)).filter(v => !isNaN(v));
  let sorted = values.length > 10;
  for (let i = 1; i < values.length; ++i) sorted = sorted && values[i - 1] <= values[i];
  document.body.dataset.sorted = sorted ? 'ascending' : 'no';
  const input = document.querySelector('input.filter[data-table=metrics-table]');
  input.value = 'heading_deg.rms';
  input.dispatchEvent(new Event('input'));
  const shown = Array.from(table.tBodies[0].rows).filter(r => r.style.display !== 'none');
  const ok = shown.length > 0 && shown.length < table.tBodies[0].rows.length &&
             shown.every(r => r.textContent.includes('heading_deg.rms'));
  document.body.dataset.filter = ok ? 'shown-' + shown.length : 'broken';
});
</script></body>)";
  const auto at = html.rfind("</body>");
  ASSERT_NE(at, std::string::npos);
  html.replace(at, 7, probe);
  const fs::path page = *dir_ / "run" / "probe.html";
  std::ofstream(page) << html;
  const BrowserRun r = OpenInChromium(page, *dir_);
  ASSERT_EQ(r.status, 0) << r.log;
  EXPECT_TRUE(ConsoleMessages(r.log).empty()) << r.log;
  EXPECT_NE(r.dom.find("data-sorted=\"ascending\""), std::string::npos);
  EXPECT_NE(r.dom.find("data-filter=\"shown-"), std::string::npos) << "filter broken";
}

}  // namespace
}  // namespace adt::bench
