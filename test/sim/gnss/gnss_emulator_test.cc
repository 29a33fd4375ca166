// Statistical and behavioural tests of the GNSS emulator on analytic trajectories. Tolerances are
// stated in standard errors derived from the (effective) sample size; calibration tests also
// print what they measured ("[measured] ...").
#include "sim/gnss/gnss_emulator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include "core/stats.h"
#include "test/sim/gnss/gnss_test_util.h"

namespace adt::gnss {
namespace {

using testing::AutoCorrStdErrorAr1;
using testing::AutoCorrelation;
using testing::Correlation;
using testing::SigmaStdErrorAr1;
using testing::StdDev;
using testing::StraightTruth;

// Runs `duration_sec` at `rate_hz` and collects one scalar per epoch.
std::vector<double> Series(const GnssOptions& options, std::uint64_t seed, double rate_hz, double duration_sec,
                           const std::function<double(const GnssEpoch&, const GnssErrorTruth&)>& pick,
                           double speed_mps = 0.0) {
  GnssEmulator emulator(options, seed);
  std::vector<double> out;
  GnssEpoch epoch;
  GnssErrorTruth errors;
  const long n = std::lround(duration_sec * rate_hz);
  for (long k = 0; k < n; ++k) {
    emulator.Measure(StraightTruth(k / rate_hz, speed_mps), &epoch, &errors);
    out.push_back(pick(epoch, errors));
  }
  return out;
}

struct ProcessCase {
  const char* name;
  double sigma;
  double tau_sec;
  std::function<double(const GnssEpoch&, const GnssErrorTruth&)> pick;
};

// Every error process through the emulator: sigma and autocorrelation at lag tau at 5 and 20 Hz.
TEST(GnssEmulatorTest, EachErrorProcessHasItsSigmaAndTauAt5And20Hz) {
  GnssOptions o;
  o.clas.common_tau_h_sec = 8.0;
  o.clas.common_tau_v_sec = 12.0;
  o.clas.independent_tau_sec = 4.0;
  o.rtk.common_tau_sec = 6.0;
  o.rtk.base_position_W_m = {-20000.0, 0.0, 0.0};  // 20 km: ppm part 2 cm H
  const double f = o.clas.shared_fraction;
  const double w_mb = o.moving_base.white_variance_fraction;
  const double w_rtk = o.rtk.white_variance_fraction;
  // Moving base: the antenna part is the per-axis total without the per-pair white term.
  const double r_ne = o.moving_base.fixed_north_east_ratio;
  const double mb_e = o.moving_base.fixed_sigma_h_m * std::sqrt(2.0 / (1.0 + r_ne * r_ne));
  const double pair = o.moving_base.pair_sigma_m;
  const double mb_ant_e = std::sqrt(mb_e * mb_e - pair * pair);
  const double mb_ant_u = std::sqrt(o.moving_base.fixed_sigma_v_m * o.moving_base.fixed_sigma_v_m - pair * pair);
  const std::vector<ProcessCase> cases = {
      {"clas common E", std::sqrt(f) * o.clas.correlated_sigma_h_m, 8.0,
       [](const GnssEpoch&, const GnssErrorTruth& e) { return e.clas[0].common.x(); }},
      {"clas common U", std::sqrt(f) * o.clas.correlated_sigma_v_m, 12.0,
       [](const GnssEpoch&, const GnssErrorTruth& e) { return e.clas[2].common.z(); }},
      {"clas independent N", std::sqrt(1 - f) * o.clas.correlated_sigma_h_m, 4.0,
       [](const GnssEpoch&, const GnssErrorTruth& e) { return e.clas[1].independent.y(); }},
      {"clas white U", o.clas.white_sigma_v_m, 0.0,
       [](const GnssEpoch&, const GnssErrorTruth& e) { return e.clas[3].white.z(); }},
      {"mb 1-2 correlated E", mb_ant_e * std::sqrt(1 - w_mb), o.moving_base.fixed_tau_sec,
       [](const GnssEpoch&, const GnssErrorTruth& e) { return e.moving_base[0].independent.x(); }},
      {"mb 3-4 correlated U", mb_ant_u * std::sqrt(1 - w_mb), o.moving_base.fixed_tau_sec,
       [](const GnssEpoch&, const GnssErrorTruth& e) { return e.moving_base[5].independent.z(); }},
      {"rtk antenna E", o.rtk.sigma_h_m * std::sqrt((1 - o.rtk.shared_fraction) * (1 - w_rtk)), o.rtk.tau_sec,
       [](const GnssEpoch&, const GnssErrorTruth& e) { return e.rtk[0].independent.x(); }},
      {"rtk common N", std::hypot(std::sqrt(o.rtk.shared_fraction) * o.rtk.sigma_h_m, 1e-6 * 20000.6 * o.rtk.ppm_h), 6.0,
       [](const GnssEpoch&, const GnssErrorTruth& e) { return e.rtk[0].common.y(); }},
  };
  const double duration_sec = 6000.0;
  for (const ProcessCase& c : cases) {
    for (double rate : {5.0, 20.0}) {
      const std::vector<double> x = Series(o, 5, rate, duration_sec, c.pick);
      const double dt = 1.0 / rate;
      const double phi = c.tau_sec > 0 ? std::exp(-dt / c.tau_sec) : 0.0;
      EXPECT_NEAR(StdDev(x), c.sigma, 4.0 * SigmaStdErrorAr1(c.sigma, phi, x.size()) + 1e-4 * c.sigma)
          << c.name << " at " << rate << " Hz";
      if (c.tau_sec > 0) {
        const std::size_t lag = std::lround(c.tau_sec * rate);
        EXPECT_NEAR(AutoCorrelation(x, lag), std::exp(-1.0), 4.0 * AutoCorrStdErrorAr1(phi, lag, x.size()))
            << c.name << " at " << rate << " Hz";
      } else {
        EXPECT_NEAR(AutoCorrelation(x, 1), 0.0, 4.0 / std::sqrt(static_cast<double>(x.size()))) << c.name;
      }
    }
  }
}

TEST(GnssEmulatorTest, SharedFractionIsTheInterAntennaCorrelation) {
  for (double f : {0.5, 0.9}) {
    GnssOptions o;
    o.clas.shared_fraction = f;
    o.clas.common_tau_h_sec = 2.0;
    o.clas.independent_tau_sec = 2.0;
    const auto a1 = Series(o, 9, 1.0, 40000.0, [](const GnssEpoch&, const GnssErrorTruth& e) {
      return e.clas[0].common.x() + e.clas[0].independent.x();
    });
    const auto a4 = Series(o, 9, 1.0, 40000.0, [](const GnssEpoch&, const GnssErrorTruth& e) {
      return e.clas[3].common.x() + e.clas[3].independent.x();
    });
    // Standard error of a correlation estimate between two AR(1) series (both phi):
    // (1 - rho^2) * sqrt((1 + phi^2) / ((1 - phi^2) n)).
    const double phi = std::exp(-0.5);
    const double se = (1 - f * f) * std::sqrt((1 + phi * phi) / ((1 - phi * phi) * a1.size()));
    const double r = Correlation(a1, a4);
    std::printf("[measured] shared_fraction %.2f: correlation antenna 1 vs 4 (E, correlated part) %.4f (se %.4f)\n", f,
                r, se);
    EXPECT_NEAR(r, f, 4.0 * se);
  }
}

// Epochs where every pair is fixed: without the per-pair noise term the four triangles close to
// rounding unless a pair is wrong.
TEST(GnssEmulatorTest, SixBaselinesCloseTrianglesExceptThroughAWrongPair) {
  GnssOptions o;
  o.moving_base.pair_sigma_m = 0.0;
  ScheduledFault fault;
  fault.kind = adt::FaultKind::kPairWrongFix;
  fault.target = "2-3";
  fault.start_sec = 100.0;
  fault.duration_sec = 30.0;
  fault.wavelength_m = 0.2442;
  fault.cycles = -2;
  o.faults.scheduled.push_back(fault);
  GnssEmulator emulator(o, 3);
  const std::array<std::array<int, 3>, 4> triangles = {{{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}}};
  const int wrong_pair = PairIndex(1, 2);
  int checked_clean = 0, checked_wrong = 0;
  GnssEpoch epoch;
  GnssErrorTruth errors;
  for (int k = 0; k < 20 * 200; ++k) {
    const double t = k * 0.05;
    emulator.Measure(StraightTruth(t, 5.0), &epoch, &errors);
    bool all_fixed = true;
    for (const auto& b : epoch.moving_base) all_fixed = all_fixed && b.status == FixStatus::kFix;
    if (!all_fixed) continue;
    const bool in_fault = t >= 100.0 && t < 130.0;
    for (const auto& tri : triangles) {
      const int i = tri[0], j = tri[1], l = tri[2];
      const Eigen::Vector3d closure = epoch.moving_base[PairIndex(i, j)].b_W +
                                      epoch.moving_base[PairIndex(j, l)].b_W - epoch.moving_base[PairIndex(i, l)].b_W;
      const bool through_wrong = PairIndex(i, j) == wrong_pair || PairIndex(j, l) == wrong_pair;
      if (in_fault && through_wrong) {
        EXPECT_NEAR(closure.norm(), 2 * 0.2442, 1e-9) << "t " << t;
      } else {
        EXPECT_LT(closure.norm(), 1e-9) << "t " << t;
      }
    }
    if (in_fault) {
      const InjectedError& e = errors.moving_base[wrong_pair];
      EXPECT_TRUE(e.is_wrong_fix);
      EXPECT_NEAR(e.fault.norm() / 0.2442, 2.0, 1e-12);
      EXPECT_EQ(epoch.moving_base[wrong_pair].status, FixStatus::kFix);
      EXPECT_LT(epoch.moving_base[wrong_pair].cov_W(0, 0), 1e-4);  // small, as reported for a fix
      ++checked_wrong;
    } else {
      for (const auto& e : errors.moving_base) EXPECT_FALSE(e.is_wrong_fix);
      ++checked_clean;
    }
  }
  EXPECT_GT(checked_wrong, 20 * 20);
  EXPECT_GT(checked_clean, 20 * 100);
}

TEST(GnssEmulatorTest, FixedBaselineStatisticsAndReportedCovariance) {
  GnssOptions o;
  o.moving_base.status.float_episode_rate_per_hour = 0.0;
  GnssEmulator emulator(o, 11);
  std::vector<double> e12, n12, u12, e34;
  GnssEpoch epoch;
  GnssErrorTruth errors;
  for (int k = 0; k < 40000; ++k) {
    emulator.Measure(StraightTruth(k * 1.0, 0.0), &epoch, &errors);
    if (epoch.moving_base[0].status != FixStatus::kFix || epoch.moving_base[5].status != FixStatus::kFix) continue;
    e12.push_back(errors.moving_base[0].total.x());
    n12.push_back(errors.moving_base[0].total.y());
    u12.push_back(errors.moving_base[0].total.z());
    e34.push_back(errors.moving_base[5].total.x());
  }
  // Per axis after RTKLIB open sky: 1.9 / 3.0 / 6.9 mm E/N/U, the per-pair term included.
  const double r_ne = o.moving_base.fixed_north_east_ratio;
  const double se = o.moving_base.fixed_sigma_h_m * std::sqrt(2.0 / (1.0 + r_ne * r_ne));
  const double sn = r_ne * se, sv = o.moving_base.fixed_sigma_v_m;
  EXPECT_NEAR(se, 0.0019, 0.00005);
  EXPECT_NEAR(sn, 0.0030, 0.00005);
  EXPECT_NEAR(sv, 0.0069, 1e-12);
  // Conservative: the AR(1) standard error of the correlated part at 1 Hz, tau 5 s.
  const double phi = std::exp(-1.0 / o.moving_base.fixed_tau_sec);
  std::printf("[measured] fixed baseline 1-2 sigma E %.5f N %.5f U %.5f m; 3-4 E %.5f m (n=%zu)\n", StdDev(e12),
              StdDev(n12), StdDev(u12), StdDev(e34), e12.size());
  EXPECT_NEAR(StdDev(e12), se, 4.0 * SigmaStdErrorAr1(se, phi, e12.size()));
  EXPECT_NEAR(StdDev(n12), sn, 4.0 * SigmaStdErrorAr1(sn, phi, n12.size()));
  EXPECT_NEAR(StdDev(u12), sv, 4.0 * SigmaStdErrorAr1(sv, phi, u12.size()));
  EXPECT_NEAR(StdDev(e34), se, 4.0 * SigmaStdErrorAr1(se, phi, e34.size()));
  // Pairs 1-2 and 3-4 share no antenna: uncorrelated.
  EXPECT_NEAR(Correlation(e12, e34), 0.0, 4.0 * std::sqrt((1 + phi * phi) / ((1 - phi * phi) * e12.size())));
  EXPECT_NEAR(epoch.moving_base[0].cov_W(0, 0), se * se, 1e-15);
  EXPECT_NEAR(epoch.moving_base[0].cov_W(1, 1), sn * sn, 1e-15);
  EXPECT_NEAR(epoch.moving_base[0].cov_W(2, 2), sv * sv, 1e-15);
  EXPECT_GE(epoch.moving_base[0].ratio, o.moving_base.ratio_threshold);
}

TEST(GnssEmulatorTest, RandomWrongFixesAreWholeWavelengthsReportedAsFix) {
  GnssOptions o;
  o.clas.environment = Environment::kCustom;
  o.clas.status.float_episode_rate_per_hour = 120.0;
  o.clas.status.float_episode_mean_sec = 5.0;
  o.faults.clas_wrong_fix_probability = 0.5;
  o.faults.mb_wrong_fix_probability = 0.5;
  o.faults.wrong_fix_mean_duration_sec = 20.0;
  o.moving_base.status.float_episode_rate_per_hour = 120.0;
  GnssEmulator emulator(o, 41);
  int wrong_clas = 0, wrong_mb = 0, right_fix = 0;
  GnssEpoch epoch;
  GnssErrorTruth errors;
  auto whole = [&](const Eigen::Vector3d& offset) {
    for (double lambda : o.faults.wrong_fix_wavelengths_m) {
      const double cycles = offset.norm() / lambda;
      if (std::abs(cycles - std::round(cycles)) < 1e-12 && std::round(cycles) >= 1) return true;
    }
    return false;
  };
  for (int k = 0; k < 5 * 4000; ++k) {
    emulator.Measure(StraightTruth(k * 0.2, 3.0), &epoch, &errors);
    for (int i = 0; i < kNumAntennas; ++i) {
      const InjectedError& e = errors.clas[i];
      if (e.is_wrong_fix) {
        ++wrong_clas;
        EXPECT_EQ(epoch.clas[i].status, FixStatus::kFix);
        EXPECT_TRUE(whole(e.fault));
        // The measurement carries the offset on top of the noise.
        EXPECT_NEAR((e.total - e.common - e.independent - e.white - e.fault).norm(), 0.0, 1e-9);  // rounding at 10 km
      } else if (epoch.clas[i].status == FixStatus::kFix) {
        ++right_fix;
        EXPECT_EQ(e.fault.norm(), 0.0);
      }
    }
    for (int m = 0; m < kNumPairs; ++m) {
      if (!errors.moving_base[m].is_wrong_fix) continue;
      ++wrong_mb;
      EXPECT_EQ(epoch.moving_base[m].status, FixStatus::kFix);
      EXPECT_TRUE(whole(errors.moving_base[m].fault));
    }
  }
  EXPECT_GT(wrong_clas, 1000);
  EXPECT_GT(wrong_mb, 1000);
  EXPECT_GT(right_fix, 1000);
}

TEST(GnssEmulatorTest, BurstWrongFixesOnlyRightAfterReinitialisation) {
  GnssOptions o;
  o.moving_base.status.float_episode_rate_per_hour = 60.0;  // later fix events, outside the window
  o.faults.burst_wrong_fix_probability = 1.0;
  o.faults.burst_window_sec = 10.0;  // MB first fix at 3 + Exp(2) s: mostly inside
  // A detected wrong fix resets the receiver, which is a re-initialisation with its own burst;
  // keep the start the only re-initialisation here.
  o.faults.wrong_fix_mean_duration_sec = 1e9;
  GnssEmulator emulator(o, 43);
  GnssEpoch epoch;
  GnssErrorTruth errors;
  std::array<bool, kNumPairs> was_fix{};
  int events_in = 0, wrong_in = 0, events_out = 0, wrong_out = 0;
  for (int k = 0; k < 10 * 3000; ++k) {
    const double t = k * 0.1;
    emulator.Measure(StraightTruth(t, 0.0), &epoch, &errors);
    for (int m = 0; m < kNumPairs; ++m) {
      const bool fix = epoch.moving_base[m].status == FixStatus::kFix;
      if (fix && !was_fix[m]) {
        const bool wrong = errors.moving_base[m].is_wrong_fix;
        if (t <= 10.0) {
          ++events_in;
          wrong_in += wrong;
        } else {
          ++events_out;
          wrong_out += wrong;
        }
      }
      was_fix[m] = fix;
    }
  }
  EXPECT_GT(events_in, 0);
  EXPECT_EQ(wrong_in, events_in);
  EXPECT_GT(events_out, 50);
  EXPECT_EQ(wrong_out, 0);
}

TEST(GnssEmulatorTest, NoiseScaleZeroGivesExactTruthAndAlwaysFix) {
  GnssOptions o;
  o.noise_scale = 0.0;
  o.clas.environment = Environment::kMountain;
  GnssEmulator emulator(o, 5);
  GnssEpoch epoch;
  GnssErrorTruth errors;
  for (int k = 0; k < 20 * 300; ++k) {
    const TruthSample truth = StraightTruth(k * 0.05, 8.0);
    emulator.Measure(truth, &epoch, &errors);
    for (int i = 0; i < kNumAntennas; ++i) {
      ASSERT_EQ(epoch.clas[i].status, FixStatus::kFix);
      ASSERT_EQ(epoch.rtk[i].status, FixStatus::kFix);
      ASSERT_EQ(epoch.clas[i].p_W, truth.p_WA_W[i]);
      ASSERT_EQ(epoch.rtk[i].p_W, truth.p_WA_W[i]);
      ASSERT_EQ(errors.clas[i].total, Eigen::Vector3d::Zero());
    }
    for (int m = 0; m < kNumPairs; ++m) {
      ASSERT_EQ(epoch.moving_base[m].status, FixStatus::kFix);
      ASSERT_EQ(epoch.moving_base[m].b_W, truth.p_WA_W[kPairs[m].rover] - truth.p_WA_W[kPairs[m].base]);
    }
  }
}

bool SameSolution(const PositionSolution& a, const PositionSolution& b) {
  auto same = [](double x, double y) { return (std::isnan(x) && std::isnan(y)) || x == y; };
  for (int r = 0; r < 3; ++r) {
    if (!same(a.p_W[r], b.p_W[r])) return false;
    for (int c = 0; c < 3; ++c) {
      if (!same(a.cov_W(r, c), b.cov_W(r, c))) return false;
    }
  }
  return a.status == b.status && a.age_sec == b.age_sec;
}

TEST(GnssEmulatorTest, DeterministicAndStreamsIndependent) {
  GnssOptions base;
  base.clas.environment = Environment::kSuburban;
  GnssOptions changed = base;
  changed.clas.multipath_scale[2] = 3.0;  // antenna 3 only
  ScheduledFault fault;
  fault.kind = adt::FaultKind::kDropout;
  fault.target = "3";
  fault.start_sec = 50.0;
  fault.duration_sec = 20.0;
  changed.faults.scheduled.push_back(fault);
  fault.kind = adt::FaultKind::kClasWrongFix;
  fault.start_sec = 100.0;
  changed.faults.scheduled.push_back(fault);

  GnssEmulator a(base, 77), b(base, 77), c(changed, 77), d(base, 78);
  int differs_3 = 0, differs_seed = 0;
  for (int k = 0; k < 20 * 200; ++k) {
    const TruthSample truth = StraightTruth(k * 0.05, 4.0);
    GnssEpoch ea, eb, ec, ed;
    GnssErrorTruth ra, rb, rc, rd;
    a.Measure(truth, &ea, &ra);
    b.Measure(truth, &eb, &rb);
    c.Measure(truth, &ec, &rc);
    d.Measure(truth, &ed, &rd);
    for (int i = 0; i < kNumAntennas; ++i) {
      ASSERT_TRUE(SameSolution(ea.clas[i], eb.clas[i]));
      ASSERT_TRUE(SameSolution(ea.rtk[i], eb.rtk[i]));
      if (i != 2) {
        ASSERT_TRUE(SameSolution(ea.clas[i], ec.clas[i])) << "antenna " << i + 1 << " t " << truth.t_sec;
        ASSERT_TRUE(SameSolution(ea.rtk[i], ec.rtk[i]));
        ASSERT_EQ(ra.clas[i].independent, rc.clas[i].independent);
      }
      ASSERT_EQ(ra.clas[i].common, rc.clas[i].common);
    }
    for (int m = 0; m < kNumPairs; ++m) {
      ASSERT_EQ(ea.moving_base[m].b_W == eb.moving_base[m].b_W || ea.moving_base[m].status == FixStatus::kNone, true);
      if (kPairs[m].base != 2 && kPairs[m].rover != 2 && ea.moving_base[m].status != FixStatus::kNone) {
        ASSERT_EQ(ea.moving_base[m].b_W, ec.moving_base[m].b_W);
      }
    }
    differs_3 += !SameSolution(ea.clas[2], ec.clas[2]);
    differs_seed += !SameSolution(ea.clas[0], ed.clas[0]);
  }
  EXPECT_GT(differs_3, 1000);
  EXPECT_GT(differs_seed, 1000);
}

TEST(GnssEmulatorTest, OutputFaultsDropoutStuckLatency) {
  GnssOptions base;
  GnssOptions faulty = base;
  auto add = [&](FaultKind kind, const char* target, double start, double duration) {
    ScheduledFault f;
    f.kind = kind;
    f.target = target;
    f.start_sec = start;
    f.duration_sec = duration;
    f.latency_sec = 0.5;
    faulty.faults.scheduled.push_back(f);
  };
  add(adt::FaultKind::kDropout, "2", 80.0, 5.0);
  add(adt::FaultKind::kStuck, "3", 90.0, 5.0);
  add(adt::FaultKind::kLatency, "4", 100.0, 5.0);
  add(adt::FaultKind::kDropout, "1-3", 110.0, 5.0);
  add(adt::FaultKind::kDropout, "all", 120.0, 2.0);
  GnssEmulator clean(base, 13), emulator(faulty, 13);
  std::vector<GnssEpoch> history;
  for (int k = 0; k < 20 * 130; ++k) {
    const double t = k * 0.05;
    const TruthSample truth = StraightTruth(t, 2.0);
    GnssEpoch ec, ef;
    clean.Measure(truth, &ec, nullptr);
    emulator.Measure(truth, &ef, nullptr);
    history.push_back(ec);
    if (t >= 80.0 && t < 85.0) {
      EXPECT_EQ(ef.clas[1].status, FixStatus::kNone);
      EXPECT_EQ(ef.rtk[1].status, FixStatus::kNone);
      for (int m = 0; m < kNumPairs; ++m) {
        const bool uses_2 = kPairs[m].base == 1 || kPairs[m].rover == 1;
        EXPECT_EQ(ef.moving_base[m].status == FixStatus::kNone, uses_2) << m;
      }
    } else if (t >= 90.0 && t < 95.0) {
      const GnssEpoch& before = history[static_cast<std::size_t>(std::lround(90.0 * 20)) - 1];
      EXPECT_EQ(ef.clas[2].p_W, before.clas[2].p_W);
      EXPECT_NEAR(ef.clas[2].age_sec, t - (90.0 - 0.05), 1e-9);
    } else if (t >= 100.0 && t < 105.0) {
      const GnssEpoch& delayed = history[static_cast<std::size_t>(k - 10)];
      EXPECT_TRUE(SameSolution(ef.clas[3], PositionSolution{delayed.clas[3].p_W, delayed.clas[3].cov_W,
                                                          delayed.clas[3].status, 0.5}) ||
                  std::abs(ef.clas[3].age_sec - 0.5) < 1e-9);
      EXPECT_EQ(ef.clas[3].p_W, delayed.clas[3].p_W);
    } else if (t >= 110.0 && t < 115.0) {
      EXPECT_EQ(ef.moving_base[1].status, FixStatus::kNone);
      EXPECT_TRUE(std::isnan(ef.moving_base[1].b_W.x()));
    } else if (t >= 120.0 && t < 122.0) {
      for (const auto& s : ef.clas) EXPECT_EQ(s.status, FixStatus::kNone);
      for (const auto& s : ef.moving_base) EXPECT_EQ(s.status, FixStatus::kNone);
    } else {
      // Output faults never disturb the internal processes: identical outside the windows.
      for (int i = 0; i < kNumAntennas; ++i) EXPECT_TRUE(SameSolution(ef.clas[i], ec.clas[i])) << t;
    }
  }
}

TEST(GnssEmulatorTest, BridgeZoneBlocksEachAntennaWhileInside) {
  GnssOptions o;
  o.faults.outages.push_back({0.0, 0.0, 200.0, 0.0, 10.0});  // 20 m wide bridge at E = 200 m
  GnssEmulator emulator(o, 17);
  GnssEpoch epoch;
  int blocked_front_only = 0;
  for (int k = 0; k < 20 * 60; ++k) {
    const TruthSample truth = StraightTruth(k * 0.05, 5.0);
    emulator.Measure(truth, &epoch, nullptr);
    for (int i = 0; i < kNumAntennas; ++i) {
      const bool inside = std::abs(truth.p_WA_W[i].x() - 200.0) <= 10.0;
      if (inside) {
        EXPECT_EQ(epoch.clas[i].status, FixStatus::kNone);
      }
      if (!inside && k > 20 * 5) {
        EXPECT_NE(epoch.clas[i].status, FixStatus::kNone);
      }
    }
    blocked_front_only += epoch.clas[1].status == FixStatus::kNone && epoch.clas[2].status != FixStatus::kNone;
  }
  EXPECT_GT(blocked_front_only, 10);  // the front antenna enters first
}

TEST(GnssOptionsTest, IsValidNamesTheBadKey) {
  GnssOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  ScheduledFault f;
  f.kind = adt::FaultKind::kPairWrongFix;
  f.target = "2";
  o.faults.scheduled.push_back(f);
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("gnss.faults.scheduled[0].target"), std::string::npos) << why;
  o.faults.scheduled[0].target = "4-2";
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.faults.scheduled[0].cycles = 0;
  EXPECT_FALSE(o.IsValid(&why));
  o.faults.scheduled[0].cycles = 1;
  o.faults.scheduled[0].duration_sec = -1.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("gnss.faults.scheduled[0].duration_sec: must be > 0"), std::string::npos) << why;
  o.faults.scheduled.clear();
  o.clas.status.refix_spread_fraction = 1.5;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("gnss.clas.status.refix_spread_fraction"), std::string::npos) << why;
  o.clas.status.refix_spread_fraction = 0.5;
  o.moving_base.fixed_sigma_h_m = std::nan("");
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("gnss.moving_base.fixed_sigma_h_m"), std::string::npos) << why;
  EXPECT_EQ(ParsePairTarget("3-4"), 5);
  EXPECT_EQ(ParseAntennaTarget("5"), -1);
  Environment env;
  EXPECT_TRUE(EnumFromString("suburban", &env));
  EXPECT_EQ(env, Environment::kSuburban);
  EXPECT_EQ(EnumToString(adt::FaultKind::kDropout), "dropout");
}


// ---- Moving growth, white noise, multipath scale, north/east split --------------------------
// The scaling laws of the CLAS model, each on its own side-stream part. Correlation times are
// set to ~0 so that the 20000 epochs are independent draws: the sample sigma of one axis then
// has a relative standard error of 1 / sqrt(2 n) = 0.5 %, and every tolerance below (3 %) is
// six of them.
namespace growth {

constexpr int kEpochs = 20000;
constexpr double kTolerance = 0.03;

GnssOptions WhiteOptions() {
  GnssOptions o;
  o.rate_hz = 1.0;
  o.clas.common_tau_h_sec = o.clas.common_tau_v_sec = 1e-3;
  o.clas.independent_tau_sec = 1e-3;
  o.clas.moving_common_factor_h = 1.3;
  o.clas.moving_common_factor_v = 0.7;
  o.clas.moving_independent_factor_h = 5.0;
  o.clas.moving_independent_factor_v = 2.0;
  o.clas.multipath_scale = {1.0, 1.0, 2.5, 1.0};
  o.clas.north_east_ratio = 1.6;
  o.clas.environment = Environment::kCustom;
  o.clas.status.float_episode_rate_per_hour = 0.0;
  o.rtk.north_east_ratio = 2.2;
  return o;
}

// Per-axis sample sigma of one part of antenna i's CLAS error (or RTK's), fixed epochs only.
Eigen::Vector3d PartSigma(const GnssOptions& o, double speed_mps, int antenna,
                          Eigen::Vector3d InjectedError::*part, bool rtk = false) {
  GnssEmulator emulator(o, 91);
  std::array<std::vector<double>, 3> axis;
  GnssEpoch epoch;
  GnssErrorTruth errors;
  for (int k = 0; k < kEpochs + 100; ++k) {
    emulator.Measure(StraightTruth(k * 1.0, speed_mps), &epoch, &errors);
    if (k < 100) continue;
    const InjectedError& e = rtk ? errors.rtk[antenna] : errors.clas[antenna];
    for (int a = 0; a < 3; ++a) axis[a].push_back((e.*part)[a]);
  }
  return {StdDev(axis[0]), StdDev(axis[1]), StdDev(axis[2])};
}

void ExpectRatio(double measured, double expected, const char* what) {
  std::printf("[measured] %s: %.4f (expected %.4f)\n", what, measured, expected);
  EXPECT_NEAR(measured / expected, 1.0, kTolerance) << what;
}

TEST(GnssEmulatorGrowthTest, CommonPartGrowsByItsHorizontalAndVerticalFactors) {
  const GnssOptions o = WhiteOptions();
  const Eigen::Vector3d s0 = PartSigma(o, 0.0, 0, &InjectedError::common);
  const Eigen::Vector3d s1 = PartSigma(o, 3.0, 0, &InjectedError::common);
  ExpectRatio(s1.x() / s0.x(), 1.3, "common E growth");
  ExpectRatio(s1.y() / s0.y(), 1.3, "common N growth");
  ExpectRatio(s1.z() / s0.z(), 0.7, "common U growth");
  // Half speed of moving_speed_mps = 1: halfway, k = 1 + (K - 1) / 2.
  const Eigen::Vector3d sh = PartSigma(o, 0.5, 0, &InjectedError::common);
  ExpectRatio(sh.z() / s0.z(), 0.85, "common U growth at half the moving speed");
}

TEST(GnssEmulatorGrowthTest, IndependentPartGrowsAndWhiteNoiseDoesNot) {
  const GnssOptions o = WhiteOptions();
  const Eigen::Vector3d i0 = PartSigma(o, 0.0, 0, &InjectedError::independent);
  const Eigen::Vector3d i1 = PartSigma(o, 3.0, 0, &InjectedError::independent);
  ExpectRatio(i1.x() / i0.x(), 5.0, "independent E growth");
  ExpectRatio(i1.z() / i0.z(), 2.0, "independent U growth");
  const Eigen::Vector3d w0 = PartSigma(o, 0.0, 0, &InjectedError::white);
  const Eigen::Vector3d w1 = PartSigma(o, 3.0, 0, &InjectedError::white);
  ExpectRatio(w1.x() / w0.x(), 1.0, "white E when moving / static");
  ExpectRatio(w1.z() / w0.z(), 1.0, "white U when moving / static");
  // Absolute: the white sigma is the configured one (E share of the RMS-of-E-and-N value).
  const double e_share = std::sqrt(2.0 / (1.0 + 1.6 * 1.6));
  ExpectRatio(w0.x(), o.clas.white_sigma_h_m * e_share, "white E sigma");
  ExpectRatio(w0.z(), o.clas.white_sigma_v_m, "white U sigma");
}

TEST(GnssEmulatorGrowthTest, MultipathScaleIsStaticSiteMultipathAndGrowthIsCommonToAll) {
  const GnssOptions o = WhiteOptions();
  const Eigen::Vector3d a1_static = PartSigma(o, 0.0, 0, &InjectedError::independent);
  const Eigen::Vector3d a3_static = PartSigma(o, 0.0, 2, &InjectedError::independent);
  ExpectRatio(a3_static.x() / a1_static.x(), 2.5, "antenna 3 / antenna 1 static");
  // Moving: variance sigma^2 (s^2 + k^2 - 1) -> antenna 3 / antenna 1 = sqrt(6.25 + 24) / 5.
  const Eigen::Vector3d a1_moving = PartSigma(o, 3.0, 0, &InjectedError::independent);
  const Eigen::Vector3d a3_moving = PartSigma(o, 3.0, 2, &InjectedError::independent);
  ExpectRatio(a3_moving.x() / a1_moving.x(), std::sqrt(6.25 + 24.0) / 5.0, "antenna 3 / antenna 1 moving, E");
  ExpectRatio(a3_moving.z() / a1_moving.z(), std::sqrt(6.25 + 3.0) / 2.0, "antenna 3 / antenna 1 moving, U");
  // Absolute static sigma of antenna 1: sqrt(1 - f) sigma_corr, E share.
  const double e_share = std::sqrt(2.0 / (1.0 + 1.6 * 1.6));
  ExpectRatio(a1_static.x(), std::sqrt(1.0 - o.clas.shared_fraction) * o.clas.correlated_sigma_h_m * e_share,
              "antenna 1 independent E sigma");
}

TEST(GnssEmulatorGrowthTest, NorthEastRatioSplitsTheHorizontalSigma) {
  const GnssOptions o = WhiteOptions();
  const Eigen::Vector3d c = PartSigma(o, 0.0, 0, &InjectedError::common);
  ExpectRatio(c.y() / c.x(), 1.6, "CLAS common N / E");
  // The RMS of E and N stays the configured horizontal sigma.
  ExpectRatio(std::sqrt(0.5 * (c.x() * c.x() + c.y() * c.y())),
              std::sqrt(o.clas.shared_fraction) * o.clas.correlated_sigma_h_m, "CLAS common RMS of E and N");
  GnssOptions r = o;
  r.rtk.tau_sec = r.rtk.common_tau_sec = 1e-3;
  const Eigen::Vector3d rtk = PartSigma(r, 0.0, 0, &InjectedError::independent, true);
  ExpectRatio(rtk.y() / rtk.x(), 2.2, "RTK independent N / E");
}

}  // namespace growth

}  // namespace
}  // namespace adt::gnss
