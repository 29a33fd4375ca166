// The ground the truck drives on: z = h(x, y) in W, smooth (C1) so each wheel needs one contact.
// The kind's surface (flat, a plane of given grade, or h = A sin(2 pi x / L) sin(2 pi y / L)),
// plus an optional crossfall (a lateral grade), an optional raised block with smooth edges and an
// optional ISO 8608 roughness layer.
//
// ISO 8608 roughness (terrain.iso8608_*): the standard classifies a road by the one-sided
// displacement PSD of its profile, Gd(n) = Gd(n0) (n / n0)^-w with n0 = 0.1 cycles/m and w = 2;
// a class's geometric mean Gd(n0) is 16e-6 m^3 for A and four times more per class (E 4096e-6).
// The 2-D field here is isotropic with the two-sided 2-D PSD S2(k) = Gd(n0) n0^2 / 4 * |k|^-3 on the
// annulus min <= |k| <= max: integrating S2 across a line gives back Gd(n) along any straight
// profile, exactly for n well inside the band; near the edges the profile PSD is
// Gd(n) [sqrt(1 - (n/max)^2) - sqrt(max(0, 1 - (n/min)^2))] (oblique waves of the band show up
// below min, and waves above max are cut), so a profile's variance is a little above
// integral(Gd, min, max). Synthesis: one complex normal per grid harmonic from the named random
// stream "terrain/iso8608" of terrain.iso8608_seed (drawn for every harmonic in a fixed order,
// so changing the band never reshuffles the others), one inverse 2-D FFT, the real part; the
// grid is periodic and interpolated by bicubic (Catmull-Rom) patches.
//
// Usage:
//   const adt::sim::Terrain ground(terrain_options);   // synthesises the roughness once
//   double z = ground.Height(x_m, y_m);
//   Eigen::Vector3d n = ground.Normal(x_m, y_m);
#pragma once

#include <Eigen/Core>
#include <vector>

#include "sim/truck/truck_options.h"

namespace adt::sim {

// Gd(n0) of an ISO 8608 class, m^3 (0 for kNone).
double Iso8608Gd0(RoughnessClass roughness_class);
// ISO 8608's reference spatial frequency n0, cycles/m.
inline constexpr double kIso8608N0CyclesPerM = 0.1;

class Terrain {
 public:
  // options must be valid (TerrainOptions::IsValid).
  explicit Terrain(const TerrainOptions& options);

  double Height(double x_m, double y_m) const;
  // Upward unit normal at (x, y).
  Eigen::Vector3d Normal(double x_m, double y_m) const;
  // The roughness layer alone (0 without one), and its gradient (dh/dx, dh/dy) if grad != nullptr.
  double Roughness(double x_m, double y_m, Eigen::Vector2d* grad = nullptr) const;
  const TerrainOptions& options() const { return options_; }

 private:
  TerrainOptions options_;
  int n_ = 0;                 // roughness grid nodes per side (0 = no roughness)
  std::vector<double> grid_;  // row-major, node (i, j) at (i, j) * spacing, periodic
};

// The smooth part alone (kind, crossfall and block, no roughness layer): cheap to call from the
// options without synthesising a grid (e.g. for drawing the ground in a figure).
double TerrainHeight(const TerrainOptions& terrain, double x_m, double y_m);
// The kind's height with the crossfall, without the block or the roughness.
double BaseHeight(const TerrainOptions& terrain, double x_m, double y_m);
// Upward unit normal of the smooth part.
Eigen::Vector3d TerrainNormal(const TerrainOptions& terrain, double x_m, double y_m);

}  // namespace adt::sim
