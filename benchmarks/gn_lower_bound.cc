// Lower bound for the per-epoch solve: a hand-written 12x12 Gauss-Newton on the same synthetic
// epochs as estimator/solve_benchmark (same seed and stream), with no robust kernel, no status
// logic, no verdicts and no output covariances: CLAS position blocks, the six moving-base baselines
// and the two baseline lengths, whitened by the reported covariances (one 3x3 Cholesky each),
// normal equations in fixed-size Eigen, LLT, at most 5 iterations. Whatever EpochEstimator::Solve
// takes beyond this is bookkeeping, robustness and covariance output, not the least squares.
// It times EpochEstimator::Solve of `proposed` on the same epochs in the same run, interleaved
// epoch by epoch with the bound (load on a shared machine hits both alike), and prints both
// medians and their ratio, plus the timer's own cost (one clock read, included in every sample)
// and the ratio with it subtracted, then the same ratio timed in batches of 50 epochs per clock
// read (no timer inside a sample). It also prints the largest distance to the `proposed`
// solution (same problem check).
//
// Usage: gn_lower_bound [num_epochs=20000]
#include <CLI/CLI.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "core/rng.h"
#include "core/stats.h"
#include "estimator/cpu_clock.h"
#include "estimator/epoch_estimator.h"
#include "estimator/synthetic_epoch.h"

namespace {

using Clock = adt::est::ThreadCpuClock;  // CPU time: the machine is shared
using Vec12 = Eigen::Matrix<double, 12, 1>;
using Mat12 = Eigen::Matrix<double, 12, 12>;

// Whitening W with W^T W = cov^-1 (W = L^-1 for cov = L L^T).
Eigen::Matrix3d SqrtInfo(const Eigen::Matrix3d& cov) {
  const Eigen::Matrix3d l = cov.llt().matrixL();
  return l.triangularView<Eigen::Lower>().solve(Eigen::Matrix3d::Identity());
}

Vec12 SolveEpoch(const adt::GnssEpoch& e, double l12_m, double l34_m, double inv_sigma_len) {
  std::array<Eigen::Matrix3d, adt::kNumAntennas> w_clas;
  std::array<Eigen::Matrix3d, adt::kNumPairs> w_mb;
  for (int i = 0; i < adt::kNumAntennas; ++i) w_clas[i] = SqrtInfo(e.clas[i].cov_W);
  for (int p = 0; p < adt::kNumPairs; ++p) w_mb[p] = SqrtInfo(e.moving_base[p].cov_W);
  const Eigen::Vector3d origin = e.clas[0].p_W;
  Vec12 x;
  for (int i = 0; i < adt::kNumAntennas; ++i) x.segment<3>(3 * i) = e.clas[i].p_W - origin;
  for (int iter = 0; iter < 5; ++iter) {
    Mat12 h = Mat12::Zero();
    Vec12 g = Vec12::Zero();
    for (int i = 0; i < adt::kNumAntennas; ++i) {
      const Eigen::Matrix3d& w = w_clas[i];
      const Eigen::Vector3d r = w * (x.segment<3>(3 * i) - (e.clas[i].p_W - origin));
      h.block<3, 3>(3 * i, 3 * i) += w.transpose() * w;
      g.segment<3>(3 * i) += w.transpose() * r;
    }
    for (int p = 0; p < adt::kNumPairs; ++p) {
      const int a = adt::kPairs[p].base, b = adt::kPairs[p].rover;
      const Eigen::Matrix3d& w = w_mb[p];
      const Eigen::Vector3d r = w * (x.segment<3>(3 * b) - x.segment<3>(3 * a) - e.moving_base[p].b_W);
      const Eigen::Matrix3d wtw = w.transpose() * w;
      h.block<3, 3>(3 * a, 3 * a) += wtw;
      h.block<3, 3>(3 * b, 3 * b) += wtw;
      h.block<3, 3>(3 * a, 3 * b) -= wtw;
      h.block<3, 3>(3 * b, 3 * a) -= wtw;
      g.segment<3>(3 * b) += w.transpose() * r;
      g.segment<3>(3 * a) -= w.transpose() * r;
    }
    const int pairs[2][2] = {{0, 1}, {2, 3}};
    const double lengths[2] = {l12_m, l34_m};
    for (int k = 0; k < 2; ++k) {
      const int a = pairs[k][0], b = pairs[k][1];
      const Eigen::Vector3d d = x.segment<3>(3 * b) - x.segment<3>(3 * a);
      const double n = d.norm();
      const double r = (n - lengths[k]) * inv_sigma_len;
      const Eigen::RowVector3d j = (inv_sigma_len / n) * d.transpose();
      const Eigen::Matrix3d jtj = j.transpose() * j;
      h.block<3, 3>(3 * a, 3 * a) += jtj;
      h.block<3, 3>(3 * b, 3 * b) += jtj;
      h.block<3, 3>(3 * a, 3 * b) -= jtj;
      h.block<3, 3>(3 * b, 3 * a) -= jtj;
      g.segment<3>(3 * b) += j.transpose() * r;
      g.segment<3>(3 * a) -= j.transpose() * r;
    }
    const Vec12 dx = h.llt().solve(-g);
    x += dx;
    if (dx.cwiseAbs().maxCoeff() < 1e-7) break;
  }
  for (int i = 0; i < adt::kNumAntennas; ++i) x.segment<3>(3 * i) += origin;
  return x;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Lower bound of the per-epoch solve: a hand-written 12x12 Gauss-Newton on solve_benchmark's epochs, timed\n"
      "interleaved with proposed's full EpochEstimator::Solve; prints both medians and their ratio (target 2)."};
  int n = 20000;
  app.add_option("num_epochs", n, "Synthetic epochs (solve_benchmark's, seed 2024)")->check(CLI::Range(1, 10000000));
  CLI11_PARSE(app, argc, argv);
  const adt::AntennaLayout layout;
  // The epochs of solve_benchmark (jump_m = 0): same seed, stream name and draw order.
  adt::RandomStream rng(2024, "solve_benchmark/epochs");
  std::vector<adt::GnssEpoch> epochs;
  epochs.reserve(n);
  for (int k = 0; k < n; ++k) {
    adt::est::SyntheticNoise noise;
    noise.clas_common_fraction = 0.7;
    epochs.push_back(adt::est::MakeSyntheticEpoch(layout, adt::est::RandomPose(&rng), noise, &rng));
  }
  const adt::est::EstimatorOptions options;
  const double inv_sigma = 1.0 / options.baseline_length_sigma_m;
  adt::est::EpochEstimator estimator(adt::est::ProposedMethod(), options, layout);
  std::vector<double> t_us(n), full_us(n), clock_us(n);
  std::vector<Vec12> solutions(n);
  double max_dev_m = 0.0;
  for (int k = 0; k < n; ++k) {
    auto start = Clock::now();
    auto stop = Clock::now();
    clock_us[k] = std::chrono::duration<double, std::micro>(stop - start).count();
    start = Clock::now();
    solutions[k] = SolveEpoch(epochs[k], layout.length_12_m(), layout.length_34_m(), inv_sigma);
    stop = Clock::now();
    t_us[k] = std::chrono::duration<double, std::micro>(stop - start).count();
    start = Clock::now();
    const adt::StateEstimate e = estimator.Solve(epochs[k]);
    stop = Clock::now();
    full_us[k] = std::chrono::duration<double, std::micro>(stop - start).count();
    for (int i = 0; i < adt::kNumAntennas; ++i) {
      max_dev_m = std::max(max_dev_m, (e.p_WA_W[i] - solutions[k].segment<3>(3 * i)).norm());
    }
  }
  // The same epochs again, timed in batches of kBatch epochs per clock read: where the thread CPU
  // clock is a system call (1.2 us on the 2-core VM, half a bound sample) each sample carries that
  // call and the cache state it leaves; a batch spreads one read over kBatch solves. Batches of the
  // bound and of Solve alternate on the same epochs, so load hits both alike.
  constexpr int kBatch = 50;
  const int num_batches = n / kBatch;
  std::vector<double> batch_bound_us(num_batches), batch_full_us(num_batches);
  adt::est::EpochEstimator batch_estimator(adt::est::ProposedMethod(), options, layout);
  double sink = 0.0;
  for (int b = 0; b < num_batches; ++b) {
    const int k0 = b * kBatch;
    auto start = Clock::now();
    for (int k = k0; k < k0 + kBatch; ++k) {
      sink += SolveEpoch(epochs[k], layout.length_12_m(), layout.length_34_m(), inv_sigma)(0);
    }
    auto stop = Clock::now();
    batch_bound_us[b] = std::chrono::duration<double, std::micro>(stop - start).count() / kBatch;
    start = Clock::now();
    for (int k = k0; k < k0 + kBatch; ++k) sink += batch_estimator.Solve(epochs[k]).p_WA_W[0].x();
    stop = Clock::now();
    batch_full_us[b] = std::chrono::duration<double, std::micro>(stop - start).count() / kBatch;
  }
  const double bound = adt::Percentile(t_us, 0.5), full = adt::Percentile(full_us, 0.5);
  const double clock = adt::Percentile(clock_us, 0.5);
  std::printf("gn_lower_bound: %d synthetic epochs (solve_benchmark's), timed interleaved in one run\n\n", n);
  std::printf("| %-40s | %10s | %10s |\n|%s|%s|%s|\n", "case", "median us", "p99 us", std::string(42, '-').c_str(),
              std::string(12, '-').c_str(), std::string(12, '-').c_str());
  std::printf("| %-40s | %10.2f | %10.2f |\n", "hand-written 12x12 Gauss-Newton (bound)", bound,
              adt::Percentile(t_us, 0.99));
  std::printf("| %-40s | %10.2f | %10.2f |\n", "EpochEstimator proposed full Solve", full, adt::Percentile(full_us, 0.99));
  std::printf("| %-40s | %10.2f | %10.2f |\n", "timer (one clock read, in every sample)", clock,
              adt::Percentile(clock_us, 0.99));
  std::printf("\nratio proposed / bound (medians): %.2f; with the timer subtracted from both: %.2f\n", full / bound,
              (full - clock) / std::max(bound - clock, 1e-3));
  if (num_batches > 0) {
    const double bb = adt::Percentile(batch_bound_us, 0.5), bf = adt::Percentile(batch_full_us, 0.5);
    std::printf("in batches of %d epochs per clock read (%d batches, median of the batch means): bound %.2f us, "
                "proposed %.2f us, ratio %.2f (target 2)\n",
                kBatch, num_batches, bb, bf, bf / bb);
  }
  std::printf("largest antenna distance bound vs proposed: %.3e mm (Huber inactive on clean epochs)\n",
              max_dev_m * 1e3);
  volatile double keep = sink;  // the batch bound solves' results are used, so they are not optimised away
  (void)keep;
  return 0;
}
