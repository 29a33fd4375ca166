// The fault models through the emulator: each kind's effect against its closed form, the fault
// ids and kinds stamped in the side stream against the scheduled windows, and the output-side
// timing faults at latencies the old history could not serve.
#include "sim/gnss/fault_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "sim/gnss/gnss_emulator.h"
#include "sim/gnss/wrong_fix_geometry.h"
#include "test/sim/gnss/gnss_test_util.h"

namespace adt::gnss {
namespace {

using testing::StraightTruth;

ScheduledFault Fault(FaultKind kind, const char* target, double start_sec, double duration_sec) {
  ScheduledFault f;
  f.kind = kind;
  f.target = target;
  f.start_sec = start_sec;
  f.duration_sec = duration_sec;
  return f;
}

// A quiet receiver set: no TTFF, no random episodes, always fixed, exact up to the faults.
GnssOptions Exact() {
  GnssOptions o;
  o.noise_scale = 0.0;
  return o;
}

const std::array<std::array<int, 3>, 4> kTriangles = {{{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}}};

Eigen::Vector3d Closure(const GnssEpoch& e, const std::array<int, 3>& tri) {
  const int i = tri[0], j = tri[1], l = tri[2];
  return e.moving_base[PairIndex(i, j)].b_W + e.moving_base[PairIndex(j, l)].b_W - e.moving_base[PairIndex(i, l)].b_W;
}

TEST(FaultModelTest, AntennaWrongFixMovesAllThreeBaselinesAlikeAndTrianglesStillClose) {
  GnssOptions o;  // full noise, but no per-pair term: closure is exact except for rounding
  o.moving_base.pair_sigma_m = 0.0;
  ScheduledFault f = Fault(FaultKind::kAntennaWrongFix, "2", 100.0, 30.0);
  f.offset_W_m = {0.03, -0.12, 0.15};
  o.faults.scheduled.push_back(f);
  GnssEmulator clean(GnssOptions{o.rate_hz, o.noise_scale, o.reported_sigma_floor_m, o.reported_sd_decimals, o.sky,
                                 o.clas, o.moving_base, o.rtk, FaultOptions{}},
                     5);
  GnssEmulator faulty(o, 5);
  const Eigen::Vector3d d(0.03, -0.12, 0.15);
  int checked = 0;
  for (int k = 0; k < 20 * 140; ++k) {
    const TruthSample truth = StraightTruth(k * 0.05, 3.0);
    GnssEpoch ec, ef;
    GnssErrorTruth errc, errf;
    clean.Measure(truth, &ec, &errc);
    faulty.Measure(truth, &ef, &errf);
    const bool active = truth.t_sec >= 100.0 && truth.t_sec < 130.0;
    bool all_fixed = true;
    for (const auto& b : ef.moving_base) all_fixed = all_fixed && b.status == FixStatus::kFix;
    for (int m = 0; m < kNumPairs; ++m) {
      const double sign = kPairs[m].rover == 1 ? 1.0 : (kPairs[m].base == 1 ? -1.0 : 0.0);
      if (!active || sign == 0.0 || ef.moving_base[m].status == FixStatus::kNone) {
        EXPECT_EQ(errf.moving_base[m].fault_id, 0u);
        continue;
      }
      EXPECT_EQ(errf.moving_base[m].fault_id, 1u);
      EXPECT_EQ(errf.moving_base[m].fault_kind, FaultKind::kAntennaWrongFix);
      EXPECT_EQ(ef.moving_base[m].status, FixStatus::kFix);
      EXPECT_LT((errf.moving_base[m].fault - sign * d).norm(), 1e-12);
      if (ec.moving_base[m].status == FixStatus::kFix) {
        // The same vector on each of the three baselines, + as rover, - as base.
        EXPECT_LT((ef.moving_base[m].b_W - ec.moving_base[m].b_W - sign * d).norm(), 1e-9);
      }
    }
    if (!all_fixed) continue;
    for (const auto& tri : kTriangles) EXPECT_LT(Closure(ef, tri).norm(), 1e-9) << truth.t_sec;
    checked += active;
  }
  EXPECT_GT(checked, 20 * 20);
}

TEST(FaultModelTest, PerPairNoiseBreaksExactClosureOfCorrectBaselines) {
  GnssOptions o;
  o.moving_base.status.float_episode_rate_per_hour = 0.0;
  GnssEmulator emulator(o, 8);
  std::vector<double> closure_e;
  for (int k = 0; k < 20000; ++k) {
    GnssEpoch e;
    emulator.Measure(StraightTruth(k * 0.5, 0.0), &e, nullptr);
    bool all_fixed = true;
    for (const auto& b : e.moving_base) all_fixed = all_fixed && b.status == FixStatus::kFix;
    if (all_fixed) closure_e.push_back(Closure(e, kTriangles[0]).x());
  }
  // Three independent white pair terms per triangle: sigma sqrt(3) * pair_sigma_m.
  const double expected = std::sqrt(3.0) * o.moving_base.pair_sigma_m;
  ASSERT_GT(closure_e.size(), 10000u);
  EXPECT_NEAR(testing::StdDev(closure_e), expected, 4.0 * expected / std::sqrt(2.0 * closure_e.size()));
}

TEST(FaultModelTest, AntennaSlipMovesOnlyFixedBaselinesOfThatAntenna) {
  GnssOptions o = Exact();
  ScheduledFault f = Fault(FaultKind::kAntennaSlip, "3", 10.0, 5.0);
  f.geometry = true;
  f.cycles = 1;
  o.faults.scheduled.push_back(f);
  GnssEmulator emulator(o, 2);
  for (int k = 0; k < 20 * 20; ++k) {
    const TruthSample truth = StraightTruth(k * 0.05, 2.0);
    GnssEpoch e;
    GnssErrorTruth err;
    emulator.Measure(truth, &e, &err);
    const bool active = truth.t_sec >= 10.0 && truth.t_sec < 15.0;
    for (int m = 0; m < kNumPairs; ++m) {
      const bool uses_3 = kPairs[m].base == 2 || kPairs[m].rover == 2;
      EXPECT_EQ(err.moving_base[m].fault_id != 0, active && uses_3);
      if (active && uses_3) {
        EXPECT_GT(err.moving_base[m].fault.norm(), 0.0);
        EXPECT_EQ(err.moving_base[m].fault_kind, FaultKind::kAntennaSlip);
      }
    }
    for (const auto& tri : kTriangles) EXPECT_LT(Closure(e, tri).norm(), 1e-9);
  }
}

TEST(FaultModelTest, StaleBaseOffsetIsBaseVelocityTimesAgeOnEveryPairWithThatBase) {
  for (bool reported : {true, false}) {
    GnssOptions o = Exact();
    o.faults.mb_reports_age = reported;
    ScheduledFault f = Fault(FaultKind::kStaleBase, "1", 20.0, 10.0);
    f.age_sec = 0.35;
    o.faults.scheduled.push_back(f);
    GnssEmulator emulator(o, 4);
    const double v = 7.5;  // m/s east
    int checked = 0;
    for (int k = 0; k < 20 * 40; ++k) {
      const TruthSample truth = StraightTruth(k * 0.05, v);
      GnssEpoch e;
      GnssErrorTruth err;
      emulator.Measure(truth, &e, &err);
      const bool active = truth.t_sec >= 20.0 && truth.t_sec < 30.0;
      for (int m = 0; m < kNumPairs; ++m) {
        const bool with_base_1 = kPairs[m].base == 0;
        const BaselineSolution& b = e.moving_base[m];
        if (active && with_base_1) {
          EXPECT_LT((err.moving_base[m].total - Eigen::Vector3d(v * 0.35, 0.0, 0.0)).norm(), 1e-6) << m;
          EXPECT_EQ(b.status, FixStatus::kFix);
          EXPECT_EQ(err.moving_base[m].fault_kind, FaultKind::kStaleBase);
          EXPECT_EQ(err.moving_base[m].fault_id, 1u);
          if (reported) {
            EXPECT_DOUBLE_EQ(b.age_sec, 0.35);
          } else {
            EXPECT_TRUE(std::isnan(b.age_sec));
          }
          ++checked;
        } else {
          EXPECT_LT(err.moving_base[m].total.norm(), 1e-9);
          EXPECT_EQ(err.moving_base[m].fault_id, 0u);
          if (reported) {
            EXPECT_EQ(b.age_sec, 0.0);
          }
        }
      }
    }
    EXPECT_EQ(checked, 3 * 20 * 10);
  }
}

TEST(FaultModelTest, StaleBaseDrawsItsAgeInTheConfiguredRange) {
  GnssOptions o = Exact();
  o.faults.scheduled.push_back(Fault(FaultKind::kStaleBase, "3", 5.0, 2.0));
  GnssEmulator emulator(o, 6);
  double age = -1.0;
  for (int k = 0; k < 20 * 10; ++k) {
    GnssEpoch e;
    emulator.Measure(StraightTruth(k * 0.05, 4.0), &e, nullptr);
    if (k * 0.05 >= 5.0 && k * 0.05 < 7.0) {
      if (age < 0.0) age = e.moving_base[5].age_sec;
      EXPECT_EQ(e.moving_base[5].age_sec, age);  // one age per occurrence
    }
  }
  EXPECT_GE(age, o.faults.stale_base_age_min_sec);
  EXPECT_LE(age, o.faults.stale_base_age_max_sec);
}

TEST(FaultModelTest, GeometryWrongFixEqualsTheWlsFormulaForTheSky) {
  GnssOptions o = Exact();
  ScheduledFault f = Fault(FaultKind::kPairWrongFix, "1-3", 50.0, 10.0);
  f.geometry = true;
  f.wavelength_m = 0.2442;
  o.faults.scheduled.push_back(f);
  GnssEmulator emulator(o, 12);
  // The same sky, built independently: G and W at the fault start, the first ranked candidate.
  SimpleSkyModel sky(o.sky, 12);
  std::vector<SatelliteLook> looks;
  sky.Visible(50.0, &looks);
  const DdGeometry g = BuildDdGeometry(looks);
  ASSERT_TRUE(g.valid);
  const auto ranked = RankWrongFixCandidates(g, 0.2442);
  Eigen::VectorXd y = 0.2442 * ranked.front().dn.cast<double>();
  const Eigen::MatrixXd W = g.w.asDiagonal();
  const Eigen::Vector3d formula =
      (g.G.transpose() * W * g.G).inverse() * g.G.transpose() * W * y;  // (G'WG)^-1 G'W lambda dn
  ASSERT_GE(formula.norm(), o.faults.geometry_offset_min_m);
  for (int k = 0; k < 20 * 55; ++k) {
    const TruthSample truth = StraightTruth(k * 0.05, 1.0);
    GnssEpoch e;
    GnssErrorTruth err;
    emulator.Measure(truth, &e, &err);
    if (truth.t_sec >= 50.0) {
      EXPECT_LT((err.moving_base[1].fault - formula).norm(), 1e-9);
      EXPECT_GE(e.moving_base[1].ratio, o.moving_base.ratio_threshold);
    }
  }
}

// Every scheduled kind in one run: the stamped spans equal the scheduled windows epoch for epoch.
TEST(FaultModelTest, StampedSpansEqualTheScheduledWindowsExactly) {
  GnssOptions o = Exact();
  o.faults.scheduled = {Fault(FaultKind::kClasWrongFix, "1", 10.0, 2.0),  Fault(FaultKind::kPairWrongFix, "1-2", 13.0, 1.5),
                        Fault(FaultKind::kAntennaWrongFix, "4", 15.0, 3.0), Fault(FaultKind::kAntennaSlip, "2", 19.0, 1.0),
                        Fault(FaultKind::kStaleBase, "2", 21.0, 2.0),      Fault(FaultKind::kClasJumpCommon, "", 24.0, 1.0),
                        Fault(FaultKind::kDropout, "3", 26.0, 1.0),        Fault(FaultKind::kStuck, "4", 28.0, 1.0),
                        Fault(FaultKind::kLatency, "2", 30.0, 1.0)};
  o.faults.scheduled[5].offset_W_m = {0.3, 0.0, 0.0};
  GnssEmulator emulator(o, 1);
  std::map<std::uint32_t, std::pair<double, double>> seen;  // id -> first, last epoch time
  std::map<std::uint32_t, FaultKind> kinds;
  const double dt = 0.05;
  for (int k = 0; k < 20 * 35; ++k) {
    const TruthSample truth = StraightTruth(k * dt, 2.0);
    GnssEpoch e;
    GnssErrorTruth err;
    emulator.Measure(truth, &e, &err);
    auto note = [&](const InjectedError& x) {
      if (x.fault_id == 0) return;
      auto it = seen.find(x.fault_id);
      if (it == seen.end()) {
        seen[x.fault_id] = {truth.t_sec, truth.t_sec};
      } else {
        it->second.second = truth.t_sec;
      }
      kinds[x.fault_id] = x.fault_kind;
    };
    for (const auto& x : err.clas) note(x);
    for (const auto& x : err.moving_base) note(x);
    for (const auto& x : err.rtk) note(x);
  }
  ASSERT_EQ(seen.size(), o.faults.scheduled.size());
  for (std::size_t k = 0; k < o.faults.scheduled.size(); ++k) {
    const ScheduledFault& f = o.faults.scheduled[k];
    const auto id = static_cast<std::uint32_t>(k + 1);
    ASSERT_TRUE(seen.count(id)) << k;
    EXPECT_EQ(kinds[id], f.kind) << k;
    // First epoch at or after start, last epoch before start + duration.
    EXPECT_NEAR(seen[id].first, std::ceil(f.start_sec / dt - 1e-9) * dt, 1e-9) << k;
    EXPECT_NEAR(seen[id].second, (std::ceil((f.start_sec + f.duration_sec) / dt - 1e-9) - 1) * dt, 1e-9) << k;
  }
}

TEST(FaultModelTest, LatencyOfFifteenSecondsAgesEveryEpoch) {
  GnssOptions o = Exact();
  ScheduledFault f = Fault(FaultKind::kLatency, "1", 20.0, 40.0);
  f.latency_sec = 15.0;
  o.faults.scheduled.push_back(f);
  GnssEmulator emulator(o, 3);
  int aged = 0, in_window = 0;
  for (int k = 0; k < 20 * 70; ++k) {
    const TruthSample truth = StraightTruth(k * 0.05, 2.0);
    GnssEpoch e;
    GnssErrorTruth err;
    emulator.Measure(truth, &e, &err);
    if (truth.t_sec < 20.0 || truth.t_sec >= 60.0) continue;
    ++in_window;
    aged += std::abs(e.clas[0].age_sec - 15.0) < 1e-9 &&
            std::abs(e.clas[0].p_W.x() - (truth.p_WA_W[0].x() - 2.0 * 15.0)) < 1e-9;
    EXPECT_EQ(err.clas[0].fault_kind, FaultKind::kLatency);
  }
  EXPECT_EQ(in_window, 20 * 40);
  EXPECT_EQ(aged, in_window);  // 100 %
}

// t - latency in floating point falls just below an earlier epoch time on many epochs (10 Hz,
// 0.3 s: 866 of 4000); the delayed output must still be exactly latency_sec old.
TEST(FaultModelTest, LatencyIsExactDespiteFloatRoundingOfEpochTimes) {
  GnssOptions o = Exact();
  o.rate_hz = 10.0;
  ScheduledFault f = Fault(FaultKind::kLatency, "3", 1.0, 399.0);
  f.latency_sec = 0.3;
  o.faults.scheduled.push_back(f);
  GnssEmulator emulator(o, 3);
  int wrong = 0, checked = 0;
  for (int k = 0; k < 4000; ++k) {
    const TruthSample truth = StraightTruth(k * 0.1, 2.0);
    GnssEpoch e;
    emulator.Measure(truth, &e, nullptr);
    if (truth.t_sec < 1.0) continue;
    ++checked;
    wrong += std::abs(e.clas[2].age_sec - 0.3) > 1e-9;
  }
  EXPECT_GT(checked, 3900);
  EXPECT_EQ(wrong, 0);
}

TEST(FaultModelTest, RandomFaultsGetFreshIdsAndTheirKind) {
  GnssOptions o;
  o.faults.antenna_wrong_fix_rate_per_hour = 60.0;
  o.faults.antenna_fault_mean_duration_sec = 5.0;
  o.faults.stale_base_rate_per_hour = 60.0;
  o.faults.geometry_offsets = true;
  o.faults.mb_wrong_fix_probability = 0.3;
  o.faults.scheduled.push_back(Fault(FaultKind::kPairWrongFix, "3-4", 100.0, 5.0));
  GnssEmulator emulator(o, 21);
  std::map<std::uint32_t, FaultKind> kinds;
  for (int k = 0; k < 10 * 1800; ++k) {
    GnssEpoch e;
    GnssErrorTruth err;
    emulator.Measure(StraightTruth(k * 0.1, 3.0), &e, &err);
    for (const auto& x : err.moving_base) {
      if (x.fault_id == 0) {
        EXPECT_EQ(x.fault_kind, FaultKind::kNone);
        continue;
      }
      auto [it, inserted] = kinds.emplace(x.fault_id, x.fault_kind);
      EXPECT_EQ(it->second, x.fault_kind) << "one id, one kind";
    }
  }
  std::set<FaultKind> distinct;
  for (const auto& [id, kind] : kinds) {
    distinct.insert(kind);
    if (kind == FaultKind::kPairWrongFix && id == 1u) continue;  // the scheduled one
    EXPECT_GE(id, 2u);
  }
  EXPECT_TRUE(distinct.count(FaultKind::kAntennaWrongFix));
  EXPECT_TRUE(distinct.count(FaultKind::kStaleBase));
  EXPECT_TRUE(distinct.count(FaultKind::kPairWrongFix));
  EXPECT_GT(kinds.size(), 20u);
}

TEST(FaultModelTest, ReportedSdQuantisedToFourDecimals) {
  GnssOptions o;
  o.reported_sd_decimals = 4;
  GnssEmulator emulator(o, 2);
  int zero = 0;
  for (int k = 0; k < 200; ++k) {
    GnssEpoch e;
    emulator.Measure(StraightTruth(k * 0.05, 0.0), &e, nullptr);
    for (const auto& b : e.moving_base) {
      if (b.status == FixStatus::kNone) continue;
      for (int a = 0; a < 3; ++a) {
        const double sd = std::sqrt(b.cov_W(a, a));
        EXPECT_NEAR(sd * 1e4, std::round(sd * 1e4), 1e-6);
        zero += sd == 0.0;
      }
    }
  }
  (void)zero;
}

// One definition of the fault kinds: the scheduled kind is core's FaultKind, with core's names
// and the older scheduled-fault names as aliases; targets are checked per kind.
TEST(FaultModelTest, ScheduledKindsAreCoreKindsWithTheirTargetsChecked) {
  FaultKind kind = FaultKind::kNone;
  EXPECT_TRUE(EnumFromString("stale_base", &kind));
  EXPECT_EQ(kind, FaultKind::kStaleBase);
  EXPECT_TRUE(EnumFromString("wrong_fix_baseline", &kind));
  EXPECT_EQ(kind, FaultKind::kPairWrongFix);
  EXPECT_TRUE(EnumFromString("dropout_antenna", &kind));
  EXPECT_EQ(kind, FaultKind::kDropout);
  EXPECT_FALSE(EnumFromString("dropout_all", &kind));  // "all" is a target now, not a kind
  EXPECT_EQ(EnumToString(FaultKind::kPairWrongFix), ToString(FaultKind::kPairWrongFix));
  std::string why;
  GnssOptions o;
  o.faults.scheduled = {Fault(FaultKind::kStaleBase, "4", 1.0, 1.0)};
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("gnss.faults.scheduled[0].target"), std::string::npos) << why;
  o.faults.scheduled = {Fault(FaultKind::kClasRefixBias, "1", 1.0, 1.0)};
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("cannot be scheduled"), std::string::npos) << why;
  o.faults.scheduled = {Fault(FaultKind::kDropout, "all", 1.0, 1.0), Fault(FaultKind::kDropout, "2-4", 1.0, 1.0),
                        Fault(FaultKind::kAntennaSlip, "4", 1.0, 1.0)};
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.moving_base.pair_sigma_m = 0.01;  // larger than the 1.9 mm east total it is part of
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("gnss.moving_base.pair_sigma_m"), std::string::npos) << why;
}

// Every re-fix after a loss of sky brings a new bias (new id); the first fix has none.
TEST(FaultModelTest, ClasRefixBiasIsFreshAfterEveryRefixAndAbsentBeforeIt) {
  GnssOptions o;
  o.clas.refix_bias_sigma_h_m = 0.05;
  o.clas.refix_bias_sigma_v_m = 0.10;
  for (double start : {100.0, 200.0, 300.0}) o.faults.outages.push_back({start, 3.0, 0, 0, 0});
  GnssEmulator emulator(o, 31);
  std::map<std::uint32_t, Eigen::Vector3d> bias_of_id;
  double first_stamp_sec = -1.0;
  for (int k = 0; k < 10 * 400; ++k) {
    const double t = k * 0.1;
    GnssEpoch e;
    GnssErrorTruth err;
    emulator.Measure(StraightTruth(t, 0.0), &e, &err);
    const InjectedError& c = err.clas[2];
    if (c.fault_id == 0) continue;
    EXPECT_EQ(c.fault_kind, FaultKind::kClasRefixBias);
    EXPECT_EQ(e.clas[2].status, FixStatus::kFix);
    if (first_stamp_sec < 0) first_stamp_sec = t;
    auto [it, inserted] = bias_of_id.emplace(c.fault_id, c.fault);
    EXPECT_LT((it->second - c.fault).norm(), 1e-12) << "held while fixed";
  }
  EXPECT_GT(first_stamp_sec, 100.0);  // nothing before the first re-fix
  ASSERT_GE(bias_of_id.size(), 3u);
  std::set<double> distinct;
  for (const auto& [id, b] : bias_of_id) distinct.insert(b.x());
  EXPECT_EQ(distinct.size(), bias_of_id.size());
}

}  // namespace
}  // namespace adt::gnss
