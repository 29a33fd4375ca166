#include "estimator/robust_kernel.h"

#include <cmath>

namespace adt::est {

void RobustKernel::Evaluate(double s, double rho[3]) const {
  const double c = k_sigmas * k_sigmas;
  switch (loss) {
    case RobustLoss::kNone:
      break;
    case RobustLoss::kHuber:
      if (s > c) {
        const double r = std::sqrt(s);
        rho[0] = 2.0 * k_sigmas * r - c;
        rho[1] = k_sigmas / r;
        rho[2] = -0.5 * rho[1] / s;
        return;
      }
      break;
    case RobustLoss::kCauchy: {
      const double inv = 1.0 / (1.0 + s / c);
      rho[0] = c * std::log1p(s / c);
      rho[1] = inv;
      rho[2] = -inv * inv / c;
      return;
    }
    case RobustLoss::kGemanMcClure: {
      const double d = c + s;
      rho[0] = c * s / d;
      rho[1] = c * c / (d * d);
      rho[2] = -2.0 * c * c / (d * d * d);
      return;
    }
    case RobustLoss::kDcs:
      if (s > c) {
        const double d = c + s;
        rho[0] = 3.0 * c - 4.0 * c * c / d;
        rho[1] = 4.0 * c * c / (d * d);
        rho[2] = -8.0 * c * c / (d * d * d);
        return;
      }
      break;
  }
  rho[0] = s;
  rho[1] = 1.0;
  rho[2] = 0.0;
}

}  // namespace adt::est
