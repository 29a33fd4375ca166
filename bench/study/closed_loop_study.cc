#include "bench/study/closed_loop_study.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "bench/eval/road_metrics.h"
#include "bench/metric_keys.h"
#include "bench/pipeline.h"
#include "bench/scenario.h"
#include "core/error.h"
#include "core/stats.h"
#include "sim/truck/route.h"

namespace adt::bench {
namespace fs = std::filesystem;
namespace {

// The road numbers of one run: the flat road keys plus the fault window's cross-track peaks.
struct RoadRun {
  FlatMetrics road;                 // road.* keys of the run
  double window_front_max_m = std::nan("");
  double window_rear_max_m = std::nan("");
};

RoadRun RunOne(Scenario s, const est::MethodOptions& method, bool closed, const std::string& scratch,
               const std::atomic<bool>* cancel) {
  s.estimator.methods = {method};
  s.control.feedback = closed ? method.name : "truth";
  s.output.write_truth = s.output.write_gnss = s.output.write_estimates = s.output.plots = false;
  std::string why;
  if (!s.IsValid(&why)) throw InputError("study scenario '" + s.name + "': " + why);
  const sim::ReferencePath path = sim::BuildReferencePath(s.route);
  const double l_f = s.truck.geometry.l_f_m, l_r = s.truck.geometry.l_r_m;
  std::vector<double> t, front, rear;
  double first_fault = std::nan(""), last_fault = std::nan("");
  int hint_f = 0, hint_r = 0;
  RunConfig config;
  config.out_dir = scratch;
  config.allow_plots = false;
  config.cancel = cancel;
  config.on_epoch = [&](const TruthSample& truth, const GnssEpoch&, const GnssErrorTruth& errors,
                        const std::vector<StateEstimate>&) {
    const Eigen::Vector2d p_f = (truth.X_WF * Eigen::Vector3d(l_f, 0, 0)).head<2>();
    const Eigen::Vector2d p_r = (truth.X_WR * Eigen::Vector3d(-l_r, 0, 0)).head<2>();
    t.push_back(truth.t_sec);
    front.push_back(std::abs(eval::SignedCrossTrack(path.points_W, path.closed, p_f, &hint_f)));
    rear.push_back(std::abs(eval::SignedCrossTrack(path.points_W, path.closed, p_r, &hint_r)));
    if (eval::AnyInjectedFault(errors)) {
      if (!std::isfinite(first_fault)) first_fault = truth.t_sec;
      last_fault = truth.t_sec;
    }
  };
  const RunResult r = RunScenario(s, config);
  RoadRun out;
  for (const auto& [key, v] : FlattenMetrics(r.metrics, nullptr)) {
    if (key.rfind("road.", 0) == 0) out.road.emplace_back(key, v);
  }
  if (std::isfinite(first_fault)) {
    out.window_front_max_m = out.window_rear_max_m = 0.0;
    for (std::size_t k = 0; k < t.size(); ++k) {
      if (t[k] < first_fault || t[k] > last_fault + kFaultWindowTailSec) continue;
      out.window_front_max_m = std::max(out.window_front_max_m, front[k]);
      out.window_rear_max_m = std::max(out.window_rear_max_m, rear[k]);
    }
  }
  return out;
}

std::string F(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

// "mean [lo, hi]" over the seeds (95 % Student interval), "-" without finite values.
std::string Cell(const std::vector<double>& values, int digits) {
  std::vector<double> v;
  for (double x : values) {
    if (std::isfinite(x)) v.push_back(x);
  }
  if (v.empty()) return "-";
  const MeanInterval m = ComputeMeanInterval(v);
  std::string text = F(m.mean, digits);
  if (m.n > 1) text += " [" + F(m.lo, digits) + ", " + F(m.hi, digits) + "]";
  return text;
}

double Value(const FlatMetrics& flat, const std::string& key) {
  double v = std::nan("");
  FindMetric(flat, key, &v);
  return v;
}

}  // namespace

std::string ClosedLoopStudySection(const std::vector<fs::path>& files, const std::vector<est::MethodOptions>& defences,
                                   int seeds, const std::string& scratch, const std::atomic<bool>* cancel,
                                   std::vector<std::pair<std::string, double>>* flat) {
  struct Column {
    const char* title;
    const char* key;  // road.* key, or "window_front" / "window_rear"
    int digits;
  };
  const Column columns[] = {{"front RMS m", "road.front_xte_m.rms", 3},
                            {"front max m", "road.front_xte_m.max", 3},
                            {"rear max m", "road.rear_xte_m.max", 3},
                            {"fault window front max m", "window_front", 3},
                            {"fault window rear max m", "window_rear", 3},
                            {"outside 1 m s", "road.outside_1m.time_sec", 2},
                            {"peak rate demand deg/s", "road.peak_rate_demand_deg_per_sec", 1},
                            {"reactions", "road.reaction_events", 1},
                            {"stops", "road.stops", 1},
                            {"speed loss %", "road.speed_loss_pct", 2}};
  std::ostringstream md;
  md << "## Closed loop: what the failures do to the road\n\n"
     << "Each scenario and seed is driven open loop (the route follower on truth) and closed loop on each "
     << "defence's estimate (`control.feedback`, one epoch of latency, propagated between epochs, the default "
     << "crawl reaction to invalid or degraded estimates); each run estimates with that one method on the same "
     << "emulated GNSS errors. Cross-track of the front axle and rear bogie centres against the route (truth). "
     << "Fault window: first faulty epoch to " << kFaultWindowTailSec << " s after the last. Cells: mean over "
     << seeds << " seeds [95 % Student interval].\n\n";
  for (const fs::path& file : files) {
    const std::string name = file.stem().string();
    const Scenario base = LoadScenarioFile(file.string());
    md << "### " << name << (base.description.empty() ? "" : ": " + base.description) << "\n\n| follower on |";
    for (const auto& c : columns) md << " " << c.title << " |";
    md << "\n|---|";
    for (std::size_t c = 0; c < std::size(columns); ++c) md << "---|";
    md << "\n";
    // Row 0: open loop; then one row per defence.
    const std::size_t rows = defences.size() + 1;
    std::vector<std::vector<std::vector<double>>> values(rows, std::vector<std::vector<double>>(std::size(columns)));
    for (int k = 0; k < seeds; ++k) {
      Scenario s = base;
      s.seed += static_cast<std::uint64_t>(k);
      for (std::size_t row = 0; row < rows; ++row) {
        const bool closed = row > 0;
        const RoadRun r = RunOne(s, defences[closed ? row - 1 : 0], closed, scratch, cancel);
        for (std::size_t c = 0; c < std::size(columns); ++c) {
          const std::string key = columns[c].key;
          values[row][c].push_back(key == "window_front"  ? r.window_front_max_m
                                   : key == "window_rear" ? r.window_rear_max_m
                                                          : Value(r.road, key));
        }
      }
    }
    for (std::size_t row = 0; row < rows; ++row) {
      const std::string who = row == 0 ? "open" : defences[row - 1].name;
      md << "| " << (row == 0 ? "truth (open loop)" : "`" + who + "`") << " |";
      for (std::size_t c = 0; c < std::size(columns); ++c) {
        md << " " << Cell(values[row][c], columns[c].digits) << " |";
        std::vector<double> v;
        for (double x : values[row][c]) {
          if (std::isfinite(x)) v.push_back(x);
        }
        std::string key = columns[c].key;
        if (key.rfind("road.", 0) == 0) key = key.substr(5);
        flat->emplace_back("closed_loop." + name + "." + who + "." + key,
                           v.empty() ? std::nan("") : ComputeMeanInterval(v).mean);
      }
      md << "\n";
    }
    md << "\n";
    std::printf("study closed loop: %s done\n", name.c_str());
    std::fflush(stdout);
  }
  return md.str();
}

}  // namespace adt::bench
