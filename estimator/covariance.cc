#include "estimator/covariance.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace adt::est {

void SetPositionErrorModel(int source, double shared, Factor* f, double error_scale) {
  f->error_scale = error_scale;
  f->source = {source, -1};
  f->source_coef = {std::sqrt(shared), 0.0};
}

void SetBaselineErrorModel(double antenna_fraction, Factor* f) {
  // b = x_rover - x_base: the rover's error enters with +, the base's with -, each carrying half
  // of the antenna part of the pair's variance.
  const double c = std::sqrt(0.5 * antenna_fraction);
  f->error_scale = 1.0;
  f->source = {kSourceAntenna0 + f->variables[0], kSourceAntenna0 + f->variables[1]};
  f->source_coef = {-c, c};
}

void SetExactPrior(Factor* f) {
  f->error_scale = 0.0;
  f->source = {-1, -1};
  f->source_coef = {0.0, 0.0};
}

double AntennaSharedFraction(double fraction_of_best, double best_variance_m2, double variance_m2) {
  if (!(variance_m2 > 0.0) || !(best_variance_m2 > 0.0)) return fraction_of_best;
  return std::clamp(fraction_of_best * best_variance_m2 / variance_m2, 0.0, fraction_of_best);
}

namespace {

Eigen::Matrix3d Cross(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

}  // namespace

namespace {

// G_s = Rz(heading_s) [m_s]x: the joint displacement per tilt (section frame) of section s.
Eigen::Matrix3d TiltToJoint(const AntennaLayout& layout, double heading_rad, int s) {
  const Eigen::Vector3d m = 0.5 * (layout.p_JA(2 * s) + layout.p_JA(2 * s + 1));
  return Eigen::AngleAxisd(heading_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() * Cross(m);
}

// The joint displacement each section's unmodelled tilts make, as covariance blocks: A_s = G_s S_s
// G_s^T of section s alone and the cross block X = G_F S_FR G_R^T, with G_s = Rz(heading_s)
// [m_s]x (m_s: the section's mean lever arm) and S_s, S_FR the tilt covariances in the section
// frames (the tilt axes the model ignores: `projection`).
struct TiltBlocks {
  Eigen::Matrix3d a[2];
  Eigen::Matrix3d cross;
};
TiltBlocks SectionTiltBlocks(ControlPointModel model, const AntennaLayout& layout, double heading_front_rad,
                             double heading_rear_rad, const SectionTiltSigmas& sigma_rad, double correlation) {
  const double heading[2] = {heading_front_rad, heading_rear_rad};
  Eigen::Matrix3d g[2];
  Eigen::Vector3d sd[2];  // roll, pitch, (yaw: estimated) sd of each section
  Eigen::Matrix3d p[2];   // projection onto the rotation axes the model ignores (section frame)
  for (int s = 0; s < 2; ++s) {
    g[s] = TiltToJoint(layout, heading[s], s);
    sd[s] = Eigen::Vector3d(sigma_rad[2 * s], sigma_rad[2 * s + 1], 0.0);
    if (model == ControlPointModel::kYawPitch) {
      const double alpha = InSectionAngle(layout, s);
      const Eigen::Vector3d u(std::cos(alpha), std::sin(alpha), 0.0);
      p[s] = u * u.transpose();
    } else {
      p[s] = Eigen::Matrix3d::Identity();
    }
  }
  // Tilt covariances in the section frames: S_s = P_s D_s D_s P_s^T, S_FR = rho P_F D_F D_R P_R^T.
  const Eigen::Matrix3d d_f = sd[0].asDiagonal(), d_r = sd[1].asDiagonal();
  TiltBlocks out;
  out.a[0] = g[0] * (p[0] * d_f * d_f * p[0].transpose()) * g[0].transpose();
  out.a[1] = g[1] * (p[1] * d_r * d_r * p[1].transpose()) * g[1].transpose();
  out.cross = g[0] * (correlation * p[0] * d_f * d_r * p[1].transpose()) * g[1].transpose();
  return out;
}

}  // namespace

Eigen::Matrix3d ControlPointModelCovariance(ControlPointModel model, const AntennaLayout& layout,
                                            double heading_front_rad, double heading_rear_rad,
                                            const SectionTiltSigmas& sigma_rad, double correlation) {
  if (model == ControlPointModel::kAttitude) return Eigen::Matrix3d::Zero();
  // The control point is the mean of the two sections' joints.
  const TiltBlocks t = SectionTiltBlocks(model, layout, heading_front_rad, heading_rear_rad, sigma_rad, correlation);
  const Eigen::Matrix3d cov = 0.25 * (t.a[0] + t.a[1] + t.cross + t.cross.transpose());
  return 0.5 * (cov + cov.transpose());
}

Eigen::Vector3d ControlPointRollCorrection(const AntennaLayout& layout, double heading_front_rad,
                                          double heading_rear_rad, const std::array<double, 2>& roll_rad) {
  const double heading[2] = {heading_front_rad, heading_rear_rad};
  Eigen::Vector3d move = Eigen::Vector3d::Zero();
  for (int s = 0; s < 2; ++s) move += 0.5 * TiltToJoint(layout, heading[s], s) * Eigen::Vector3d(roll_rad[s], 0.0, 0.0);
  return move;
}

Eigen::Matrix3d HingeMismatchCovariance(const EstimatorOptions& o, const AntennaLayout& layout,
                                        double heading_front_rad, double heading_rear_rad, double speed_mps) {
  // The hinge factor's sections are level (SectionJoint): every tilt is ignored.
  const TiltBlocks t = SectionTiltBlocks(ControlPointModel::kYaw, layout, heading_front_rad, heading_rear_rad,
                                         TiltSigmasAt(o, speed_mps), o.control_point_tilt_correlation);
  const Eigen::Matrix3d cov = t.a[0] + t.a[1] - t.cross - t.cross.transpose();
  return 0.5 * (cov + cov.transpose()) + o.hinge_sigma_m * o.hinge_sigma_m * Eigen::Matrix3d::Identity();
}

SectionTiltSigmas TiltSigmasAt(const EstimatorOptions& o, double speed_mps) {
  SectionTiltSigmas out{};
  const bool known = std::isfinite(speed_mps);
  const double moving = known ? std::clamp(speed_mps / o.clas_moving_speed_mps, 0.0, 1.0) : 0.0;
  for (std::size_t k = 0; k < out.size(); ++k) {
    const double a = o.control_point_tilt_sigma_rad[k], b = o.control_point_tilt_sigma_moving_rad[k];
    out[k] = known ? a + (b - a) * moving : std::max(a, b);
  }
  return out;
}

Eigen::Matrix3d ControlPointModelCovarianceAt(const EstimatorOptions& o, const AntennaLayout& layout,
                                              double heading_front_rad, double heading_rear_rad, double speed_mps) {
  return ControlPointModelCovariance(o.control_point_model, layout, heading_front_rad, heading_rear_rad,
                                     TiltSigmasAt(o, speed_mps), o.control_point_tilt_correlation);
}

bool EstimateCovariance(const EpochProblem& p, const StateVector& x, StateMatrix* cov) {
  // Block-sparse: a factor touches at most two antennas, so its A_f = w J^T has at most two
  // non-zero 3x3 blocks; only the source sums v_s are full 12x3.
  using Block = Eigen::Matrix<double, 12, 3>;
  StateMatrix h = StateMatrix::Zero();
  StateMatrix m = StateMatrix::Zero();
  Block v[kNumErrorSources];
  bool used[kNumErrorSources] = {};
  double r[kMaxFactorDim];
  Eigen::Matrix3d j[kMaxFactorVariables];
  for (int k = 0; k < p.num_factors; ++k) {
    const Factor& f = p.factors[k];
    f.Evaluate(x, r, j);
    double s = 0.0;
    for (int d = 0; d < f.dim; ++d) s += r[d] * r[d];
    double rho[3];
    f.kernel.Evaluate(s, rho);
    const double w = rho[1];
    if (!(w > 0.0)) continue;  // a redescending kernel far out: no information, no error either
    const int nv = f.num_variables;
    const double e = f.error_scale;
    double own = 1.0;
    for (int q = 0; q < 2; ++q) own -= f.source[q] >= 0 ? f.source_coef[q] * f.source_coef[q] : 0.0;
    // Blocks of A_f = w J^T (rows beyond dim are zero); a relative factor's are -a and +a of its
    // rover (negation is exact), so its products are formed once.
    Eigen::Matrix3d a[kMaxFactorVariables];
    const bool rel = nv == 2 && f.relative;
    if (rel) {
      a[1] = w * j[1].transpose();
      a[0] = -a[1];
      AddRelativeBlocks(f, a[1] * j[1], &h);
      if (own > 0.0 && e > 0.0) AddRelativeBlocks(f, (own * e * e) * (a[1] * a[1].transpose()), &m);
    } else {
      for (int q = 0; q < nv; ++q) a[q] = w * j[q].transpose();
      for (int u = 0; u < nv; ++u) {
        for (int t = 0; t < nv; ++t) {
          const int iu = 3 * f.variables[u], it = 3 * f.variables[t];
          h.block<3, 3>(iu, it) += a[u] * j[t];
          if (own > 0.0 && e > 0.0) m.block<3, 3>(iu, it) += (own * e * e) * (a[u] * a[t].transpose());
        }
      }
    }
    for (int q = 0; q < 2; ++q) {
      const int src = f.source[q];
      if (src < 0) continue;
      if (!used[src]) v[src].setZero();
      used[src] = true;
      for (int u = 0; u < nv; ++u) v[src].block<3, 3>(3 * f.variables[u], 0) += (f.source_coef[q] * e) * a[u];
    }
  }
  for (int q = 0; q < kNumErrorSources; ++q) {
    if (used[q]) m += v[q].lazyProduct(v[q].transpose());  // 12x3 depth: Eigen's GEMM path costs more
  }
  for (int i = 0; i < kNumAntennas; ++i) {
    if (!p.active[i]) h.block<3, 3>(3 * i, 3 * i) = Eigen::Matrix3d::Identity();
  }
  Eigen::LLT<StateMatrix> llt(h);
  if (llt.info() != Eigen::Success) return false;
  const StateMatrix hinv_m = llt.solve(m);  // H^-1 M, then (H^-1 (H^-1 M)^T)^T = H^-1 M H^-1
  *cov = llt.solve(hinv_m.transpose()).transpose();
  for (int i = 0; i < kNumAntennas; ++i) {
    if (!p.active[i]) cov->block<3, 3>(3 * i, 3 * i) = Eigen::Matrix3d::Identity();
  }
  return cov->allFinite();
}

}  // namespace adt::est
