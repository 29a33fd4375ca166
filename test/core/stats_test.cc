#include "core/stats.h"

#include <gtest/gtest.h>

#include <cmath>

namespace adt {
namespace {

TEST(Stats, HandComputedSequence) {
  // 4, 1, 3, 2 (unsorted): mean 2.5, sample std sqrt(5/3), rms sqrt(30/4), median 2.5,
  // p95 at h = 0.95 * 3 = 2.85: 3 + 0.85 * (4 - 3) = 3.85.
  const std::vector<double> v = {4, 1, 3, 2};
  const SampleStats s = ComputeStats(v);
  EXPECT_EQ(s.count, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(5.0 / 3.0));
  EXPECT_DOUBLE_EQ(s.rms, std::sqrt(7.5));
  EXPECT_DOUBLE_EQ(s.p50, 2.5);
  EXPECT_DOUBLE_EQ(s.p95, 3.85);
  EXPECT_DOUBLE_EQ(s.max_abs, 4.0);
}

TEST(Stats, MaxAbsSeesNegativeValues) {
  const std::vector<double> v = {-5, 1};
  const SampleStats s = ComputeStats(v);
  EXPECT_DOUBLE_EQ(s.max_abs, 5.0);
  EXPECT_DOUBLE_EQ(s.mean, -2.0);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(18.0));  // deviations 3, 3 over n - 1 = 1
  EXPECT_DOUBLE_EQ(s.p50, -2.0);
}

TEST(Stats, EmptyAndSingle) {
  const SampleStats empty = ComputeStats(std::vector<double>{});
  EXPECT_EQ(empty.count, 0u);
  EXPECT_EQ(empty.rms, 0.0);
  const SampleStats one = ComputeStats(std::vector<double>{-0.25});
  EXPECT_EQ(one.count, 1u);
  EXPECT_EQ(one.std, 0.0);
  EXPECT_EQ(one.p95, -0.25);
  EXPECT_EQ(one.rms, 0.25);
}

TEST(Stats, PercentileInterpolatesBetweenOrderStatistics) {
  const std::vector<double> v = {10, 0, 30, 20, 40};  // sorted 0..40 in steps of 10
  EXPECT_DOUBLE_EQ(Percentile(v, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(Percentile(v, 1.0), 40.0);
  EXPECT_DOUBLE_EQ(Percentile(v, 0.5), 20.0);
  EXPECT_DOUBLE_EQ(Percentile(v, 0.1), 4.0);   // h = 0.4
  EXPECT_DOUBLE_EQ(Percentile(v, 0.95), 38.0);  // h = 3.8
  EXPECT_EQ(Percentile({}, 0.5), 0.0);
}

TEST(Stats, RunningStatsIsStableWithALargeOffset) {
  // Naive sum-of-squares loses all digits here; Welford keeps variance 1 of 1e9 + {-1, 0, 1}.
  RunningStats r;
  for (double x : {1e9 - 1.0, 1e9, 1e9 + 1.0}) r.Add(x);
  EXPECT_EQ(r.count(), 3u);
  EXPECT_DOUBLE_EQ(r.mean(), 1e9);
  EXPECT_NEAR(r.variance(), 1.0, 1e-9);
  RunningStats single;
  single.Add(3.0);
  EXPECT_EQ(single.variance(), 0.0);
}

TEST(Stats, QuantilesMatchTables) {
  // Textbook values: z(0.975) = 1.959964, t(0.975; 1) = 12.7062, t(0.975; 10) = 2.22814,
  // t(0.99; 7) = 2.99795; t with 1 dof is Cauchy: CDF(1) = 0.75 exactly.
  EXPECT_NEAR(NormalQuantile(0.975), 1.959964, 1e-6);
  EXPECT_NEAR(NormalQuantile(0.01), -2.326348, 1e-6);
  EXPECT_NEAR(StudentTQuantile(0.975, 1), 12.7062, 1e-4);
  EXPECT_NEAR(StudentTQuantile(0.975, 10), 2.22814, 1e-5);
  EXPECT_NEAR(StudentTQuantile(0.99, 7), 2.99795, 1e-5);
  EXPECT_NEAR(StudentTQuantile(0.025, 10), -2.22814, 1e-5);
  EXPECT_NEAR(StudentTCdf(1.0, 1.0), 0.75, 1e-12);
  EXPECT_NEAR(StudentTQuantile(0.975, 1e6), 1.959964, 1e-4);
}

TEST(Stats, MeanIntervalIsTheStudentInterval) {
  // {1, 2, 3, 4, 5}: mean 3, s = sqrt(2.5), half width t(0.975; 4) * s / sqrt(5) = 2.776445 * 0.707107.
  const std::vector<double> v = {1, 2, 3, 4, 5};
  const MeanInterval m = ComputeMeanInterval(v);
  EXPECT_EQ(m.n, 5u);
  EXPECT_DOUBLE_EQ(m.mean, 3.0);
  EXPECT_NEAR(m.half_width, 2.776445 * std::sqrt(0.5), 1e-5);
  EXPECT_NEAR(m.lo, 3.0 - m.half_width, 1e-12);
  const std::vector<double> one = {7.0};
  EXPECT_TRUE(std::isnan(ComputeMeanInterval(one).half_width));
}

}  // namespace
}  // namespace adt
