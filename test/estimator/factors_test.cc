// Analytic Jacobians of the three functors against central differences, robust kernels against
// their own numeric derivatives, the whitening, and the assembled gradient/Hessian of
// EpochProblem against numeric derivatives of its cost.
#include "estimator/factors.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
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

TEST(FactorsTest, PositionJacobianMatchesNumeric) {
  RandomStream rng(1, "factors/position");
  const EstimatorOptions options;
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Matrix3d w;
    ASSERT_EQ(SqrtInformation(RandomCovariance(&rng), options, &w), CovarianceCheck::kOk);
    std::unique_ptr<ceres::CostFunction> f(PositionFactor::Create(Eigen::Vector3d(1, 2, 3), w));
    EXPECT_LT(MaxJacobianError(*f, {Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal())}), 1e-6);
  }
}

TEST(FactorsTest, MovingBaseJacobianMatchesNumeric) {
  RandomStream rng(1, "factors/moving_base");
  const EstimatorOptions options;
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Matrix3d w;
    ASSERT_EQ(SqrtInformation(RandomCovariance(&rng), options, &w), CovarianceCheck::kOk);
    std::unique_ptr<ceres::CostFunction> f(MovingBaseFactor::Create(Eigen::Vector3d(2.8, 0.1, 0), w));
    EXPECT_LT(MaxJacobianError(*f, {Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()),
                                    Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal())}),
              1e-6);
  }
}

TEST(FactorsTest, MovingBaseResidualSignIsRoverMinusBase) {
  std::unique_ptr<ceres::CostFunction> f(MovingBaseFactor::Create(Eigen::Vector3d(1, 0, 0), Eigen::Matrix3d::Identity()));
  const Eigen::Vector3d base(0, 0, 0), rover(1, 0, 0);
  const double* params[2] = {base.data(), rover.data()};
  double r[3];
  f->Evaluate(params, r, nullptr);
  EXPECT_EQ(r[0], 0.0);
}

TEST(FactorsTest, BaselineLengthJacobianMatchesNumeric) {
  RandomStream rng(1, "factors/length");
  for (int trial = 0; trial < 20; ++trial) {
    std::unique_ptr<ceres::CostFunction> f(BaselineLengthFactor::Create(2.8, 0.01));
    EXPECT_LT(MaxJacobianError(*f, {Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()),
                                    Eigen::Vector3d(rng.Normal(3, 1), rng.Normal(), rng.Normal())}),
              1e-5);
  }
}

TEST(FactorsTest, BaselineLengthResidualIsLengthErrorInSigmas) {
  std::unique_ptr<ceres::CostFunction> f(BaselineLengthFactor::Create(2.0, 0.01));
  const Eigen::Vector3d a(0, 0, 0), b(0, 2.03, 0);
  const double* params[2] = {a.data(), b.data()};
  double r;
  f->Evaluate(params, &r, nullptr);
  EXPECT_NEAR(r, 3.0, 1e-9);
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
  EXPECT_EQ(SqrtInformation(Eigen::Matrix3d::Zero(), options, &w), CovarianceCheck::kNotPositiveDefinite);
  EXPECT_EQ(SqrtInformation(-good, options, &w), CovarianceCheck::kNotPositiveDefinite);
  c = good;
  c(0, 1) = 5e-5;  // c(1, 0) stays 0
  EXPECT_EQ(SqrtInformation(c, options, &w), CovarianceCheck::kNotSymmetric);
  c = good;
  c(0, 1) = c(1, 0) = 2e-4;  // symmetric but indefinite
  EXPECT_EQ(SqrtInformation(c, options, &w), CovarianceCheck::kNotPositiveDefinite);
  EXPECT_EQ(SqrtInformation(1e-12 * Eigen::Matrix3d::Identity(), options, &w), CovarianceCheck::kOutOfRange);
  EXPECT_EQ(SqrtInformation(1e9 * Eigen::Matrix3d::Identity(), options, &w), CovarianceCheck::kOutOfRange);
  EXPECT_EQ(w(0, 0), 7.0);  // untouched on refusal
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
TEST(EpochProblemTest, LinearizeMatchesNumericDerivatives) {
  RandomStream rng(3, "factors/linearize");
  const EstimatorOptions options;
  for (RobustLoss loss : {RobustLoss::kNone, RobustLoss::kHuber, RobustLoss::kCauchy}) {
    EpochProblem p;
    p.active.fill(true);
    for (int i = 0; i < 4; ++i) {
      PositionBlock& b = p.position[p.num_position++];
      b.antenna = i;
      b.z = Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal());
      ASSERT_EQ(SqrtInformation(RandomCovariance(&rng), options, &b.sqrt_info), CovarianceCheck::kOk);
      b.kernel = RobustKernel{loss, 2.8};
    }
    for (int m = 0; m < kNumPairs; ++m) {
      BaselineBlock& b = p.baseline[p.num_baseline++];
      b.pair = m;
      b.base = kPairs[m].base;
      b.rover = kPairs[m].rover;
      b.b = Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal());
      ASSERT_EQ(SqrtInformation(RandomCovariance(&rng), options, &b.sqrt_info), CovarianceCheck::kOk);
      b.kernel = RobustKernel{loss, 2.8};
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
    if (loss != RobustLoss::kCauchy) {  // Cauchy's negative curvature is clamped on purpose
      EXPECT_LT((hn - h_numeric).cwiseAbs().maxCoeff(), 1e-4 * hn.cwiseAbs().maxCoeff()) << EnumToString(loss);
    }
  }
}

}  // namespace
}  // namespace adt::est
