// Reference paths and the articulated-steering kinematics the route follower inverts.
//
// A route is turned into a dense polyline for the front axle centre (0.1 m spacing), closed
// (figure8, circle) or open (straight, waypoints, static). The kinematic articulated model
// (front axle point F, heading theta_f, articulation gamma = theta_f - theta_r, l_f = F -> joint,
// l_r = joint -> rear axle): in a steady turn the front axle moves on a circle of curvature
//   kappa_f = sin(gamma) / (l_f cos(gamma) + l_r),
// whose inverse is ArticulationForCurvature(). The steady-turn test pins this against ODE.
//
// Usage:
//   adt::sim::ReferencePath path = adt::sim::BuildReferencePath(route_options);
//   double gamma = adt::sim::ArticulationForCurvature(1.0 / 20.0, 3.4, 3.45);
#pragma once

#include <Eigen/Core>
#include <vector>

#include "sim/truck/truck_options.h"

namespace adt::sim {

struct ReferencePath {
  std::vector<Eigen::Vector2d> points_W;  // E, N; spacing <= 0.1 m
  bool closed = false;                    // last point connects back to the first
  double length_m = 0.0;                  // total length (including the closing segment)
  double start_heading_rad = 0.0;         // tangent at the first point, CCW from east
};

// The path of RouteOptions (validated). A static route is a 10 m stub along heading_deg, which
// only fixes where and how the truck stands.
ReferencePath BuildReferencePath(const RouteOptions& route);

// Front-axle path curvature of a steady turn at articulation gamma (rad), positive = left.
double CurvatureForArticulation(double articulation_rad, double l_f_m, double l_r_m);
// Inverse of CurvatureForArticulation: gamma = atan(k l_f) + asin(k l_r / sqrt(1 + k^2 l_f^2)),
// odd in kappa. Returns NaN if |kappa| is beyond what any articulation < 90 deg can reach.
double ArticulationForCurvature(double curvature_per_m, double l_f_m, double l_r_m);

// Distance from p to the polyline (closed or open), and the index of the nearest point.
double DistanceToPath(const ReferencePath& path, const Eigen::Vector2d& p_W, int* nearest_index = nullptr);

}  // namespace adt::sim
