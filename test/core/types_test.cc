#include "core/types.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include <cstring>
#include <new>

namespace adt {
namespace {

TEST(Types, PairIndexAndLabels) {
  EXPECT_EQ(PairIndex(0, 1), 0);
  EXPECT_EQ(PairIndex(1, 0), 0);
  EXPECT_EQ(PairIndex(0, 3), 2);
  EXPECT_EQ(PairIndex(2, 3), 5);
  EXPECT_EQ(PairIndex(1, 1), -1);
  EXPECT_EQ(PairIndex(4, 0), -1);
  for (int m = 0; m < kNumPairs; ++m) {
    EXPECT_EQ(PairIndex(kPairs[m].base, kPairs[m].rover), m);
    const std::string label = std::string(1, static_cast<char>('1' + kPairs[m].base)) + "-" +
                              std::string(1, static_cast<char>('1' + kPairs[m].rover));
    EXPECT_EQ(PairLabel(m), label);
  }
  EXPECT_EQ(PairLabel(6), "?");
  EXPECT_EQ(PairLabel(-1), "?");
}

TEST(Types, FixStatusNamesRoundTrip) {
  for (FixStatus s : {FixStatus::kNone, FixStatus::kSingle, FixStatus::kFloat, FixStatus::kFix}) {
    FixStatus back = FixStatus::kNone;
    ASSERT_TRUE(ParseFixStatus(ToString(s), &back));
    EXPECT_EQ(back, s);
  }
  FixStatus s = FixStatus::kFloat;
  EXPECT_FALSE(ParseFixStatus("FIX", &s));
  EXPECT_FALSE(ParseFixStatus("", &s));
  EXPECT_EQ(s, FixStatus::kFloat);
  EXPECT_LT(FixStatus::kFloat, FixStatus::kFix);
  EXPECT_EQ(ToString(FactorVerdict::kDownWeighted), "down-weighted");
  EXPECT_EQ(ToString(SolveTermination::kMaxIterations), "max_iterations");
}

TEST(Types, FaultKindNamesRoundTripAndAreDistinct) {
  std::set<std::string_view> names;
  for (int k = 0; k <= static_cast<int>(FaultKind::kLatency); ++k) {
    const auto kind = static_cast<FaultKind>(k);
    FaultKind back = FaultKind::kNone;
    ASSERT_TRUE(ParseFaultKind(ToString(kind), &back)) << k;
    EXPECT_EQ(back, kind);
    names.insert(ToString(kind));
  }
  EXPECT_EQ(names.size(), static_cast<std::size_t>(FaultKind::kLatency) + 1);
  EXPECT_EQ(ToString(FaultKind::kStaleBase), "stale_base");
  FaultKind kind = FaultKind::kStuck;
  EXPECT_FALSE(ParseFaultKind("stale-base", &kind));
  EXPECT_EQ(kind, FaultKind::kStuck);
}

TEST(Types, UnreportedFieldsDefaultToUnknown) {
  const BaselineSolution b;
  EXPECT_TRUE(std::isnan(b.age_sec));
  EXPECT_EQ(b.num_satellites, -1);
  EXPECT_EQ(PositionSolution{}.num_satellites, -1);
  EXPECT_EQ(InjectedError{}.fault_id, 0u);
}

// Files written from a default-initialised sample (`StateEstimate e;`) must not depend on stale
// memory (the bench promises byte-identical outputs). Eigen's default constructor leaves a matrix
// uninitialised, so the member initialiser `std::array<Eigen::Vector3d, N> p_WA_W{}` does NOT
// zero it (only `StateEstimate{}` happens to, through zero-initialisation). Disabled until
// core/types.h initialises p_WA_W explicitly (reported to the integrator with the fix).
TEST(Types, DefaultSamplesAreFullyInitialised) {
  alignas(StateEstimate) unsigned char e_buf[sizeof(StateEstimate)];
  std::memset(e_buf, 0xff, sizeof e_buf);
  const StateEstimate* e = new (e_buf) StateEstimate;  // as in `StateEstimate e;`
  alignas(TruthSample) unsigned char t_buf[sizeof(TruthSample)];
  std::memset(t_buf, 0xff, sizeof t_buf);
  const TruthSample* t = new (t_buf) TruthSample;
  for (int i = 0; i < kNumAntennas; ++i) {
    EXPECT_TRUE(e->p_WA_W[i].isZero(0.0)) << "StateEstimate::p_WA_W[" << i << "]";
    EXPECT_TRUE(t->p_WA_W[i].isZero(0.0)) << "TruthSample::p_WA_W[" << i << "]";
  }
  EXPECT_TRUE(e->p_WC_W.isZero(0.0));
  EXPECT_TRUE(e->cov_WC_W.isZero(0.0));
}

}  // namespace
}  // namespace adt
