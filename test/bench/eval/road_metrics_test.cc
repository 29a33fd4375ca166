#include "bench/eval/road_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/angles.h"
#include "core/polyline.h"
#include "core/rng.h"

namespace adt::eval {
namespace {

std::vector<Eigen::Vector2d> Line(double length_m) {
  std::vector<Eigen::Vector2d> p;
  for (int i = 0; i <= static_cast<int>(length_m * 10); ++i) p.emplace_back(0.1 * i, 0.0);
  return p;
}

std::vector<Eigen::Vector2d> Circle(double r) {  // CCW, centre (0, r), starting at the origin
  std::vector<Eigen::Vector2d> p;
  const int n = static_cast<int>(2 * kPi * r / 0.1);
  for (int i = 0; i < n; ++i) {
    const double a = -kPi / 2 + 2 * kPi * i / n;
    p.emplace_back(r * std::cos(a), r + r * std::sin(a));
  }
  return p;
}

TEST(RoadMetricsTest, SignedCrossTrackIsLeftPositiveOnLinesAndCircles) {
  const auto line = Line(100.0);
  int hint = 0;
  EXPECT_NEAR(SignedCrossTrack(line, false, {50.0, 0.7}, &hint), 0.7, 1e-12);
  EXPECT_NEAR(SignedCrossTrack(line, false, {50.0, -0.3}, &hint), -0.3, 1e-12);
  // Far from the hint: the global search still finds the nearest segment.
  hint = 0;
  EXPECT_NEAR(SignedCrossTrack(line, false, {90.0, 2.0}, &hint), 2.0, 1e-12);
  EXPECT_NEAR(hint, 900, 1);
  // A CCW circle has its inside on the left: 0.5 m outside is -0.5 (to a chord's sagitta).
  const auto circle = Circle(20.0);
  hint = 0;
  const double a = 0.3;
  const Eigen::Vector2d outside(20.5 * std::cos(a), 20.0 + 20.5 * std::sin(a));
  EXPECT_NEAR(SignedCrossTrack(circle, true, outside, &hint), -0.5, 1e-4);
}

// The skip bound (max_segment_m) only saves work: on a figure-8 with uneven spacing, points
// walked along it with random offsets (some far off, so the whole-path search runs too) get
// bit-identical answers and hints with and without it.
TEST(RoadMetricsTest, SignedCrossTrackSkipBoundGivesTheSameAnswers) {
  // Two 20 m lobes through the origin (left lobe CCW, right lobe CW): the path crosses itself.
  std::vector<Eigen::Vector2d> pts = Circle(20.0);
  for (const auto& q : Circle(20.0)) pts.emplace_back(q.x(), -q.y());
  RandomStream rng(7, "road_metrics_test/skip");
  for (auto& q : pts) q += Eigen::Vector2d(rng.Uniform(-0.03, 0.03), rng.Uniform(-0.03, 0.03));
  const double step_m = MaxSegmentLength(pts, true);
  int hint_plain = 0, hint_skip = 0;
  for (int k = 0; k < 4000; ++k) {
    const Eigen::Vector2d& on = pts[(k * 7) % pts.size()];
    const double spread = k % 50 == 0 ? 30.0 : 1.5;
    const Eigen::Vector2d p = on + Eigen::Vector2d(rng.Uniform(-spread, spread), rng.Uniform(-spread, spread));
    const double plain = SignedCrossTrack(pts, true, p, &hint_plain);
    const double skip = SignedCrossTrack(pts, true, p, &hint_skip, step_m);
    ASSERT_EQ(plain, skip) << "point " << k;
    ASSERT_EQ(hint_plain, hint_skip) << "point " << k;
  }
  // An open path too.
  const auto line = Line(100.0);
  hint_plain = hint_skip = 0;
  for (int k = 0; k < 500; ++k) {
    const Eigen::Vector2d p(rng.Uniform(-5.0, 105.0), rng.Uniform(-3.0, 3.0));
    ASSERT_EQ(SignedCrossTrack(line, false, p, &hint_plain), SignedCrossTrack(line, false, p, &hint_skip, 0.1));
    ASSERT_EQ(hint_plain, hint_skip);
  }
}

TruthSample Parallel(double t_sec, double x_front, double y, double l_f, double l_r) {
  TruthSample t;
  t.t_sec = t_sec;
  t.X_WF = Eigen::Isometry3d::Identity();
  t.X_WF.translation() = Eigen::Vector3d(x_front - l_f, y, 1.2);
  t.X_WR = t.X_WF;
  t.p_WC_W = t.X_WF.translation();
  t.speed_mps = 2.0;
  return t;
}

// A straight drive 1.5 m left of the route for 10 s at 2 m/s: cross-track 1.5 everywhere, outside
// the 1 m corridor the whole time (one excursion, 20 m), inside the 2 m one.
TEST(RoadMetricsTest, ParallelOffsetGivesItsCrossTrackAndCorridorTimes) {
  const double l_f = 3.4, l_r = 3.45;
  RoadMetricsOptions options;
  options.corridor_half_widths_m = {1.0, 2.0, 0.5};
  RoadMetricsAccumulator acc(Line(200.0), false, options, l_f, l_r, 2.5);
  for (int k = 0; k <= 200; ++k) {
    RoadSample s;
    s.peak_rate_demand_rad_per_sec = k == 50 ? DegToRad(12.0) : 0.0;
    acc.Add(Parallel(0.05 * k, 20.0 + 0.1 * k, 1.5, l_f, l_r), s);
  }
  const RoadMetrics m = acc.Finish();
  EXPECT_EQ(m.epochs, 201u);
  EXPECT_NEAR(m.front.rms_m, 1.5, 1e-9);
  EXPECT_NEAR(m.rear.max_abs_m, 1.5, 1e-9);
  EXPECT_NEAR(m.front.p95_abs_m, 1.5, 1e-9);
  EXPECT_NEAR(m.corridors[0].time_outside_sec, 10.0, 1e-9);
  EXPECT_NEAR(m.corridors[0].distance_outside_m, 20.0, 1e-9);
  EXPECT_EQ(m.corridors[0].excursions, 1);
  EXPECT_EQ(m.corridors[1].time_outside_sec, 0.0);
  EXPECT_EQ(m.corridors[1].excursions, 0);
  EXPECT_NEAR(m.distance_m, 20.0, 1e-9);
  EXPECT_NEAR(m.peak_articulation_rate_demand_deg_per_sec, 12.0, 1e-9);
  EXPECT_NEAR(m.speed_loss_pct, 100.0 * (1.0 - 2.0 / 2.5), 1e-9);
  // Flat keys carry no dots inside a level: 0.5 m is outside_0p5m.
  bool found = false;
  for (const auto& [key, v] : RoadMetricKeys(m)) {
    if (key == "outside_0p5m.time_sec") found = true;
    EXPECT_LE(std::count(key.begin(), key.end(), '.'), 1) << key;
  }
  EXPECT_TRUE(found);
}

// A stop the reaction caused: counted once, with the time from the reaction's start.
TEST(RoadMetricsTest, StopsAreCountedWhenTheReactionBringsTheTruckToAStandstill) {
  RoadMetricsAccumulator acc(Line(200.0), false, {}, 3.4, 3.45, 2.0);
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.1 * k;
    TruthSample truth = Parallel(t, 20.0 + 0.1 * k, 0.0, 3.4, 3.45);
    RoadSample s;
    s.reacting = t >= 3.0;
    s.reaction_events = t >= 3.0 ? 1 : 0;
    truth.speed_mps = t < 3.0 ? 2.0 : std::max(0.0, 2.0 - (t - 3.0));  // standing from t = 5 s
    acc.Add(truth, s);
  }
  const RoadMetrics m = acc.Finish();
  EXPECT_EQ(m.stops, 1);
  EXPECT_EQ(m.reaction_events, 1);
  EXPECT_NEAR(m.max_time_to_stop_sec, 2.0, 0.1 + 1e-9);
}

TEST(RoadMetricsTest, OptionsRejectNonPositiveHalfWidths) {
  RoadMetricsOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.corridor_half_widths_m = {2.0, 0.0};
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("corridor_half_widths_m"), std::string::npos);
}

}  // namespace
}  // namespace adt::eval
