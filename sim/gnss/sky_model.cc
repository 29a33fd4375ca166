#include "sim/gnss/sky_model.h"

#include <cmath>

#include "core/angles.h"
#include "core/rng.h"

namespace adt::gnss {

Eigen::Vector3d SatelliteLook::los_W() const {
  const double c = std::cos(elevation_rad);
  return {c * std::sin(azimuth_rad), c * std::cos(azimuth_rad), std::sin(elevation_rad)};
}

SimpleSkyModel::SimpleSkyModel(const SkyOptions& options, std::uint64_t seed) : options_(options) {
  RandomStream stream(seed, "gnss/sky/orbits");
  for (int k = 0; k < options_.num_satellites; ++k) {
    // A plane normal uniform on the sphere, then any orthonormal basis of the plane.
    const double z = stream.Uniform(-1.0, 1.0);
    const double phi = stream.Uniform(0.0, 2.0 * kPi);
    const double r = std::sqrt(1.0 - z * z);
    const Eigen::Vector3d n(r * std::cos(phi), r * std::sin(phi), z);
    const Eigen::Vector3d helper = std::abs(n.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
    const Eigen::Vector3d a = n.cross(helper).normalized();
    orbits_.push_back({a, n.cross(a), stream.Uniform(0.0, 2.0 * kPi)});
  }
}

void SimpleSkyModel::Visible(double t_sec, std::vector<SatelliteLook>* out) const {
  out->clear();
  const double omega = 2.0 * kPi / options_.period_sec;
  const double sin_mask = std::sin(DegToRad(options_.elevation_mask_deg));
  for (std::size_t k = 0; k < orbits_.size(); ++k) {
    const double angle = orbits_[k].phase_rad + omega * t_sec;
    const Eigen::Vector3d u = std::cos(angle) * orbits_[k].a_W + std::sin(angle) * orbits_[k].b_W;
    if (u.z() < sin_mask) continue;
    SatelliteLook look;
    look.id = static_cast<int>(k) + 1;
    look.elevation_rad = std::asin(std::min(1.0, u.z()));
    look.azimuth_rad = std::atan2(u.x(), u.y());
    out->push_back(look);
  }
}

}  // namespace adt::gnss
