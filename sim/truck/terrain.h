// The analytic ground the truck drives on: z = h(x, y) in W, smooth so each wheel needs one
// contact. Flat (h = 0), a plane of given grade, or a smooth "heightfield"
// h = A sin(2 pi x / L) sin(2 pi y / L); plus an optional raised block with smooth edges.
//
// Usage: double z = adt::sim::TerrainHeight(terrain, x, y);
#pragma once

#include <Eigen/Core>

#include "sim/truck/truck_options.h"

namespace adt::sim {

double TerrainHeight(const TerrainOptions& terrain, double x_m, double y_m);
// The kind's height without the optional block.
double BaseHeight(const TerrainOptions& terrain, double x_m, double y_m);
// Upward unit normal at (x, y).
Eigen::Vector3d TerrainNormal(const TerrainOptions& terrain, double x_m, double y_m);

}  // namespace adt::sim
