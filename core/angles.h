// Angle helpers. All angles inside the bench are radians; degrees appear only in files meant
// for people (YAML, reports) and carry `_deg` in their names.
#pragma once

#include <cmath>

namespace adt {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double DegToRad(double deg) { return deg * kPi / 180.0; }
inline constexpr double RadToDeg(double rad) { return rad * 180.0 / kPi; }

// Wraps to (-pi, pi].
inline double WrapToPi(double a) {
  double w = std::remainder(a, 2.0 * kPi);  // in [-pi, pi]
  if (w <= -kPi) w += 2.0 * kPi;
  return w;
}

}  // namespace adt
