// Acceptance of the observation-level moving base on the committed 5-minute scenarios (real
// rnx2rtkp; minutes of machine time: LABELS slow).
#include <gtest/gtest.h>

#include <filesystem>

#include "bench/observation_source.h"
#include "bench/pipeline.h"
#include "core/stats.h"
#include "sim/truck/truck_simulation.h"
#include "test/support/test_files.h"

namespace adt::bench {
namespace {

gnss_obs::ObservationMovingBase Solve(const std::string& file, const std::string& dir) {
  const Scenario s = LoadScenarioFile(std::string(ADT_SOURCE_DIR) + "/scenarios/observation/" + file);
  std::vector<TruthSample> truths;
  sim::TruckSimulation truck(s.truck, s.terrain, s.route);
  const std::size_t epochs = static_cast<std::size_t>(std::floor(s.duration_sec * s.gnss.rate_hz + 1e-9)) + 1;
  for (std::size_t k = 0; k < epochs; ++k) {
    truck.AdvanceTo(k / s.gnss.rate_hz);
    truths.push_back(truck.Truth());
    truths.back().t_sec = k / s.gnss.rate_hz;
  }
  return ObservationMovingBaseOf(s, truths, adt::test::FreshTempDir(dir), 2);
}

TEST(ObservationAcceptance, OpenSkyFixesAlmostEverythingWithinMillimetres) {
  const gnss_obs::ObservationMovingBase mb = Solve("open_sky_figure8.yaml", "acc_open");
  std::printf("%s", mb.BriefReport().c_str());
  for (int m = 0; m < kNumPairs; ++m) {
    const gnss_obs::PairSummary& p = mb.pairs[m];
    EXPECT_GE(static_cast<double>(p.fix) / p.epochs, 0.98) << PairLabel(m);
    EXPECT_EQ(p.wrong_integer + p.wrong_stale, 0u) << PairLabel(m);
    const double e = ComputeStats(p.correct_fix_error_W[0]).rms, n = ComputeStats(p.correct_fix_error_W[1]).rms;
    EXPECT_LE(std::hypot(e, n), 0.005) << PairLabel(m);
    EXPECT_LE(ComputeStats(p.correct_fix_error_W[2]).rms, 0.010) << PairLabel(m);
    EXPECT_LE(Percentile(p.correct_fix_vs_oracle_m, 0.99), 0.007) << PairLabel(m);
  }
}

TEST(ObservationAcceptance, DegradedRunHasFloatAndBothKindsOfWrongFix) {
  const gnss_obs::ObservationMovingBase mb = Solve("degraded_figure8.yaml", "acc_degraded");
  std::printf("%s", mb.BriefReport().c_str());
  std::size_t integer = 0, stale = 0, floats = 0;
  for (int m = 0; m < kNumPairs; ++m) {
    integer += mb.pairs[m].wrong_integer;
    stale += mb.pairs[m].wrong_stale;
    floats += mb.pairs[m].float_;
  }
  EXPECT_GE(integer, 5u);
  EXPECT_GE(stale, 5u);
  EXPECT_GT(floats, 0u);
  // Every wrong fix is stamped with its kind and a span id.
  for (std::size_t k = 0; k < mb.errors.size(); ++k) {
    for (int m = 0; m < kNumPairs; ++m) {
      const InjectedError& e = mb.errors[k][m];
      if (!e.is_wrong_fix) continue;
      EXPECT_GE(e.fault_id, gnss_obs::kObservationFaultIdBase);
      EXPECT_TRUE(e.fault_kind == FaultKind::kPairWrongFix || e.fault_kind == FaultKind::kStaleBase);
      EXPECT_GT(e.fault.norm(), 0.02);
    }
  }
}

}  // namespace
}  // namespace adt::bench
