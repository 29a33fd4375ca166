// The closed loop through the bench's epoch loop (bench/pipeline.cc, control.feedback): truth is
// the open loop bit for bit, closing the loop is deterministic and changes the trajectory, a lost
// estimate triggers the safety reaction, and road metrics reach metrics.csv.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "bench/metric_keys.h"
#include "bench/pipeline.h"
#include "core/error.h"
#include "test/support/test_files.h"

namespace adt::bench {
namespace {

namespace fs = std::filesystem;

class ClosedLoopTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("adt_closed_loop_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  static Scenario Load(std::vector<std::string> overrides) {
    overrides.push_back("duration_sec=30");
    overrides.push_back("output.plots=false");
    return LoadScenarioFile(std::string(ADT_SOURCE_DIR) + "/scenarios/figure8.yaml", overrides);
  }
  RunResult Run(const Scenario& s, const std::string& name) {
    RunConfig config;
    config.out_dir = (dir_ / name).string();
    return RunScenario(s, config);
  }
  std::string Read(const std::string& run, const char* file) { return test::ReadFileText((dir_ / run / file).string()); }
  static double Metric(const RunResult& r, const std::string& key) {
    double v = std::numeric_limits<double>::quiet_NaN();
    EXPECT_TRUE(FindMetric(FlattenMetrics(r.metrics, &r.faults), key, &v)) << key;
    return v;
  }
  fs::path dir_;
};

// `control.feedback: truth` is the open loop: the same truth.csv and estimates.csv, byte for byte.
TEST_F(ClosedLoopTest, FeedbackTruthIsTheOpenLoopBitForBit) {
  Run(Load({}), "default");
  Run(Load({"control.feedback=truth", "control.latency_epochs=3", "control.on_degraded=stop"}), "truth");
  EXPECT_EQ(Read("default", "truth.csv"), Read("truth", "truth.csv"));
  EXPECT_EQ(Read("default", "estimates.csv"), Read("truth", "estimates.csv"));
}

// Closed on `proposed`: two runs are byte-identical, the trajectory differs from the open loop
// (the loop is really closed), the GNSS errors do not (the emulator is the open loop's), and the
// truck stays on the road: cross-track max within 0.25 m of the open loop's.
TEST_F(ClosedLoopTest, ClosedOnProposedIsDeterministicAndStaysNearTheOpenLoopTrack) {
  const RunResult open = Run(Load({}), "open");
  const RunResult a = Run(Load({"control.feedback=proposed"}), "a");
  Run(Load({"control.feedback=proposed"}), "b");
  EXPECT_EQ(Read("a", "truth.csv"), Read("b", "truth.csv"));
  EXPECT_EQ(Read("a", "estimates.csv"), Read("b", "estimates.csv"));
  EXPECT_NE(Read("a", "truth.csv"), Read("open", "truth.csv"));
  EXPECT_EQ(Read("a", "gnss_errors.csv").substr(0, 2000), Read("open", "gnss_errors.csv").substr(0, 2000));
  const double open_max = Metric(open, "road.front_xte_m.max");
  const double closed_max = Metric(a, "road.front_xte_m.max");
  EXPECT_GT(open_max, 0.0);
  EXPECT_LT(closed_max, open_max + 0.25);
  EXPECT_EQ(Metric(a, "road.outside_1m.time_sec"), 0.0);
  EXPECT_EQ(Metric(a, "road.reaction_events"), 0.0);
}

// All four CLAS antennas drop out for 5 s: clas_only has no estimate, the stop reaction brings
// the truck to a standstill in about reaction_sec, and it resumes afterwards.
TEST_F(ClosedLoopTest, ALostEstimateStopsTheTruckInTheReactionTime) {
  const RunResult r = Run(Load({"control.feedback=clas_only", "control.on_degraded=stop", "control.reaction_sec=1.5",
                                "gnss.faults.scheduled=[{kind: dropout, target: all, start_sec: 10, duration_sec: 5}]"}),
                          "stop");
  EXPECT_EQ(Metric(r, "road.reaction_events"), 1.0);
  EXPECT_EQ(Metric(r, "road.stops"), 1.0);
  // The limit ramps in 1.5 s; the truck's speed loop lags it by about 1 / speed_kp = 1 s.
  EXPECT_GT(Metric(r, "road.max_time_to_stop_sec"), 1.5);
  EXPECT_LT(Metric(r, "road.max_time_to_stop_sec"), 4.0);
  EXPECT_GT(Metric(r, "road.speed_loss_pct"), 10.0);
}

TEST_F(ClosedLoopTest, AnUnknownFeedbackMethodIsAnInputErrorNamingTheKey) {
  try {
    Load({"control.feedback=kalman"});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("control.feedback"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("kalman"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace adt::bench
