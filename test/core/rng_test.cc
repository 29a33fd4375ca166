#include "core/rng.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

namespace adt {
namespace {

constexpr int kN = 200000;

TEST(Rng, KnownHashAndMixValues) {
  // FNV-1a 64 reference values, and SplitMix64's first output from state 0.
  EXPECT_EQ(HashName(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(HashName("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(Mix64(0), 0xe220a8397b1dcdafULL);
}

TEST(Rng, SameSeedAndNameGiveTheSameSequence) {
  RandomStream a(123, "clas/antenna1"), b(123, "clas/antenna1");
  for (int i = 0; i < 1000; ++i) {
    ASSERT_EQ(a.NextU64(), b.NextU64());
  }
  for (int i = 0; i < 1001; ++i) {  // odd count exercises the spare normal
    ASSERT_EQ(a.Normal(), b.Normal());
  }
}

TEST(Rng, NamesAndSeedsSelectDifferentStreams) {
  EXPECT_NE(StreamSeed(1, "clas/antenna1"), StreamSeed(1, "clas/antenna2"));
  EXPECT_NE(StreamSeed(1, "clas/antenna1"), StreamSeed(2, "clas/antenna1"));
  RandomStream a(1, "x"), b(1, "y");
  int equal = 0;
  for (int i = 0; i < 1000; ++i) equal += a.NextU64() == b.NextU64();
  EXPECT_EQ(equal, 0);
}

TEST(Rng, StreamsAreUncorrelated) {
  // Sample correlation of independent normals has std 1/sqrt(n); allow 5 of those.
  RandomStream a(7, "mb/pair1-2"), b(7, "mb/pair1-3");
  double sab = 0, saa = 0, sbb = 0;
  for (int i = 0; i < kN; ++i) {
    const double x = a.Normal(), y = b.Normal();
    sab += x * y;
    saa += x * x;
    sbb += y * y;
  }
  EXPECT_NEAR(sab / std::sqrt(saa * sbb), 0.0, 5.0 / std::sqrt(kN));
}

TEST(Rng, UniformMoments) {
  // U(0,1): mean 1/2 (std of the mean sqrt(1/12 / n)), variance 1/12 (var of (U-1/2)^2 is 1/180).
  RandomStream r(99, "uniform");
  double sum = 0, sum_sq = 0, lo = 1, hi = 0;
  for (int i = 0; i < kN; ++i) {
    const double u = r.Uniform();
    sum += u;
    sum_sq += (u - 0.5) * (u - 0.5);
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  EXPECT_NEAR(sum / kN, 0.5, 5.0 * std::sqrt(1.0 / 12.0 / kN));
  EXPECT_NEAR(sum_sq / kN, 1.0 / 12.0, 5.0 * std::sqrt(1.0 / 180.0 / kN));
  EXPECT_GE(lo, 0.0);
  EXPECT_LT(hi, 1.0);
}

TEST(Rng, NormalMoments) {
  // N(0,1): mean has std 1/sqrt(n); sample variance has std sqrt(2/n); kurtosis E[x^4] = 3 with
  // std sqrt(96/n).
  RandomStream r(99, "normal");
  double s1 = 0, s2 = 0, s4 = 0;
  for (int i = 0; i < kN; ++i) {
    const double x = r.Normal();
    s1 += x;
    s2 += x * x;
    s4 += x * x * x * x;
  }
  EXPECT_NEAR(s1 / kN, 0.0, 5.0 / std::sqrt(kN));
  EXPECT_NEAR(s2 / kN, 1.0, 5.0 * std::sqrt(2.0 / kN));
  EXPECT_NEAR(s4 / kN, 3.0, 5.0 * std::sqrt(96.0 / kN));
  RandomStream m(99, "normal2");
  double t = 0;
  for (int i = 0; i < kN; ++i) t += m.Normal(10.0, 2.0);
  EXPECT_NEAR(t / kN, 10.0, 5.0 * 2.0 / std::sqrt(kN));
}

TEST(Rng, ExponentialBernoulliAndUniformInt) {
  RandomStream r(5, "misc");
  double sum = 0;
  for (int i = 0; i < kN; ++i) sum += r.Exponential(3.0);
  EXPECT_NEAR(sum / kN, 3.0, 5.0 * 3.0 / std::sqrt(kN));  // std of Exp(mean) = mean
  int hits = 0;
  for (int i = 0; i < kN; ++i) hits += r.Bernoulli(0.2);
  EXPECT_NEAR(static_cast<double>(hits) / kN, 0.2, 5.0 * std::sqrt(0.2 * 0.8 / kN));
  // UniformInt(7): each bin p = 1/7, count std sqrt(n p (1-p)).
  std::array<int, 7> bins{};
  for (int i = 0; i < kN; ++i) {
    const std::uint64_t k = r.UniformInt(7);
    ASSERT_LT(k, 7u);
    ++bins[k];
  }
  const double p = 1.0 / 7.0;
  for (int b : bins) EXPECT_NEAR(b, kN * p, 5.0 * std::sqrt(kN * p * (1 - p)));
  EXPECT_EQ(r.UniformInt(1), 0u);
}

}  // namespace
}  // namespace adt
