// Analytic Jacobians of the three functors against central differences, robust kernels against
// their own numeric derivatives, the whitening, and the assembled gradient/Hessian of
// EpochProblem against numeric derivatives of its cost.
#include "estimator/factors.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "core/rng.h"
#include "estimator/epoch_problem.h"

namespace adt::est {
namespace {

Eigen::Matrix3d RandomCovariance(RandomStream* rng) {
  Eigen::Matrix3d a;
  for (int i = 0; i < 9; ++i) a(i) = rng->Normal(0.0, 0.03);
  return a * a.transpose() + 1e-4 * Eigen::Matrix3d::Identity();
}

// Max |analytic - numeric| over every Jacobian entry of a cost function with 3-D blocks.
double MaxJacobianError(const ceres::CostFunction& f, std::vector<Eigen::Vector3d> x) {
  const int m = f.num_residuals();
  const int nb = static_cast<int>(f.parameter_block_sizes().size());
  std::vector<const double*> params;
  for (auto& v : x) params.push_back(v.data());
  std::vector<std::vector<double>> jac(nb, std::vector<double>(3 * m));
  std::vector<double*> jac_ptr;
  for (auto& j : jac) jac_ptr.push_back(j.data());
  std::vector<double> r(m), rp(m), rm(m);
  EXPECT_TRUE(f.Evaluate(params.data(), r.data(), jac_ptr.data()));
  double worst = 0.0;
  const double h = 1e-6;
  for (int b = 0; b < nb; ++b) {
    for (int c = 0; c < 3; ++c) {
      const double saved = x[b](c);
      x[b](c) = saved + h;
      f.Evaluate(params.data(), rp.data(), nullptr);
      x[b](c) = saved - h;
      f.Evaluate(params.data(), rm.data(), nullptr);
      x[b](c) = saved;
      for (int i = 0; i < m; ++i) {
        const double numeric = (rp[i] - rm[i]) / (2 * h);
        worst = std::max(worst, std::abs(numeric - jac[b][i * 3 + c]) / (1.0 + std::abs(numeric)));
      }
    }
  }
  return worst;
}

// One factor of every kind, at random measurements and whitening.
std::vector<Factor> EveryKind(RandomStream* rng) {
  const EstimatorOptions options;
  std::vector<Factor> out;
  auto random_w = [&] {
    Eigen::Matrix3d w;
    EXPECT_EQ(SqrtInformation(RandomCovariance(rng), options, &w), CovarianceCheck::kOk);
    return w;
  };
  auto v3 = [&] { return Eigen::Vector3d(rng->Normal(), rng->Normal(), rng->Normal()); };
  for (int k = 0; k < kNumFactorKinds; ++k) {
    switch (static_cast<FactorKind>(k)) {
      case FactorKind::kClas:
      case FactorKind::kRtk:
        out.push_back(PositionFactor(static_cast<FactorKind>(k), 2, v3(), random_w(), RobustKernel{}));
        break;
      case FactorKind::kMovingBase:
        out.push_back(MovingBaseFactor(4, v3(), random_w(), RobustKernel{}));
        break;
      case FactorKind::kLength:
        out.push_back(LengthFactor(1, 2, 3, 2.8, 0.01, RobustKernel{}));
        break;
      case FactorKind::kHinge:
        out.push_back(HingeFactor(AntennaLayout(), random_w(), RobustKernel{}));
        break;
    }
  }
  return out;
}

// Every factor kind's analytic Jacobian, through the Ceres adapter (FactorCost), against central
// differences of the adapter's residuals.
TEST(FactorsTest, EveryKindsJacobianMatchesNumericDifferentiation) {
  RandomStream rng(1, "factors/jacobians");
  for (int trial = 0; trial < 20; ++trial) {
    for (const Factor& f : EveryKind(&rng)) {
      FactorCost cost(f);
      std::vector<Eigen::Vector3d> x(f.num_variables);
      for (auto& v : x) v = Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal());
      EXPECT_LT(MaxJacobianError(cost, x), 1e-5) << ToString(f.id.kind);
      EXPECT_EQ(cost.num_residuals(), f.dim);
    }
  }
}

// The Jacobian Factor::Evaluate gives the Newton back-end (12 columns) against central
// differences of its own residual, for every kind.
TEST(FactorsTest, EveryKindsStateJacobianMatchesCentralDifferences) {
  RandomStream rng(2, "factors/state_jacobians");
  for (int trial = 0; trial < 20; ++trial) {
    for (const Factor& f : EveryKind(&rng)) {
      StateVector x;
      for (int i = 0; i < 12; ++i) x(i) = rng.Normal();
      double r[kMaxFactorDim];
      Eigen::Matrix3d j[kMaxFactorVariables];
      f.Evaluate(x, r, j);
      const double h = 1e-6;
      for (int v = 0; v < f.num_variables; ++v) {
        for (int c = 0; c < 3; ++c) {
          StateVector xp = x, xm = x;
          xp(3 * f.variables[v] + c) += h;
          xm(3 * f.variables[v] + c) -= h;
          double rp[kMaxFactorDim], rm[kMaxFactorDim];
          f.Evaluate(xp, rp, nullptr);
          f.Evaluate(xm, rm, nullptr);
          for (int d = 0; d < f.dim; ++d) {
            const double numeric = (rp[d] - rm[d]) / (2 * h);
            EXPECT_NEAR(j[v](d, c), numeric, 1e-5 * (1.0 + std::abs(numeric))) << ToString(f.id.kind);
          }
        }
      }
    }
  }
}

TEST(FactorsTest, MovingBaseResidualSignIsRoverMinusBase) {
  const Factor f = MovingBaseFactor(0, Eigen::Vector3d(1, 0, 0), Eigen::Matrix3d::Identity(), RobustKernel{});
  StateVector x = StateVector::Zero();
  x.segment<3>(3) = Eigen::Vector3d(1, 0, 0);  // antenna 2 (rover of pair 1-2) one metre east
  double r[3];
  f.Evaluate(x, r, nullptr);
  EXPECT_EQ(r[0], 0.0);
}

TEST(FactorsTest, BaselineLengthResidualIsLengthErrorInSigmas) {
  const Factor f = LengthFactor(0, 0, 1, 2.0, 0.01, RobustKernel{});
  StateVector x = StateVector::Zero();
  x.segment<3>(3) = Eigen::Vector3d(0, 2.03, 0);
  double r[1];
  f.Evaluate(x, r, nullptr);
  EXPECT_NEAR(r[0], 3.0, 1e-9);
}

TEST(FactorsTest, SlotsCoverEveryFactorIdOnce) {
  for (int slot = 0; slot < kNumFactorSlots; ++slot) EXPECT_EQ(SlotIndex(SlotId(slot)), slot);
  EXPECT_EQ(SlotId(kNumFactorSlots - 1), (FactorId{FactorKind::kHinge, 0}));
}

// On a rigid articulated truck (any heading, articulation, joint position) both pairs put the
// joint at one place; the rear section moved sideways off the joint by s gives r = -W s.
TEST(FactorsTest, HingeResidualIsZeroOnARigidTruckAndTheRearsOffsetOtherwise) {
  RandomStream rng(3, "factors/hinge");
  const AntennaLayout layout;
  const Eigen::Matrix3d w = Eigen::Vector3d(20.0, 30.0, 10.0).asDiagonal();
  const Factor f = HingeFactor(layout, w, RobustKernel{});
  for (int trial = 0; trial < 20; ++trial) {
    const double yaw_f = rng.Uniform(-3.1, 3.1), yaw_r = yaw_f - rng.Uniform(-0.7, 0.7);
    const Eigen::Vector3d p_J(rng.Normal(), rng.Normal(), rng.Normal());
    StateVector x;
    for (int i = 0; i < kNumAntennas; ++i) {
      const double yaw = AntennaLayout::OnFront(i) ? yaw_f : yaw_r;
      x.segment<3>(3 * i) = p_J + Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * layout.p_JA(i);
    }
    double r[3];
    f.Evaluate(x, r, nullptr);
    EXPECT_LT(Eigen::Map<Eigen::Vector3d>(r).norm(), 1e-12);
    const Eigen::Vector3d s(-0.1 * std::sin(yaw_r), 0.1 * std::cos(yaw_r), 0.02);  // 10 cm left, 2 cm up
    x.segment<3>(6) += s;
    x.segment<3>(9) += s;
    f.Evaluate(x, r, nullptr);
    EXPECT_LT((Eigen::Map<Eigen::Vector3d>(r) + w * s).norm(), 1e-9);
  }
}

TEST(FactorsTest, SqrtInformationWhitens) {
  RandomStream rng(2, "factors/whitening");
  const EstimatorOptions options;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix3d c = RandomCovariance(&rng);
    Eigen::Matrix3d w;
    ASSERT_EQ(SqrtInformation(c, options, &w), CovarianceCheck::kOk);
    EXPECT_LT((w.transpose() * w * c - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(FactorsTest, SqrtInformationRefusesBadCovariances) {
  const EstimatorOptions options;
  Eigen::Matrix3d w = Eigen::Matrix3d::Constant(7.0);
  const Eigen::Matrix3d good = 1e-4 * Eigen::Matrix3d::Identity();
  Eigen::Matrix3d c = good;
  c(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(SqrtInformation(c, options, &w), CovarianceCheck::kNotFinite);
  c = good;
  c(2, 2) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(SqrtInformation(c, options, &w), CovarianceCheck::kNotFinite);
  EXPECT_EQ(SqrtInformation(-good, options, &w), CovarianceCheck::kNotPositiveDefinite);
  c = good;
  c(0, 1) = 5e-5;  // c(1, 0) stays 0
  EXPECT_EQ(SqrtInformation(c, options, &w), CovarianceCheck::kNotSymmetric);
  c = good;
  c(1, 1) = -5e-6;  // a negative variance beyond rounding is not printing
  EXPECT_EQ(SqrtInformation(c, options, &w), CovarianceCheck::kNotPositiveDefinite);
  EXPECT_EQ(SqrtInformation(-good - 1e-3 * Eigen::Matrix3d::Ones(), options, &w), CovarianceCheck::kNotPositiveDefinite);
  EXPECT_EQ(SqrtInformation(1e9 * Eigen::Matrix3d::Identity(), options, &w), CovarianceCheck::kOutOfRange);
  EXPECT_EQ(w(0, 0), 7.0);  // untouched on refusal
}

// RTKLIB prints sd with 4 decimals: a zero (or tiny, or slightly indefinite) covariance is a
// good fix, used at the floor sigma instead of being refused.
TEST(FactorsTest, SqrtInformationFloorsSmallAndZeroSigmas) {
  EstimatorOptions options;
  options.sigma_floor_m = 0.001;
  Eigen::Matrix3d w;
  EXPECT_EQ(SqrtInformation(Eigen::Matrix3d::Zero(), options, &w), CovarianceCheck::kFloored);
  EXPECT_LT((w - 1000.0 * Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-6);
  Eigen::Matrix3d c = Eigen::Vector3d(0.0, 4e-6, 9e-6).asDiagonal();  // sd 0.0000, 0.0020, 0.0030
  EXPECT_EQ(SqrtInformation(c, options, &w), CovarianceCheck::kFloored);
  EXPECT_NEAR(w(0, 0), 1000.0, 1e-6);
  EXPECT_NEAR(w(1, 1), 500.0, 1e-6);
  c = 1e-4 * Eigen::Matrix3d::Identity();
  c(0, 1) = c(1, 0) = 1.0001e-4;  // printed cross terms: eigenvalue -1e-8, slightly indefinite
  EXPECT_EQ(SqrtInformation(c, options, &w), CovarianceCheck::kFloored);
  EXPECT_TRUE(w.allFinite());
  // At the floor exactly (the emulator floors too): not flagged.
  EXPECT_EQ(SqrtInformation(1e-6 * Eigen::Matrix3d::Identity(), options, &w), CovarianceCheck::kOk);
}

// The covariance SqrtInformation uses, W^-1 W^-T.
Eigen::Matrix3d CovarianceOf(const Eigen::Matrix3d& w) {
  const Eigen::Matrix3d w_inv = w.inverse();
  return w_inv * w_inv.transpose();
}

// A good open-sky fix as RTKLIB printed it (pair 1-2, sde sdn sdu sden sdnu sdue = 0.0012 0.0013
// 0.0103 0.0009 -0.0050 0.0031: the n-u correlation is -1.87, eigenvalue -5.4e-6 m^2). It is used:
// its variances stay, its correlations shrink by the least factor that makes it a covariance.
TEST(FactorsTest, SqrtInformationShrinksIndefiniteCorrelationsKeepingTheVariances) {
  EstimatorOptions options;
  options.sigma_floor_m = 0.001;
  auto sq = [](double v) { return v < 0.0 ? -v * v : v * v; };
  Eigen::Matrix3d c;
  c << sq(0.0012), sq(0.0009), sq(0.0031), sq(0.0009), sq(0.0013), sq(-0.0050), sq(0.0031), sq(-0.0050), sq(0.0103);
  ASSERT_LT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(c).eigenvalues()(0), -5e-6);
  Eigen::Matrix3d w;
  ASSERT_EQ(SqrtInformation(c, options, &w), CovarianceCheck::kShrunk);
  const Eigen::Matrix3d used = CovarianceOf(w);
  const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(used).eigenvalues();
  // Shrunk to the boundary (singular), then floored: the smallest eigenvalue is the floor's.
  EXPECT_NEAR(ev(0), 1e-6, 1e-9);
  // The variances move only by the floor along the singular direction (<= floor^2 each).
  for (int i = 0; i < 3; ++i) {
    EXPECT_GE(used(i, i), c(i, i) - 1e-12) << i;
    EXPECT_LE(used(i, i), c(i, i) + 1e-6) << i;
  }
  // The correlations shrink by 1 / (1 - lambda_min(R)) = 0.446 (lambda_min = -1.243), then the floor
  // raises the singular direction.
  auto rho = [](const Eigen::Matrix3d& m, int i, int j) { return m(i, j) / std::sqrt(m(i, i) * m(j, j)); };
  // The floor may move the small horizontal terms more; every correlation is smaller than printed.
  const double ratio = rho(used, 1, 2) / rho(c, 1, 2);
  EXPECT_GT(ratio, 0.3);
  EXPECT_LE(ratio, 0.446 + 1e-3);
  for (auto [i, j] : {std::pair{0, 1}, std::pair{0, 2}, std::pair{1, 2}}) {
    EXPECT_LT(std::abs(rho(used, i, j)), std::abs(rho(c, i, j))) << i << j;
  }
  // A strongly indefinite matrix (1 cm sigmas, correlation 3): used, at the boundary.
  Eigen::Matrix3d big = 1e-4 * Eigen::Matrix3d::Identity();
  big(0, 1) = big(1, 0) = 3e-4;  // correlation 3, eigenvalue -2e-4
  ASSERT_EQ(SqrtInformation(big, options, &w), CovarianceCheck::kShrunk);
  const Eigen::Matrix3d big_used = CovarianceOf(w);
  EXPECT_NEAR(big_used(0, 0), 1e-4, 1e-6);
  EXPECT_NEAR(big_used(1, 1), 1e-4, 1e-6);
  EXPECT_NEAR(rho(big_used, 0, 1), 1.0, 0.01);  // shrunk exactly to the boundary, then floored
  // A matrix indefinite only by rounding is floored, not shrunk (its correlations are believed).
  Eigen::Matrix3d slight = 1e-4 * Eigen::Matrix3d::Identity();
  slight(0, 1) = slight(1, 0) = 1.0001e-4;
  EXPECT_EQ(SqrtInformation(slight, options, &w), CovarianceCheck::kFloored);
}

// Printed covariances of any consistency (sds 0.5 mm to 5 cm, correlations up to 5, RTKLIB's
// 4 decimals): every one with non-negative variances is usable, and what is used is a covariance
// at or above the floor that keeps the printed variances (up to the floor's share).
TEST(FactorsTest, SqrtInformationMakesEveryPrintedCovarianceWithSaneVariancesUsable) {
  EstimatorOptions options;
  options.sigma_floor_m = 0.001;
  const double floor2 = 1e-6;
  RandomStream rng(3, "factors/printed_covariances");
  auto printed = [](double v) { return std::round(v * 1e4) / 1e4; };
  int shrunk = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    double sd[3], cross[3];
    for (double& v : sd) v = printed(std::exp(rng.Uniform(std::log(5e-4), std::log(0.05))));
    const int pairs[3][2] = {{0, 1}, {1, 2}, {0, 2}};
    for (int k = 0; k < 3; ++k) {
      const double c = rng.Uniform(-5.0, 5.0) * sd[pairs[k][0]] * sd[pairs[k][1]];
      cross[k] = printed(c < 0.0 ? -std::sqrt(-c) : std::sqrt(c));
    }
    Eigen::Matrix3d c = Eigen::Vector3d(sd[0] * sd[0], sd[1] * sd[1], sd[2] * sd[2]).asDiagonal();
    for (int k = 0; k < 3; ++k) {
      const double v = cross[k] < 0.0 ? -cross[k] * cross[k] : cross[k] * cross[k];
      c(pairs[k][0], pairs[k][1]) = c(pairs[k][1], pairs[k][0]) = v;
    }
    Eigen::Matrix3d w;
    const CovarianceCheck check = SqrtInformation(c, options, &w);
    ASSERT_TRUE(Usable(check)) << trial << "\n" << c;
    shrunk += check == CovarianceCheck::kShrunk;
    ASSERT_TRUE(w.allFinite()) << trial;
    const Eigen::Matrix3d used = CovarianceOf(w);
    EXPECT_GE(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(used).eigenvalues()(0), floor2 * (1.0 - 1e-6)) << trial;
    for (int i = 0; i < 3; ++i) {
      EXPECT_GE(used(i, i), std::max(c(i, i), 0.0) - 1e-9 * c(i, i)) << trial << " " << i;
      EXPECT_LE(used(i, i), std::max(c(i, i), floor2) + floor2 * (1.0 + 1e-6)) << trial << " " << i;
    }
  }
  EXPECT_GT(shrunk, 500);  // correlations up to 5: most trials are not covariances as printed
}

TEST(RobustKernelTest, DerivativesMatchNumericAndAreContinuous) {
  for (RobustLoss loss : {RobustLoss::kNone, RobustLoss::kHuber, RobustLoss::kCauchy, RobustLoss::kGemanMcClure,
                          RobustLoss::kDcs}) {
    const RobustKernel kernel{loss, 2.8};
    double rho0[3];
    kernel.Evaluate(0.0, rho0);
    EXPECT_EQ(rho0[0], 0.0) << EnumToString(loss);
    EXPECT_EQ(rho0[1], 1.0) << EnumToString(loss);
    for (double s : {0.3, 2.0, 7.0, 7.83, 7.85, 9.0, 30.0, 400.0}) {
      double rho[3], rp[3], rm[3];
      const double h = 1e-5 * s;
      kernel.Evaluate(s, rho);
      kernel.Evaluate(s + h, rp);
      kernel.Evaluate(s - h, rm);
      EXPECT_NEAR(rho[1], (rp[0] - rm[0]) / (2 * h), 1e-6) << EnumToString(loss) << " s=" << s;
      if (std::abs(s - 7.84) > 0.02) {  // rho'' of Huber/DCS jumps at the threshold
        EXPECT_NEAR(rho[2], (rp[1] - rm[1]) / (2 * h), 1e-6) << EnumToString(loss) << " s=" << s;
      }
    }
    // Continuity of rho and rho' at the threshold k^2.
    double below[3], above[3];
    kernel.Evaluate(7.84 - 1e-9, below);
    kernel.Evaluate(7.84 + 1e-9, above);
    EXPECT_NEAR(below[0], above[0], 1e-7) << EnumToString(loss);
    EXPECT_NEAR(below[1], above[1], 1e-7) << EnumToString(loss);
  }
}

TEST(RobustKernelTest, DownWeightingBeyondThreshold) {
  const RobustKernel huber{RobustLoss::kHuber, 2.0};
  EXPECT_FALSE(huber.IsDownWeighting(3.9));
  EXPECT_TRUE(huber.IsDownWeighting(4.1));
  EXPECT_FALSE((RobustKernel{RobustLoss::kNone, 2.0}).IsDownWeighting(100.0));
}

// Gradient and exact Hessian of the assembled problem against numeric derivatives of Cost.
// A factor flagged relative depends on x(variables[1]) - x(variables[0]) only: its Jacobians
// are exact negatives and a common translation leaves its residual unchanged.
TEST(FactorsTest, RelativeFactorsDependOnTheDifferenceOnly) {
  RandomStream rng(4, "factors/relative");
  int relative = 0;
  for (int trial = 0; trial < 20; ++trial) {
    for (const Factor& f : EveryKind(&rng)) {
      if (!f.relative) continue;
      ++relative;
      ASSERT_EQ(f.num_variables, 2) << ToString(f.id.kind);
      StateVector x;
      for (int i = 0; i < 12; ++i) x(i) = rng.Normal();
      double r[kMaxFactorDim], r_shifted[kMaxFactorDim];
      Eigen::Matrix3d j[kMaxFactorVariables];
      f.Evaluate(x, r, j);
      EXPECT_TRUE(j[0].cwiseEqual(-j[1]).all()) << ToString(f.id.kind);
      StateVector shifted = x;
      const Eigen::Vector3d t(rng.Normal(), rng.Normal(), rng.Normal());
      for (int v = 0; v < 2; ++v) shifted.segment<3>(3 * f.variables[v]) += t;
      f.Evaluate(shifted, r_shifted, nullptr);
      for (int d = 0; d < f.dim; ++d) EXPECT_NEAR(r_shifted[d], r[d], 1e-12 * (1.0 + std::abs(r[d])));
    }
  }
  EXPECT_EQ(relative, 2 * 20);  // moving base and length
}

// The back-ends' shortcut for relative factors (one Jacobian product for four blocks) gives
// bit for bit what the general per-block path gives, for every kernel.
TEST(EpochProblemTest, RelativeShortcutIsBitIdenticalToTheGeneralPath) {
  RandomStream rng(5, "factors/relative_shortcut");
  const EstimatorOptions options;
  for (RobustLoss loss : {RobustLoss::kNone, RobustLoss::kHuber, RobustLoss::kCauchy}) {
    EpochProblem p;
    p.active.fill(true);
    for (int m = 0; m < kNumPairs; ++m) {
      Eigen::Matrix3d w;
      ASSERT_EQ(SqrtInformation(RandomCovariance(&rng), options, &w), CovarianceCheck::kOk);
      p.Add(MovingBaseFactor(m, Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()), w, RobustKernel{loss, 2.0}));
    }
    p.Add(LengthFactor(0, 0, 1, 2.8, 0.05, RobustKernel{loss, 1.0}));
    p.Add(LengthFactor(1, 2, 3, 2.6, 0.05, RobustKernel{loss, 1.0}));
    EpochProblem general = p;
    for (int k = 0; k < general.num_factors; ++k) general.factors[k].relative = false;
    StateVector x;
    for (int i = 0; i < 12; ++i) x(i) = rng.Normal(0.0, 0.5);
    StateVector g, g_general;
    StateMatrix hn, hw, hn_general, hw_general;
    EXPECT_EQ(Linearize(p, x, &g, &hn, &hw), Linearize(general, x, &g_general, &hn_general, &hw_general));
    EXPECT_TRUE((g.array() == g_general.array()).all()) << EnumToString(loss);
    EXPECT_TRUE((hn.array() == hn_general.array()).all()) << EnumToString(loss);
    EXPECT_TRUE((hw.array() == hw_general.array()).all()) << EnumToString(loss);
  }
}

TEST(EpochProblemTest, LinearizeMatchesNumericDerivatives) {
  RandomStream rng(3, "factors/linearize");
  const EstimatorOptions options;
  // With the length priors the gradient is exact; the Hessian then leaves out the curvature of
  // |x_b - x_a| (Gauss-Newton in the length), so it is compared without them.
  for (bool with_length : {false, true})
  for (RobustLoss loss : {RobustLoss::kNone, RobustLoss::kHuber, RobustLoss::kCauchy}) {
    EpochProblem p;
    p.active.fill(true);
    for (int i = 0; i < 4; ++i) {
      Eigen::Matrix3d w;
      ASSERT_EQ(SqrtInformation(RandomCovariance(&rng), options, &w), CovarianceCheck::kOk);
      p.Add(PositionFactor(FactorKind::kClas, i, Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()), w,
                           RobustKernel{loss, 2.8}));
    }
    for (int m = 0; m < kNumPairs; ++m) {
      Eigen::Matrix3d w;
      ASSERT_EQ(SqrtInformation(RandomCovariance(&rng), options, &w), CovarianceCheck::kOk);
      p.Add(MovingBaseFactor(m, Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()), w, RobustKernel{loss, 2.8}));
    }
    if (with_length) {
      p.Add(LengthFactor(0, 0, 1, 2.8, 0.05, RobustKernel{loss, 3.0}));
      p.Add(LengthFactor(1, 2, 3, 2.6, 0.05, RobustKernel{loss, 3.0}));
    }
    StateVector x;
    for (int i = 0; i < 12; ++i) x(i) = rng.Normal(0.0, 0.5);
    StateVector g;
    StateMatrix hn, hw;
    const double cost = Linearize(p, x, &g, &hn, &hw);
    EXPECT_NEAR(cost, Cost(p, x), 1e-9 * cost);
    const double h = 1e-6;
    StateMatrix h_numeric;
    for (int j = 0; j < 12; ++j) {
      StateVector xp = x, xm = x, gp, gm;
      xp(j) += h;
      xm(j) -= h;
      EXPECT_NEAR(g(j), (Cost(p, xp) - Cost(p, xm)) / (2 * h), 1e-5 * (1 + std::abs(g(j)))) << EnumToString(loss);
      Linearize(p, xp, &gp, nullptr, nullptr);
      Linearize(p, xm, &gm, nullptr, nullptr);
      h_numeric.col(j) = (gp - gm) / (2 * h);
    }
    if (loss != RobustLoss::kCauchy && !with_length) {  // Cauchy's negative curvature is clamped on purpose
      EXPECT_LT((hn - h_numeric).cwiseAbs().maxCoeff(), 1e-4 * hn.cwiseAbs().maxCoeff()) << EnumToString(loss);
    }
  }
}

}  // namespace
}  // namespace adt::est
