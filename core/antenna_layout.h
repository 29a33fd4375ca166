// Where the four antennas sit on the truck: the pre-measured geometry the estimator may know
// (the paper's lever arms B_i and baseline lengths L12, L34). Positions are of each antenna's
// phase centre relative to the articulation joint J (the control point), in the frame of the
// section that carries it: antennas 1, 2 on the front frame F, 3, 4 on the rear frame R.
// Section frames: x forward, y left, z up, origin at J when the articulation is zero.
// Any layout is allowed (lateral offsets, different heights, pairs not along the x axis, antenna
// 3 ahead of 4): the truck's heading, articulation and control point are formed through these
// lever arms in core/truck_state.h. What to measure on a real truck: scenarios/README.md,
// "Output quantities and what to measure on the truck".
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

#include "core/fields.h"
#include "core/types.h"

namespace adt {

struct AntennaLayout {
  // Defaults: antennas 1 -> 2 along the front frame's centreline, 2.8 m apart (the paper), on the
  // cab roof (joint ~1.2 m above ground, so ~3.7 m up); 3 -> 4 along the rear frame's centreline on
  // the dump body's front wall and tail.
  std::array<double, 3> p_JA1_F_m = {0.6, 0.0, 2.5};
  std::array<double, 3> p_JA2_F_m = {3.4, 0.0, 2.5};
  std::array<double, 3> p_JA3_R_m = {-5.6, 0.0, 2.3};
  std::array<double, 3> p_JA4_R_m = {-1.4, 0.0, 2.3};

  // Antenna i (0-based) relative to J in its section frame.
  Eigen::Vector3d p_JA(int i) const;
  // True 3-D distances |A2 - A1| and |A4 - A3| (the baseline-length factor's L12, L34).
  double length_12_m() const { return (p_JA(1) - p_JA(0)).norm(); }
  double length_34_m() const { return (p_JA(3) - p_JA(2)).norm(); }
  // True if antenna i is on the front frame.
  static bool OnFront(int i) { return i < 2; }

  template <class V>
  void VisitFields(V& v) {
    // 30 m bounds a truck (~11 m long) with room to spare; a lever arm typed in mm fails here.
    v("p_JA1_F_m", p_JA1_F_m,
      Field("m", "antenna 1 relative to the joint, front frame (x fwd, y left, z up)").Range(-30, 30));
    v("p_JA2_F_m", p_JA2_F_m, Field("m", "antenna 2 relative to the joint, front frame").Range(-30, 30));
    v("p_JA3_R_m", p_JA3_R_m, Field("m", "antenna 3 relative to the joint, rear frame").Range(-30, 30));
    v("p_JA4_R_m", p_JA4_R_m, Field("m", "antenna 4 relative to the joint, rear frame").Range(-30, 30));
  }
  // The two antennas of each section must be at least kMinPairSeparationM apart horizontally in
  // the section frame: the section heading is the azimuth of that separation (heading sigma is
  // about sigma_perp / separation), so coincident or stacked antennas leave it undefined.
  // *why names the key (p_JA2_F_m, p_JA4_R_m) and the reason.
  bool IsValid(std::string* why) const;
  static constexpr double kMinPairSeparationM = 0.3;
};

}  // namespace adt
