// physics_benchmark: the accuracy/speed table the default physics step was chosen from.
//
// For each stepper and step size: physics steps per second and the real-time factor of a
// 10-minute figure-8 sampled at 20 Hz (truth only), and the steady-turn error of yaw rate per
// speed against the kinematic articulated model at 15 and 35 deg articulation.
// Usage: physics_benchmark [sim_seconds=600]. Timings on a shared machine swing 2-3x.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>

#include "core/angles.h"
#include "sim/truck/route.h"
#include "sim/truck/truck_simulation.h"

namespace {

using adt::sim::RouteKind;
using adt::sim::Stepper;

// Relative error of (yaw rate / speed) against sin(g) / (l_f cos(g) + l_r) at the measured g.
double SteadyTurnError(const adt::sim::TruckOptions& truck, double articulation_deg) {
  adt::sim::RouteOptions route;
  route.kind = RouteKind::kStraight;
  route.straight_length_m = 1000.0;
  adt::sim::TruckSimulation sim(truck, adt::sim::TerrainOptions{}, route);
  sim.SetManualCommand(route.speed_mps, adt::DegToRad(articulation_deg));
  sim.AdvanceTo(15.0);
  const adt::TruthSample a = sim.Truth();
  double heading_change = 0.0, speed_sum = 0.0, gamma_sum = 0.0, last = a.heading_rad;
  const int n = 200;
  for (int k = 1; k <= n; ++k) {
    sim.AdvanceTo(15.0 + 0.05 * k);
    const adt::TruthSample s = sim.Truth();
    heading_change += adt::WrapToPi(s.heading_rad - last);
    last = s.heading_rad;
    speed_sum += s.speed_mps;
    gamma_sum += s.articulation_rad;
  }
  const double t = sim.time_sec() - a.t_sec;
  const double gamma = gamma_sum / n;
  const double measured = heading_change / t / (speed_sum / n);
  const double kinematic = adt::sim::CurvatureForArticulation(gamma, truck.geometry.l_f_m, truck.geometry.l_r_m);
  return measured / kinematic - 1.0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Physics steps per second and real-time factor of a figure-8 per stepper and step size (truth only, one\n"
      "core), and the steady-turn yaw-rate error against the kinematic articulated model."};
  double sim_sec = 600.0;
  app.add_option("sim_seconds", sim_sec, "Simulated seconds per configuration")->check(CLI::Range(1.0, 86400.0));
  CLI11_PARSE(app, argc, argv);
  struct Choice {
    Stepper stepper;
    double step_sec;
  };
  const Choice choices[] = {{Stepper::kWorldStep, 0.001},  {Stepper::kWorldStep, 0.0025}, {Stepper::kWorldStep, 0.005},
                            {Stepper::kWorldStep, 0.01},   {Stepper::kQuickStep, 0.0025}, {Stepper::kQuickStep, 0.005},
                            {Stepper::kQuickStep, 0.01}};
  std::printf("figure-8 (lobe 20 m, 2.78 m/s) for %.0f s sampled at 20 Hz, truth only, one core\n", sim_sec);
  std::printf("%-11s %8s %12s %10s %14s %14s %12s\n", "stepper", "step_ms", "steps/s", "realtime_x",
              "turn_err_15deg", "turn_err_35deg", "max_xtrack_m");
  for (const Choice& c : choices) {
    adt::sim::TruckOptions truck;
    truck.physics.stepper = c.stepper;
    truck.physics.step_sec = c.step_sec;
    try {
      const double e15 = SteadyTurnError(truck, 15.0);
      const double e35 = SteadyTurnError(truck, 35.0);
      adt::sim::RouteOptions route;
      route.kind = RouteKind::kFigure8;
      adt::sim::TruckSimulation sim(truck, adt::sim::TerrainOptions{}, route);
      adt::sim::ReferencePath path = adt::sim::BuildReferencePath(route);
      double max_xtrack = 0.0;
      double checksum = 0.0;
      const auto t0 = std::chrono::steady_clock::now();
      const int epochs = static_cast<int>(sim_sec * 20.0);
      for (int k = 1; k <= epochs; ++k) {
        sim.AdvanceTo(0.05 * k);
        checksum += sim.Truth().p_WC_W.x();
      }
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      // Cross-track measured after the timing (a second run) so it does not count in the timing.
      adt::sim::TruckSimulation sim2(truck, adt::sim::TerrainOptions{}, route);
      for (int k = 1; k <= epochs; ++k) {
        sim2.AdvanceTo(0.05 * k);
        if (sim2.time_sec() > 20.0) {
          max_xtrack = std::max(max_xtrack, adt::sim::DistanceToPath(path, sim2.FrontAxleCentre().head<2>()));
        }
      }
      std::printf("%-11s %8.2f %12.0f %10.1f %13.2f%% %13.2f%% %12.3f\n",
                  c.stepper == Stepper::kWorldStep ? "world_step" : "quick_step", c.step_sec * 1e3,
                  static_cast<double>(sim.physics_steps()) / wall, sim_sec / wall, 100.0 * e15, 100.0 * e35, max_xtrack);
      if (!std::isfinite(checksum)) std::printf("  (non-finite truth)\n");
    } catch (const std::exception& e) {
      std::printf("%-11s %8.2f  failed: %s\n", c.stepper == Stepper::kWorldStep ? "world_step" : "quick_step",
                  c.step_sec * 1e3, e.what());
    }
  }
  return 0;
}
