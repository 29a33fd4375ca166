// Whole-pipeline throughput of the two reference scenarios, measured the way the bench runs them
// (bench::RunScenario, every output file written, no figures, no report.html):
//   - figure8:   scenarios/figure8.yaml, 10 simulated minutes, its three methods; target 300x
//   - haul_road: scenarios/haul_road.yaml as committed; target 200x
// For each it prints, per stage (physics, GNSS emulator, estimator, write, the rest), the wall and
// the CPU time of the running thread, the real-time factor (simulated s / s) by wall clock and by
// CPU time, and the ratio of each to its target. With --repeat N each scenario runs N times back
// to back and the run with the median wall time is reported (the machine is shared: wall time
// counts the time spent waiting for a core, CPU time does not). Totals and stage wall times come
// from those runs; the stage CPU times from one more run that reads the thread's CPU clock around
// every stage, because that clock costs a system call (~1.4 us on this VM, 8 reads per epoch:
// about 0.14 s per 10-minute run) and would otherwise inflate the figures it measures.
//
// Usage: pipeline_benchmark [--repeat 3] [--only figure8|haul_road] [--scenarios DIR] [--out DIR]
//                           [--set key=value ...] [--keep] [--check]      (--help for all)
// With --check the exit status is 1 when a wall-clock target is missed; otherwise always 0.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "bench/pipeline.h"
#include "bench/scenario.h"
#include "core/error.h"

namespace {

namespace fs = std::filesystem;

struct Case {
  std::string name;  // scenario file stem
  double target_x;   // real-time factor to reach, wall clock
};

struct Measured {
  adt::bench::RunTiming timing;
  std::size_t epochs = 0;
};

std::string LoadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return in ? a + " " + b + " " + c : std::string("unknown");
}

std::string Compliance(const adt::sim::TruckOptions& t) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), "oscillation joint %s, walking-beam bogie %s, front suspension %s",
                t.oscillation.enabled ? "on" : "off", t.suspension.walking_beam ? "on" : "off",
                t.suspension.front_stiffness_n_per_m > 0 ? "on" : "off");
  return buf;
}

void PrintCase(const Case& c, const adt::bench::Scenario& s, const std::vector<Measured>& runs,
               const Measured& instrumented, bool* missed) {
  std::vector<std::size_t> order(runs.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return runs[a].timing.total_sec < runs[b].timing.total_sec; });
  const Measured& m = runs[order[order.size() / 2]];
  const adt::bench::RunTiming& t = m.timing;
  const adt::bench::RunTiming& ti = instrumented.timing;
  std::string methods;
  for (const auto& method : s.estimator.methods) methods += (methods.empty() ? "" : ", ") + method.name;
  std::printf("## %s: %.0f s simulated, %zu epochs at %.0f Hz, physics step %.4g s\n\n", c.name.c_str(),
              s.duration_sec, m.epochs, s.gnss.rate_hz, s.truck.physics.step_sec);
  std::printf("methods: %s; truck compliance: %s; plots off, report.html off, every CSV written\n\n",
              methods.c_str(), Compliance(s.truck).c_str());
  std::printf("| stage | wall s | share of wall | CPU s (instrumented run) | share of CPU |\n|---|---|---|---|---|\n");
  const double other_wall = t.total_sec - t.simulate_sec - t.gnss_sec - t.estimate_sec - t.write_sec - t.plot_sec;
  const double other_cpu = ti.total_cpu_sec - ti.simulate_cpu_sec - ti.gnss_cpu_sec - ti.estimate_cpu_sec -
                           ti.write_cpu_sec - ti.plot_cpu_sec;
  const struct {
    const char* name;
    double wall, cpu;
  } rows[] = {{"physics (truck simulation)", t.simulate_sec, ti.simulate_cpu_sec},
              {"GNSS emulator", t.gnss_sec, ti.gnss_cpu_sec},
              {"estimator (all methods)", t.estimate_sec, ti.estimate_cpu_sec},
              {"write (CSV, JSON, summary)", t.write_sec, ti.write_cpu_sec},
              {"other (metrics, setup, run.json)", other_wall, other_cpu}};
  for (const auto& r : rows) {
    std::printf("| %s | %.3f | %.1f %% | %.3f | %.1f %% |\n", r.name, r.wall, 100.0 * r.wall / t.total_sec, r.cpu,
                100.0 * r.cpu / ti.total_cpu_sec);
  }
  std::printf("| total of the instrumented run | (%.3f) | | %.3f | 100 %% |\n", ti.total_sec, ti.total_cpu_sec);
  std::printf("| **total** | **%.3f** | 100 %% | **%.3f** (uninstrumented) | |\n", t.total_sec, t.total_cpu_sec);
  const double x_wall = s.duration_sec / t.total_sec;
  const double x_cpu = s.duration_sec / t.total_cpu_sec;
  std::printf("\nreal-time factor: %.0fx by wall clock = %.2f of the %.0fx target (%s); %.0fx by CPU time = %.2f of it\n",
              x_wall, x_wall / c.target_x, c.target_x, x_wall >= c.target_x ? "met" : "MISSED", x_cpu,
              x_cpu / c.target_x);
  std::printf("runs (wall s / CPU s):");
  for (const Measured& r : runs) std::printf(" %.3f/%.3f", r.timing.total_sec, r.timing.total_cpu_sec);
  std::printf("  (median by wall reported); instrumented run %.3f/%.3f\n\n", ti.total_sec, ti.total_cpu_sec);
  if (x_wall < c.target_x) *missed = true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Whole-pipeline throughput: the 10-minute figure-8 (three methods) and the default haul road, no plots.\n"
      "Prints per stage (physics, GNSS emulator, estimator, write) wall and CPU time, the real-time factor and\n"
      "its ratio to the target (figure8 300x, haul_road 200x by wall clock on one core)."};
  int repeat = 3;
  std::string only;
  std::string scenarios_dir = ADT_SOURCE_DIR "/scenarios";
  std::string out_dir;
  bool keep = false;
  bool check = false;
  std::vector<std::string> overrides;
  app.add_option("--repeat", repeat, "Runs per scenario, back to back; the median by wall time is reported")
      ->check(CLI::Range(1, 100));
  app.add_option("--only", only, "Run one scenario only")->check(CLI::IsMember({"figure8", "haul_road"}));
  app.add_option("--scenarios", scenarios_dir, "Directory holding figure8.yaml and haul_road.yaml");
  app.add_option("--out", out_dir, "Directory for the runs' outputs (default: a new temporary directory)");
  app.add_flag("--keep", keep, "Keep the outputs (default: removed at the end)");
  app.add_option("--set", overrides,
                 "Override a scenario key in both scenarios, e.g. --set truck.physics.step_sec=0.01 (repeatable; "
                 "the targets are for the defaults)");
  app.add_flag("--check", check, "Exit with status 1 when a wall-clock target is missed");
  CLI11_PARSE(app, argc, argv);

  bool made_temp = false;
  if (out_dir.empty()) {
    std::string templ = (fs::temp_directory_path() / "pipeline_benchmark.XXXXXX").string();
    if (::mkdtemp(templ.data()) == nullptr) {
      std::fprintf(stderr, "pipeline_benchmark: cannot create a temporary directory\n");
      return 1;
    }
    out_dir = templ;
    made_temp = true;
  }
  std::printf("# Pipeline throughput (pipeline_benchmark, %d run%s per scenario)\n\n", repeat, repeat == 1 ? "" : "s");
  std::printf("load average at start: %s; %ld cores online; one thread\n\n", LoadAverage().c_str(),
              ::sysconf(_SC_NPROCESSORS_ONLN));
  for (const std::string& o : overrides) std::printf("override: %s (not the default scenario)\n\n", o.c_str());
  const std::vector<Case> cases = {{"figure8", 300.0}, {"haul_road", 200.0}};
  bool missed = false;
  int status = 0;
  for (const Case& c : cases) {
    if (!only.empty() && only != c.name) continue;
    try {
      const adt::bench::Scenario s = adt::bench::LoadScenarioFile(scenarios_dir + "/" + c.name + ".yaml", overrides);
      auto run = [&](bool stage_cpu_time) {
        adt::bench::RunConfig config;
        config.out_dir = (fs::path(out_dir) / c.name).string();
        config.allow_plots = false;
        config.html_report = false;
        config.stage_cpu_time = stage_cpu_time;
        const adt::bench::RunResult r = adt::bench::RunScenario(s, config);
        return Measured{r.timing, r.epochs};
      };
      std::vector<Measured> runs;
      for (int i = 0; i < repeat; ++i) runs.push_back(run(false));
      const Measured instrumented = run(true);
      PrintCase(c, s, runs, instrumented, &missed);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "pipeline_benchmark: %s: %s\n", c.name.c_str(), e.what());
      status = 1;
    }
  }
  std::printf("load average at end: %s\n", LoadAverage().c_str());
  if (made_temp && !keep) {
    std::error_code ec;
    fs::remove_all(out_dir, ec);
  } else {
    std::printf("outputs in %s\n", out_dir.c_str());
  }
  if (status != 0) return status;
  return check && missed ? 1 : 0;
}
