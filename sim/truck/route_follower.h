// The truck's controllers, apart from the physics that they drive: the route follower (pure
// pursuit on the front axle centre, inverted through the articulated kinematics of route.h) and
// the PI speed controller that turns a speed command into drive force or brake friction.
//
// The follower steers on an explicit FollowerPose, so the same code runs on the simulation's own
// truth (open loop: TruckSimulation fills the pose from its bodies at every physics step) or on a
// pose supplied from outside (closed loop: an estimate, see EstimateFeedback). The speed
// controller closes on the truck's own speed (the drive train's odometry), not on a GNSS pose.
//
// Usage:
//   adt::sim::RouteFollower follower(path, route, truck.geometry, DegToRad(45.0));
//   adt::sim::FollowerPose pose;              // front axle centre, heading, articulation, time
//   adt::sim::FollowerCommand cmd = follower.Update(pose);
//   adt::sim::SpeedController speed(truck, total_mass_kg);
//   adt::sim::SpeedControlOutput drive = speed.Update({cmd.speed_mps, v_mps, sin_grade, 0.005});
#pragma once

#include <Eigen/Core>
#include <deque>
#include <span>
#include <vector>

#include "core/fields.h"
#include "core/types.h"
#include "sim/truck/route.h"
#include "sim/truck/truck_options.h"

namespace adt::sim {

// The pose the route follower steers on.
struct FollowerPose {
  double t_sec = 0.0;                                // time the pose refers to
  Eigen::Vector2d p_WF_W = Eigen::Vector2d::Zero();  // front axle centre (E, N), m
  double heading_rad = 0.0;                          // front section heading, CCW from east
  double articulation_rad = 0.0;                     // theta_front - theta_rear
  double speed_mps = 0.0;                            // along the front heading (informative)
};

// Front axle centre (E, N) from a control point at the joint J (StateEstimate::p_WC_W) and the
// front heading: J + l_f (cos, sin). Horizontal: the follower works in the E-N plane.
Eigen::Vector2d FrontAxleFromControlPoint(const Eigen::Vector3d& p_WC_W, double heading_rad, double l_f_m);

struct FollowerCommand {
  double speed_mps = 0.0;         // route speed, ramped down before the end of an open route
  double articulation_rad = 0.0;  // pure-pursuit articulation, within the articulation limit
};

class RouteFollower {
 public:
  // `articulation_limit_rad` clamps the command (the hinge's stops).
  RouteFollower(ReferencePath path, const RouteOptions& route, const GeometryOptions& geometry,
                double articulation_limit_rad);

  // Nearest path point by a local search ahead of the last one (which keeps the follower on its
  // branch where a figure-8 crosses itself), lookahead point at route.lookahead_m of arc length,
  // curvature 2 y / d^2 in the pose's frame, articulation from ArticulationForCurvature.
  FollowerCommand Update(const FollowerPose& pose);
  int nearest_index() const { return nearest_index_; }
  const ReferencePath& path() const { return path_; }

 private:
  ReferencePath path_;
  RouteOptions route_;
  GeometryOptions geometry_;
  double limit_rad_;
  double max_segment_m_;  // MaxSegmentLength of the path: the bound the search skips far points by
  // |pts[i + 1] - pts[i]| (the last one to pts[0]), computed once for the lookahead walk.
  std::vector<double> segment_m_;
  int nearest_index_ = 0;
};

// Speed controller input at one physics step.
struct SpeedControlInput {
  double speed_cmd_mps = 0.0;
  double speed_mps = 0.0;   // the truck's speed along its heading (drive-train odometry)
  double sin_grade = 0.0;   // sine of the grade under the wheels (uphill > 0), load-weighted
  double h_sec = 0.0;       // step length
};

struct SpeedControlOutput {
  double force_n = 0.0;            // demand before the limits: drive > 0, brake < 0
  double drive_force_n = 0.0;      // total drive force after the drive and grip limits
  double brake_coefficient = 0.0;  // friction added along the rolling direction by the brakes
  double max_drive_n = 0.0;        // the drive limit at this step (torque and grip)
  double max_brake_n = 0.0;        // the brake limit at this step
};

// A PI on acceleration plus a feed-forward of what the grade and rolling resistance take, so the
// integral only trims model errors. The force demand is limited by the drive torque and the grip
// of all wheels (drive) or the brake friction capped at the grip (brakes); the integral stops
// while a limit holds it (anti-windup).
class SpeedController {
 public:
  SpeedController(const TruckOptions& truck, double total_mass_kg);
  SpeedControlOutput Update(const SpeedControlInput& in);
  // Parked (settling, or standing with a zero command): full brakes, no drive, integral reset.
  SpeedControlOutput Park();
  // Brake friction at full brake: the option, capped so brakes plus rolling resistance stay
  // within the tyre's grip (a locked wheel slides at mu).
  double MaxBrakeCoefficient() const;

 private:
  DriveOptions drive_;
  double friction_coefficient_;
  double rolling_resistance_;
  double wheel_radius_m_;
  double gravity_mps2_;
  double total_mass_kg_;
  double integral_ = 0.0;
};

// ---------------------------------------------------------------------------------------------
// Closed loop: the follower steers on estimates instead of truth.

// What the truck does while the estimate it steers on is invalid or flagged degraded.
enum class DegradedReaction : std::uint8_t { kHold = 0, kCrawl = 1, kStop = 2 };
std::span<const EnumName<DegradedReaction>> EnumNames(DegradedReaction);

// Which articulation the steering servo closes on in closed loop.
enum class ServoArticulation : std::uint8_t { kEstimate = 0, kHingeSensor = 1 };
std::span<const EnumName<ServoArticulation>> EnumNames(ServoArticulation);

struct ClosedLoopOptions {
  // Between estimates the last one is propagated with the commanded speed and articulation rate
  // through the articulated kinematics (false: held as it was).
  bool propagate = true;
  ServoArticulation servo_articulation = ServoArticulation::kEstimate;
  DegradedReaction on_degraded = DegradedReaction::kCrawl;
  bool react_to_degraded = true;   // false: only an invalid estimate triggers the reaction
  double crawl_speed_mps = 0.5;
  double reaction_sec = 2.0;       // the speed ramps from the route speed to the target in this time
  double hold_max_sec = 1.0;       // hold: steer on the propagated last good estimate this long, then stop
  double resume_sec = 1.0;         // good estimates for this long end the reaction (speed ramps back)

  template <class V>
  void VisitFields(V& v) {
    v("propagate", propagate,
      Field("", "between estimates, propagate the last one with the commanded speed and articulation rate "
                "(false: hold it)"));
    v("servo_articulation", servo_articulation,
      Field("", "closed loop: the steering servo closes on the estimate's articulation or on the hinge's own sensor"));
    v("on_degraded", on_degraded,
      Field("", "reaction to an invalid or degraded estimate: hold (steer on the propagated last good one, "
                "then stop after hold_max_sec), crawl or stop"));
    v("react_to_degraded", react_to_degraded,
      Field("", "the estimate's degraded flag triggers the reaction (false: only an invalid estimate)"));
    v("crawl_speed_mps", crawl_speed_mps, Field("m/s", "crawl speed of the crawl reaction").Range(0, 15));
    v("reaction_sec", reaction_sec,
      Field("s", "time the speed takes to ramp from the route speed to the crawl speed or to a stop").Range(0.05, 60));
    v("hold_max_sec", hold_max_sec, Field("s", "hold: longest dead-reckoning on the last good estimate").Range(0, 60));
    v("resume_sec", resume_sec, Field("s", "good estimates for this long end the reaction").Range(0, 60));
  }
};

// Reaction state the bench reports (road metrics count events and stops).
struct FeedbackStatus {
  double pose_age_sec = 0.0;       // now minus the time of the estimate steered on
  double speed_limit_mps = 0.0;    // the safety reaction's speed limit (route speed when none)
  bool reacting = false;           // the reaction is active
  bool have_estimate = false;      // an estimate has been delivered
  int reaction_events = 0;         // times the reaction started
};

// The pose the follower steers on in closed loop: the last delivered estimate, propagated to
// the current time, and the safety reaction's speed limit. Delivered estimates are the bench's;
// this class never sees truth.
class EstimateFeedback {
 public:
  EstimateFeedback(const ClosedLoopOptions& options, const GeometryOptions& geometry, double route_speed_mps);

  // An estimate becomes available at the current time (its own t_sec may be earlier: latency).
  // Usable when heading and control point are valid (and the articulation, if the servo closes on
  // it); good when usable and not degraded (or degraded is ignored).
  void Deliver(const StateEstimate& estimate);
  // After each physics step of h_sec with these commands applied (propagation and timers).
  void Advance(double h_sec, double speed_cmd_mps, double articulation_rate_cmd_rad_per_sec);

  // The pose at the current time; meaningful once status().have_estimate.
  const FollowerPose& pose() const { return pose_; }
  const FeedbackStatus& status() const { return status_; }
  double time_sec() const { return now_sec_; }

 private:
  struct Command {
    double t_end_sec;
    double h_sec;
    double speed_mps;
    double rate_rad_per_sec;
  };
  void Propagate(FollowerPose* pose, double h_sec, double speed_mps, double rate_rad_per_sec) const;

  ClosedLoopOptions options_;
  GeometryOptions geometry_;
  double route_speed_mps_;
  double now_sec_ = 0.0;
  FollowerPose pose_;
  FeedbackStatus status_;
  bool good_ = false;              // the latest delivered estimate
  double bad_sec_ = 0.0;           // how long estimates have not been good
  double good_sec_ = 0.0;          // how long they have been good
  std::deque<Command> history_;    // commands since the latest estimate's time
};

}  // namespace adt::sim
