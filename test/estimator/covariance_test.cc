// The output covariance model (covariance.h) against Monte Carlo: CLAS errors mostly common to
// the four antennas and baselines made of per-antenna carrier errors (the emulator's and a real
// moving base's structure). With N = 3000 epochs the relative standard error of a sample
// variance is sqrt(2 / N) = 2.6 %; tolerance 12 % (4.6 standard errors). The paper's weights
// ignore both dependences, so before the model the ratios were far off (clas_only heading 0.1,
// proposed heading 1.7 on the emulator's runs): the bound would catch a wrong model.
#include "estimator/covariance.h"

#include <gtest/gtest.h>

#include <array>
#include <string>

#include "core/angles.h"
#include "core/rng.h"
#include "core/stats.h"
#include "estimator/epoch_estimator.h"
#include "estimator/synthetic_epoch.h"

namespace adt::est {
namespace {

struct Ratios {
  double heading, articulation;
  std::array<double, 3> control_point;
};

Ratios MonteCarlo(const MethodOptions& method, double shared, bool mb_per_antenna) {
  const AntennaLayout layout;
  EstimatorOptions options;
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
  EstimatorOptions options;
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

}  // namespace
}  // namespace adt::est
