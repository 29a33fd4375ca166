// Independent high-precision reference for the estimator tests: the paper's cost written again
// from the GnssEpoch in long double (not through EpochProblem or the functors), minimised by
// Levenberg-Marquardt on a finite-difference Hessian of the analytic gradient until the gradient
// vanishes at long-double precision. Slow and simple on purpose. Supports kernels none and Huber.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cmath>

#include "core/antenna_layout.h"
#include "core/types.h"
#include "estimator/estimator_options.h"

namespace adt::est::testing {

using Ld = long double;
using VecL = Eigen::Matrix<Ld, 12, 1>;
using MatL = Eigen::Matrix<Ld, 12, 12>;
using Vec3L = Eigen::Matrix<Ld, 3, 1>;
using Mat3L = Eigen::Matrix<Ld, 3, 3>;

struct ReferenceProblem {
  struct Abs {
    int i;
    Vec3L z;
    Mat3L info;
    bool huber;
    Ld k;
  };
  struct Rel {
    int base, rover;
    Vec3L b;
    Mat3L info;
  };
  struct Len {
    int a, b;
    Ld length, sigma;
  };
  std::vector<Abs> abs;
  std::vector<Rel> rel;
  std::vector<Len> len;
};

inline ReferenceProblem MakeReference(const GnssEpoch& e, const MethodOptions& m, const AntennaLayout& layout,
                                      double length_sigma_m) {
  ReferenceProblem p;
  auto usable = [](FixStatus s) { return s == FixStatus::kFloat || s == FixStatus::kFix; };
  const auto& src = m.use_clas ? e.clas : e.rtk;
  for (int i = 0; i < 4; ++i) {
    if (!usable(src[i].status)) continue;
    p.abs.push_back({i, src[i].p_W.cast<Ld>(), src[i].cov_W.cast<Ld>().inverse(),
                     (m.use_clas ? m.clas_loss : m.rtk_loss) == RobustLoss::kHuber,
                     static_cast<Ld>(m.use_clas ? m.clas_loss_sigmas : m.rtk_loss_sigmas)});
  }
  if (m.use_moving_base) {
    for (int k = 0; k < kNumPairs; ++k) {
      if (e.moving_base[k].status != FixStatus::kFix) continue;
      p.rel.push_back({kPairs[k].base, kPairs[k].rover, e.moving_base[k].b_W.cast<Ld>(),
                       e.moving_base[k].cov_W.cast<Ld>().inverse()});
    }
  }
  if (m.use_baseline_length) {
    p.len.push_back({0, 1, static_cast<Ld>(layout.length_12_m()), static_cast<Ld>(length_sigma_m)});
    p.len.push_back({2, 3, static_cast<Ld>(layout.length_34_m()), static_cast<Ld>(length_sigma_m)});
  }
  return p;
}

// Cost (0.5 sum rho) and its analytic gradient.
inline Ld ReferenceCost(const ReferenceProblem& p, const VecL& x, VecL* g) {
  Ld cost = 0;
  if (g) g->setZero();
  for (const auto& a : p.abs) {
    const Vec3L e = x.segment<3>(3 * a.i) - a.z;
    const Ld s = e.dot(a.info * e);
    Ld rho = s, w = 1;
    if (a.huber && s > a.k * a.k) {
      rho = 2 * a.k * std::sqrt(s) - a.k * a.k;
      w = a.k / std::sqrt(s);
    }
    cost += rho / 2;
    if (g) g->segment<3>(3 * a.i) += w * (a.info * e);
  }
  for (const auto& r : p.rel) {
    const Vec3L e = x.segment<3>(3 * r.rover) - x.segment<3>(3 * r.base) - r.b;
    cost += e.dot(r.info * e) / 2;
    if (g) {
      g->segment<3>(3 * r.rover) += r.info * e;
      g->segment<3>(3 * r.base) -= r.info * e;
    }
  }
  for (const auto& l : p.len) {
    const Vec3L d = x.segment<3>(3 * l.b) - x.segment<3>(3 * l.a);
    const Ld n = d.norm();
    const Ld r = (n - l.length) / l.sigma;
    cost += r * r / 2;
    if (g) {
      g->segment<3>(3 * l.b) += r / l.sigma * d / n;
      g->segment<3>(3 * l.a) -= r / l.sigma * d / n;
    }
  }
  return cost;
}

// Minimises from x0 (antennas without any factor keep x0). Returns the final max |gradient|.
inline Ld ReferenceSolve(const ReferenceProblem& p, VecL* x) {
  VecL g;
  Ld cost = ReferenceCost(p, *x, &g);
  Ld mu = 1e-6L;
  for (int it = 0; it < 2000; ++it) {
    MatL h;
    const Ld step = 1e-9L;
    for (int j = 0; j < 12; ++j) {
      VecL xp = *x, xm = *x, gp, gm;
      xp(j) += step;
      xm(j) -= step;
      ReferenceCost(p, xp, &gp);
      ReferenceCost(p, xm, &gm);
      h.col(j) = (gp - gm) / (2 * step);
    }
    h = (0.5L * (h + h.transpose())).eval();
    const Ld scale = std::max<Ld>(1, h.diagonal().cwiseAbs().maxCoeff());
    bool improved = false;
    for (int tries = 0; tries < 60 && !improved; ++tries) {
      MatL hd = h + mu * scale * MatL::Identity();
      const VecL dx = -hd.ldlt().solve(g);
      VecL gn;
      const Ld cn = ReferenceCost(p, *x + dx, &gn);
      if (cn < cost) {
        if (dx.cwiseAbs().maxCoeff() < 1e-15L) return g.cwiseAbs().maxCoeff();
        *x += dx;
        cost = cn;
        g = gn;
        mu = std::max<Ld>(mu / 10, 1e-20L);
        improved = true;
      } else {
        mu *= 10;
      }
    }
    if (!improved || g.cwiseAbs().maxCoeff() < 1e-13L) break;
  }
  return g.cwiseAbs().maxCoeff();
}

}  // namespace adt::est::testing
