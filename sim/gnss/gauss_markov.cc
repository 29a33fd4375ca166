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
  for (int k = 0; k < 3; ++k) {
    const double a = GaussMarkovDecay(dt_sec, tau_sec_[k]);
    // sqrt(1 - a^2) via expm1 stays accurate when dt << tau.
    const double drive = tau_sec_[k] > 0.0 ? std::sqrt(-std::expm1(-2.0 * dt_sec / tau_sec_[k])) : 1.0;
    z_[k] = a * z_[k] + drive * stream_.Normal();
  }
}

}  // namespace adt::gnss
