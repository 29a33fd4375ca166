#include "estimator/synthetic_epoch.h"

#include <cmath>

#include "core/angles.h"

namespace adt::est {

std::array<Eigen::Vector3d, kNumAntennas> SyntheticAntennaPositions(const adt::AntennaLayout& layout,
                                                                     const SyntheticPose& pose) {
  std::array<Eigen::Vector3d, kNumAntennas> p;
  const double yaw[2] = {pose.heading_front_rad, pose.heading_front_rad - pose.articulation_rad};
  const double pitch[2] = {pose.pitch_front_rad, pose.pitch_rear_rad};
  const double roll[2] = {pose.roll_front_rad, pose.roll_rear_rad};
  for (int i = 0; i < kNumAntennas; ++i) {
    const int s = i < 2 ? 0 : 1;
    const Eigen::Matrix3d r = (Eigen::AngleAxisd(yaw[s], Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(-pitch[s], Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(roll[s], Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    p[i] = pose.p_WJ_W + r * layout.p_JA(i);
  }
  return p;
}

adt::GnssEpoch MakeSyntheticEpoch(const adt::AntennaLayout& layout, const SyntheticPose& pose,
                                  const SyntheticNoise& noise, adt::RandomStream* rng) {
  const auto p = SyntheticAntennaPositions(layout, pose);
  adt::GnssEpoch e;
  auto gauss = [&](double h, double v) {
    const double x = rng->Normal(), y = rng->Normal(), z = rng->Normal();
    return Eigen::Vector3d(h * x, h * y, v * z);
  };
  const double fc = noise.clas_common_fraction;
  const Eigen::Vector3d common =
      noise.noise_scale * std::sqrt(fc) * gauss(noise.clas_sigma_h_m, noise.clas_sigma_v_m);
  for (int i = 0; i < kNumAntennas; ++i) {
    PositionSolution& c = e.clas[i];
    c.p_W = p[i] + common + noise.noise_scale * std::sqrt(1.0 - fc) * gauss(noise.clas_sigma_h_m, noise.clas_sigma_v_m) +
            noise.clas_jump_W + noise.clas_fault_W[i];
    c.cov_W = Eigen::Vector3d(noise.clas_sigma_h_m * noise.clas_sigma_h_m, noise.clas_sigma_h_m * noise.clas_sigma_h_m,
                              noise.clas_sigma_v_m * noise.clas_sigma_v_m)
                  .asDiagonal();
    c.status = noise.clas_status;
    PositionSolution& r = e.rtk[i];
    r.p_W = p[i] + noise.noise_scale * gauss(noise.rtk_sigma_m, noise.rtk_sigma_m);
    r.cov_W = Eigen::Matrix3d::Identity() * noise.rtk_sigma_m * noise.rtk_sigma_m;
    r.status = noise.rtk_status;
  }
  std::array<Eigen::Vector3d, kNumAntennas> carrier;
  for (auto& c : carrier) {
    c = noise.mb_per_antenna ? Eigen::Vector3d(std::sqrt(0.5) * gauss(noise.mb_sigma_h_m, noise.mb_sigma_v_m))
                             : Eigen::Vector3d::Zero();
  }
  for (int m = 0; m < kNumPairs; ++m) {
    BaselineSolution& b = e.moving_base[m];
    const Eigen::Vector3d error = noise.mb_per_antenna ? Eigen::Vector3d(carrier[kPairs[m].rover] - carrier[kPairs[m].base])
                                                       : gauss(noise.mb_sigma_h_m, noise.mb_sigma_v_m);
    b.b_W = p[kPairs[m].rover] - p[kPairs[m].base] + noise.noise_scale * error;
    b.cov_W = Eigen::Vector3d(noise.mb_sigma_h_m * noise.mb_sigma_h_m, noise.mb_sigma_h_m * noise.mb_sigma_h_m,
                              noise.mb_sigma_v_m * noise.mb_sigma_v_m)
                  .asDiagonal();
    b.status = noise.mb_status;
    b.ratio = 10.0;
  }
  return e;
}

SyntheticPose RandomPose(adt::RandomStream* rng) {
  SyntheticPose pose;
  pose.p_WJ_W = Eigen::Vector3d(rng->Uniform(-100, 100), rng->Uniform(-100, 100), rng->Uniform(-5, 5));
  pose.heading_front_rad = rng->Uniform(-kPi, kPi);
  pose.articulation_rad = rng->Uniform(-DegToRad(45), DegToRad(45));
  return pose;
}

}  // namespace adt::est
