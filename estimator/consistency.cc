#include "estimator/consistency.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <vector>

namespace adt::est {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The four triangles of the complete graph on four antennas, as (a, b, c) with a < b < c; the
// closure is b_ab + b_bc - b_ac (b_xy = p_y - p_x, the kPairs convention base < rover).
constexpr std::array<std::array<int, 3>, 4> kTriangles = {{{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}}};

double MaxEigenvalue(const Eigen::Matrix3d& c) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(c, Eigen::EigenvaluesOnly);
  return es.eigenvalues().maxCoeff();
}

// Mahalanobis norm squared of e under covariance c; +inf if c is not positive definite.
double Mahalanobis2(const Eigen::Vector3d& e, const Eigen::Matrix3d& c) {
  Eigen::LLT<Eigen::Matrix3d> llt(c);
  if (llt.info() != Eigen::Success) return INFINITY;
  return e.dot(llt.solve(e));
}

}  // namespace

double ChiSquareUpperTail(int dof, double s) {
  if (!(s > 0.0)) return 1.0;
  const double x = std::sqrt(s);
  if (dof == 1) return std::erfc(x / std::sqrt(2.0));
  // dof 3: P(X <= s) = erf(x / sqrt 2) - sqrt(2 / pi) x exp(-s / 2).
  return std::erfc(x / std::sqrt(2.0)) + std::sqrt(2.0 / kPi) * x * std::exp(-0.5 * s);
}

double ChiSquareUpperQuantile(int dof, double false_alarm) {
  double lo = 0.0, hi = 1.0;
  while (ChiSquareUpperTail(dof, hi) > false_alarm) hi *= 2.0;
  for (int k = 0; k < 200 && hi - lo > 1e-12 * hi; ++k) {
    const double mid = 0.5 * (lo + hi);
    (ChiSquareUpperTail(dof, mid) > false_alarm ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double ChiSquareUpperTailAnyDof(int dof, double s) {
  if (!(s > 0.0)) return 1.0;
  const double y = 0.5 * s;
  if (dof % 2 == 0) {  // Q(k/2, y) = e^-y sum_{j < k/2} y^j / j!
    double term = 1.0, sum = 1.0;
    for (int j = 1; j < dof / 2; ++j) {
      term *= y / j;
      sum += term;
    }
    return std::exp(-y) * sum;
  }
  // Odd: Q(k/2, y) = erfc(sqrt y) + e^-y sum_{j=1}^{(k-1)/2} y^(j-1/2) / Gamma(j + 1/2).
  double sum = 0.0;
  double term = std::sqrt(y) / std::tgamma(1.5);
  for (int j = 1; j <= (dof - 1) / 2; ++j) {
    sum += term;
    term *= y / (j + 0.5);  // Gamma(j + 3/2) = (j + 1/2) Gamma(j + 1/2)
  }
  return std::erfc(std::sqrt(y)) + std::exp(-y) * sum;
}

double ChiSquareUpperQuantileAnyDof(int dof, double false_alarm) {
  double lo = 0.0, hi = 1.0;
  while (ChiSquareUpperTailAnyDof(dof, hi) > false_alarm) hi *= 2.0;
  for (int k = 0; k < 200 && hi - lo > 1e-12 * hi; ++k) {
    const double mid = 0.5 * (lo + hi);
    (ChiSquareUpperTailAnyDof(dof, mid) > false_alarm ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

ChiSquareTable::ChiSquareTable(double false_alarm) {
  q[0] = 0.0;
  for (int d = 1; d <= kMaxDof; ++d) q[d] = ChiSquareUpperQuantileAnyDof(d, false_alarm);
}

double ChiSquareTable::Quantile(int dof) const {
  if (dof <= 0) return 0.0;
  if (dof <= kMaxDof) return q[dof];
  // Beyond the table: Wilson-Hilferty from the largest entry's normal deviate (conservative).
  const double k = kMaxDof;
  const double z = (std::cbrt(q[kMaxDof] / k) - (1.0 - 2.0 / (9.0 * k))) / std::sqrt(2.0 / (9.0 * k));
  const double c = 2.0 / (9.0 * dof);
  return dof * std::pow(1.0 - c + z * std::sqrt(c), 3);
}

BaselineCheck CheckBaselines(const BaselineCandidates& c, const adt::AntennaLayout& layout,
                             const MethodOptions& method, const TemporalReference* memory, double t_sec) {
  BaselineCheck out;
  const double q1 = ChiSquareUpperQuantile(1, method.consistency_false_alarm);
  const double q3 = ChiSquareUpperQuantile(3, method.consistency_false_alarm);
  auto alive = [&](int m) { return c.present[m] && out.reason[m] == RejectReason::kNone; };

  // 1. Rigid pairs: length along the baseline direction, 1-D test.
  if (method.check_baseline_length) {
    const int rigid[2] = {PairIndex(0, 1), PairIndex(2, 3)};
    const double lengths[2] = {layout.length_12_m(), layout.length_34_m()};
    for (int k = 0; k < 2; ++k) {
      const int m = rigid[k];
      if (!alive(m)) continue;
      const double len = c.b_W[m].norm();
      if (!(len > 0.0)) continue;
      const Eigen::Vector3d u = c.b_W[m] / len;
      const double var = u.dot(c.cov_W[m] * u);
      const double e = len - lengths[k];
      if (e * e > q1 * var) out.reason[m] = RejectReason::kLength;
    }
  }

  // 2. Triangle closures; a wrong baseline is one in every failing triangle and in no passing one.
  if (method.check_loop_closure) {
    std::array<int, 4> state{};  // 0 untestable, 1 pass, 2 fail
    for (int t = 0; t < 4; ++t) {
      const auto [a, b, d] = kTriangles[t];
      const int ab = PairIndex(a, b), bd = PairIndex(b, d), ad = PairIndex(a, d);
      if (!alive(ab) || !alive(bd) || !alive(ad)) continue;
      const Eigen::Vector3d closure = c.b_W[ab] + c.b_W[bd] - c.b_W[ad];
      const Eigen::Matrix3d cov = c.cov_W[ab] + c.cov_W[bd] + c.cov_W[ad];
      state[t] = Mahalanobis2(closure, cov) > q3 ? 2 : 1;
      ++out.triangles_tested;
      if (state[t] == 2) ++out.triangles_failed;
    }
    if (out.triangles_failed > 0) {
      auto in_triangle = [](int m, int t) {
        const auto [a, b, d] = kTriangles[t];
        const int pa = kPairs[m].base, pb = kPairs[m].rover;
        // Explicit copies: capturing structured bindings needs clang >= 16 (the fuzzers use clang 14).
        auto has = [a = a, b = b, d = d](int i) { return i == a || i == b || i == d; };
        return has(pa) && has(pb);
      };
      std::vector<int> explains;  // in every failing triangle, in no passing one
      std::vector<int> suspects;  // in some failing triangle, in no passing one
      std::vector<int> involved;  // in some failing triangle
      for (int m = 0; m < kNumPairs; ++m) {
        if (!alive(m)) continue;
        bool all_failing = true, any_failing = false, any_passing = false;
        for (int t = 0; t < 4; ++t) {
          if (!in_triangle(m, t)) continue;
          if (state[t] == 2) any_failing = true;
          if (state[t] == 1) any_passing = true;
        }
        for (int t = 0; t < 4; ++t) {
          if (state[t] == 2 && !in_triangle(m, t)) all_failing = false;
        }
        if (any_failing) involved.push_back(m);
        if (any_failing && !any_passing) suspects.push_back(m);
        if (all_failing && !any_passing) explains.push_back(m);
      }
      // One baseline explains every failure: it alone is wrong. Otherwise nothing identifies a
      // single culprit: exclude every suspect (or, if passing triangles exonerate them all,
      // every baseline of a failing triangle) rather than keep a wrong one.
      const std::vector<int>& reject = explains.size() == 1 ? explains : (!suspects.empty() ? suspects : involved);
      for (int m : reject) out.reason[m] = RejectReason::kLoopClosure;
    }
  }

  // 3. Hinge radius: each rear antenna reached from a front antenna through a cross baseline
  //    must keep its distance to the joint, located in the front pair's frame.
  const int p12 = PairIndex(0, 1);
  if (method.check_hinge_radius && alive(p12)) {
    const Eigen::Vector3d b12 = c.b_W[p12];
    const Eigen::Vector3d d12 = layout.p_JA(1) - layout.p_JA(0);
    const double psi = std::atan2(b12.y(), b12.x()) - std::atan2(d12.y(), d12.x());
    const double phi = std::atan2(b12.z(), b12.head<2>().norm()) - std::atan2(d12.z(), d12.head<2>().norm());
    const Eigen::Matrix3d r_WF = (Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(-phi, Eigen::Vector3d::UnitY())).toRotationMatrix();
    // Angular sigma of the front frame from b12 (conservative: the largest axis).
    const double sigma_frame_rad = std::sqrt(MaxEigenvalue(c.cov_W[p12])) / layout.length_12_m();
    std::vector<int> failed, tested;
    for (int i = 0; i < 2; ++i) {
      for (int j = 2; j < 4; ++j) {
        const int m = PairIndex(i, j);
        if (!alive(m)) continue;
        const Eigen::Vector3d d = r_WF * layout.p_JA(i) + c.b_W[m];  // p_Aj - p_J
        const double len = d.norm();
        if (!(len > 0.0)) continue;
        const Eigen::Vector3d u = d / len;
        const double lever = layout.p_JA(i).norm() * sigma_frame_rad;
        const double var = u.dot(c.cov_W[m] * u) + lever * lever +
                           method.hinge_model_tolerance_m * method.hinge_model_tolerance_m;
        const double e = len - layout.p_JA(j).norm();
        tested.push_back(m);
        if (e * e > q1 * var) failed.push_back(m);
      }
    }
    // Two or more cross pairs failing at once point at the frame itself: a wrong b12 moves the
    // joint by the lever arm of antenna 2 (3.4 m by default) and breaks both of its cross pairs.
    if (failed.size() >= 2) {
      out.reason[p12] = RejectReason::kHinge;
    } else {
      for (int m : failed) out.reason[m] = RejectReason::kHinge;
    }
  }

  // 4. Temporal: against the last accepted value, beyond what the truck can rotate the baseline.
  if (method.check_temporal && memory != nullptr) {
    for (int m = 0; m < kNumPairs; ++m) {
      if (!alive(m)) continue;
      Eigen::Vector3d b_prev;
      double t_prev = 0.0;
      if (!memory->Get(m, &b_prev, &t_prev)) continue;
      const double dt = t_sec - t_prev;
      if (!(dt > 0.0) || dt > method.temporal_max_gap_sec) continue;
      const bool rigid = m == PairIndex(0, 1) || m == PairIndex(2, 3);
      const double rate = rigid ? method.max_yaw_rate_radps : method.max_yaw_rate_radps + method.max_articulation_rate_radps;
      const double motion = c.b_W[m].norm() * rate * dt;
      const Eigen::Vector3d jump = c.b_W[m] - b_prev;
      const double jump_m = jump.norm();
      const double excess = std::max(0.0, jump_m - motion);
      if (!(excess > 0.0)) continue;
      // Noise of two epochs along the jump (1-D test on the projection).
      const Eigen::Vector3d u = jump / jump_m;
      const double var = 2.0 * u.dot(c.cov_W[m] * u);
      if (excess * excess > q1 * var) out.reason[m] = RejectReason::kTemporal;
    }
  }
  return out;
}

}  // namespace adt::est
