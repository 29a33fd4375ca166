// The road figure of a run: where the truck's axles went against the route (truth).
// Left: the route seen from above with the corridors of the road metrics drawn around it and the
// front axle's path; right: the cross-track error of the front axle and the rear bogie against
// time, the corridor half-widths as lines, injected-fault spans shaded and the closed loop's
// safety reaction marked along the bottom.
//
// Usage:
//   adt::render::RoadFigureData d;  // route, corridors, per-epoch series
//   adt::render::WriteRoadFigure(d, "plots/road.png");
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace adt::render {

struct RoadFigureData {
  std::string title;
  std::vector<Eigen::Vector2d> route_W;          // the front axle's reference path (E, N), m
  bool closed = false;
  std::vector<double> corridor_half_widths_m;
  std::vector<double> t_sec;                     // per epoch
  std::vector<double> front_xte_m;               // signed, left positive
  std::vector<double> rear_xte_m;
  std::vector<Eigen::Vector2d> p_front_W;        // front axle centre (E, N)
  std::vector<char> fault;                       // an injected fault is active (1) at the epoch
  std::vector<char> reacting;                    // the safety reaction is active (1)
};

// Writes the PNG (atomically); throws RunError if it cannot be written.
void WriteRoadFigure(const RoadFigureData& data, const std::string& png_path);

// [start, end) spans where `flags` is set, on the time axis `t_sec` (the end of a span is the
// next epoch's time, or the last time).
std::vector<std::pair<double, double>> FlagSpans(const std::vector<double>& t_sec, const std::vector<char>& flags);

}  // namespace adt::render
