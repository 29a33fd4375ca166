// The fault-hypothesis search (fault_search.h, method proposed_robust) on synthetic epochs whose
// errors have the structure of real ones (CLAS mostly common, baselines made of per-antenna
// carrier errors), with faults planted in each hypothesis class: the search must exclude exactly
// the planted measurements and keep the correct ones. Noise is drawn, so every test fixes its
// seed and states its bound.
#include "estimator/fault_search.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "core/angles.h"
#include "core/rng.h"
#include "estimator/epoch_estimator.h"
#include "estimator/synthetic_epoch.h"

namespace adt::est {
namespace {

constexpr double kSharedFraction = 0.9;

EstimatorOptions ModelOptions() {
  EstimatorOptions options;  // the synthetic model, stated
  options.clas_shared_fraction = options.clas_shared_fraction_moving = kSharedFraction;
  options.moving_base_antenna_fraction = 1.0;
  return options;
}

SyntheticNoise ModelNoise() {
  SyntheticNoise noise;
  noise.clas_common_fraction = kSharedFraction;
  noise.mb_per_antenna = true;
  return noise;
}

// Antenna a moved by v in every baseline through it (a slip at a, or a stale base): the rover
// side gains v, the base side loses it, so every loop still closes. Returns the pairs touched.
std::vector<int> MoveAntennaInBaselines(GnssEpoch* e, int a, const Eigen::Vector3d& v) {
  std::vector<int> pairs;
  for (int m = 0; m < kNumPairs; ++m) {
    if (kPairs[m].rover == a) e->moving_base[m].b_W += v;
    if (kPairs[m].base == a) e->moving_base[m].b_W -= v;
    if (kPairs[m].rover == a || kPairs[m].base == a) pairs.push_back(m);
  }
  return pairs;
}

struct Planted {
  std::vector<int> pairs;  // baselines that are wrong
  std::vector<int> clas;   // CLAS antennas that are wrong
};

// Excluded factors of an estimate, as the planted sets would list them.
Planted Excluded(const StateEstimate& e) {
  Planted p;
  for (int m = 0; m < kNumPairs; ++m) {
    if (e.moving_base_verdict[m] == FactorVerdict::kRejected) p.pairs.push_back(m);
  }
  for (int i = 0; i < kNumAntennas; ++i) {
    if (e.clas_verdict[i] == FactorVerdict::kRejected) p.clas.push_back(i);
  }
  return p;
}

std::string Describe(const Planted& p) {
  std::string s = "pairs {";
  for (int m : p.pairs) s += std::string(PairLabel(m)) + " ";
  s += "} clas {";
  for (int i : p.clas) s += std::to_string(i + 1) + " ";
  return s + "}";
}

Eigen::Vector3d RandomOffset(RandomStream* rng, double min_m, double max_m) {
  Eigen::Vector3d d(rng->Normal(), rng->Normal(), rng->Normal());
  return rng->Uniform(min_m, max_m) * d.normalized();
}

// Plants `make` on `n` random epochs; returns how many epochs excluded exactly `expected`
// (which may depend on the epoch), checking that the angles stay close to the truth.
template <class Make>
int CountExact(int n, const std::string& stream, Make make, int* heading_bad = nullptr) {
  const AntennaLayout layout;
  EpochEstimator est(ProposedRobustMethod(), ModelOptions(), layout);
  RandomStream rng(41, stream);
  int exact = 0;
  for (int k = 0; k < n; ++k) {
    const SyntheticPose pose = RandomPose(&rng);
    GnssEpoch epoch = MakeSyntheticEpoch(layout, pose, ModelNoise(), &rng);
    epoch.t_sec = 10.0 * k;
    const Planted expected = make(&epoch, &rng);
    const StateEstimate e = est.Solve(epoch);
    const Planted got = Excluded(e);
    const bool same = got.pairs == expected.pairs && got.clas == expected.clas;
    exact += same;
    if (!same) std::printf("%s epoch %d: planted %s, excluded %s\n", stream.c_str(), k, Describe(expected).c_str(), Describe(got).c_str());
    EXPECT_TRUE(e.heading_valid && e.articulation_valid) << stream;
    if (heading_bad != nullptr && std::abs(RadToDeg(WrapToPi(e.heading_rad - pose.heading_front_rad))) > 1.0) ++*heading_bad;
  }
  return exact;
}

TEST(FaultSearchTest, OneWrongPairIsExcludedAlone) {
  for (int m = 0; m < kNumPairs; ++m) {
    int bad_heading = 0;
    const int exact = CountExact(50, "fs/pair" + std::to_string(m), [m](GnssEpoch* e, RandomStream* rng) {
      e->moving_base[m].b_W += RandomOffset(rng, 0.2, 2.0);
      return Planted{{m}, {}};
    }, &bad_heading);
    EXPECT_GE(exact, 49) << PairLabel(m);
    EXPECT_EQ(bad_heading, 0) << PairLabel(m);
  }
}

TEST(FaultSearchTest, OneAntennasBaselinesAreExcludedTogether) {
  // A slip at antenna a moves it in all three of its baselines: every loop still closes.
  for (int a = 0; a < kNumAntennas; ++a) {
    const int exact = CountExact(50, "fs/antenna" + std::to_string(a), [a](GnssEpoch* e, RandomStream* rng) {
      Planted p;
      p.pairs = MoveAntennaInBaselines(e, a, RandomOffset(rng, 0.2, 1.0));
      return p;
    });
    EXPECT_GE(exact, 48) << "antenna " << a + 1;
  }
}

// A wrong CLAS i against its three consistent baselines looks like a slip of antenna i except
// along the rigid pair, where the exact length prior decides: the planted offsets have at least
// 10 cm along it (the data demand dropping the CLAS). Across the pair the search keeps the CLAS
// by design (CorrectClasBesideWrongBaselinesIsKept).
TEST(FaultSearchTest, OneWrongClasIsExcludedAndTheBaselinesKept) {
  const AntennaLayout layout;
  for (int i = 0; i < kNumAntennas; ++i) {
    int bad_heading = 0;
    const int exact = CountExact(50, "fs/clas" + std::to_string(i), [&](GnssEpoch* e, RandomStream* rng) {
      const int partner = i ^ 1;  // 1-2, 3-4
      const Eigen::Vector3d u = (e->clas[partner].p_W - e->clas[i].p_W).normalized();
      Eigen::Vector3d v;
      do {
        v = RandomOffset(rng, 0.3, 3.0);
      } while (std::abs(v.dot(u)) < 0.1);
      e->clas[i].p_W += v;
      return Planted{{}, {i}};
    }, &bad_heading);
    EXPECT_GE(exact, 49) << "CLAS " << i + 1;
    EXPECT_LE(bad_heading, 50 - exact) << "only a misidentified epoch may lose the heading";
  }
}

// A stale base: the two pairs with antenna 1 as base and an old base epoch (age reported) are
// shifted by the same vector, so the triangle 1-3-4 through them closes; the correct 1-2 stays.
TEST(FaultSearchTest, StaleBaseOnTwoPairsWhoseTriangleClosesIsFound) {
  const int p13 = PairIndex(0, 2), p14 = PairIndex(0, 3);
  int bad_heading = 0;
  const int exact = CountExact(100, "fs/stale", [&](GnssEpoch* e, RandomStream* rng) {
    const Eigen::Vector3d v = RandomOffset(rng, 0.3, 2.8);
    for (auto& b : e->moving_base) b.age_sec = 0.0;
    for (int m : {p13, p14}) {
      e->moving_base[m].b_W -= v;  // the base's old position: b = p_rover - p_base(old)
      e->moving_base[m].age_sec = 0.5;
    }
    return Planted{{p13, p14}, {}};
  }, &bad_heading);
  EXPECT_GE(exact, 98);
  EXPECT_EQ(bad_heading, 0);
}

TEST(FaultSearchTest, AWrongPairAndAWrongClasTogetherAreBothExcluded) {
  const int exact = CountExact(50, "fs/two_events", [](GnssEpoch* e, RandomStream* rng) {
    e->moving_base[PairIndex(1, 2)].b_W += RandomOffset(rng, 0.3, 2.0);
    e->clas[3].p_W += RandomOffset(rng, 0.5, 3.0);
    return Planted{{PairIndex(1, 2)}, {3}};
  });
  EXPECT_GE(exact, 48);
}

// Correct CLAS beside wrong baselines: a slip at antenna 1 moves all three of its baselines by
// an offset across the rigid pair 1-2 (the length prior cannot see it), so CLAS 1 is the one
// factor that disagrees with them. The chi-square gate dropped that correct CLAS (largest
// residual); the search drops the baselines and keeps every CLAS.
TEST(FaultSearchTest, CorrectClasBesideWrongBaselinesIsKept) {
  const AntennaLayout layout;
  MethodOptions gate = ProposedMethod();
  gate.name = "gate";
  gate.chi2_gate = true;
  gate.gate_max_rejections = 1;
  EpochEstimator old_gate(gate, ModelOptions(), layout);
  EpochEstimator search(ProposedRobustMethod(), ModelOptions(), layout);
  RandomStream rng(43, "fs/clas_beside");
  int gate_dropped_clas = 0, search_dropped_clas = 0, search_found = 0;
  const int n = 200;
  for (int k = 0; k < n; ++k) {
    const SyntheticPose pose = RandomPose(&rng);
    GnssEpoch epoch = MakeSyntheticEpoch(layout, pose, ModelNoise(), &rng);
    epoch.t_sec = 10.0 * k;
    const auto p = SyntheticAntennaPositions(layout, pose);
    const Eigen::Vector3d along = (p[1] - p[0]).normalized();
    const Eigen::Vector3d across = along.cross(Eigen::Vector3d::UnitZ()).normalized();
    const Eigen::Vector3d v = rng.Uniform(0.1, 0.5) * (rng.Uniform() < 0.5 ? -1.0 : 1.0) * across;
    for (int m : {PairIndex(0, 1), PairIndex(0, 2), PairIndex(0, 3)}) epoch.moving_base[m].b_W -= v;  // antenna 1 is base
    const StateEstimate g = old_gate.Solve(epoch);
    const StateEstimate s = search.Solve(epoch);
    bool g_clas = false, s_clas = false;
    for (int i = 0; i < kNumAntennas; ++i) {
      g_clas |= g.clas_verdict[i] == FactorVerdict::kRejected;
      s_clas |= s.clas_verdict[i] == FactorVerdict::kRejected;
    }
    gate_dropped_clas += g_clas;
    search_dropped_clas += s_clas;
    search_found += Excluded(s).pairs == std::vector<int>{PairIndex(0, 1), PairIndex(0, 2), PairIndex(0, 3)};
  }
  std::printf("gate dropped a correct CLAS on %d of %d epochs, the search on %d; search excluded 1-2, 1-3, 1-4 on %d\n",
              gate_dropped_clas, n, search_dropped_clas, search_found);
  EXPECT_GT(gate_dropped_clas, n / 2) << "the case this test guards against no longer occurs with the gate";
  EXPECT_EQ(search_dropped_clas, 0);
  EXPECT_GE(search_found, n - 2);
}

// Pairs 1-2, 2-3 and 1-4 fixed, CLAS float (20 cm): no loop covers a wrong 1-4, and the float
// CLAS barely sees a metre. The joint does: antenna 4 moved off its section's place moves the
// joint the rear pair puts. With use_hinge the search must exclude exactly 1-4 on >= 45 of 50
// epochs and keep the articulation within 3 deg on >= 48; without it (the 3-4 length prior finds
// most of them) antenna 4 is left to its float CLAS and the articulation errs beyond 3 deg on at
// least 10 (measured: 41 excluded, 24 beyond 3 deg; with the hinge 50 and 0).
TEST(FaultSearchTest, WrongPairNoLoopCoversIsFoundThroughTheHinge) {
  const AntennaLayout layout;
  auto run = [&](bool hinge) {
    MethodOptions method = ProposedRobustMethod();
    method.use_hinge = hinge;
    EpochEstimator est(method, ModelOptions(), layout);
    RandomStream rng(45, "fs/hinge");
    SyntheticNoise noise = ModelNoise();
    noise.clas_common_fraction = 0.0;  // float: the per-antenna error swamps the common part
    noise.clas_status = FixStatus::kFloat;
    noise.clas_sigma_h_m = 0.2;
    noise.clas_sigma_v_m = 0.4;
    int exact = 0, articulation_bad = 0;
    for (int k = 0; k < 50; ++k) {
      const SyntheticPose pose = RandomPose(&rng);
      GnssEpoch epoch = MakeSyntheticEpoch(layout, pose, noise, &rng);
      epoch.t_sec = 10.0 * k;
      for (int m : {1, 4, 5}) epoch.moving_base[m].status = FixStatus::kNone;  // 1-3, 2-4, 3-4
      epoch.moving_base[2].b_W += RandomOffset(&rng, 0.5, 1.5);                 // 1-4 wrong
      const StateEstimate e = est.Solve(epoch);
      const Planted got = Excluded(e);
      exact += got.pairs == std::vector<int>{2} && got.clas.empty();
      articulation_bad += !(std::abs(RadToDeg(WrapToPi(e.articulation_rad - pose.articulation_rad))) < 3.0);
    }
    std::printf("use_hinge %d: 1-4 excluded alone on %d of 50, articulation beyond 3 deg on %d\n", hinge, exact,
                articulation_bad);
    return std::make_pair(exact, articulation_bad);
  };
  const auto with = run(true), without = run(false);
  EXPECT_GE(with.first, 45);
  EXPECT_LE(with.second, 2);
  EXPECT_GE(without.second, 10);
}

// The joint only beside a baseline inside a section: with 1-4 alone it stays out (one wrong
// cross fix nothing refutes would otherwise turn both sections), with 1-2 beside it, it is used;
// the same for the paper's factors (no search) and for the search.
TEST(FaultSearchTest, HingeIsUsedOnlyBesideABaselineInsideASection) {
  const AntennaLayout layout;
  for (bool search : {false, true}) {
    MethodOptions method = search ? ProposedRobustMethod() : ProposedMethod();
    method.use_hinge = true;
    EpochEstimator est(method, ModelOptions(), layout);
    RandomStream rng(46, "fs/hinge_rule");
    for (int k = 0; k < 10; ++k) {
      GnssEpoch epoch = MakeSyntheticEpoch(layout, RandomPose(&rng), ModelNoise(), &rng);
      epoch.t_sec = 10.0 * k;
      for (int m : {0, 1, 3, 4, 5}) epoch.moving_base[m].status = FixStatus::kNone;  // 1-4 alone
      EXPECT_EQ(est.Solve(epoch).hinge_verdict, FactorVerdict::kAbsent) << search;
      epoch.moving_base[0].status = FixStatus::kFix;  // and 1-2
      epoch.t_sec += 1.0;
      EXPECT_EQ(est.Solve(epoch).hinge_verdict, FactorVerdict::kUsed) << search;
    }
  }
}

TEST(FaultSearchTest, CleanEpochsExcludeAtMostOnePerMille) {
  // 2000 epochs x 10 factors. The chosen set is tested at 1e-4 per epoch: ~0.2 epochs expected
  // to trigger the search; the limit of 0.1 % of the factors is 20.
  const AntennaLayout layout;
  EpochEstimator est(ProposedRobustMethod(), ModelOptions(), layout);
  RandomStream rng(44, "fs/clean");
  int rejected = 0, degraded = 0;
  for (int k = 0; k < 2000; ++k) {
    GnssEpoch epoch = MakeSyntheticEpoch(layout, RandomPose(&rng), ModelNoise(), &rng);
    epoch.t_sec = 10.0 * k;
    const StateEstimate e = est.Solve(epoch);
    for (FactorVerdict v : e.clas_verdict) rejected += v == FactorVerdict::kRejected;
    for (FactorVerdict v : e.moving_base_verdict) rejected += v == FactorVerdict::kRejected;
    degraded += e.degraded;
  }
  EXPECT_LE(rejected, 20);
  EXPECT_EQ(degraded, 0);
}

// Every baseline wrong in its own way: nothing consistent, so the CLAS-only answer (with the
// exact length priors), flagged degraded, valid wherever clas_only is.
// With the hinge (proposed_robust's default) the fallback is the same answer as without it: the
// joint is left out with the baselines (scored with every hypothesis, kept only beside a baseline).
TEST(FaultSearchTest, NothingConsistentFallsBackToClasAndFlagsDegraded) {
  const AntennaLayout layout;
  MethodOptions no_hinge_method = ProposedRobustMethod();
  no_hinge_method.use_hinge = false;
  EpochEstimator est(no_hinge_method, ModelOptions(), layout);
  MethodOptions hinge_method = ProposedRobustMethod();
  hinge_method.use_hinge = true;
  EpochEstimator hinge(hinge_method, ModelOptions(), layout);
  EpochEstimator clas_only(ClasOnlyMethod(), ModelOptions(), layout);
  RandomStream rng(45, "fs/fallback");
  for (int k = 0; k < 20; ++k) {
    GnssEpoch epoch = MakeSyntheticEpoch(layout, RandomPose(&rng), ModelNoise(), &rng);
    epoch.t_sec = 10.0 * k;
    for (auto& b : epoch.moving_base) b.b_W += RandomOffset(&rng, 0.5, 3.0);
    const StateEstimate e = est.Solve(epoch);
    const StateEstimate c = clas_only.Solve(epoch);
    const StateEstimate h = hinge.Solve(epoch);
    EXPECT_TRUE(h.degraded);
    EXPECT_EQ(h.hinge_verdict, FactorVerdict::kAbsent);  // left out with the baselines, not a fault
    EXPECT_LT(std::abs(WrapToPi(h.heading_rad - e.heading_rad)), 1e-9);
    EXPECT_LT(std::abs(WrapToPi(h.articulation_rad - e.articulation_rad)), 1e-9);
    EXPECT_TRUE(e.degraded);
    EXPECT_EQ(e.heading_valid, c.heading_valid);
    EXPECT_EQ(e.articulation_valid, c.articulation_valid);
    for (int m = 0; m < kNumPairs; ++m) {
      EXPECT_EQ(e.moving_base_verdict[m], FactorVerdict::kRejected);
      EXPECT_EQ(e.moving_base_reason[m], FactorReason::kHypothesis);
    }
    EXPECT_LT(std::abs(WrapToPi(e.heading_rad - c.heading_rad)), DegToRad(3.0));
  }
}

// A sequence at 10 Hz: the truck drives east at 2.78 m/s while the articulation swings slowly.
SyntheticPose DrivingPose(int k) {
  const double t = 0.1 * k;
  SyntheticPose pose;
  pose.p_WJ_W = Eigen::Vector3d(2.78 * t, 0.0, 0.0);
  pose.heading_front_rad = DegToRad(10.0);
  pose.articulation_rad = DegToRad(15.0) * std::sin(0.2 * t);
  return pose;
}

struct SequenceResult {
  int clas_excluded = 0;       // fault epochs with the wrong CLAS excluded and its baselines kept
  double worst_articulation_deg = 0.0;  // over the fault epochs
};

// 30 clean epochs, then `fault_epochs` with CLAS 3 one L1 wavelength off, horizontally across
// the rigid pair 3-4: one epoch cannot tell that from three wrong baselines of antenna 3.
SequenceResult WrongClasAcrossThePair(const MethodOptions& method, int fault_epochs) {
  const AntennaLayout layout;
  EpochEstimator est(method, ModelOptions(), layout);
  RandomStream rng(43, "fs/sequence");
  SequenceResult r;
  for (int k = 0; k < 30 + fault_epochs; ++k) {
    const SyntheticPose pose = DrivingPose(k);
    GnssEpoch epoch = MakeSyntheticEpoch(layout, pose, ModelNoise(), &rng);
    epoch.t_sec = 0.1 * k;
    const bool fault = k >= 30;
    if (fault) {
      const Eigen::Vector3d along = epoch.clas[3].p_W - epoch.clas[2].p_W;
      epoch.clas[2].p_W += 0.1903 * Eigen::Vector3d::UnitZ().cross(along).normalized();
    }
    const StateEstimate e = est.Solve(epoch);
    if (!fault) continue;
    bool baselines_kept = true;
    for (int m = 0; m < kNumPairs; ++m) baselines_kept = baselines_kept && e.moving_base_verdict[m] != FactorVerdict::kRejected;
    r.clas_excluded += e.clas_verdict[2] == FactorVerdict::kRejected && baselines_kept;
    EXPECT_TRUE(e.articulation_valid);
    r.worst_articulation_deg =
        std::max(r.worst_articulation_deg, std::abs(RadToDeg(WrapToPi(e.articulation_rad - pose.articulation_rad))));
  }
  return r;
}

// With or without the hinge: the joint tells the two explanations apart on some epochs (the
// wrong CLAS moves antenna 3 off the joint, three wrong baselines move it along), not on all.
TEST(FaultSearchTest, TemporalMemoryDropsAWrongClasAcrossTheRigidPairNotItsBaselines) {
  for (const bool hinge : {false, true}) {
    SCOPED_TRACE(hinge ? "with the hinge" : "without the hinge");
    MethodOptions method = ProposedRobustMethod();
    method.use_hinge = hinge;
    const SequenceResult with = WrongClasAcrossThePair(method, 100);
    MethodOptions single = method;
    single.search_temporal = false;
    single.search_hold = false;
    const SequenceResult without = WrongClasAcrossThePair(single, 100);
    std::printf("wrong CLAS 3 across the pair, hinge %s: CLAS excluded on %d / 100 epochs, worst articulation "
                "%.3f deg (without memory %d / 100, %.3f deg)\n",
                hinge ? "on" : "off", with.clas_excluded, with.worst_articulation_deg, without.clas_excluded,
                without.worst_articulation_deg);
    EXPECT_EQ(with.clas_excluded, 100);
    EXPECT_LT(with.worst_articulation_deg, 0.5);
    // The single-epoch search cannot always tell: it drops the baselines on some epochs (the case
    // the memory is for), and the angle is then degrees off.
    EXPECT_LT(without.clas_excluded, hinge ? 90 : 50);
    EXPECT_GT(without.worst_articulation_deg, 2.0);
  }
}

// Antenna 2's three baselines 19 cm off for 50 epochs; its CLAS turns float in the middle (20 cm
// sigma: that epoch alone could not refute the baselines). The held fault keeps them excluded
// (reason temporal) while they keep that offset, and gives them back to the search as soon as
// they are correct again.
TEST(FaultSearchTest, HeldFaultStaysExcludedWhileItsOffsetHoldsAndIsReleasedAfter) {
  const AntennaLayout layout;
  const MethodOptions method = ProposedRobustMethod();
  EpochEstimator est(method, ModelOptions(), layout);
  RandomStream rng(44, "fs/held");
  const Eigen::Vector3d v(0.0, 0.1903, 0.06);
  int wrong_kept = 0, held = 0, released_at = -1;
  for (int k = 0; k < 110; ++k) {
    const SyntheticPose pose = DrivingPose(k);
    GnssEpoch epoch = MakeSyntheticEpoch(layout, pose, ModelNoise(), &rng);
    epoch.t_sec = 0.1 * k;
    const bool fault = k >= 30 && k < 80;
    if (fault) MoveAntennaInBaselines(&epoch, 1, v);
    if (k >= 50 && k < 60) {
      epoch.clas[1].status = FixStatus::kFloat;
      epoch.clas[1].cov_W = Eigen::Vector3d(0.2 * 0.2, 0.2 * 0.2, 0.4 * 0.4).asDiagonal();
    }
    const StateEstimate e = est.Solve(epoch);
    const int m12 = PairIndex(0, 1);
    if (fault) {
      // Held: excluded, or used corrected by the held offset (down-weighted, reason temporal).
      const bool as_held = e.moving_base_reason[m12] == FactorReason::kTemporal;
      wrong_kept += e.moving_base_verdict[m12] != FactorVerdict::kRejected && !as_held;
      held += as_held;
      EXPECT_LT(std::abs(RadToDeg(WrapToPi(e.heading_rad - pose.heading_front_rad))), 1.0) << "epoch " << k;
    } else if (k >= 80 && released_at < 0 && e.moving_base_verdict[m12] == FactorVerdict::kUsed) {
      released_at = k;
    }
  }
  std::printf("antenna 2 baselines wrong: kept on %d / 50 fault epochs, held on %d, released at epoch %d\n",
              wrong_kept, held, released_at);
  EXPECT_EQ(wrong_kept, 0);
  EXPECT_GE(held, 40);  // all but the onset's
  EXPECT_GE(released_at, 80);
  // Once the offset is gone the baselines go back to the search at once (not after the release
  // count): held out, correct baselines would leave antenna 2 to its CLAS for those epochs.
  EXPECT_LE(released_at, 81);
}

// Antenna 2's three baselines one L1 cycle off for 50 epochs while its CLAS carries a steady
// 2.5 cm error across the front section (a slow CLAS term). Excluded, the baselines leave
// antenna 2 to that CLAS (heading off by it for the whole fault); used corrected by the offset
// held since the onset (taken against the predicted geometry), they tie it to the others.
struct HeldCompensationResult {
  double worst_heading_deg = 0.0;  // over the fault epochs after the onset
  int compensated = 0;             // fault epochs with pair 1-2 used corrected
  int wrong_used = 0;              // fault epochs with pair 1-2 used as measured
};

HeldCompensationResult HeldWrongFixWithSlowClas(const MethodOptions& method) {
  const AntennaLayout layout;
  EpochEstimator est(method, ModelOptions(), layout);
  RandomStream rng(46, "fs/held_compensation");
  const Eigen::Vector3d v(0.0, 0.1903, 0.06);
  HeldCompensationResult r;
  for (int k = 0; k < 110; ++k) {
    const SyntheticPose pose = DrivingPose(k);
    // CLAS errors slow as in the emulator (mm of white), as for the stale base below.
    SyntheticNoise noise = ModelNoise();
    noise.noise_scale = 0.1;
    const double across = pose.heading_front_rad + 0.5 * kPi;
    noise.clas_fault_W[1] = 0.025 * Eigen::Vector3d(std::cos(across), std::sin(across), 0.0);
    GnssEpoch epoch = MakeSyntheticEpoch(layout, pose, noise, &rng);
    epoch.t_sec = 0.1 * k;
    const bool fault = k >= 30 && k < 80;
    if (fault) MoveAntennaInBaselines(&epoch, 1, v);
    const StateEstimate e = est.Solve(epoch);
    const int m12 = PairIndex(0, 1);
    if (!fault) continue;
    r.compensated += e.moving_base_verdict[m12] == FactorVerdict::kDownWeighted &&
                     e.moving_base_reason[m12] == FactorReason::kTemporal;
    r.wrong_used += e.moving_base_verdict[m12] == FactorVerdict::kUsed ||
                    (e.moving_base_verdict[m12] == FactorVerdict::kDownWeighted &&
                     e.moving_base_reason[m12] != FactorReason::kTemporal);
    EXPECT_TRUE(e.heading_valid) << "epoch " << k;
    if (k > 31) {
      r.worst_heading_deg = std::max(r.worst_heading_deg, std::abs(RadToDeg(WrapToPi(e.heading_rad - pose.heading_front_rad))));
    }
  }
  return r;
}

TEST(FaultSearchTest, HeldWrongFixIsUsedCorrectedByItsOnsetOffset) {
  MethodOptions off = ProposedRobustMethod();
  off.search_hold_compensation = false;
  const HeldCompensationResult with = HeldWrongFixWithSlowClas(ProposedRobustMethod());
  const HeldCompensationResult without = HeldWrongFixWithSlowClas(off);
  std::printf("antenna 2 wrong fix, CLAS 2 2.5 cm across: worst heading %.3f deg, compensated on %d / 50 "
              "(without compensation %.3f deg)\n",
              with.worst_heading_deg, with.compensated, without.worst_heading_deg);
  EXPECT_EQ(with.wrong_used, 0);
  EXPECT_EQ(without.wrong_used, 0);
  EXPECT_GE(with.compensated, 45);  // all but the onset's
  EXPECT_EQ(without.compensated, 0);
  // Weighted by its offset's uncertainty (the prediction's: search_temporal_sigma_m, 1 cm per
  // antenna, so 1.4 cm on the pair) against the 2.5 cm CLAS error, the corrected baseline takes
  // antenna 2 most of the way back, not all of it (0.32 against 0.57 deg measured).
  EXPECT_LT(with.worst_heading_deg, 0.6 * without.worst_heading_deg);
  // Without it, antenna 2 is left to its CLAS (the failure this fixes).
  EXPECT_GT(without.worst_heading_deg, 0.4);
}

// Before the onset every baseline is float, so the last solution has antennas 1 and 4 where
// their CLAS puts them; then a lone 1-4 fixes wrong by a cycle. Held, it is not used corrected:
// an offset against a CLAS-only prediction is that CLAS error again (slow: the same one), so
// "correcting" by it would count the CLAS twice. Its verdict stays rejected (reason temporal).
TEST(FaultSearchTest, HeldWrongFixBetweenAntennasNoBaselineTiedIsNotCompensated) {
  const AntennaLayout layout;
  EpochEstimator est(ProposedRobustMethod(), ModelOptions(), layout);
  RandomStream rng(47, "fs/held_untied");
  const int m14 = PairIndex(0, 3);
  int excluded = 0, compensated = 0, used = 0;
  for (int k = 0; k < 80; ++k) {
    const SyntheticPose pose = DrivingPose(k);
    GnssEpoch epoch = MakeSyntheticEpoch(layout, pose, ModelNoise(), &rng);
    epoch.t_sec = 0.1 * k;
    for (int m = 0; m < kNumPairs; ++m) {
      if (m != m14 || k < 30) epoch.moving_base[m].status = FixStatus::kFloat;
    }
    if (k >= 30) epoch.moving_base[m14].b_W += Eigen::Vector3d(0.0, 0.1903, 0.0);
    const StateEstimate e = est.Solve(epoch);
    if (k < 31) continue;
    excluded += e.moving_base_verdict[m14] == FactorVerdict::kRejected;
    compensated += e.moving_base_verdict[m14] == FactorVerdict::kDownWeighted;
    used += e.moving_base_verdict[m14] == FactorVerdict::kUsed;
  }
  std::printf("lone wrong 1-4 after CLAS-only epochs: rejected on %d / 49, compensated %d, used %d\n", excluded,
              compensated, used);
  EXPECT_EQ(compensated, 0);
  EXPECT_EQ(used, 0);
  EXPECT_EQ(excluded, 49);
}

// A stale base at antenna 1 on a 20 m circle at 2.78 m/s, 20 Hz: from epoch 40 on, the three
// pairs with base 1 are computed against where antenna 1 was age_sec earlier (offset ~0.55 m
// along the track), as the emulator and RTKLIB make them. Antenna 1's CLAS carries a steady
// 2.5 cm error across the front section (a slow CLAS term, unreported); the CLAS errors are
// slow as in the emulator (a drifting common part, mm of white). Dropping the three
// baselines leaves antenna 1 to that CLAS: heading off by ~0.5 deg for the whole fault. The
// compensation puts them back corrected by antenna 1's displacement over the age, from the
// estimator's own track (the age as reported, or fitted along the track when not reported).
struct StaleBaseResult {
  double worst_heading_deg = 0.0;  // over the fault epochs
  double worst_articulation_deg = 0.0;
  int compensated = 0;             // fault epochs with all three pairs used corrected (base_age)
  int clean_flagged = 0;           // pairs of base 1 flagged on clean epochs
};

// The truck on a 20 m circle at 2.78 m/s, articulated 5 deg, at time t.
SyntheticPose PoseOnACircle(double t) {
  constexpr double kRadius = 20.0, kSpeed = 2.78;
  SyntheticPose pose;
  const double phi = kSpeed / kRadius * t;
  pose.p_WJ_W = Eigen::Vector3d(kRadius * std::cos(phi), kRadius * std::sin(phi), 0.0);
  pose.heading_front_rad = phi + 0.5 * kPi;
  pose.articulation_rad = DegToRad(5.0);
  return pose;
}

// rover_4_untied: pairs 2-4 and 3-4 are float, so no kept baseline ties antenna 4 during the fault.
StaleBaseResult StaleBaseOnACircle(const MethodOptions& method, bool reported, bool rover_4_untied = false) {
  const AntennaLayout layout;
  EpochEstimator est(method, ModelOptions(), layout);
  RandomStream rng(45, "fs/stale_base");
  constexpr double kAge = 0.2;
  StaleBaseResult r;
  for (int k = 0; k < 160; ++k) {
    const double t = 0.05 * k;
    const SyntheticPose pose = PoseOnACircle(t);
    // CLAS errors as the emulator makes them: slow (a drifting common part, antenna 1's steady
    // offset), epoch-to-epoch white of a few mm.
    SyntheticNoise noise = ModelNoise();
    noise.noise_scale = 0.1;
    noise.clas_jump_W = Eigen::Vector3d(0.03 * std::sin(0.3 * t), 0.03 * std::cos(0.2 * t), 0.05 * std::sin(0.1 * t));
    const double across = pose.heading_front_rad + 0.5 * kPi;
    noise.clas_fault_W[0] = 0.025 * Eigen::Vector3d(std::cos(across), std::sin(across), 0.0);
    GnssEpoch epoch = MakeSyntheticEpoch(layout, pose, noise, &rng);
    epoch.t_sec = t;
    if (rover_4_untied) {
      epoch.moving_base[PairIndex(1, 3)].status = FixStatus::kFloat;
      epoch.moving_base[PairIndex(2, 3)].status = FixStatus::kFloat;
    }
    const bool fault = k >= 40;
    if (fault) {
      const Eigen::Vector3d offset =
          SyntheticAntennaPositions(layout, pose)[0] - SyntheticAntennaPositions(layout, PoseOnACircle(t - kAge))[0];
      for (int m = 0; m < kNumPairs; ++m) {
        if (kPairs[m].base != 0) continue;
        epoch.moving_base[m].b_W += offset;
        epoch.moving_base[m].age_sec = reported ? kAge : std::numeric_limits<double>::quiet_NaN();
      }
    }
    const StateEstimate e = est.Solve(epoch);
    int used = 0, flagged = 0;
    for (int m = 0; m < kNumPairs; ++m) {
      if (kPairs[m].base != 0) continue;
      used += e.moving_base_verdict[m] == FactorVerdict::kDownWeighted && e.moving_base_reason[m] == FactorReason::kBaseAge;
      flagged += e.moving_base_verdict[m] != FactorVerdict::kUsed;
    }
    if (!fault) {
      r.clean_flagged += flagged;
      continue;
    }
    EXPECT_TRUE(e.heading_valid) << "epoch " << k;
    r.compensated += used == 3;
    r.worst_heading_deg = std::max(r.worst_heading_deg, std::abs(RadToDeg(WrapToPi(e.heading_rad - pose.heading_front_rad))));
    r.worst_articulation_deg =
        std::max(r.worst_articulation_deg, std::abs(RadToDeg(WrapToPi(e.articulation_rad - pose.articulation_rad))));
  }
  return r;
}

TEST(FaultSearchTest, StaleBaseIsCompensatedByTheBasesOwnDisplacement) {
  MethodOptions off = ProposedRobustMethod();
  off.search_stale_base_compensation = false;
  for (const bool reported : {true, false}) {
    const StaleBaseResult with = StaleBaseOnACircle(ProposedRobustMethod(), reported);
    const StaleBaseResult without = StaleBaseOnACircle(off, reported);
    std::printf("stale base 1 (age %s): worst heading %.3f deg, compensated on %d / 120 fault epochs "
                "(without compensation %.3f deg)\n",
                reported ? "reported" : "not reported", with.worst_heading_deg, with.compensated,
                without.worst_heading_deg);
    EXPECT_EQ(with.clean_flagged, 0);
    EXPECT_GE(with.compensated, 115) << reported;  // all but the onset epochs
    EXPECT_LT(with.worst_heading_deg, 0.25) << reported;
    // Without it, antenna 1 is left to its CLAS (the failure this fixes).
    EXPECT_GT(without.worst_heading_deg, 0.4) << reported;
  }
}

// The displacement is the base's own: measured where the tied rovers 2 and 3 put antenna 1, it
// corrects 1-4 as well, though no kept baseline ties antenna 4 (2-4 and 3-4 float). Here antenna
// 4's CLAS is good, so leaving 1-4 out would cost little (0.19 deg articulation); on real output
// with a worse CLAS it did (stale_base_1_and_3 seed 9: 1.64 deg).
TEST(FaultSearchTest, StaleBaseDisplacementFromTiedRoversCorrectsThePairToAnUntiedOne) {
  MethodOptions off = ProposedRobustMethod();
  off.search_stale_base_compensation = false;
  const StaleBaseResult with = StaleBaseOnACircle(ProposedRobustMethod(), true, true);
  const StaleBaseResult without = StaleBaseOnACircle(off, true, true);
  std::printf("stale base 1, antenna 4 untied: worst heading %.3f / articulation %.3f deg, all three pairs "
              "compensated on %d / 120 (without compensation %.3f / %.3f deg)\n",
              with.worst_heading_deg, with.worst_articulation_deg, with.compensated, without.worst_heading_deg,
              without.worst_articulation_deg);
  EXPECT_EQ(with.clean_flagged, 0);
  EXPECT_GE(with.compensated, 115);
  EXPECT_LT(with.worst_heading_deg, 0.25);
  EXPECT_LT(with.worst_articulation_deg, 0.5 * without.worst_articulation_deg);
}

// Frozen base data, as RTKLIB makes them when one receiver's epochs stop: the age grows from one
// epoch (0.05 s) to 0.75 s while the fix holds. Antenna 2 is the base, and the lone fixed pair from
// it is 2-4. Pair 1-2 has no solution while 2's data stop, and every other pair is float. Antennas 2
// and 4 have float CLAS (reported sd 0.3 m; antenna 4's solution is 0.2 m off, a float error).
// Before the event, 1-2 and 2-4 are fixed and correct. No kept baseline ties rover 4 to another
// antenna, so where it puts the base is its CLAS: a displacement measured from it (the
// compensation) restates that error as antenna 2's motion. The pair must stay excluded, and the
// heading be no worse than clas_only's on the same epochs.
TEST(FaultSearchTest, FrozenBaseOnALonePairToAnUntiedRoverStaysExcluded) {
  const AntennaLayout layout;
  EpochEstimator robust(ProposedRobustMethod(), ModelOptions(), layout);
  EpochEstimator clas_only(ClasOnlyMethod(), ModelOptions(), layout);
  RandomStream rng(47, "fs/frozen_base");
  constexpr double kDt = 0.05;
  const int m12 = PairIndex(0, 1), m24 = PairIndex(1, 3);
  double worst_deg = 0.0, worst_clas_deg = 0.0;
  int used = 0, frozen = 0;
  for (int k = 0; k < 200; ++k) {
    const double t = kDt * k;
    const SyntheticPose pose = PoseOnACircle(t);
    SyntheticNoise noise = ModelNoise();
    noise.noise_scale = 0.1;
    noise.clas_jump_W = Eigen::Vector3d(0.03 * std::sin(0.3 * t), 0.03 * std::cos(0.2 * t), 0.05 * std::sin(0.1 * t));
    noise.clas_fault_W[3] = Eigen::Vector3d(0.2, -0.2, 0.0);
    GnssEpoch epoch = MakeSyntheticEpoch(layout, pose, noise, &rng);
    epoch.t_sec = t;
    for (int i : {1, 3}) {
      epoch.clas[i].status = FixStatus::kFloat;
      epoch.clas[i].cov_W = 0.09 * Eigen::Matrix3d::Identity();
    }
    for (int m = 0; m < kNumPairs; ++m) {
      if (m != m12 && m != m24) epoch.moving_base[m].status = FixStatus::kFloat;
    }
    // Frozen from epoch 80 to 94 and from 140 to 154: the base data of the epoch before.
    const int onset = k >= 140 ? 140 : 80;
    const bool fault = k - onset >= 0 && k - onset < 15;
    if (fault) {
      const double age = kDt * (k - onset + 1);
      epoch.moving_base[m12].status = FixStatus::kNone;
      epoch.moving_base[m24].b_W +=
          SyntheticAntennaPositions(layout, pose)[1] - SyntheticAntennaPositions(layout, PoseOnACircle(t - age))[1];
      epoch.moving_base[m24].age_sec = age;
    }
    const StateEstimate e = robust.Solve(epoch);
    const StateEstimate c = clas_only.Solve(epoch);
    ASSERT_TRUE(e.heading_valid && c.heading_valid) << "epoch " << k;
    if (!fault) continue;
    ++frozen;
    used += e.moving_base_verdict[m24] != FactorVerdict::kRejected;
    worst_deg = std::max(worst_deg, std::abs(RadToDeg(WrapToPi(e.heading_rad - pose.heading_front_rad))));
    worst_clas_deg = std::max(worst_clas_deg, std::abs(RadToDeg(WrapToPi(c.heading_rad - pose.heading_front_rad))));
  }
  std::printf("frozen base 2 on the lone pair 2-4: worst heading %.3f deg (clas_only %.3f), 2-4 used on %d / %d\n",
              worst_deg, worst_clas_deg, used, frozen);
  EXPECT_EQ(used, 0);
  EXPECT_LE(worst_deg, worst_clas_deg);
}

// The covariance of a predicted baseline is that of the difference of its two antennas'
// positions plus the prediction's per-antenna sigma on each: closed form on a random covariance,
// every pair, antenna 1 (the reference of the prior's differences) as base or not.
TEST(FaultSearchTest, PredictedBaselineCovarianceIsThatOfTheDifference) {
  RandomStream rng(46, "fs/predicted_cov");
  Eigen::Matrix<double, 12, 12> g;
  for (int i = 0; i < 12; ++i) {
    for (int j = 0; j < 12; ++j) g(i, j) = 0.01 * rng.Normal();
  }
  const StateMatrix cov = g * g.transpose() + 1e-6 * StateMatrix::Identity();
  std::array<Eigen::Vector3d, kNumAntennas> p_pred{};
  constexpr double kSigma = 0.02;
  TemporalPrior prior;
  ASSERT_TRUE(MakeTemporalPrior(p_pred, cov, kSigma, &prior));
  for (int m = 0; m < kNumPairs; ++m) {
    const int b = kPairs[m].base, r = kPairs[m].rover;
    const Eigen::Matrix3d expected = cov.block<3, 3>(3 * r, 3 * r) + cov.block<3, 3>(3 * b, 3 * b) -
                                     cov.block<3, 3>(3 * r, 3 * b) - cov.block<3, 3>(3 * b, 3 * r) +
                                     2.0 * kSigma * kSigma * Eigen::Matrix3d::Identity();
    EXPECT_LT((PredictedBaselineCovariance(prior, b, r) - expected).norm(), 1e-12 * expected.norm()) << "pair " << m;
  }
}

TEST(FaultSearchTest, ChiSquareAnyDofMatchesClosedForms) {
  EXPECT_NEAR(ChiSquareUpperTailAnyDof(2, 10.0), std::exp(-5.0), 1e-14);
  for (double s : {0.5, 3.0, 12.0}) {
    EXPECT_NEAR(ChiSquareUpperTailAnyDof(1, s), ChiSquareUpperTail(1, s), 1e-14);
    EXPECT_NEAR(ChiSquareUpperTailAnyDof(3, s), ChiSquareUpperTail(3, s), 1e-14);
  }
  // Tables: chi2(20) 99.99 % = 52.386, chi2(9) 99 % = 21.666.
  EXPECT_NEAR(ChiSquareUpperQuantileAnyDof(20, 1e-4), 52.386, 2e-3);
  EXPECT_NEAR(ChiSquareUpperQuantileAnyDof(9, 1e-2), 21.666, 2e-3);
}

}  // namespace
}  // namespace adt::est
