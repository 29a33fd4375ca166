#include "sim/truck/truck_simulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/angles.h"
#include "core/error.h"
#include "sim/truck/route.h"

namespace adt::sim {
namespace {

constexpr double kEpochSec = 0.05;

RouteOptions Straight(double length_m = 1000.0) {
  RouteOptions route;
  route.kind = RouteKind::kStraight;
  route.straight_length_m = length_m;
  return route;
}

TEST(TruckSimulationTest, StartsAtRestOnTheRouteStartWithConsistentTruth) {
  RouteOptions route;  // figure8, starts at the origin heading east
  TruckSimulation sim(TruckOptions{}, TerrainOptions{}, route);
  const TruthSample t = sim.Truth();
  EXPECT_EQ(t.t_sec, 0.0);
  EXPECT_EQ(sim.physics_steps(), 0u);
  EXPECT_NEAR(sim.FrontAxleCentre().x(), 0.0, 0.01);
  EXPECT_NEAR(sim.FrontAxleCentre().y(), 0.0, 0.01);
  EXPECT_NEAR(t.heading_rad, 0.0, 1e-3);
  EXPECT_NEAR(t.articulation_rad, 0.0, 1e-3);
  EXPECT_NEAR(t.speed_mps, 0.0, 1e-9);
  // Equilibrium: the joint sits at its height minus the static deflection: ~5 cm of tyre at the
  // rear, ~8 cm of tyre and front suspension in series (0.67 MN/m) at the front.
  EXPECT_NEAR(t.p_WC_W.z(), 1.2 - 0.065, 0.02);
  // The rear frame's origin is the same joint (hinge constraint error only).
  EXPECT_LT((t.X_WR.translation() - t.X_WF.translation()).norm(), 1e-3);
  const AntennaLayout layout;
  for (int i = 0; i < kNumAntennas; ++i) {
    const Eigen::Isometry3d& X = i < 2 ? t.X_WF : t.X_WR;
    EXPECT_LT((t.p_WA_W[i] - X * layout.p_JA(i)).norm(), 1e-12);
  }
  EXPECT_NEAR((t.p_WA_W[1] - t.p_WA_W[0]).norm(), 2.8, 1e-9);
  EXPECT_EQ(t.p_WC_W, t.X_WF.translation());
  // After standing still for 5 s nothing moved.
  sim.AdvanceTo(0.0);
  EXPECT_EQ(sim.physics_steps(), 0u);
}

TEST(TruckSimulationTest, StraightLineTracksTheSpeedCommandAndKeepsHeading) {
  TruckOptions truck;
  RouteOptions route = Straight();
  route.speed_mps = 4.0;
  TruckSimulation sim(truck, TerrainOptions{}, route);
  sim.AdvanceTo(20.0);
  double max_heading_dev = 0.0, max_speed_err = 0.0;
  for (int k = 1; k <= 200; ++k) {
    sim.AdvanceTo(20.0 + k * kEpochSec);
    const TruthSample t = sim.Truth();
    max_speed_err = std::max(max_speed_err, std::abs(t.speed_mps - route.speed_mps));
    max_heading_dev = std::max(max_heading_dev, std::abs(t.heading_rad));
    EXPECT_NEAR(t.p_WC_W.y(), 0.0, 0.02);
  }
  EXPECT_LT(max_speed_err, 0.02 * route.speed_mps);  // within 2% after 20 s
  EXPECT_LT(max_heading_dev, DegToRad(0.1));
  // Whole steps: t is a multiple of the step and never beyond the request.
  EXPECT_EQ(sim.physics_steps(), static_cast<std::uint64_t>(std::llround(30.0 / truck.physics.step_sec)));
  EXPECT_NEAR(sim.time_sec(), 30.0, 1e-9);
}

TEST(TruckSimulationTest, OpenRouteStopsAtItsEnd) {
  TruckSimulation sim(TruckOptions{}, TerrainOptions{}, Straight(40.0));
  sim.AdvanceTo(40.0);
  EXPECT_NEAR(sim.Truth().speed_mps, 0.0, 0.02);
  EXPECT_NEAR(sim.FrontAxleCentre().x(), 40.0, 1.0);
}

// Yaw rate / speed of the front section in a steady turn against the kinematic articulated model
// sin(g) / (l_f cos(g) + l_r) at the measured articulation g. The tyres slip, so ODE turns a little
// wider; the bound is 5%. Every compliance is on: the default oscillation joint, walking-beam
// bogie and front suspension, and the sprung cab.
TEST(TruckSimulationTest, SteadyTurnMatchesTheKinematicModelAndPinsTheSign) {
  TruckOptions truck;
  truck.cab.enabled = true;
  ASSERT_TRUE(truck.oscillation.enabled && truck.suspension.walking_beam && truck.suspension.front_stiffness_n_per_m > 0.0);
  for (double gamma_deg : {-35.0, -20.0, -10.0, 10.0, 20.0, 35.0}) {
    TruckSimulation sim(truck, TerrainOptions{}, Straight());
    sim.SetManualCommand(2.78, DegToRad(gamma_deg));
    sim.AdvanceTo(15.0);
    double last = sim.Truth().heading_rad, turned = 0.0, speed_sum = 0.0, gamma_sum = 0.0, cross_sum = 0.0;
    const int n = 200;
    for (int k = 1; k <= n; ++k) {
      sim.AdvanceTo(15.0 + k * kEpochSec);
      const TruthSample t = sim.Truth();
      turned += WrapToPi(t.heading_rad - last);
      last = t.heading_rad;
      speed_sum += t.speed_mps;
      gamma_sum += t.articulation_rad;
      const Eigen::Vector2d forward(std::cos(t.heading_rad), std::sin(t.heading_rad));
      cross_sum += forward.x() * t.v_WF_W.y() - forward.y() * t.v_WF_W.x();
    }
    const double gamma = gamma_sum / n;
    EXPECT_NEAR(RadToDeg(gamma), gamma_deg, 0.2) << "servo holds the command";
    const double measured = turned / (n * kEpochSec) / (speed_sum / n);
    const double kinematic = CurvatureForArticulation(gamma, truck.geometry.l_f_m, truck.geometry.l_r_m);
    EXPECT_NEAR(measured / kinematic, 1.0, 0.05) << gamma_deg << " deg";
    // Sign convention: positive articulation = front turned left = heading increases (CCW).
    EXPECT_EQ(turned > 0.0, gamma_deg > 0.0) << gamma_deg;
    // The joint J lies behind the front axle, so in a left turn it slides to the right.
    EXPECT_EQ(cross_sum < 0.0, gamma_deg > 0.0) << gamma_deg;
  }
}

TEST(TruckSimulationTest, ArticulationActuatorRespectsRateAndAngleLimits) {
  TruckOptions truck;
  truck.articulation.max_rate_deg_per_sec = 20.0;
  truck.articulation.limit_deg = 40.0;
  TruckSimulation sim(truck, TerrainOptions{}, Straight());
  sim.SetManualCommand(2.0, DegToRad(80.0));  // beyond the stop
  double last = sim.Truth().articulation_rad, max_rate = 0.0, max_angle = 0.0;
  double t_reached = -1.0;
  for (int k = 1; k <= 100; ++k) {
    sim.AdvanceTo(k * kEpochSec);
    const TruthSample t = sim.Truth();
    max_rate = std::max(max_rate, std::abs(t.articulation_rad - last) / kEpochSec);
    max_angle = std::max(max_angle, std::abs(t.articulation_rad));
    if (t_reached < 0.0 && t.articulation_rad > DegToRad(39.0)) t_reached = t.t_sec;
    last = t.articulation_rad;
  }
  EXPECT_LE(RadToDeg(max_rate), 20.0 * 1.02);
  EXPECT_GT(RadToDeg(max_rate), 20.0 * 0.9) << "the rate limit is reached, not undercut";
  EXPECT_LE(RadToDeg(max_angle), 40.0 + 0.2);
  EXPECT_NEAR(RadToDeg(sim.articulation_command_rad()), 40.0, 1e-9) << "command clamped to the stop";
  // 39 deg at 20 deg/s cannot be reached before 1.95 s.
  EXPECT_GE(t_reached, 39.0 / 20.0 - 1e-9);
  EXPECT_LT(t_reached, 2.5);
  // And back the other way.
  sim.SetManualCommand(2.0, DegToRad(-80.0));
  for (int k = 101; k <= 200; ++k) {
    sim.AdvanceTo(k * kEpochSec);
    const TruthSample t = sim.Truth();
    EXPECT_LE(RadToDeg(std::abs(t.articulation_rad - last) / kEpochSec), 20.0 * 1.02);
    EXPECT_GE(RadToDeg(t.articulation_rad), -40.0 - 0.2);
    last = t.articulation_rad;
  }
  EXPECT_LT(RadToDeg(last), -39.0);
}

TEST(TruckSimulationTest, ArticulationIsTorqueLimited) {
  // Articulating needs lateral tyre forces about the joint; 2 kN m cannot produce them, the default
  // 165 kN m reaches 20 deg at the rate limit (1 s).
  auto reached_deg = [](double max_torque_nm) {
    TruckOptions truck;
    truck.articulation.max_torque_nm = max_torque_nm;
    TruckSimulation sim(truck, TerrainOptions{}, Straight());
    sim.SetManualCommand(2.0, DegToRad(20.0));
    sim.AdvanceTo(3.0);
    return RadToDeg(sim.Truth().articulation_rad);
  };
  EXPECT_LT(reached_deg(2.0e3), 6.0);
  EXPECT_GT(reached_deg(165.0e3), 19.0);
}

// Figure-8, lobe 20 m at 10 km/h: after the first 20 s (start-up and the first lobe entry) the
// front axle centre stays within 0.5 m of the path for a whole lap (268.5 m, ~97 s).
TEST(TruckSimulationTest, Figure8CrossTrackErrorIsBounded) {
  RouteOptions route;
  TruckSimulation sim(TruckOptions{}, TerrainOptions{}, route);
  const ReferencePath path = BuildReferencePath(route);
  ASSERT_EQ(sim.ReferencePath().size(), path.points_W.size());
  double max_error = 0.0, sum_sq = 0.0;
  int count = 0;
  double min_articulation = 0.0, max_articulation = 0.0;
  for (int k = 1; k <= static_cast<int>(120.0 / kEpochSec); ++k) {
    sim.AdvanceTo(k * kEpochSec);
    if (sim.time_sec() < 20.0) continue;
    const double e = DistanceToPath(path, sim.FrontAxleCentre().head<2>());
    max_error = std::max(max_error, e);
    sum_sq += e * e;
    ++count;
    min_articulation = std::min(min_articulation, sim.Truth().articulation_rad);
    max_articulation = std::max(max_articulation, sim.Truth().articulation_rad);
  }
  EXPECT_LT(max_error, 0.5);
  EXPECT_LT(std::sqrt(sum_sq / count), 0.2);
  // Both lobes were driven: ~19.4 deg articulation each way.
  EXPECT_LT(RadToDeg(min_articulation), -15.0);
  EXPECT_GT(RadToDeg(max_articulation), 15.0);
}

bool SameBits(const TruthSample& a, const TruthSample& b) {
  auto same = [](const auto& x, const auto& y) { return std::memcmp(&x, &y, sizeof(x)) == 0; };
  bool ok = same(a.t_sec, b.t_sec) && same(a.articulation_rad, b.articulation_rad) &&
            same(a.heading_rad, b.heading_rad) && same(a.heading_rear_rad, b.heading_rear_rad) &&
            same(a.speed_mps, b.speed_mps);
  ok = ok && same(a.X_WF.matrix(), b.X_WF.matrix()) && same(a.X_WR.matrix(), b.X_WR.matrix());
  ok = ok && same(a.p_WC_W, b.p_WC_W) && same(a.v_WF_W, b.v_WF_W);
  for (int i = 0; i < kNumAntennas; ++i) ok = ok && same(a.p_WA_W[i], b.p_WA_W[i]);
  return ok;
}

TEST(TruckSimulationTest, RunsAreBitIdenticalForBothSteppers) {
  for (Stepper stepper : {Stepper::kWorldStep, Stepper::kQuickStep}) {
    TruckOptions truck;
    truck.physics.stepper = stepper;
    TerrainOptions terrain;
    terrain.kind = TerrainKind::kHeightfield;  // exercise all contact code paths
    truck.oscillation.enabled = true;
    RouteOptions route;
    // Interleaved runs: any hidden global state (e.g. ODE's RNG) would make them differ.
    TruckSimulation a(truck, terrain, route);
    TruckSimulation b(truck, terrain, route);
    for (int k = 1; k <= static_cast<int>(30.0 / kEpochSec); ++k) {
      a.AdvanceTo(k * kEpochSec);
      b.AdvanceTo(k * kEpochSec);
      ASSERT_TRUE(SameBits(a.Truth(), b.Truth())) << EnumToString(stepper) << " at t = " << k * kEpochSec;
    }
    EXPECT_GT(a.Truth().speed_mps, 2.0);
  }
}

TEST(TruckSimulationTest, BlowUpStopsWithRunErrorNamingTimeAndQuantity) {
  TruckSimulation sim(TruckOptions{}, TerrainOptions{}, Straight());
  sim.AdvanceTo(1.0);
  sim.InjectNanForTest();
  try {
    sim.AdvanceTo(2.0);
    FAIL() << "no exception";
  } catch (const RunError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("t = 1 s"), std::string::npos) << what;
    EXPECT_NE(what.find("not finite"), std::string::npos) << what;
  }
}

TEST(TruckSimulationTest, RunawaySpeedIsABlowUp) {
  // A slope with no brakes and no rolling resistance runs away downhill past max_speed_mps.
  TruckOptions truck;
  truck.drive.brake_friction_coefficient = 0.0;
  truck.tyre.rolling_resistance = 0.0;
  truck.physics.max_speed_mps = 3.0;
  TerrainOptions terrain;
  terrain.kind = TerrainKind::kSlope;
  terrain.slope_grade_pct = 30.0;
  terrain.slope_direction_deg = 180.0;  // rises to the west: the truck faces downhill
  RouteOptions route = Straight();
  route.speed_mps = 1.0;
  TruckSimulation sim(truck, terrain, route);
  try {
    sim.AdvanceTo(60.0);
    FAIL() << "no exception";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("physics.max_speed_mps"), std::string::npos) << e.what();
  }
}

TEST(TruckSimulationTest, HoldsStillOnASlopeAndTiltsWithIt) {
  TerrainOptions terrain;
  terrain.kind = TerrainKind::kSlope;
  terrain.slope_grade_pct = 10.0;
  RouteOptions route;
  route.kind = RouteKind::kStatic;
  TruckSimulation sim(TruckOptions{}, terrain, route);
  const TruthSample t0 = sim.Truth();
  sim.AdvanceTo(60.0);
  const TruthSample t1 = sim.Truth();
  EXPECT_LT((t1.p_WC_W - t0.p_WC_W).norm(), 0.01);
  // Pitch of the front frame is the grade plus its static pitch on flat ground (the softer front
  // axle sits lower): x axis rises by atan(0.1) more than when parked on the flat.
  const TruthSample flat = TruckSimulation(TruckOptions{}, TerrainOptions{}, route).Truth();
  const double pitch_flat = std::asin(flat.X_WF.linear()(2, 0));
  EXPECT_NEAR(std::asin(t1.X_WF.linear()(2, 0)) - pitch_flat, std::atan(0.1), DegToRad(0.3));
}

// Driving slowly (1.5 m/s) straight with the front-left wheel on a 10 cm block (6 m long, its
// edge between the front wheels; the rear wheels stay off it), sampled with the front axle in the
// block's middle: rolling tyres creep sideways, so the front frame finds its free roll. Hand
// calculation: the front axle is rigid with its frame, its two tyre-and-strut springs carry equal
// loads (the oscillation joint passes no roll moment), so the front rolls by atan(0.1 / track) =
// 2.12 deg, +- 15 % for the roll moment of its own weight and the joint's roll centre (1.2 m up)
// making the wheels scrub. With the joint free the rear stays within 0.1 deg of level; locked, the
// rear rolls with the front by more than 0.5 deg.
double RollOf(const Eigen::Matrix3d& R) { return std::atan2(R(2, 1), R(2, 2)); }

std::pair<double, double> RollsOnTheBlock(const TruckOptions& truck) {
  TerrainOptions terrain;
  terrain.bump_height_m = 0.10;
  terrain.bump_size_m = 6.0;
  terrain.bump_ramp_m = 0.2;
  terrain.bump_x_m = 15.0;
  terrain.bump_y_m = 0.3 + 0.2 + 3.0;  // inner foot of the ramp at y = 0.3 m, left wheel at +1.35
  RouteOptions route = Straight(200.0);
  route.speed_mps = 1.5;
  TruckSimulation sim(truck, terrain, route);
  double t = 0.0;
  while (sim.FrontAxleCentre().x() < terrain.bump_x_m) sim.AdvanceTo(t += kEpochSec);
  const TruthSample s = sim.Truth();
  return {RollOf(s.X_WF.linear()), RollOf(s.X_WR.linear())};
}

TEST(TruckSimulationTest, ABumpUnderOneFrontWheelRollsTheFrontAndNotTheRear) {
  TruckOptions truck;
  const double hand = std::atan(0.10 / truck.geometry.track_m);
  const auto [front, rear] = RollsOnTheBlock(truck);
  truck.oscillation.enabled = false;
  const auto [front_locked, rear_locked] = RollsOnTheBlock(truck);
  std::printf("[measured] 10 cm block under the front-left wheel: front roll %.3f deg (hand %.3f), rear %.4f deg; "
              "joint locked: front %.3f, rear %.3f deg\n", RadToDeg(front), RadToDeg(hand), RadToDeg(rear),
              RadToDeg(front_locked), RadToDeg(rear_locked));
  EXPECT_NEAR(front, hand, 0.15 * hand);  // left side up: positive roll about x
  EXPECT_LT(std::abs(rear), DegToRad(0.1));
  EXPECT_GT(std::abs(rear_locked), DegToRad(0.5));
}

// The sprung cab parked across a 20 % crossfall (the truck heads east, the ground rises to its
// left): the front frame rolls, so gravity has a lateral part g_F.y in it, and the cab settles on
// its mounts. Hand calculation of the equilibrium in the front frame (cab mass m, centre of mass h
// above the mount centre M, stiffness k per axis, preload m g along z): translation
// d = (m g_F + m g e_z) / k per axis; roll theta_x = -m h g_F.y / (k_roll + m h g_F.z) (the weight's
// moment about M, destabilising since the centre of mass is above it), pitch alike with g_F.x;
// an antenna at r from M moves by d + theta x r relative to the chassis. Small-angle terms left
// out are ~1e-3 relative; the bound is 3 %.
TEST(TruckSimulationTest, CabAntennasLeanOnTheMountsAsTheHandCalculationUnderAStaticLateralLoad) {
  TruckOptions truck;
  truck.cab.enabled = true;
  TerrainOptions terrain;
  terrain.crossfall_pct = 20.0;
  RouteOptions route;
  route.kind = RouteKind::kStatic;
  TruckSimulation sim(truck, terrain, route);
  sim.AdvanceTo(5.0);
  const TruthSample t = sim.Truth();
  const CabOptions& c = truck.cab;
  const double g = truck.physics.gravity_mps2, m = c.mass_kg, h = c.com_height_m;
  const Eigen::Matrix3d R_f = t.X_WF.linear();
  const Eigen::Vector3d g_F = R_f.transpose() * Eigen::Vector3d(0.0, 0.0, -g);
  Eigen::Vector3d d;
  for (int a = 0; a < 3; ++a) d[a] = (m * g_F[a] + (a == 2 ? m * g : 0.0)) / c.stiffness_n_per_m[a];
  const Eigen::Vector3d theta(-m * h * g_F.y() / (c.rotational_stiffness_nm_per_rad[0] + m * h * g_F.z()),
                              m * h * g_F.x() / (c.rotational_stiffness_nm_per_rad[1] + m * h * g_F.z()), 0.0);
  const Eigen::Vector3d p_JM(c.p_JM_F_m[0], c.p_JM_F_m[1], c.p_JM_F_m[2]);
  for (int i = 0; i < 2; ++i) {
    const Eigen::Vector3d r = truck.antennas.p_JA(i) - p_JM;
    const Eigen::Vector3d hand = d + theta.cross(r);
    const Eigen::Vector3d measured = R_f.transpose() * (t.p_WA_W[i] - t.X_WF.translation()) - truck.antennas.p_JA(i);
    std::printf("[measured] antenna %d on the cab, 20 %% crossfall (g_F.y %.2f m/s^2): offset from the chassis "
                "(%.2f, %.2f, %.2f) mm, hand (%.2f, %.2f, %.2f) mm\n", i + 1, g_F.y(), 1e3 * measured.x(),
                1e3 * measured.y(), 1e3 * measured.z(), 1e3 * hand.x(), 1e3 * hand.y(), 1e3 * hand.z());
    EXPECT_GT(std::abs(hand.y()), 0.004) << "the load case is not trivial";
    EXPECT_NEAR(measured.y(), hand.y(), 0.03 * std::abs(hand.y())) << i;
    EXPECT_LT((measured - hand).norm(), 0.03 * hand.norm()) << i;
  }
  // The rear antennas stay rigid on their frame.
  for (int i = 2; i < 4; ++i) {
    EXPECT_LT((t.X_WR.inverse() * t.p_WA_W[i] - truck.antennas.p_JA(i)).norm(), 1e-12) << i;
  }
}

// Every numeric key of the cab (enabled) and of the roughness layer (class E) at the extremes its
// range allows, one at a time (the bound, the nearest value inside an open bound, 1e6 x the
// default without one), on a 2 s figure-8: the options are rejected naming the key, or the run
// ends, or it stops with a RunError. An ODE abort or another exception fails.
double ExtremeOf(double def, const FieldInfo& info, bool upper) {
  const double inf = std::numeric_limits<double>::infinity();
  if (!upper) {
    if (info.min == -inf) return -1e6 * std::max(1.0, std::abs(def));
    return info.min_exclusive ? (info.min == 0.0 ? 1e-9 : std::nextafter(info.min, inf)) : info.min;
  }
  if (info.max == inf) return 1e6 * std::max(1.0, std::abs(def));
  return info.max_exclusive ? std::nextafter(info.max, -inf) : info.max;
}

// Sets the target-th numeric leaf (array elements counted one by one) to an extreme.
struct ExtremeSetter {
  int target = 0;
  bool upper = false;
  int index = 0;
  std::string key;
  template <class U>
  void operator()(std::string_view name, U& field, const FieldInfo& info) {
    if constexpr (std::is_same_v<U, double>) {
      Set(name, "", field, info);
    } else if constexpr (std::is_same_v<U, int>) {
      double x = field;
      if (Set(name, "", x, info)) field = static_cast<int>(std::clamp(std::ceil(x), -2147483647.0, 2147483647.0));
    } else if constexpr (IsStdArray<U>::value) {
      for (std::size_t i = 0; i < field.size(); ++i) Set(name, "[" + std::to_string(i) + "]", field[i], info);
    }
  }
  bool Set(std::string_view name, const std::string& suffix, double& x, const FieldInfo& info) {
    if (index++ != target) return false;
    x = ExtremeOf(x, info, upper);
    key = std::string(name) + suffix;
    return true;
  }
};

TEST(TruckSimulationTest, CabAndRoughnessKeysAtTheirExtremesAreRejectedOrRunCleanly) {
  int rejected = 0, finished = 0, run_errors = 0;
  for (int part = 0; part < 2; ++part) {
    for (int target = 0;; ++target) {
      bool any = false;
      for (bool upper : {false, true}) {
        TruckOptions truck;
        truck.cab.enabled = true;
        TerrainOptions terrain;
        terrain.iso8608_class = RoughnessClass::kE;
        terrain.iso8608_grid_points = 256;  // quick to synthesise (51.2 m period)
        terrain.iso8608_min_cycles_per_m = 0.05;
        ExtremeSetter setter{target, upper};
        if (part == 0) {
          truck.cab.VisitFields(setter);
        } else {
          terrain.VisitFields(setter);
        }
        if (setter.key.empty()) break;
        any = true;
        if (part == 1 && setter.key.rfind("iso8608", 0) != 0 && setter.key != "crossfall_pct") continue;
        const std::string what = (part == 0 ? "truck.cab." : "terrain.") + setter.key + (upper ? " max" : " min");
        std::fprintf(stderr, "case %s\n", what.c_str());  // an ODE abort kills the process: name the case first
        try {
          TruckSimulation sim(truck, terrain, RouteOptions{});
          sim.AdvanceTo(2.0);
          ++finished;
        } catch (const InputError& e) {
          // Named by its struct's key path (a cross-field check may name the other key of the pair).
          EXPECT_EQ(std::string(e.what()).rfind(part == 0 ? "truck.cab." : "terrain.", 0), 0u) << what << ": " << e.what();
          ++rejected;
        } catch (const RunError& e) {
          EXPECT_GT(std::string(e.what()).size(), 10u) << what;
          ++run_errors;
        }
      }
      if (!any) break;
    }
  }
  std::printf("[measured] cab and roughness extremes: %d rejected, %d finished, %d run errors\n", rejected,
              finished, run_errors);
  EXPECT_GT(rejected, 0);
  EXPECT_GT(finished, 0);
}

// A straight up (grade > 0) or down (grade < 0) a uniform slope at the paper's 10 km/h.
struct GradeRun {
  double min_speed_mps = 1e9;     // over the settled window
  double max_speed_mps = -1e9;    // over the settled window
  double min_any_speed_mps = 1e9; // over the whole run
  double max_any_speed_mps = -1e9;
  std::string error;              // RunError text, empty if the run finished
};

GradeRun DriveGrade(double grade_pct, TruckOptions truck = TruckOptions{}, double speed_mps = 2.78) {
  TerrainOptions terrain;
  terrain.kind = TerrainKind::kSlope;
  terrain.slope_grade_pct = grade_pct;
  terrain.slope_direction_deg = 0.0;  // rises to the east, the way the straight drives
  RouteOptions route = Straight(400.0);
  route.speed_mps = speed_mps;
  GradeRun r;
  try {
    TruckSimulation sim(truck, terrain, route);
    for (int k = 1; k <= 120; ++k) {  // 60 s, settled after 20 s
      sim.AdvanceTo(0.5 * k);
      const double v = sim.Truth().speed_mps;
      r.min_any_speed_mps = std::min(r.min_any_speed_mps, v);
      r.max_any_speed_mps = std::max(r.max_any_speed_mps, v);
      if (0.5 * k >= 20.0) {
        r.min_speed_mps = std::min(r.min_speed_mps, v);
        r.max_speed_mps = std::max(r.max_speed_mps, v);
      }
    }
  } catch (const RunError& e) {
    r.error = e.what();
  }
  return r;
}

class GradeTest : public ::testing::TestWithParam<double> {};

TEST_P(GradeTest, HoldsTheCommandedSpeedWithinTenPercentAfterSettling) {
  const double grade_pct = GetParam();
  const GradeRun r = DriveGrade(grade_pct);
  ASSERT_TRUE(r.error.empty()) << grade_pct << " %: " << r.error;
  EXPECT_GT(r.min_speed_mps, 0.9 * 2.78) << grade_pct << " %";
  EXPECT_LT(r.max_speed_mps, 1.1 * 2.78) << grade_pct << " %";
  // Never backwards, never an overshoot beyond 10% even while starting or settling.
  EXPECT_GT(r.min_any_speed_mps, -0.05) << grade_pct << " %";
  EXPECT_LT(r.max_any_speed_mps, 1.1 * 2.78) << grade_pct << " %";
}

INSTANTIATE_TEST_SUITE_P(UpAndDown, GradeTest, ::testing::Values(-15.0, -10.0, 10.0, 12.5, 15.0),
                         [](const auto& info) {
                           const int pct = static_cast<int>(std::lround(10 * info.param));
                           return (pct < 0 ? "down" : "up") + std::to_string(std::abs(pct)) + "permille";
                         });

TEST(TruckSimulationTest, SteepGradesAreHeldOrStopWithAnErrorNamingTimeAndGrade) {
  for (const double grade_pct : {25.0, -25.0}) {
    const GradeRun r = DriveGrade(grade_pct);
    if (r.error.empty()) {
      EXPECT_GT(r.min_speed_mps, 0.9 * 2.78) << grade_pct << " %";
      EXPECT_LT(r.max_speed_mps, 1.1 * 2.78) << grade_pct << " %";
      EXPECT_GT(r.min_any_speed_mps, -0.05) << grade_pct << " %";
      EXPECT_LT(r.max_any_speed_mps, 1.2 * 2.78) << grade_pct << " %";
    } else {
      EXPECT_NE(r.error.find("t = "), std::string::npos) << r.error;
      EXPECT_NE(r.error.find("grade"), std::string::npos) << r.error;
    }
  }
}

TEST(TruckSimulationTest, AClimbBeyondTheDriveLimitIsARunErrorNotACrawlBackwards) {
  // Laden (70 t) up 25%: m g (sin + rr cos) = 180 kN > 150 kN m / 0.87 m = 172 kN.
  TruckOptions truck;
  truck.mass.payload_kg = 40000.0;
  const GradeRun r = DriveGrade(25.0, truck);
  ASSERT_FALSE(r.error.empty()) << "no error; speeds " << r.min_any_speed_mps << " .. " << r.max_any_speed_mps;
  EXPECT_NE(r.error.find("+25"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("t = "), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("max_drive_torque_nm"), std::string::npos) << r.error;
  EXPECT_GT(r.min_any_speed_mps, -0.3) << "reported only after rolling back at " << r.min_any_speed_mps;
}

TEST(TruckSimulationTest, ADescentBeyondTheBrakesIsARunErrorNotARunaway) {
  // Brakes of 0.1 cannot hold -25% (needs 0.23 of the weight beyond rolling resistance).
  TruckOptions truck;
  truck.drive.brake_friction_coefficient = 0.1;
  const GradeRun r = DriveGrade(-25.0, truck);
  ASSERT_FALSE(r.error.empty()) << "no error; speeds " << r.min_any_speed_mps << " .. " << r.max_any_speed_mps;
  EXPECT_NE(r.error.find("-25"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("brake_friction_coefficient"), std::string::npos) << r.error;
}

TEST(TruckSimulationTest, LeavesTheStartAndHoldsSpeedOnARoughHeightfield) {
  // 0.5 m amplitude, 15 m wavelength, from the origin heading east: the wheels at y = +-1.35 m
  // ride on +-0.27 sin(2 pi x / 15) m, twisting the truck (grades up to +-11% per side).
  TerrainOptions terrain;
  terrain.kind = TerrainKind::kHeightfield;
  terrain.heightfield_amplitude_m = 0.5;
  terrain.heightfield_wavelength_m = 15.0;
  RouteOptions route = Straight(400.0);
  TruckSimulation sim(TruckOptions{}, terrain, route);
  sim.AdvanceTo(20.0);
  const double x20 = sim.FrontAxleCentre().x();
  double min_speed = 1e9, max_speed = -1e9;
  for (int k = 1; k <= 80; ++k) {
    sim.AdvanceTo(20.0 + 0.5 * k);
    min_speed = std::min(min_speed, sim.Truth().speed_mps);
    max_speed = std::max(max_speed, sim.Truth().speed_mps);
  }
  const double mean_speed = (sim.FrontAxleCentre().x() - x20) / 40.0;
  EXPECT_NEAR(mean_speed, route.speed_mps, 0.1 * route.speed_mps);
  // The 7 m truck bounces over 15 m waves (measured 2.2 .. 3.5 m/s); it must neither stall nor
  // run away.
  EXPECT_GT(min_speed, 0.5 * route.speed_mps);
  EXPECT_LT(max_speed, 1.5 * route.speed_mps);
}

// Class D roughness (ISO 8608, poor road) on an 8 % slope with 4 % crossfall, straight up it
// at 10 km/h: the truck holds the speed, and the two sections roll against each other as the
// wheels meet different ground (the oscillation joint works); without the roughness the
// crossfall tilts both sections about alike (atan 0.04 = 2.3 deg; measured 0.14 deg apart, the
// front axle's softer springs) and the roughness must twist them at least 3x more.
struct RoughRun {
  double min_speed_mps = 1e9, max_speed_mps = -1e9, front_roll_rms_rad = 0.0, relative_roll_rms_rad = 0.0;
};

RoughRun DriveRoughSlope(RoughnessClass roughness) {
  TerrainOptions terrain;
  terrain.kind = TerrainKind::kSlope;
  terrain.slope_grade_pct = 8.0;
  terrain.crossfall_pct = 4.0;
  terrain.iso8608_class = roughness;
  terrain.iso8608_grid_points = 512;
  terrain.iso8608_min_cycles_per_m = 0.02;
  TruckSimulation sim(TruckOptions{}, terrain, Straight(300.0));
  sim.AdvanceTo(20.0);
  RoughRun r;
  double rel_sq = 0.0, front_sq = 0.0;
  const int n = 400;
  for (int k = 1; k <= n; ++k) {
    sim.AdvanceTo(20.0 + k * kEpochSec);
    const TruthSample t = sim.Truth();
    r.min_speed_mps = std::min(r.min_speed_mps, t.speed_mps);
    r.max_speed_mps = std::max(r.max_speed_mps, t.speed_mps);
    const double front = RollOf(t.X_WF.linear()), rear = RollOf(t.X_WR.linear());
    front_sq += front * front;
    rel_sq += (front - rear) * (front - rear);
  }
  r.front_roll_rms_rad = std::sqrt(front_sq / n);
  r.relative_roll_rms_rad = std::sqrt(rel_sq / n);
  return r;
}

TEST(TruckSimulationTest, DrivesAnIso8608ClassDRoadOnASlopeWithCrossfall) {
  const RoughRun rough = DriveRoughSlope(RoughnessClass::kD);
  const RoughRun smooth = DriveRoughSlope(RoughnessClass::kNone);
  std::printf("[measured] 8 %% up, 4 %% crossfall, class D: speed %.2f .. %.2f m/s, front roll RMS %.2f deg, "
              "front-rear relative roll RMS %.2f deg; smooth: %.2f deg, relative %.3f deg\n",
              rough.min_speed_mps, rough.max_speed_mps, RadToDeg(rough.front_roll_rms_rad),
              RadToDeg(rough.relative_roll_rms_rad), RadToDeg(smooth.front_roll_rms_rad),
              RadToDeg(smooth.relative_roll_rms_rad));
  EXPECT_GT(rough.min_speed_mps, 0.8 * 2.78);
  EXPECT_LT(rough.max_speed_mps, 1.2 * 2.78);
  EXPECT_NEAR(RadToDeg(smooth.front_roll_rms_rad), RadToDeg(std::atan(0.04)), 0.3);
  EXPECT_GT(rough.relative_roll_rms_rad, DegToRad(0.3));
  EXPECT_GT(rough.relative_roll_rms_rad, 3.0 * smooth.relative_roll_rms_rad);
}

TEST(TruckSimulationTest, TruthIsSampledExactlyAtOffGridEpochTimes) {
  // 3 Hz with a 5 ms step: 1/3 s is not a whole number of steps. At a steady 15 m/s successive
  // samples must be 5 m apart (truth taken at the step before the epoch was 4.97 / 5.05 m).
  RouteOptions route = Straight(2000.0);
  route.speed_mps = 15.0;
  TruckSimulation sim(TruckOptions{}, TerrainOptions{}, route);
  std::vector<double> x;
  for (int k = 0; k <= 3 * 50; ++k) {
    const double t = k / 3.0;
    sim.AdvanceTo(t);
    const TruthSample truth = sim.Truth();
    EXPECT_EQ(truth.t_sec, t) << k;
    EXPECT_EQ(sim.time_sec(), t) << k;
    if (t >= 30.0) x.push_back(truth.p_WC_W.x());
  }
  double min_d = 1e9, max_d = -1e9;
  for (std::size_t i = 1; i < x.size(); ++i) {
    min_d = std::min(min_d, x[i] - x[i - 1]);
    max_d = std::max(max_d, x[i] - x[i - 1]);
  }
  EXPECT_LT(max_d - min_d, 0.005) << min_d << " .. " << max_d;
  EXPECT_NEAR(0.5 * (min_d + max_d), 5.0, 0.1);
}

TEST(TruckSimulationTest, OffGridSamplingDoesNotChangeTheOnGridTrajectory) {
  // Sampling at 3 Hz between the grid steps lands on the same grid states within the contact
  // model's step-size sensitivity: compare the joint position at t = 10 s with 20 Hz sampling.
  RouteOptions route;  // figure8
  TruckSimulation a(TruckOptions{}, TerrainOptions{}, route);
  TruckSimulation b(TruckOptions{}, TerrainOptions{}, route);
  for (int k = 0; k <= 200; ++k) a.AdvanceTo(k * 0.05);
  for (int k = 0; k <= 30; ++k) b.AdvanceTo(k / 3.0);
  EXPECT_EQ(a.time_sec(), 10.0);
  EXPECT_EQ(b.time_sec(), 10.0);
  EXPECT_LT((a.Truth().p_WC_W - b.Truth().p_WC_W).norm(), 0.01);
}

}  // namespace
}  // namespace adt::sim
