// Per-epoch solve time of the estimator on synthetic epochs (median and p99, microseconds), for
// `proposed` with each back-end (own Newton, ceres::Solve, ceres::TinySolver) and for clas_only
// and rtk_reference with the default back-end; plus each back-end's worst distance to the
// Newton solution on the same epochs (equal accuracy check) and how many epochs did not end
// with termination kConverged.
//
// proposed_robust rows: the fault search on clean epochs and with one planted fault per epoch
// (wrong pair, antenna slip, wrong CLAS); there "mean iter" is hypotheses solved per epoch and
// "not converged" counts epochs whose verdicts are wrong in kind (clean: an exclusion; fault: none).
// proposed_robust carries the hinge (joint) factor; the last two rows repeat clean and wrong pair
// without it.
//
// Usage: solve_benchmark [num_epochs=20000] [jump_m=0]
//   jump_m > 0 adds 15 cm-style per-antenna CLAS jumps (pinwheel) so Huber is active everywhere.
// "full" = EpochEstimator::Solve (assembly + solve + outputs + covariances); "solve" = the
// back-end alone on a prebuilt problem. Times are thread CPU time (cpu_clock.h).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/rng.h"
#include "core/stats.h"
#include "estimator/cpu_clock.h"
#include "estimator/epoch_estimator.h"
#include "estimator/synthetic_epoch.h"

namespace {

using adt::est::EpochEstimator;
using adt::est::EstimatorOptions;
using adt::est::MethodOptions;
using adt::est::Solver;
using Clock = adt::est::ThreadCpuClock;  // CPU time: the machine is shared

struct Row {
  std::string label;
  double median_us;
  double p99_us;
  double max_dev_m;
  double mean_iterations;
  int not_converged;
};

Row Summarise(const std::string& label, std::vector<double> t_us, double max_dev, double iters, int not_converged) {
  return Row{label, adt::Percentile(t_us, 0.5), adt::Percentile(t_us, 0.99), max_dev, iters, not_converged};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Per-epoch solve time of the estimator on synthetic epochs (median and p99, thread CPU us): proposed with\n"
      "each back-end, clas_only, rtk_reference, and proposed_robust on clean and faulty epochs."};
  int n = 20000;
  double jump_m = 0.0;
  app.add_option("num_epochs", n, "Synthetic epochs (seed 2024)")->check(CLI::Range(1, 10000000));
  app.add_option("jump_m", jump_m, "Per-antenna CLAS jump in m (pinwheel; > 0 makes Huber active everywhere)")
      ->check(CLI::Range(0.0, 100.0));
  CLI11_PARSE(app, argc, argv);
  const adt::AntennaLayout layout;
  adt::RandomStream rng(2024, "solve_benchmark/epochs");
  std::vector<adt::GnssEpoch> epochs;
  epochs.reserve(n);
  for (int k = 0; k < n; ++k) {
    adt::est::SyntheticNoise noise;
    noise.clas_common_fraction = 0.7;
    if (jump_m > 0.0) {
      const double a = rng.Uniform(-3.14159, 3.14159);
      for (int i = 0; i < 4; ++i) {
        const double ai = a + i * 1.5707963267948966;
        noise.clas_fault_W[i] = jump_m * Eigen::Vector3d(std::cos(ai), std::sin(ai), 0.0);
      }
    }
    epochs.push_back(adt::est::MakeSyntheticEpoch(layout, adt::est::RandomPose(&rng), noise, &rng));
  }

  std::vector<Row> rows;
  std::vector<std::vector<Eigen::Vector3d>> newton_solution(n, std::vector<Eigen::Vector3d>(4));
  const Solver solvers[3] = {Solver::kGaussNewton, Solver::kCeres, Solver::kTinySolver};

  // Full per-epoch estimate of `proposed` per back-end.
  for (Solver solver : solvers) {
    EstimatorOptions options;
    options.solver = solver;
    EpochEstimator estimator(adt::est::ProposedMethod(), options, layout);
    std::vector<double> t_us(n);
    double max_dev = 0.0, iters = 0.0;
    int bad = 0;
    for (int k = 0; k < n; ++k) {
      const auto start = Clock::now();
      const adt::StateEstimate e = estimator.Solve(epochs[k]);
      t_us[k] = std::chrono::duration<double, std::micro>(Clock::now() - start).count();
      iters += e.report.iterations;
      bad += e.report.termination != adt::SolveTermination::kConverged;
      for (int i = 0; i < 4; ++i) {
        if (solver == Solver::kGaussNewton) {
          newton_solution[k][i] = e.p_WA_W[i];
        } else {
          max_dev = std::max(max_dev, (e.p_WA_W[i] - newton_solution[k][i]).norm());
        }
      }
    }
    rows.push_back(Summarise("proposed full, " + std::string(adt::EnumToString(solver)), t_us, max_dev, iters / n, bad));
  }
  // Back-end alone on prebuilt problems.
  {
    EstimatorOptions options;
    EpochEstimator builder(adt::est::ProposedMethod(), options, layout);
    std::vector<adt::est::EpochProblem> problems(n);
    std::vector<adt::est::StateVector> guesses(n);
    for (int k = 0; k < n; ++k) {
      adt::StateEstimate scratch;
      builder.BuildProblem(epochs[k], &problems[k], &guesses[k], &scratch);
    }
    for (Solver solver : solvers) {
      std::vector<double> t_us(n);
      double iters = 0.0;
      int bad = 0;
      for (int k = 0; k < n; ++k) {
        adt::est::StateVector x = guesses[k];
        const auto start = Clock::now();
        const adt::est::SolveOutcome out = adt::est::SolveWith(solver, problems[k], options, &x);
        t_us[k] = std::chrono::duration<double, std::micro>(Clock::now() - start).count();
        iters += out.iterations;
        bad += out.termination != adt::SolveTermination::kConverged;
      }
      rows.push_back(
          Summarise("proposed solve only, " + std::string(adt::EnumToString(solver)), t_us, NAN, iters / n, bad));
    }
  }
  // The other two named methods with the default back-end.
  for (const MethodOptions& method : {adt::est::ClasOnlyMethod(), adt::est::RtkReferenceMethod()}) {
    EpochEstimator estimator(method, EstimatorOptions(), layout);
    std::vector<double> t_us(n);
    double iters = 0.0;
    int bad = 0;
    for (int k = 0; k < n; ++k) {
      const auto start = Clock::now();
      const adt::StateEstimate e = estimator.Solve(epochs[k]);
      t_us[k] = std::chrono::duration<double, std::micro>(Clock::now() - start).count();
      iters += e.report.iterations;
      bad += e.report.termination != adt::SolveTermination::kConverged;
    }
    rows.push_back(Summarise(method.name + " full, gauss_newton", t_us, NAN, iters / n, bad));
  }

  // proposed_robust (fault search) on clean epochs and with one planted fault per epoch, each
  // hypothesis class in turn; the error model states the synthetic one (CLAS 70 % common).
  {
    EstimatorOptions options;
    options.clas_shared_fraction = options.clas_shared_fraction_moving = 0.7;
    options.moving_base_antenna_fraction = 0.0;
    const char* labels[4] = {"clean", "wrong pair", "antenna slip", "wrong CLAS"};
    // The four classes, then clean and wrong pair again without the hinge.
    for (int run = 0; run < 6; ++run) {
      const bool no_hinge = run >= 4;
      const int fault = no_hinge ? run - 4 : run;
      adt::est::MethodOptions method = adt::est::ProposedRobustMethod();
      if (no_hinge) method.use_hinge = false;
      EpochEstimator estimator(method, options, layout);
      adt::RandomStream frng(7, "solve_benchmark/faults");
      std::vector<double> t_us(n);
      double iters = 0.0;
      int found = 0;
      for (int k = 0; k < n; ++k) {
        adt::GnssEpoch epoch = epochs[k];
        epoch.t_sec = 10.0 * k;  // unrelated random poses: no speed memory
        const Eigen::Vector3d v = frng.Uniform(0.2, 2.0) * Eigen::Vector3d(frng.Normal(), frng.Normal(), frng.Normal()).normalized();
        const int target = k % 4;
        if (fault == 1) epoch.moving_base[(k % 6)].b_W += v;
        if (fault == 2) {
          for (int m = 0; m < adt::kNumPairs; ++m) {
            if (adt::kPairs[m].rover == target) epoch.moving_base[m].b_W += v;
            if (adt::kPairs[m].base == target) epoch.moving_base[m].b_W -= v;
          }
        }
        if (fault == 3) epoch.clas[target].p_W += v;
        const auto start = Clock::now();
        const adt::StateEstimate e = estimator.Solve(epoch);
        t_us[k] = std::chrono::duration<double, std::micro>(Clock::now() - start).count();
        iters += e.report.iterations;
        int rejected = 0;
        for (auto verdict : e.moving_base_verdict) rejected += verdict == adt::FactorVerdict::kRejected;
        for (auto verdict : e.clas_verdict) rejected += verdict == adt::FactorVerdict::kRejected;
        found += fault == 0 ? rejected == 0 : rejected > 0;
      }
      // "not converged" column: epochs whose verdicts are wrong in kind (clean: any exclusion;
      // fault: none); "mean iter": hypotheses solved per epoch.
      rows.push_back(Summarise(std::string(no_hinge ? "proposed_robust no hinge, " : "proposed_robust full, ") + labels[fault],
                               t_us, NAN, iters / n, n - found));
    }
  }

  std::printf("solve_benchmark: %d synthetic epochs, per-antenna CLAS jump %.3f m\n\n", n, jump_m);
  std::printf("| %-36s | %10s | %10s | %12s | %10s | %13s |\n", "case", "median us", "p99 us", "max dev mm",
              "mean iter", "not converged");
  std::printf("|%s|%s|%s|%s|%s|%s|\n", std::string(38, '-').c_str(), std::string(12, '-').c_str(),
              std::string(12, '-').c_str(), std::string(14, '-').c_str(), std::string(12, '-').c_str(),
              std::string(15, '-').c_str());
  for (const Row& r : rows) {
    char dev[32] = "-";
    if (!std::isnan(r.max_dev_m)) std::snprintf(dev, sizeof dev, "%.2e", r.max_dev_m * 1e3);
    std::printf("| %-36s | %10.2f | %10.2f | %12s | %10.2f | %13d |\n", r.label.c_str(), r.median_us, r.p99_us, dev,
                r.mean_iterations, r.not_converged);
  }
  return 0;
}
