// Calibration tests of the GNSS emulator (CLAS spec 95% figures, TTFF, status fractions, re-fix
// times) on analytic trajectories. Tolerances are
// stated in standard errors derived from the (effective) sample size; calibration tests also
// print what they measured ("[measured] ...").
#include "sim/gnss/gnss_emulator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "core/stats.h"
#include "test/sim/gnss/gnss_test_util.h"

namespace adt::gnss {
namespace {

using testing::StraightTruth;

// Standard error of the sample p-quantile of n independent draws with density f_at_q there.
double QuantileStdError(double p, double f_at_q, std::size_t n) {
  return std::sqrt(p * (1.0 - p) / static_cast<double>(n)) / f_at_q;
}

// Per-seed independent sample of antenna 1's fixed CLAS error at the first fix epoch after 70 s
// (status streams are independent of the noise streams, so picking by status does not bias).
void SampleClasFixErrors(double speed_mps, int seeds, std::vector<double>* horizontal, std::vector<double>* vertical) {
  GnssOptions options;
  options.rate_hz = 1.0;
  for (int s = 0; s < seeds; ++s) {
    GnssEmulator emulator(options, static_cast<std::uint64_t>(1000 + s));
    GnssEpoch epoch;
    GnssErrorTruth errors;
    for (double t = 0.0; t < 200.0; t += 1.0) {
      emulator.Measure(StraightTruth(t, speed_mps), &epoch, &errors);
      if (t >= 70.0 && epoch.clas[0].status == FixStatus::kFix) {
        const Eigen::Vector3d e = errors.clas[0].total;
        horizontal->push_back(std::hypot(e.x(), e.y()));
        vertical->push_back(std::abs(e.z()));
        break;
      }
    }
  }
}

void CheckSpec95(double speed_mps, double spec_h_m, double spec_v_m) {
  const int seeds = 8000;
  std::vector<double> h, v;
  SampleClasFixErrors(speed_mps, seeds, &h, &v);
  ASSERT_GT(h.size(), 0.95 * seeds);
  const double p95_h = Percentile(h, 0.95);
  const double p95_v = Percentile(v, 0.95);
  // Standard errors at the calibrated sigmas: radial (Rayleigh) density at its 95% point
  // r = 2.448 s is 0.1224 / s; |normal| density at 1.96 s is 0.1169 / s.
  const double s_h = spec_h_m / 2.4477;
  const double s_v = spec_v_m / 1.96;
  const double se_h = QuantileStdError(0.95, 0.1224 / s_h, h.size());
  const double se_v = QuantileStdError(0.95, 0.1169 / s_v, v.size());
  std::printf("[measured] CLAS speed %.1f m/s: 95%% H %.4f m (spec %.3f, se %.4f), 95%% V %.4f m (spec %.3f, se %.4f), n=%zu\n",
              speed_mps, p95_h, spec_h_m, se_h, p95_v, spec_v_m, se_v, h.size());
  // Tolerance: 5% of the spec figure, which is > 4 standard errors at this sample size.
  ASSERT_LT(4.0 * se_h, 0.05 * spec_h_m);
  EXPECT_NEAR(p95_h, spec_h_m, 0.05 * spec_h_m);
  EXPECT_NEAR(p95_v, spec_v_m, 0.05 * spec_v_m);
}

TEST(GnssCalibrationTest, ClasDefaultsReproduceStaticSpec95) { CheckSpec95(0.0, 0.06, 0.12); }
TEST(GnssCalibrationTest, ClasDefaultsReproduceMovingSpec95) { CheckSpec95(10.0, 0.12, 0.24); }

TEST(GnssCalibrationTest, TimeToFirstFixMeetsSpecAt95Percent) {
  GnssOptions options;
  options.rate_hz = 5.0;
  std::vector<double> ttff;
  for (int s = 0; s < 2000; ++s) {
    GnssEmulator emulator(options, static_cast<std::uint64_t>(s));
    std::array<double, kNumAntennas> first{-1, -1, -1, -1};
    GnssEpoch epoch;
    for (int k = 0; k < 600; ++k) {
      const double t = k * 0.2;
      emulator.Measure(StraightTruth(t, 0.0), &epoch, nullptr);
      bool all = true;
      for (int i = 0; i < kNumAntennas; ++i) {
        if (first[i] < 0 && epoch.clas[i].status == FixStatus::kFix) first[i] = t;
        all = all && first[i] >= 0;
      }
      if (all) break;
    }
    for (double f : first) ttff.push_back(f < 0 ? 1e9 : f);
  }
  std::size_t within = 0;
  for (double f : ttff) within += f <= 60.0;
  const double fraction = static_cast<double>(within) / ttff.size();
  // Closed form for the defaults: TTFF = 15 s + Exp(12 s), P(<= 60 s) = 1 - exp(-45/12).
  const double expected = 1.0 - std::exp(-45.0 / 12.0);
  const double se = std::sqrt(expected * (1.0 - expected) / ttff.size());
  std::printf("[measured] CLAS TTFF <= 60 s fraction %.4f (expected %.4f), p95 %.1f s, min %.1f s\n", fraction, expected,
              Percentile(ttff, 0.95), *std::min_element(ttff.begin(), ttff.end()));
  EXPECT_GE(fraction, 0.95);
  EXPECT_NEAR(fraction, expected, 4.0 * se + 0.002);  // + quantisation to the 0.2 s epoch
  EXPECT_GE(*std::min_element(ttff.begin(), ttff.end()), 15.0);
}

// Long-run status fractions of an alternating renewal process with exponential phases:
// p = a / (a + b), standard error sqrt(2) a b / ((a + b)^2 sqrt(cycles)).
TEST(GnssCalibrationTest, FixStateLongRunFractionsMatchTheirParameters) {
  const double rate = 5.0, duration = 60000.0;
  {
    GnssOptions o;
    o.clas.environment = Environment::kCustom;
    o.clas.status.float_episode_rate_per_hour = 60.0;  // a = 60 s fixed on average
    o.clas.status.float_episode_mean_sec = 20.0;       // b = 20 s float
    GnssEmulator emulator(o, 21);
    std::array<double, kNumAntennas> fix{}, flt{}, none{};
    GnssEpoch epoch;
    const long n = std::lround(duration * rate);
    for (long k = 0; k < n; ++k) {
      emulator.Measure(StraightTruth(k / rate, 0.0), &epoch, nullptr);
      if (k / rate < 100.0) continue;  // after the first fix
      for (int i = 0; i < kNumAntennas; ++i) {
        fix[i] += epoch.clas[i].status == FixStatus::kFix;
        flt[i] += epoch.clas[i].status == FixStatus::kFloat;
        none[i] += epoch.clas[i].status == FixStatus::kNone;
      }
    }
    const double a = 60.0, b = 20.0, cycles = 4.0 * (duration - 100.0) / (a + b);
    const double se = std::sqrt(2.0) * a * b / ((a + b) * (a + b) * std::sqrt(cycles));
    double total_fix = 0.0, total = 0.0;
    for (int i = 0; i < kNumAntennas; ++i) {
      total_fix += fix[i];
      total += fix[i] + flt[i] + none[i];
      EXPECT_EQ(none[i], 0.0);
    }
    std::printf("[measured] CLAS fix fraction %.4f (expected %.4f, se %.4f)\n", total_fix / total, a / (a + b), se);
    // + half an epoch per phase (transitions happen at the first epoch after the drawn time).
    EXPECT_NEAR(total_fix / total, a / (a + b), 4.0 * se + 0.5 / rate / (a + b));
  }
  {
    GnssOptions o;
    o.clas.environment = Environment::kCustom;
    o.clas.blockage_rate_per_hour = 30.0;  // a = 120 s of sky
    o.clas.blockage_mean_sec = 10.0;       // b = 10 s blocked
    GnssEmulator emulator(o, 22);
    double none = 0.0, total = 0.0;
    GnssEpoch epoch;
    const long n = std::lround(duration * rate);
    for (long k = 0; k < n; ++k) {
      emulator.Measure(StraightTruth(k / rate, 0.0), &epoch, nullptr);
      none += epoch.clas[0].status == FixStatus::kNone;
      total += 1.0;
      // A blockage hits every receiver at once.
      for (int i = 1; i < kNumAntennas; ++i) EXPECT_EQ(epoch.clas[i].status == FixStatus::kNone, epoch.clas[0].status == FixStatus::kNone);
    }
    const double a = 120.0, b = 10.0, cycles = duration / (a + b);
    const double se = std::sqrt(2.0) * a * b / ((a + b) * (a + b) * std::sqrt(cycles));
    std::printf("[measured] blockage none fraction %.4f (expected %.4f, se %.4f)\n", none / total, b / (a + b), se);
    EXPECT_NEAR(none / total, b / (a + b), 4.0 * se + 0.5 / rate / (a + b));
  }
}

// Re-fix time after scheduled outages: uniform in mean * [1 - s, 1 + s], mean 13 s (CLAS, short
// outage) / 37 s (long), RTK 3 / 7 s, moving base 3-7 s.
TEST(GnssCalibrationTest, RefixTimesAfterBridgeAndTunnel) {
  struct Case {
    double outage_sec;
    double clas_mean, rtk_mean;
  };
  for (const Case& c : {Case{2.0, 13.0, 3.0}, Case{30.0, 37.0, 7.0}}) {
    GnssOptions o;
    o.clas.environment = Environment::kCustom;
    o.clas.status.float_episode_rate_per_hour = 0.0;
    o.rtk.status.float_episode_rate_per_hour = 0.0;
    o.moving_base.status.float_episode_rate_per_hour = 0.0;
    const double period = 150.0;
    const int outages = 120;
    for (int j = 0; j < outages; ++j) o.faults.outages.push_back({period * (j + 1), c.outage_sec, 0, 0, 0});
    GnssEmulator emulator(o, 31);
    const double rate = 10.0;
    std::vector<double> clas, rtk, mb;
    std::array<double, kNumAntennas> clas_back{}, rtk_back{};
    std::array<double, kNumPairs> mb_back{};
    clas_back.fill(-1);
    rtk_back.fill(-1);
    mb_back.fill(-1);
    GnssEpoch epoch, previous;
    for (long k = 0; k < std::lround((outages + 1) * period * rate); ++k) {
      const double t = k / rate;
      emulator.Measure(StraightTruth(t, 0.0), &epoch, nullptr);
      if (k > 0) {
        for (int i = 0; i < kNumAntennas; ++i) {
          if (previous.clas[i].status == FixStatus::kNone && epoch.clas[i].status != FixStatus::kNone) clas_back[i] = t;
          if (clas_back[i] >= 0 && epoch.clas[i].status == FixStatus::kFix) {
            clas.push_back(t - clas_back[i]);
            clas_back[i] = -1;
          }
          if (previous.rtk[i].status == FixStatus::kNone && epoch.rtk[i].status != FixStatus::kNone) rtk_back[i] = t;
          if (rtk_back[i] >= 0 && epoch.rtk[i].status == FixStatus::kFix) {
            rtk.push_back(t - rtk_back[i]);
            rtk_back[i] = -1;
          }
        }
        for (int m = 0; m < kNumPairs; ++m) {
          if (previous.moving_base[m].status == FixStatus::kNone && epoch.moving_base[m].status != FixStatus::kNone) {
            mb_back[m] = t;
          }
          if (mb_back[m] >= 0 && epoch.moving_base[m].status == FixStatus::kFix) {
            mb.push_back(t - mb_back[m]);
            mb_back[m] = -1;
          }
        }
      }
      previous = epoch;
    }
    auto check = [&](const char* name, const std::vector<double>& x, double mean, double spread) {
      ASSERT_EQ(x.size() % outages, 0u) << name;
      ASSERT_GE(x.size(), static_cast<std::size_t>(outages)) << name;
      const double half = spread * mean;
      const double se = half / std::sqrt(3.0 * x.size());
      const double dt = 1.0 / rate;
      std::printf("[measured] re-fix %s after %.0f s outage: mean %.2f s (expected %.2f), range [%.1f, %.1f] s\n", name,
                  c.outage_sec, testing::Mean(x), mean, *std::min_element(x.begin(), x.end()),
                  *std::max_element(x.begin(), x.end()));
      EXPECT_NEAR(testing::Mean(x), mean + dt / 2, 4.0 * se + dt / 2) << name;
      EXPECT_GE(*std::min_element(x.begin(), x.end()), mean - half - 1e-9) << name;
      EXPECT_LE(*std::max_element(x.begin(), x.end()), mean + half + dt + 1e-9) << name;
    };
    check("clas", clas, c.clas_mean, o.clas.status.refix_spread_fraction);
    check("rtk", rtk, c.rtk_mean, o.rtk.status.refix_spread_fraction);
    check("moving base", mb, 5.0, 0.4);
  }
}

// CLAS-only heading from antennas 1 -> 2 (2.8 m apart): long-run std against the closed form
// sqrt(2) * sigma_per_antenna / L, and the closed form against the paper (Table 1 static
// 0.112 deg, Table 2 moving RMS 0.936 deg at ~10 km/h).
void CheckHeading(double speed_mps, double paper_deg) {
  GnssOptions o;
  o.clas.environment = Environment::kCustom;
  o.clas.status.float_episode_rate_per_hour = 0.0;
  GnssEmulator emulator(o, 51);
  std::vector<double> heading_deg;
  GnssEpoch epoch;
  for (int k = 0; k < 60000; ++k) {
    emulator.Measure(StraightTruth(k * 1.0, speed_mps), &epoch, nullptr);
    if (epoch.clas[0].status != FixStatus::kFix || epoch.clas[1].status != FixStatus::kFix) continue;
    const Eigen::Vector3d d = epoch.clas[1].p_W - epoch.clas[0].p_W;
    heading_deg.push_back(std::atan2(d.y(), d.x()) * 180.0 / M_PI);
  }
  // The independent part grows when moving, the white noise does not.
  const double k = speed_mps >= o.clas.moving_speed_mps ? o.clas.moving_independent_factor_h : 1.0;
  const double sigma_ind = std::sqrt(1.0 - o.clas.shared_fraction) * o.clas.correlated_sigma_h_m;
  const double per_antenna = std::hypot(k * sigma_ind, o.clas.white_sigma_h_m);
  const double expected_deg = std::sqrt(2.0) * per_antenna / 2.8 * 180.0 / M_PI;
  const double phi = std::exp(-1.0 / o.clas.independent_tau_sec);
  const double se = testing::SigmaStdErrorAr1(expected_deg, phi, heading_deg.size());
  const double measured = testing::StdDev(heading_deg);
  std::printf("[measured] CLAS-only heading std at %.1f m/s: %.4f deg (closed form %.4f, se %.4f; paper %.3f)\n",
              speed_mps, measured, expected_deg, se, paper_deg);
  EXPECT_NEAR(measured, expected_deg, 4.0 * se);
  EXPECT_NEAR(expected_deg, paper_deg, 0.05 * paper_deg);
}

TEST(GnssCalibrationTest, ClasOnlyHeadingMatchesThePaperStatic) { CheckHeading(0.0, 0.112); }
TEST(GnssCalibrationTest, ClasOnlyHeadingMatchesThePaperMoving) { CheckHeading(2.8, 0.936); }

// Long-run CLAS fix fraction of the four antennas' fix-state machines, static, 1e5 s at 2 Hz (the
// first 100 s, before the first fix, left out).
double ClasFixFraction(const GnssOptions& o) {
  GnssEmulator emulator(o, 61);
  double fix = 0.0, total = 0.0;
  GnssEpoch epoch;
  for (int k = 0; k < 2 * 100000; ++k) {
    emulator.Measure(StraightTruth(k * 0.5, 0.0), &epoch, nullptr);
    if (k < 2 * 100) continue;
    for (const auto& s : epoch.clas) fix += s.status == FixStatus::kFix;
    total += kNumAntennas;
  }
  return fix / total;
}

// Without blockages the fix-state machine alternates fixed spells (exponential, mean 3600 / rate s)
// and float episodes (exponential, mean E s): an alternating renewal process whose long-run fix
// fraction is a / (a + b), a = 3600 / rate, b = E. Its standard error over T seconds of one antenna
// is sqrt(2 a^2 b^2 / ((a + b)^3 T)) (renewal-reward CLT with exponential spells); the bound is
// 4 of them, taken for one antenna (the four are averaged, so this is conservative). A missed
// episode end, a doubled rate or a wrong mean moves the fraction by far more than that.
void CheckRenewalFixFraction(const GnssOptions& o, double rate_per_hour, double episode_mean_sec, const char* what) {
  const double a = 3600.0 / rate_per_hour;
  const double b = episode_mean_sec;
  const double expected = a / (a + b);
  const double se = std::sqrt(2.0 * a * a * b * b / (std::pow(a + b, 3) * 99900.0));
  const double measured = ClasFixFraction(o);
  std::printf("[measured] %s: CLAS fix fraction %.4f (renewal %.4f, se %.4f)\n", what, measured, expected, se);
  EXPECT_NEAR(measured, expected, 4.0 * se) << what;
}

// The open-sky preset has no blockage, so its fix fraction is the renewal value of its float
// episodes (4 / h of 30 s: 0.9677), and so is a custom environment of frequent long episodes
// (60 / h of 60 s: 0.5).
TEST(GnssCalibrationTest, FixFractionIsTheRenewalValueOfTheFloatEpisodes) {
  GnssOptions open_sky;
  open_sky.clas.environment = Environment::kOpenSky;
  const EnvironmentParams p = ResolveEnvironment(open_sky.clas);
  ASSERT_EQ(p.blockage_rate_per_hour, 0.0) << "the open-sky renewal value assumes no blockage";
  CheckRenewalFixFraction(open_sky, p.clas_float_episode_rate_per_hour, p.clas_float_episode_mean_sec, "open sky");

  GnssOptions custom;
  custom.clas.environment = Environment::kCustom;
  custom.clas.blockage_rate_per_hour = 0.0;
  custom.clas.status.float_episode_rate_per_hour = 60.0;
  custom.clas.status.float_episode_mean_sec = 60.0;
  CheckRenewalFixFraction(custom, 60.0, 60.0, "custom 60/h x 60 s");
}

// Environment presets against the measured CLAS fix rates of FACTS.md (>= 80% open sky, >= 50%
// suburban) and their order. Suburban and mountain add blockages that overlap the other phases
// (and are followed by single and a re-fix delay), so they have no renewal value here: only
// these bounds.
TEST(GnssCalibrationTest, EnvironmentPresetFixRates) {
  double previous = 1.0;
  for (Environment env : {Environment::kOpenSky, Environment::kSuburban, Environment::kMountain}) {
    GnssOptions o;
    o.clas.environment = env;
    const double rate = ClasFixFraction(o);
    std::printf("[measured] environment %s: CLAS fix rate %.3f\n", std::string(EnumToString(env)).c_str(), rate);
    if (env == Environment::kOpenSky) {
      EXPECT_GE(rate, 0.8);
    } else if (env == Environment::kSuburban) {
      EXPECT_GE(rate, 0.5);
    }
    EXPECT_LT(rate, previous);
    previous = rate;
  }
}

}  // namespace
}  // namespace adt::gnss
