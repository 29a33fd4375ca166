// The smoothers end to end on synthetic epochs: exact measurements of a truck at constant
// velocity (every factor, motion prior included, is then satisfied by the truth) must give the
// truth back; method names select the smoother kind; the batch returns one estimate per epoch
// in order and its covariance keeps the CLAS bias (it does not shrink with the number of epochs).
#include "estimator/smoother.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <Eigen/Geometry>
#include <vector>

#include "core/rng.h"
#include "estimator/covariance.h"
#include "estimator/synthetic_epoch.h"

namespace adt::est {
namespace {

// vertical_error_m: an unreported common CLAS height error of this amplitude, period 60 s.
std::vector<GnssEpoch> Drive(int n, double noise_scale, std::vector<SyntheticPose>* poses,
                             double vertical_error_m = 0.0) {
  const AntennaLayout layout;
  RandomStream rng(21, "smoother/drive");
  SyntheticNoise noise;
  noise.noise_scale = noise_scale;
  std::vector<GnssEpoch> out;
  for (int k = 0; k < n; ++k) {
    const double t = 0.05 * k;
    noise.clas_jump_W = Eigen::Vector3d(0.0, 0.0, vertical_error_m * std::sin(2.0 * M_PI * t / 60.0));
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

// The hinge factor (four antennas in one per-epoch factor) inside both smoothers' epochs.
TEST(Smoother, BothKindsWithTheHingeRecoverTruthFromExactData) {
  std::vector<SyntheticPose> poses;
  const std::vector<GnssEpoch> epochs = Drive(200, 0.0, &poses);
  SmootherOptions so;
  so.window_sec = 1.0;
  for (SmootherKind kind : {SmootherKind::kBatch, SmootherKind::kFixedLag}) {
    MethodOptions method = kind == SmootherKind::kBatch ? SmootherBatchMethod() : SmootherFixedLagMethod();
    method.use_hinge = true;
    Smoother s(kind, method, EstimatorOptions{}, so, AntennaLayout{});
    std::vector<StateEstimate> est;
    for (const GnssEpoch& e : epochs) est.push_back(s.Push(e));
    if (kind == SmootherKind::kBatch) est = s.Finish();
    ASSERT_EQ(est.size(), epochs.size());
    EXPECT_EQ(est[100].hinge_verdict, FactorVerdict::kUsed);
    EXPECT_LT(WorstAntennaError(est, poses), 1e-4);
  }
}

// An articulated truck in a steady turn at yaw rate omega whose front axle slides out by
// k u^2 omega (u = omega R, R the front axle's radius) and whose rear bogie rolls: both
// sections rotate rigidly about one centre C, which lies on the rear axle's lateral line and
// at r = (k omega^2 R^2, -R) from the front axle (front frame). The articulation is the root of
// (C - P_rear) . e_rear = 0.
std::vector<SyntheticPose> SteadyTurn(int n, double slip_gain, double* articulation) {
  const double omega = 0.15, radius = 17.0, l_f = 3.4, l_r = 3.45;
  const Eigen::Vector2d front_axle(0.0, 0.0), joint(-l_f, 0.0);
  const Eigen::Vector2d centre = front_axle - Eigen::Vector2d(slip_gain * omega * omega * radius * radius, -radius);
  auto miss = [&](double gamma) {
    const Eigen::Vector2d e_r(std::cos(gamma), -std::sin(gamma));
    return (centre - (joint - l_r * e_r)).dot(e_r);
  };
  double lo = 0.0, hi = 1.2;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (miss(lo) * miss(mid) <= 0.0 ? hi : lo) = mid;
  }
  *articulation = 0.5 * (lo + hi);
  std::vector<SyntheticPose> poses;
  for (int k = 0; k < n; ++k) {
    const double a = omega * 0.05 * k;
    const Eigen::Vector2d j = centre + Eigen::Rotation2Dd(a) * (joint - centre);
    poses.push_back(SyntheticPose{{j.x(), j.y(), 0.3}, a, *articulation});
  }
  return poses;
}

// The slip gain is identified from the per-epoch solution: a planted front-axle gain of
// -0.035 s^2/m (the emulated truck's) is found, the rolling rear bogie's is 0. With noise 0.3 of
// the synthetic defaults the gain's sd over 100 s is ~8e-4 s^2/m (lateral velocity noise
// ~1 cm/s per 0.5 s sample, 200 independent samples of u^2 omega ~ 1 m/s^2): 5e-3 is > 6 sd,
// and pure rolling (gain 0) or a sign error misses by 0.035.
TEST(Smoother, IdentifiesAPlantedAxleSlipGain) {
  double articulation = 0.0;
  const std::vector<SyntheticPose> poses = SteadyTurn(2000, -0.035, &articulation);
  ASSERT_GT(articulation, 0.3);  // a real turn: ~20 deg
  const AntennaLayout layout;
  RandomStream rng(5, "smoother/slip");
  SyntheticNoise noise;
  noise.noise_scale = 0.3;
  Smoother s(SmootherKind::kBatch, SmootherBatchMethod(), EstimatorOptions{}, SmootherOptions{}, layout);
  for (std::size_t k = 0; k < poses.size(); ++k) {
    GnssEpoch e = MakeSyntheticEpoch(layout, poses[k], noise, &rng);
    e.t_sec = 0.05 * static_cast<double>(k);
    s.Push(e);
  }
  EXPECT_NEAR(s.report().slip_gain_s2pm[0], -0.035, 5e-3);
  EXPECT_NEAR(s.report().slip_gain_s2pm[1], 0.0, 5e-3);
  SmootherOptions off;
  off.axle_slip_gain_sigma_s2pm = 0.0;  // pure rolling: nothing identified
  Smoother rolling(SmootherKind::kBatch, SmootherBatchMethod(), EstimatorOptions{}, off, layout);
  for (std::size_t k = 0; k < 100; ++k) {
    GnssEpoch e = MakeSyntheticEpoch(layout, poses[k], noise, &rng);
    e.t_sec = 0.05 * static_cast<double>(k);
    rolling.Push(e);
  }
  EXPECT_EQ(rolling.report().slip_gain_s2pm[0], 0.0);
}

// The poses of a steady turn whose front section rolls by gain a plus `wobble_rad` sin(2 pi t /
// 20 s): a roll the lateral acceleration does not explain, as baseline multipath that follows
// the truck's orientation makes the attitude rolls.
std::vector<SyntheticPose> RolledTurn(const std::vector<SyntheticPose>& level_poses, double gain, double dt,
                                      double wobble_rad, double* last_roll) {
  const AntennaLayout layout;
  std::vector<SyntheticPose> rolled = level_poses;
  double planted = 0.0;
  for (std::size_t k = 0; k + 1 < rolled.size(); ++k) {
    // u omega of the front antennas' midpoint (level geometry), as the smoother measures it.
    const auto p0 = SyntheticAntennaPositions(layout, level_poses[k]);
    const auto p1 = SyntheticAntennaPositions(layout, level_poses[k + 1]);
    const Eigen::Vector3d v = 0.5 * ((p1[0] + p1[1]) - (p0[0] + p0[1])) / dt;
    const double psi = level_poses[k].heading_front_rad;
    const double omega = (level_poses[k + 1].heading_front_rad - psi) / dt;
    planted = gain * (v.x() * std::cos(psi) + v.y() * std::sin(psi)) * omega;
    rolled[k].roll_front_rad = planted + wobble_rad * std::sin(2.0 * M_PI * dt * static_cast<double>(k) / 20.0);
  }
  rolled.back().roll_front_rad = rolled[rolled.size() - 2].roll_front_rad;
  *last_roll = planted;
  return rolled;
}

// Mean lateral control-point error of the batch away from its ends; the same noise draws for
// every run (the noise does not depend on the pose).
double BatchLateralControlPointError(const std::vector<SyntheticPose>& poses, double dt, double gain_sigma,
                                     SmootherReport* report) {
  const AntennaLayout layout;
  RandomStream rng(6, "smoother/roll");
  SyntheticNoise noise;
  noise.noise_scale = 0.3;
  SmootherOptions so;
  so.body_roll_gain_sigma_radpmps2 = gain_sigma;
  Smoother s(SmootherKind::kBatch, SmootherBatchMethod(), EstimatorOptions{}, so, layout);
  for (std::size_t k = 0; k < poses.size(); ++k) {
    GnssEpoch e = MakeSyntheticEpoch(layout, poses[k], noise, &rng);
    e.t_sec = dt * static_cast<double>(k);
    s.Push(e);
  }
  const std::vector<StateEstimate> est = s.Finish();
  *report = s.report();
  double sum = 0.0;
  int n = 0;
  for (std::size_t k = 200; k + 200 < est.size(); ++k) {
    const double psi = poses[k].heading_front_rad;
    const Eigen::Vector3d d = est[k].p_WC_W - poses[k].p_WJ_W;
    sum += -std::sin(psi) * d.x() + std::cos(psi) * d.y();
    ++n;
  }
  return sum / n;
}

// A steady turn (lateral acceleration ~0.4 m/s^2, articulation ~20 deg, so the joint shows the
// rolls) with the front section rolled by a planted 0.06 rad per m/s^2 (the emulated truck's
// 0.0611): the gain is identified from the attitude form's rolls (0.0597), the rear's is ~0, and
// the control point, which the level-section formula puts 28.7 mm off laterally (h 2.5 m x roll
// 1.3 deg / 2), comes back to where the same noise puts it without any roll (3.0 mm: the batch's
// own bias in this turn; 0.005 mm apart); with the model off it stays off.
TEST(Smoother, IdentifiesAPlantedBodyRollAndCorrectsTheControlPoint) {
  double articulation = 0.0;
  const std::vector<SyntheticPose> level_poses = SteadyTurn(1200, 0.0, &articulation);
  constexpr double kGain = 0.06, kDt = 0.05;
  double planted = 0.0;
  const std::vector<SyntheticPose> rolled = RolledTurn(level_poses, kGain, kDt, 0.0, &planted);
  ASSERT_GT(planted, 0.015);  // ~1.3 deg
  SmootherReport on, off, reference;
  const double with_model = BatchLateralControlPointError(rolled, kDt, 0.1, &on);
  const double level = BatchLateralControlPointError(rolled, kDt, 0.0, &off);
  const double no_roll = BatchLateralControlPointError(level_poses, kDt, 0.0, &reference);
  std::printf("body roll: gains front %.4f rear %.4f rad/(m/s^2), residual %.2f / %.2f x the noise model's; mean "
              "lateral control-point error %.2f mm with the model, %.2f mm without, %.2f mm with no roll planted\n",
              on.roll_gain_radpmps2[0], on.roll_gain_radpmps2[1], on.roll_residual_ratio[0], on.roll_residual_ratio[1],
              1e3 * with_model, 1e3 * level, 1e3 * no_roll);
  EXPECT_NEAR(on.roll_gain_radpmps2[0], kGain, 0.006);
  EXPECT_NEAR(on.roll_gain_radpmps2[1], 0.0, 0.006);
  EXPECT_TRUE(on.roll_applied[0] && on.roll_applied[1]);
  // The batch applies its final gains to every output epoch.
  EXPECT_GT(on.control_point_epochs, 1000);
  EXPECT_EQ(on.roll_applied_epochs[0], on.control_point_epochs);
  EXPECT_EQ(off.roll_gain_radpmps2[0], 0.0);
  EXPECT_GT(std::abs(level - no_roll), 0.02) << "the level-section formula is off by the roll";
  EXPECT_LT(std::abs(with_model - no_roll), 0.001) << with_model << " against " << no_roll;
}

// The self-check: the same turn with a roll that k a does not explain (a 0.02 rad wobble, twice
// the samples' noise) leaves residuals beyond the noise model, so the gain is not applied and
// the control point is the level formula's.
TEST(Smoother, RollTheLateralAccelerationDoesNotExplainIsNotApplied) {
  double articulation = 0.0;
  const std::vector<SyntheticPose> level_poses = SteadyTurn(1200, 0.0, &articulation);
  constexpr double kDt = 0.05;
  double planted = 0.0;
  const std::vector<SyntheticPose> wobbling = RolledTurn(level_poses, 0.06, kDt, 0.02, &planted);
  SmootherReport on, off;
  const double with_model = BatchLateralControlPointError(wobbling, kDt, 0.1, &on);
  const double level = BatchLateralControlPointError(wobbling, kDt, 0.0, &off);
  std::printf("wobbling roll: gains front %.4f rear %.4f, residual %.2f / %.2f x the noise model's, applied %d / %d; "
              "mean lateral control-point error %.3f mm with the model, %.3f mm without\n",
              on.roll_gain_radpmps2[0], on.roll_gain_radpmps2[1], on.roll_residual_ratio[0], on.roll_residual_ratio[1],
              on.roll_applied[0] ? 1 : 0, on.roll_applied[1] ? 1 : 0, 1e3 * with_model, 1e3 * level);
  EXPECT_GT(on.roll_residual_ratio[0], SmootherOptions{}.body_roll_max_residual_ratio);
  EXPECT_FALSE(on.roll_applied[0]);
  EXPECT_EQ(on.roll_applied_epochs[0], 0);
  EXPECT_EQ(on.roll_applied_epochs[1], on.control_point_epochs);
  // The rear's gain (near zero, its samples pass) is all that is left of the model.
  EXPECT_LT(std::abs(on.roll_gain_radpmps2[1]), 0.002);
  EXPECT_NEAR(with_model, level, 1e-4);
}

// A truck standing pitched on a grade (0.01 rad both sections; the emulated one stands at
// 0.0091), exact data: the yaw formula takes the sections level and puts the control point
// 2.5 cm along the heading; with standing_pitch the pair heights give the pitch and the control
// point lands on the joint. Both smoothers; the worst control-point error after the first
// second (the standstill test needs one).
TEST(Smoother, StandingPitchPutsTheControlPointOfAPitchedTruckOnTheJoint) {
  const AntennaLayout layout;
  SyntheticPose pose{{3.0, -2.0, 0.4}, 0.5, 0.2};
  pose.pitch_front_rad = 0.01;
  pose.pitch_rear_rad = 0.01;
  SyntheticNoise noise;
  noise.noise_scale = 0.0;
  RandomStream rng(9, "smoother/pitch");
  std::vector<GnssEpoch> epochs;
  for (int k = 0; k < 200; ++k) {
    epochs.push_back(MakeSyntheticEpoch(layout, pose, noise, &rng));
    epochs.back().t_sec = 0.05 * k;
  }
  auto run = [&](SmootherKind kind, bool standing_pitch) {
    SmootherOptions o;
    o.standing_pitch = standing_pitch;
    Smoother s(kind, SmootherBatchMethod(), EstimatorOptions{}, o, layout);
    std::vector<StateEstimate> est;
    for (const GnssEpoch& e : epochs) est.push_back(s.Push(e));
    if (kind == SmootherKind::kBatch) est = s.Finish();
    return est;
  };
  for (SmootherKind kind : {SmootherKind::kBatch, SmootherKind::kFixedLag}) {
    const std::vector<StateEstimate> with = run(kind, true), without = run(kind, false);
    ASSERT_EQ(with.size(), without.size());
    double with_m = 0.0, without_m = 0.0, along_var_with_m2 = 0.0, along_var_without_m2 = 0.0;
    const Eigen::Vector3d along(std::cos(pose.heading_front_rad), std::sin(pose.heading_front_rad), 0.0);
    for (std::size_t k = 20; k < with.size(); ++k) {
      ASSERT_TRUE(with[k].control_point_valid && without[k].control_point_valid) << k;
      with_m = std::max(with_m, (with[k].p_WC_W - pose.p_WJ_W).norm());
      without_m = std::max(without_m, (without[k].p_WC_W - pose.p_WJ_W).norm());
      // The angles are the configured model's either way.
      EXPECT_EQ(with[k].heading_rad, without[k].heading_rad) << k;
      EXPECT_EQ(with[k].articulation_rad, without[k].articulation_rad) << k;
      along_var_with_m2 = std::max(along_var_with_m2, along.dot(with[k].cov_WC_W * along));
      along_var_without_m2 = std::max(along_var_without_m2, along.dot(without[k].cov_WC_W * along));
    }
    std::printf("standing pitched 0.01 rad, %s: control point %.3f mm off with standing_pitch, %.1f mm without; "
                "sigma along the heading %.2f / %.2f mm\n",
                kind == SmootherKind::kBatch ? "batch" : "fixed lag", 1e3 * with_m, 1e3 * without_m,
                1e3 * std::sqrt(along_var_with_m2), 1e3 * std::sqrt(along_var_without_m2));
    EXPECT_LT(with_m, 5e-4);
    EXPECT_GT(without_m, 0.02);  // 2.4 m of antenna height times 0.01 rad, about
    // The pitch it now models leaves the covariance (the yaw formula's carries the standing
    // truck's pitch sigma along the heading).
    EXPECT_LT(along_var_with_m2, 0.75 * along_var_without_m2);  // measured 0.54 (batch), 0.57 (fixed lag)
  }
}

// A start from rest (1 m/s^2 for 3 s, then constant speed), exact data: with the along-heading
// PSD fixed at its cruise value the motion prior fights the acceleration and the batch's
// antennas leave the truth by centimetres; with the PSD raised by the measured acceleration they
// stay at the sub-millimetre level.
TEST(Smoother, BatchFollowsAStartFromRest) {
  const AntennaLayout layout;
  const double heading = 0.6;
  std::vector<SyntheticPose> poses;
  std::vector<GnssEpoch> epochs;
  RandomStream rng(8, "smoother/start");
  SyntheticNoise noise;
  noise.noise_scale = 0.0;
  for (int k = 0; k < 200; ++k) {
    const double t = 0.05 * k;
    const double s = t < 3.0 ? 0.5 * t * t : 4.5 + 3.0 * (t - 3.0);
    poses.push_back(SyntheticPose{{2.0 + s * std::cos(heading), -1.0 + s * std::sin(heading), 0.3}, heading, 0.0});
    epochs.push_back(MakeSyntheticEpoch(layout, poses.back(), noise, &rng));
    epochs.back().t_sec = t;
  }
  auto worst = [&](const SmootherOptions& o) {
    Smoother s(SmootherKind::kBatch, SmootherBatchMethod(), EstimatorOptions{}, o, layout);
    for (const GnssEpoch& e : epochs) s.Push(e);
    return WorstAntennaError(s.Finish(), poses);
  };
  SmootherOptions fixed;
  fixed.acceleration_persistence_sec = 0.0;
  const double adaptive_m = worst(SmootherOptions{}), fixed_m = worst(fixed);
  EXPECT_LT(adaptive_m, 1e-3);  // measured 0.11 mm
  EXPECT_GT(fixed_m, 0.02);     // measured 12 cm
}

// A CLAS outage of all four antennas (status single, 2 s) with the baselines kept: the window's
// states keep them (the per-epoch problem alone has nothing to anchor them and leaves them out),
// so the fixed lag's output stays valid and on the truth (exact data, straight drive).
TEST(Smoother, BaselinesCarryTheFixedLagThroughAClasOutage) {
  std::vector<SyntheticPose> poses;
  std::vector<GnssEpoch> epochs = Drive(200, 0.0, &poses);
  for (int k = 120; k < 160; ++k) {
    for (auto& c : epochs[k].clas) c.status = FixStatus::kSingle;
  }
  Smoother s(SmootherKind::kFixedLag, SmootherFixedLagMethod(), EstimatorOptions{}, SmootherOptions{}, AntennaLayout{});
  std::vector<StateEstimate> est;
  for (const GnssEpoch& e : epochs) est.push_back(s.Push(e));
  for (int k = 120; k < 160; ++k) {
    for (int m = 0; m < kNumPairs; ++m) ASSERT_EQ(est[k].moving_base_verdict[m], FactorVerdict::kUsed) << k;
    ASSERT_EQ(est[k].clas_verdict[0], FactorVerdict::kAbsent);
    EXPECT_NEAR(est[k].heading_rad, std::atan2(1.0, 2.0), 1e-6);
  }
  EXPECT_LT(WorstAntennaError(est, poses), 1e-4);
}

// The method's defences decide inside the window: a 3 cm wrong fix held on pair 1-2 from epoch
// 100 is excluded by the per-epoch fault search with its reason and kept out of the smoother,
// whose heading then stays near its clean level; with the Huber kernel alone it is pulled by the
// held offset for as long as it lasts.
TEST(Smoother, MethodDefencesKeepAHeldWrongFixOutOfTheWindow) {
  // Receivers as the emulator's defaults: mm baselines sharing per-antenna carrier errors, CLAS
  // mostly common.
  SyntheticNoise noise;
  noise.mb_per_antenna = true;
  noise.mb_sigma_h_m = 0.0025;
  noise.mb_sigma_v_m = 0.007;
  noise.clas_common_fraction = 0.97;
  RandomStream rng(31, "smoother/held");
  std::vector<SyntheticPose> poses;
  std::vector<GnssEpoch> epochs;
  for (int k = 0; k < 400; ++k) {
    const double t = 0.05 * k;
    poses.push_back(SyntheticPose{{5.0 + 2.0 * t, -3.0 + 1.0 * t, 0.3}, std::atan2(1.0, 2.0), 0.0});
    epochs.push_back(MakeSyntheticEpoch(AntennaLayout{}, poses.back(), noise, &rng));
    epochs.back().t_sec = t;
    if (k >= 100) epochs.back().moving_base[0].b_W += Eigen::Vector3d(0.0, 0.03, 0.0);
  }
  // Heading RMS over the clean epochs 20..99 (after the start) and over the held span.
  auto run = [&](bool defended, int* excluded, double* clean_rad) {
    MethodOptions m = SmootherFixedLagMethod();
    m.fault_search = defended;
    Smoother s(SmootherKind::kFixedLag, m, EstimatorOptions{}, SmootherOptions{}, AntennaLayout{});
    double sq = 0.0, clean_sq = 0.0;
    *excluded = 0;
    for (int k = 0; k < 400; ++k) {
      const StateEstimate e = s.Push(epochs[k]);
      const double d = std::remainder(e.heading_rad - poses[k].heading_front_rad, 2.0 * M_PI);
      if (k >= 20 && k < 100) clean_sq += d * d;
      if (k < 100) continue;
      sq += d * d;
      *excluded += e.moving_base_verdict[0] == FactorVerdict::kRejected &&
                   e.moving_base_reason[0] != FactorReason::kBadData && e.moving_base_reason[0] != FactorReason::kNone;
    }
    *clean_rad = std::sqrt(clean_sq / 80.0);
    return std::sqrt(sq / 300.0);
  };
  int excluded_defended = 0, excluded_kernel = 0;
  double clean_defended = 0.0, clean_kernel = 0.0;
  const double defended_rad = run(true, &excluded_defended, &clean_defended);
  const double kernel_rad = run(false, &excluded_kernel, &clean_kernel);
  EXPECT_GE(excluded_defended, 290);  // measured: all 300
  EXPECT_EQ(excluded_kernel, 0);
  // Measured: defended 1.14 x its clean RMS, kernel alone 2.31 x.
  EXPECT_LT(defended_rad, 1.5 * clean_defended);
  EXPECT_GT(kernel_rad, 1.8 * clean_kernel);
}

// The common CLAS bias is not observable from the measurements: after 10 s of data the control
// point's reported sd must stay near the bias process's stationary sd (~2.4 cm horizontally at
// standstill scaled by the synthetic CLAS sigma), not shrink towards sigma / sqrt(200).
TEST(Smoother, BatchCovarianceKeepsTheCommonBias) {
  const std::vector<GnssEpoch> epochs = Drive(200, 1.0, nullptr);
  // The synthetic sections have exactly the modelled attitude: no unmodelled tilt to add.
  EstimatorOptions options;
  options.control_point_tilt_sigma_rad = options.control_point_tilt_sigma_moving_rad = SectionTiltSigmas{};
  Smoother s(SmootherKind::kBatch, SmootherBatchMethod(), options, SmootherOptions{}, AntennaLayout{});
  for (const GnssEpoch& e : epochs) s.Push(e);
  const std::vector<StateEstimate> est = s.Finish();
  const double sd_e = std::sqrt(est[100].cov_WC_W(0, 0));
  // Synthetic CLAS sigma 2.5 cm horizontal; the moving fractions put ~58 % of it in the common
  // bias: sd >= 0.7 * 2.5 * sqrt(0.58) cm would fail for a smoother without bias states (~2 mm).
  EXPECT_GT(sd_e, 0.7 * 0.025 * std::sqrt(0.58));
  EXPECT_LT(sd_e, 0.025);
}

// A truck standing for 120 s (5 Hz) under a slowly varying common CLAS error the receivers do
// not report (3 cm, period 60 s, like the common bias): with the standstill the smoothed control
// point stays put, without it (the constant-velocity prior alone) it follows the error.
std::string Fmt(const Eigen::Vector3d& v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.4f %.4f %.4f", v.x(), v.y(), v.z());
  return buf;
}

std::vector<GnssEpoch> Stand(int n, double amplitude_m, std::vector<SyntheticPose>* poses) {
  const AntennaLayout layout;
  RandomStream rng(22, "smoother/stand");
  SyntheticNoise noise;
  noise.noise_scale = 0.1;
  std::vector<GnssEpoch> out;
  for (int k = 0; k < n; ++k) {
    const double t = 0.2 * k, w = 2.0 * M_PI * t / 60.0;
    noise.clas_jump_W = amplitude_m * Eigen::Vector3d(std::sin(w), std::cos(w), 0.5 * std::sin(w));
    const SyntheticPose pose{{12.0, -4.0, 0.3}, 0.4, 0.2};
    GnssEpoch e = MakeSyntheticEpoch(layout, pose, noise, &rng);
    e.t_sec = t;
    out.push_back(e);
    poses->push_back(pose);
  }
  return out;
}

TEST(Smoother, StandstillHoldsTheControlPointAgainstASlowCommonError) {
  std::vector<SyntheticPose> poses;
  const double amplitude = 0.03;
  const std::vector<GnssEpoch> epochs = Stand(600, amplitude, &poses);
  const AntennaLayout layout;
  for (const SmootherKind kind : {SmootherKind::kBatch, SmootherKind::kFixedLag}) {
    // Spread (largest minus smallest) of the control-point error per axis over the last 90 s.
    auto spread = [&](double standstill_speed_mps, int* standing) {
      SmootherOptions so;
      so.standstill_speed_mps = standstill_speed_mps;
      Smoother s(kind, kind == SmootherKind::kBatch ? SmootherBatchMethod() : SmootherFixedLagMethod(),
                 EstimatorOptions(), so, layout);
      std::vector<StateEstimate> est;
      for (const GnssEpoch& e : epochs) est.push_back(s.Push(e));
      if (kind == SmootherKind::kBatch) est = s.Finish();
      *standing = s.report().standing_transitions;
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
      for (std::size_t k = 150; k < est.size(); ++k) {
        EXPECT_TRUE(est[k].control_point_valid);
        const Eigen::Vector3d e = est[k].p_WC_W - poses[k].p_WJ_W;
        lo = lo.cwiseMin(e);
        hi = hi.cwiseMax(e);
      }
      return Eigen::Vector3d(hi - lo);
    };
    int standing = 0, none = 0;
    const Eigen::Vector3d held = spread(SmootherOptions().standstill_speed_mps, &standing);
    const Eigen::Vector3d followed = spread(0.0, &none);
    const std::string name = kind == SmootherKind::kBatch ? "batch" : "fixed lag";
    EXPECT_GT(standing, 590) << name;  // all but the first second (the speed needs its window)
    EXPECT_EQ(none, 0) << name;
    // The error spans 2 x amplitude per horizontal axis; held, a fraction of it is left: the
    // batch sees the whole standstill, the fixed lag (a filter) only its past, so its average
    // still moves as the standstill goes on (measured: batch 0.28, fixed lag 0.67 x amplitude).
    const double bound = kind == SmootherKind::kBatch ? 0.35 : 1.0;
    EXPECT_LT(held.head<2>().maxCoeff(), bound * amplitude) << name << " held " << held.transpose();
    std::printf("%s: spread held %s followed %s m\n", name.c_str(), Fmt(held).c_str(), Fmt(followed).c_str());
    EXPECT_GT(followed.head<2>().minCoeff(), 1.0 * amplitude) << name << " followed " << followed.transpose();
  }
}

// On a level site the smoothers hold the mean antenna height while driving: an unreported 3 cm
// common CLAS height error of 60 s period moves the batch's control point by a fraction of it
// (level_ground_sigma_mps), and by most of it without (nothing else measures height).
TEST(Smoother, LevelGroundHoldsTheHeightWhileDriving) {
  std::vector<SyntheticPose> poses;
  const double amplitude = 0.03;
  const std::vector<GnssEpoch> epochs = Drive(800, 0.1, &poses, amplitude);  // 40 s
  auto spread_u = [&](double level_sigma_mps) {
    SmootherOptions so;
    so.level_ground_sigma_mps = level_sigma_mps;
    Smoother s(SmootherKind::kBatch, SmootherBatchMethod(), EstimatorOptions(), so, AntennaLayout{});
    for (const GnssEpoch& e : epochs) s.Push(e);
    const std::vector<StateEstimate> est = s.Finish();
    double lo = 1e9, hi = -1e9;
    for (std::size_t k = 200; k < est.size(); ++k) {  // 10-40 s: the error spans 1.7 x amplitude
      EXPECT_TRUE(est[k].control_point_valid);
      const double e = est[k].p_WC_W.z() - poses[k].p_WJ_W.z();
      lo = std::min(lo, e);
      hi = std::max(hi, e);
    }
    return hi - lo;
  };
  const double held = spread_u(0.002), followed = spread_u(0.0);
  std::printf("level ground: height spread held %.4f followed %.4f m\n", held, followed);
  EXPECT_LT(held, 0.35 * amplitude);
  EXPECT_GT(followed, 1.0 * amplitude);
}

TEST(Smoother, DrivingIsNeverTakenForAStandstill) {
  const std::vector<GnssEpoch> epochs = Drive(200, 1.0, nullptr);  // 2.2 m/s, 10 s
  for (const SmootherKind kind : {SmootherKind::kBatch, SmootherKind::kFixedLag}) {
    Smoother s(kind, kind == SmootherKind::kBatch ? SmootherBatchMethod() : SmootherFixedLagMethod(),
               EstimatorOptions(), SmootherOptions{}, AntennaLayout{});
    for (const GnssEpoch& e : epochs) s.Push(e);
    if (kind == SmootherKind::kBatch) s.Finish();
    EXPECT_EQ(s.report().standing_transitions, 0);
  }
}

// A smoother of `kind` with `so` over `epochs`: its estimates (the batch's from Finish()) and report.
std::vector<StateEstimate> RunSmoother(SmootherKind kind, const SmootherOptions& so,
                                       const std::vector<GnssEpoch>& epochs, SmootherReport* report) {
  Smoother s(kind, kind == SmootherKind::kBatch ? SmootherBatchMethod() : SmootherFixedLagMethod(),
             EstimatorOptions{}, so, AntennaLayout{});
  std::vector<StateEstimate> est;
  for (const GnssEpoch& e : epochs) est.push_back(s.Push(e));
  if (kind == SmootherKind::kBatch) est = s.Finish();
  *report = s.report();
  return est;
}

// A truck creeping sideways as on a crossfall (4 cm/s to the left of its heading, straight, 30 s
// at 10 Hz, exact data): the non-holonomic factor, held at zero lateral velocity, pulls the
// antennas off the exact CLAS track (55.5 / 28.8 mm, batch / fixed lag); with the crab it allows
// (the median of the per-epoch track's window) the batch follows it exactly and the fixed lag to
// 3.2 mm. Without creep, white CLAS noise and a slow common CLAS error across the track (3 cm,
// 60 s period: up to 3 mm/s sideways) allow a crab on 6 / 0 of 600 section epochs (bound 2 %: the
// gate does not count the white noise the median keeps, 2.5 cm per epoch in the synthetic CLAS,
// millimetres in real CLAS); without the gate on 600 / 592.
std::vector<SyntheticPose> Creep(int n, double dt, double creep_mps) {
  std::vector<SyntheticPose> poses;
  const double psi = std::atan2(1.0, 2.0);
  const Eigen::Vector3d along(std::cos(psi), std::sin(psi), 0.0), left(-std::sin(psi), std::cos(psi), 0.0);
  for (int k = 0; k < n; ++k) {
    const double t = dt * k;
    poses.push_back({Eigen::Vector3d(5.0, -3.0, 0.3) + t * (2.2 * along + creep_mps * left), psi, 0.0});
  }
  return poses;
}

TEST(Smoother, CrabLetsTheTrackCreepSideways) {
  const AntennaLayout layout;
  const double dt = 0.1;  // 10 Hz: the windows hold enough samples, at a quarter of 20 Hz's cost
  const std::vector<SyntheticPose> poses = Creep(300, dt, 0.04);
  std::vector<GnssEpoch> epochs;
  RandomStream rng(7, "smoother/creep");
  SyntheticNoise exact;
  exact.noise_scale = 0.0;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    epochs.push_back(MakeSyntheticEpoch(layout, poses[k], exact, &rng));
    epochs.back().t_sec = dt * static_cast<double>(k);
  }
  for (const SmootherKind kind : {SmootherKind::kBatch, SmootherKind::kFixedLag}) {
    std::array<double, 2> worst{};
    for (const bool crab : {true, false}) {
      SmootherOptions so;
      if (!crab) so.crab_window_sec = 0.0;
      SmootherReport report;
      const std::vector<StateEstimate> est = RunSmoother(kind, so, epochs, &report);
      // From 5 s on. The fixed lag's causal window needs about 2.5 s of track before a 4 cm/s
      // creep stands out of the CLAS noise its gate assumes; what the factor pulled before that
      // sits in the bias states and decays with their 30 s.
      const std::size_t from = 50;
      for (std::size_t k = from; k < est.size(); ++k) {
        const auto truth = SyntheticAntennaPositions(layout, poses[k]);
        for (int i = 0; i < kNumAntennas; ++i) {
          worst[crab] = std::max(worst[crab], (est[k].p_WA_W[i] - truth[i]).head<2>().norm());
        }
      }
      if (crab) {
        EXPECT_GT(report.crab_epochs[0], 250);
        EXPECT_NEAR(report.crab_max_mps[0], 0.04, 1e-6);
      }
    }
    std::printf("%s: worst horizontal antenna error %.3f mm with the crab, %.1f mm without\n",
                kind == SmootherKind::kBatch ? "batch" : "fixed lag", 1e3 * worst[1], 1e3 * worst[0]);
    EXPECT_LT(worst[1], kind == SmootherKind::kBatch ? 1e-4 : 1e-2);
    EXPECT_GT(worst[0], 5.0 * worst[1]);
  }
  // No creep: white CLAS noise and a slow common error across the track.
  const double psi = poses[0].heading_front_rad;
  const std::vector<SyntheticPose> straight = Creep(300, dt, 0.0);
  std::vector<GnssEpoch> level;
  RandomStream level_rng(9, "smoother/level");
  SyntheticNoise noise;
  for (std::size_t k = 0; k < straight.size(); ++k) {
    const double t = dt * static_cast<double>(k), e = 0.03 * std::sin(2.0 * M_PI * t / 60.0);
    noise.clas_jump_W = Eigen::Vector3d(-e * std::sin(psi), e * std::cos(psi), 0.0);
    level.push_back(MakeSyntheticEpoch(layout, straight[k], noise, &level_rng));
    level.back().t_sec = t;
  }
  for (const SmootherKind kind : {SmootherKind::kBatch, SmootherKind::kFixedLag}) {
    std::array<int, 2> crabs{};
    for (const bool gate : {true, false}) {
      SmootherOptions so;
      if (!gate) so.crab_min_sigmas = 0.0;
      SmootherReport report;
      RunSmoother(kind, so, level, &report);
      crabs[gate] = report.crab_epochs[0] + report.crab_epochs[1];
    }
    const int section_epochs = 2 * static_cast<int>(straight.size());
    std::printf("%s, no creep: crab on %d of %d section epochs, %d without the gate\n",
                kind == SmootherKind::kBatch ? "batch" : "fixed lag", crabs[1], section_epochs, crabs[0]);
    EXPECT_LE(crabs[1], section_epochs / 50);      // 2 %
    EXPECT_GT(crabs[0], section_epochs / 2);       // the ungated median is never exactly zero
  }
}

// A CLAS re-fix 30 cm to the left of a straight, level drive (unreported, all antennas, exact data
// otherwise) moves the per-epoch track sideways at one instant: a window mean would read it as a
// creep of 30 cm / 10 s = 3 cm/s, above the gate; the median of the window's samples, of which only
// those straddling the step move, allows none.
TEST(Smoother, AClasJumpIsNotACrab) {
  const AntennaLayout layout;
  const double dt = 0.1;
  const std::vector<SyntheticPose> poses = Creep(300, dt, 0.0);
  const double psi = poses[0].heading_front_rad;
  RandomStream rng(8, "smoother/jump");
  SyntheticNoise noise;
  noise.noise_scale = 0.0;
  std::vector<GnssEpoch> epochs;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    noise.clas_jump_W = k >= 150 ? Eigen::Vector3d(-0.3 * std::sin(psi), 0.3 * std::cos(psi), 0.0)
                                 : Eigen::Vector3d::Zero();
    epochs.push_back(MakeSyntheticEpoch(layout, poses[k], noise, &rng));
    epochs.back().t_sec = dt * static_cast<double>(k);
  }
  for (const SmootherKind kind : {SmootherKind::kBatch, SmootherKind::kFixedLag}) {
    SmootherReport report;
    RunSmoother(kind, SmootherOptions{}, epochs, &report);
    EXPECT_EQ(report.crab_epochs[0] + report.crab_epochs[1], 0);
  }
}

// The control point's reported covariance carries the same model error (the sections' tilt the
// control-point model ignores) as the per-epoch methods': with the default tilts it exceeds the
// tilt-free one by exactly ControlPointModelCovariance at the epoch's headings and speed (the
// synthetic truck drives at sqrt(5) m/s, above the full-growth speed).
TEST(Smoother, ControlPointCovarianceCarriesTheModelError) {
  const std::vector<GnssEpoch> epochs = Drive(200, 1.0, nullptr);
  EstimatorOptions tilted, level;
  level.control_point_tilt_sigma_rad = level.control_point_tilt_sigma_moving_rad = SectionTiltSigmas{};
  auto solve = [&](const EstimatorOptions& o) {
    Smoother s(SmootherKind::kBatch, SmootherBatchMethod(), o, SmootherOptions{}, AntennaLayout{});
    for (const GnssEpoch& e : epochs) s.Push(e);
    return s.Finish();
  };
  const std::vector<StateEstimate> a = solve(tilted), b = solve(level);
  const StateEstimate& e = a[150];
  ASSERT_TRUE(e.control_point_valid);
  // The body-roll model (on by default) leaves only its residual roll in the model error.
  SectionTiltSigmas tilt = TiltSigmasAt(tilted, std::sqrt(5.0));
  tilt[0] = std::min(tilt[0], SmootherOptions{}.body_roll_residual_sigma_rad);
  tilt[2] = std::min(tilt[2], SmootherOptions{}.body_roll_residual_sigma_rad);
  const Eigen::Matrix3d expected =
      ControlPointModelCovariance(tilted.control_point_model, AntennaLayout{}, e.heading_rad,
                                  e.heading_rad - e.articulation_rad, tilt, tilted.control_point_tilt_correlation);
  ASSERT_GT(expected.trace(), 1e-5);  // centimetres: the check can fail
  EXPECT_LT((a[150].cov_WC_W - b[150].cov_WC_W - expected).cwiseAbs().maxCoeff(), 1e-9);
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

namespace adt::est {
namespace {

// The closed form against a Monte Carlo of the model it states: a share c of each sample's
// variance first-order Gauss-Markov (phi 0.99: 5 s at 20 Hz), the rest white, averaged by the
// exponential filter of n samples' worth. 2e6 samples: the variance's relative standard error is
// about 2 % (correlation time of the filtered sequence ~ 100 samples); without the correlation
// the ratio would be 1, against 2.9 and 8.9 here.
TEST(Smoother, CorrelatedAverageInflationMatchesMonteCarlo) {
  const double phi = 0.99;
  EXPECT_DOUBLE_EQ(CorrelatedAverageInflation(1.0, phi, 0.5), 1.0);  // one sample: no average
  EXPECT_DOUBLE_EQ(CorrelatedAverageInflation(0.3, phi, 0.5), 1.0);  // never below one sample
  EXPECT_DOUBLE_EQ(CorrelatedAverageInflation(40.0, phi, 0.0), 1.0);  // white errors
  EXPECT_NEAR(CorrelatedAverageInflation(1e12, phi, 0.5), 0.5 + 0.5 * (1.0 + phi) / (1.0 - phi), 1e-6);
  for (const auto& [n, c] : {std::pair{5.0, 0.5}, std::pair{40.0, 0.8}}) {
    RandomStream rng(31, "smoother/correlated_average");
    const double a = (n - 1.0) / (n + 1.0), step = std::sqrt(1.0 - phi * phi);
    double correlated = rng.Normal() * std::sqrt(c), y = 0.0, sum = 0.0, sum2 = 0.0;
    constexpr int kBurnIn = 5000, kSamples = 2000000;
    for (int k = 0; k < kBurnIn + kSamples; ++k) {
      correlated = phi * correlated + step * std::sqrt(c) * rng.Normal();
      const double x = correlated + std::sqrt(1.0 - c) * rng.Normal();  // unit variance per sample
      y = a * y + (1.0 - a) * x;
      if (k < kBurnIn) continue;
      sum += y;
      sum2 += y * y;
    }
    const double var = sum2 / kSamples - (sum / kSamples) * (sum / kSamples);
    const double ratio = var / (1.0 / n);  // over the white average's variance
    const double expected = CorrelatedAverageInflation(n, phi, c);
    EXPECT_NEAR(ratio / expected, 1.0, 0.06) << "n " << n << " c " << c << ": " << ratio << " vs " << expected;
  }
}

// The smoothed angle variances are inflated by exactly CorrelatedAverageInflation of the
// per-epoch variance over the smoothed one where the epoch's baselines hold the angle, and not
// at all where no baseline ever did (angles from CLAS alone).
TEST(Smoother, AngleVarianceInflatedWhereBaselinesHoldTheAngle) {
  std::vector<SyntheticPose> poses;
  const std::vector<GnssEpoch> epochs = Drive(200, 1.0, &poses);
  const EstimatorOptions options;
  auto solve = [&](const std::vector<GnssEpoch>& in, double fraction) {
    SmootherOptions so;
    so.moving_base_correlated_fraction = fraction;
    Smoother s(SmootherKind::kBatch, SmootherBatchMethod(), options, so, AntennaLayout{});
    for (const GnssEpoch& e : in) s.Push(e);
    return s.Finish();
  };
  const std::vector<StateEstimate> white = solve(epochs, 0.0), correlated = solve(epochs, 0.514);
  EpochEstimator per_epoch(SmootherBatchMethod(), options, AntennaLayout{});
  StateEstimate e100;  // in sequence: the per-epoch covariance follows the speed it has seen
  for (int k = 0; k <= 100; ++k) e100 = per_epoch.Solve(epochs[k]);
  ASSERT_TRUE(e100.heading_valid && e100.articulation_valid);
  const double phi = std::exp(-0.05 / SmootherOptions{}.moving_base_tau_sec);
  const double vh = white[100].heading_var_rad2, va = white[100].articulation_var_rad2;
  const double ih = CorrelatedAverageInflation(e100.heading_var_rad2 / vh, phi, 0.514);
  const double ia = CorrelatedAverageInflation(e100.articulation_var_rad2 / va, phi, 0.514);
  ASSERT_GT(ih, 1.05);  // the smoother averages more than one epoch: the check can fail
  EXPECT_NEAR(correlated[100].heading_var_rad2 / vh, ih, 1e-9);
  EXPECT_NEAR(correlated[100].articulation_var_rad2 / va, ia, 1e-9);
  EXPECT_EQ(correlated[100].heading_rad, white[100].heading_rad);  // the estimate is untouched

  std::vector<GnssEpoch> no_baselines = epochs;
  for (GnssEpoch& e : no_baselines) {
    for (auto& b : e.moving_base) b.status = FixStatus::kNone;
  }
  const std::vector<StateEstimate> w0 = solve(no_baselines, 0.0), c0 = solve(no_baselines, 0.514);
  ASSERT_TRUE(c0[100].heading_valid);
  EXPECT_EQ(c0[100].heading_var_rad2, w0[100].heading_var_rad2);
  EXPECT_EQ(c0[100].articulation_var_rad2, w0[100].articulation_var_rad2);
}

}  // namespace
}  // namespace adt::est
