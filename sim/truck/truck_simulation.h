// The ODE simulation of a six-wheeled articulated dump truck that produces the bench's ground
// truth (adt::TruthSample, conventions in core/types.h).
//
// Model: two rigid bodies (front and rear sections) joined at the articulation joint J by a
// hinge about the vertical axis (or, with oscillation enabled, a universal joint that also lets
// the sections roll against each other). The hinge is driven like a hydraulic steering system:
// a velocity servo whose rate, angle and torque are limited. The six wheels (front axle, rear
// tandem bogie) are contact points computed analytically against the terrain height function
// (one ODE contact per wheel per step, no collision detection): friction direction 1 along the
// rolling direction carries rolling resistance and brakes, direction 2 is the tyre's lateral
// force with force-dependent slip slip2 = |v| / C_alpha, and the soft ERP/CFM come from the
// tyre's vertical stiffness and damping. Wheels have no spin degree of freedom: drive torque is
// split equally over the six wheels (differentials) and applied as force T / r at each contact,
// each wheel limited to the traction mu N it has. A route follower (pure pursuit on the front
// axle centre, inverted through the articulated kinematics of route.h) and a PI speed
// controller with a feed-forward of the grade under the wheels drive it.
//
// Optionally (truck.cab.enabled) the operator cab is a third body on spring-damper mounts on the
// front frame; antennas 1 and 2 may ride on it (truck.cab.antenna*_on_cab) and then move relative
// to the chassis. The terrain (sim/truck/terrain.h) may carry an ISO 8608 roughness layer,
// synthesised once when the simulation is built (~0.3 s CPU for the default 1024^2 grid).
//
// Before t = 0 the truck settles on the route start (front axle centre on the first path point,
// aligned with the path, brakes on) so truth has no start-up transient.
//
// Usage:
//   adt::sim::TruckSimulation sim(truck_options, terrain_options, route_options);
//   for (int k = 0; k <= 1200; ++k) {
//     sim.AdvanceTo(k / 3.0);             // physics steps up to exactly t
//     adt::TruthSample truth = sim.Truth();  // truth.t_sec == k / 3.0
//   }
// Sample times off the physics grid cost one shorter step each (the grid k * step_sec is kept);
// times on it take exactly the whole steps.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/types.h"
#include "sim/truck/route_follower.h"
#include "sim/truck/truck_options.h"

namespace adt::sim {

class TruckSimulation {
 public:
  // Throws adt::InputError naming the key if an option is invalid or the route is not drivable
  // (e.g. a lobe tighter than the articulation limit allows).
  TruckSimulation(const TruckOptions& truck, const TerrainOptions& terrain, const RouteOptions& route);
  // The constructor's option checks alone (same InputError), without building and settling the
  // ODE world: what `validate` and every scenario load run.
  static void CheckOptions(const TruckOptions& truck, const TerrainOptions& terrain, const RouteOptions& route);
  ~TruckSimulation();
  TruckSimulation(const TruckSimulation&) = delete;
  TruckSimulation& operator=(const TruckSimulation&) = delete;

  // Steps the physics to exactly t_sec (never goes back): whole steps on the grid, then one
  // shorter step if t_sec is off it. Throws adt::RunError on a blow-up (non-finite state, runaway
  // speed, a flipped section), naming the time and the quantity, and when the truck cannot hold
  // the commanded speed (a stall or a slide beyond drive.stall_detect_sec, rolling backwards with
  // drive applied), naming the time and the grade.
  void AdvanceTo(double t_sec);

  // Truth at the current physics time (no side effects).
  TruthSample Truth() const;
  double time_sec() const;
  std::uint64_t physics_steps() const;  // steps since t = 0, short ones included (settling excluded)
  // The front axle centre's reference path (E, N), densely sampled.
  std::vector<Eigen::Vector2d> ReferencePath() const;

  // Manual driving for tests and tools: replaces the route follower by a constant speed and
  // articulation command (still limited by the actuator and the drive). ClearManualCommand()
  // hands control back to the route follower.
  void SetManualCommand(double speed_mps, double articulation_rad);
  void ClearManualCommand();
  // Front axle centre (wheel-centre height) in W: the point the route follower steers.
  Eigen::Vector3d FrontAxleCentre() const;
  // The articulation command after the follower and the angle limit, rad.
  double articulation_command_rad() const;

  // Closed loop: from now on the route follower steers on the estimates given to DeliverEstimate
  // (held, or propagated, between them; route_follower.h) instead of the truck's own pose, with
  // the options' safety reaction; the truck stands until the first estimate arrives. Open loop
  // (never called) is bit for bit the follower on truth.
  void EnableClosedLoop(const ClosedLoopOptions& options);
  // An estimate available at the current time (its t_sec may be older: the estimator's latency).
  void DeliverEstimate(const StateEstimate& estimate);
  // The closed loop's reaction status (nullptr in open loop).
  const FeedbackStatus* closed_loop_status() const;

  // The controllers' demands: the last speed command, and the peak |articulation rate| the servo
  // asked for (before the hydraulic rate limit) since the previous call, which resets it.
  struct ControlSample {
    double speed_cmd_mps = 0.0;
    double articulation_cmd_rad = 0.0;
    double peak_rate_demand_rad_per_sec = 0.0;
  };
  ControlSample TakeControlSample();

  // Test hook: corrupts the state with a NaN so the next AdvanceTo must throw RunError.
  void InjectNanForTest();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace adt::sim
