// The output covariance model (covariance.h) against Monte Carlo: CLAS errors mostly common to
// the four antennas and baselines made of per-antenna carrier errors (the emulator's and a real
// moving base's structure). With N = 3000 epochs the relative standard error of a sample
// variance is sqrt(2 / N) = 2.6 %; tolerance 12 % (4.6 standard errors). The paper's weights
// ignore both dependences, so before the model the ratios were far off (clas_only heading 0.1,
// proposed heading 1.7 on the emulator's runs): the bound would catch a wrong model.
#include "estimator/covariance.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <array>
#include <string>

#include "core/angles.h"
#include "core/rng.h"
#include "core/stats.h"
#include "core/truck_state.h"
#include "estimator/epoch_estimator.h"
#include "estimator/synthetic_epoch.h"

namespace adt::est {
namespace {

// The synthetic truck does not tilt: no control-point model error.
EstimatorOptions LevelTruck() {
  EstimatorOptions o;
  o.control_point_tilt_sigma_rad = o.control_point_tilt_sigma_moving_rad = SectionTiltSigmas{};
  return o;
}

// CLAS 90 % common to the four antennas and baselines made of per-antenna carrier errors: both
// dependences the covariance model carries.
SyntheticNoise DependentNoise() {
  SyntheticNoise noise;
  noise.clas_common_fraction = 0.9;
  noise.mb_per_antenna = true;
  return noise;
}

struct Ratios {
  double heading, articulation;
  std::array<double, 3> control_point;
};

Ratios MonteCarlo(const MethodOptions& method, double shared, bool mb_per_antenna) {
  const AntennaLayout layout;
  EstimatorOptions options = LevelTruck();
  options.clas_shared_fraction = options.clas_shared_fraction_moving = shared;
  options.moving_base_antenna_fraction = mb_per_antenna ? 1.0 : 0.0;
  MethodOptions m = method;
  m.clas_loss = RobustLoss::kNone;  // linear-Gaussian up to the length priors
  EpochEstimator estimator(m, options, layout);
  SyntheticNoise noise;
  noise.clas_common_fraction = shared;
  noise.mb_per_antenna = mb_per_antenna;
  const SyntheticPose pose{{3, 4, 0}, DegToRad(-50), DegToRad(25)};
  RandomStream rng(31, "covariance/monte_carlo/" + method.name);
  RunningStats heading, articulation;
  std::array<RunningStats, 3> cp;
  StateEstimate first;
  const int n = 3000;
  for (int k = 0; k < n; ++k) {
    GnssEpoch epoch = MakeSyntheticEpoch(layout, pose, noise, &rng);
    epoch.t_sec = 0.1 * k;  // static: the measured speed stays ~0
    const StateEstimate e = estimator.Solve(epoch);
    EXPECT_TRUE(e.control_point_valid);
    if (k == 0) first = e;
    heading.Add(WrapToPi(e.heading_rad - pose.heading_front_rad));
    articulation.Add(WrapToPi(e.articulation_rad - pose.articulation_rad));
    for (int a = 0; a < 3; ++a) cp[a].Add(e.p_WC_W(a) - pose.p_WJ_W(a));
  }
  Ratios r;
  r.heading = heading.variance() / first.heading_var_rad2;
  r.articulation = articulation.variance() / first.articulation_var_rad2;
  for (int a = 0; a < 3; ++a) r.control_point[a] = cp[a].variance() / first.cov_WC_W(a, a);
  return r;
}

void ExpectHonest(const Ratios& r, const std::string& what) {
  EXPECT_NEAR(r.heading, 1.0, 0.12) << what << " heading";
  EXPECT_NEAR(r.articulation, 1.0, 0.12) << what << " articulation";
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(r.control_point[a], 1.0, 0.12) << what << " control point axis " << a;
}

TEST(CovarianceTest, ClasOnlyWithSharedErrorMatchesMonteCarlo) {
  // The shared part cancels in the angles (variance ~ 1 - shared) but not in the control point.
  ExpectHonest(MonteCarlo(ClasOnlyMethod(), 0.9, true), "clas_only");
}

TEST(CovarianceTest, ProposedWithSharedClasAndPerAntennaBaselinesMatchesMonteCarlo) {
  ExpectHonest(MonteCarlo(ProposedMethod(), 0.9, true), "proposed");
}

TEST(CovarianceTest, RtkReferenceWithPerAntennaBaselinesMatchesMonteCarlo) {
  // The synthetic RTK errors are independent: the RTK shared fraction is stated as 0 below.
  const AntennaLayout layout;
  EstimatorOptions options = LevelTruck();
  options.rtk_shared_fraction = 0.0;
  options.moving_base_antenna_fraction = 1.0;
  EpochEstimator estimator(RtkReferenceMethod(), options, layout);
  SyntheticNoise noise;
  noise.mb_per_antenna = true;
  const SyntheticPose pose{{-3, 8, 0}, DegToRad(120), DegToRad(-30)};
  RandomStream rng(32, "covariance/monte_carlo/rtk");
  RunningStats heading;
  StateEstimate first;
  for (int k = 0; k < 3000; ++k) {
    const StateEstimate e = estimator.Solve(MakeSyntheticEpoch(layout, pose, noise, &rng));
    if (k == 0) first = e;
    heading.Add(WrapToPi(e.heading_rad - pose.heading_front_rad));
  }
  EXPECT_NEAR(heading.variance() / first.heading_var_rad2, 1.0, 0.12);
}

// The model is what makes the difference: the same epochs under the paper's independence
// assumption misstate the angles' variance by far more than the tolerance.
TEST(CovarianceTest, IgnoringTheDependenceIsCaught) {
  const AntennaLayout layout;
  EstimatorOptions options;
  options.clas_shared_fraction = options.clas_shared_fraction_moving = 0.0;
  options.moving_base_antenna_fraction = 0.0;
  EpochEstimator estimator(ClasOnlyMethod(), options, layout);
  SyntheticNoise noise;
  noise.clas_common_fraction = 0.9;
  const SyntheticPose pose{{3, 4, 0}, DegToRad(-50), DegToRad(25)};
  RandomStream rng(33, "covariance/independent");
  RunningStats heading;
  StateEstimate first;
  for (int k = 0; k < 2000; ++k) {
    const StateEstimate e = estimator.Solve(MakeSyntheticEpoch(layout, pose, noise, &rng));
    if (k == 0) first = e;
    heading.Add(WrapToPi(e.heading_rad - pose.heading_front_rad));
  }
  EXPECT_LT(heading.variance() / first.heading_var_rad2, 0.2);
}


// A rigid truck with random section tilts (exact rotations Rz(yaw) Ry(pitch) Rx(roll), the
// truth's convention) gives the control-point model's error C - J; its sample covariance over
// N = 20000 draws against ControlPointModelCovariance. Sample variances have a relative standard
// error of sqrt(2 / N) = 1 %; the first-order model leaves a second-order term of relative size
// ~ tilt (2 % at 1 deg). Tolerances: each axis' variance and the whole matrix within 6 %, mean
// NEES (where the matrix is regular) within 3 +- 0.1 (its standard error is sqrt(6 / N) = 0.017).
struct TiltCase {
  AntennaLayout layout;
  ControlPointModel model = ControlPointModel::kYaw;
  SectionTiltSigmas sigma_rad{};
  double correlation = 0.0;
  double heading_rad = 0.0, articulation_rad = 0.0;
};

struct TiltResult {
  Eigen::Matrix3d sample = Eigen::Matrix3d::Zero();
  double mean_nees = 0.0;
};

// The control point's error under the tilts, or (hinge) the joint mismatch J_F - J_R the two
// tilted sections' pairs put (SectionJoint), the hinge factor's residual on a rigid truck.
TiltResult TiltMonteCarlo(const TiltCase& c, const Eigen::Matrix3d& predicted, std::uint64_t seed, bool hinge = false) {
  RandomStream rng(seed, "covariance/control_point_tilt");
  const Eigen::Vector3d p_WJ(5.0, -2.0, 1.0);
  const double yaw[2] = {c.heading_rad, c.heading_rad - c.articulation_rad};
  const int n = 20000;
  std::vector<Eigen::Vector3d> errors;
  errors.reserve(n);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int k = 0; k < n; ++k) {
    // Same-axis tilts of the two sections with correlation rho: z_R = rho z_F + sqrt(1 - rho^2) w.
    const double z_roll_f = rng.Normal(), z_pitch_f = rng.Normal();
    const double w = std::sqrt(1.0 - c.correlation * c.correlation);
    const double z_roll_r = c.correlation * z_roll_f + w * rng.Normal();
    const double z_pitch_r = c.correlation * z_pitch_f + w * rng.Normal();
    const double roll[2] = {c.sigma_rad[0] * z_roll_f, c.sigma_rad[2] * z_roll_r};
    const double pitch[2] = {c.sigma_rad[1] * z_pitch_f, c.sigma_rad[3] * z_pitch_r};
    std::array<Eigen::Vector3d, kNumAntennas> p_A;
    for (int i = 0; i < kNumAntennas; ++i) {
      const int s = AntennaLayout::OnFront(i) ? 0 : 1;
      const Eigen::Matrix3d r = (Eigen::AngleAxisd(yaw[s], Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(pitch[s], Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(roll[s], Eigen::Vector3d::UnitX()))
                                    .toRotationMatrix();
      p_A[i] = p_WJ + r * c.layout.p_JA(i);
    }
    if (hinge) {
      errors.push_back(SectionJoint(p_A[0], p_A[1], c.layout, 0) - SectionJoint(p_A[2], p_A[3], c.layout, 1));
    } else {
      errors.push_back(TruckStateFromAntennas(p_A, c.layout, RotationOf(c.model)).p_WC_W - p_WJ);
    }
    mean += errors.back();
  }
  mean /= n;
  TiltResult out;
  const Eigen::LLT<Eigen::Matrix3d> llt(predicted);
  for (const Eigen::Vector3d& e : errors) {
    out.sample += (e - mean) * (e - mean).transpose();
    out.mean_nees += e.dot(llt.solve(e));
  }
  out.sample /= n - 1;
  out.mean_nees /= n;
  return out;
}

void ExpectTiltHonest(const TiltCase& c, std::uint64_t seed, const std::string& what) {
  const Eigen::Matrix3d predicted = ControlPointModelCovariance(c.model, c.layout, c.heading_rad,
                                                                c.heading_rad - c.articulation_rad, c.sigma_rad,
                                                                c.correlation);
  const TiltResult r = TiltMonteCarlo(c, predicted, seed);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(r.sample(a, a) / predicted(a, a), 1.0, 0.06) << what << " axis " << a;
  }
  // The whole matrix (cross terms included) within 6 % in Frobenius norm.
  EXPECT_LT((r.sample - predicted).norm(), 0.06 * predicted.norm()) << what;
  // NEES only where the tilts span all three axes (fewer independent tilts: a singular matrix).
  const Eigen::Vector3d eig = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(predicted).eigenvalues();
  if (eig(0) > 1e-3 * eig(2)) EXPECT_NEAR(r.mean_nees, 3.0, 0.1) << what;
}

TEST(CovarianceTest, YawControlPointModelErrorMatchesMonteCarlo) {
  // The default scenarios' moving tilts, correlation 0.5 (the cross term counts).
  TiltCase c;
  c.sigma_rad = {0.019129, 0.006632, 0.005, 0.011589};
  c.correlation = 0.5;
  c.heading_rad = DegToRad(35);
  c.articulation_rad = DegToRad(-28);
  ExpectTiltHonest(c, 41, "yaw, rho 0.5");
  c.correlation = 1.0;  // the default: both pitches (and rolls) in one
  c.sigma_rad = {0.0, 0.009058, 0.0, 0.009058};
  c.heading_rad = DegToRad(30);
  c.articulation_rad = 0.0;
  ExpectTiltHonest(c, 42, "yaw, standing, rho 1");
}

// Known rolls move the yaw model's control point by the first-order tilt model's own G_s: on a
// truck rolled 0.02 / 0.015 rad (no pitch) the uncorrected formula is centimetres off, the
// corrected one within the second order (|m| phi^2 ~ 1 mm); a sign error would double the miss.
// Each pair stays level in its section, as the tilt model assumes (a pair with a lateral or
// height difference turns its azimuth when rolled, which the yaw formula reads as heading).
TEST(CovarianceTest, RollCorrectionCancelsTheYawModelsRollError) {
  AntennaLayout offset;  // the sections' antennas off the centreline, at different heights
  offset.p_JA1_F_m = {0.6, 0.4, 2.6};
  offset.p_JA2_F_m = {3.4, 0.4, 2.6};
  offset.p_JA3_R_m = {-5.6, -0.5, 2.1};
  offset.p_JA4_R_m = {-1.4, -0.5, 2.1};
  for (const AntennaLayout& layout : {AntennaLayout{}, offset}) {
    const double heading = DegToRad(35), articulation = DegToRad(-28);
    const double yaw[2] = {heading, heading - articulation};
    const std::array<double, 2> roll = {0.02, 0.015};
    const Eigen::Vector3d p_WJ(10.0, -4.0, 0.3);
    std::array<Eigen::Vector3d, kNumAntennas> p_A;
    for (int i = 0; i < kNumAntennas; ++i) {
      const int s = AntennaLayout::OnFront(i) ? 0 : 1;
      const Eigen::Matrix3d r = (Eigen::AngleAxisd(yaw[s], Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(roll[s], Eigen::Vector3d::UnitX()))
                                    .toRotationMatrix();
      p_A[i] = p_WJ + r * layout.p_JA(i);
    }
    const TruckState state = TruckStateFromAntennas(p_A, layout, ControlPointRotation::kYaw);
    const Eigen::Vector3d level = state.p_WC_W - p_WJ;
    const Eigen::Vector3d corrected =
        level + ControlPointRollCorrection(layout, state.heading_rad, state.heading_rear_rad, roll);
    EXPECT_GT(level.norm(), 0.02);
    EXPECT_LT(corrected.norm(), 1e-3) << level.transpose() << " -> " << corrected.transpose();
  }
}

TEST(CovarianceTest, YawPitchModelKeepsOnlyTheRotationAboutEachPair) {
  // Pairs not along x (in-section angles ~18 and ~-11 deg): the ignored axis is the pair's own.
  TiltCase c;
  c.layout.p_JA1_F_m = {0.6, -0.5, 2.5};
  c.layout.p_JA2_F_m = {3.4, 0.4, 2.5};
  c.layout.p_JA3_R_m = {-5.6, 0.3, 2.3};
  c.layout.p_JA4_R_m = {-1.4, -0.5, 2.3};
  c.model = ControlPointModel::kYawPitch;
  c.sigma_rad = {0.02, 0.015, 0.01, 0.02};
  c.correlation = 0.3;
  c.heading_rad = DegToRad(-120);
  c.articulation_rad = DegToRad(20);
  ExpectTiltHonest(c, 43, "yaw_pitch");
  // The same tilts under the yaw model err by far more (pitch * antenna height ~ 4 cm).
  const Eigen::Matrix3d yaw_pitch = ControlPointModelCovariance(c.model, c.layout, c.heading_rad,
                                                                c.heading_rad - c.articulation_rad, c.sigma_rad,
                                                                c.correlation);
  const Eigen::Matrix3d yaw = ControlPointModelCovariance(ControlPointModel::kYaw, c.layout, c.heading_rad,
                                                          c.heading_rad - c.articulation_rad, c.sigma_rad,
                                                          c.correlation);
  EXPECT_GT(yaw.trace(), 1.5 * yaw_pitch.trace());
  EXPECT_TRUE(ControlPointModelCovariance(ControlPointModel::kAttitude, c.layout, 0.0, 0.0, c.sigma_rad, 1.0).isZero());
}

TEST(CovarianceTest, IgnoringTheSectionsTiltCorrelationIsCaught) {
  // Standing truck with equal pitches: assuming independent sections overstates the vertical
  // (the two sections' contributions cancel) and understates the along-track error.
  TiltCase c;
  c.sigma_rad = {0.0, 0.009058, 0.0, 0.009058};
  c.correlation = 1.0;
  const Eigen::Matrix3d wrong = ControlPointModelCovariance(c.model, c.layout, 0.0, 0.0, c.sigma_rad, 0.0);
  const Eigen::Matrix3d right = ControlPointModelCovariance(c.model, c.layout, 0.0, 0.0, c.sigma_rad, 1.0);
  const TiltResult r = TiltMonteCarlo(c, right, 44);
  EXPECT_NEAR(r.sample(0, 0) / right(0, 0), 1.0, 0.06);
  EXPECT_GT(r.sample(0, 0) / wrong(0, 0), 1.6);         // along x: (a + b)^2 vs a^2 + b^2
  EXPECT_LT(r.sample(2, 2) / wrong(2, 2), 0.3);         // vertical: (a - b)^2 vs a^2 + b^2
}

// The hinge factor's weight: the joint mismatch of two level-taken sections under the moving
// tilts (correlated 0.5) against the Monte Carlo of tilted rigid trucks, within 6 %, and
// hinge_sigma_m^2 on the diagonal beside it.
TEST(CovarianceTest, HingeMismatchMatchesMonteCarloOfTiltedTrucks) {
  EstimatorOptions o;
  o.control_point_tilt_sigma_moving_rad = {0.019129, 0.006632, 0.005, 0.011589};
  o.control_point_tilt_correlation = 0.5;
  TiltCase c;
  c.sigma_rad = o.control_point_tilt_sigma_moving_rad;
  c.correlation = o.control_point_tilt_correlation;
  c.heading_rad = DegToRad(35);
  c.articulation_rad = DegToRad(-28);
  const double floor = o.hinge_sigma_m * o.hinge_sigma_m;
  const Eigen::Matrix3d model = HingeMismatchCovariance(o, c.layout, c.heading_rad, c.heading_rad - c.articulation_rad,
                                                        2.0 * o.clas_moving_speed_mps);
  const Eigen::Matrix3d tilt = model - floor * Eigen::Matrix3d::Identity();
  const TiltResult r = TiltMonteCarlo(c, model, 45, /*hinge=*/true);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(r.sample(a, a) / tilt(a, a), 1.0, 0.06) << "axis " << a;
  EXPECT_LT((r.sample - tilt).norm(), 0.06 * tilt.norm());
  // The cross term enters with the opposite sign to the control point's (a difference, not a mean).
  const Eigen::Matrix3d uncorrelated = [&] {
    EstimatorOptions u = o;
    u.control_point_tilt_correlation = 0.0;
    return HingeMismatchCovariance(u, c.layout, c.heading_rad, c.heading_rad - c.articulation_rad, 2.0);
  }();
  EXPECT_GT((uncorrelated - model).norm(), 0.1 * tilt.norm());
}

TEST(CovarianceTest, TiltSigmasFollowTheMeasuredSpeed) {
  EstimatorOptions o;
  o.control_point_tilt_sigma_rad = {0.0, 0.01, 0.0, 0.01};
  o.control_point_tilt_sigma_moving_rad = {0.02, 0.006, 0.0, 0.012};
  o.clas_moving_speed_mps = 1.0;
  EXPECT_EQ(TiltSigmasAt(o, 0.0), o.control_point_tilt_sigma_rad);
  EXPECT_EQ(TiltSigmasAt(o, 3.0), o.control_point_tilt_sigma_moving_rad);
  const SectionTiltSigmas half = TiltSigmasAt(o, 0.5);
  EXPECT_DOUBLE_EQ(half[0], 0.01);
  EXPECT_DOUBLE_EQ(half[1], 0.008);
  const SectionTiltSigmas unknown = TiltSigmasAt(o, std::nan(""));
  EXPECT_DOUBLE_EQ(unknown[0], 0.02);
  EXPECT_DOUBLE_EQ(unknown[1], 0.01);
  EXPECT_DOUBLE_EQ(unknown[3], 0.012);
}

// Antennas whose reported CLAS variance differs (site multipath on the rear pair, 2.15x in sd):
// the common error is one vector, with the variance f * (best antenna's); each antenna's own
// part is the rest of its reported variance. The covariance with the per-antenna fraction
// matches Monte Carlo (N = 3000, 12 % as above); one fraction for all four would put the rear
// antennas' own part at 0.03 of their variance instead of 0.79 (articulation ratio ~ 10).
TEST(CovarianceTest, PerAntennaSharedFractionMatchesMonteCarlo) {
  const AntennaLayout layout;
  EstimatorOptions options = LevelTruck();
  const double f = 0.97;
  options.clas_shared_fraction = options.clas_shared_fraction_moving = f;
  MethodOptions m = ClasOnlyMethod();
  m.clas_loss = RobustLoss::kNone;
  EpochEstimator estimator(m, options, layout);
  SyntheticNoise exact;
  exact.noise_scale = 0.0;
  const SyntheticPose pose{{3, 4, 0}, DegToRad(-50), DegToRad(25)};
  const Eigen::Vector3d best_var(0.02 * 0.02, 0.025 * 0.025, 0.05 * 0.05);
  const double scale2[kNumAntennas] = {1.0, 1.0, 2.15 * 2.15, 2.15 * 2.15};
  RandomStream rng(45, "covariance/per_antenna_fraction");
  RunningStats heading, articulation;
  std::array<RunningStats, 3> cp;
  StateEstimate first;
  for (int k = 0; k < 3000; ++k) {
    GnssEpoch epoch = MakeSyntheticEpoch(layout, pose, exact, &rng);
    epoch.t_sec = 0.1 * k;
    Eigen::Vector3d common;
    for (int a = 0; a < 3; ++a) common(a) = std::sqrt(f * best_var(a)) * rng.Normal();
    for (int i = 0; i < kNumAntennas; ++i) {
      // Reported: the best antenna's variance with its own part scaled by the site multipath.
      const Eigen::Vector3d own_var = (1.0 - f) * best_var + (scale2[i] - 1.0) * best_var;
      const Eigen::Vector3d total = f * best_var + own_var;
      epoch.clas[i].cov_W = total.asDiagonal();
      for (int a = 0; a < 3; ++a) epoch.clas[i].p_W(a) += common(a) + std::sqrt(own_var(a)) * rng.Normal();
    }
    const StateEstimate e = estimator.Solve(epoch);
    ASSERT_TRUE(e.control_point_valid);
    if (k == 0) first = e;
    heading.Add(WrapToPi(e.heading_rad - pose.heading_front_rad));
    articulation.Add(WrapToPi(e.articulation_rad - pose.articulation_rad));
    for (int a = 0; a < 3; ++a) cp[a].Add(e.p_WC_W(a) - pose.p_WJ_W(a));
  }
  EXPECT_NEAR(heading.variance() / first.heading_var_rad2, 1.0, 0.12);
  EXPECT_NEAR(articulation.variance() / first.articulation_var_rad2, 1.0, 0.12);
  // Horizontal: the fraction is taken from the horizontal variances, exact here. Vertical: the
  // same fraction of a variance whose ratio differs (one fraction per factor): within 12 % too.
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(cp[a].variance() / first.cov_WC_W(a, a), 1.0, 0.12) << "axis " << a;
  EXPECT_NEAR(AntennaSharedFraction(f, 1.0, 4.0), f / 4.0, 1e-15);
  EXPECT_DOUBLE_EQ(AntennaSharedFraction(f, 1.0, 0.5), f);  // never above the best's
}

// The covariance model only reports: the paper's estimate is the same bit for bit whatever the
// fractions, tilt sigmas and correlation (proposed has no fault search, so no weight depends on
// them; the control-point model itself is kYaw in both).
TEST(CovarianceTest, CovarianceModelNeverMovesTheProposedEstimate) {
  const AntennaLayout layout;
  EstimatorOptions a;
  a.clas_shared_fraction = 0.973;
  a.clas_shared_fraction_moving = 0.579;
  a.control_point_tilt_sigma_rad = a.control_point_tilt_sigma_moving_rad = SectionTiltSigmas{};
  const EstimatorOptions b;  // today's defaults
  EpochEstimator ea(ProposedMethod(), a, layout), eb(ProposedMethod(), b, layout);
  const SyntheticNoise noise = DependentNoise();
  RandomStream rng(46, "covariance/estimate_unchanged");
  int covariance_differs = 0;
  for (int k = 0; k < 300; ++k) {
    SyntheticPose pose = RandomPose(&rng);
    pose.p_WJ_W = Eigen::Vector3d(0.3 * k, 0.0, 0.0);  // moving at 3 m/s: the moving fractions apply
    GnssEpoch epoch = MakeSyntheticEpoch(layout, pose, noise, &rng);
    epoch.t_sec = 0.1 * k;
    const StateEstimate x = ea.Solve(epoch), y = eb.Solve(epoch);
    ASSERT_EQ(x.heading_valid, y.heading_valid);
    EXPECT_EQ(x.heading_rad, y.heading_rad);
    EXPECT_EQ(x.articulation_rad, y.articulation_rad);
    EXPECT_EQ(x.p_WC_W, y.p_WC_W);
    for (int i = 0; i < kNumAntennas; ++i) EXPECT_EQ(x.p_WA_W[i], y.p_WA_W[i]);
    covariance_differs += x.cov_WC_W != y.cov_WC_W;
  }
  EXPECT_GT(covariance_differs, 290);
}

// The shortcut for relative factors (moving base, length: one product for four blocks) gives
// the covariance bit for bit as the general per-block path, on the proposed problem.
TEST(CovarianceTest, RelativeShortcutIsBitIdenticalToTheGeneralPath) {
  const AntennaLayout layout;
  EpochEstimator estimator(ProposedMethod(), EstimatorOptions(), layout);
  const SyntheticNoise noise = DependentNoise();
  RandomStream rng(47, "covariance/relative_shortcut");
  int relative_factors = 0;
  for (int k = 0; k < 50; ++k) {
    const GnssEpoch epoch = MakeSyntheticEpoch(layout, RandomPose(&rng), noise, &rng);
    EpochProblem p;
    StateVector x;
    StateEstimate est;
    ASSERT_TRUE(estimator.BuildProblem(epoch, &p, &x, &est));
    SolveNewton(p, EstimatorOptions(), &x);
    EpochProblem general = p;
    for (int f = 0; f < general.num_factors; ++f) {
      relative_factors += general.factors[f].relative;
      general.factors[f].relative = false;
    }
    StateMatrix cov, cov_general;
    ASSERT_TRUE(EstimateCovariance(p, x, &cov));
    ASSERT_TRUE(EstimateCovariance(general, x, &cov_general));
    EXPECT_TRUE((cov.array() == cov_general.array()).all()) << "epoch " << k;
  }
  EXPECT_EQ(relative_factors, 50 * (kNumPairs + 2));
}

}  // namespace
}  // namespace adt::est
