#include "core/truck_state.h"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

#include "core/angles.h"

namespace adt {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Angle of the horizontal projection of d and its gradient with respect to d.
double Azimuth(const Eigen::Vector3d& d, Eigen::Vector3d* grad) {
  const double h2 = d.x() * d.x() + d.y() * d.y();
  *grad = h2 > 0.0 ? Eigen::Vector3d(-d.y() / h2, d.x() / h2, 0.0) : Eigen::Vector3d::Zero();
  return std::atan2(d.y(), d.x());
}

// Elevation of d above the horizontal and its gradient with respect to d.
double Elevation(const Eigen::Vector3d& d, Eigen::Vector3d* grad) {
  const double h = d.head<2>().norm();
  const double n2 = d.squaredNorm();
  *grad = h > 0.0 ? Eigen::Vector3d(-d.z() * d.x() / (h * n2), -d.z() * d.y() / (h * n2), h / n2)
                  : Eigen::Vector3d::Zero();
  return std::atan2(d.z(), h);
}

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// Surveyed difference p_JA(b) - p_JA(a) of a section's pair, in the section frame.
Eigen::Vector3d SurveyedPair(const AntennaLayout& layout, int section) {
  return layout.p_JA(2 * section + 1) - layout.p_JA(2 * section);
}

// Gradient of a function of d = p_b - p_a, spread over the 12 stacked positions.
Eigen::Matrix<double, 1, 12> PairRow(int section, const Eigen::Vector3d& grad) {
  Eigen::Matrix<double, 1, 12> row = Eigen::Matrix<double, 1, 12>::Zero();
  row.segment<3>(6 * section) = -grad.transpose();
  row.segment<3>(6 * section + 3) = grad.transpose();
  return row;
}

}  // namespace

double InSectionAngle(const AntennaLayout& layout, int section) {
  const Eigen::Vector3d delta = SurveyedPair(layout, section);
  return std::atan2(delta.y(), delta.x());
}

TruckState TruckStateFromAntennas(const std::array<Eigen::Vector3d, kNumAntennas>& p_A,
                                  const AntennaLayout& layout, ControlPointRotation rotation,
                                  TruckStateJacobian* jac) {
  TruckState out;
  TruckStateJacobian local;
  TruckStateJacobian& j = jac != nullptr ? *jac : local;
  j = TruckStateJacobian();

  const Eigen::Vector3d d[2] = {p_A[1] - p_A[0], p_A[3] - p_A[2]};
  Eigen::Vector3d g_theta[2];
  const double theta[2] = {Azimuth(d[0], &g_theta[0]), Azimuth(d[1], &g_theta[1])};
  const double alpha[2] = {InSectionAngle(layout, 0), InSectionAngle(layout, 1)};
  const bool valid[2] = {d[0].head<2>().norm() > kMinHorizontalPairSeparationM,
                         d[1].head<2>().norm() > kMinHorizontalPairSeparationM};
  const Eigen::Matrix<double, 1, 12> row_psi[2] = {PairRow(0, g_theta[0]), PairRow(1, g_theta[1])};
  const Eigen::Matrix<double, 1, 12> nan_row = Eigen::Matrix<double, 1, 12>::Constant(kNaN);

  out.antenna_azimuth_12_rad = valid[0] ? theta[0] : kNaN;
  out.antenna_azimuth_34_rad = valid[1] ? theta[1] : kNaN;
  out.antenna_azimuth_diff_rad = valid[0] && valid[1] ? WrapToPi(theta[0] - theta[1]) : kNaN;

  out.front_valid = valid[0];
  out.heading_rad = valid[0] ? WrapToPi(theta[0] - alpha[0]) : kNaN;
  j.heading = valid[0] ? row_psi[0] : nan_row;
  out.rear_valid = valid[1];
  out.heading_rear_rad = valid[1] ? WrapToPi(theta[1] - alpha[1]) : kNaN;
  j.heading_rear = valid[1] ? row_psi[1] : nan_row;

  if (!(valid[0] && valid[1])) {
    out.articulation_rad = kNaN;
    j.articulation = nan_row;
    out.p_WC_W = Eigen::Vector3d::Constant(kNaN);
    j.control_point = Eigen::Matrix<double, 3, 12>::Constant(kNaN);
    return out;
  }
  out.articulation_rad = WrapToPi(out.heading_rad - out.heading_rear_rad);
  j.articulation = row_psi[0] - row_psi[1];

  // Lever-arm rotation of each section: Rz(psi) then (kYawTilt) the tilt along the pair.
  const bool tilt = rotation == ControlPointRotation::kYawTilt;
  Eigen::Matrix3d rz[2], drz[2], q[2], dq[2];
  Eigen::Matrix<double, 1, 12> row_tau[2];
  for (int s = 0; s < 2; ++s) {
    const double psi = theta[s] - alpha[s];  // unwrapped: only its sine and cosine are used
    rz[s] = Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    drz[s] << -rz[s](1, 0), -rz[s](1, 1), 0, rz[s](0, 0), rz[s](0, 1), 0, 0, 0, 0;
    q[s] = Eigen::Matrix3d::Identity();
    dq[s] = Eigen::Matrix3d::Zero();
    row_tau[s].setZero();
    if (tilt) {
      const Eigen::Vector3d delta = SurveyedPair(layout, s);
      Eigen::Vector3d unused, g_elev;
      const double tau = Elevation(d[s], &g_elev) - Elevation(delta, &unused);
      const Eigen::Vector3d axis = Eigen::Vector3d(-delta.y(), delta.x(), 0.0).normalized();  // z x delta_xy
      q[s] = Eigen::AngleAxisd(-tau, axis).toRotationMatrix();
      dq[s] = -Skew(axis) * q[s];  // d q / d tau
      row_tau[s] = PairRow(s, g_elev);
    }
  }
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 3, 12> jc = Eigen::Matrix<double, 3, 12>::Zero();
  for (int i = 0; i < kNumAntennas; ++i) {
    const int s = AntennaLayout::OnFront(i) ? 0 : 1;
    const Eigen::Vector3d b = -layout.p_JA(i);  // lever arm B_i: antenna -> joint, section frame
    const Eigen::Vector3d qb = q[s] * b;
    c += p_A[i] + rz[s] * qb;
    jc.block<3, 3>(0, 3 * i) += Eigen::Matrix3d::Identity();
    jc += (drz[s] * qb) * row_psi[s];
    if (tilt) jc += (rz[s] * (dq[s] * b)) * row_tau[s];
  }
  out.p_WC_W = 0.25 * c;
  j.control_point = 0.25 * jc;
  return out;
}

}  // namespace adt
