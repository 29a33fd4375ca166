#include "core/antenna_layout.h"

#include <Eigen/Geometry>
#include <cmath>
#include <sstream>

namespace adt {

Eigen::Vector3d AntennaLayout::p_JA(int i) const {
  const std::array<double, 3>& a = i == 0 ? p_JA1_F_m : i == 1 ? p_JA2_F_m : i == 2 ? p_JA3_R_m : p_JA4_R_m;
  return Eigen::Vector3d(a[0], a[1], a[2]);
}

bool AntennaLayout::IsValid(std::string* why) const {
  struct Section {
    int a, b;
    const char* key;    // the second antenna's key: the one a user most likely mistyped
    const char* frame;
    const char* quantity;
  };
  static constexpr Section kSections[2] = {{0, 1, "p_JA2_F_m", "front", "front heading"},
                                           {2, 3, "p_JA4_R_m", "rear", "rear heading (and the articulation)"}};
  for (const Section& s : kSections) {
    const Eigen::Vector3d delta = p_JA(s.b) - p_JA(s.a);
    if (!delta.allFinite()) {
      *why = std::string(s.key) + ": must be finite";
      return false;
    }
    const double horizontal_m = delta.head<2>().norm();
    if (horizontal_m < kMinPairSeparationM) {
      std::ostringstream os;
      os << s.key << ": antennas " << s.a + 1 << " and " << s.b + 1 << " are " << horizontal_m
         << " m apart horizontally in the " << s.frame << " frame"
         << (delta.norm() < kMinPairSeparationM ? " (they nearly coincide)" : " (one above the other)")
         << "; the " << s.quantity << " is the azimuth of that separation and needs at least "
         << kMinPairSeparationM << " m";
      *why = os.str();
      return false;
    }
  }
  return true;
}

}  // namespace adt
