// The block-tridiagonal chain: a linear problem (CLAS with bias states, moving base, motion and
// bias between-factors, no kernel) solved in one piece against the same epochs streamed through
// a short window with the oldest state marginalised each time: the newest state and its marginal
// must agree (marginalisation is exact for a linear problem), and the chain's marginals must
// equal the inverse of the dense normal matrix.
#include "estimator/smoother_chain.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <memory>
#include <vector>

#include "core/rng.h"

namespace adt::est {
namespace {

struct EpochData {
  std::vector<Factor> clas, mb;
};

TransitionSigmas Sigmas() {
  TransitionSigmas s;
  s.accel_psd = Eigen::Vector3d(0.2, 0.2, 0.02);
  s.common_sigma = Eigen::Vector3d(0.024, 0.024, 0.06);
  for (auto& a : s.antenna_sigma) a = Eigen::Vector3d(0.004, 0.004, 0.009);
  return s;
}

std::vector<EpochData> MakeEpochs(int n, RandomStream* rng) {
  std::vector<EpochData> out(n);
  const Eigen::Matrix3d w_clas = Eigen::Vector3d(1 / 0.01, 1 / 0.01, 1 / 0.02).asDiagonal();
  const Eigen::Matrix3d w_mb = Eigen::Vector3d(1 / 0.003, 1 / 0.003, 1 / 0.007).asDiagonal();
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < kNumAntennas; ++i) {
      // Epoch 7 has no CLAS (an outage), epoch 3 lacks antenna 2.
      if (k == 7 || (k == 3 && i == 2)) continue;
      const Eigen::Vector3d z(0.1 * k + i + 0.01 * rng->Normal(), 2.0 * i + 0.01 * rng->Normal(), 0.02 * rng->Normal());
      out[k].clas.push_back(PositionFactor(FactorKind::kClas, i, z, w_clas, RobustKernel{}));
    }
    for (int m = 0; m < kNumPairs; ++m) {
      if (k % 5 == 4 && m == 1) continue;
      const Eigen::Vector3d b(1.0 * (kPairs[m].rover - kPairs[m].base) + 0.003 * rng->Normal(),
                              2.0 * (kPairs[m].rover - kPairs[m].base) + 0.003 * rng->Normal(), 0.007 * rng->Normal());
      out[k].mb.push_back(MovingBaseFactor(m, b, w_mb, RobustKernel{}));
    }
  }
  return out;
}

void Push(SmootherChain* chain, const EpochData& d, double t, bool first) {
  chain->PushEpoch(t, SmootherState::Zero());
  const int k = chain->size() - 1;
  if (k > 0) chain->SetTransition(k - 1, std::make_shared<TransitionCost>(0.05, Sigmas()));
  if (first) chain->AddUnary(k, ChainUnary{nullptr, std::make_shared<StatePriorCost>(20.0, Sigmas()), RobustKernel{}});
  for (const Factor& f : d.clas) chain->AddUnary(k, ChainUnary{std::make_shared<EpochFactorCost>(f, true), nullptr, f.kernel});
  for (const Factor& f : d.mb) chain->AddUnary(k, ChainUnary{std::make_shared<EpochFactorCost>(f, false), nullptr, f.kernel});
}

TEST(SmootherChain, MarginalisationMatchesFullBatch) {
  RandomStream rng(11, "smoother/chain/marginalisation");
  const int n = 30;
  const std::vector<EpochData> data = MakeEpochs(n, &rng);
  SmootherChain full;
  for (int k = 0; k < n; ++k) Push(&full, data[k], 0.05 * k, k == 0);
  const ChainSolveReport rf = full.Solve(5, 1e-13, true);
  ASSERT_FALSE(rf.failed);
  std::vector<PositionCovariance> cov_full;
  ASSERT_TRUE(full.PositionMarginals(&cov_full));

  SmootherChain window;
  for (int k = 0; k < n; ++k) {
    Push(&window, data[k], 0.05 * k, k == 0);
    ASSERT_FALSE(window.Solve(5, 1e-13, true).failed);
    if (window.size() > 4) ASSERT_TRUE(window.MarginalizeFront());
  }
  ASSERT_EQ(window.size(), 4);
  SmootherMatrix newest;
  ASSERT_TRUE(window.NewestMarginal(&newest));
  const SmootherState& a = full.epoch(n - 1).x;
  const SmootherState& b = window.epoch(window.size() - 1).x;
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-9) << (a - b).transpose();
  const PositionCovariance& ca = cov_full[n - 1];
  const double scale = ca.cwiseAbs().maxCoeff();
  EXPECT_LT((ca - newest.topLeftCorner<12, 12>()).cwiseAbs().maxCoeff(), 1e-9 * scale);
  // The three states still in the window too.
  for (int j = 0; j < 3; ++j) {
    EXPECT_LT((full.epoch(n - 4 + j).x - window.epoch(j).x).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(SmootherChain, MarginalsEqualDenseInverse) {
  RandomStream rng(12, "smoother/chain/dense");
  const int n = 12;
  const std::vector<EpochData> data = MakeEpochs(n, &rng);
  SmootherChain chain;
  for (int k = 0; k < n; ++k) Push(&chain, data[k], 0.05 * k, k == 0);
  ASSERT_FALSE(chain.Solve(5, 1e-13, true).failed);
  std::vector<PositionCovariance> cov;
  ASSERT_TRUE(chain.PositionMarginals(&cov));
  // Dense normal matrix from the factors' own Jacobians.
  const int dim = n * kStateDim;
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(dim, dim);
  for (int k = 0; k < n; ++k) {
    const ChainEpoch& e = chain.epoch(k);
    for (const ChainUnary& u : e.unary) {
      const ceres::CostFunction& c = u.measurement ? static_cast<const ceres::CostFunction&>(*u.measurement)
                                                   : static_cast<const ceres::CostFunction&>(*u.prior);
      Eigen::Matrix<double, Eigen::Dynamic, kStateDim, Eigen::RowMajor> j(c.num_residuals(), kStateDim);
      Eigen::VectorXd r(c.num_residuals());
      const double* p[1] = {e.x.data()};
      double* jp[1] = {j.data()};
      c.Evaluate(p, r.data(), jp);
      h.block<kStateDim, kStateDim>(k * kStateDim, k * kStateDim) += j.transpose() * j;
    }
    if (k + 1 < n) {
      Eigen::Matrix<double, kTransitionDim, kStateDim, Eigen::RowMajor> j0, j1;
      Eigen::Matrix<double, kTransitionDim, 1> r;
      const double* p[2] = {e.x.data(), chain.epoch(k + 1).x.data()};
      double* jp[2] = {j0.data(), j1.data()};
      e.to_next->Evaluate(p, r.data(), jp);
      Eigen::Matrix<double, kTransitionDim, 2 * kStateDim> j;
      j << j0, j1;
      h.block<2 * kStateDim, 2 * kStateDim>(k * kStateDim, k * kStateDim) += j.transpose() * j;
    }
  }
  const Eigen::MatrixXd inv = h.ldlt().solve(Eigen::MatrixXd::Identity(dim, dim));
  for (int k = 0; k < n; ++k) {
    const Eigen::MatrixXd block = inv.block<12, 12>(k * kStateDim, k * kStateDim);
    EXPECT_LT((block - cov[k]).cwiseAbs().maxCoeff(), 1e-7 * block.cwiseAbs().maxCoeff()) << "epoch " << k;
  }
}

}  // namespace
}  // namespace adt::est
