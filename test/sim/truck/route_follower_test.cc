#include "sim/truck/route_follower.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/angles.h"
#include "core/rng.h"

namespace adt::sim {
namespace {

RouteOptions Straight() {
  RouteOptions r;
  r.kind = RouteKind::kStraight;
  r.straight_length_m = 200.0;
  r.speed_mps = 3.0;
  return r;
}

// On the path, aligned: no steering. Offset to the left: pure pursuit's closed form, a right
// turn of curvature 2 y / d^2 to the lookahead point, through ArticulationForCurvature.
TEST(RouteFollowerTest, PurePursuitMatchesItsClosedFormOnAStraight) {
  const RouteOptions route = Straight();
  const GeometryOptions g;
  RouteFollower follower(BuildReferencePath(route), route, g, DegToRad(45.0));
  FollowerPose pose;
  pose.p_WF_W = {50.0, 0.0};
  FollowerCommand on_path = follower.Update(pose);
  EXPECT_NEAR(on_path.articulation_rad, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(on_path.speed_mps, 3.0);

  RouteFollower offset(BuildReferencePath(route), route, g, DegToRad(45.0));
  pose.p_WF_W = {20.0, 1.0};  // 1 m left of the path, heading east (within the local search)
  const FollowerCommand cmd = offset.Update(pose);
  // Nearest vertex (20, 0); lookahead 6 m along the path: target (26, 0), d = (6, -1).
  const double curvature = 2.0 * -1.0 / (36.0 + 1.0);
  EXPECT_NEAR(cmd.articulation_rad, ArticulationForCurvature(curvature, g.l_f_m, g.l_r_m), 1e-9);
  EXPECT_LT(cmd.articulation_rad, 0.0);
}

TEST(RouteFollowerTest, ArticulationCommandIsClampedAndOpenRouteSlowsBeforeItsEnd) {
  const RouteOptions route = Straight();
  RouteFollower follower(BuildReferencePath(route), route, GeometryOptions{}, DegToRad(10.0));
  FollowerPose pose;
  pose.p_WF_W = {0.0, 0.0};
  pose.heading_rad = DegToRad(90.0);  // facing north, the path runs east: a hard right
  EXPECT_NEAR(follower.Update(pose).articulation_rad, -DegToRad(10.0), 1e-12);

  RouteFollower near_end(BuildReferencePath(route), route, GeometryOptions{}, DegToRad(45.0));
  pose.heading_rad = 0.0;
  for (double x = 0.0; x <= 198.0; x += 1.0) {  // walk along so the local search keeps up
    pose.p_WF_W = {x, 0.0};
    near_end.Update(pose);
  }
  pose.p_WF_W = {198.0, 0.0};
  // v = sqrt(2 a (remaining - 0.5)) with remaining 2 m and a = stop_decel_mps2 = 0.5.
  EXPECT_NEAR(near_end.Update(pose).speed_mps, std::sqrt(2.0 * 0.5 * 1.5), 1e-6);
}

// The plain scan of the window [last - 20, last + 300] (first of equal distances): what the
// follower's nearest-point search, which skips points too far to be nearer, must return.
int PlainWindowNearest(const ReferencePath& path, int last, const Eigen::Vector2d& p) {
  const auto& pts = path.points_W;
  const int n = static_cast<int>(pts.size());
  int best = last;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (int di = -20; di <= 300; ++di) {
    int i = last + di;
    if (path.closed) {
      i = ((i % n) + n) % n;
    } else if (i < 0 || i >= n) {
      continue;
    }
    const double d2 = (pts[i] - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = i;
    }
  }
  return best;
}

void ExpectPlainWindowNearest(const ReferencePath& path, const RouteOptions& route, double spread_m,
                              std::uint64_t seed) {
  RouteFollower follower(path, route, GeometryOptions{}, DegToRad(45.0));
  const int n = static_cast<int>(path.points_W.size());
  RandomStream rng(seed, "route_follower_test/nearest");
  int last = 0;
  for (int k = 0; k < 3 * n; ++k) {
    const double spread = k % 97 == 0 ? 6.0 : spread_m;
    FollowerPose pose;
    pose.p_WF_W = path.points_W[(k / 2) % n] + Eigen::Vector2d(rng.Uniform(-spread, spread), rng.Uniform(-spread, spread));
    const int expected = PlainWindowNearest(path, last, pose.p_WF_W);
    follower.Update(pose);
    ASSERT_EQ(follower.nearest_index(), expected) << "pose " << k;
    last = expected;
  }
}

// Along noisy drives the follower's nearest index is the plain window scan's: on the figure-8
// (closed, crossing itself) and on a tight open serpentine whose legs 0.6 m apart bring the path
// back near the truck many times inside one window (where a wrong skip would miss a nearer leg).
TEST(RouteFollowerTest, NearestPointSearchMatchesThePlainWindowScan) {
  RouteOptions route;
  route.kind = RouteKind::kFigure8;
  route.figure8_lobe_radius_m = 20.0;
  ExpectPlainWindowNearest(BuildReferencePath(route), route, 0.8, 11);

  ReferencePath serpentine;
  for (int leg = 0; leg < 20; ++leg) {
    const double y = 0.6 * leg;
    for (int i = 0; i < 40; ++i) {
      const double x = 0.1 * (leg % 2 == 0 ? i : 39 - i);
      serpentine.points_W.emplace_back(x, y);
    }
    // Hairpin to the next leg: a half circle of radius 0.3 m in 9 points (spacing ~0.1 m).
    const double cx = leg % 2 == 0 ? 3.9 : 0.0, dir = leg % 2 == 0 ? 1.0 : -1.0;
    for (int j = 1; j < 10; ++j) {
      const double a = -kPi / 2 + kPi * j / 10.0;
      serpentine.points_W.emplace_back(cx + dir * 0.3 * std::cos(a), y + 0.3 + 0.3 * std::sin(a));
    }
  }
  serpentine.closed = false;
  RouteOptions straight = Straight();
  ExpectPlainWindowNearest(serpentine, straight, 0.8, 12);
}

// Flat ground, integral empty: accel = clamp(kp * error) and force = m (accel + rr g).
TEST(SpeedControllerTest, OutputMatchesThePiClosedFormAndAntiWindupHoldsTheIntegral) {
  TruckOptions truck;
  const double m = 30000.0;
  SpeedController pi(truck, m);
  const double g = truck.physics.gravity_mps2;
  const SpeedControlOutput a = pi.Update({3.0, 2.5, 0.0, 0.01});  // error 0.5: within the limit
  EXPECT_NEAR(a.force_n, m * (truck.drive.speed_kp_per_sec * 0.5 + truck.tyre.rolling_resistance * g), 1e-6);
  EXPECT_DOUBLE_EQ(a.drive_force_n, a.force_n);
  EXPECT_EQ(a.brake_coefficient, 0.0);
  // Second step: the integral holds 0.5 * 0.01.
  const SpeedControlOutput b = pi.Update({3.0, 2.5, 0.0, 0.01});
  EXPECT_NEAR(b.force_n - a.force_n, m * truck.drive.speed_ki_per_sec2 * 0.005, 1e-6);
  // Saturated (error 5 m/s): accel clamps at max_accel and the integral stops growing.
  SpeedController sat(truck, m);
  const SpeedControlOutput s1 = sat.Update({5.0, 0.0, 0.0, 0.01});
  const SpeedControlOutput s2 = sat.Update({5.0, 0.0, 0.0, 0.01});
  EXPECT_NEAR(s1.force_n, m * (truck.drive.max_accel_mps2 + truck.tyre.rolling_resistance * g), 1e-6);
  EXPECT_DOUBLE_EQ(s1.force_n, s2.force_n);
  // Too fast: brakes, as a fraction of the full brake coefficient.
  SpeedController brake(truck, m);
  const SpeedControlOutput br = brake.Update({0.0, 0.5, 0.0, 0.01});
  const double force = m * (-0.5 + truck.tyre.rolling_resistance * g);
  EXPECT_NEAR(br.brake_coefficient, -force / (m * g), 1e-12);
  EXPECT_EQ(br.drive_force_n, 0.0);
  EXPECT_NEAR(brake.Park().brake_coefficient, brake.MaxBrakeCoefficient(), 0.0);
}

StateEstimate GoodEstimate(double t_sec, const Eigen::Vector3d& p_WC_W, double heading_rad, double articulation_rad) {
  StateEstimate e;
  e.t_sec = t_sec;
  e.heading_valid = e.articulation_valid = e.control_point_valid = true;
  e.p_WC_W = p_WC_W;
  e.heading_rad = heading_rad;
  e.articulation_rad = articulation_rad;
  return e;
}

// Propagated with a constant speed and zero articulation rate, the pose moves on the circle of
// the steady-turn curvature (route.h): after 2 s at 3 m/s the front axle is where the closed
// form puts it (midpoint integration at 5 ms: well below 1 mm).
TEST(EstimateFeedbackTest, PropagationFollowsTheSteadyTurnCircle) {
  const GeometryOptions g;
  ClosedLoopOptions options;
  EstimateFeedback fb(options, g, 3.0);
  const double gamma = DegToRad(15.0);
  fb.Deliver(GoodEstimate(0.0, Eigen::Vector3d(-g.l_f_m, 0.0, 1.2), 0.0, gamma));  // front axle at the origin
  ASSERT_TRUE(fb.status().have_estimate);
  EXPECT_NEAR(fb.pose().p_WF_W.norm(), 0.0, 1e-12);
  for (int k = 0; k < 400; ++k) fb.Advance(0.005, 3.0, 0.0);
  const double kappa = CurvatureForArticulation(gamma, g.l_f_m, g.l_r_m);
  const double arc = 3.0 * 2.0;
  const Eigen::Vector2d expected(std::sin(kappa * arc) / kappa, (1.0 - std::cos(kappa * arc)) / kappa);
  EXPECT_NEAR((fb.pose().p_WF_W - expected).norm(), 0.0, 1e-3);
  EXPECT_NEAR(fb.pose().heading_rad, kappa * arc, 1e-6);
  EXPECT_NEAR(fb.status().pose_age_sec, 2.0, 1e-9);

  // Without propagation the pose is held.
  options.propagate = false;
  EstimateFeedback held(options, g, 3.0);
  held.Deliver(GoodEstimate(0.0, Eigen::Vector3d(-g.l_f_m, 0.0, 1.2), 0.0, gamma));
  for (int k = 0; k < 400; ++k) held.Advance(0.005, 3.0, 0.0);
  EXPECT_NEAR(held.pose().p_WF_W.norm(), 0.0, 1e-12);
}

// A late estimate (latency) is brought to now by replaying the commands applied since its time:
// the same pose as if it had arrived on time and been propagated.
TEST(EstimateFeedbackTest, ALateEstimateIsReplayedToTheCurrentTime) {
  const GeometryOptions g;
  EstimateFeedback on_time({}, g, 3.0), late({}, g, 3.0);
  const StateEstimate e = GoodEstimate(0.1, Eigen::Vector3d(1.0, 2.0, 1.2), 0.3, 0.1);
  auto command = [](int k) { return std::pair(2.0 + 0.01 * k, 0.05 * std::sin(0.1 * k)); };
  for (int k = 0; k < 20; ++k) {  // 0 .. 0.1 s
    on_time.Advance(0.005, command(k).first, command(k).second);
    late.Advance(0.005, command(k).first, command(k).second);
  }
  on_time.Deliver(e);
  for (int k = 20; k < 40; ++k) {  // 0.1 .. 0.2 s: the estimate is in flight for `late`
    on_time.Advance(0.005, command(k).first, command(k).second);
    late.Advance(0.005, command(k).first, command(k).second);
  }
  late.Deliver(e);
  EXPECT_NEAR((late.pose().p_WF_W - on_time.pose().p_WF_W).norm(), 0.0, 1e-12);
  EXPECT_NEAR(late.pose().heading_rad, on_time.pose().heading_rad, 1e-12);
  EXPECT_NEAR(late.pose().articulation_rad, on_time.pose().articulation_rad, 1e-12);
  EXPECT_NEAR(late.status().pose_age_sec, 0.1, 1e-9);
}

// The reactions: crawl ramps to the crawl speed in (v - crawl) / v * reaction_sec, stop to zero
// in reaction_sec, hold keeps the speed for hold_max_sec; good estimates for resume_sec end it.
TEST(EstimateFeedbackTest, SafetyReactionsRampInTheirStatedTimeAndResume) {
  const GeometryOptions g;
  const double v = 3.0, h = 0.005;
  StateEstimate bad = GoodEstimate(0.0, Eigen::Vector3d::Zero(), 0.0, 0.0);
  bad.degraded = true;
  auto run_until_limit = [&](ClosedLoopOptions o, double target) {
    EstimateFeedback fb(o, g, v);
    fb.Deliver(GoodEstimate(0.0, Eigen::Vector3d::Zero(), 0.0, 0.0));
    fb.Advance(h, v, 0.0);
    EXPECT_FALSE(fb.status().reacting);
    fb.Deliver(bad);
    double t = 0.0;
    for (int k = 0; k < 100000 && fb.status().speed_limit_mps > target + 1e-9; ++k) {
      fb.Advance(h, v, 0.0);
      t += h;
    }
    EXPECT_TRUE(fb.status().reacting);
    EXPECT_EQ(fb.status().reaction_events, 1);
    return t;
  };
  ClosedLoopOptions crawl;
  crawl.on_degraded = DegradedReaction::kCrawl;
  crawl.crawl_speed_mps = 0.5;
  crawl.reaction_sec = 2.0;
  EXPECT_NEAR(run_until_limit(crawl, 0.5), (v - 0.5) / v * 2.0, 2 * h);
  ClosedLoopOptions stop = crawl;
  stop.on_degraded = DegradedReaction::kStop;
  EXPECT_NEAR(run_until_limit(stop, 0.0), 2.0, 2 * h);
  ClosedLoopOptions hold = stop;
  hold.on_degraded = DegradedReaction::kHold;
  hold.hold_max_sec = 1.0;
  EXPECT_NEAR(run_until_limit(hold, 0.0), 1.0 + 2.0, 3 * h);
  // Degraded ignored: no reaction.
  ClosedLoopOptions ignore = stop;
  ignore.react_to_degraded = false;
  EstimateFeedback fb(ignore, g, v);
  fb.Deliver(bad);
  for (int k = 0; k < 100; ++k) fb.Advance(h, v, 0.0);
  EXPECT_FALSE(fb.status().reacting);
  EXPECT_DOUBLE_EQ(fb.status().speed_limit_mps, v);

  // Resume: resume_sec of good estimates, then the limit ramps back up.
  EstimateFeedback r(stop, g, v);
  r.Deliver(bad);
  for (int k = 0; k < 1000; ++k) r.Advance(h, 0.0, 0.0);
  EXPECT_EQ(r.status().speed_limit_mps, 0.0);
  r.Deliver(GoodEstimate(5.0, Eigen::Vector3d::Zero(), 0.0, 0.0));
  for (int k = 0; k < 190; ++k) r.Advance(h, 0.0, 0.0);  // 0.95 s < resume_sec
  EXPECT_TRUE(r.status().reacting);
  for (int k = 0; k < 20; ++k) r.Advance(h, 0.0, 0.0);
  EXPECT_FALSE(r.status().reacting);
  EXPECT_GT(r.status().speed_limit_mps, 0.0);
}

// An invalid estimate never moves the pose: the follower keeps the propagated last usable one.
TEST(EstimateFeedbackTest, AnInvalidEstimateKeepsTheLastUsablePose) {
  const GeometryOptions g;
  EstimateFeedback fb({}, g, 3.0);
  fb.Deliver(GoodEstimate(0.0, Eigen::Vector3d(10.0, 0.0, 0.0), 0.0, 0.0));
  StateEstimate invalid = GoodEstimate(0.05, Eigen::Vector3d(99.0, 99.0, 0.0), 1.0, 0.5);
  invalid.control_point_valid = false;
  fb.Deliver(invalid);
  EXPECT_NEAR((fb.pose().p_WF_W - Eigen::Vector2d(10.0 + g.l_f_m, 0.0)).norm(), 0.0, 1e-12);
  fb.Advance(0.005, 3.0, 0.0);
  EXPECT_TRUE(fb.status().reacting);
}

}  // namespace
}  // namespace adt::sim
