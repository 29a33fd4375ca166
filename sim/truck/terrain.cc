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

}  // namespace

double TerrainHeight(const TerrainOptions& t, double x, double y) {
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
  const Eigen::Vector2d g = Gradient(t, x, y);
  return Eigen::Vector3d(-g.x(), -g.y(), 1.0).normalized();
}

}  // namespace adt::sim
