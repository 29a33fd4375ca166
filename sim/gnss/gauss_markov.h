// First-order Gauss-Markov processes with the exact discretisation
//   z[k+1] = exp(-dt/tau) z[k] + sqrt(1 - exp(-2 dt/tau)) w[k],  w ~ N(0, 1),
// kept at unit steady-state variance and scaled by sigma when read, so a sigma that changes with
// time (speed, noise_scale) never disturbs the correlation and the statistics do not depend on
// the epoch rate. The state starts from the stationary distribution. tau = 0 gives white noise.
// FACTS.md lists simulators that get this wrong (sigma as driving density, dt instead of sqrt(dt),
// decaying every physics step).
//
// Usage:
//   GaussMarkov3 multipath({30, 30, 30}, adt::RandomStream(seed, "gnss/clas/antenna1"));
//   multipath.Step(0.05);                                 // once per epoch, dt > 0
//   Eigen::Vector3d e_W = multipath.Scaled({0.01, 0.01, 0.02});
#pragma once

#include <Eigen/Core>

#include "core/rng.h"

namespace adt::gnss {

// Correlation factor exp(-dt/tau) of one step; 0 for white noise (tau = 0).
double GaussMarkovDecay(double dt_sec, double tau_sec);

// Three independent unit-variance GM processes (E, N, U), each with its own tau, one stream.
class GaussMarkov3 {
 public:
  // tau_sec >= 0 per axis. Draws the stationary initial state from `stream`.
  GaussMarkov3(const Eigen::Vector3d& tau_sec, RandomStream stream);

  // Advances by dt_sec > 0; always draws exactly three normals (stream use never depends on state).
  void Step(double dt_sec);
  const Eigen::Vector3d& unit() const { return z_; }
  Eigen::Vector3d Scaled(const Eigen::Vector3d& sigma) const { return sigma.cwiseProduct(z_); }

 private:
  Eigen::Vector3d tau_sec_;
  RandomStream stream_;
  Eigen::Vector3d z_;
  // Coefficients of the last dt: epochs are almost always evenly spaced.
  double cached_dt_sec_ = -1.0;
  Eigen::Vector3d decay_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d drive_ = Eigen::Vector3d::Ones();
};

}  // namespace adt::gnss
