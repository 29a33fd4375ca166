#include "sim/truck/terrain.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <vector>

#include "core/angles.h"

namespace adt::sim {
namespace {

TerrainOptions ClassC(std::uint64_t seed = 1) {
  TerrainOptions t;
  t.iso8608_class = RoughnessClass::kC;
  t.iso8608_seed = seed;
  return t;
}

// A small grid (51.2 m period) where the test needs no spectrum: quicker to synthesise.
TerrainOptions SmallClassC(std::uint64_t seed = 1) {
  TerrainOptions t = ClassC(seed);
  t.iso8608_grid_points = 256;
  t.iso8608_min_cycles_per_m = 0.05;
  return t;
}

TEST(TerrainTest, Iso8608ClassValuesAreTheStandardsGeometricMeans) {
  EXPECT_EQ(Iso8608Gd0(RoughnessClass::kNone), 0.0);
  EXPECT_DOUBLE_EQ(Iso8608Gd0(RoughnessClass::kA), 16e-6);
  EXPECT_DOUBLE_EQ(Iso8608Gd0(RoughnessClass::kB), 64e-6);
  EXPECT_DOUBLE_EQ(Iso8608Gd0(RoughnessClass::kC), 256e-6);
  EXPECT_DOUBLE_EQ(Iso8608Gd0(RoughnessClass::kD), 1024e-6);
  EXPECT_DOUBLE_EQ(Iso8608Gd0(RoughnessClass::kE), 4096e-6);
}

TEST(TerrainTest, CrossfallRisesToTheLeftOfTheAscentAndComposesWithTheSlope) {
  TerrainOptions t;
  t.kind = TerrainKind::kSlope;
  t.slope_grade_pct = 8.0;
  t.slope_direction_deg = 90.0;  // ascent to the north: left of it is west
  t.crossfall_pct = 6.0;
  const Terrain ground(t);
  EXPECT_NEAR(ground.Height(0.0, 10.0), 0.8, 1e-12);
  EXPECT_NEAR(ground.Height(-10.0, 0.0), 0.6, 1e-12);
  EXPECT_NEAR(ground.Height(10.0, 10.0), 0.8 - 0.6, 1e-12);
  const Eigen::Vector3d n = ground.Normal(3.0, 4.0);
  EXPECT_NEAR(n.norm(), 1.0, 1e-12);
  EXPECT_LT((n - Eigen::Vector3d(0.06, -0.08, 1.0).normalized()).norm(), 1e-12);
  // A crossfall on flat ground is a plane rising to the left of east (north).
  TerrainOptions flat;
  flat.crossfall_pct = 4.0;
  EXPECT_NEAR(Terrain(flat).Height(7.0, 25.0), 1.0, 1e-12);
}

TEST(TerrainTest, NoRoughnessLeavesTheSmoothTerrainBitForBit) {
  TerrainOptions t;
  t.kind = TerrainKind::kHeightfield;
  t.bump_height_m = 0.1;
  const Terrain ground(t);
  for (double x : {-3.3, 0.0, 1.7, 12.9}) {
    for (double y : {-0.4, 0.0, 5.5}) {
      EXPECT_EQ(ground.Height(x, y), TerrainHeight(t, x, y));
      EXPECT_EQ(ground.Normal(x, y), TerrainNormal(t, x, y));
      EXPECT_EQ(ground.Roughness(x, y), 0.0);
    }
  }
}

TEST(TerrainTest, RoughnessIsDeterministicPerSeedAndScalesExactlyWithTheClass) {
  const Terrain a(SmallClassC(1)), b(SmallClassC(1)), other(SmallClassC(2));
  TerrainOptions class_a = SmallClassC(1), class_e = SmallClassC(1);
  class_a.iso8608_class = RoughnessClass::kA;
  class_e.iso8608_class = RoughnessClass::kE;
  const Terrain ra(class_a), re(class_e);
  int differ = 0;
  for (int k = 0; k < 200; ++k) {
    const double x = -50.0 + 1.37 * k, y = 20.0 - 0.91 * k;
    EXPECT_EQ(a.Roughness(x, y), b.Roughness(x, y)) << k;
    differ += a.Roughness(x, y) != other.Roughness(x, y) ? 1 : 0;
    // sqrt(4096 / 16) = 16, a power of two: the same draws, scaled without rounding.
    EXPECT_EQ(re.Roughness(x, y), 16.0 * ra.Roughness(x, y)) << k;
  }
  EXPECT_EQ(differ, 200);
}

TEST(TerrainTest, RoughnessIsPeriodicAndItsGradientIsTheHeightsDerivative) {
  const Terrain ground(SmallClassC());
  const double period = SmallClassC().iso8608_period_m();
  double max_err = 0.0, max_grad = 0.0;
  for (int k = 0; k < 300; ++k) {
    const double x = 0.173 * k - 11.0, y = 0.311 * k + 3.0;
    EXPECT_NEAR(ground.Roughness(x + period, y - period), ground.Roughness(x, y), 1e-12);
    Eigen::Vector2d g;
    ground.Roughness(x, y, &g);
    const double e = 1e-5;
    const Eigen::Vector2d fd((ground.Roughness(x + e, y) - ground.Roughness(x - e, y)) / (2 * e),
                             (ground.Roughness(x, y + e) - ground.Roughness(x, y - e)) / (2 * e));
    max_err = std::max(max_err, (g - fd).norm());
    max_grad = std::max(max_grad, g.norm());
    // The normal carries the same gradient.
    const Eigen::Vector3d n = ground.Normal(x, y);
    EXPECT_LT((n - Eigen::Vector3d(-g.x(), -g.y(), 1.0).normalized()).norm(), 1e-12);
  }
  EXPECT_LT(max_err, 1e-6 * std::max(1.0, max_grad));
  EXPECT_GT(max_grad, 1e-3) << "the layer is not flat";
}

// Radix-2 FFT of the test (forward, e^{-i...}): an independent reference for the profiles' PSD.
void ForwardFft(std::vector<std::complex<double>>& a) {
  const int n = static_cast<int>(a.size());
  for (int i = 1, j = 0; i < n; ++i) {
    int bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  for (int len = 2; len <= n; len <<= 1) {
    for (int k = 0; k < len / 2; ++k) {
      const std::complex<double> w = std::polar(1.0, -2.0 * kPi * k / len);
      for (int i = k; i < n; i += len) {
        const std::complex<double> u = a[i], v = a[i + len / 2] * w;
        a[i] = u + v;
        a[i + len / 2] = u - v;
      }
    }
  }
}

// One-sided PSD of a straight profile through the isotropic band-limited field (terrain.h):
// Gd(n) [sqrt(1 - (n/hi)^2) - sqrt(max(0, 1 - (n/lo)^2))].
double ProfilePsd(double gd0, double n, double lo, double hi) {
  if (n >= hi) return 0.0;
  const double gd = gd0 * (kIso8608N0CyclesPerM / n) * (kIso8608N0CyclesPerM / n);
  return gd * (std::sqrt(1.0 - (n / hi) * (n / hi)) - (n < lo ? std::sqrt(1.0 - (n / lo) * (n / lo)) : 0.0));
}

// The east-west profiles through every grid row of a class C field (1024 rows, 204.8 m each):
// their mean periodogram, summed over the DFT bins of an octave, against the sum of the profile
// PSD above over the same bins. The statistical tolerance is derived, not fitted: averaged over
// all rows, an octave's power is a sum of independent exponential variables (one per 2-D
// harmonic (m > 0, q) in the band, mean proportional to |k|^-3), relative sd
// sqrt(sum mu^2) / sum mu; the bound is 4 of those sd. Classes are a factor 4 apart in Gd, so the
// class is identified unambiguously.
TEST(TerrainTest, ProfilePsdMatchesTheIso8608ClassInEveryOctave) {
  for (std::uint64_t seed : {1u, 2u}) {
    const TerrainOptions t = ClassC(seed);
    const Terrain ground(t);
    const int n = t.iso8608_grid_points;
    const double h = t.iso8608_grid_spacing_m, period = t.iso8608_period_m();
    const double lo = t.iso8608_min_cycles_per_m, hi = t.iso8608_max_cycles_per_m;
    const double gd0 = Iso8608Gd0(t.iso8608_class);
    std::vector<double> power(n / 2, 0.0);  // mean one-sided power per bin
    std::vector<std::complex<double>> row(n);
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) row[i] = ground.Roughness(i * h, j * h);
      ForwardFft(row);
      for (int m = 1; m < n / 2; ++m) power[m] += 2.0 * std::norm(row[m]) / (double(n) * n) / n;
    }
    for (double n1 : {0.025, 0.05, 0.1, 0.2, 0.4}) {
      const double n2 = 2.0 * n1;
      double measured = 0.0, expected = 0.0, closed_gd = 0.0, s1 = 0.0, s2 = 0.0;
      for (int m = 1; m < n / 2; ++m) {
        const double f = m / period;
        if (f < n1 || f >= n2) continue;
        measured += power[m];
        expected += ProfilePsd(gd0, f, lo, hi) / period;
        for (int q = -n / 2; q < n / 2; ++q) {
          const double k = std::hypot(m, q) / period;
          if (k < lo || k > hi) continue;
          const double mu = 1.0 / (k * k * k);
          s1 += mu;
          s2 += mu * mu;
        }
      }
      closed_gd = gd0 * kIso8608N0CyclesPerM * kIso8608N0CyclesPerM * (1.0 / n1 - 1.0 / n2);
      const double rel_sd = std::sqrt(s2) / s1;
      std::printf("[measured] class C seed %llu, %.3f-%.3f cycles/m: variance %.4g m^2, expected %.4g "
                  "(integral of Gd %.4g), ratio %.3f, 1 sd %.3f -> Gd(n0) %.3g m^3\n",
                  static_cast<unsigned long long>(seed), n1, n2, measured, expected, closed_gd,
                  measured / expected, rel_sd, gd0 * measured / expected);
      EXPECT_NEAR(measured / expected, 1.0, 4.0 * rel_sd) << n1 << " cycles/m, seed " << seed;
      EXPECT_LT(rel_sd, 0.15) << "the octave holds enough harmonics to identify the class";
    }
  }
}

}  // namespace
}  // namespace adt::sim
