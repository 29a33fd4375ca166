#include "core/antenna_layout.h"

#include <Eigen/Geometry>

namespace adt {

Eigen::Vector3d AntennaLayout::p_JA(int i) const {
  const std::array<double, 3>& a = i == 0 ? p_JA1_F_m : i == 1 ? p_JA2_F_m : i == 2 ? p_JA3_R_m : p_JA4_R_m;
  return Eigen::Vector3d(a[0], a[1], a[2]);
}

bool AntennaLayout::IsValid(std::string* why) const {
  auto horizontal = [](const Eigen::Vector3d& d) { return d.head<2>().norm(); };
  if (horizontal(p_JA(1) - p_JA(0)) < 0.3) {
    *why = "antennas 1 and 2 must be at least 0.3 m apart horizontally";
    return false;
  }
  if (horizontal(p_JA(3) - p_JA(2)) < 0.3) {
    *why = "antennas 3 and 4 must be at least 0.3 m apart horizontally";
    return false;
  }
  return true;
}

}  // namespace adt
