#include "bench/pipeline.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include "bench/eval/html_report.h"
#include "bench/eval/report.h"
#include "bench/eval/run_files.h"
#include "bench/metric_keys.h"
#include "bench/observation_source.h"
#include "bench/progress.h"
#include "bench/truck_shape.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/rng.h"
#include "estimator/epoch_estimator.h"
#include "io/gnss_csv.h"
#include "render/figures.h"
#include "sim/gnss/gnss_emulator.h"
#include "sim/truck/truck_simulation.h"

namespace adt::bench {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// Accumulates wall time into a counter for the scope's lifetime.
class ScopedTimer {
 public:
  explicit ScopedTimer(double* sink) : sink_(sink), start_(Clock::now()) {}
  ~ScopedTimer() { *sink_ += Seconds(Clock::now() - start_); }

 private:
  double* sink_;
  Clock::time_point start_;
};

std::vector<est::EpochEstimator> MakeEstimators(const Scenario& scenario) {
  std::vector<est::EpochEstimator> estimators;
  estimators.reserve(scenario.estimator.methods.size());
  for (const auto& method : scenario.estimator.methods) {
    estimators.emplace_back(method, scenario.estimator, scenario.truck.antennas);
  }
  return estimators;
}

std::vector<std::string> MethodNames(const Scenario& scenario) {
  std::vector<std::string> names;
  for (const auto& m : scenario.estimator.methods) names.push_back(m.name);
  return names;
}

// Removes what a previous run left in the directory, so a run that stops half-way never leaves
// an older, complete-looking result beside its own partial one.
void RemovePreviousOutputs(const std::string& dir) {
  std::error_code ec;
  fs::remove(fs::path(dir) / kRunMarkerFile, ec);
  for (const auto& name : RunOutputFiles()) fs::remove(fs::path(dir) / name, ec);
  fs::remove_all(fs::path(dir) / "plots", ec);
  fs::remove_all(fs::path(dir) / kRtklibDir, ec);
}

std::string RunJson(const Scenario& scenario, const RunResult& r) {
  std::ostringstream os;
  os << "{\n  \"status\": \"complete\",\n  \"scenario\": \"" << scenario.name << "\",\n  \"scenario_hash\": \""
     << r.scenario_hash << "\",\n  \"seed\": " << scenario.seed << ",\n  \"epochs\": " << r.epochs
     << ",\n  \"simulated_sec\": " << FormatDouble(scenario.duration_sec) << "\n}\n";
  return os.str();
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

void PrepareOutputDirectory(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw RunError("cannot create output directory '" + dir + "': " + ec.message());
  const std::string probe = (fs::path(dir) / ".adtbench-write-test").string();
  std::FILE* f = std::fopen(probe.c_str(), "wb");
  if (f == nullptr || std::fputs("ok\n", f) < 0 || std::fclose(f) != 0) {
    throw RunError("output directory '" + dir + "' is not writable");
  }
  std::remove(probe.c_str());
}

RunResult RunScenario(const Scenario& scenario, const RunConfig& config) {
  const auto t_start = Clock::now();
  RunResult result;
  const std::string resolved = ResolvedScenarioYaml(scenario);
  result.scenario_hash = HashText(resolved);

  PrepareOutputDirectory(config.out_dir);
  RemovePreviousOutputs(config.out_dir);
  const fs::path dir(config.out_dir);
  auto path = [&](const char* name) { return (dir / name).string(); };

  sim::TruckSimulation truck(scenario.truck, scenario.terrain, scenario.route);
  gnss::GnssEmulator emulator(scenario.gnss, scenario.seed);
  std::vector<est::EpochEstimator> estimators = MakeEstimators(scenario);
  const std::vector<std::string> methods = MethodNames(scenario);
  eval::MetricsAccumulator metrics(methods);
  eval::FaultMetricsAccumulator fault_metrics(methods);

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
  auto simulate = [&](std::size_t k) {
    const double t_sec = static_cast<double>(k) / rate_hz;
    ScopedTimer timer(&timing.simulate_sec);
    truck.AdvanceTo(t_sec);
    TruthSample truth = truck.Truth();
    truth.t_sec = t_sec;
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
    ScopedTimer timer(&timing.gnss_sec);
    moving_base = ObservationMovingBaseOf(scenario, truths, (dir / kRtklibDir).string(), config.jobs);
    timing.obs_emulate_sec = moving_base.timing.emulate_sec;
    timing.obs_rinex_sec = moving_base.timing.rinex_sec;
    timing.obs_rtklib_sec = moving_base.timing.rtklib_sec;
    timing.obs_parse_sec = moving_base.timing.parse_sec;
    result.observation_report = moving_base.BriefReport();
  }
  for (std::size_t k = 0; k < epochs; ++k) {
    if (config.cancel != nullptr && config.cancel->load()) throw RunError("run '" + scenario.name + "' interrupted");
    const double t_sec = static_cast<double>(k) / rate_hz;
    const TruthSample truth = observation_level ? truths[k] : simulate(k);
    {
      ScopedTimer timer(&timing.gnss_sec);
      emulator.Measure(truth, &epoch, &errors);
      if (observation_level) {
        epoch.moving_base = moving_base.baselines[k];
        errors.moving_base = moving_base.errors[k];
      }
    }
    {
      ScopedTimer timer(&timing.estimate_sec);
      for (std::size_t m = 0; m < estimators.size(); ++m) estimates[m] = estimators[m].Solve(epoch);
    }
    metrics.Add(truth, epoch, estimates);
    fault_metrics.Add(truth, epoch, errors, estimates);
    if (config.on_epoch) config.on_epoch(truth, epoch, errors, estimates);
    {
      ScopedTimer timer(&timing.write_sec);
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
    progress.Update(static_cast<double>(k + 1), static_cast<double>(epochs),
                    "t=" + std::to_string(static_cast<int>(t_sec)) + "/" +
                        std::to_string(static_cast<int>(scenario.duration_sec)) + " s");
  }
  progress.Finish();
  result.epochs = epochs;
  result.metrics = metrics.Finish();
  result.faults = fault_metrics.Finish();

  const eval::PaperTable table =
      ResolveTableKind(scenario) == TableKind::kStatic ? eval::PaperTable::kStatic : eval::PaperTable::kKinematic;
  result.summary_text = eval::SummaryText(result.metrics, table, scenario.name);
  {
    ScopedTimer timer(&timing.write_sec);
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
  if (plots) {
    ScopedTimer timer(&timing.plot_sec);
    render::RenderAllFigures(run, (dir / "plots").string(), FigureOptionsOf(scenario));
  }
  if (config.html_report) {
    ScopedTimer timer(&timing.write_sec);
    eval::HtmlReportOptions report;
    report.title = "Run " + scenario.name;
    report.run_finishing = true;
    eval::WriteHtmlReport(config.out_dir, report);
  }
  WriteFileAtomic(path(kRunMarkerFile), RunJson(scenario, result));
  timing.total_sec = Seconds(Clock::now() - t_start);
  timing.realtime_factor = timing.total_sec > 0 ? scenario.duration_sec / timing.total_sec : 0.0;
  return result;
}

std::size_t EstimateFromLog(const std::string& gnss_csv_path, const Scenario& scenario, const std::string& out_dir,
                            const std::string& reference_truth_csv, std::string* summary_text) {
  std::vector<GnssEpoch> log = io::ReadGnssCsv(gnss_csv_path);
  PrepareOutputDirectory(out_dir);
  std::vector<est::EpochEstimator> estimators = MakeEstimators(scenario);
  const std::vector<std::string> methods = MethodNames(scenario);
  const fs::path dir(out_dir);
  auto path = [&](const char* name) { return (dir / name).string(); };
  std::vector<TruthSample> reference;
  if (!reference_truth_csv.empty()) {
    // Keep the log epochs with a reference row within 1 ms (both files ascend in t_sec).
    const std::vector<TruthSample> rows = eval::ReadTruthCsv(reference_truth_csv);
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
      throw InputError(reference_truth_csv + ": no row within 1 ms of an epoch of " + gnss_csv_path +
                       " (t_sec must be on the log's axis)");
    }
    log.swap(kept);
  }
  eval::EstimatesCsvWriter writer(path("estimates.csv"));
  eval::MetricsAccumulator metrics(methods);
  RunData run;
  run.name = scenario.name;
  run.methods = methods;
  run.antennas = scenario.truck.antennas;
  run.shape = TruckShapeOf(scenario.truck);
  run.estimates.resize(methods.size());
  std::vector<StateEstimate> estimates(methods.size());
  for (std::size_t k = 0; k < log.size(); ++k) {
    for (std::size_t m = 0; m < estimators.size(); ++m) {
      estimates[m] = estimators[m].Solve(log[k]);
      writer.Write(methods[m], estimates[m]);
    }
    if (reference.empty()) continue;
    metrics.Add(reference[k], log[k], estimates);
    for (std::size_t m = 0; m < estimators.size(); ++m) run.estimates[m].push_back(estimates[m]);
  }
  writer.Commit();
  if (reference.empty()) return log.size();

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
