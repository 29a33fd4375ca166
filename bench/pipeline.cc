#include "bench/pipeline.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <memory>
#include <sstream>

#include "bench/eval/html_report.h"
#include <sys/statvfs.h>
#include <unistd.h>

#include "bench/eval/report.h"
#include "bench/eval/run_files.h"
#include "bench/log_outputs.h"
#include "bench/metric_keys.h"
#include "bench/observation_source.h"
#include "bench/progress.h"
#include "bench/run_dir.h"
#include "bench/truck_shape.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/rng.h"
#include "estimator/cpu_clock.h"
#include "estimator/epoch_estimator.h"
#include "estimator/smoother_method_set.h"
#include "io/gnss_csv.h"
#include "render/figures.h"
#include "render/road_figure.h"
#include "sim/gnss/gnss_emulator.h"
#include "sim/truck/route.h"
#include "sim/truck/truck_simulation.h"

namespace adt::bench {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

// Output bytes per epoch for the free-space check, measured on the 60 s figure-8 (1201 epochs,
// 3 methods: truth.csv 1.26 MB, gnss.csv + gnss_errors.csv 7.18 MB, estimates.csv 2.55 MB),
// rounded down so the check never refuses a run that fits.
constexpr double kTruthBytesPerEpoch = 1040;
constexpr double kGnssBytesPerEpoch = 5970;
constexpr double kEstimateBytesPerMethodEpoch = 700;
double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// Accumulates wall time, and the thread's CPU time if `cpu_sink` is set, for the scope's lifetime.
class ScopedTimer {
 public:
  explicit ScopedTimer(double* sink, double* cpu_sink = nullptr)
      : sink_(sink), cpu_sink_(cpu_sink), start_(Clock::now()) {
    if (cpu_sink_ != nullptr) cpu_start_ = est::ThreadCpuClock::now();
  }
  ~ScopedTimer() {
    *sink_ += Seconds(Clock::now() - start_);
    if (cpu_sink_ != nullptr) *cpu_sink_ += Seconds(est::ThreadCpuClock::now() - cpu_start_);
  }

 private:
  double* sink_;
  double* cpu_sink_;
  Clock::time_point start_;
  est::ThreadCpuClock::time_point cpu_start_{};
};

std::vector<std::string> MethodNames(const Scenario& scenario) {
  std::vector<std::string> names;
  for (const auto& m : scenario.estimator.methods) names.push_back(m.name);
  return names;
}

// Removes what a previous run left in the directory, so a run that stops half-way never leaves
// an older, complete-looking result beside its own partial one. Only names the bench writes are
// removed (its outputs, their temporaries, the figures an earlier run.json listed or this run
// would write); anything else in the directory, plots/ included, is left alone.
void RemovePreviousOutputs(const std::string& dir, const std::vector<std::string>& figure_names) {
  std::error_code ec;
  std::vector<std::string> names = RunOutputFiles();
  RunManifest previous;
  std::string why;
  if (ReadRunManifest(dir, &previous, &why)) {
    for (const auto& f : previous.files) names.push_back(f.name);
  }
  for (const auto& f : figure_names) names.push_back("plots/" + f);
  fs::remove(fs::path(dir) / kRunMarkerFile, ec);
  RemoveNamedFiles(dir, names);
  fs::remove(fs::path(dir) / "plots", ec);  // only if now empty
  // The RTKLIB inputs and outputs of an observation-level run, by their names only.
  const fs::path rtklib = fs::path(dir) / kRtklibDir;
  if (fs::is_directory(rtklib, ec)) {
    std::vector<std::string> rtklib_names = {std::string(kRtklibDir) + "/nav.rnx", std::string(kRtklibDir) + "/rtklib.conf"};
    for (int i = 1; i <= kNumAntennas; ++i) rtklib_names.push_back(std::string(kRtklibDir) + "/ant" + std::to_string(i) + ".obs");
    for (int m = 0; m < kNumPairs; ++m) {
      const std::string pair = std::to_string(kPairs[m].base + 1) + std::to_string(kPairs[m].rover + 1);
      for (const char* ext : {".pos", ".log"}) rtklib_names.push_back(std::string(kRtklibDir) + "/pair" + pair + ext);
    }
    RemoveNamedFiles(dir, rtklib_names);
    fs::remove(rtklib, ec);  // only if now empty
  }
}

std::string RunJson(const Scenario& scenario, const RunResult& r, const RunConfig& config,
                    const std::vector<std::string>& written) {
  RunManifest m;
  m.status = "complete";
  m.scenario = scenario.name;
  m.scenario_hash = r.scenario_hash;
  m.sweep_manifest_hash = config.sweep_manifest_hash;
  m.seed = scenario.seed;
  m.epochs = r.epochs;
  m.simulated_sec = scenario.duration_sec;
  for (const auto& name : written) m.files.push_back(DigestFile(config.out_dir, name));
  return RunManifestJson(m);
}

// Index of the method the follower steers on, or -1 for the truck's own truth (open loop).
int ClosedLoopMethod(const Scenario& scenario) {
  const auto& methods = scenario.estimator.methods;
  if (scenario.control.feedback == "truth") return -1;
  for (std::size_t m = 0; m < methods.size(); ++m) {
    if (methods[m].name == scenario.control.feedback) return static_cast<int>(m);
  }
  return -1;
}

}  // namespace

const std::vector<std::string>& RunOutputFiles() {
  static const std::vector<std::string> kFiles = {"resolved_scenario.yaml", "truth.csv",   "gnss.csv",
                                                  "gnss_errors.csv",        "estimates.csv", "metrics.json",
                                                  "faults.json", "metrics.csv", "summary.md", "report.html"};
  return kFiles;
}

std::string HashText(const std::string& text) {
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(HashName(text)));
  return buf;
}

void PrepareOutputDirectory(const std::string& dir, bool force) {
  std::error_code ec;
  if (!force && !IsBenchDirectory(dir)) {
    throw InputError("output directory '" + dir +
                     "' is not empty and was not written by adtbench; refusing to write into it "
                     "(choose a new or empty directory, or pass --force)");
  }
  fs::create_directories(dir, ec);
  if (ec) throw RunError("cannot create output directory '" + dir + "': " + ec.message());
  // The lock file marks the directory as the bench's (IsBenchDirectory) and probes writability.
  const std::string marker = (fs::path(dir) / kLockFile).string();
  std::FILE* f = std::fopen(marker.c_str(), "ab");
  if (f == nullptr || std::fclose(f) != 0) throw RunError("output directory '" + dir + "' is not writable");
  const std::string probe = UniqueTempPath((fs::path(dir) / ".adtbench-write-test").string());
  f = std::fopen(probe.c_str(), "wb");
  if (f == nullptr || std::fputs("ok\n", f) < 0 || std::fclose(f) != 0) {
    throw RunError("output directory '" + dir + "' is not writable");
  }
  std::remove(probe.c_str());
}

std::uint64_t EstimatedOutputBytes(const Scenario& scenario) {
  // estimates.csv scales with the number of methods.
  const double epochs = std::floor(scenario.duration_sec * scenario.gnss.rate_hz + 1e-9) + 1;
  double per_epoch = 0.0;
  if (scenario.output.write_truth) per_epoch += kTruthBytesPerEpoch;
  if (scenario.output.write_gnss) per_epoch += kGnssBytesPerEpoch;
  if (scenario.output.write_estimates) {
    per_epoch += kEstimateBytesPerMethodEpoch * static_cast<double>(scenario.estimator.methods.size());
  }
  return static_cast<std::uint64_t>(epochs * per_epoch);
}

void CheckFreeSpace(const std::string& dir, std::uint64_t needed_bytes, const std::string& what) {
  struct statvfs st {};
  if (::statvfs(dir.c_str(), &st) != 0) return;  // unknown: the writes themselves will report
  const std::uint64_t free_bytes = static_cast<std::uint64_t>(st.f_bavail) * st.f_frsize;
  if (needed_bytes > free_bytes) {
    char buf[256];
    std::snprintf(buf, sizeof(buf), ": about %.3g GB of output, but only %.3g GB are free in '%s'",
                  static_cast<double>(needed_bytes) / 1e9, static_cast<double>(free_bytes) / 1e9, dir.c_str());
    throw RunError(what + buf + " (turn off output.write_truth / write_gnss / write_estimates or free space)");
  }
}

RunResult RunScenario(const Scenario& scenario, const RunConfig& config) {
  const auto t_start = Clock::now();
  const auto cpu_start = est::ThreadCpuClock::now();
  RunResult result;
  const std::string resolved = ResolvedScenarioYaml(scenario);
  result.scenario_hash = HashText(resolved);

  PrepareOutputDirectory(config.out_dir, config.force);
  RunDirLock lock;
  if (!config.caller_holds_lock) {
    lock = RunDirLock(config.out_dir, config.wait_for_lock ? RunDirLock::Wait::kYes : RunDirLock::Wait::kNo);
  }
  const std::vector<std::string> figure_names = render::FigureFileNames(FigureOptionsOf(scenario));
  RemovePreviousOutputs(config.out_dir, figure_names);
  CheckFreeSpace(config.out_dir, EstimatedOutputBytes(scenario));
  const fs::path dir(config.out_dir);
  auto path = [&](const char* name) { return (dir / name).string(); };

  sim::TruckSimulation truck(scenario.truck, scenario.terrain, scenario.route);
  gnss::GnssEmulator emulator(scenario.gnss, scenario.seed);
  est::MethodSet estimators(scenario.estimator, scenario.truck.antennas);
  const std::vector<std::string> methods = MethodNames(scenario);
  eval::MetricsAccumulator metrics(methods);
  eval::FaultMetricsAccumulator fault_metrics(methods);
  // Closed loop: the follower steers on one method's estimate, delivered latency_epochs late.
  const int feedback_method = ClosedLoopMethod(scenario);
  if (feedback_method >= 0) truck.EnableClosedLoop(scenario.control.follower);
  std::deque<StateEstimate> in_flight;
  std::vector<eval::RoadSample> controls;  // per epoch, taken right after the physics reached it
  const sim::ReferencePath route_path = sim::BuildReferencePath(scenario.route);
  eval::RoadMetricsAccumulator road(route_path.points_W, route_path.closed, scenario.control.road,
                                    scenario.truck.geometry.l_f_m, scenario.truck.geometry.l_r_m,
                                    scenario.route.kind == sim::RouteKind::kStatic ? 0.0 : scenario.route.speed_mps);

  const OutputOptions& out = scenario.output;
  const bool plots = out.plots && config.allow_plots;
  std::unique_ptr<eval::TruthCsvWriter> truth_csv;
  std::unique_ptr<io::GnssCsvWriter> gnss_csv;
  std::unique_ptr<io::GnssErrorCsvWriter> errors_csv;
  std::unique_ptr<eval::EstimatesCsvWriter> estimates_csv;
  if (out.write_truth) truth_csv = std::make_unique<eval::TruthCsvWriter>(path("truth.csv"));
  if (out.write_gnss) {
    gnss_csv = std::make_unique<io::GnssCsvWriter>(path("gnss.csv"));
    errors_csv = std::make_unique<io::GnssErrorCsvWriter>(path("gnss_errors.csv"));
  }
  if (out.write_estimates) estimates_csv = std::make_unique<eval::EstimatesCsvWriter>(path("estimates.csv"));

  RunData run;
  run.name = scenario.name;
  run.methods = methods;
  run.antennas = scenario.truck.antennas;
  run.shape = TruckShapeOf(scenario.truck);
  if (plots) {
    run.estimates.resize(methods.size());
    run.reference_path_W = truck.ReferencePath();
  }

  // Epoch k is at t = k / rate (integer count, so no drift over long runs).
  const double rate_hz = scenario.gnss.rate_hz;
  const std::size_t epochs = static_cast<std::size_t>(std::floor(scenario.duration_sec * rate_hz + 1e-9)) + 1;
  // Figures of long runs keep every k-th epoch (memory stays bounded; metrics use every epoch).
  const std::size_t plot_stride = render::PlotStride(epochs, out.plot_max_epochs);
  Progress progress(scenario.name, config.progress && Progress::StderrIsTerminal(), out.progress_interval_sec);
  GnssEpoch epoch;
  GnssErrorTruth errors;
  std::vector<StateEstimate> estimates(methods.size());
  RunTiming& timing = result.timing;
  auto stage_cpu = [&](double* sink) { return config.stage_cpu_time ? sink : nullptr; };
  auto simulate = [&](std::size_t k) {
    const double t_sec = static_cast<double>(k) / rate_hz;
    ScopedTimer timer(&timing.simulate_sec, stage_cpu(&timing.simulate_cpu_sec));
    truck.AdvanceTo(t_sec);
    TruthSample truth = truck.Truth();
    truth.t_sec = t_sec;
    const sim::TruckSimulation::ControlSample c = truck.TakeControlSample();
    const sim::FeedbackStatus* status = truck.closed_loop_status();
    controls.push_back({c.speed_cmd_mps, c.peak_rate_demand_rad_per_sec, status != nullptr && status->reacting,
                        status != nullptr ? status->reaction_events : 0});
    return truth;
  };
  // Observation level: RTKLIB needs every epoch's observations at once, so the truck is
  // simulated first and the six pairs are solved before the epoch loop.
  const bool observation_level = UsesObservationLevel(scenario);
  std::vector<TruthSample> truths;
  gnss_obs::ObservationMovingBase moving_base;
  if (observation_level) {
    truths.reserve(epochs);
    for (std::size_t k = 0; k < epochs; ++k) {
      if (config.cancel != nullptr && config.cancel->load()) throw RunError("run '" + scenario.name + "' interrupted");
      truths.push_back(simulate(k));
    }
    ScopedTimer timer(&timing.gnss_sec, stage_cpu(&timing.gnss_cpu_sec));
    moving_base = ObservationMovingBaseOf(scenario, truths, (dir / kRtklibDir).string(), config.jobs);
    timing.obs_emulate_sec = moving_base.timing.emulate_sec;
    timing.obs_rinex_sec = moving_base.timing.rinex_sec;
    timing.obs_rtklib_sec = moving_base.timing.rtklib_sec;
    timing.obs_parse_sec = moving_base.timing.parse_sec;
    result.observation_report = moving_base.BriefReport();
  }
  // Where every epoch's estimates go: metrics, the callback, files, figures.
  struct DeferredEpoch {
    TruthSample truth;
    GnssEpoch epoch;
    GnssErrorTruth errors;
    std::vector<StateEstimate> estimates;
  };
  std::vector<DeferredEpoch> deferred;
  auto consume = [&](std::size_t k, const TruthSample& truth, const GnssEpoch& epoch, const GnssErrorTruth& errors,
                     const std::vector<StateEstimate>& estimates) {
    metrics.Add(truth, epoch, estimates);
    fault_metrics.Add(truth, epoch, errors, estimates);
    controls[k].fault_active = eval::AnyInjectedFault(errors);
    road.Add(truth, controls[k]);
    if (config.on_epoch) config.on_epoch(truth, epoch, errors, estimates);
    {
      ScopedTimer timer(&timing.write_sec, stage_cpu(&timing.write_cpu_sec));
      if (truth_csv) truth_csv->Write(truth);
      if (gnss_csv) gnss_csv->Write(epoch);
      if (errors_csv) errors_csv->Write(errors);
      if (estimates_csv) {
        for (std::size_t m = 0; m < estimators.size(); ++m) estimates_csv->Write(methods[m], estimates[m]);
      }
    }
    if (plots && k % plot_stride == 0) {
      run.truth.push_back(truth);
      run.gnss.push_back(epoch);
      run.gnss_errors.push_back(errors);
      for (std::size_t m = 0; m < estimators.size(); ++m) run.estimates[m].push_back(estimates[m]);
    }
  };
  for (std::size_t k = 0; k < epochs; ++k) {
    if (config.cancel != nullptr && config.cancel->load()) throw RunError("run '" + scenario.name + "' interrupted");
    const double t_sec = static_cast<double>(k) / rate_hz;
    const TruthSample truth = observation_level ? truths[k] : simulate(k);
    {
      ScopedTimer timer(&timing.gnss_sec, stage_cpu(&timing.gnss_cpu_sec));
      emulator.Measure(truth, &epoch, &errors);
      if (observation_level) {
        epoch.moving_base = moving_base.baselines[k];
        errors.moving_base = moving_base.errors[k];
      }
    }
    {
      ScopedTimer timer(&timing.estimate_sec, stage_cpu(&timing.estimate_cpu_sec));
      estimators.Solve(epoch, &estimates);
    }
    if (feedback_method >= 0) {
      in_flight.push_back(estimates[feedback_method]);
      while (in_flight.size() > static_cast<std::size_t>(scenario.control.latency_epochs)) {
        truck.DeliverEstimate(in_flight.front());
        in_flight.pop_front();
      }
    }
    // A batch smoother estimates at the end: its epochs wait (consumed after the loop).
    if (estimators.defers()) {
      deferred.push_back(DeferredEpoch{truth, epoch, errors, estimates});
    } else {
      consume(k, truth, epoch, errors, estimates);
    }
    progress.Update(static_cast<double>(k + 1), static_cast<double>(epochs),
                    "t=" + std::to_string(static_cast<int>(t_sec)) + "/" +
                        std::to_string(static_cast<int>(scenario.duration_sec)) + " s");
  }
  if (estimators.defers()) {
    {
      ScopedTimer timer(&timing.estimate_sec, stage_cpu(&timing.estimate_cpu_sec));
      for (auto& [m, rows] : estimators.Finish()) {
        for (std::size_t k = 0; k < rows.size() && k < deferred.size(); ++k) deferred[k].estimates[m] = rows[k];
      }
    }
    for (std::size_t k = 0; k < deferred.size(); ++k) {
      consume(k, deferred[k].truth, deferred[k].epoch, deferred[k].errors, deferred[k].estimates);
    }
  }
  progress.Finish();
  result.epochs = epochs;
  result.smoother_report = estimators.SmootherReports();
  result.metrics = metrics.Finish();
  result.faults = fault_metrics.Finish();
  result.metrics.road = road.Finish();
  result.metrics.road.feedback = scenario.control.feedback;

  const eval::PaperTable table =
      ResolveTableKind(scenario) == TableKind::kStatic ? eval::PaperTable::kStatic : eval::PaperTable::kKinematic;
  result.summary_text = eval::SummaryText(result.metrics, table, scenario.name);
  {
    ScopedTimer timer(&timing.write_sec, stage_cpu(&timing.write_cpu_sec));
    WriteFileAtomic(path("resolved_scenario.yaml"), resolved);
    if (truth_csv) truth_csv->Commit();
    if (gnss_csv) gnss_csv->Commit();
    if (errors_csv) errors_csv->Commit();
    if (estimates_csv) estimates_csv->Commit();
    eval::WriteMetricsJson(path("metrics.json"), result.metrics);
    WriteFileAtomic(path("faults.json"), eval::FaultMetricsJson(result.faults));
    // Every number as key,value: what sweeps, regression suites and scripts read.
    CsvWriter flat(path(kFlatMetricsFile), {"key", "value"});
    for (const auto& [k, v] : FlattenMetrics(result.metrics, &result.faults)) flat.TextRow({k, FormatDouble(v)});
    flat.Commit();
    eval::WriteSummaryMarkdown(path("summary.md"), result.metrics, table, scenario.name);
  }
  std::vector<std::string> written;
  for (const auto& name : RunOutputFiles()) {
    if (fs::exists(dir / name)) written.push_back(name);
  }
  if (plots) {
    ScopedTimer timer(&timing.plot_sec, stage_cpu(&timing.plot_cpu_sec));
    for (const auto& p : render::RenderAllFigures(run, (dir / "plots").string(), FigureOptionsOf(scenario))) {
      written.push_back("plots/" + fs::path(p).filename().string());
    }
    // The road figure (closed loop or not): cross-track against time, corridors on the route.
    const eval::RoadSeries& series = road.series();
    render::RoadFigureData road_figure{"Route and corridors; front axle (follower on " + scenario.control.feedback + ")",
                                       route_path.points_W, route_path.closed,
                                       scenario.control.road.corridor_half_widths_m, series.t_sec, series.front_xte_m,
                                       series.rear_xte_m, series.p_front_W, series.fault, series.reacting};
    render::WriteRoadFigure(road_figure, (dir / "plots" / "road.png").string());
    written.push_back("plots/road.png");
  }
  if (config.html_report) {
    ScopedTimer timer(&timing.write_sec, stage_cpu(&timing.write_cpu_sec));
    eval::HtmlReportOptions report;
    report.title = "Run " + scenario.name;
    report.run_finishing = true;
    eval::WriteHtmlReport(config.out_dir, report);
    written.push_back("report.html");
  }
  WriteFileAtomic(path(kRunMarkerFile), RunJson(scenario, result, config, written));
  timing.total_sec = Seconds(Clock::now() - t_start);
  timing.total_cpu_sec = Seconds(est::ThreadCpuClock::now() - cpu_start);
  timing.realtime_factor = timing.total_sec > 0 ? scenario.duration_sec / timing.total_sec : 0.0;
  return result;
}

std::size_t EstimateFromLog(std::vector<GnssEpoch> log, const std::string& log_name, const Scenario& scenario,
                            const std::string& out_dir, const std::vector<TruthSample>* reference_samples,
                            std::string* summary_text) {
  PrepareOutputDirectory(out_dir);
  const RunDirLock lock(out_dir);
  // An earlier estimate with a reference must not leave its metrics beside one without.
  std::vector<std::string> figure_names = render::FigureFileNames(FigureOptionsOf(scenario));
  for (const std::string& f : LogFigureFileNames()) figure_names.push_back(f);
  RemovePreviousOutputs(out_dir, figure_names);
  est::MethodSet estimators(scenario.estimator, scenario.truck.antennas);
  const std::vector<std::string> methods = MethodNames(scenario);
  const fs::path dir(out_dir);
  auto path = [&](const char* name) { return (dir / name).string(); };
  std::vector<TruthSample> reference;
  if (reference_samples != nullptr) {
    // Keep the log epochs with a reference row within 1 ms (both ascend in t_sec).
    const std::vector<TruthSample>& rows = *reference_samples;
    std::vector<GnssEpoch> kept;
    std::size_t j = 0;
    for (const GnssEpoch& e : log) {
      while (j < rows.size() && rows[j].t_sec < e.t_sec - 1e-3) ++j;
      if (j < rows.size() && std::abs(rows[j].t_sec - e.t_sec) <= 1e-3) {
        kept.push_back(e);
        reference.push_back(rows[j]);
        reference.back().t_sec = e.t_sec;
      }
    }
    if (kept.empty()) {
      throw InputError("the reference has no row within 1 ms of an epoch of " + log_name +
                       " (t_sec must be on the log's axis)");
    }
    log.swap(kept);
  }
  const bool evaluate = !reference.empty();
  eval::EstimatesCsvWriter writer(path("estimates.csv"));
  eval::MetricsAccumulator metrics(methods);
  RunData run;
  run.name = scenario.name;
  run.methods = methods;
  run.antennas = scenario.truck.antennas;
  run.shape = TruckShapeOf(scenario.truck);
  run.estimates.resize(methods.size());
  // Without a reference the figures keep every k-th epoch, as a run's do.
  const std::size_t stride = evaluate ? 1 : render::PlotStride(log.size(), scenario.output.plot_max_epochs);
  AvailabilityCounter availability(methods);
  // Every epoch's estimates first (a batch smoother's come at the end), then files and metrics.
  std::vector<std::vector<StateEstimate>> rows(log.size());
  for (std::size_t k = 0; k < log.size(); ++k) estimators.Solve(log[k], &rows[k]);
  for (auto& [m, batch] : estimators.Finish()) {
    for (std::size_t k = 0; k < batch.size() && k < rows.size(); ++k) rows[k][m] = batch[k];
  }
  for (std::size_t k = 0; k < log.size(); ++k) {
    const std::vector<StateEstimate>& estimates = rows[k];
    for (std::size_t m = 0; m < estimators.size(); ++m) writer.Write(methods[m], estimates[m]);
    availability.Add(estimates);
    if (evaluate) {
      metrics.Add(reference[k], log[k], estimates);
      for (std::size_t m = 0; m < estimators.size(); ++m) run.estimates[m].push_back(estimates[m]);
    } else if (k % stride == 0) {
      for (std::size_t m = 0; m < estimators.size(); ++m) run.estimates[m].push_back(estimates[m]);
      run.gnss.push_back(log[k]);
    }
  }
  writer.Commit();
  WriteFileAtomic(path("availability.md"), "# Availability of each method on " + log_name + "\n\n" + availability.Markdown());
  if (!evaluate) {
    if (summary_text) *summary_text = availability.Markdown();
    if (scenario.output.plots) RenderLogFigures(run, path("plots"));
    return log.size();
  }

  const eval::Metrics result = metrics.Finish();
  const eval::PaperTable table =
      ResolveTableKind(scenario) == TableKind::kStatic ? eval::PaperTable::kStatic : eval::PaperTable::kKinematic;
  if (summary_text) *summary_text = eval::SummaryText(result, table, scenario.name);
  WriteFileAtomic(path("resolved_scenario.yaml"), ResolvedScenarioYaml(scenario));
  eval::TruthCsvWriter truth_csv(path("truth.csv"));
  io::GnssCsvWriter gnss_csv(path("gnss.csv"));
  io::GnssErrorCsvWriter errors_csv(path("gnss_errors.csv"));
  for (std::size_t k = 0; k < log.size(); ++k) {
    truth_csv.Write(reference[k]);
    gnss_csv.Write(log[k]);
    GnssErrorTruth none;
    none.t_sec = log[k].t_sec;
    errors_csv.Write(none);
  }
  truth_csv.Commit();
  gnss_csv.Commit();
  errors_csv.Commit();
  eval::WriteMetricsJson(path("metrics.json"), result);
  CsvWriter flat(path(kFlatMetricsFile), {"key", "value"});
  for (const auto& [key, v] : FlattenMetrics(result, nullptr)) flat.TextRow({key, FormatDouble(v)});
  flat.Commit();
  eval::WriteSummaryMarkdown(path("summary.md"), result, table, scenario.name);
  if (scenario.output.plots) {
    run.truth = std::move(reference);
    run.gnss = std::move(log);
    run.gnss_errors.resize(run.truth.size());
    for (std::size_t k = 0; k < run.truth.size(); ++k) run.gnss_errors[k].t_sec = run.truth[k].t_sec;
    render::RenderAllFigures(run, path("plots"), FigureOptionsOf(scenario));
  }
  return run.truth.size();
}

}  // namespace adt::bench
