#include "sim/gnss_obs/oracle.h"

#include <Eigen/Dense>
#include <cmath>
#include <vector>

namespace adt::gnss_obs {

OracleResult OracleBaselineError(const ObservationSet& obs, int base, int rover, std::size_t k,
                                 double elevation_mask_rad, int frequencies, double phase_sigma_m) {
  OracleResult result;
  const auto& eb = obs.receivers[base][k];
  const auto& er = obs.receivers[rover][k];
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  auto variance = [&](double el) {
    const double s = std::sin(std::max(el, 0.05));
    return phase_sigma_m * phase_sigma_m * (1.0 + 1.0 / (s * s));
  };
  for (int sys = 0; sys < 2; ++sys) {
    for (int f = 0; f < frequencies; ++f) {
      struct Common {
        const SatObservation* r;
        const SatObservation* b;
      };
      std::vector<Common> common;
      std::size_t j = 0;
      for (const SatObservation& so : er.sats) {
        if (static_cast<int>(obs.sky.ephemerides[so.sat_index].sat.system) != sys || !so.has[f] ||
            so.elevation_rad < elevation_mask_rad) {
          continue;
        }
        while (j < eb.sats.size() && eb.sats[j].sat_index < so.sat_index) ++j;
        if (j < eb.sats.size() && eb.sats[j].sat_index == so.sat_index && eb.sats[j].has[f]) {
          common.push_back({&so, &eb.sats[j]});
        }
      }
      if (common.size() < 2) continue;
      std::size_t ref = 0;
      for (std::size_t i = 1; i < common.size(); ++i) {
        if (common[i].r->elevation_rad > common[ref].r->elevation_rad) ref = i;
      }
      const int n = static_cast<int>(common.size()) - 1;
      Eigen::MatrixXd H(n, 3);
      Eigen::VectorXd y(n);
      Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(n, n);
      const double var_ref = variance(common[ref].r->elevation_rad) + variance(common[ref].b->elevation_rad);
      const double sd_ref = common[ref].r->phase_error_m[f] - common[ref].b->phase_error_m[f];
      int row = 0;
      for (std::size_t i = 0; i < common.size(); ++i) {
        if (i == ref) continue;
        H.row(row) = -(common[i].r->los_ecef - common[ref].r->los_ecef).transpose();
        y(row) = (common[i].r->phase_error_m[f] - common[i].b->phase_error_m[f]) - sd_ref;
        cov(row, row) = variance(common[i].r->elevation_rad) + variance(common[i].b->elevation_rad);
        ++row;
      }
      cov.array() += var_ref;
      const Eigen::LLT<Eigen::MatrixXd> llt(cov);
      const Eigen::MatrixXd WH = llt.solve(H);
      normal += H.transpose() * WH;
      rhs += WH.transpose() * y;
      result.num_double_differences += n;
    }
  }
  if (result.num_double_differences < 3) return result;
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(normal);
  if (lu.rank() < 3) return result;
  const Eigen::Vector3d delta_ecef = lu.solve(rhs);
  result.delta_W = obs.R_EcefW().transpose() * delta_ecef;
  result.valid = true;
  return result;
}

WrongFixCause ClassifyWrongFix(const Eigen::Vector3d& offset_W, const Eigen::Vector3d& v_base_W, double age_sec,
                               double threshold_m) {
  if (offset_W.norm() <= threshold_m) return WrongFixCause::kNone;
  if (age_sec > 1e-3) {
    const Eigen::Vector3d expected = v_base_W * age_sec;
    if ((offset_W - expected).norm() <= std::max(threshold_m, 0.3 * expected.norm())) return WrongFixCause::kStaleBase;
  }
  return WrongFixCause::kInteger;
}

}  // namespace adt::gnss_obs
