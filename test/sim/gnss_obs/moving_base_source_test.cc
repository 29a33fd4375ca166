// The observation-level moving base end to end with the real rnx2rtkp, on short runs.
#include "sim/gnss_obs/moving_base_source.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.h"
#include "core/stats.h"
#include "test/sim/gnss_obs/analytic_truth.h"
#include "test/support/test_files.h"

namespace adt::gnss_obs {
namespace {

namespace fs = std::filesystem;

TEST(ObservationMovingBase, NoiseFreeFixesEveryEpochWithinOneMillimetre) {
  ObservationOptions options;
  EmulationInputs in;
  in.rate_hz = 5.0;
  in.noise_scale = 0.0;
  const auto truths = test::CircleTruth(100, in.rate_hz);
  ObservationRunOptions run;
  run.dir = adt::test::FreshTempDir("mb_noise_free");
  run.jobs = 2;
  const ObservationMovingBase mb = RunObservationMovingBase(options, in, truths, run);
  std::printf("%s", mb.BriefReport().c_str());
  double worst_m = 0.0;
  for (int m = 0; m < kNumPairs; ++m) {
    EXPECT_EQ(mb.pairs[m].fix, truths.size()) << PairLabel(m);
    EXPECT_EQ(mb.pairs[m].wrong_integer + mb.pairs[m].wrong_stale, 0u);
    for (std::size_t k = 0; k < truths.size(); ++k) {
      const BaselineSolution& b = mb.baselines[k][m];
      ASSERT_EQ(b.status, FixStatus::kFix) << PairLabel(m) << " epoch " << k;
      const double err = (b.b_W - mb.errors[k][m].true_value).norm();
      worst_m = std::max(worst_m, err);
      EXPECT_LT(err, 0.001) << PairLabel(m) << " epoch " << k;
      EXPECT_GE(b.num_satellites, 12);
      EXPECT_NEAR(b.age_sec, 0.0, 1e-9);
      EXPECT_GE(b.ratio, 3.0);
    }
  }
  std::printf("noise-free moving base: worst baseline error %.3f mm\n", worst_m * 1e3);
  // The run directory keeps what RTKLIB read and wrote.
  for (const char* f : {"nav.rnx", "ant1.obs", "ant4.obs", "rtklib.conf", "pair12.pos", "pair34.pos"}) {
    EXPECT_TRUE(fs::exists(fs::path(run.dir) / f)) << f;
  }
}

TEST(ObservationMovingBase, MissingProgramIsOneClearRunError) {
  ObservationOptions options;
  options.rtklib.program = "rnx2rtkp-that-does-not-exist";
  EmulationInputs in;
  in.rate_hz = 1.0;
  ObservationRunOptions run;
  run.dir = adt::test::FreshTempDir("mb_missing");
  try {
    RunObservationMovingBase(options, in, test::CircleTruth(3, 1.0), run);
    FAIL() << "no error";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("rnx2rtkp-that-does-not-exist' was not found"), std::string::npos) << e.what();
  }
}

TEST(ObservationMovingBase, FailingProgramIsOneClearRunError) {
  ObservationOptions options;
  options.rtklib.program = "/bin/false";
  EmulationInputs in;
  in.rate_hz = 1.0;
  ObservationRunOptions run;
  run.dir = adt::test::FreshTempDir("mb_failing");
  try {
    RunObservationMovingBase(options, in, test::CircleTruth(3, 1.0), run);
    FAIL() << "no error";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("rnx2rtkp failed on pair 1-2 (exit 1"), std::string::npos) << e.what();
  }
}

TEST(ObservationMovingBase, DroppedFilesWhenNotKept) {
  ObservationOptions options;
  options.rtklib.keep_files = false;
  EmulationInputs in;
  in.rate_hz = 1.0;
  in.noise_scale = 0.0;
  ObservationRunOptions run;
  run.dir = adt::test::FreshTempDir("mb_drop") + "/rtklib";
  const ObservationMovingBase mb = RunObservationMovingBase(options, in, test::CircleTruth(5, 1.0), run);
  EXPECT_EQ(mb.baselines.size(), 5u);
  EXPECT_FALSE(fs::exists(run.dir));
}

}  // namespace
}  // namespace adt::gnss_obs
