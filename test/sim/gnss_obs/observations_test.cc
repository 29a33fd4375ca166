#include "sim/gnss_obs/observations.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/stats.h"
#include "test/sim/gnss_obs/analytic_truth.h"

namespace adt::gnss_obs {
namespace {

constexpr double kDeg = kPi / 180.0;

ObservationSet Emulate(const ObservationOptions& options, double noise_scale, std::size_t epochs = 20,
                       double rate_hz = 5.0, std::uint64_t seed = 1) {
  EmulationInputs in;
  in.rate_hz = rate_hz;
  in.noise_scale = noise_scale;
  in.seed = seed;
  return EmulateObservations(options, in, test::CircleTruth(epochs, rate_hz));
}

TEST(Observations, NoiseFreeCodeMinusPhaseIsTwiceTheIonosphereAndDopplerIsTheRangeRate) {
  ObservationOptions options;
  options.body.clear();
  const ObservationSet obs = Emulate(options, 0.0);
  const auto& e0 = obs.receivers[0][10];
  const auto& e1 = obs.receivers[0][11];
  ASSERT_GE(e0.sats.size(), 14u);
  for (const SatObservation& s : e0.sats) {
    const Ephemeris& eph = obs.sky.ephemerides[s.sat_index];
    // Code - phase * lambda = 2 I_f - lambda N: the L1/L2 combination removes N's scale only
    // through whole cycles, so check the ionosphere ratio via phase errors: e_f = -I_f + T.
    const double i1 = -(s.phase_error_m[0] - s.phase_error_m[1]) / (1.0 - std::pow(kFreqL1 / CarrierHz(eph.sat.system, 1), 2));
    EXPECT_GT(i1, 0.5);
    EXPECT_LT(i1, 40.0);
    const double lambda = WavelengthM(eph.sat.system, 0);
    const double n = s.phase_cyc[0] - (s.code_m[0] - 2.0 * i1) / lambda;
    EXPECT_NEAR(n, std::round(n), 1e-3) << eph.sat.Name();  // integer ambiguity, nothing else
    // Doppler = -(range rate)/lambda: compare with the phase change over 0.2 s.
    for (const SatObservation& s1 : e1.sats) {
      if (s1.sat_index != s.sat_index) continue;
      const double phase_rate = (s1.phase_cyc[0] - s.phase_cyc[0]) * 5.0;
      EXPECT_NEAR(-0.5 * (s.doppler_hz[0] + s1.doppler_hz[0]), phase_rate, 0.02) << eph.sat.Name();
    }
  }
}

TEST(Observations, SameSeedSameObservationsOtherSeedOtherNoise) {
  const ObservationOptions options;
  const ObservationSet a = Emulate(options, 1.0), b = Emulate(options, 1.0), c = Emulate(options, 1.0, 20, 5.0, 2);
  ASSERT_EQ(a.receivers[2][5].sats.size(), b.receivers[2][5].sats.size());
  for (std::size_t i = 0; i < a.receivers[2][5].sats.size(); ++i) {
    EXPECT_EQ(a.receivers[2][5].sats[i].code_m[0], b.receivers[2][5].sats[i].code_m[0]);
    EXPECT_EQ(a.receivers[2][5].sats[i].phase_cyc[1], b.receivers[2][5].sats[i].phase_cyc[1]);
  }
  EXPECT_NE(a.receivers[2][5].sats[0].code_m[0], c.receivers[2][5].sats[0].code_m[0]);
}

TEST(Observations, PhaseNoiseHasTheStatedSigma) {
  ObservationOptions options;
  options.body.clear();
  options.multipath_phase_sigma_m = 0.0;
  options.multipath_code_sigma_m = 0.0;
  options.iono_model_error = 0.0;
  options.tropo_model_error = 0.0;
  options.phase_sigma_m = 0.002;
  const ObservationSet noisy = Emulate(options, 1.0, 200);
  const ObservationSet clean = Emulate(options, 0.0, 200);
  // Normalised by the elevation factor, the phase error difference is N(0, sigma).
  std::vector<double> z;
  for (std::size_t k = 0; k < 200; ++k) {
    const auto& n = noisy.receivers[0][k].sats;
    const auto& c = clean.receivers[0][k].sats;
    ASSERT_EQ(n.size(), c.size());
    for (std::size_t i = 0; i < n.size(); ++i) {
      const double ef = 0.5 + 0.5 / std::sin(std::max(n[i].elevation_rad, 5.0 * kDeg));
      z.push_back((n[i].phase_error_m[0] - c[i].phase_error_m[0]) / ef);
    }
  }
  double ss = 0.0;
  for (double v : z) ss += v * v;
  const double sigma = std::sqrt(ss / z.size());
  EXPECT_NEAR(sigma, 0.002, 0.002 * 4.0 / std::sqrt(2.0 * z.size()));  // 4 standard errors
}

TEST(Observations, TruckBodyShadesMoreWhenTall) {
  ObservationOptions open;
  open.body.clear();
  ObservationOptions tall = open;
  tall.body.push_back(BodyBox{BodySection::kRear, {-7.2, -1.7, -1.2}, {-1.8, 1.7, 4.0}});
  const ObservationSet a = Emulate(open, 0.0, 50), b = Emulate(tall, 0.0, 50);
  EXPECT_EQ(a.report.shaded_by_body, 0u);
  EXPECT_GT(b.report.shaded_by_body, 50u);
  // The rear box contains antennas 3 and 4 (x -5.6 and ... -1.4 is outside): antenna 3 is never
  // shaded by it, antenna 1 is.
  std::size_t n1_a = 0, n1_b = 0, n3_a = 0, n3_b = 0;
  for (std::size_t k = 0; k < 50; ++k) {
    n1_a += a.receivers[0][k].sats.size();
    n1_b += b.receivers[0][k].sats.size();
    n3_a += a.receivers[2][k].sats.size();
    n3_b += b.receivers[2][k].sats.size();
  }
  EXPECT_LT(n1_b, n1_a);
  EXPECT_EQ(n3_b, n3_a);
}

TEST(Observations, ShadeRotatesWithArticulation) {
  // The same truck pose but the rear section turned by 30 deg: the front antennas lose other
  // satellites to the dump body.
  ObservationOptions options;
  options.body = {BodyBox{BodySection::kRear, {-7.2, -1.7, -1.2}, {-1.8, 1.7, 5.0}}};
  EmulationInputs in;
  in.rate_hz = 1.0;
  in.noise_scale = 0.0;
  auto straight = test::CircleTruth(1, 1.0, 0.0, 20.0, 0.0);
  auto turned = straight;
  turned[0].X_WR = Eigen::Translation3d(straight[0].X_WR.translation()) *
                   Eigen::AngleAxisd(30.0 * kDeg, Eigen::Vector3d::UnitZ());
  const ObservationSet a = EmulateObservations(options, in, straight);
  const ObservationSet b = EmulateObservations(options, in, turned);
  std::vector<int> sa, sb;
  for (const auto& s : a.receivers[0][0].sats) sa.push_back(s.sat_index);
  for (const auto& s : b.receivers[0][0].sats) sb.push_back(s.sat_index);
  EXPECT_NE(sa, sb);
}

TEST(Observations, SlipsAreFlaggedAndJumpWholeCycles) {
  ObservationOptions options;
  options.body.clear();
  options.slip_rate_per_hour = 3600.0;  // ~ one per 5 s per channel at 5 Hz (x speed gain)
  options.multipath_phase_sigma_m = 0.0;
  options.phase_sigma_m = 0.0;
  options.iono_model_error = 0.0;
  options.tropo_model_error = 0.0;
  options.code_sigma_m = 0.0;
  options.multipath_code_sigma_m = 0.0;
  const ObservationSet slipped = Emulate(options, 1.0, 50);
  options.slip_rate_per_hour = 0.0;
  const ObservationSet clean = Emulate(options, 1.0, 50);
  EXPECT_GT(slipped.report.slips, 20u);
  std::size_t flagged = 0, jumps = 0;
  for (std::size_t k = 1; k < 50; ++k) {
    const auto& s = slipped.receivers[1][k].sats;
    const auto& c = clean.receivers[1][k].sats;
    const auto& s0 = slipped.receivers[1][k - 1].sats;
    const auto& c0 = clean.receivers[1][k - 1].sats;
    for (std::size_t i = 0; i < s.size() && i < s0.size(); ++i) {
      ASSERT_EQ(s[i].sat_index, c[i].sat_index);
      for (int f = 0; f < 2; ++f) {
        const double jump = (s[i].phase_cyc[f] - c[i].phase_cyc[f]) - (s0[i].phase_cyc[f] - c0[i].phase_cyc[f]);
        if (std::fabs(jump) > 0.5) {
          ++jumps;
          EXPECT_NEAR(jump, std::round(jump), 1e-6);
          EXPECT_EQ(s[i].lli[f], 1);
        }
        flagged += s[i].lli[f];
      }
    }
  }
  EXPECT_GT(jumps, 0u);
  EXPECT_EQ(flagged, jumps);
}

TEST(Observations, DroppedEpochsComeInGaps) {
  ObservationOptions options;
  options.epoch_drop_rate_per_minute = 30.0;
  options.drop_min_sec = 0.4;
  options.drop_max_sec = 0.4;
  const ObservationSet obs = Emulate(options, 1.0, 300, 10.0);
  EXPECT_GT(obs.report.dropped_epochs, 20u);
  // Every gap is exactly 4 epochs long (0.4 s at 10 Hz) unless two gaps touch.
  for (int a = 0; a < kNumAntennas; ++a) {
    std::size_t run = 0;
    for (std::size_t k = 0; k < 300; ++k) {
      if (!obs.receivers[a][k].present) {
        ++run;
      } else if (run > 0) {
        EXPECT_EQ(run % 4, 0u);
        run = 0;
      }
    }
  }
}

TEST(Observations, OutageZoneBlocksEverySatellite) {
  ObservationOptions options;
  EmulationInputs in;
  in.rate_hz = 5.0;
  in.noise_scale = 0.0;
  in.outages = {gnss::Outage{0.0, 0.0, 0.0, 0.0, 3.0}};  // the circle starts at the origin
  const ObservationSet obs = EmulateObservations(options, in, test::CircleTruth(20, 5.0));
  EXPECT_TRUE(obs.receivers[0][0].sats.empty() || obs.receivers[3][0].sats.empty());
  EXPECT_GT(obs.report.in_outage, 0u);
  EXPECT_FALSE(obs.receivers[0][19].sats.empty());
}

}  // namespace
}  // namespace adt::gnss_obs
