#include "sim/gnss/gauss_markov.h"

#include <cmath>

#include "core/error.h"

namespace adt::gnss {

double GaussMarkovDecay(double dt_sec, double tau_sec) {
  if (!(tau_sec > 0.0)) return 0.0;
  return std::exp(-dt_sec / tau_sec);
}

GaussMarkov3::GaussMarkov3(const Eigen::Vector3d& tau_sec, RandomStream stream)
    : tau_sec_(tau_sec), stream_(stream) {
  for (int k = 0; k < 3; ++k) {
    ADT_CHECK(tau_sec_[k] >= 0.0);
    z_[k] = stream_.Normal();
  }
}

void GaussMarkov3::Step(double dt_sec) {
  ADT_CHECK(dt_sec > 0.0);
  if (dt_sec != cached_dt_sec_) {
    cached_dt_sec_ = dt_sec;
    for (int k = 0; k < 3; ++k) {
      decay_[k] = GaussMarkovDecay(dt_sec, tau_sec_[k]);
      // sqrt(1 - a^2) via expm1 stays accurate when dt << tau.
      drive_[k] = tau_sec_[k] > 0.0 ? std::sqrt(-std::expm1(-2.0 * dt_sec / tau_sec_[k])) : 1.0;
    }
  }
  for (int k = 0; k < 3; ++k) z_[k] = decay_[k] * z_[k] + drive_[k] * stream_.Normal();
}

}  // namespace adt::gnss
