// The three solvers against an independent long-double reference solve (reference_solve.h) on
// random epochs, including epochs where 15 cm CLAS jumps put Huber's linear region on all four
// CLAS blocks at once (FACTS.md: where IRLS-type solvers stall). A jump common to all antennas
// would not do it (the solution just follows it), so each antenna jumps 15 cm horizontally in a
// direction 90 deg from the previous one ("pinwheel"): the rigid baselines cannot follow, and
// every CLAS residual at the optimum stays near 15 cm = 6 sigma. Tolerance 0.1 mm.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/rng.h"
#include "estimator/epoch_estimator.h"
#include "estimator/synthetic_epoch.h"
#include "test/estimator/reference_solve.h"

namespace adt::est {
namespace {

struct Comparison {
  int epochs = 0;
  int misses = 0;            // epochs with an antenna more than 0.1 mm from the reference
  double max_error_m = 0.0;  // worst antenna distance to the reference
  int all_clas_down_weighted = 0;
};

Comparison Compare(const MethodOptions& method, Solver solver, const SyntheticNoise& noise, int n,
                   std::uint64_t seed) {
  const AntennaLayout layout;
  EstimatorOptions options;
  options.solver = solver;
  EpochEstimator estimator(method, options, layout);
  RandomStream rng(seed, "solver_test/" + method.name);
  Comparison c;
  for (int k = 0; k < n; ++k) {
    SyntheticNoise nk = noise;
    if (noise.clas_jump_W.norm() > 0.0) {  // pinwheel of that size, random phase
      const double a = rng.Uniform(-3.14159, 3.14159);
      for (int i = 0; i < 4; ++i) {
        const double ai = a + i * 3.14159265358979 / 2;
        nk.clas_fault_W[i] = noise.clas_jump_W.norm() * Eigen::Vector3d(std::cos(ai), std::sin(ai), 0.0);
      }
      nk.clas_jump_W.setZero();
    }
    const GnssEpoch epoch = MakeSyntheticEpoch(layout, RandomPose(&rng), nk, &rng);
    const StateEstimate e = estimator.Solve(epoch);
    const testing::ReferenceProblem ref = testing::MakeReference(epoch, method, layout, options.baseline_length_sigma_m);
    testing::VecL x;
    const auto& src = method.use_clas ? epoch.clas : epoch.rtk;
    for (int i = 0; i < 4; ++i) x.segment<3>(3 * i) = src[i].p_W.cast<long double>();
    const long double grad = testing::ReferenceSolve(ref, &x);
    EXPECT_LT(static_cast<double>(grad), 1e-6) << "reference did not converge";
    double worst = 0.0;
    for (int i = 0; i < 4; ++i) {
      EXPECT_TRUE(e.antenna_valid[i]);
      worst = std::max(worst, (e.p_WA_W[i] - x.segment<3>(3 * i).cast<double>()).norm());
    }
    bool all_down = true;
    for (int i = 0; i < 4; ++i) all_down = all_down && e.clas_verdict[i] == FactorVerdict::kDownWeighted;
    c.all_clas_down_weighted += all_down;
    c.max_error_m = std::max(c.max_error_m, worst);
    c.misses += !(worst <= 1e-4);
    ++c.epochs;
  }
  return c;
}

SyntheticNoise Nominal() {
  SyntheticNoise noise;
  noise.clas_common_fraction = 0.7;
  return noise;
}

SyntheticNoise Jump() {
  SyntheticNoise noise = Nominal();
  noise.clas_jump_W = Eigen::Vector3d(0.15, 0.0, 0.0);
  return noise;
}

TEST(SolverTest, NewtonReachesReferenceOnNominalEpochs) {
  for (const MethodOptions& m : {ProposedMethod(), ClasOnlyMethod(), RtkReferenceMethod()}) {
    const Comparison c = Compare(m, Solver::kGaussNewton, Nominal(), 150, 1);
    EXPECT_EQ(c.misses, 0) << m.name << " max error " << c.max_error_m;
    std::printf("newton, %s nominal: %d of %d epochs > 0.1 mm, max %.3g m\n", m.name.c_str(), c.misses, c.epochs,
                c.max_error_m);
  }
}

TEST(SolverTest, NewtonReachesReferenceWithHuberActiveOnAllClasBlocks) {
  const Comparison c = Compare(ProposedMethod(), Solver::kGaussNewton, Jump(), 300, 2);
  EXPECT_EQ(c.misses, 0) << "max error " << c.max_error_m;
  std::printf("newton, proposed pinwheel: %d of %d epochs > 0.1 mm, max %.3g m, all four down-weighted in %d\n",
              c.misses, c.epochs, c.max_error_m, c.all_clas_down_weighted);
  // The test covers what it claims: the kernel is active on all four blocks in most epochs.
  EXPECT_GT(c.all_clas_down_weighted, c.epochs * 9 / 10);
}

TEST(SolverTest, CeresAgreesWithReference) {
  for (const SyntheticNoise& noise : {Nominal(), Jump()}) {
    const Comparison c = Compare(ProposedMethod(), Solver::kCeres, noise, 150, 3);
    EXPECT_EQ(c.misses, 0) << "jump " << noise.clas_jump_W.norm() << " max error " << c.max_error_m;
    std::printf("ceres, jump %.2f m: %d of %d epochs > 0.1 mm, max %.3g m\n", noise.clas_jump_W.norm(), c.misses,
                c.epochs, c.max_error_m);
  }
}

TEST(SolverTest, TinySolverAgreesWithReference) {
  for (const SyntheticNoise& noise : {Nominal(), Jump()}) {
    const Comparison c = Compare(ProposedMethod(), Solver::kTinySolver, noise, 150, 4);
    EXPECT_EQ(c.misses, 0) << "jump " << noise.clas_jump_W.norm() << " max error " << c.max_error_m;
    std::printf("tiny, jump %.2f m: %d of %d epochs > 0.1 mm, max %.3g m\n", noise.clas_jump_W.norm(), c.misses,
                c.epochs, c.max_error_m);
  }
}

// The three back-ends on identical problems, with every robust kernel on CLAS and moving base.
TEST(SolverTest, BackEndsAgreeForEveryKernel) {
  const AntennaLayout layout;
  RandomStream rng(5, "solver_test/kernels");
  for (RobustLoss loss : {RobustLoss::kNone, RobustLoss::kHuber, RobustLoss::kCauchy, RobustLoss::kGemanMcClure,
                          RobustLoss::kDcs}) {
    MethodOptions m = ProposedMethod();
    m.clas_loss = loss;
    m.moving_base_loss = loss;
    EstimatorOptions options;
    EpochEstimator estimator(m, options, layout);
    double worst[3] = {0, 0, 0};
    for (int k = 0; k < 100; ++k) {
      const GnssEpoch epoch = MakeSyntheticEpoch(layout, RandomPose(&rng), Nominal(), &rng);
      StateEstimate scratch;
      EpochProblem p;
      StateVector x0;
      ASSERT_TRUE(estimator.BuildProblem(epoch, &p, &x0, &scratch));
      StateVector xs[3] = {x0, x0, x0};
      const Solver solvers[3] = {Solver::kGaussNewton, Solver::kCeres, Solver::kTinySolver};
      for (int s = 0; s < 3; ++s) SolveWith(solvers[s], p, options, &xs[s]);
      for (int s = 1; s < 3; ++s) worst[s] = std::max(worst[s], (xs[s] - xs[0]).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(worst[1], 1e-4) << "ceres vs newton, " << EnumToString(loss);
    EXPECT_LT(worst[2], 1e-4) << "tiny vs newton, " << EnumToString(loss);
  }
}

}  // namespace
}  // namespace adt::est
