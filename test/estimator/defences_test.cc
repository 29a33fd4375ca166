// Wrong-fix defences on synthetic epochs whose answer is known: chi-square quantiles
// against tabulated values, each consistency check and the gate catching a scheduled fault on
// the right factor (and only it), robust kernels on the moving base down-weighting a wrong
// baseline, false alarms on clean noisy epochs within the stated rate, and the default methods
// untouched by the new options.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "core/angles.h"
#include "core/rng.h"
#include "estimator/consistency.h"
#include "estimator/epoch_estimator.h"
#include "estimator/synthetic_epoch.h"

namespace adt::est {
namespace {

constexpr double kL1 = 0.1903;  // one L1 wavelength, m

SyntheticPose Pose() {
  SyntheticPose pose;
  pose.p_WJ_W = {12.0, -7.0, 1.0};
  pose.heading_front_rad = DegToRad(35.0);
  pose.articulation_rad = DegToRad(-20.0);
  return pose;
}

GnssEpoch Exact(const AntennaLayout& layout, const SyntheticPose& pose) {
  RandomStream rng(1, "est/defence");
  SyntheticNoise noise;
  noise.noise_scale = 0.0;
  return MakeSyntheticEpoch(layout, pose, noise, &rng);
}

double HeadingErrorDeg(const StateEstimate& e, const AntennaLayout& layout, const SyntheticPose& pose) {
  const auto p = SyntheticAntennaPositions(layout, pose);
  return std::abs(RadToDeg(WrapToPi(e.heading_rad - std::atan2(p[1].y() - p[0].y(), p[1].x() - p[0].x()))));
}
double ArticulationErrorDeg(const StateEstimate& e, const SyntheticPose& pose) {
  return std::abs(RadToDeg(WrapToPi(e.articulation_rad - pose.articulation_rad)));
}

// A unit vector perpendicular to b (horizontal), so a length check cannot see the offset.
Eigen::Vector3d Perpendicular(const Eigen::Vector3d& b) {
  return Eigen::Vector3d(-b.y(), b.x(), 0.0).normalized();
}

TEST(DefencesTest, ChiSquareQuantilesMatchTables) {
  // Tabulated: chi2(1) 95% 3.841459, 99.9% 10.827566; chi2(3) 95% 7.814728, 99.9% 16.266236.
  EXPECT_NEAR(ChiSquareUpperQuantile(1, 0.05), 3.841459, 1e-5);
  EXPECT_NEAR(ChiSquareUpperQuantile(1, 0.001), 10.827566, 1e-5);
  EXPECT_NEAR(ChiSquareUpperQuantile(3, 0.05), 7.814728, 1e-5);
  EXPECT_NEAR(ChiSquareUpperQuantile(3, 0.001), 16.266236, 1e-5);
  EXPECT_NEAR(ChiSquareUpperTail(3, ChiSquareUpperQuantile(3, 1e-6)), 1e-6, 1e-9);
}

TEST(DefencesTest, LoopClosureIdentifiesEachSingleWrongBaseline) {
  const AntennaLayout layout;
  MethodOptions method = ProposedMethod();
  method.name = "closure";
  method.check_loop_closure = true;
  const EstimatorOptions options;
  RandomStream rng(7, "est/closure_dirs");
  for (int m = 0; m < kNumPairs; ++m) {
    EpochEstimator est(method, options, layout);
    GnssEpoch epoch = Exact(layout, Pose());
    const Eigen::Vector3d dir = Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
    epoch.moving_base[m].b_W += kL1 * dir;
    const StateEstimate e = est.Solve(epoch);
    for (int k = 0; k < kNumPairs; ++k) {
      EXPECT_EQ(e.moving_base_verdict[k], k == m ? FactorVerdict::kRejected : FactorVerdict::kUsed)
          << "wrong pair " << PairLabel(m) << ", verdict of " << PairLabel(k);
    }
    EXPECT_EQ(est.last_defence_report().moving_base[m], RejectReason::kLoopClosure);
    EXPECT_EQ(est.last_defence_report().triangles_failed, 2) << "a wrong baseline is in exactly two triangles";
    EXPECT_LT(HeadingErrorDeg(e, layout, Pose()), 1e-6);
    EXPECT_LT(ArticulationErrorDeg(e, Pose()), 1e-6);
  }
}

TEST(DefencesTest, WithoutDefencesTheWrongBaselineBendsHeading) {
  // The contrast that makes the defence tests meaningful: the paper's proposed method uses the
  // wrong 1-2 baseline and its heading moves by about atan(offset / L12) / 2 or more.
  const AntennaLayout layout;
  EpochEstimator est(ProposedMethod(), EstimatorOptions(), layout);
  GnssEpoch epoch = Exact(layout, Pose());
  epoch.moving_base[0].b_W += kL1 * Perpendicular(epoch.moving_base[0].b_W);
  const StateEstimate e = est.Solve(epoch);
  EXPECT_EQ(e.moving_base_verdict[0], FactorVerdict::kUsed);
  EXPECT_GT(HeadingErrorDeg(e, layout, Pose()), 0.5);
}

TEST(DefencesTest, LengthCheckRejectsAWrongRigidBaselineAlongItsDirection) {
  const AntennaLayout layout;
  MethodOptions method = ProposedMethod();
  method.name = "length";
  method.check_baseline_length = true;
  for (int m : {PairIndex(0, 1), PairIndex(2, 3)}) {
    EpochEstimator est(method, EstimatorOptions(), layout);
    GnssEpoch epoch = Exact(layout, Pose());
    epoch.moving_base[m].b_W += kL1 * epoch.moving_base[m].b_W.normalized();
    const StateEstimate e = est.Solve(epoch);
    EXPECT_EQ(e.moving_base_verdict[m], FactorVerdict::kRejected) << PairLabel(m);
    EXPECT_EQ(est.last_defence_report().moving_base[m], RejectReason::kLength);
    EXPECT_LT(HeadingErrorDeg(e, layout, Pose()), 1e-6);
    // Perpendicular offsets change the length by only ~offset^2 / (2 L): 6.5 mm, below 4.9 sigma.
    EpochEstimator est2(method, EstimatorOptions(), layout);
    GnssEpoch epoch2 = Exact(layout, Pose());
    epoch2.moving_base[m].b_W += kL1 * Perpendicular(epoch2.moving_base[m].b_W);
    EXPECT_EQ(est2.Solve(epoch2).moving_base_verdict[m], FactorVerdict::kUsed) << PairLabel(m);
  }
}

TEST(DefencesTest, HingeRadiusRejectsAWrongCrossBaseline) {
  const AntennaLayout layout;
  MethodOptions method = ProposedMethod();
  method.name = "hinge";
  method.check_hinge_radius = true;
  const auto p = SyntheticAntennaPositions(layout, Pose());
  const int m = PairIndex(0, 2);  // 1-3
  EpochEstimator est(method, EstimatorOptions(), layout);
  GnssEpoch epoch = Exact(layout, Pose());
  // Offset along joint -> antenna 3 changes the radius by the full wavelength.
  epoch.moving_base[m].b_W += kL1 * (p[2] - Pose().p_WJ_W).normalized();
  const StateEstimate e = est.Solve(epoch);
  for (int k = 0; k < kNumPairs; ++k) {
    EXPECT_EQ(e.moving_base_verdict[k], k == m ? FactorVerdict::kRejected : FactorVerdict::kUsed) << PairLabel(k);
  }
  EXPECT_EQ(est.last_defence_report().moving_base[m], RejectReason::kHinge);
  EXPECT_LT(ArticulationErrorDeg(e, Pose()), 1e-6);
}

TEST(DefencesTest, HingeRadiusBlamesTheFrontPairWhenAllCrossPairsDisagree) {
  const AntennaLayout layout;
  MethodOptions method = ProposedMethod();
  method.name = "hinge";
  method.check_hinge_radius = true;
  EpochEstimator est(method, EstimatorOptions(), layout);
  GnssEpoch epoch = Exact(layout, Pose());
  // A vertical wrong fix tilts the front frame by 3.9 deg and moves the located joint by the
  // lever arms: the radii of 1-3, 2-3 and 2-4 change by 17, 24 and 28 cm (threshold ~16 cm).
  epoch.moving_base[0].b_W += kL1 * Eigen::Vector3d::UnitZ();
  const StateEstimate e = est.Solve(epoch);
  for (int k = 1; k < kNumPairs; ++k) EXPECT_EQ(e.moving_base_verdict[k], FactorVerdict::kUsed) << PairLabel(k);
  EXPECT_EQ(e.moving_base_verdict[0], FactorVerdict::kRejected);
  EXPECT_EQ(est.last_defence_report().moving_base[0], RejectReason::kHinge);
  EXPECT_LT(HeadingErrorDeg(e, layout, Pose()), 1e-6);
}

TEST(DefencesTest, TemporalCheckRejectsAJumpOfARigidBaseline) {
  const AntennaLayout layout;
  MethodOptions method = ProposedMethod();
  method.name = "temporal";
  method.check_temporal = true;
  EpochEstimator est(method, EstimatorOptions(), layout);
  const int m = PairIndex(2, 3);
  GnssEpoch epoch = Exact(layout, Pose());
  for (int k = 0; k < 3; ++k) {  // standing truck, 20 Hz
    epoch.t_sec = 0.05 * k;
    EXPECT_EQ(est.Solve(epoch).moving_base_verdict[m], FactorVerdict::kUsed);
  }
  // Jump of one wavelength: allowed motion is 4.2 m * 0.6 rad/s * 0.05 s = 12.6 cm; the 6.4 cm
  // excess is 9 sigma of the 7 mm two-epoch noise along the jump (threshold 4.9 sigma).
  epoch.t_sec = 0.15;
  epoch.moving_base[m].b_W += kL1 * Perpendicular(epoch.moving_base[m].b_W);
  const StateEstimate e = est.Solve(epoch);
  EXPECT_EQ(e.moving_base_verdict[m], FactorVerdict::kRejected);
  EXPECT_EQ(est.last_defence_report().moving_base[m], RejectReason::kTemporal);
  // The same offset after a gap longer than temporal_max_gap_sec is not judged (no reference).
  EpochEstimator fresh(method, EstimatorOptions(), layout);
  GnssEpoch first = Exact(layout, Pose());
  fresh.Solve(first);
  epoch.t_sec = 2.0;
  EXPECT_EQ(fresh.Solve(epoch).moving_base_verdict[m], FactorVerdict::kUsed);
}

TEST(DefencesTest, GateExcludesAWrongClasFixAndRestoresTheControlPoint) {
  const AntennaLayout layout;
  MethodOptions method = ProposedMethod();
  method.name = "gate";
  method.chi2_gate = true;
  RandomStream rng(3, "est/gate");
  SyntheticNoise noise;
  noise.noise_scale = 0.0;
  noise.clas_fault_W[2] = Eigen::Vector3d(0.0, 4.0 * kL1, 0.0);  // 76 cm north on antenna 3
  const GnssEpoch epoch = MakeSyntheticEpoch(layout, Pose(), noise, &rng);
  EpochEstimator gated(method, EstimatorOptions(), layout);
  const StateEstimate e = gated.Solve(epoch);
  EXPECT_EQ(e.clas_verdict[2], FactorVerdict::kRejected);
  EXPECT_EQ(gated.last_defence_report().clas[2], RejectReason::kGate);
  for (int i : {0, 1, 3}) EXPECT_EQ(e.clas_verdict[i], FactorVerdict::kUsed);
  EXPECT_LT((e.p_WC_W - Pose().p_WJ_W).norm(), 1e-6);
  // Huber alone (the paper's proposed) still lets part of the fault through, with bounded
  // influence. Closed form: baselines and lengths do not see a common translation, so at the
  // optimum the inlier CLAS pulls balance the faulty one's Huber gradient k / sigma along its
  // whitened residual: sum over the three inliers of (x_i - z_i) / sigma^2 = k / sigma * u / |u|.
  const MethodOptions proposed = ProposedMethod();
  EpochEstimator huber(proposed, EstimatorOptions(), layout);
  const StateEstimate h = huber.Solve(epoch);
  EXPECT_EQ(h.clas_verdict[2], FactorVerdict::kDownWeighted);
  Eigen::Vector3d pull_W = Eigen::Vector3d::Zero();  // sum of whitened inlier displacements / sigma
  for (int i : {0, 1, 3}) {
    pull_W += epoch.clas[i].cov_W.inverse() * (h.p_WA_W[i] - epoch.clas[i].p_W);
  }
  const Eigen::Matrix3d w3 = epoch.clas[2].cov_W.inverse().llt().matrixL().transpose();  // W^T W = cov^-1
  const Eigen::Vector3d u = w3 * (epoch.clas[2].p_W - h.p_WA_W[2]);
  const Eigen::Vector3d expected_W = proposed.clas_loss_sigmas * w3.transpose() * u.normalized();
  std::printf("Huber pull: %.6f %.6f %.6f, closed form %.6f %.6f %.6f (1/m)\n", pull_W.x(), pull_W.y(), pull_W.z(),
              expected_W.x(), expected_W.y(), expected_W.z());
  EXPECT_LT((pull_W - expected_W).norm(), 1e-3 * expected_W.norm());
}

TEST(DefencesTest, RobustKernelsOnTheMovingBaseDownWeightAWrongBaseline) {
  const AntennaLayout layout;
  const int m = PairIndex(0, 2);
  GnssEpoch faulty = Exact(layout, Pose());
  faulty.moving_base[m].b_W += kL1 * Perpendicular(faulty.moving_base[m].b_W);
  EpochEstimator plain(ProposedMethod(), EstimatorOptions(), layout);
  const double unprotected_deg = ArticulationErrorDeg(plain.Solve(faulty), Pose());
  ASSERT_GT(unprotected_deg, 0.3);
  for (RobustLoss loss : {RobustLoss::kHuber, RobustLoss::kCauchy, RobustLoss::kGemanMcClure, RobustLoss::kDcs}) {
    MethodOptions method = ProposedMethod();
    method.name = "kernel";
    method.moving_base_loss = loss;
    EpochEstimator est(method, EstimatorOptions(), layout);
    const StateEstimate e = est.Solve(faulty);
    EXPECT_EQ(e.moving_base_verdict[m], FactorVerdict::kDownWeighted) << EnumToString(loss);
    for (int k = 0; k < kNumPairs; ++k) {
      if (k != m) {
        EXPECT_EQ(e.moving_base_verdict[k], FactorVerdict::kUsed) << EnumToString(loss) << PairLabel(k);
      }
    }
    // The 38-sigma block pulls with bounded force (Huber: k sigma, Cauchy: less) so the error
    // shrinks; redescending kernels (GM, DCS) ignore it almost entirely.
    const bool redescending = loss == RobustLoss::kGemanMcClure || loss == RobustLoss::kDcs;
    const double error_deg = ArticulationErrorDeg(e, Pose());
    std::printf("%s: articulation error %.4f deg (no kernel %.4f deg)\n", std::string(EnumToString(loss)).c_str(),
                error_deg, unprotected_deg);
    EXPECT_LT(error_deg, redescending ? 0.01 * unprotected_deg : 0.6 * unprotected_deg) << EnumToString(loss);
  }
}

TEST(DefencesTest, CleanEpochsRejectAtMostTheStatedRate) {
  // 2000 noisy epochs, 10 factors each (4 CLAS + 6 baselines) = 20000 factor verdicts. With the
  // gate at 1e-4 and the checks at 1e-6, honest covariances give an expected ~2 rejections;
  // the limit 0.1% is 20. Poisson(2) exceeds 20 with probability < 1e-12.
  const AntennaLayout layout;
  // The synthetic errors are independent per antenna and per pair: the error model says so.
  EstimatorOptions options;
  options.clas_shared_fraction = options.clas_shared_fraction_moving = 0.0;
  options.moving_base_antenna_fraction = 0.0;
  MethodOptions method = ProposedRobustMethod();
  method.fault_search = false;  // the defences of this file (the search has its own test)
  method.check_baseline_length = method.check_loop_closure = method.check_hinge_radius = true;
  method.check_temporal = method.chi2_gate = true;
  EpochEstimator est(method, options, layout);
  RandomStream rng(19, "est/clean");
  SyntheticNoise noise;
  int rejected = 0;
  for (int k = 0; k < 2000; ++k) {
    GnssEpoch epoch = MakeSyntheticEpoch(layout, RandomPose(&rng), noise, &rng);
    epoch.t_sec = 10.0 * k;  // far apart: the temporal check has no reference (random poses)
    const StateEstimate e = est.Solve(epoch);
    for (FactorVerdict v : e.clas_verdict) rejected += v == FactorVerdict::kRejected;
    for (FactorVerdict v : e.moving_base_verdict) rejected += v == FactorVerdict::kRejected;
  }
  EXPECT_LE(rejected, 20);
}

TEST(DefencesTest, TemporalCheckQuietOnASmoothlyTurningTruck) {
  // A truck turning at 0.3 rad/s with articulation changing at 0.2 rad/s, 20 Hz, noisy baselines:
  // both below the rate limits, so no baseline may be rejected (false alarm 1e-6 per test).
  const AntennaLayout layout;
  MethodOptions method = ProposedMethod();
  method.name = "temporal";
  method.check_temporal = true;
  EpochEstimator est(method, EstimatorOptions(), layout);
  RandomStream rng(5, "est/turning");
  SyntheticNoise noise;
  int rejected = 0;
  for (int k = 0; k < 400; ++k) {
    SyntheticPose pose = Pose();
    const double t = 0.05 * k;
    pose.heading_front_rad += 0.3 * t;
    pose.articulation_rad = 0.5 * std::sin(0.4 * t);
    GnssEpoch epoch = MakeSyntheticEpoch(layout, pose, noise, &rng);
    epoch.t_sec = t;
    for (FactorVerdict v : est.Solve(epoch).moving_base_verdict) rejected += v == FactorVerdict::kRejected;
  }
  EXPECT_EQ(rejected, 0);
}

TEST(DefencesTest, DefaultMethodsIgnoreDefenceParameters) {
  // Changing a defence's parameters without enabling it must not change the result bit for bit.
  const AntennaLayout layout;
  MethodOptions tuned = ProposedMethod();
  tuned.gate_false_alarm = 0.3;
  tuned.consistency_false_alarm = 0.3;
  tuned.max_yaw_rate_radps = 1e-3;
  EpochEstimator a(ProposedMethod(), EstimatorOptions(), layout);
  EpochEstimator b(tuned, EstimatorOptions(), layout);
  RandomStream rng(23, "est/same");
  for (int k = 0; k < 50; ++k) {
    GnssEpoch epoch = MakeSyntheticEpoch(layout, RandomPose(&rng), SyntheticNoise(), &rng);
    epoch.moving_base[k % kNumPairs].b_W.x() += kL1;
    const StateEstimate ea = a.Solve(epoch), eb = b.Solve(epoch);
    EXPECT_EQ(ea.heading_rad, eb.heading_rad);
    EXPECT_EQ(ea.p_WC_W, eb.p_WC_W);
    EXPECT_EQ(ea.moving_base_verdict, eb.moving_base_verdict);
  }
  EXPECT_FALSE(ProposedMethod().chi2_gate || ProposedMethod().check_loop_closure);
}

}  // namespace
}  // namespace adt::est
