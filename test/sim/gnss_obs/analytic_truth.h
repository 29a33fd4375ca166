// An analytic truck for the observation-level tests: the joint drives a circle of radius R at
// speed v, the front section points along the path and the rear trails with a sinusoidal
// articulation; antennas at the default layout.
#pragma once

#include <cmath>
#include <vector>

#include "core/antenna_layout.h"
#include "core/types.h"

namespace adt::gnss_obs::test {

inline std::vector<TruthSample> CircleTruth(std::size_t epochs, double rate_hz, double speed_mps = 2.78,
                                            double radius_m = 20.0, double articulation_amp_rad = 0.2) {
  const AntennaLayout layout;
  std::vector<TruthSample> truths(epochs);
  for (std::size_t k = 0; k < epochs; ++k) {
    const double t = k / rate_hz;
    TruthSample& s = truths[k];
    s.t_sec = t;
    const double phi = speed_mps * t / radius_m;
    const Eigen::Vector3d p_J(radius_m * std::sin(phi), radius_m * (1.0 - std::cos(phi)), 1.2);
    const double heading_f = phi;
    const double gamma = articulation_amp_rad * std::sin(0.2 * t);
    const double heading_r = heading_f - gamma;
    s.X_WF = Eigen::Translation3d(p_J) * Eigen::AngleAxisd(heading_f, Eigen::Vector3d::UnitZ());
    s.X_WR = Eigen::Translation3d(p_J) * Eigen::AngleAxisd(heading_r, Eigen::Vector3d::UnitZ());
    for (int a = 0; a < kNumAntennas; ++a) {
      s.p_WA_W[a] = (AntennaLayout::OnFront(a) ? s.X_WF : s.X_WR) * layout.p_JA(a);
    }
    s.p_WC_W = p_J;
    s.articulation_rad = gamma;
    s.heading_rad = heading_f;
    s.heading_rear_rad = heading_r;
    s.speed_mps = speed_mps;
  }
  return truths;
}

}  // namespace adt::gnss_obs::test
