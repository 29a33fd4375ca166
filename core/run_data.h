// Everything one run produced, in memory: what the figures are drawn from and what the CSV
// readers rebuild from a results directory (so `adtbench plot DIR` redraws without rerunning).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/antenna_layout.h"
#include "core/types.h"

namespace adt {

// Plan-view dimensions for drawing the truck (filled from the truck options by the bench).
struct TruckShape {
  double front_length_m = 6.0;        // front frame outline, joint to bumper
  double rear_length_m = 6.5;         // rear frame outline, joint to tail
  double width_m = 3.0;
  double wheel_radius_m = 0.87;
  double wheel_width_m = 0.75;
  double track_m = 2.7;
  std::vector<double> front_axle_x_m = {3.4};           // axle positions in F (x forward of J)
  std::vector<double> rear_axle_x_m = {-2.6, -4.3};     // axle positions in R
  double gap_m = 0.4;                                   // clearance either side of the joint
};

struct RunData {
  std::string name;                        // run name (scenario name)
  std::vector<TruthSample> truth;          // one per GNSS epoch
  std::vector<GnssEpoch> gnss;             // same length as truth
  std::vector<GnssErrorTruth> gnss_errors; // same length as truth
  std::vector<std::string> methods;        // e.g. clas_only, proposed, rtk_reference
  std::vector<std::vector<StateEstimate>> estimates;  // [method][epoch]
  std::vector<Eigen::Vector2d> reference_path_W;      // route reference path (E, N), m
  AntennaLayout antennas;
  TruckShape shape;
};

}  // namespace adt
