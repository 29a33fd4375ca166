// The fault-hypothesis search (fault_search.h, method proposed_robust) on synthetic epochs whose
// errors have the structure of real ones (CLAS mostly common, baselines made of per-antenna
// carrier errors), with faults planted in each hypothesis class: the search must exclude exactly
// the planted measurements and keep the correct ones. Noise is drawn, so every test fixes its
// seed and states its bound.
#include "estimator/fault_search.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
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
      const Eigen::Vector3d v = RandomOffset(rng, 0.2, 1.0);
      Planted p;
      for (int m = 0; m < kNumPairs; ++m) {
        if (kPairs[m].rover == a) e->moving_base[m].b_W += v;
        if (kPairs[m].base == a) e->moving_base[m].b_W -= v;
        if (kPairs[m].rover == a || kPairs[m].base == a) p.pairs.push_back(m);
      }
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
TEST(FaultSearchTest, NothingConsistentFallsBackToClasAndFlagsDegraded) {
  const AntennaLayout layout;
  EpochEstimator est(ProposedRobustMethod(), ModelOptions(), layout);
  EpochEstimator clas_only(ClasOnlyMethod(), ModelOptions(), layout);
  RandomStream rng(45, "fs/fallback");
  for (int k = 0; k < 20; ++k) {
    GnssEpoch epoch = MakeSyntheticEpoch(layout, RandomPose(&rng), ModelNoise(), &rng);
    epoch.t_sec = 10.0 * k;
    for (auto& b : epoch.moving_base) b.b_W += RandomOffset(&rng, 0.5, 3.0);
    const StateEstimate e = est.Solve(epoch);
    const StateEstimate c = clas_only.Solve(epoch);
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
