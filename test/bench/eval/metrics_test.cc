#include "bench/eval/metrics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/angles.h"
#include "core/error.h"
#include "core/rng.h"

namespace adt::eval {
namespace {

// core/types.h leaves the std::array<Eigen::Vector3d> members uninitialised (Eigen's default
// constructor does not zero): zero them so copies are well-defined.
StateEstimate Blank(double t_sec) {
  StateEstimate e;
  e.t_sec = t_sec;
  for (auto& p : e.p_WA_W) p.setZero();
  return e;
}

StateEstimate ValidEstimate(double t_sec) {
  StateEstimate e = Blank(t_sec);
  e.heading_valid = e.articulation_valid = e.control_point_valid = true;
  return e;
}

TEST(Metrics, HandComputedSequence) {
  // Heading errors 1, 2, 3, 4 deg; articulation errors -2, 0, 0, 2 deg; East errors 0.01, 0.02,
  // 0.03, 0.06 m, North 0, Up -0.05 m. Hand-computed: heading mean 2.5, std sqrt(5/3), rms
  // sqrt(7.5), p50 2.5, p95 = 3 + 0.85 * (4 - 3) = 3.85, max 4.
  MetricsAccumulator acc({"proposed"});
  const std::array<double, 4> heading_err_deg = {1, 2, 3, 4};
  const std::array<double, 4> artic_err_deg = {-2, 0, 0, 2};
  const std::array<double, 4> east_err_m = {0.01, 0.02, 0.03, 0.06};
  for (int k = 0; k < 4; ++k) {
    TruthSample truth;
    truth.t_sec = 0.05 * k;
    truth.heading_rad = 0.7;
    truth.articulation_rad = -0.2;
    truth.p_WC_W = Eigen::Vector3d(100.0, -50.0, 20.0);
    StateEstimate e = ValidEstimate(truth.t_sec);
    e.heading_rad = truth.heading_rad + DegToRad(heading_err_deg[k]);
    e.articulation_rad = truth.articulation_rad + DegToRad(artic_err_deg[k]);
    e.p_WC_W = truth.p_WC_W + Eigen::Vector3d(east_err_m[k], 0.0, -0.05);
    acc.Add(truth, GnssEpoch{}, {e});
  }
  const Metrics m = acc.Finish();
  ASSERT_EQ(m.vs_truth.size(), 1u);
  EXPECT_TRUE(m.vs_reference.empty());
  const MethodMetrics& p = m.vs_truth[0];
  EXPECT_EQ(p.heading_deg.stats.count, 4u);
  EXPECT_NEAR(p.heading_deg.stats.mean, 2.5, 1e-9);
  EXPECT_NEAR(p.heading_deg.stats.std, std::sqrt(5.0 / 3.0), 1e-9);
  EXPECT_NEAR(p.heading_deg.stats.rms, std::sqrt(7.5), 1e-9);
  EXPECT_NEAR(p.heading_deg.stats.p50, 2.5, 1e-9);
  EXPECT_NEAR(p.heading_deg.stats.p95, 3.85, 1e-9);
  EXPECT_NEAR(p.heading_deg.stats.max_abs, 4.0, 1e-9);
  EXPECT_NEAR(p.heading_deg.p95_abs, 3.85, 1e-9);
  // |articulation error| = 2, 0, 0, 2: sorted 0, 0, 2, 2, p95 = 2 (signed: -2, 0, 0, 2 gives 0 + 0.85 * 2 = 1.7).
  EXPECT_NEAR(p.articulation_deg.p95_abs, 2.0, 1e-9);
  EXPECT_NEAR(p.articulation_deg.stats.p95, 1.7, 1e-9);
  EXPECT_NEAR(p.articulation_deg.stats.mean, 0.0, 1e-9);
  EXPECT_NEAR(p.articulation_deg.stats.rms, 2.0 / std::sqrt(2.0), 1e-9);  // sqrt(8 / 4)
  EXPECT_NEAR(p.articulation_deg.stats.max_abs, 2.0, 1e-9);
  EXPECT_NEAR(p.east_m.stats.mean, 0.03, 1e-12);
  EXPECT_NEAR(p.east_m.stats.std, std::sqrt((4 + 1 + 0 + 9) * 1e-4 / 3.0), 1e-12);
  EXPECT_NEAR(p.north_m.stats.rms, 0.0, 1e-12);
  EXPECT_NEAR(p.up_m.stats.mean, -0.05, 1e-12);
  EXPECT_NEAR(p.up_m.stats.std, 0.0, 1e-12);
  EXPECT_NEAR(p.horizontal_m.stats.mean, 0.03, 1e-12);
  EXPECT_NEAR(p.position_3d_m.stats.max_abs, std::hypot(0.06, 0.05), 1e-12);
  EXPECT_DOUBLE_EQ(p.heading_deg.availability_pct, 100.0);
}

TEST(Metrics, HeadingAndArticulationErrorsWrapAcrossPlusMinus180) {
  MetricsAccumulator acc({"m"});
  TruthSample truth;
  truth.heading_rad = DegToRad(179.9);
  truth.articulation_rad = DegToRad(-179.95);
  StateEstimate e = ValidEstimate(0.0);
  e.heading_rad = DegToRad(-179.9);       // 0.2 deg counter-clockwise of truth
  e.articulation_rad = DegToRad(179.95);  // 0.1 deg clockwise of truth
  acc.Add(truth, GnssEpoch{}, {e});
  const Metrics m = acc.Finish();
  EXPECT_NEAR(m.vs_truth[0].heading_deg.stats.mean, 0.2, 1e-9);
  EXPECT_NEAR(m.vs_truth[0].articulation_deg.stats.mean, -0.1, 1e-9);
}

TEST(Metrics, AvailabilityCountsOnlyValidQuantities) {
  // 10 epochs: heading valid on 7, articulation on 3, control point never. Invalid estimates
  // carry absurd values that must not leak into the statistics.
  MetricsAccumulator acc({"m"});
  for (int k = 0; k < 10; ++k) {
    TruthSample truth;
    truth.t_sec = k;
    StateEstimate e = Blank(k);
    e.heading_valid = k < 7;
    e.articulation_valid = k % 4 == 0;
    e.heading_rad = e.heading_valid ? DegToRad(1.0) : 3.0;
    e.articulation_rad = e.articulation_valid ? DegToRad(-0.5) : 3.0;
    e.p_WC_W = Eigen::Vector3d::Constant(1e9);
    acc.Add(truth, GnssEpoch{}, {e});
  }
  const MethodMetrics m = acc.Finish().vs_truth[0];
  EXPECT_EQ(m.heading_deg.stats.count, 7u);
  EXPECT_EQ(m.heading_deg.epochs, 10u);
  EXPECT_DOUBLE_EQ(m.heading_deg.availability_pct, 70.0);
  EXPECT_NEAR(m.heading_deg.stats.max_abs, 1.0, 1e-12);
  EXPECT_EQ(m.articulation_deg.stats.count, 3u);
  EXPECT_DOUBLE_EQ(m.articulation_deg.availability_pct, 30.0);
  EXPECT_NEAR(m.articulation_deg.stats.max_abs, 0.5, 1e-12);
  EXPECT_EQ(m.east_m.stats.count, 0u);
  EXPECT_DOUBLE_EQ(m.position_3d_m.availability_pct, 0.0);
  EXPECT_EQ(m.control_point_nees.count, 0u);
}

TEST(Metrics, FixRatesPerInputAndPooled) {
  MetricsAccumulator acc({});
  // CLAS antenna 1: fix, fix, float, none; antennas 2-4 always fix. Pair 1-3: float once.
  // RTK: antenna 4 single twice, others none.
  const std::array<FixStatus, 4> clas1 = {FixStatus::kFix, FixStatus::kFix, FixStatus::kFloat, FixStatus::kNone};
  for (int k = 0; k < 4; ++k) {
    GnssEpoch g;
    g.t_sec = k;
    for (auto& c : g.clas) c.status = FixStatus::kFix;
    g.clas[0].status = clas1[k];
    for (auto& b : g.moving_base) b.status = FixStatus::kFix;
    if (k == 1) g.moving_base[PairIndex(0, 2)].status = FixStatus::kFloat;
    if (k < 2) g.rtk[3].status = FixStatus::kSingle;
    TruthSample truth;
    truth.t_sec = k;
    acc.Add(truth, g, {});
  }
  const InputRates r = acc.Finish().inputs;
  EXPECT_EQ(r.clas[0].count, 4u);
  EXPECT_DOUBLE_EQ(r.clas[0].fix_pct, 50.0);
  EXPECT_DOUBLE_EQ(r.clas[0].float_pct, 25.0);
  EXPECT_DOUBLE_EQ(r.clas[0].none_pct, 25.0);
  EXPECT_DOUBLE_EQ(r.clas[1].fix_pct, 100.0);
  EXPECT_EQ(r.clas_all.count, 16u);
  EXPECT_DOUBLE_EQ(r.clas_all.fix_pct, 100.0 * 14.0 / 16.0);
  EXPECT_DOUBLE_EQ(r.moving_base[1].float_pct, 25.0);
  EXPECT_DOUBLE_EQ(r.moving_base[0].fix_pct, 100.0);
  EXPECT_DOUBLE_EQ(r.moving_base_all.float_pct, 100.0 / 24.0);
  EXPECT_DOUBLE_EQ(r.rtk[3].single_pct, 50.0);
  EXPECT_DOUBLE_EQ(r.rtk_all.none_pct, 100.0 * 14.0 / 16.0);
}

// Synthetic epochs whose errors are drawn with the true covariance, while the estimate reports
// the true covariance divided by `overconfidence^2` (1 = honest).
Metrics NeesRun(double overconfidence, int n) {
  RandomStream rng(42, "nees");
  const double sigma_heading_rad = 0.002, sigma_artic_rad = 0.003;
  Eigen::Matrix3d L;  // correlated control-point covariance P = L L^T
  L << 0.02, 0, 0, 0.01, 0.015, 0, -0.005, 0.002, 0.04;
  const Eigen::Matrix3d P = L * L.transpose();
  const double shrink = 1.0 / (overconfidence * overconfidence);
  MetricsAccumulator acc({"m"});
  for (int k = 0; k < n; ++k) {
    TruthSample truth;
    truth.t_sec = 0.05 * k;
    truth.heading_rad = rng.Uniform(-kPi, kPi);
    StateEstimate e = ValidEstimate(truth.t_sec);
    e.heading_rad = WrapToPi(truth.heading_rad + sigma_heading_rad * rng.Normal());
    e.articulation_rad = truth.articulation_rad + sigma_artic_rad * rng.Normal();
    const Eigen::Vector3d z(rng.Normal(), rng.Normal(), rng.Normal());
    e.p_WC_W = truth.p_WC_W + L * z;
    e.heading_var_rad2 = shrink * sigma_heading_rad * sigma_heading_rad;
    e.articulation_var_rad2 = shrink * sigma_artic_rad * sigma_artic_rad;
    e.cov_WC_W = shrink * P;
    acc.Add(truth, GnssEpoch{}, {e});
  }
  return acc.Finish();
}

TEST(Metrics, NeesOfHonestCovariancesIsNearTheDof) {
  const int n = 20000;
  const MethodMetrics m = NeesRun(1.0, n).vs_truth[0];
  // Mean of n chi-square(k) values has std sqrt(2k / n); allow 5 of those. The fraction inside
  // the 95% bound is binomial with std sqrt(0.95 * 0.05 / n) = 0.15 points; allow 5 of those.
  const double tol_inside_pct = 5.0 * 100.0 * std::sqrt(0.95 * 0.05 / n);
  EXPECT_EQ(m.heading_nees.count, static_cast<std::size_t>(n));
  EXPECT_NEAR(m.heading_nees.mean, 1.0, 5.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(m.articulation_nees.mean, 1.0, 5.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(m.control_point_nees.mean, 3.0, 5.0 * std::sqrt(6.0 / n));
  EXPECT_EQ(m.control_point_nees.dof, 3);
  EXPECT_NEAR(m.heading_nees.inside_95_pct, 95.0, tol_inside_pct);
  EXPECT_NEAR(m.control_point_nees.inside_95_pct, 95.0, tol_inside_pct);
}

TEST(Metrics, NeesOfTwiceOverconfidentCovariancesIsNearFourTimesTheDof) {
  const int n = 20000;
  const MethodMetrics m = NeesRun(2.0, n).vs_truth[0];
  // NEES scales by 4, so its sample mean's std scales by 4 as well.
  EXPECT_NEAR(m.heading_nees.mean, 4.0, 4.0 * 5.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(m.articulation_nees.mean, 4.0, 4.0 * 5.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(m.control_point_nees.mean, 12.0, 4.0 * 5.0 * std::sqrt(6.0 / n));
  // P(chi2(1) <= 3.84 / 4) = P(|z| <= 0.98) = 67.3%; P(chi2(3) <= 7.81 / 4 = 1.954) = 41.8%.
  EXPECT_NEAR(m.heading_nees.inside_95_pct, 67.3, 1.5);
  EXPECT_NEAR(m.control_point_nees.inside_95_pct, 41.8, 1.5);
}

TEST(Metrics, NonPositiveCovarianceIsCountedNotUsed) {
  MetricsAccumulator acc({"m"});
  StateEstimate e = ValidEstimate(0.0);
  e.heading_rad = 0.1;
  e.heading_var_rad2 = 0.0;
  e.cov_WC_W = Eigen::Matrix3d::Identity();
  e.cov_WC_W(2, 2) = -1.0;
  TruthSample truth;
  for (auto& p : truth.p_WA_W) p.setZero();
  acc.Add(truth, GnssEpoch{}, {e});
  const MethodMetrics m = acc.Finish().vs_truth[0];
  EXPECT_EQ(m.heading_nees.count, 0u);
  EXPECT_EQ(m.heading_nees.no_covariance, 1u);
  EXPECT_EQ(m.control_point_nees.no_covariance, 1u);
  EXPECT_EQ(m.heading_deg.stats.count, 1u);  // the error itself still counts
}

TEST(Metrics, ErrorsAgainstRtkReferenceFollowThePapersProcedure) {
  // Truth is never used for vs_reference: proposed is 0.1 deg and 2 cm East off the reference,
  // wherever truth is. Epoch 2: the reference has no heading, so that epoch is skipped.
  MetricsAccumulator acc({"clas_only", "rtk_reference", "proposed"});
  for (int k = 0; k < 3; ++k) {
    TruthSample truth;
    truth.t_sec = k;
    truth.heading_rad = 1.0;
    StateEstimate ref = ValidEstimate(k);
    ref.heading_rad = 0.5 + 0.1 * k;
    ref.heading_valid = k != 2;
    ref.p_WC_W = Eigen::Vector3d(10.0 * k, 3.0, 1.0);
    StateEstimate prop = ref;
    prop.heading_valid = true;
    prop.heading_rad = ref.heading_rad + DegToRad(0.1);
    prop.p_WC_W.x() += 0.02;
    StateEstimate clas = Blank(k);
    acc.Add(truth, GnssEpoch{}, {clas, ref, prop});
  }
  const Metrics m = acc.Finish();
  ASSERT_EQ(m.vs_reference.size(), 2u);
  EXPECT_EQ(m.vs_reference[0].method, "clas_only");
  EXPECT_EQ(m.vs_reference[1].method, "proposed");
  EXPECT_EQ(m.vs_reference[1].reference, "rtk_reference");
  const MethodMetrics& p = m.vs_reference[FindMethod(m.vs_reference, "proposed")];
  EXPECT_EQ(p.heading_deg.stats.count, 2u);
  EXPECT_NEAR(p.heading_deg.stats.rms, 0.1, 1e-9);
  EXPECT_NEAR(p.heading_deg.availability_pct, 200.0 / 3.0, 1e-9);
  EXPECT_NEAR(p.east_m.stats.mean, 0.02, 1e-12);
  EXPECT_NEAR(p.north_m.stats.max_abs, 0.0, 1e-12);
  EXPECT_EQ(p.heading_nees.count, 0u);
  EXPECT_EQ(m.vs_reference[0].heading_deg.stats.count, 0u);
  EXPECT_EQ(FindMethod(m.vs_reference, "rtk_reference"), -1);
}

TEST(Metrics, MisalignedEpochIsAnInputError) {
  MetricsAccumulator acc({"proposed"});
  TruthSample truth;
  truth.t_sec = 1.0;
  StateEstimate e = Blank(1.05);
  EXPECT_THROW(acc.Add(truth, GnssEpoch{}, {e}), InputError);
}

}  // namespace
}  // namespace adt::eval
