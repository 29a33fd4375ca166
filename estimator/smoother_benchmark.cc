// Benchmark of the smoothers (not a test): synthetic figure-8 epochs at 20 Hz (a lemniscate of
// 20 m lobes at ~2.8 m/s, CLAS errors with a common part, per-antenna moving-base errors), then
//   fixed lag: CPU time per epoch (median, p99) with the given window, and its window length;
//   batch: CPU time of Finish() over all epochs, iterations, convergence.
// Each line ends with the acceptance target and the ratio measured / target (one run, so the
// ratio is not skewed by a machine's load changing between programs; CPU time of this thread).
// Also the RMS antenna-position error against the synthetic truth, to see that the work is real
// (the synthetic lemniscate does not follow the articulated kinematics the truck-motion and
// non-holonomic factors assume, so these RMS figures are not the smoothers' accuracy).
//
// Usage: smoother_benchmark [epochs=12000] [window_sec=2.0]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "core/rng.h"
#include "estimator/cpu_clock.h"
#include "estimator/smoother.h"
#include "estimator/synthetic_epoch.h"

namespace {

using adt::est::SyntheticPose;

std::vector<adt::GnssEpoch> Figure8(int n, std::vector<SyntheticPose>* poses) {
  const adt::AntennaLayout layout;
  adt::RandomStream rng(77, "smoother_benchmark");
  adt::est::SyntheticNoise noise;
  noise.clas_common_fraction = 0.6;
  noise.mb_per_antenna = true;
  const double a = 20.0, w = 2.78 / (2.0 * a);  // ~2.8 m/s on average
  std::vector<adt::GnssEpoch> out;
  for (int k = 0; k < n; ++k) {
    const double t = 0.05 * k;
    const Eigen::Vector3d p(a * std::sin(w * t), a * std::sin(w * t) * std::cos(w * t), 0.0);
    const Eigen::Vector2d v(a * w * std::cos(w * t), a * w * std::cos(2 * w * t));
    SyntheticPose pose{p, std::atan2(v.y(), v.x()), 0.2 * std::sin(2 * w * t)};
    adt::GnssEpoch e = adt::est::MakeSyntheticEpoch(layout, pose, noise, &rng);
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
  const int n = argc > 1 ? std::atoi(argv[1]) : 12000;
  adt::est::SmootherOptions so;
  if (argc > 2) so.window_sec = std::atof(argv[2]);
  std::vector<SyntheticPose> poses;
  const std::vector<adt::GnssEpoch> epochs = Figure8(n, &poses);
  const adt::est::EstimatorOptions options;
  const adt::AntennaLayout layout;

  {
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
  {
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
