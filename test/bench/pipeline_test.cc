#include "bench/pipeline.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "bench/eval/run_files.h"
#include "bench/run_dir.h"
#include "core/angles.h"
#include "core/error.h"
#include "test/support/test_files.h"

namespace adt::bench {
namespace {

namespace fs = std::filesystem;

class PipelineTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("adt_pipeline_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(dir_, ec);
  }
  static Scenario Load(const std::string& name, std::vector<std::string> overrides) {
    return LoadScenarioFile(std::string(ADT_SOURCE_DIR) + "/scenarios/" + name + ".yaml", overrides);
  }
  static std::string Read(const fs::path& p) { return test::ReadFileText(p.string()); }
  fs::path dir_;
};

// The paper's control-point formula evaluated on the TRUE antenna positions: what a perfect
// estimator must output. Its distance to the true joint is the formula's own model error (it
// rotates the lever arms by yaw only, while the simulated truck pitches and rolls a little).
Eigen::Vector3d PaperControlPoint(const TruthSample& t, const AntennaLayout& layout) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int i = 0; i < kNumAntennas; ++i) {
    const double yaw = AntennaLayout::OnFront(i) ? t.heading_rad : t.heading_rear_rad;
    sum += t.p_WA_W[i] + Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * (-layout.p_JA(i));
  }
  return sum / kNumAntennas;
}

// With all noise set to zero every method recovers the truth (0.1 mm, 0.001 deg).
TEST_F(PipelineTest, ZeroNoiseRecoversTruthForEveryMethod) {
  for (const char* name : {"figure8", "static"}) {
    const Scenario s = Load(name, {"duration_sec=40", "gnss.noise_scale=0", "output.plots=false"});
    RunConfig config;
    config.out_dir = (dir_ / name).string();
    RunScenario(s, config);
    RunData run;
    eval::ReadRunFiles(config.out_dir, &run);
    ASSERT_EQ(run.methods.size(), 3u);
    double worst_formula_error_m = 0.0;
    for (std::size_t m = 0; m < run.methods.size(); ++m) {
      for (std::size_t k = 0; k < run.truth.size(); ++k) {
        const TruthSample& t = run.truth[k];
        const StateEstimate& e = run.estimates[m][k];
        SCOPED_TRACE(run.methods[m] + " t=" + std::to_string(t.t_sec));
        ASSERT_TRUE(e.heading_valid && e.articulation_valid && e.control_point_valid);
        for (int i = 0; i < kNumAntennas; ++i) ASSERT_LT((e.p_WA_W[i] - t.p_WA_W[i]).norm(), 1e-4);
        ASSERT_LT(std::abs(RadToDeg(WrapToPi(e.heading_rad - t.heading_rad))), 1e-3);
        ASSERT_LT(std::abs(RadToDeg(WrapToPi(e.articulation_rad - t.articulation_rad))), 1e-3);
        ASSERT_LT((e.p_WC_W - PaperControlPoint(t, s.truck.antennas)).norm(), 1e-4);
        worst_formula_error_m = std::max(worst_formula_error_m, (e.p_WC_W - t.p_WC_W).norm());
      }
    }
    // The yaw-only lever-arm formula errs by lever arm x tilt: the compliant truck (free
    // oscillation joint, front suspension) rolls its front up to 1.4 deg and pitches up to 0.75 deg
    // on the figure-8, ~2.5 m x 1 deg averaged over the four antennas.
    EXPECT_LT(worst_formula_error_m, 0.05) << name;
    std::printf("[measured] %s: control-point formula model error (yaw-only lever arms) max %.4f m\n", name,
                worst_formula_error_m);
  }
}

TEST_F(PipelineTest, SameScenarioGivesByteIdenticalFiles) {
  const Scenario s = Load("figure8", {"duration_sec=20"});
  RunConfig a;
  a.out_dir = (dir_ / "a").string();
  a.html_report = true;  // the page is an output like the others: byte-identical too
  RunConfig b = a;
  b.out_dir = (dir_ / "b").string();
  RunScenario(s, a);
  RunScenario(s, b);
  for (const auto& name : RunOutputFiles()) {
    EXPECT_EQ(Read(fs::path(a.out_dir) / name), Read(fs::path(b.out_dir) / name)) << name;
  }
  for (const auto& entry : fs::directory_iterator(fs::path(a.out_dir) / "plots")) {
    EXPECT_EQ(Read(entry.path()), Read(fs::path(b.out_dir) / "plots" / entry.path().filename()))
        << entry.path().filename();
  }
  // A different seed must change the GNSS data.
  const Scenario other = Load("figure8", {"duration_sec=20", "seed=2"});
  RunConfig c;
  c.out_dir = (dir_ / "c").string();
  RunScenario(other, c);
  EXPECT_NE(Read(fs::path(a.out_dir) / "gnss.csv"), Read(fs::path(c.out_dir) / "gnss.csv"));
  EXPECT_EQ(Read(fs::path(a.out_dir) / "truth.csv"), Read(fs::path(c.out_dir) / "truth.csv"));
}

TEST_F(PipelineTest, InterruptedRunLeavesNothingThatLooksComplete) {
  const Scenario s = Load("figure8", {"duration_sec=20", "output.plots=false"});
  RunConfig config;
  config.out_dir = dir_.string();
  RunScenario(s, config);  // a finished run first: its files must not survive the interrupted one
  ASSERT_TRUE(fs::exists(dir_ / kRunMarkerFile));
  std::atomic<bool> cancel{true};
  config.cancel = &cancel;
  EXPECT_THROW(RunScenario(s, config), RunError);
  EXPECT_FALSE(fs::exists(dir_ / kRunMarkerFile));
  for (const auto& name : RunOutputFiles()) EXPECT_FALSE(fs::exists(dir_ / name)) << name;
  for (const auto& entry : fs::directory_iterator(dir_)) {
    // The lock file marks the directory as the bench's; it is not an output.
    if (entry.path().filename() != kLockFile) ADD_FAILURE() << "left behind: " << entry.path();
  }
}

TEST_F(PipelineTest, UnwritableDirectoryFailsBeforeAnyWork) {
  if (::geteuid() == 0) {
    // root writes anywhere; a path below a regular file cannot be created by anyone.
    fs::create_directories(dir_);
    std::ofstream(dir_ / "file") << "x";
    RunConfig config;
    config.out_dir = (dir_ / "file" / "run").string();
    try {
      RunScenario(Load("figure8", {}), config);
      ADD_FAILURE() << "expected RunError";
    } catch (const RunError& e) {
      EXPECT_NE(std::string(e.what()).find("cannot create output directory"), std::string::npos) << e.what();
    }
    return;
  }
  fs::create_directories(dir_);
  fs::permissions(dir_, fs::perms::owner_read | fs::perms::owner_exec);
  RunConfig config;
  config.out_dir = dir_.string();
  EXPECT_THROW(RunScenario(Load("figure8", {}), config), RunError);
}

}  // namespace
}  // namespace adt::bench
