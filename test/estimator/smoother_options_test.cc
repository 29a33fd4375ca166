// The smoother's CLAS variance split: the common share of the correlated variance derived from
// the estimator's one definition (the common share of the total variance) must give that share
// back through ClasErrorFractions at standstill, and the estimator's default (0.970 of the total,
// 2.40 cm correlated / 2 mm white) must be the default scenarios' 0.977 of the correlated part.
#include "estimator/smoother_options.h"

#include <gtest/gtest.h>

#include "estimator/estimator_options.h"

namespace adt::est {
namespace {

TEST(SmootherOptions, SharedOfCorrelatedRoundTripsThroughTheFractions) {
  SmootherOptions o;
  for (const double shared_of_total : {0.0, 0.5, 0.9, 0.973}) {
    const double s = ClasSharedOfCorrelated(shared_of_total, o.clas_correlated_sigma_h_m, o.clas_white_sigma_h_m);
    const ClasFractions f = ClasErrorFractions(o, s, 0.0);
    EXPECT_NEAR(f.common(0), shared_of_total, 1e-12);
    EXPECT_NEAR(f.common(0) + f.antenna(0) + f.white(0), 1.0, 1e-12);
  }
}

TEST(SmootherOptions, EstimatorDefaultIsTheEmulatorsCorrelatedShare) {
  const SmootherOptions o;
  const double s =
      ClasSharedOfCorrelated(EstimatorOptions{}.clas_shared_fraction, o.clas_correlated_sigma_h_m, o.clas_white_sigma_h_m);
  // 0.9700 (1 + (0.2 / 2.40)^2) = 0.977, the shared_fraction of scenarios/figure8.yaml.
  EXPECT_NEAR(s, kDefaultScenarioClasHorizontal.shared_fraction, 1e-9);
  // A share of the total that leaves no room for white noise still keeps a per-antenna bias.
  EXPECT_LT(ClasSharedOfCorrelated(1.0, 0.02, 0.002), 1.0);
}

}  // namespace
}  // namespace adt::est
