// The smoothers end to end on synthetic epochs: exact measurements of a truck at constant
// velocity (every factor, motion prior included, is then satisfied by the truth) must give the
// truth back; method names select the smoother kind; the batch returns one estimate per epoch
// in order and its covariance keeps the CLAS bias (it does not shrink with the number of epochs).
#include "estimator/smoother.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/rng.h"
#include "estimator/synthetic_epoch.h"

namespace adt::est {
namespace {

std::vector<GnssEpoch> Drive(int n, double noise_scale, std::vector<SyntheticPose>* poses) {
  const AntennaLayout layout;
  RandomStream rng(21, "smoother/drive");
  SyntheticNoise noise;
  noise.noise_scale = noise_scale;
  std::vector<GnssEpoch> out;
  for (int k = 0; k < n; ++k) {
    const double t = 0.05 * k;
    // Straight at constant velocity and articulation 0: a truck driving straight cannot hold an
    // articulation (its rear axle would slide sideways, which the non-holonomic factor forbids).
    SyntheticPose pose{{5.0 + 2.0 * t, -3.0 + 1.0 * t, 0.3}, std::atan2(1.0, 2.0), 0.0};
    GnssEpoch e = MakeSyntheticEpoch(layout, pose, noise, &rng);
    e.t_sec = t;
    out.push_back(e);
    if (poses) poses->push_back(pose);
  }
  return out;
}

double WorstAntennaError(const std::vector<StateEstimate>& est, const std::vector<SyntheticPose>& poses) {
  const AntennaLayout layout;
  double worst = 0.0;
  for (std::size_t k = 0; k < est.size(); ++k) {
    const auto truth = SyntheticAntennaPositions(layout, poses[k]);
    for (int i = 0; i < kNumAntennas; ++i) {
      EXPECT_TRUE(est[k].antenna_valid[i]);
      worst = std::max(worst, (est[k].p_WA_W[i] - truth[i]).cwiseAbs().maxCoeff());
    }
  }
  return worst;
}

TEST(Smoother, KindFromMethodName) {
  EXPECT_EQ(SmootherKindOf("smoother_batch"), SmootherKind::kBatch);
  EXPECT_EQ(SmootherKindOf("smoother_batch_no_huber"), SmootherKind::kBatch);
  EXPECT_EQ(SmootherKindOf("smoother_fixed_lag"), SmootherKind::kFixedLag);
  EXPECT_EQ(SmootherKindOf("proposed"), SmootherKind::kNone);
}

TEST(Smoother, BatchRecoversTruthFromExactData) {
  std::vector<SyntheticPose> poses;
  const std::vector<GnssEpoch> epochs = Drive(200, 0.0, &poses);
  Smoother s(SmootherKind::kBatch, SmootherBatchMethod(), EstimatorOptions{}, SmootherOptions{}, AntennaLayout{});
  for (const GnssEpoch& e : epochs) EXPECT_FALSE(s.Push(e).antenna_valid[0]);
  const std::vector<StateEstimate> est = s.Finish();
  ASSERT_EQ(est.size(), epochs.size());
  for (std::size_t k = 0; k < est.size(); ++k) EXPECT_EQ(est[k].t_sec, epochs[k].t_sec);
  EXPECT_LT(WorstAntennaError(est, poses), 1e-4);
  EXPECT_NEAR(est[100].heading_rad, std::atan2(1.0, 2.0), 1e-6);
  EXPECT_NEAR(est[100].articulation_rad, 0.0, 1e-6);
}

TEST(Smoother, FixedLagRecoversTruthFromExactData) {
  std::vector<SyntheticPose> poses;
  const std::vector<GnssEpoch> epochs = Drive(200, 0.0, &poses);
  SmootherOptions so;
  so.window_sec = 1.0;
  Smoother s(SmootherKind::kFixedLag, SmootherFixedLagMethod(), EstimatorOptions{}, so, AntennaLayout{});
  std::vector<StateEstimate> est;
  for (const GnssEpoch& e : epochs) est.push_back(s.Push(e));
  EXPECT_LE(s.window_epochs(), 22);
  EXPECT_LT(WorstAntennaError(est, poses), 1e-4);
}

// The common CLAS bias is not observable from the measurements: after 10 s of data the control
// point's reported sd must stay near the bias process's stationary sd (~2.4 cm horizontally at
// standstill scaled by the synthetic CLAS sigma), not shrink towards sigma / sqrt(200).
TEST(Smoother, BatchCovarianceKeepsTheCommonBias) {
  const std::vector<GnssEpoch> epochs = Drive(200, 1.0, nullptr);
  Smoother s(SmootherKind::kBatch, SmootherBatchMethod(), EstimatorOptions{}, SmootherOptions{}, AntennaLayout{});
  for (const GnssEpoch& e : epochs) s.Push(e);
  const std::vector<StateEstimate> est = s.Finish();
  const double sd_e = std::sqrt(est[100].cov_WC_W(0, 0));
  // Synthetic CLAS sigma 2.5 cm horizontal; the moving fractions put ~58 % of it in the common
  // bias: sd >= 0.7 * 2.5 * sqrt(0.58) cm would fail for a smoother without bias states (~2 mm).
  EXPECT_GT(sd_e, 0.7 * 0.025 * std::sqrt(0.58));
  EXPECT_LT(sd_e, 0.025);
}

}  // namespace
}  // namespace adt::est

namespace adt::est {
namespace {

// (V - 1) / E of the information: 1 for a spanning tree, 1/2 for the six baselines of four
// antennas (K4), 2/3 for a triangle; the per-pair part of the variance keeps its weight.
TEST(Smoother, MovingBaseInformationScaleCountsEachAntennaOnce) {
  auto problem = [](std::initializer_list<int> pairs) {
    EpochProblem p;
    for (const int m : pairs) p.Add(MovingBaseFactor(m, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), RobustKernel{}));
    return p;
  };
  EXPECT_NEAR(MovingBaseInformationScale(problem({0, 1, 2, 3, 4, 5}), 1.0), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(MovingBaseInformationScale(problem({0, 1, 2}), 1.0), 1.0, 1e-12);  // 1-2, 1-3, 1-4: a tree
  EXPECT_NEAR(MovingBaseInformationScale(problem({0, 1, 3}), 1.0), std::sqrt(2.0 / 3.0), 1e-12);  // 1-2, 1-3, 2-3
  EXPECT_NEAR(MovingBaseInformationScale(problem({0, 1, 2, 3, 4, 5}), 0.0), 1.0, 1e-12);
  EXPECT_NEAR(MovingBaseInformationScale(problem({0, 1, 2, 3, 4, 5}), 0.5), 1.0 / std::sqrt(1.5), 1e-12);
}

}  // namespace
}  // namespace adt::est
