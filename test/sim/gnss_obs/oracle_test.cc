#include "sim/gnss_obs/oracle.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "test/sim/gnss_obs/analytic_truth.h"

namespace adt::gnss_obs {
namespace {

ObservationSet NoiseFree() {
  ObservationOptions options;
  options.body.clear();
  EmulationInputs in;
  in.rate_hz = 1.0;
  in.noise_scale = 0.0;
  return EmulateObservations(options, in, test::CircleTruth(3, 1.0));
}

TEST(Oracle, NoiseFreeObservationsGiveTheTrueBaseline) {
  const ObservationSet obs = NoiseFree();
  for (int m = 0; m < kNumPairs; ++m) {
    const OracleResult o = OracleBaselineError(obs, kPairs[m].base, kPairs[m].rover, 1, 15.0 * kPi / 180.0, 2, 0.003);
    ASSERT_TRUE(o.valid);
    EXPECT_GE(o.num_double_differences, 20);
    EXPECT_LT(o.delta_W.norm(), 5e-4) << PairLabel(m);  // differential atmosphere over metres: ~0.2 mm
  }
}

TEST(Oracle, PlantedRoverErrorAlongTheGeometryIsRecovered) {
  // Add u . d to every rover phase error (the range change of moving the rover by d): the
  // oracle must return d (a rigid offset is exactly what the double differences see).
  ObservationSet obs = NoiseFree();
  const Eigen::Vector3d d_W(0.03, -0.02, 0.05);
  const Eigen::Vector3d d_ecef = obs.R_EcefW() * d_W;
  for (SatObservation& s : obs.receivers[1][1].sats) {
    for (int f = 0; f < 2; ++f) s.phase_error_m[f] -= s.los_ecef.dot(d_ecef);
  }
  const OracleResult o = OracleBaselineError(obs, 0, 1, 1, 15.0 * kPi / 180.0, 2, 0.003);
  ASSERT_TRUE(o.valid);
  EXPECT_NEAR((o.delta_W - d_W).norm(), 0.0, 1e-4);
}

TEST(Oracle, SingleSatelliteErrorIsTheWeightedLeastSquaresProjection) {
  // One satellite's rover phase error e: the offset is (H'WH)^-1 H'W y with y = e on that
  // satellite's double difference (or -e on every one when it is the reference).
  ObservationSet obs = NoiseFree();
  auto& sats = obs.receivers[1][1].sats;
  std::size_t target = 0;
  for (std::size_t i = 0; i < sats.size(); ++i) {
    if (obs.sky.ephemerides[sats[i].sat_index].sat.system == GnssSystem::kGps && sats[i].elevation_rad > 0.5 &&
        sats[i].elevation_rad < 1.0) {
      target = i;
      break;
    }
  }
  sats[target].phase_error_m[0] += 0.05;
  const OracleResult one = OracleBaselineError(obs, 0, 1, 1, 15.0 * kPi / 180.0, 1, 0.003);
  ASSERT_TRUE(one.valid);
  EXPECT_GT(one.delta_W.norm(), 0.005);
  EXPECT_LT(one.delta_W.norm(), 0.2);
  // Linear: twice the error, twice the offset.
  sats[target].phase_error_m[0] += 0.05;
  const OracleResult two = OracleBaselineError(obs, 0, 1, 1, 15.0 * kPi / 180.0, 1, 0.003);
  EXPECT_NEAR((two.delta_W - 2.0 * one.delta_W).norm(), 0.0, 1e-5);
}

TEST(Oracle, TooFewSatellitesIsInvalid) {
  ObservationSet obs = NoiseFree();
  obs.receivers[1][1].sats.resize(3);
  EXPECT_FALSE(OracleBaselineError(obs, 0, 1, 1, 15.0 * kPi / 180.0, 1, 0.003).valid);
}

TEST(ClassifyWrongFix, SeparatesCorrectIntegerAndStaleBase) {
  const Eigen::Vector3d v(2.78, 0.0, 0.0);
  EXPECT_EQ(ClassifyWrongFix(Eigen::Vector3d(0.01, 0.01, 0.0), v, 0.0), WrongFixCause::kNone);
  EXPECT_EQ(ClassifyWrongFix(Eigen::Vector3d(0.0, 0.0, 0.19), v, 0.0), WrongFixCause::kInteger);
  EXPECT_EQ(ClassifyWrongFix(Eigen::Vector3d(0.556, 0.01, 0.0), v, 0.2), WrongFixCause::kStaleBase);
  // An old base epoch but an offset unlike base velocity x age: integers.
  EXPECT_EQ(ClassifyWrongFix(Eigen::Vector3d(0.0, 0.0, 0.5), v, 0.2), WrongFixCause::kInteger);
  // The 2 cm boundary.
  EXPECT_EQ(ClassifyWrongFix(Eigen::Vector3d(0.0199, 0.0, 0.0), v, 0.0), WrongFixCause::kNone);
  EXPECT_EQ(ClassifyWrongFix(Eigen::Vector3d(0.0201, 0.0, 0.0), v, 0.0), WrongFixCause::kInteger);
}

}  // namespace
}  // namespace adt::gnss_obs
