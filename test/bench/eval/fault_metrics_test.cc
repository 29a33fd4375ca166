// FaultMetricsAccumulator on a hand-built sequence whose answers follow by counting: spans from
// is_wrong_fix and from a common CLAS jump, detection and its delay, excluded time, peak and RMS
// errors while faulty, false-flag and false-reject rates on clean epochs, and the metric keys.
#include "bench/eval/fault_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/angles.h"

namespace adt::eval {
namespace {

double Find(const std::vector<std::pair<std::string, double>>& flat, const std::string& key) {
  for (const auto& [k, v] : flat) {
    if (k == key) return v;
  }
  ADD_FAILURE() << "missing key " << key;
  return std::nan("");
}

StateEstimate Estimate(double t, double heading_error_deg) {
  StateEstimate e;
  e.t_sec = t;
  e.heading_valid = e.articulation_valid = e.control_point_valid = true;
  e.heading_rad = DegToRad(heading_error_deg);
  e.articulation_rad = 0.0;
  e.p_WC_W = Eigen::Vector3d(0.0, 0.0, 0.0);
  e.clas_verdict.fill(FactorVerdict::kUsed);
  e.moving_base_verdict.fill(FactorVerdict::kUsed);
  return e;
}

TEST(FaultMetricsTest, HandBuiltSequence) {
  // 12 epochs at 1 Hz. Pair 1-3 (index 1) wrong at t = 3..6; common CLAS jump at t = 9..10.
  // Method "a" rejects 1-3 at t = 4, 5 and down-weights it at 6, and down-weights CLAS 2 at the
  // clean epoch t = 1. Method "b" never reacts; its heading error is 1 deg while 1-3 is wrong.
  FaultMetricsAccumulator acc({"a", "b"});
  for (int k = 0; k < 12; ++k) {
    const double t = k;
    TruthSample truth;
    truth.t_sec = t;
    GnssEpoch gnss;
    GnssErrorTruth err;
    const bool wrong = k >= 3 && k <= 6;
    err.moving_base[1].is_wrong_fix = wrong;
    if (wrong) err.moving_base[1].fault = Eigen::Vector3d(0.1903, 0, 0);
    if (k == 9 || k == 10) {
      for (auto& c : err.clas) c.fault = Eigen::Vector3d(0, 0.5, 0);
    }
    StateEstimate a = Estimate(t, wrong ? 0.05 : 0.0);
    StateEstimate b = Estimate(t, wrong ? 1.0 : 0.0);
    if (k == 4 || k == 5) a.moving_base_verdict[1] = FactorVerdict::kRejected;
    if (k == 6) a.moving_base_verdict[1] = FactorVerdict::kDownWeighted;
    if (k == 1) a.clas_verdict[1] = FactorVerdict::kDownWeighted;
    acc.Add(truth, gnss, err, {a, b});
  }
  const FaultMetrics f = acc.Finish();
  ASSERT_EQ(f.spans.size(), 2u);
  EXPECT_EQ(f.spans[0].label, "pair_1-3");
  EXPECT_EQ(f.spans[0].epochs, 4u);
  EXPECT_DOUBLE_EQ(f.spans[0].start_sec, 3.0);
  EXPECT_DOUBLE_EQ(f.spans[0].end_sec, 6.0);
  EXPECT_NEAR(f.spans[0].size_m, 0.1903, 1e-12);
  EXPECT_EQ(f.spans[1].label, "clas_common");
  EXPECT_EQ(f.spans[1].epochs, 2u);
  EXPECT_DOUBLE_EQ(f.epoch_interval_sec, 1.0);

  const FaultResponse& ra = f.responses[0][0];
  EXPECT_TRUE(ra.detected);
  EXPECT_DOUBLE_EQ(ra.time_to_detection_sec, 1.0);
  EXPECT_EQ(ra.flagged_epochs, 3u);
  EXPECT_EQ(ra.rejected_epochs, 2u);
  EXPECT_DOUBLE_EQ(ra.excluded_sec, 2.0);
  EXPECT_NEAR(ra.heading_deg.max_abs, 0.05, 1e-12);
  const FaultResponse& rb = f.responses[0][1];
  EXPECT_FALSE(rb.detected);
  EXPECT_DOUBLE_EQ(rb.time_to_detection_sec, -1.0);
  EXPECT_NEAR(rb.heading_deg.rms, 1.0, 1e-12);
  EXPECT_FALSE(f.responses[1][0].detected);  // nobody flags the common jump

  // Clean epochs: 12 - 4 - 2 = 6, each with 4 CLAS + 6 baselines present (RTK absent).
  const MethodFaultSummary& sa = f.summary[0];
  EXPECT_EQ(sa.clean.epochs, 6u);
  EXPECT_EQ(sa.clean.factors, 60u);
  EXPECT_EQ(sa.clean.flagged, 1u);
  EXPECT_EQ(sa.clean.rejected, 0u);
  EXPECT_NEAR(sa.clean.false_flag_pct, 100.0 / 60.0, 1e-12);
  EXPECT_DOUBLE_EQ(sa.detected_pct, 50.0);
  // Rejected epochs 2 over 6 faulty span-epochs (4 + 2).
  EXPECT_NEAR(sa.excluded_pct, 100.0 * 2.0 / 6.0, 1e-12);
  // b's pooled heading RMS over the 6 faulty epochs: sqrt(4 * 1 / 6).
  EXPECT_NEAR(f.summary[1].heading_deg.rms, std::sqrt(4.0 / 6.0), 1e-12);

  std::vector<std::pair<std::string, double>> flat;
  AppendFaultMetricKeys(f, &flat);
  EXPECT_DOUBLE_EQ(Find(flat, "faults.spans"), 2.0);
  EXPECT_DOUBLE_EQ(Find(flat, "faults.a.pair_1-3.detected_pct"), 100.0);
  EXPECT_DOUBLE_EQ(Find(flat, "faults.a.pair_1-3.time_to_detection_sec"), 1.0);
  EXPECT_DOUBLE_EQ(Find(flat, "faults.b.pair_1-3.detected_pct"), 0.0);
  EXPECT_DOUBLE_EQ(Find(flat, "faults.b.pair_1-3.heading_deg.max"), 1.0);
  EXPECT_DOUBLE_EQ(Find(flat, "faults.a.clas_common.detected_pct"), 0.0);
  EXPECT_NE(FaultMetricsJson(f).find("\"faults.a.detected_pct\": 50"), std::string::npos);
}

}  // namespace
}  // namespace adt::eval
