#include "sim/gnss/wrong_fix_geometry.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace adt::gnss {

DdGeometry BuildDdGeometry(const std::vector<SatelliteLook>& looks) {
  DdGeometry g;
  const int n = static_cast<int>(looks.size());
  if (n < 5) return g;
  int ref = 0;
  for (int s = 1; s < n; ++s) {
    if (looks[s].elevation_rad > looks[ref].elevation_rad) ref = s;
  }
  const Eigen::Vector3d e_ref = looks[ref].los_W();
  const double sin_ref = std::sin(looks[ref].elevation_rad);
  g.G.resize(n - 1, 3);
  g.w.resize(n - 1);
  int row = 0;
  for (int s = 0; s < n; ++s) {
    if (s == ref) continue;
    g.G.row(row) = (e_ref - looks[s].los_W()).transpose();
    const double sin_s = std::sin(looks[s].elevation_rad);
    g.w[row] = 1.0 / (1.0 / (sin_s * sin_s) + 1.0 / (sin_ref * sin_ref));
    ++row;
  }
  g.valid = true;
  return g;
}

Eigen::Vector3d WlsOffset(const DdGeometry& g, const Eigen::VectorXd& y_m) {
  const Eigen::MatrixXd GtW = g.G.transpose() * g.w.asDiagonal();
  const Eigen::Matrix3d N = GtW * g.G;
  return N.ldlt().solve(GtW * y_m);
}

std::vector<WrongFixCandidate> RankWrongFixCandidates(const DdGeometry& g, double wavelength_m) {
  std::vector<WrongFixCandidate> out;
  if (!g.valid) return out;
  const int m = static_cast<int>(g.G.rows());
  auto add = [&](const Eigen::VectorXi& dn) {
    const Eigen::VectorXd y = wavelength_m * dn.cast<double>();
    WrongFixCandidate c;
    c.dn = dn;
    c.offset_W = WlsOffset(g, y);
    const Eigen::VectorXd r = y - g.G * c.offset_W;
    c.weighted_residual = r.dot(g.w.asDiagonal() * r);
    out.push_back(c);
  };
  for (int i = 0; i < m; ++i) {
    for (int si : {1, -1}) {
      Eigen::VectorXi dn = Eigen::VectorXi::Zero(m);
      dn[i] = si;
      add(dn);
      for (int j = i + 1; j < m; ++j) {
        for (int sj : {1, -1}) {
          Eigen::VectorXi d2 = dn;
          d2[j] = sj;
          add(d2);
        }
      }
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const WrongFixCandidate& a, const WrongFixCandidate& b) {
    if (a.weighted_residual != b.weighted_residual) return a.weighted_residual < b.weighted_residual;
    return a.offset_W.norm() < b.offset_W.norm();
  });
  return out;
}

Eigen::Vector3d PickWrongFixOffset(const std::vector<WrongFixCandidate>& ranked, double min_m, double max_m,
                                   int skip) {
  if (ranked.empty()) return Eigen::Vector3d::Zero();
  int seen = 0;
  for (const WrongFixCandidate& c : ranked) {
    const double norm = c.offset_W.norm();
    if (norm < min_m || norm > max_m) continue;
    if (seen++ == skip) return c.offset_W;
  }
  return ranked.front().offset_W;
}

}  // namespace adt::gnss
