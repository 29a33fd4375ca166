// The pipeline with gnss.moving_base.source: rtklib (the short CI scenario through rnx2rtkp).
#include "bench/observation_source.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "bench/pipeline.h"
#include "core/error.h"
#include "test/support/test_files.h"

namespace adt::bench {
namespace {

namespace fs = std::filesystem;

Scenario ShortScenario() {
  Scenario s = LoadScenarioFile(std::string(ADT_SOURCE_DIR) + "/scenarios/observation/short_ci.yaml");
  s.duration_sec = 10.0;
  return s;
}

TEST(ObservationSource, SameOutputsWithOneAndTwoJobs) {
  const Scenario s = ShortScenario();
  const std::string a = adt::test::FreshTempDir("obs_jobs1"), b = adt::test::FreshTempDir("obs_jobs2");
  RunConfig config;
  config.allow_plots = false;
  config.out_dir = a;
  config.jobs = 1;
  const RunResult ra = RunScenario(s, config);
  config.out_dir = b;
  config.jobs = 2;
  const RunResult rb = RunScenario(s, config);
  EXPECT_FALSE(ra.observation_report.empty());
  for (const std::string& f : RunOutputFiles()) {
    EXPECT_EQ(adt::test::ReadFileText(a + "/" + f), adt::test::ReadFileText(b + "/" + f)) << f;
  }
  for (const char* f : {"rtklib/ant1.obs", "rtklib/nav.rnx", "rtklib/rtklib.conf", "rtklib/pair12.pos", "rtklib/pair34.pos"}) {
    const std::string text = adt::test::ReadFileText(a + "/" + f);
    EXPECT_FALSE(text.empty()) << f;
    EXPECT_EQ(text, adt::test::ReadFileText(b + "/" + f)) << f;
  }
  // The baselines come from RTKLIB: ns, age and ratio are reported.
  EXPECT_TRUE(fs::exists(a + "/run.json"));
}

TEST(ObservationSource, MissingRnx2rtkpLeavesNoCompleteRun) {
  Scenario s = ShortScenario();
  s.observation.rtklib.program = "/nonexistent/rnx2rtkp";
  RunConfig config;
  config.allow_plots = false;
  config.out_dir = adt::test::FreshTempDir("obs_missing");
  EXPECT_THROW(RunScenario(s, config), RunError);
  EXPECT_FALSE(fs::exists(config.out_dir + "/run.json"));
}

TEST(ObservationSource, RejectsRatesRtklibCannotPair) {
  Scenario s = ShortScenario();
  s.gnss.rate_hz = 50.0;
  std::string why;
  EXPECT_FALSE(s.IsValid(&why));
  EXPECT_NE(why.find("rate_hz <= 20"), std::string::npos);
}

}  // namespace
}  // namespace adt::bench
