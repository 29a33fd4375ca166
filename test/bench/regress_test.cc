#include "bench/regress.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "core/error.h"
#include "test/support/test_files.h"

#if defined(__SANITIZE_ADDRESS__)
#define ADT_TEST_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ADT_TEST_UNDER_ASAN 1
#endif
#endif
#ifndef ADT_TEST_UNDER_ASAN
#define ADT_TEST_UNDER_ASAN 0
#endif

namespace adt::bench {
namespace {

namespace fs = std::filesystem;

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

class RegressTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("adt_regress_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    Write("base.yaml", "name: b\nduration_sec: 10\nroute: {kind: circle}\noutput: {plots: false}\n");
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  std::string Read(const std::string& name) { return test::ReadFileText((dir_ / name).string()); }
  RegressArgs Args(const std::string& suite) {
    RegressArgs a;
    a.suite_file = (dir_ / suite).string();
    a.out_dir = (dir_ / "out").string();
    return a;
  }
  RegressArgs Update(const std::string& suite) {
    RegressArgs a = Args(suite);
    a.update_golden = true;
    a.yes = true;
    return a;
  }
  // A suite with a statistical band over `seeds` seeds and a hard bound.
  void BandSuite(int seeds, const std::string& bound = "max: 10") {
    Write("suite.yaml", "name: t\ngolden: golden.yaml\nseeds: " + std::to_string(seeds) +
                            "\ncases:\n  - name: c\n    scenario: base.yaml\n    checks:\n"
                            "      - {metric: truth.proposed.heading_deg.rms, golden: {rel_tol: 0.03}}\n"
                            "      - {metric: truth.proposed.heading_deg.rms, " + bound + "}\n");
  }
  fs::path dir_;
};

TEST_F(RegressTest, BoundsPassAndFailWithJUnitTypeAndBody) {
  Write("suite.yaml",
        "name: t\ngolden: golden.yaml\ncases:\n  - name: c\n    scenario: base.yaml\n    checks:\n"
        "      - {metric: epochs, min: 201}\n      - {metric: epochs, max: 200}\n"
        "    expect:\n      - {metric: epochs, min: 10000, what: \"a long run\"}\n");
  EXPECT_EQ(CommandRegress(Update("suite.yaml"), nullptr), 1);  // refused: a hard bound fails
  EXPECT_FALSE(fs::exists(dir_ / "golden.yaml"));
  Write("golden.yaml", "suite: t\ncases: {}\n");
  EXPECT_EQ(CommandRegress(Args("suite.yaml"), nullptr), 1);
  const std::string xml = Read("out/junit.xml");
  EXPECT_NE(xml.find("name=\"epochs &gt;= 201\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("name=\"a long run (epochs &gt;= 10000)\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("<failure type=\"bound\" message=\"measured worst 201 (seed 1), expected &lt;= 200\">"),
            std::string::npos)
      << xml;
  EXPECT_NE(xml.find("test: on every seed (1)"), std::string::npos) << xml;  // the failure body
}

TEST_F(RegressTest, JUnitIsWellFormedAndCountsMatch) {
  BandSuite(2);
  ASSERT_EQ(CommandRegress(Update("suite.yaml"), nullptr), 0);
  ASSERT_EQ(CommandRegress(Args("suite.yaml"), nullptr), 0);
  const std::string xml = Read("out/junit.xml");
  // JUnit schema: testsuites > testsuite > testcase (classname, name, time); counts agree.
  EXPECT_EQ(xml.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites ", 0), 0u) << xml;
  const std::size_t cases = Count(xml, "<testcase ");
  EXPECT_EQ(cases, Count(xml, "</testcase>"));
  EXPECT_EQ(Count(xml, "<testsuite "), 1u);
  EXPECT_EQ(Count(xml, "</testsuite>"), 1u);
  EXPECT_EQ(Count(xml, "</testsuites>"), 1u);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(xml, m, std::regex("<testsuite name=\"t\" tests=\"(\\d+)\" failures=\"(\\d+)\" "
                                                   "errors=\"(\\d+)\" skipped=\"(\\d+)\" time=\"[0-9.]+\">")))
      << xml;
  EXPECT_EQ(std::stoul(m[1]), cases);
  EXPECT_EQ(std::stoul(m[2]), Count(xml, "<failure "));
  EXPECT_EQ(std::stoul(m[3]), Count(xml, "<error "));
  const std::regex testcase("<testcase classname=\"[^\"<>]+\" name=\"[^\"<>]+\" time=\"[0-9]+\\.[0-9]{3}\">");
  EXPECT_EQ(static_cast<std::size_t>(std::distance(std::sregex_iterator(xml.begin(), xml.end(), testcase),
                                                   std::sregex_iterator())),
            cases);
  // Three testcases: the runs, the exact hashes, the band; the band names its test and power.
  EXPECT_EQ(cases, 4u) << xml;
  EXPECT_NE(xml.find("paired t (same seeds), one-sided"), std::string::npos) << xml;
  EXPECT_NE(xml.find("power vs 10 % worse"), std::string::npos) << xml;
}

TEST_F(RegressTest, UpdateShowsTheDiffFirstAndWritesOnlyWithYes) {
  BandSuite(2);
  RegressArgs show = Args("suite.yaml");
  show.update_golden = true;
  testing::internal::CaptureStdout();
  EXPECT_EQ(CommandRegress(show, nullptr), 0);
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_NE(out.find("c truth.proposed.heading_deg.rms: new, mean"), std::string::npos) << out;
  EXPECT_NE(out.find("run again with --update-golden --yes"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir_ / "golden.yaml"));
  EXPECT_EQ(CommandRegress(Update("suite.yaml"), nullptr), 0);
  EXPECT_TRUE(fs::exists(dir_ / "golden.yaml"));
  EXPECT_EQ(CommandRegress(Args("suite.yaml"), nullptr), 0);
}

TEST_F(RegressTest, UpdateIsRefusedWhileAHardBoundFails) {
  BandSuite(2);
  ASSERT_EQ(CommandRegress(Update("suite.yaml"), nullptr), 0);
  const std::string before = Read("golden.yaml");
  BandSuite(2, "max: 0.0001");
  RegressArgs a = Update("suite.yaml");
  a.overrides = {"gnss.moving_base.fixed_sigma_h_m=0.02"};  // also moves the band
  EXPECT_EQ(CommandRegress(a, nullptr), 1);
  EXPECT_EQ(Read("golden.yaml"), before);
}

TEST_F(RegressTest, DryRunWritesNothing) {
  BandSuite(2);
  ASSERT_EQ(CommandRegress(Update("suite.yaml"), nullptr), 0);
  fs::remove_all(dir_ / "out");
  const std::string before = Read("golden.yaml");
  RegressArgs a = Args("suite.yaml");
  a.dry_run = true;
  a.overrides = {"gnss.moving_base.fixed_sigma_h_m=0.02"};
  testing::internal::CaptureStdout();
  EXPECT_EQ(CommandRegress(a, nullptr), 0);
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_NE(out.find("c truth.proposed.heading_deg.rms: mean "), std::string::npos) << out;
  EXPECT_NE(out.find("dry run: nothing written"), std::string::npos) << out;
  EXPECT_EQ(Read("golden.yaml"), before);
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(RegressTest, CasesMissingFromTheSuiteAreKeptOrPrunedVisibly) {
  Write("two.yaml", "name: t\ngolden: golden.yaml\nseeds: 1\ncases:\n"
                    "  - {name: a, scenario: base.yaml, checks: [{metric: epochs, golden: true}]}\n"
                    "  - {name: b, scenario: base.yaml, checks: [{metric: epochs, golden: true}]}\n");
  Write("one.yaml", "name: t\ngolden: golden.yaml\nseeds: 1\ncases:\n"
                    "  - {name: a, scenario: base.yaml, checks: [{metric: epochs, golden: true}]}\n");
  ASSERT_EQ(CommandRegress(Update("two.yaml"), nullptr), 0);
  testing::internal::CaptureStdout();
  ASSERT_EQ(CommandRegress(Update("one.yaml"), nullptr), 0);
  std::string out = testing::internal::GetCapturedStdout();
  EXPECT_NE(out.find("b: kept (in the golden, not in this suite"), std::string::npos) << out;
  EXPECT_NE(Read("golden.yaml").find("\n  b:\n"), std::string::npos);
  RegressArgs prune = Update("one.yaml");
  prune.prune = true;
  testing::internal::CaptureStdout();
  ASSERT_EQ(CommandRegress(prune, nullptr), 0);
  out = testing::internal::GetCapturedStdout();
  EXPECT_NE(out.find("b: REMOVED from the golden"), std::string::npos) << out;
  EXPECT_EQ(Read("golden.yaml").find("\n  b:\n"), std::string::npos);
}

TEST_F(RegressTest, ACrashOrBlowUpIsAnErrorTestcaseAndTheOtherCasesStillRun) {
  Write("suite.yaml", "name: t\ngolden: golden.yaml\nseeds: 1\ncases:\n"
                      "  - {name: crash, scenario: base.yaml, checks: [{metric: epochs, min: 1}]}\n"
                      "  - {name: blowup, scenario: base.yaml, checks: [{metric: epochs, min: 1}]}\n"
                      "  - {name: fine, scenario: base.yaml, checks: [{metric: epochs, min: 1}]}\n");
  Write("golden.yaml", "suite: t\ncases: {}\n");
  RegressArgs a = Args("suite.yaml");
  a.tier = "statistical";
  a.before_run_for_test = [](const std::string& name) {
    if (name == "crash") std::raise(SIGSEGV);
    if (name == "blowup") throw RunError("physics blew up at t = 3 s");
  };
  EXPECT_EQ(CommandRegress(a, nullptr), 3);
  const std::string xml = Read("out/junit.xml");
  EXPECT_NE(xml.find("errors=\"2\""), std::string::npos) << xml;
  // AddressSanitizer catches the child's SIGSEGV itself: it then aborts (abort_on_error=1, signal
  // 6) or exits with status 1, depending on ASAN_OPTIONS. Either way the case is a crash error.
  const std::string crash = "<error type=\"crash\" message=\"1 run(s) erred: seed 1: ";
#if ADT_TEST_UNDER_ASAN
  EXPECT_TRUE(xml.find(crash + "run crashed with signal 6\"") != std::string::npos ||
              xml.find(crash + "run ended with exit status 1 without metrics\"") != std::string::npos)
      << xml;
#else
  EXPECT_NE(xml.find(crash + "run crashed with signal 11\""), std::string::npos) << xml;
#endif
  EXPECT_NE(xml.find("physics blew up at t = 3 s"), std::string::npos) << xml;
  // The case after the failures ran and passed.
  const std::size_t fine = xml.find("classname=\"t.fine\" name=\"epochs &gt;= 1\"");
  ASSERT_NE(fine, std::string::npos) << xml;
  EXPECT_EQ(xml.substr(fine, xml.find("</testcase>", fine) - fine).find("<failure"), std::string::npos);
}

TEST_F(RegressTest, DuplicateCriteriaAndUnknownMetricsFailAtLoad) {
  auto message = [&](const std::string& checks) {
    Write("bad.yaml", "name: t\ngolden: golden.yaml\ncases:\n  - name: c\n    scenario: base.yaml\n    checks:\n" + checks);
    try {
      CommandRegress(Args("bad.yaml"), nullptr);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("      - {metric: epochs, max: 1}\n      - {metric: epochs, max: 1}\n").find(
                "cases[0].checks[1]: duplicate criterion 'epochs <= 1'"),
            std::string::npos);
  EXPECT_NE(message("      - {metric: truth.proposed.heading_deg.rmss, max: 1}\n").find("unknown statistic 'rmss'"),
            std::string::npos);
  EXPECT_NE(message("      - {metric: truth.proposd.heading_deg.rms, max: 1}\n").find("method 'proposd'"),
            std::string::npos);
  EXPECT_NE(message("      - {metric: epochs, maxx: 1}\n").find("cases[0].checks[0].maxx: unknown key (did you mean 'max'?)"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "out"));  // nothing ran
}

TEST_F(RegressTest, StatisticalTierFailsADegradationAndPassesTheSameBuild) {
  BandSuite(3);
  ASSERT_EQ(CommandRegress(Update("suite.yaml"), nullptr), 0);
  RegressArgs same = Args("suite.yaml");
  same.tier = "statistical";
  EXPECT_EQ(CommandRegress(same, nullptr), 0);
  // Moving-base noise x1.5 raises the proposed heading RMS on every seed by far more than 3 %.
  RegressArgs worse = same;
  worse.overrides = {"gnss.moving_base.fixed_sigma_h_m=0.0075", "gnss.moving_base.fixed_sigma_v_m=0.015"};
  EXPECT_EQ(CommandRegress(worse, nullptr), 1);
  // Less noise is better, not a regression (one-sided).
  RegressArgs better = same;
  better.overrides = {"gnss.moving_base.fixed_sigma_h_m=0.003", "gnss.moving_base.fixed_sigma_v_m=0.006"};
  EXPECT_EQ(CommandRegress(better, nullptr), 0);
}

TEST_F(RegressTest, ExactTierNamesTheFirstDifferingFile) {
  BandSuite(1);
  ASSERT_EQ(CommandRegress(Update("suite.yaml"), nullptr), 0);
  RegressArgs exact = Args("suite.yaml");
  exact.tier = "exact";
  EXPECT_EQ(CommandRegress(exact, nullptr), 0);
  EXPECT_FALSE(fs::exists(dir_ / "out/c/seed-1/gnss.csv"));  // hashed, then deleted
  exact.overrides = {"gnss.clas.white_sigma_h_m=0.0021"};
  testing::internal::CaptureStdout();
  EXPECT_EQ(CommandRegress(exact, nullptr), 1);
  const std::string out = testing::internal::GetCapturedStdout();
  // The resolved scenario is the first output file, and it records the changed key.
  EXPECT_NE(out.find("resolved_scenario.yaml differs in lines 1-1000"), std::string::npos) << out;
}

TEST_F(RegressTest, SuiteTolerancesWinOverTheGoldenOnes) {
  BandSuite(3);
  ASSERT_EQ(CommandRegress(Update("suite.yaml"), nullptr), 0);
  std::string g = Read("golden.yaml");
  g.replace(g.find("rel_tol: 0.03"), 13, "rel_tol: 0.5");
  Write("golden.yaml", g);
  RegressArgs a = Args("suite.yaml");
  a.tier = "statistical";
  a.overrides = {"gnss.moving_base.fixed_sigma_h_m=0.0075", "gnss.moving_base.fixed_sigma_v_m=0.015"};
  testing::internal::CaptureStdout();
  EXPECT_EQ(CommandRegress(a, nullptr), 1);  // 0.03 from the suite, not 0.5 from the golden
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_NE(out.find("the suite's tolerances are used (the golden was written with rel 0.5"), std::string::npos) << out;
}

TEST_F(RegressTest, MethodOverridesSelectMethodsByName) {
  const Scenario s = LoadScenarioWithMethodOverrides(
      (dir_ / "base.yaml").string(), {"estimator.methods[proposed].clas_loss=none", "duration_sec=5"});
  ASSERT_EQ(s.estimator.methods.size(), 3u);
  EXPECT_EQ(s.duration_sec, 5.0);
  for (const auto& m : s.estimator.methods) EXPECT_EQ(m.clas_loss == est::RobustLoss::kNone, m.name == "proposed") << m.name;
  const Scenario all = LoadScenarioWithMethodOverrides((dir_ / "base.yaml").string(),
                                                       {"estimator.methods[*].use_baseline_length=false"});
  for (const auto& m : all.estimator.methods) EXPECT_FALSE(m.use_baseline_length) << m.name;
  EXPECT_THROW(LoadScenarioWithMethodOverrides((dir_ / "base.yaml").string(), {"estimator.methods[nope].clas_loss=none"}),
               InputError);
  EXPECT_THROW(LoadScenarioWithMethodOverrides((dir_ / "base.yaml").string(), {"estimator.methods[proposed].nokey=1"}),
               InputError);
}

}  // namespace
}  // namespace adt::bench
