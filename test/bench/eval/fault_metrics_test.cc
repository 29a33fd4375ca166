// FaultMetricsAccumulator on a hand-built sequence whose answers follow by counting: spans read from
// the stamped fault ids (a pair, a common CLAS jump, one antenna over three pairs, a latency),
// detection and its delay, excluded time, peak and RMS errors while faulty, false-flag and
// false-reject rates on clean epochs (never an epoch under any fault, dropouts included), and the
// metric keys.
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
  // 16 epochs at 1 Hz; a constant datum offset on every CLAS fault part (not a fault: no id).
  //   t = 3..6   pair 1-3 (index 1) wrong fix, id 1
  //   t = 9, 10  common CLAS jump, id 2
  //   t = 12, 13 antenna 2 wrong fix on pairs 1-2, 2-3, 2-4, id 3
  //   t = 14     latency on CLAS 4, id 4
  //   t = 15     dropout of pair 3-4, id 5 (no span, not clean)
  // Method "a" rejects 1-3 at t = 4, 5, down-weights it at 6, down-weights pair 2-4 at t = 13 and
  // CLAS 2 at the clean epoch t = 1. Method "b" never reacts; its heading error is 1 deg while 1-3
  // is wrong.
  FaultMetricsAccumulator acc({"a", "b"});
  for (int k = 0; k < 16; ++k) {
    const double t = k;
    TruthSample truth;
    truth.t_sec = t;
    GnssEpoch gnss;
    GnssErrorTruth err;
    for (auto& c : err.clas) c.fault = Eigen::Vector3d(0.5, 0, 0);
    const bool wrong = k >= 3 && k <= 6;
    if (wrong) {
      err.moving_base[1].is_wrong_fix = true;
      err.moving_base[1].fault = Eigen::Vector3d(0.1903, 0, 0);
      err.moving_base[1].fault_id = 1;
      err.moving_base[1].fault_kind = FaultKind::kPairWrongFix;
    }
    if (k == 9 || k == 10) {
      for (auto& c : err.clas) {
        c.fault += Eigen::Vector3d(0, 0.5, 0);
        c.fault_id = 2;
        c.fault_kind = FaultKind::kClasJumpCommon;
      }
    }
    if (k == 12 || k == 13) {
      for (int m : {0, 3, 4}) {
        err.moving_base[m].fault_id = 3;
        err.moving_base[m].fault_kind = FaultKind::kAntennaWrongFix;
      }
    }
    if (k == 14) {
      err.clas[3].fault_id = 4;
      err.clas[3].fault_kind = FaultKind::kLatency;
    }
    if (k == 15) {
      err.moving_base[5].fault_id = 5;
      err.moving_base[5].fault_kind = FaultKind::kDropout;
    }
    StateEstimate a = Estimate(t, wrong ? 0.05 : 0.0);
    StateEstimate b = Estimate(t, wrong ? 1.0 : 0.0);
    if (k == 4 || k == 5) a.moving_base_verdict[1] = FactorVerdict::kRejected;
    if (k == 6) a.moving_base_verdict[1] = FactorVerdict::kDownWeighted;
    if (k == 13) a.moving_base_verdict[4] = FactorVerdict::kDownWeighted;
    if (k == 1) a.clas_verdict[1] = FactorVerdict::kDownWeighted;
    acc.Add(truth, gnss, err, {a, b});
  }
  const FaultMetrics f = acc.Finish();
  ASSERT_EQ(f.spans.size(), 4u);
  EXPECT_EQ(f.spans[0].label, "pair_1-3");
  EXPECT_EQ(f.spans[0].fault_id, 1u);
  EXPECT_EQ(f.spans[0].epochs, 4u);
  EXPECT_DOUBLE_EQ(f.spans[0].start_sec, 3.0);
  EXPECT_DOUBLE_EQ(f.spans[0].end_sec, 6.0);
  EXPECT_NEAR(f.spans[0].size_m, 0.1903, 1e-12);
  EXPECT_EQ(f.spans[1].label, "clas_common");
  EXPECT_EQ(f.spans[1].epochs, 2u);
  EXPECT_EQ(f.spans[2].label, "antenna_2");
  EXPECT_EQ(f.spans[2].kind, FaultKind::kAntennaWrongFix);
  EXPECT_TRUE(f.spans[2].pairs[0] && f.spans[2].pairs[3] && f.spans[2].pairs[4] && !f.spans[2].pairs[1]);
  EXPECT_EQ(f.spans[3].label, "latency_4");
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
  EXPECT_TRUE(f.responses[2][0].detected);   // a flags one of antenna 2's pairs
  EXPECT_DOUBLE_EQ(f.responses[2][0].time_to_detection_sec, 1.0);
  EXPECT_FALSE(f.responses[3][0].detected);

  // Clean epochs: t = 0, 1, 2, 7, 8, 11 (the datum offset is no fault; the dropout epoch is not
  // clean), each with 4 CLAS + 6 baselines present (RTK absent).
  const MethodFaultSummary& sa = f.summary[0];
  EXPECT_EQ(sa.clean.epochs, 6u);
  EXPECT_EQ(sa.clean.factors, 60u);
  EXPECT_EQ(sa.clean.flagged, 1u);
  EXPECT_EQ(sa.clean.rejected, 0u);
  EXPECT_NEAR(sa.clean.false_flag_pct, 100.0 / 60.0, 1e-12);
  EXPECT_DOUBLE_EQ(sa.detected_pct, 50.0);
  // Rejected epochs 2 over 9 faulty span-epochs (4 + 2 + 2 + 1).
  EXPECT_NEAR(sa.excluded_pct, 100.0 * 2.0 / 9.0, 1e-12);
  // b's pooled heading RMS over the 9 faulty epochs with a span: sqrt(4 * 1 / 9).
  EXPECT_NEAR(f.summary[1].heading_deg.rms, std::sqrt(4.0 / 9.0), 1e-12);

  std::vector<std::pair<std::string, double>> flat;
  AppendFaultMetricKeys(f, &flat);
  EXPECT_DOUBLE_EQ(Find(flat, "faults.spans"), 4.0);
  EXPECT_DOUBLE_EQ(Find(flat, "faults.a.pair_1-3.detected_pct"), 100.0);
  EXPECT_DOUBLE_EQ(Find(flat, "faults.a.pair_1-3.time_to_detection_sec"), 1.0);
  EXPECT_DOUBLE_EQ(Find(flat, "faults.b.pair_1-3.detected_pct"), 0.0);
  EXPECT_DOUBLE_EQ(Find(flat, "faults.b.pair_1-3.heading_deg.max"), 1.0);
  EXPECT_DOUBLE_EQ(Find(flat, "faults.a.clas_common.detected_pct"), 0.0);
  EXPECT_DOUBLE_EQ(Find(flat, "faults.a.antenna_2.detected_pct"), 100.0);
  EXPECT_NE(FaultMetricsJson(f).find("\"faults.a.detected_pct\": 50"), std::string::npos);
}

// Epochs under stuck, latency or dropout outputs (and a wrong-fix flag without an id) are never
// clean, even when no method could notice them.
TEST(FaultMetricsTest, EpochsUnderAnyFaultAreNeverClean) {
  FaultMetricsAccumulator acc({"a"});
  const std::array<FaultKind, 4> kinds = {FaultKind::kStuck, FaultKind::kLatency, FaultKind::kDropout,
                                          FaultKind::kStaleBase};
  for (int k = 0; k < 10; ++k) {
    TruthSample truth;
    truth.t_sec = k;
    GnssErrorTruth err;
    if (k < 4) {
      InjectedError& e = kinds[k] == FaultKind::kStaleBase ? err.moving_base[2] : err.clas[k];
      e.fault_id = static_cast<std::uint32_t>(k + 1);
      e.fault_kind = kinds[k];
    } else if (k == 4) {
      err.rtk[0].fault_id = 9;  // a dropout stamped on reference RTK only
      err.rtk[0].fault_kind = FaultKind::kDropout;
    } else if (k == 5) {
      err.moving_base[0].is_wrong_fix = true;
    }
    acc.Add(truth, GnssEpoch{}, err, {Estimate(k, 0.0)});
  }
  const FaultMetrics f = acc.Finish();
  EXPECT_EQ(f.summary[0].clean.epochs, 4u);  // t = 6..9
  ASSERT_EQ(f.spans.size(), 3u);             // stuck, latency, stale base (dropouts make none)
  EXPECT_EQ(f.spans[0].label, "stuck_1");
  EXPECT_EQ(f.spans[1].label, "latency_2");
  EXPECT_EQ(f.spans[2].label, "stale_base_1");
}

}  // namespace
}  // namespace adt::eval
