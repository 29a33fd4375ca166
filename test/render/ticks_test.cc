#include "render/ticks.h"

#include <gtest/gtest.h>

#include <cmath>

namespace adt::render {
namespace {

// True if step is 1, 2 or 5 times a power of ten.
bool IsNiceStep(double step) {
  const double mantissa = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
  return std::abs(mantissa - 1) < 1e-9 || std::abs(mantissa - 2) < 1e-9 || std::abs(mantissa - 5) < 1e-9;
}

TEST(NiceTicks, KnownRanges) {
  Ticks t = NiceTicks(-0.13, 0.87, 7);
  EXPECT_DOUBLE_EQ(t.step, 0.2);
  EXPECT_NEAR(t.lo, -0.2, 1e-12);
  EXPECT_NEAR(t.hi, 1.0, 1e-12);
  ASSERT_EQ(t.labels.size(), 7u);
  EXPECT_EQ(t.labels.front(), "-0.2");
  EXPECT_EQ(t.labels[1], "0.0");
  EXPECT_EQ(t.labels.back(), "1.0");

  t = NiceTicks(0.0, 600.0, 7);
  EXPECT_DOUBLE_EQ(t.step, 100.0);
  EXPECT_EQ(t.labels.front(), "0");
  EXPECT_EQ(t.labels.back(), "600");
}

TEST(NiceTicks, CoverEveryRangeWithNiceSteps) {
  // Ranges over many magnitudes and offsets, including data exactly on ticks.
  for (double lo : {-1234.5, -3.0, -0.0071, 0.0, 0.3, 17.0, 1e5}) {
    for (double span : {1e-4, 0.013, 0.5, 1.0, 7.3, 100.0, 2.5e4}) {
      for (int max_ticks : {3, 5, 7, 12}) {
        const Ticks t = NiceTicks(lo, lo + span, max_ticks);
        SCOPED_TRACE(::testing::Message() << lo << " + " << span << ", max " << max_ticks);
        EXPECT_TRUE(IsNiceStep(t.step)) << t.step;
        EXPECT_LE(t.lo, lo + 1e-9 * span);
        EXPECT_GE(t.hi, lo + span - 1e-9 * span);
        EXPECT_LE(static_cast<int>(t.values.size()), max_ticks);
        EXPECT_GE(t.values.size(), 2u);
        // Equal spacing up to double rounding at the values' magnitude.
        const double tol = 1e-9 * t.step + 1e-14 * std::max(std::abs(t.lo), std::abs(t.hi));
        for (std::size_t i = 1; i < t.values.size(); ++i) {
          EXPECT_NEAR(t.values[i] - t.values[i - 1], t.step, tol);
        }
        // Not wasteful: at most one step beyond the data at either end, and the next smaller
        // nice step would need more than max_ticks ticks.
        EXPECT_LE(t.hi - t.lo, span + 2 * t.step + tol);
        const double mantissa = t.step / std::pow(10.0, std::floor(std::log10(t.step) + 1e-9));
        const double smaller = t.step * (std::abs(mantissa - 1.0) < 1e-9 ? 0.5 : std::abs(mantissa - 2.0) < 1e-9 ? 0.5 : 0.4);
        const double needed = std::ceil((lo + span) / smaller - 1e-9) - std::floor(lo / smaller + 1e-9) + 1;
        EXPECT_GT(needed, max_ticks) << "step " << t.step << " is not the smallest that fits";
        // Labels read back to the tick values at the step's precision.
        for (std::size_t i = 0; i < t.values.size(); ++i) {
          EXPECT_NEAR(std::stod(t.labels[i]), t.values[i], 1e-6 * t.step + tol);
        }
      }
    }
  }
}

TEST(NiceTicks, DegenerateAndReversedRanges) {
  Ticks t = NiceTicks(5.0, 5.0);
  EXPECT_LT(t.lo, 5.0);
  EXPECT_GT(t.hi, 5.0);
  t = NiceTicks(0.0, 0.0);
  EXPECT_LT(t.lo, 0.0);
  EXPECT_GT(t.hi, 0.0);
  t = NiceTicks(3.0, -2.0);
  EXPECT_LE(t.lo, -2.0);
  EXPECT_GE(t.hi, 3.0);
  // A symmetric range with the smallest tick budget still covers it.
  t = NiceTicks(-0.7, 0.7, 2);
  EXPECT_LE(t.lo, -0.7);
  EXPECT_GE(t.hi, 0.7);
  EXPECT_EQ(t.values.size(), 3u);
  t = NiceTicks(std::nan(""), 1.0);
  EXPECT_DOUBLE_EQ(t.lo, 0.0);
  EXPECT_DOUBLE_EQ(t.hi, 1.0);
}

TEST(FormatTick, NoNegativeZeroAndStepPrecision) {
  EXPECT_EQ(FormatTick(-1e-17, 0.1), "0.0");
  EXPECT_EQ(FormatTick(0.25, 0.05), "0.25");
  EXPECT_EQ(FormatTick(1500.0, 500.0), "1500");
  EXPECT_EQ(FormatTick(0.002, 0.001), "0.002");
}

TEST(LogTicks, Decades) {
  const Ticks t = LogTicks(0.003, 42.0);
  EXPECT_DOUBLE_EQ(t.lo, 0.001);
  EXPECT_DOUBLE_EQ(t.hi, 100.0);
  ASSERT_EQ(t.labels.size(), 6u);
  EXPECT_EQ(t.labels.front(), "0.001");
  EXPECT_EQ(t.labels.back(), "100");
  EXPECT_EQ(LogTicks(1e-7, 1e-6).labels.front(), "1e-7");
}

}  // namespace
}  // namespace adt::render
