// The smoother's own factors: analytic Jacobians against central differences, the structured
// normal equations of the transition against J^T J, and the Gauss-Markov discretisation the bias
// between-factors encode (stationary variance and correlation at lag tau, statistically).
#include "estimator/smoother_factors.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <memory>
#include <vector>

#include "core/antenna_layout.h"
#include "core/rng.h"

namespace adt::est {
namespace {

using RowJac = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

SmootherState RandomState(RandomStream* rng) {
  SmootherState s;
  for (int i = 0; i < kStateDim; ++i) s(i) = rng->Normal(0.0, 2.0);
  return s;
}

TransitionSigmas SomeSigmas() {
  TransitionSigmas s;
  s.accel_psd = Eigen::Vector3d(0.2, 0.3, 0.02);
  s.common_sigma = Eigen::Vector3d(0.024, 0.025, 0.06);
  s.common_tau = Eigen::Vector3d(120, 100, 150);
  for (int i = 0; i < kNumAntennas; ++i) s.antenna_sigma[i] = Eigen::Vector3d(0.003 + 0.001 * i, 0.004, 0.009);
  s.antenna_tau = 30.0;
  return s;
}

// Max |analytic - numeric| over every parameter block (central differences, h = 1e-6).
double JacobianError(const ceres::CostFunction& cost, std::vector<SmootherState> blocks) {
  const int nr = cost.num_residuals();
  const int nb = static_cast<int>(blocks.size());
  std::vector<const double*> params(nb);
  for (int b = 0; b < nb; ++b) params[b] = blocks[b].data();
  std::vector<RowJac> jac(nb, RowJac(nr, kStateDim));
  std::vector<double*> jp(nb);
  for (int b = 0; b < nb; ++b) jp[b] = jac[b].data();
  Eigen::VectorXd r(nr), rp(nr), rm(nr);
  cost.Evaluate(params.data(), r.data(), jp.data());
  double worst = 0.0;
  const double h = 1e-6;
  for (int b = 0; b < nb; ++b) {
    for (int c = 0; c < kStateDim; ++c) {
      const double x = blocks[b](c);
      blocks[b](c) = x + h;
      cost.Evaluate(params.data(), rp.data(), nullptr);
      blocks[b](c) = x - h;
      cost.Evaluate(params.data(), rm.data(), nullptr);
      blocks[b](c) = x;
      worst = std::max(worst, ((rp - rm) / (2 * h) - jac[b].col(c)).cwiseAbs().maxCoeff());
    }
  }
  return worst;
}

TransitionSigmas StandingSigmas() {
  TransitionSigmas s = SomeSigmas();
  s.mean_displacement_sigma_mps = Eigen::Vector3d::Constant(0.002);
  return s;
}

TEST(SmootherFactors, TransitionJacobianMatchesNumeric) {
  RandomStream rng(1, "smoother/jac/transition");
  // Whitened residuals reach ~1e4 per metre at 20 Hz (standing: 2.5e3 more): relative to that
  // the error is tiny.
  for (const TransitionSigmas& sigmas : {SomeSigmas(), StandingSigmas()}) {
    const TransitionCost cost(0.05, sigmas);
    EXPECT_LT(JacobianError(cost, {RandomState(&rng), RandomState(&rng)}), 1e-4) << sigmas.mean_displacement_sigma_mps.transpose();
  }
}

// Standing, the transition holds the antennas' mean position: moving all four by d costs
// 0.5 (|d| / (sigma dt))^2 more than when driving, a rotation about their centroid nothing more.
TEST(SmootherFactors, StandstillHoldsTheTranslationNotTheRotation) {
  const double dt = 0.05;
  const TransitionCost moving(dt, SomeSigmas()), standing(dt, StandingSigmas());
  const SmootherState s0 = [] {
    SmootherState s = SmootherState::Zero();
    const AntennaLayout layout;
    for (int i = 0; i < kNumAntennas; ++i) s.segment<3>(kPosOffset + 3 * i) = layout.p_JA(i);
    return s;
  }();
  auto extra = [&](const SmootherState& s1) {
    return standing.AddNormal(s0, s1, nullptr, nullptr, nullptr, nullptr, nullptr) -
           moving.AddNormal(s0, s1, nullptr, nullptr, nullptr, nullptr, nullptr);
  };
  const Eigen::Vector3d d(1e-3, -2e-3, 0.5e-3);
  SmootherState shifted = s0;
  for (int i = 0; i < kNumAntennas; ++i) shifted.segment<3>(kPosOffset + 3 * i) += d;
  const double expected = 0.5 * d.squaredNorm() / std::pow(0.002 * dt, 2);
  EXPECT_NEAR(extra(shifted), expected, 1e-9 * expected);
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int i = 0; i < kNumAntennas; ++i) centroid += s0.segment<3>(kPosOffset + 3 * i) / kNumAntennas;
  const Eigen::Matrix3d rz = Eigen::AngleAxisd(1e-3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  SmootherState rotated = s0;
  for (int i = 0; i < kNumAntennas; ++i) {
    rotated.segment<3>(kPosOffset + 3 * i) = centroid + rz * (s0.segment<3>(kPosOffset + 3 * i) - centroid);
  }
  EXPECT_NEAR(extra(rotated), 0.0, 1e-12 * expected);
  EXPECT_GT(moving.AddNormal(s0, rotated, nullptr, nullptr, nullptr, nullptr, nullptr), 1.0);  // the rotation is seen
}

TEST(SmootherFactors, StatePriorJacobianMatchesNumeric) {
  RandomStream rng(2, "smoother/jac/prior");
  const StatePriorCost cost(20.0, SomeSigmas());
  EXPECT_LT(JacobianError(cost, {RandomState(&rng)}), 1e-6);
}

TEST(SmootherFactors, EpochFactorJacobiansMatchNumeric) {
  RandomStream rng(3, "smoother/jac/epoch");
  Eigen::Matrix3d w;
  w << 40, 0, 0, 3, 50, 0, -2, 1, 20;
  const Factor clas = PositionFactor(FactorKind::kClas, 2, Eigen::Vector3d(1, 2, 3), w, RobustKernel{});
  const Factor mb = MovingBaseFactor(4, Eigen::Vector3d(0.5, 2.0, 0.1), 10 * w, RobustKernel{});
  const Factor len = LengthFactor(1, 2, 3, 2.5, 0.01, RobustKernel{});
  for (const auto& [f, bias] : {std::pair{clas, true}, std::pair{clas, false}, std::pair{mb, false}, std::pair{len, false}}) {
    const EpochFactorCost cost(f, bias);
    EXPECT_LT(JacobianError(cost, {RandomState(&rng)}), 1e-5) << ToString(f.id.kind) << " bias " << bias;
  }
}

TEST(SmootherFactors, ClasWithBiasReadsAntennaPlusBiases) {
  const Factor clas = PositionFactor(FactorKind::kClas, 1, Eigen::Vector3d(1, 2, 3), Eigen::Matrix3d::Identity(), RobustKernel{});
  const EpochFactorCost cost(clas, true);
  SmootherState s = SmootherState::Zero();
  s.segment<3>(kPosOffset + 3) = Eigen::Vector3d(0.9, 2.0, 3.0);
  s.segment<3>(kCommonBiasOffset) = Eigen::Vector3d(0.05, 0.0, 0.0);
  s.segment<3>(kAntennaBiasOffset + 3) = Eigen::Vector3d(0.05, 0.0, 0.0);
  const double* p[1] = {s.data()};
  double r[3];
  cost.Evaluate(p, r, nullptr);
  EXPECT_NEAR(r[0], 0.0, 1e-15);
  EXPECT_NEAR(r[1], 0.0, 1e-15);
}

TEST(SmootherFactors, TransitionNormalEquationsEqualJtJ) {
  RandomStream rng(4, "smoother/normal");
  for (const TransitionSigmas& sigmas : {SomeSigmas(), StandingSigmas()}) {
  const TransitionCost cost(0.05, sigmas);
  const SmootherState s0 = RandomState(&rng), s1 = RandomState(&rng);
  Eigen::Matrix<double, kTransitionDim, kStateDim, Eigen::RowMajor> j0, j1;
  Eigen::Matrix<double, kTransitionDim, 1> r;
  const double* p[2] = {s0.data(), s1.data()};
  double* jp[2] = {j0.data(), j1.data()};
  cost.Evaluate(p, r.data(), jp);
  SmootherMatrix h00 = SmootherMatrix::Zero(), h01 = SmootherMatrix::Zero(), h11 = SmootherMatrix::Zero();
  SmootherState g0 = SmootherState::Zero(), g1 = SmootherState::Zero();
  const double c = cost.AddNormal(s0, s1, &h00, &h01, &h11, &g0, &g1);
  const double scale = (j0.transpose() * j0).cwiseAbs().maxCoeff();
  EXPECT_NEAR(c, 0.5 * r.squaredNorm(), 1e-9 * c);
  EXPECT_LT((h00 - j0.transpose() * j0).cwiseAbs().maxCoeff(), 1e-12 * scale);
  EXPECT_LT((h01 - j0.transpose() * j1).cwiseAbs().maxCoeff(), 1e-12 * scale);
  EXPECT_LT((h11 - j1.transpose() * j1).cwiseAbs().maxCoeff(), 1e-12 * scale);
  EXPECT_LT((g0 - j0.transpose() * r).cwiseAbs().maxCoeff(), 1e-9 * (j0.transpose() * r).cwiseAbs().maxCoeff());
  EXPECT_LT((g1 - j1.transpose() * r).cwiseAbs().maxCoeff(), 1e-9 * (j1.transpose() * r).cwiseAbs().maxCoeff());
  }
}

// The process the between-factors define, b' = phi b + step_sigma w, sampled at dt = tau / 10:
// 400k steps hold ~20k independent samples (correlation time tau = 10 steps, 2 tau per sample),
// so the sample variance has relative standard error ~1 % and the lag-tau correlation ~0.007.
// Tolerances 4 % and 0.03 (4 standard errors). A driving noise of sigma sqrt(dt) or a decay per
// step of exp(-dt) with dt in the wrong unit would miss both by far.
TEST(SmootherFactors, GaussMarkovReproducesStationaryVarianceAndCorrelation) {
  const double tau = 30.0, sigma = 0.02, dt = 3.0;
  const double phi = GaussMarkovPhi(dt, tau), q = GaussMarkovStepSigma(dt, tau, sigma);
  RandomStream rng(5, "smoother/gauss_markov");
  const int n = 400000, lag = 10;
  std::vector<double> b(n);
  b[0] = sigma * rng.Normal();
  for (int k = 1; k < n; ++k) b[k] = phi * b[k - 1] + q * rng.Normal();
  double var = 0.0, cov = 0.0;
  for (int k = 0; k < n; ++k) var += b[k] * b[k];
  for (int k = 0; k + lag < n; ++k) cov += b[k] * b[k + lag];
  var /= n;
  cov /= (n - lag);
  EXPECT_NEAR(var / (sigma * sigma), 1.0, 0.04);
  EXPECT_NEAR(cov / var, std::exp(-1.0), 0.03);
}

}  // namespace
}  // namespace adt::est

namespace adt::est {
namespace {

TransitionSigmas TruckSigmas() {
  TransitionSigmas s = SomeSigmas();
  s.truck_motion = true;
  for (int i = 0; i < kNumAntennas; ++i) {
    const double psi = 0.3 + 0.2 * i;
    Eigen::Matrix3d t = Eigen::Matrix3d::Identity();
    t.topLeftCorner<2, 2>() << std::cos(psi), -std::sin(psi), std::sin(psi), std::cos(psi);
    s.accel_psd_W[i] = t * Eigen::Vector3d(1e-3, 0.2, 0.02).asDiagonal() * t.transpose();
    s.yaw_rate_radps[i] = 0.14 * (i < 2 ? 1.0 : 0.9);
  }
  return s;
}

TEST(SmootherFactors, TruckMotionTransitionJacobianAndNormalEquations) {
  RandomStream rng(5, "smoother/jac/truck_motion");
  const TransitionCost cost(0.05, TruckSigmas());
  EXPECT_LT(JacobianError(cost, {RandomState(&rng), RandomState(&rng)}), 1e-3);
  const SmootherState s0 = RandomState(&rng), s1 = RandomState(&rng);
  Eigen::Matrix<double, kTransitionDim, kStateDim, Eigen::RowMajor> j0, j1;
  Eigen::Matrix<double, kTransitionDim, 1> r;
  const double* p[2] = {s0.data(), s1.data()};
  double* jp[2] = {j0.data(), j1.data()};
  cost.Evaluate(p, r.data(), jp);
  SmootherMatrix h00 = SmootherMatrix::Zero(), h01 = SmootherMatrix::Zero(), h11 = SmootherMatrix::Zero();
  SmootherState g0 = SmootherState::Zero(), g1 = SmootherState::Zero();
  cost.AddNormal(s0, s1, &h00, &h01, &h11, &g0, &g1);
  const double scale = (j0.transpose() * j0).cwiseAbs().maxCoeff();
  EXPECT_LT((h00 - j0.transpose() * j0).cwiseAbs().maxCoeff(), 1e-11 * scale);
  EXPECT_LT((h01 - j0.transpose() * j1).cwiseAbs().maxCoeff(), 1e-11 * scale);
  EXPECT_LT((g1 - j1.transpose() * r).cwiseAbs().maxCoeff(), 1e-9 * (j1.transpose() * r).cwiseAbs().maxCoeff());
}

// A velocity turned by exactly yaw_rate dt costs nothing in the velocity rows; the same velocity
// unturned costs |v| yaw_rate dt across the heading.
TEST(SmootherFactors, TruckMotionTurnsTheVelocityWithTheYawRate) {
  TransitionSigmas s = TruckSigmas();
  const double dt = 0.05, omega = s.yaw_rate_radps[0];
  const TransitionCost cost(dt, s);
  SmootherState s0 = SmootherState::Zero(), s1 = SmootherState::Zero();
  const Eigen::Vector3d v0(2.0, 1.0, 0.0);
  const Eigen::Vector3d v1(std::cos(omega * dt) * v0.x() - std::sin(omega * dt) * v0.y(),
                           std::sin(omega * dt) * v0.x() + std::cos(omega * dt) * v0.y(), 0.0);
  s0.segment<3>(kVelOffset) = v0;
  s1.segment<3>(kPosOffset) = v0 * dt;
  s1.segment<3>(kVelOffset) = v1;
  Eigen::Matrix<double, kTransitionDim, 1> r;
  const double* p[2] = {s0.data(), s1.data()};
  cost.Evaluate(p, r.data(), nullptr);
  EXPECT_LT(r.head<6>().norm(), 1e-9);
  // Unturned: the residual is linear in the new state, so it is the whitening Jacobian applied to
  // the velocity difference |v| omega dt (0.016 m/s here), and must not vanish.
  Eigen::Matrix<double, kTransitionDim, kStateDim, Eigen::RowMajor> j0, j1;
  double* jp[2] = {j0.data(), j1.data()};
  cost.Evaluate(p, r.data(), jp);
  const Eigen::Vector3d dv = v0 - v1;
  EXPECT_NEAR(dv.norm(), v0.norm() * 2.0 * std::sin(omega * dt / 2.0), 1e-15);
  s1.segment<3>(kVelOffset) = v0;
  cost.Evaluate(p, r.data(), nullptr);
  const double expected = (j1.middleCols<3>(kVelOffset) * dv).head<6>().norm();
  EXPECT_GT(expected, 0.1);
  EXPECT_NEAR(r.head<6>().norm(), expected, 1e-9 * expected);
}

// A section turning rigidly about a point on its axle's lateral line (the kinematic steady turn)
// has no lateral axle velocity: residual 0. Adding a sideways slide u to both antennas gives
// u / sigma. Jacobian against central differences.
TEST(SmootherFactors, NonholonomicAxleHasNoLateralVelocityInASteadyTurn) {
  const AntennaLayout layout;
  const double sigma = 0.05;
  for (const bool rear : {false, true}) {
    const Eigen::Vector2d p_JP_S(rear ? -3.45 : 3.4, 0.0);
    const NonholonomicCost cost(layout, rear, p_JP_S, sigma);
    const double psi = 0.7, omega = 0.14, radius = 18.0;
    const Eigen::Vector2d x_axle(4.0, -2.0);
    const Eigen::Vector2d t(std::cos(psi), std::sin(psi)), n(-std::sin(psi), std::cos(psi));
    const Eigen::Vector2d centre = x_axle + radius * n;  // on the axle's lateral line
    SmootherState s = SmootherState::Zero();
    const int a = rear ? 2 : 0;
    for (const int i : {a, a + 1}) {
      const Eigen::Vector2d r_S = layout.p_JA(i).head<2>() - p_JP_S;
      const Eigen::Vector2d x = x_axle + r_S.x() * t + r_S.y() * n;
      const Eigen::Vector2d rel = x - centre;
      s.segment<2>(kPosOffset + 3 * i) = x;
      s.segment<2>(kVelOffset + 3 * i) = omega * Eigen::Vector2d(-rel.y(), rel.x());
    }
    double r = 1.0;
    const double* p[1] = {s.data()};
    cost.Evaluate(p, &r, nullptr);
    EXPECT_NEAR(r, 0.0, 1e-12) << (rear ? "rear" : "front");
    const double u = 0.03;
    for (const int i : {a, a + 1}) s.segment<2>(kVelOffset + 3 * i) += u * n;
    cost.Evaluate(p, &r, nullptr);
    EXPECT_NEAR(r, u / sigma, 1e-9);
    EXPECT_LT(JacobianError(cost, {s}), 1e-6);
  }
}

// A section sliding out of a steady turn by the slip model's k u^2 omega: the factor with that
// gain reads 0 where pure rolling reads the slide in sigmas; a gain change after construction
// (the smoother refines it) is seen at the next evaluation. Jacobian against central differences.
TEST(SmootherFactors, NonholonomicSubtractsTheTyreSlip) {
  const AntennaLayout layout;
  const double sigma = 0.05, k = -0.035;
  const Eigen::Vector2d p_JP_S(3.4, 0.0);
  auto slip = std::make_shared<AxleSlip>();
  const NonholonomicCost with_slip(layout, /*rear=*/false, p_JP_S, sigma, slip);
  const NonholonomicCost rolling(layout, /*rear=*/false, p_JP_S, sigma);
  // Rigid rotation at omega about a centre C: a point at r = P - C (section frame) moves at
  // omega (-r_y, r_x), so the axle point at r = (k omega^2 R^2, -R) has u = omega R forward and
  // k u^2 omega to the left.
  const double psi = -0.4, omega = 0.15, radius = 17.0;
  const Eigen::Vector2d t(std::cos(psi), std::sin(psi)), n(-std::sin(psi), std::cos(psi));
  const Eigen::Vector2d x_axle(-3.0, 8.0);
  const Eigen::Vector2d r_C = Eigen::Vector2d(k * omega * omega * radius * radius, -radius);  // P - C, section frame
  const Eigen::Vector2d centre = x_axle - (r_C.x() * t + r_C.y() * n);
  SmootherState s = SmootherState::Zero();
  for (const int i : {0, 1}) {
    const Eigen::Vector2d r_S = layout.p_JA(i).head<2>() - p_JP_S;
    const Eigen::Vector2d x = x_axle + r_S.x() * t + r_S.y() * n;
    const Eigen::Vector2d rel = x - centre;
    s.segment<2>(kPosOffset + 3 * i) = x;
    s.segment<2>(kVelOffset + 3 * i) = omega * Eigen::Vector2d(-rel.y(), rel.x());
  }
  const double* p[1] = {s.data()};
  double r = 0.0;
  const double slide = k * std::pow(omega * radius, 2) * omega;  // m/s to the left
  rolling.Evaluate(p, &r, nullptr);
  EXPECT_NEAR(r, slide / sigma, 1e-9);
  ASSERT_GT(std::abs(slide / sigma), 0.5);  // the case separates the two models
  with_slip.Evaluate(p, &r, nullptr);
  EXPECT_NEAR(r, slide / sigma, 1e-9);  // gain still 0
  slip->gain_s2pm = k;
  with_slip.Evaluate(p, &r, nullptr);
  EXPECT_NEAR(r, 0.0, 1e-9);
  EXPECT_LT(JacobianError(with_slip, {s}), 1e-6);
  double u = 0, lateral = 0, yaw_rate = 0;
  with_slip.kinematics().Evaluate(s.data() + kPosOffset, s.data() + kPosOffset + 3, s.data() + kVelOffset,
                                  s.data() + kVelOffset + 3, &u, &lateral, &yaw_rate);
  EXPECT_NEAR(u, omega * radius, 1e-9);
  EXPECT_NEAR(lateral, slide, 1e-9);
  EXPECT_NEAR(yaw_rate, omega, 1e-12);

  // A crab (lateral 0.03 m/s, regressor 0.5 m^2/s^3) allows 0.03 - k 0.5 on
  // top of the slip, and the sigma is widened by sigma_scale (2).
  auto crab = std::make_shared<AxleCrab>();
  crab->lateral_mps = 0.03;
  crab->regressor_m2ps3 = 0.5;
  crab->sigma_scale = 2.0;
  EXPECT_NEAR(CrabOf(*crab, k), 0.03 - k * 0.5, 1e-15);
  const NonholonomicCost crabbing(layout, /*rear=*/false, p_JP_S, sigma, slip, crab);
  crabbing.Evaluate(p, &r, nullptr);
  EXPECT_NEAR(r, -(0.03 - k * 0.5) / (2.0 * sigma), 1e-9);
  EXPECT_LT(JacobianError(crabbing, {s}), 1e-6);
}

}  // namespace
}  // namespace adt::est
