// Which satellites an antenna sees, and where: azimuth / elevation over time. The solution-level
// emulator needs only this to build the geometry of a wrong ambiguity fix (G and W of the
// double-difference least squares), so it hides behind a tiny interface; an orbit-based model
// can implement it later without touching the fault models.
//
// SimpleSkyModel is deterministic and needs no ephemeris: satellite k moves at a constant rate on
// a great circle of the unit sky sphere centred on the site (plane and phase drawn once from the
// named stream "gnss/sky/orbits"), with the ~11.97 h GPS period. It reproduces what matters for
// wrong fixes: a handful to a dozen satellites above the mask, slowly changing, so the weak
// direction of the geometry (usually vertical) drifts over minutes.
//
// Usage:
//   adt::gnss::SimpleSkyModel sky(options.sky, scenario_seed);
//   std::vector<adt::gnss::SatelliteLook> looks;
//   sky.Visible(t_sec, &looks);   // satellites above the mask at t_sec, by id
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "sim/gnss/gnss_options.h"

namespace adt::gnss {

struct SatelliteLook {
  int id = 0;
  double azimuth_rad = 0.0;    // clockwise from north
  double elevation_rad = 0.0;  // above the horizon
  // Unit line of sight from the antenna to the satellite in W (ENU).
  Eigen::Vector3d los_W() const;
};

class SkyModel {
 public:
  virtual ~SkyModel() = default;
  // Satellites above the elevation mask at t_sec, ordered by id; `out` is overwritten.
  virtual void Visible(double t_sec, std::vector<SatelliteLook>* out) const = 0;
};

class SimpleSkyModel final : public SkyModel {
 public:
  SimpleSkyModel(const SkyOptions& options, std::uint64_t scenario_seed);
  void Visible(double t_sec, std::vector<SatelliteLook>* out) const override;

 private:
  struct Orbit {
    Eigen::Vector3d a_W, b_W;  // orthonormal basis of the orbit plane (unit sky sphere)
    double phase_rad;
  };
  SkyOptions options_;
  std::vector<Orbit> orbits_;
};

}  // namespace adt::gnss
