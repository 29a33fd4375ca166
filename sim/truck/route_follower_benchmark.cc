// Cost of closing the loop, per GNSS epoch: one estimate delivered (its latency replayed) and the
// ten 5 ms physics steps of a 20 Hz epoch propagated, beside the follower's own update that open
// loop already pays. Compare with a run's CPU time per epoch (`adtbench run` prints it).
//   build/sim/truck/route_follower_benchmark
#include <benchmark/benchmark.h>

#include <cmath>

#include "sim/truck/route_follower.h"

namespace {

adt::StateEstimate Estimate(double t) {
  adt::StateEstimate e;
  e.t_sec = t;
  e.heading_valid = e.articulation_valid = e.control_point_valid = true;
  e.p_WC_W = Eigen::Vector3d(2.78 * t, 0.0, 1.2);
  e.heading_rad = 0.01 * std::sin(t);
  e.articulation_rad = 0.2;
  return e;
}

void BM_ClosedLoopFeedbackPerEpoch(benchmark::State& state) {
  adt::sim::EstimateFeedback feedback({}, adt::sim::GeometryOptions{}, 2.78);
  double t = 0.0;
  for (auto _ : state) {
    feedback.Deliver(Estimate(t - 0.05));  // one epoch of latency
    for (int k = 0; k < 10; ++k) feedback.Advance(0.005, 2.78, 0.01);
    t += 0.05;
    benchmark::DoNotOptimize(feedback.pose());
  }
}
BENCHMARK(BM_ClosedLoopFeedbackPerEpoch);

void BM_FollowerUpdatePerEpoch(benchmark::State& state) {
  adt::sim::RouteOptions route;
  adt::sim::RouteFollower follower(adt::sim::BuildReferencePath(route), route, adt::sim::GeometryOptions{}, 0.78);
  adt::sim::FollowerPose pose;
  for (auto _ : state) {
    for (int k = 0; k < 10; ++k) benchmark::DoNotOptimize(follower.Update(pose));
  }
}
BENCHMARK(BM_FollowerUpdatePerEpoch);

}  // namespace

BENCHMARK_MAIN();
