// Benchmark of the smoothers (not a test): synthetic figure-8 epochs at 20 Hz, then
//   fixed lag: CPU time per epoch (median, p99) with the given window, and its window length;
//   batch: CPU time of Finish() over all epochs, iterations, convergence.
// Each line ends with the acceptance target and the ratio measured / target (one run, so the
// ratio is not skewed by a machine's load changing between programs; CPU time of this thread).
//
// The synthetic truth obeys the model the smoothers assume, so that the solve does the work of a
// real run (an inconsistent truth costs the batch iterations that say nothing about its speed):
// the articulated kinematics (each section's axle point rolls without lateral velocity, the front
// axle at constant speed, the articulation a smoothed square wave: lobes of ~20 m radius at
// 2.78 m/s, like the default figure-8), CLAS errors as the smoother's Gauss-Markov model at its
// moving calibration (common + per antenna + white, the reported covariance their sum) and
// per-antenna moving-base carrier errors. The antenna RMS against the truth is printed to see
// that the work is real.
//
// Usage: smoother_benchmark [epochs=12000] [window_sec=2.0] [both|fixed_lag|batch]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/rng.h"
#include "estimator/clas_error_model.h"
#include "estimator/cpu_clock.h"
#include "estimator/smoother.h"
#include "estimator/synthetic_epoch.h"

namespace {

using adt::est::SyntheticPose;

// Front-axle speed v, articulation gamma(t): the front heading rate of an articulated vehicle
// whose axle points roll without slip, psi_f' = (v sin g + l_r g') / (l_f cos g + l_r), and the
// joint's velocity v e_f - l_f psi_f' n_f (e_f along the front section, n_f to its left).
struct Kinematics {
  double v = 2.78, l_f = 3.4, l_r = 3.45;
  double gamma_max = 0.35, period_sec = 88.0;  // ~one 2 pi lobe per half period
  double Gamma(double t) const { return gamma_max * std::tanh(3.0 * std::sin(2.0 * M_PI * t / period_sec)); }
  double GammaRate(double t) const {
    const double a = 2.0 * M_PI / period_sec, th = std::tanh(3.0 * std::sin(a * t));
    return gamma_max * (1.0 - th * th) * 3.0 * a * std::cos(a * t);
  }
  // d/dt of (x, y, psi_f).
  Eigen::Vector3d Rate(double t, const Eigen::Vector3d& s) const {
    const double g = Gamma(t);
    const double psi_rate = (v * std::sin(g) + l_r * GammaRate(t)) / (l_f * std::cos(g) + l_r);
    const Eigen::Vector2d e(std::cos(s.z()), std::sin(s.z())), n(-std::sin(s.z()), std::cos(s.z()));
    const Eigen::Vector2d j = v * e - l_f * psi_rate * n;
    return Eigen::Vector3d(j.x(), j.y(), psi_rate);
  }
};

// One Gauss-Markov axis: b' = phi b + w, var(w) = (1 - phi^2) sigma^2.
double GaussMarkovStep(double b, double dt, double tau, double sigma, adt::RandomStream* rng) {
  const double phi = std::exp(-dt / tau);
  return phi * b + sigma * std::sqrt(1.0 - phi * phi) * rng->Normal();
}

std::vector<adt::GnssEpoch> Figure8(int n, const adt::est::SmootherOptions& so, std::vector<SyntheticPose>* poses) {
  const adt::AntennaLayout layout;
  adt::RandomStream rng(77, "smoother_benchmark");
  adt::est::SyntheticNoise noise;
  noise.mb_per_antenna = true;
  const Kinematics kin{2.78, so.front_axle_from_joint_m, so.rear_axle_from_joint_m};
  // CLAS: the smoother's model, moving (the front axle's 2.78 m/s is above clas_moving_speed_mps).
  const double shared = adt::est::ClasSharedOfCorrelated(adt::est::EstimatorOptions{}.clas_shared_fraction,
                                                         so.clas_correlated_sigma_h_m, so.clas_white_sigma_h_m);
  Eigen::Vector3d common_sigma, antenna_sigma, white_sigma, reported_var;
  for (int axis = 0; axis < 3; ++axis) {
    const bool h = axis < 2;
    const adt::est::ClasErrorModel m{h ? so.clas_correlated_sigma_h_m : so.clas_correlated_sigma_v_m, shared,
                                     h ? so.clas_white_sigma_h_m : so.clas_white_sigma_v_m,
                                     h ? so.clas_moving_common_factor_h : so.clas_moving_common_factor_v,
                                     h ? so.clas_moving_independent_factor_h : so.clas_moving_independent_factor_v};
    const adt::est::ClasVarianceSplit split = adt::est::SplitClasVariance(m, 1.0);
    common_sigma(axis) = std::sqrt(split.common_m2);
    antenna_sigma(axis) = std::sqrt(split.antenna_m2);
    white_sigma(axis) = std::sqrt(split.white_m2);
    reported_var(axis) = split.total_m2();
  }
  const Eigen::Vector3d common_tau(so.clas_common_tau_h_sec, so.clas_common_tau_h_sec, so.clas_common_tau_v_sec);
  Eigen::Vector3d b_common = common_sigma.cwiseProduct(Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()));
  std::array<Eigen::Vector3d, adt::kNumAntennas> b_antenna;
  for (auto& b : b_antenna) b = antenna_sigma.cwiseProduct(Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()));

  constexpr double kDt = 0.05;
  constexpr int kSubsteps = 10;
  Eigen::Vector3d s(0.0, 0.0, 0.0);  // joint x, y, front heading
  std::vector<adt::GnssEpoch> out;
  for (int k = 0; k < n; ++k) {
    const double t = kDt * k;
    if (k > 0) {  // RK4 from t - dt to t
      const double h = kDt / kSubsteps;
      for (int m = 0; m < kSubsteps; ++m) {
        const double t0 = t - kDt + m * h;
        const Eigen::Vector3d k1 = kin.Rate(t0, s), k2 = kin.Rate(t0 + h / 2, s + h / 2 * k1),
                              k3 = kin.Rate(t0 + h / 2, s + h / 2 * k2), k4 = kin.Rate(t0 + h, s + h * k3);
        s += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      }
      for (int axis = 0; axis < 3; ++axis) {
        b_common(axis) = GaussMarkovStep(b_common(axis), kDt, common_tau(axis), common_sigma(axis), &rng);
        for (auto& b : b_antenna) b(axis) = GaussMarkovStep(b(axis), kDt, so.clas_antenna_tau_sec, antenna_sigma(axis), &rng);
      }
    }
    const SyntheticPose pose{Eigen::Vector3d(s.x(), s.y(), 0.0), s.z(), kin.Gamma(t)};
    adt::GnssEpoch e = adt::est::MakeSyntheticEpoch(layout, pose, noise, &rng);
    const auto truth = adt::est::SyntheticAntennaPositions(layout, pose);
    for (int i = 0; i < adt::kNumAntennas; ++i) {
      const Eigen::Vector3d white = white_sigma.cwiseProduct(Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()));
      e.clas[i].p_W = truth[i] + b_common + b_antenna[i] + white;
      e.clas[i].cov_W = reported_var.asDiagonal();
    }
    e.t_sec = t;
    out.push_back(e);
    poses->push_back(pose);
  }
  return out;
}

double RmsError(const std::vector<adt::StateEstimate>& est, const std::vector<SyntheticPose>& poses) {
  const adt::AntennaLayout layout;
  double sum = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < est.size(); ++k) {
    const auto truth = adt::est::SyntheticAntennaPositions(layout, poses[k]);
    for (int i = 0; i < adt::kNumAntennas; ++i) {
      if (!est[k].antenna_valid[i]) continue;
      sum += (est[k].p_WA_W[i] - truth[i]).squaredNorm();
      ++n;
    }
  }
  return n > 0 ? std::sqrt(sum / n) : NAN;
}

double Percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v.empty() ? NAN : v[static_cast<std::size_t>(q * (v.size() - 1))];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Smoother benchmark on synthetic figure-8 epochs at 20 Hz: fixed-lag CPU time per epoch (target median\n"
      "1 ms) and batch CPU time over the run (target 10 s for 12 000 epochs), each with its ratio to the target."};
  int n = 12000;
  adt::est::SmootherOptions so;
  std::string which = "both";
  app.add_option("epochs", n, "Epochs at 20 Hz")->check(CLI::Range(2, 10000000));
  app.add_option("window_sec", so.window_sec, "Fixed-lag window in s")->check(CLI::Range(0.05, 600.0));
  app.add_option("which", which, "Smoothers to run")->check(CLI::IsMember({"both", "fixed_lag", "batch"}));
  CLI11_PARSE(app, argc, argv);
  std::vector<SyntheticPose> poses;
  const std::vector<adt::GnssEpoch> epochs = Figure8(n, so, &poses);
  const adt::est::EstimatorOptions options;
  const adt::AntennaLayout layout;

  if (which == "both" || which == "fixed_lag") {
    adt::est::Smoother lag(adt::est::SmootherKind::kFixedLag, adt::est::SmootherFixedLagMethod(), options, so, layout);
    std::vector<double> us;
    std::vector<adt::StateEstimate> est;
    int window = 0;
    for (const auto& e : epochs) {
      const auto t0 = adt::est::ThreadCpuClock::now();
      est.push_back(lag.Push(e));
      us.push_back(std::chrono::duration<double, std::micro>(adt::est::ThreadCpuClock::now() - t0).count());
      window = std::max(window, lag.window_epochs());
    }
    constexpr double kTargetUs = 1000.0;  // <= 1 ms median per epoch at 20 Hz, 2 s window
    const double median = Percentile(us, 0.5);
    std::printf("fixed_lag  window %.1f s (%d epochs): CPU per epoch median %.0f us, p99 %.0f us; antenna RMS %.2f cm; "
                "target median <= %.0f us, ratio %.2f\n",
                so.window_sec, window, median, Percentile(us, 0.99), 100 * RmsError(est, poses), kTargetUs,
                median / kTargetUs);
  }
  if (which == "both" || which == "batch") {
    adt::est::Smoother batch(adt::est::SmootherKind::kBatch, adt::est::SmootherBatchMethod(), options, so, layout);
    const auto t0 = adt::est::ThreadCpuClock::now();
    for (const auto& e : epochs) batch.Push(e);
    const double push_sec = std::chrono::duration<double>(adt::est::ThreadCpuClock::now() - t0).count();
    const auto t1 = adt::est::ThreadCpuClock::now();
    const std::vector<adt::StateEstimate> est = batch.Finish();
    const double finish_sec = std::chrono::duration<double>(adt::est::ThreadCpuClock::now() - t1).count();
    // <= 10 s for 12 000 epochs (a 10-minute figure-8), scaled linearly for other lengths.
    const double target_sec = 10.0 * n / 12000.0;
    std::printf("batch      %d epochs: CPU build %.2f s + solve and marginals %.2f s; %s; antenna RMS %.2f cm; "
                "target <= %.2f s, ratio %.2f\n",
                n, push_sec, finish_sec, batch.report().BriefReport().c_str(), 100 * RmsError(est, poses), target_sec,
                (push_sec + finish_sec) / target_sec);
  }
  return 0;
}
