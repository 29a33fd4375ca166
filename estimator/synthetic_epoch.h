// Synthetic GNSS epochs from an analytic truck pose (yaw, articulation, optional pitch and roll), for the estimator's tests and
// benchmark (the full emulator lives in sim/gnss, which the estimator may not link). Noise is
// drawn from the reported covariances, scaled by noise_scale (0 gives exact measurements with
// honest, non-zero reported covariances).
//
// Usage:
//   adt::RandomStream rng(42, "est/test");
//   SyntheticPose pose{{10, 20, 0}, DegToRad(30), DegToRad(-12)};
//   adt::GnssEpoch epoch = MakeSyntheticEpoch(layout, pose, SyntheticNoise{}, &rng);
#pragma once

#include <Eigen/Core>
#include <array>

#include "core/antenna_layout.h"
#include "core/rng.h"
#include "core/types.h"

namespace adt::est {

struct SyntheticPose {
  Eigen::Vector3d p_WJ_W = Eigen::Vector3d::Zero();  // articulation joint (control point)
  double heading_front_rad = 0.0;                    // yaw of the front frame, CCW from east
  double articulation_rad = 0.0;                     // front yaw - rear yaw
  double pitch_front_rad = 0.0;                      // nose-up positive; rotation Rz(yaw) Ry(-pitch)
  double pitch_rear_rad = 0.0;
  double roll_front_rad = 0.0;                       // about the section's x axis: Rz Ry(-pitch) Rx(roll)
  double roll_rear_rad = 0.0;
};

struct SyntheticNoise {
  SyntheticNoise() { clas_fault_W.fill(Eigen::Vector3d::Zero()); }
  double noise_scale = 1.0;  // multiplies every drawn error; 0 = exact measurements
  double clas_sigma_h_m = 0.025;
  double clas_sigma_v_m = 0.06;
  double clas_common_fraction = 0.0;  // share of CLAS variance common to all antennas
  // Baseline errors as a moving-base receiver makes them: one carrier error per antenna (sd
  // mb_sigma / sqrt 2 each), baseline (a, b) = e_b - e_a, so the six close their triangles.
  // false: independent per pair.
  bool mb_per_antenna = false;
  double mb_sigma_h_m = 0.005;
  double mb_sigma_v_m = 0.01;
  double rtk_sigma_m = 0.01;
  Eigen::Vector3d clas_jump_W = Eigen::Vector3d::Zero();  // added to every CLAS solution, unreported
  std::array<Eigen::Vector3d, kNumAntennas> clas_fault_W;  // per antenna, unreported
  FixStatus clas_status = FixStatus::kFix;
  FixStatus mb_status = FixStatus::kFix;
  FixStatus rtk_status = FixStatus::kFix;
};

// Antenna phase centres: p_WA_i = p_WJ + Rz(yaw) Ry(-pitch) p_JA(i) with i's section's angles.
std::array<Eigen::Vector3d, kNumAntennas> SyntheticAntennaPositions(const adt::AntennaLayout& layout,
                                                                     const SyntheticPose& pose);

adt::GnssEpoch MakeSyntheticEpoch(const adt::AntennaLayout& layout, const SyntheticPose& pose,
                                  const SyntheticNoise& noise, adt::RandomStream* rng);

// A random pose: joint uniform in a 200 m square, any heading, articulation within +-45 deg.
SyntheticPose RandomPose(adt::RandomStream* rng);

}  // namespace adt::est
