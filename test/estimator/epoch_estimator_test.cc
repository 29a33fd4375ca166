// EpochEstimator end to end on synthetic epochs: exact recovery from noise-free epochs for every
// method and solver, sign conventions, observability, bad data, and covariance propagation
// against Monte Carlo.
#include "estimator/epoch_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <vector>

#include "core/angles.h"
#include "core/rng.h"
#include "core/stats.h"
#include "estimator/synthetic_epoch.h"

namespace adt::est {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

Eigen::Vector3d ControlPoint(const SyntheticPose& pose) { return pose.p_WJ_W; }

void ExpectRecovers(const StateEstimate& e, const AntennaLayout& layout, const SyntheticPose& pose,
                    const std::string& what) {
  const auto p = SyntheticAntennaPositions(layout, pose);
  for (int i = 0; i < kNumAntennas; ++i) {
    ASSERT_TRUE(e.antenna_valid[i]) << what;
    EXPECT_LT((e.p_WA_W[i] - p[i]).norm(), 1e-4) << what << " antenna " << i + 1;
  }
  ASSERT_TRUE(e.heading_valid && e.articulation_valid && e.control_point_valid) << what;
  // The truck's heading (yaw of the front x axis), not the antenna pair's azimuth.
  EXPECT_LT(std::abs(RadToDeg(WrapToPi(e.heading_rad - pose.heading_front_rad))), 1e-3) << what;
  EXPECT_LT(std::abs(RadToDeg(WrapToPi(e.articulation_rad - pose.articulation_rad))), 1e-3) << what;
  EXPECT_LT((e.p_WC_W - ControlPoint(pose)).norm(), 1e-4) << what;
  EXPECT_EQ(e.report.termination, SolveTermination::kConverged) << what;
}

TEST(EpochEstimatorTest, NoiseFreeEpochsRecoverTruthForEveryMethodAndSolver) {
  const AntennaLayout layout;
  RandomStream rng(11, "est/noise_free");
  SyntheticNoise noise;
  noise.noise_scale = 0.0;
  for (Solver solver : {Solver::kGaussNewton, Solver::kCeres, Solver::kTinySolver}) {
    EstimatorOptions options;
    options.solver = solver;
    for (const MethodOptions& method : options.methods) {
      EpochEstimator estimator(method, options, layout);
      for (int k = 0; k < 30; ++k) {
        const SyntheticPose pose = RandomPose(&rng);
        const StateEstimate e = estimator.Solve(MakeSyntheticEpoch(layout, pose, noise, &rng));
        ExpectRecovers(e, layout, pose, method.name + "/" + std::string(EnumToString(solver)));
      }
    }
  }
}

TEST(EpochEstimatorTest, NoiseFreeWithOffCentreAntennasUsesLayoutAngles) {
  AntennaLayout layout;
  layout.p_JA1_F_m = {0.6, 0.9, 3.6};
  layout.p_JA2_F_m = {3.4, -0.4, 3.5};
  layout.p_JA3_R_m = {-5.6, -1.0, 3.4};
  layout.p_JA4_R_m = {-1.4, 0.7, 3.2};
  RandomStream rng(12, "est/off_centre");
  SyntheticNoise noise;
  noise.noise_scale = 0.0;
  EstimatorOptions options;
  for (const MethodOptions& method : options.methods) {
    EpochEstimator estimator(method, options, layout);
    for (int k = 0; k < 20; ++k) {
      const SyntheticPose pose = RandomPose(&rng);
      ExpectRecovers(estimator.Solve(MakeSyntheticEpoch(layout, pose, noise, &rng)), layout, pose, method.name);
    }
  }
}

TEST(EpochEstimatorTest, HeadingAndArticulationSignConventions) {
  const AntennaLayout layout;  // antennas on the centrelines, 1 behind 2
  SyntheticNoise noise;
  noise.noise_scale = 0.0;
  RandomStream rng(13, "est/signs");
  EpochEstimator estimator(ProposedMethod(), EstimatorOptions(), layout);
  // Front facing north (90 deg CCW from east), turned 20 deg left of the rear.
  SyntheticPose pose{{5, 5, 0}, DegToRad(90), DegToRad(20)};
  StateEstimate e = estimator.Solve(MakeSyntheticEpoch(layout, pose, noise, &rng));
  EXPECT_NEAR(RadToDeg(e.heading_rad), 90.0, 1e-6);
  EXPECT_NEAR(RadToDeg(e.articulation_rad), 20.0, 1e-6);
  EXPECT_GT(e.p_WA_W[1].y(), e.p_WA_W[0].y());  // antenna 2 ahead (north) of antenna 1
  // Facing west and turned right: heading wraps to +180, articulation negative.
  pose = SyntheticPose{{5, 5, 0}, DegToRad(180), DegToRad(-30)};
  e = estimator.Solve(MakeSyntheticEpoch(layout, pose, noise, &rng));
  EXPECT_NEAR(std::abs(RadToDeg(e.heading_rad)), 180.0, 1e-6);
  EXPECT_NEAR(RadToDeg(e.articulation_rad), -30.0, 1e-6);
  // Facing east, front turned 30 deg left: the rear section yaws -30 deg, so antenna 3 (5.6 m
  // behind J) lies north of the joint, at y = 5.6 sin 30 = 2.8 m.
  pose = SyntheticPose{{0, 0, 0}, 0.0, DegToRad(30)};
  e = estimator.Solve(MakeSyntheticEpoch(layout, pose, noise, &rng));
  EXPECT_NEAR(e.p_WA_W[2].y(), 2.8, 1e-4);
  EXPECT_NEAR(RadToDeg(e.articulation_rad), 30.0, 1e-6);
}

TEST(EpochEstimatorTest, MissingClasOnOneAntennaIsBridgedByFixesAndByFloatsOnlyWhenAsked) {
  const AntennaLayout layout;
  RandomStream rng(14, "est/missing");
  SyntheticNoise noise;
  noise.noise_scale = 0.0;
  const SyntheticPose pose{{10, -3, 1}, DegToRad(40), DegToRad(15)};
  GnssEpoch epoch = MakeSyntheticEpoch(layout, pose, noise, &rng);
  epoch.clas[2].status = FixStatus::kNone;
  epoch.clas[2].p_W = Eigen::Vector3d::Constant(kNaN);  // no solution: content must not matter

  EpochEstimator proposed(ProposedMethod(), EstimatorOptions(), layout);
  StateEstimate e = proposed.Solve(epoch);
  EXPECT_EQ(e.clas_verdict[2], FactorVerdict::kAbsent);
  ExpectRecovers(e, layout, pose, "proposed, antenna 3 bridged");

  // Without any fixed baseline touching antenna 3 it is undetermined, and so is the articulation.
  for (int m = 0; m < kNumPairs; ++m) {
    if (kPairs[m].base == 2 || kPairs[m].rover == 2) epoch.moving_base[m].status = FixStatus::kFloat;
  }
  e = proposed.Solve(epoch);
  EXPECT_FALSE(e.antenna_valid[2]);
  EXPECT_TRUE(std::isnan(e.p_WA_W[2].x()));
  EXPECT_TRUE(e.antenna_valid[0] && e.antenna_valid[1] && e.antenna_valid[3]);
  EXPECT_TRUE(e.heading_valid);
  EXPECT_FALSE(e.articulation_valid);
  EXPECT_FALSE(e.control_point_valid);
  EXPECT_EQ(e.length_verdict[1], FactorVerdict::kAbsent);  // 3-4 length left out
  EXPECT_EQ(e.length_verdict[0], FactorVerdict::kUsed);
  EXPECT_EQ(e.moving_base_verdict[1], FactorVerdict::kAbsent);  // pair 1-3, float
  // A method that takes float baselines bridges it with them (weighted by their covariance).
  MethodOptions with_floats = ProposedMethod();
  with_floats.use_float_baselines = true;
  EpochEstimator floats(with_floats, EstimatorOptions(), layout);
  const StateEstimate f = floats.Solve(epoch);
  for (int m = 0; m < kNumPairs; ++m) EXPECT_EQ(f.moving_base_verdict[m], FactorVerdict::kUsed) << PairLabel(m);
  ExpectRecovers(f, layout, pose, "proposed with float baselines, antenna 3 bridged by them");

  // clas_only has no baselines: a missing CLAS on antenna 1 kills the heading.
  epoch = MakeSyntheticEpoch(layout, pose, noise, &rng);
  epoch.clas[0].status = FixStatus::kSingle;
  EpochEstimator clas_only(ClasOnlyMethod(), EstimatorOptions(), layout);
  e = clas_only.Solve(epoch);
  EXPECT_FALSE(e.antenna_valid[0]);
  EXPECT_FALSE(e.heading_valid);
  EXPECT_TRUE(std::isnan(e.heading_rad));
  EXPECT_TRUE(e.antenna_valid[2] && e.antenna_valid[3]);
}

TEST(EpochEstimatorTest, NoAbsoluteFactorMeansNothingIsValid) {
  const AntennaLayout layout;
  RandomStream rng(15, "est/no_absolute");
  SyntheticNoise noise;
  noise.clas_status = FixStatus::kSingle;  // all baselines stay fixed
  const GnssEpoch epoch = MakeSyntheticEpoch(layout, SyntheticPose{}, noise, &rng);
  EpochEstimator proposed(ProposedMethod(), EstimatorOptions(), layout);
  const StateEstimate e = proposed.Solve(epoch);
  for (int i = 0; i < kNumAntennas; ++i) EXPECT_FALSE(e.antenna_valid[i]);
  EXPECT_FALSE(e.heading_valid || e.articulation_valid || e.control_point_valid);
  EXPECT_EQ(e.report.termination, SolveTermination::kNotRun);
  for (int m = 0; m < kNumPairs; ++m) EXPECT_EQ(e.moving_base_verdict[m], FactorVerdict::kAbsent);
  EXPECT_TRUE(std::isnan(e.p_WC_W.x()));
}

// The smoothers' problem keeps what the per-epoch one must leave out: in a CLAS outage the six
// baselines and two lengths have no absolute anchor in the epoch, but the epochs around anchor
// the smoother's state.
TEST(EpochEstimatorTest, UnanchoredBaselinesAreKeptOnlyWhenAsked) {
  const AntennaLayout layout;
  RandomStream rng(15, "est/no_absolute");
  SyntheticNoise noise;
  noise.clas_status = FixStatus::kSingle;
  const GnssEpoch epoch = MakeSyntheticEpoch(layout, SyntheticPose{}, noise, &rng);
  EpochEstimator proposed(ProposedMethod(), EstimatorOptions(), layout);
  EpochProblem p;
  StateVector x0;
  StateEstimate e;
  EXPECT_FALSE(proposed.BuildProblem(epoch, &p, &x0, &e));
  EXPECT_EQ(p.num_factors, 0);
  ASSERT_TRUE(proposed.BuildProblem(epoch, &p, &x0, &e, nullptr, /*keep_unanchored=*/true));
  int baselines = 0, lengths = 0, absolute = 0;
  for (int k = 0; k < p.num_factors; ++k) {
    baselines += p.factors[k].id.kind == FactorKind::kMovingBase;
    lengths += p.factors[k].id.kind == FactorKind::kLength;
    absolute += p.factors[k].id.kind == FactorKind::kClas || p.factors[k].id.kind == FactorKind::kRtk;
  }
  EXPECT_EQ(baselines, kNumPairs);
  EXPECT_EQ(lengths, 2);
  EXPECT_EQ(absolute, 0);
  for (int m = 0; m < kNumPairs; ++m) EXPECT_EQ(e.moving_base_verdict[m], FactorVerdict::kUsed);
}

// A noise-free epoch of `pose` (honest, non-zero reported covariances), its stream named.
GnssEpoch ExactEpoch(const AntennaLayout& layout, const SyntheticPose& pose, std::uint64_t seed, const char* stream) {
  SyntheticNoise noise;
  noise.noise_scale = 0.0;
  RandomStream rng(seed, stream);
  return MakeSyntheticEpoch(layout, pose, noise, &rng);
}

TEST(EpochEstimatorTest, BadClasDataIsRejectedAndTheRestStillSolves) {
  const AntennaLayout layout;
  SyntheticNoise noise;
  noise.noise_scale = 0.0;
  const SyntheticPose pose{{-20, 30, 2}, DegToRad(-60), DegToRad(-10)};
  struct Case {
    const char* what;
    void (*corrupt)(PositionSolution*);
  };
  const Case cases[] = {
      {"nan position", [](PositionSolution* s) { s->p_W.y() = kNaN; }},
      {"inf position", [](PositionSolution* s) { s->p_W.x() = kInf; }},
      {"absurd position", [](PositionSolution* s) { s->p_W.x() = 1e12; }},
      {"nan covariance", [](PositionSolution* s) { s->cov_W(0, 2) = s->cov_W(2, 0) = kNaN; }},
      {"inf covariance", [](PositionSolution* s) { s->cov_W(1, 1) = kInf; }},
      {"negative covariance", [](PositionSolution* s) { s->cov_W = -s->cov_W; }},
      {"non-symmetric covariance", [](PositionSolution* s) { s->cov_W(0, 1) = 3e-4; }},
  };
  for (const Case& c : cases) {
    RandomStream rng(16, c.what);
    GnssEpoch epoch = MakeSyntheticEpoch(layout, pose, noise, &rng);
    c.corrupt(&epoch.clas[1]);
    EpochEstimator proposed(ProposedMethod(), EstimatorOptions(), layout);
    const StateEstimate e = proposed.Solve(epoch);
    EXPECT_EQ(e.clas_verdict[1], FactorVerdict::kRejected) << c.what;
    EXPECT_EQ(e.clas_reason[1], FactorReason::kBadData) << c.what;
    ExpectRecovers(e, layout, pose, std::string("proposed with ") + c.what);
    // clas_only cannot bridge antenna 2: heading must be invalid, not garbage.
    EpochEstimator clas_only(ClasOnlyMethod(), EstimatorOptions(), layout);
    const StateEstimate f = clas_only.Solve(epoch);
    EXPECT_EQ(f.clas_verdict[1], FactorVerdict::kRejected) << c.what;
    EXPECT_FALSE(f.antenna_valid[1]) << c.what;
    EXPECT_FALSE(f.heading_valid) << c.what;
    EXPECT_TRUE(f.antenna_valid[0] && f.antenna_valid[2] && f.antenna_valid[3]) << c.what;
  }
}

// An indefinite reported covariance with sane variances (RTKLIB prints such cross terms on good
// fixes) is used with its correlations shrunk, and says so; the solution is unharmed.
TEST(EpochEstimatorTest, IndefiniteCovarianceIsUsedWithItsCorrelationsShrunk) {
  const AntennaLayout layout;
  const SyntheticPose pose{{-20, 30, 2}, DegToRad(-60), DegToRad(-10)};
  GnssEpoch epoch = ExactEpoch(layout, pose, 16, "indefinite covariance");
  epoch.clas[1].cov_W(0, 1) = epoch.clas[1].cov_W(1, 0) = 1e-2;  // a correlation of ~17
  epoch.moving_base[2].cov_W(1, 2) = epoch.moving_base[2].cov_W(2, 1) = 3.0 * epoch.moving_base[2].cov_W(2, 2);
  EpochEstimator proposed(ProposedMethod(), EstimatorOptions(), layout);
  const StateEstimate e = proposed.Solve(epoch);
  EXPECT_EQ(e.clas_verdict[1], FactorVerdict::kUsed);
  EXPECT_EQ(e.clas_reason[1], FactorReason::kCorrelationShrunk);
  EXPECT_EQ(e.moving_base_verdict[2], FactorVerdict::kUsed);
  EXPECT_EQ(e.moving_base_reason[2], FactorReason::kCorrelationShrunk);
  EXPECT_EQ(e.clas_reason[0], FactorReason::kNone);
  ExpectRecovers(e, layout, pose, "proposed with shrunk correlations");
}

TEST(EpochEstimatorTest, BadBaselineIsRejectedAndEverythingBadGivesInvalidEpoch) {
  const AntennaLayout layout;
  const SyntheticPose pose{{1, 2, 3}, DegToRad(10), DegToRad(5)};
  GnssEpoch epoch = ExactEpoch(layout, pose, 17, "est/bad_baseline");
  epoch.moving_base[0].b_W.z() = kNaN;
  epoch.moving_base[5].cov_W = -epoch.moving_base[5].cov_W;
  epoch.moving_base[3].status = static_cast<FixStatus>(200);  // garbage status: not a fix
  EpochEstimator proposed(ProposedMethod(), EstimatorOptions(), layout);
  StateEstimate e = proposed.Solve(epoch);
  EXPECT_EQ(e.moving_base_verdict[0], FactorVerdict::kRejected);
  EXPECT_EQ(e.moving_base_verdict[5], FactorVerdict::kRejected);
  EXPECT_EQ(e.moving_base_reason[5], FactorReason::kBadData);
  EXPECT_EQ(e.moving_base_verdict[3], FactorVerdict::kAbsent);
  EXPECT_EQ(e.moving_base_verdict[1], FactorVerdict::kUsed);
  ExpectRecovers(e, layout, pose, "proposed with two bad baselines");

  for (auto& c : epoch.clas) c.p_W.setConstant(kNaN);
  for (auto& b : epoch.moving_base) b.cov_W.setConstant(kInf);
  e = proposed.Solve(epoch);
  EXPECT_FALSE(e.heading_valid || e.articulation_valid || e.control_point_valid);
  for (int i = 0; i < kNumAntennas; ++i) {
    EXPECT_FALSE(e.antenna_valid[i]);
    EXPECT_EQ(e.clas_verdict[i], FactorVerdict::kRejected);
  }
  EXPECT_EQ(e.report.termination, SolveTermination::kNotRun);
}

// A printed sd of 0.0000 is a good fix: used at the floor sigma, with the reason written.
TEST(EpochEstimatorTest, ZeroReportedSigmaIsUsedAtTheFloorWithItsReason) {
  const AntennaLayout layout;
  const SyntheticPose pose{{5, -7, 1}, DegToRad(40), DegToRad(-20)};
  GnssEpoch epoch = ExactEpoch(layout, pose, 18, "est/floor");
  epoch.moving_base[2].cov_W.setZero();
  epoch.clas[3].cov_W(2, 2) = 0.0;
  EpochEstimator proposed(ProposedMethod(), EstimatorOptions(), layout);
  const StateEstimate e = proposed.Solve(epoch);
  EXPECT_EQ(e.moving_base_verdict[2], FactorVerdict::kUsed);
  EXPECT_EQ(e.moving_base_reason[2], FactorReason::kSigmaFloor);
  EXPECT_EQ(e.clas_verdict[3], FactorVerdict::kUsed);
  EXPECT_EQ(e.clas_reason[3], FactorReason::kSigmaFloor);
  EXPECT_EQ(e.moving_base_reason[1], FactorReason::kNone);
  ExpectRecovers(e, layout, pose, "zero sigmas floored");
}

TEST(EpochEstimatorTest, DegenerateInitialGuessDoesNotBreakTheLengthFactor) {
  // All four CLAS solutions at the same point (e.g. a receiver repeating one fix) with baselines
  // float: the length factors start at zero separation, where their direction is undefined.
  const AntennaLayout layout;
  RandomStream rng(18, "est/degenerate");
  SyntheticNoise noise;
  noise.mb_status = FixStatus::kFloat;
  GnssEpoch epoch = MakeSyntheticEpoch(layout, SyntheticPose{}, noise, &rng);
  for (auto& c : epoch.clas) c.p_W = Eigen::Vector3d(1, 1, 1);
  EpochEstimator proposed(ProposedMethod(), EstimatorOptions(), layout);
  const StateEstimate e = proposed.Solve(epoch);
  for (int i = 0; i < kNumAntennas; ++i) {
    EXPECT_TRUE(!e.antenna_valid[i] || e.p_WA_W[i].allFinite());
  }
  EXPECT_TRUE(!e.heading_valid || std::isfinite(e.heading_rad));
}

// Monte Carlo of the proposed method without kernels (linear-Gaussian up to the length factors):
// sample variances of heading, articulation and control point against the propagated ones, for
// both control-point models on a pitched pose. With N = 4000 the relative standard error of a
// variance is sqrt(2 / N) = 2.2%; tolerance 10%.
TEST(EpochEstimatorTest, PropagatedCovarianceMatchesMonteCarlo) {
  const AntennaLayout layout;
  for (ControlPointModel model : {ControlPointModel::kYaw, ControlPointModel::kYawPitch}) {
    RandomStream rng(19, "est/monte_carlo");
    MethodOptions method = ProposedMethod();
    method.clas_loss = RobustLoss::kNone;
    EstimatorOptions options;
    options.control_point_model = model;
    // The synthetic errors are independent per antenna and per pair: the error model says so.
    options.clas_shared_fraction = options.clas_shared_fraction_moving = 0.0;
    options.moving_base_antenna_fraction = 0.0;
    // The synthetic sections have exactly the modelled attitude: no unmodelled tilt to add.
    options.control_point_tilt_sigma_rad = options.control_point_tilt_sigma_moving_rad = SectionTiltSigmas{};
    EpochEstimator estimator(method, options, layout);
    SyntheticPose pose{{3, 4, 0}, DegToRad(33), DegToRad(17)};
    pose.pitch_front_rad = pose.pitch_rear_rad = model == ControlPointModel::kYawPitch ? DegToRad(6) : 0.0;
    const int n = 4000;
    RunningStats heading, articulation;
    std::array<RunningStats, 3> cp;
    StateEstimate first;
    for (int k = 0; k < n; ++k) {
      const StateEstimate e = estimator.Solve(MakeSyntheticEpoch(layout, pose, SyntheticNoise{}, &rng));
      ASSERT_TRUE(e.control_point_valid);
      if (k == 0) first = e;
      heading.Add(WrapToPi(e.heading_rad - pose.heading_front_rad));
      articulation.Add(WrapToPi(e.articulation_rad - pose.articulation_rad));
      for (int a = 0; a < 3; ++a) cp[a].Add(e.p_WC_W(a) - pose.p_WJ_W(a));
    }
    const std::string what(EnumToString(model));
    EXPECT_NEAR(heading.variance() / first.heading_var_rad2, 1.0, 0.10) << what;
    EXPECT_NEAR(articulation.variance() / first.articulation_var_rad2, 1.0, 0.10) << what;
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(cp[a].variance() / first.cov_WC_W(a, a), 1.0, 0.10) << what << " axis " << a;
    // Unbiased within 4 standard errors.
    EXPECT_LT(std::abs(heading.mean()), 4.0 * std::sqrt(first.heading_var_rad2 / n)) << what;
    for (int a = 0; a < 3; ++a) EXPECT_LT(std::abs(cp[a].mean()), 4.0 * std::sqrt(first.cov_WC_W(a, a) / n)) << what;
  }
}

TEST(EpochEstimatorTest, YawPitchModelRecoversControlPointOnSlopes) {
  const AntennaLayout layout;
  RandomStream rng(24, "est/pitch");
  SyntheticNoise noise;
  noise.noise_scale = 0.0;
  EstimatorOptions options;
  options.control_point_model = ControlPointModel::kYawPitch;
  EpochEstimator pitched(ProposedMethod(), options, layout);
  EpochEstimator yaw_only(ProposedMethod(), EstimatorOptions(), layout);
  for (int k = 0; k < 20; ++k) {
    SyntheticPose pose = RandomPose(&rng);
    pose.pitch_front_rad = rng.Uniform(-0.15, 0.15);
    pose.pitch_rear_rad = rng.Uniform(-0.15, 0.15);
    const GnssEpoch epoch = MakeSyntheticEpoch(layout, pose, noise, &rng);
    const StateEstimate e = pitched.Solve(epoch);
    ASSERT_TRUE(e.control_point_valid);
    EXPECT_LT((e.p_WC_W - pose.p_WJ_W).norm(), 1e-4);
    EXPECT_LT(std::abs(RadToDeg(WrapToPi(e.heading_rad - pose.heading_front_rad))), 1e-3);
    EXPECT_LT(std::abs(RadToDeg(WrapToPi(e.articulation_rad - pose.articulation_rad))), 1e-3);
    // The paper's yaw-only formula is off on a slope by about the lever arms times the pitch.
    if (std::abs(pose.pitch_front_rad) > 0.05 && std::abs(pose.pitch_rear_rad) > 0.05) {
      EXPECT_GT((yaw_only.Solve(epoch).p_WC_W - pose.p_WJ_W).norm(), 0.05);
    }
  }
}

TEST(EpochEstimatorTest, InitialGuessIsCarriedAlongFixedBaselines) {
  // Antenna 3 has neither CLAS nor an initial guess from CLAS, but is joined to antenna 4 only
  // through the fixed 3-4 baseline, which propagates the guess; the estimate must be exact.
  const AntennaLayout layout;
  RandomStream rng(20, "est/guess");
  SyntheticNoise noise;
  noise.noise_scale = 0.0;
  noise.mb_status = FixStatus::kFloat;
  const SyntheticPose pose{{7, 7, 0}, DegToRad(120), DegToRad(-25)};
  GnssEpoch epoch = MakeSyntheticEpoch(layout, pose, noise, &rng);
  epoch.clas[2].status = FixStatus::kNone;
  epoch.moving_base[5].status = FixStatus::kFix;  // pair 3-4
  EpochEstimator proposed(ProposedMethod(), EstimatorOptions(), layout);
  ExpectRecovers(proposed.Solve(epoch), layout, pose, "guess through baseline 3-4");
}

}  // namespace
}  // namespace adt::est

namespace adt::est {
namespace {

TEST(EpochEstimatorTest, ClasOutlierIsDownWeightedAndBounded) {
  // A 1 m CLAS fault on antenna 2 (reported as fix): Huber marks it down-weighted, the others stay
  // used, and the control point moves by far less than fault / 4 (what plain least squares would
  // give, since the four CLAS blocks share the translation equally).
  const AntennaLayout layout;
  RandomStream rng(21, "est/outlier");
  SyntheticNoise noise;
  noise.noise_scale = 0.0;
  noise.clas_fault_W[1] = Eigen::Vector3d(0.0, 1.0, 0.0);
  const SyntheticPose pose{{0, 0, 0}, DegToRad(15), DegToRad(5)};
  const GnssEpoch epoch = MakeSyntheticEpoch(layout, pose, noise, &rng);
  EpochEstimator proposed(ProposedMethod(), EstimatorOptions(), layout);
  const StateEstimate e = proposed.Solve(epoch);
  EXPECT_EQ(e.clas_verdict[1], FactorVerdict::kDownWeighted);
  EXPECT_EQ(e.clas_verdict[0], FactorVerdict::kUsed);
  EXPECT_EQ(e.clas_verdict[2], FactorVerdict::kUsed);
  EXPECT_EQ(e.clas_verdict[3], FactorVerdict::kUsed);
  const double shift_m = (e.p_WC_W - pose.p_WJ_W).norm();
  std::printf("control point shift under a 1 m CLAS fault with Huber 2.8: %.4f m\n", shift_m);
  // Huber bounds the outlier's pull to k sigma; shared by four blocks: about 2.8 * 2.5 cm / 3.
  EXPECT_LT(shift_m, 0.04);
  MethodOptions plain = ProposedMethod();
  plain.clas_loss = RobustLoss::kNone;
  EpochEstimator least_squares(plain, EstimatorOptions(), layout);
  EXPECT_NEAR((least_squares.Solve(epoch).p_WC_W - pose.p_WJ_W).norm(), 0.25, 0.01);
}

TEST(EpochEstimatorTest, ExcludedFactorsAreRejectedAndLeftOut) {
  const AntennaLayout layout;
  RandomStream rng(22, "est/mask");
  SyntheticNoise noise;
  noise.noise_scale = 0.0;
  noise.clas_fault_W[3] = Eigen::Vector3d(0.5, 0.0, 0.0);
  const SyntheticPose pose{{2, 1, 0}, DegToRad(-100), DegToRad(12)};
  const GnssEpoch epoch = MakeSyntheticEpoch(layout, pose, noise, &rng);
  FactorMask mask;
  mask.clas[3] = true;
  mask.moving_base[2] = true;
  mask.length[0] = true;
  EpochEstimator proposed(ProposedMethod(), EstimatorOptions(), layout);
  const StateEstimate e = proposed.Solve(epoch, &mask);
  EXPECT_EQ(e.clas_verdict[3], FactorVerdict::kRejected);
  EXPECT_EQ(e.moving_base_verdict[2], FactorVerdict::kRejected);
  EXPECT_EQ(e.length_verdict[0], FactorVerdict::kRejected);
  ExpectRecovers(e, layout, pose, "faulty CLAS 4 excluded");  // exact again without the fault
}

TEST(EpochEstimatorTest, SameInputsGiveBitIdenticalOutputs) {
  const AntennaLayout layout;
  for (Solver solver : {Solver::kGaussNewton, Solver::kCeres, Solver::kTinySolver}) {
    EstimatorOptions options;
    options.solver = solver;
    EpochEstimator a(ProposedMethod(), options, layout), b(ProposedMethod(), options, layout);
    RandomStream rng(23, "est/determinism");
    for (int k = 0; k < 50; ++k) {
      const GnssEpoch epoch = MakeSyntheticEpoch(layout, RandomPose(&rng), SyntheticNoise{}, &rng);
      const StateEstimate ea = a.Solve(epoch), eb = b.Solve(epoch);
      for (int i = 0; i < kNumAntennas; ++i) EXPECT_EQ(ea.p_WA_W[i], eb.p_WA_W[i]);
      EXPECT_EQ(ea.heading_rad, eb.heading_rad);
      EXPECT_EQ(ea.cov_WC_W, eb.cov_WC_W);
    }
  }
}

TEST(EpochEstimatorTest, EmptyEpochIsInvalidNotACrash) {
  const AntennaLayout layout;
  for (const MethodOptions& m : EstimatorOptions().methods) {
    EpochEstimator estimator(m, EstimatorOptions(), layout);
    GnssEpoch empty;
    empty.t_sec = std::numeric_limits<double>::quiet_NaN();
    const StateEstimate e = estimator.Solve(empty);
    EXPECT_FALSE(e.heading_valid || e.articulation_valid || e.control_point_valid) << m.name;
    EXPECT_EQ(e.report.termination, SolveTermination::kNotRun) << m.name;
  }
}

// Per-epoch means per epoch: backwards or repeated timestamps cannot change a result.
TEST(EpochEstimatorTest, ResultsDoNotDependOnEpochOrder) {
  const AntennaLayout layout;
  RandomStream rng(25, "est/order");
  std::vector<GnssEpoch> epochs;
  for (int k = 0; k < 40; ++k) {
    epochs.push_back(MakeSyntheticEpoch(layout, RandomPose(&rng), SyntheticNoise{}, &rng));
    epochs.back().t_sec = 0.05 * k;
  }
  EpochEstimator forward(ProposedMethod(), EstimatorOptions(), layout);
  EpochEstimator backward(ProposedMethod(), EstimatorOptions(), layout);
  std::vector<StateEstimate> f, b(epochs.size());
  for (const GnssEpoch& e : epochs) f.push_back(forward.Solve(e));
  for (int k = static_cast<int>(epochs.size()) - 1; k >= 0; --k) b[k] = backward.Solve(epochs[k]);
  for (std::size_t k = 0; k < epochs.size(); ++k) {
    EXPECT_EQ(f[k].p_WC_W, b[k].p_WC_W);
    EXPECT_EQ(f[k].heading_rad, b[k].heading_rad);
  }
}

}  // namespace
}  // namespace adt::est
