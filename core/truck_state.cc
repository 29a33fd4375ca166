#include "core/truck_state.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <unsupported/Eigen/AutoDiff>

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


// ---- kAttitude: the closed form, templated so forward-mode differentiation gives its Jacobian.

template <class T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <class T>
using Mat3 = Eigen::Matrix<T, 3, 3>;

// Rotation by angle about a unit axis (Rodrigues).
template <class T>
Mat3<T> AxisAngle(const Vec3<T>& u, const T& angle) {
  using std::cos;
  using std::sin;
  Mat3<T> k;
  k << T(0), -u.z(), u.y(), u.z(), T(0), -u.x(), -u.y(), u.x(), T(0);
  const T s = sin(angle);
  const T c1 = T(1) - cos(angle);
  return Mat3<T>::Identity() + k * s + (k * k) * c1;
}

template <class T>
struct SectionAttitude {
  Mat3<T> R;        // section -> W
  Vec3<T> p_WJ;     // the joint from this section's antennas
  Vec3<T> u;        // measured pair direction (unit)
};

// Section s's rotation with roll phi about its measured pair, and the joint it puts.
template <class T>
SectionAttitude<T> SectionWithRoll(const Vec3<T>& pa, const Vec3<T>& pb, const T& phi, const AntennaLayout& layout,
                                   int s) {
  using std::atan2;
  using std::sqrt;
  const Eigen::Vector3d delta = SurveyedPair(layout, s);
  const Vec3<T> d = pb - pa;
  const T h = sqrt(d.x() * d.x() + d.y() * d.y());
  const T len = sqrt(d.x() * d.x() + d.y() * d.y() + d.z() * d.z());
  const T psi = atan2(d.y(), d.x()) - T(std::atan2(delta.y(), delta.x()));
  const T tau = atan2(d.z(), h) - T(std::atan2(delta.z(), delta.head<2>().norm()));
  const Vec3<T> n = Eigen::Vector3d(-delta.y(), delta.x(), 0.0).normalized().cast<T>();
  SectionAttitude<T> out;
  out.u = d / len;
  out.R = AxisAngle<T>(out.u, phi) * AxisAngle<T>(Vec3<T>(T(0), T(0), T(1)), psi) * AxisAngle<T>(n, -tau);
  const Vec3<T> a = layout.p_JA(2 * s).cast<T>();
  const Vec3<T> b = layout.p_JA(2 * s + 1).cast<T>();
  out.p_WJ = ((pa - out.R * a) + (pb - out.R * b)) * T(0.5);
  return out;
}

// Outputs of the attitude form as one vector: heading, heading_rear, C (3), residual r (3), the
// sections' rolls atan2(R21, R22) (what an inclinometer reads).
template <class T>
Eigen::Matrix<T, 10, 1> AttitudeOutputs(const std::array<Vec3<T>, kNumAntennas>& p, const T& phi_f, const T& phi_r,
                                       const AntennaLayout& layout, SectionAttitude<T>* front = nullptr,
                                       SectionAttitude<T>* rear = nullptr) {
  using std::atan2;
  const SectionAttitude<T> f = SectionWithRoll<T>(p[0], p[1], phi_f, layout, 0);
  const SectionAttitude<T> r = SectionWithRoll<T>(p[2], p[3], phi_r, layout, 1);
  Eigen::Matrix<T, 10, 1> y;
  y(0) = atan2(f.R(1, 0), f.R(0, 0));
  y(1) = atan2(r.R(1, 0), r.R(0, 0));
  y.template segment<3>(2) = (f.p_WJ + r.p_WJ) * T(0.5);
  y.template segment<3>(5) = f.p_WJ - r.p_WJ;
  y(8) = atan2(f.R(2, 1), f.R(2, 2));
  y(9) = atan2(r.R(2, 1), r.R(2, 2));
  if (front != nullptr) *front = f;
  if (rear != nullptr) *rear = r;
  return y;
}

// Outputs of the attitude form and their partials in (p, phi_F, phi_R), 10 x 14.
Eigen::Matrix<double, 10, 14> AttitudePartials(const std::array<Eigen::Vector3d, kNumAntennas>& p_A,
                                               const Eigen::Vector2d& phi, const AntennaLayout& layout) {
  using Ad = Eigen::AutoDiffScalar<Eigen::Matrix<double, 14, 1>>;
  std::array<Vec3<Ad>, kNumAntennas> p_ad;
  for (int i = 0; i < kNumAntennas; ++i) {
    for (int k = 0; k < 3; ++k) p_ad[i](k) = Ad(p_A[i](k), 14, 3 * i + k);
  }
  const Ad phi_f(phi(0), 14, 12), phi_r(phi(1), 14, 13);
  const Eigen::Matrix<Ad, 10, 1> y_ad = AttitudeOutputs<Ad>(p_ad, phi_f, phi_r, layout);
  Eigen::Matrix<double, 10, 14> dy;
  for (int k = 0; k < 10; ++k) dy.row(k) = y_ad(k).derivatives().transpose();
  return dy;
}

// Solves the two rolls and fills the attitude outputs and their Jacobian.
void SolveAttitude(const std::array<Eigen::Vector3d, kNumAntennas>& p_A, const AntennaLayout& layout,
                   const AttitudeOptions& opt, TruckState* out, TruckStateJacobian* j) {
  const double prior_w = 1.0 / (opt.roll_prior_sigma_rad * opt.roll_prior_sigma_rad);
  const double s2 = opt.joint_mismatch_sigma_m * opt.joint_mismatch_sigma_m;
  Eigen::Matrix3d w = Eigen::Matrix3d::Identity() / s2;  // information of the mismatch r
  if (opt.antenna_covariance_m2 != nullptr) {
    const Eigen::Matrix<double, 3, 12> dr_dp = AttitudePartials(p_A, Eigen::Vector2d::Zero(), layout).block<3, 12>(5, 0);
    const Eigen::Matrix3d cov_r = dr_dp * (*opt.antenna_covariance_m2) * dr_dp.transpose() + s2 * Eigen::Matrix3d::Identity();
    w = cov_r.ldlt().solve(Eigen::Matrix3d::Identity());
  }
  const Eigen::Vector3d m[2] = {0.5 * (layout.p_JA(0) + layout.p_JA(1)), 0.5 * (layout.p_JA(2) + layout.p_JA(3))};
  Eigen::Vector2d phi = Eigen::Vector2d::Zero();
  Eigen::Matrix<double, 3, 2> j_phi;
  SectionAttitude<double> f, r;
  Eigen::Matrix<double, 10, 1> y;
  // Inclinometers: a residual (roll_s - reading) / sigma per section that has one.
  const double reading[2] = {opt.inclinometer_roll_front_rad, opt.inclinometer_roll_rear_rad};
  const double incl_w = 1.0 / (opt.inclinometer_sigma_rad * opt.inclinometer_sigma_rad);
  // d roll_s / d phi_s (a central difference: smooth, and only the solver's step depends on it).
  auto droll = [&](int s) {
    const double hh = 1e-7;
    const int a = 2 * s;
    const Eigen::Matrix3d rp = SectionWithRoll<double>(p_A[a], p_A[a + 1], phi(s) + hh, layout, s).R;
    const Eigen::Matrix3d rm = SectionWithRoll<double>(p_A[a], p_A[a + 1], phi(s) - hh, layout, s).R;
    return WrapToPi(std::atan2(rp(2, 1), rp(2, 2)) - std::atan2(rm(2, 1), rm(2, 2))) / (2 * hh);
  };
  auto add_inclinometers = [&](Eigen::Matrix2d* h, Eigen::Vector2d* g) {
    for (int s = 0; s < 2; ++s) {
      if (!std::isfinite(reading[s])) continue;
      const double d = droll(s);
      (*h)(s, s) += incl_w * d * d;
      if (g != nullptr) (*g)(s) += incl_w * d * WrapToPi(y(8 + s) - reading[s]);
    }
  };
  // The cost the iteration minimises: whitened joint mismatch, roll prior, inclinometers.
  auto cost = [&](const Eigen::Vector2d& q) {
    SectionAttitude<double> fq, rq;
    const Eigen::Matrix<double, 10, 1> yq = AttitudeOutputs<double>(p_A, q(0), q(1), layout, &fq, &rq);
    const Eigen::Vector3d rr = yq.segment<3>(5);
    double c = rr.dot(w * rr) + prior_w * q.squaredNorm();
    for (int s = 0; s < 2; ++s) {
      if (std::isfinite(reading[s])) c += incl_w * std::pow(WrapToPi(yq(8 + s) - reading[s]), 2);
    }
    return c;
  };
  // Gauss-Newton on two unknowns; from the least tilt (phi = 0) a rigid truck's rolls converge
  // quadratically where they are seen. 30 iterations bound the weakly seen cases.
  auto iterate = [&](Eigen::Vector2d start) {
    phi = start;
    for (int it = 0; it < 30; ++it) {
      y = AttitudeOutputs<double>(p_A, phi(0), phi(1), layout, &f, &r);
      j_phi.col(0) = -f.u.cross(f.R * m[0]);
      j_phi.col(1) = r.u.cross(r.R * m[1]);
      Eigen::Matrix2d h = j_phi.transpose() * w * j_phi + prior_w * Eigen::Matrix2d::Identity();
      Eigen::Vector2d g = j_phi.transpose() * w * y.segment<3>(5) + prior_w * phi;
      add_inclinometers(&h, &g);
      Eigen::Vector2d step = -h.ldlt().solve(g);
      // Backtracking on the cost: full steps can overshoot where the rolls are barely seen, and
      // then where the iteration ends depends on rounding (compiler, flags), not on the data.
      // Near the solution (steps below 1 urad) the full step is taken: the cost is flat there to
      // rounding, and comparing it would stop the iteration at sqrt(eps) instead of converging.
      if (step.norm() > 1e-6) {
        const double c0 = cost(phi);
        for (int half = 0; half < 20 && !(cost(phi + step) <= c0); ++half) step *= 0.5;
      }
      phi += step;
      if (step.norm() < 1e-14) break;
    }
    return cost(phi);
  };
  // Two unknowns are cheap: where the start at the least tilt ends in a local minimum (the joint
  // mismatch left above 10 sigma of its own weight w, which holds the antennas' noise when the
  // covariance is given), the rolls are searched again from a few starts.
  double best = iterate(Eigen::Vector2d::Zero());
  Eigen::Vector2d best_phi = phi;
  const Eigen::Vector3d r_end = AttitudeOutputs<double>(p_A, phi(0), phi(1), layout, &f, &r).segment<3>(5);
  if (r_end.dot(w * r_end) > 100.0) {
    for (const double a : {-0.3, -0.1, 0.1, 0.3}) {
      for (const double b : {-0.3, -0.1, 0.1, 0.3}) {
        const double c = iterate(Eigen::Vector2d(a, b));
        if (c < best) {
          best = c;
          best_phi = phi;
        }
      }
    }
  }
  phi = best_phi;
  y = AttitudeOutputs<double>(p_A, phi(0), phi(1), layout, &f, &r);
  j_phi.col(0) = -f.u.cross(f.R * m[0]);
  j_phi.col(1) = r.u.cross(r.R * m[1]);
  out->R_WF = f.R;
  out->R_WR = r.R;
  out->heading_rad = y(0);
  out->heading_rear_rad = y(1);
  out->articulation_rad = WrapToPi(y(0) - y(1));
  out->p_WC_W = y.segment<3>(2);
  out->joint_mismatch_m = y.segment<3>(5).norm();
  out->roll_observability_m_per_rad = Eigen::JacobiSVD<Eigen::Matrix<double, 3, 2>>(j_phi).singularValues()(1);

  // Partials of the outputs in (p, phi) at the solution, then dphi/dp from the stationarity of
  // the Gauss-Newton normal equations: (J_phi^T W J_phi + prior) dphi = -J_phi^T W dr/dp dp.
  const Eigen::Matrix<double, 10, 14> dy = AttitudePartials(p_A, phi, layout);
  const Eigen::Matrix<double, 3, 2> dr_dphi = dy.block<3, 2>(5, 12);
  Eigen::Matrix2d h = dr_dphi.transpose() * w * dr_dphi + prior_w * Eigen::Matrix2d::Identity();
  Eigen::Matrix<double, 2, 12> rhs = dr_dphi.transpose() * w * dy.block<3, 12>(5, 0);
  for (int s = 0; s < 2; ++s) {
    if (!std::isfinite(reading[s])) continue;
    const double d = dy(8 + s, 12 + s);
    h(s, s) += incl_w * d * d;
    rhs.row(s) += incl_w * d * dy.block<1, 12>(8 + s, 0);
  }
  const Eigen::Matrix<double, 2, 12> dphi_dp = -h.ldlt().solve(rhs);
  const Eigen::Matrix<double, 5, 12> total = dy.block<5, 12>(0, 0) + dy.block<5, 2>(0, 12) * dphi_dp;
  j->heading = total.row(0);
  j->heading_rear = total.row(1);
  j->articulation = total.row(0) - total.row(1);
  j->control_point = total.block<3, 12>(2, 0);
}

}  // namespace

double InSectionAngle(const AntennaLayout& layout, int section) {
  const Eigen::Vector3d delta = SurveyedPair(layout, section);
  return std::atan2(delta.y(), delta.x());
}

SectionLever SectionLeverOf(const AntennaLayout& layout, int section) {
  SectionLever lever;
  lever.m_m = -0.5 * (layout.p_JA(2 * section) + layout.p_JA(2 * section + 1));
  lever.alpha_rad = InSectionAngle(layout, section);
  return lever;
}

Eigen::Vector3d SectionJoint(const Eigen::Vector3d& p_a, const Eigen::Vector3d& p_b, const SectionLever& lever,
                             Eigen::Matrix<double, 3, 6>* jac) {
  const Eigen::Vector3d d = p_b - p_a;
  if (!(d.head<2>().norm() > kMinHorizontalPairSeparationM)) {
    if (jac != nullptr) jac->setConstant(kNaN);
    return Eigen::Vector3d::Constant(kNaN);
  }
  Eigen::Vector3d g_theta;
  const double psi = Azimuth(d, &g_theta) - lever.alpha_rad;
  const double c = std::cos(psi), s = std::sin(psi);
  // Mean lever arm antenna -> joint in the section frame, rotated by Rz(psi), and its psi derivative.
  const Eigen::Vector3d& m = lever.m_m;
  const Eigen::Vector3d rm(c * m.x() - s * m.y(), s * m.x() + c * m.y(), m.z());
  const Eigen::Vector3d drm(-rm.y(), rm.x(), 0.0);
  if (jac != nullptr) {
    const Eigen::Matrix3d along = drm * g_theta.transpose();  // d(Rz m)/dd
    jac->leftCols<3>() = 0.5 * Eigen::Matrix3d::Identity() - along;
    jac->rightCols<3>() = 0.5 * Eigen::Matrix3d::Identity() + along;
  }
  return 0.5 * (p_a + p_b) + rm;
}

TruckState TruckStateFromAntennas(const std::array<Eigen::Vector3d, kNumAntennas>& p_A,
                                  const AntennaLayout& layout, ControlPointRotation rotation,
                                  TruckStateJacobian* jac, const AttitudeOptions& attitude) {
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
  if (rotation == ControlPointRotation::kAttitude) {
    SolveAttitude(p_A, layout, attitude, &out, &j);
    return out;
  }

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
