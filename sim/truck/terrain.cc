#include "sim/truck/terrain.h"

#include <cmath>

#include "core/angles.h"

namespace adt::sim {
namespace {

// Gradient (dh/dx, dh/dy).
Eigen::Vector2d Gradient(const TerrainOptions& t, double x, double y) {
  switch (t.kind) {
    case TerrainKind::kFlat:
      return Eigen::Vector2d::Zero();
    case TerrainKind::kSlope: {
      const double g = t.slope_grade_pct / 100.0;
      const double d = DegToRad(t.slope_direction_deg);
      return Eigen::Vector2d(g * std::cos(d), g * std::sin(d));
    }
    case TerrainKind::kHeightfield: {
      const double k = 2.0 * kPi / t.heightfield_wavelength_m;
      const double a = t.heightfield_amplitude_m;
      return Eigen::Vector2d(a * k * std::cos(k * x) * std::sin(k * y), a * k * std::sin(k * x) * std::cos(k * y));
    }
  }
  return Eigen::Vector2d::Zero();
}

// The block's profile along one axis: 1 on the flat top, 0 outside, a C1 cubic on the edges.
// Returns the value and writes its derivative.
double BlockProfile(double u, double half, double ramp, double* d) {
  const double a = std::abs(u);
  if (a <= half) {
    *d = 0.0;
    return 1.0;
  }
  if (a >= half + ramp) {
    *d = 0.0;
    return 0.0;
  }
  const double s = 1.0 - (a - half) / ramp;  // 1 at the top's edge, 0 at the foot
  *d = -(6.0 * s * (1.0 - s) / ramp) * (u < 0 ? -1.0 : 1.0);
  return s * s * (3.0 - 2.0 * s);
}

// Height of the block and its gradient.
double Bump(const TerrainOptions& t, double x, double y, Eigen::Vector2d* grad) {
  if (t.bump_height_m == 0.0) {
    grad->setZero();
    return 0.0;
  }
  double dx, dy;
  const double half = 0.5 * t.bump_size_m;
  const double px = BlockProfile(x - t.bump_x_m, half, t.bump_ramp_m, &dx);
  const double py = BlockProfile(y - t.bump_y_m, half, t.bump_ramp_m, &dy);
  *grad = t.bump_height_m * Eigen::Vector2d(dx * py, px * dy);
  return t.bump_height_m * px * py;
}

Eigen::Vector2d BaseGradient(const TerrainOptions& t, double x, double y) { return Gradient(t, x, y); }

}  // namespace

double TerrainHeight(const TerrainOptions& t, double x, double y) {
  Eigen::Vector2d unused;
  return BaseHeight(t, x, y) + Bump(t, x, y, &unused);
}

double BaseHeight(const TerrainOptions& t, double x, double y) {
  switch (t.kind) {
    case TerrainKind::kFlat:
      return 0.0;
    case TerrainKind::kSlope: {
      const Eigen::Vector2d g = Gradient(t, x, y);
      return g.x() * x + g.y() * y;
    }
    case TerrainKind::kHeightfield: {
      const double k = 2.0 * kPi / t.heightfield_wavelength_m;
      return t.heightfield_amplitude_m * std::sin(k * x) * std::sin(k * y);
    }
  }
  return 0.0;
}

Eigen::Vector3d TerrainNormal(const TerrainOptions& t, double x, double y) {
  Eigen::Vector2d g_bump;
  Bump(t, x, y, &g_bump);
  const Eigen::Vector2d g = BaseGradient(t, x, y) + g_bump;
  return Eigen::Vector3d(-g.x(), -g.y(), 1.0).normalized();
}

}  // namespace adt::sim
