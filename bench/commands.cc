#include "bench/commands.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "bench/eval/html_report.h"
#include "bench/eval/run_files.h"
#include "bench/import.h"
#include "bench/observation_source.h"
#include "bench/pipeline.h"
#include "bench/run_dir.h"
#include "bench/scenario.h"
#include "bench/truck_shape.h"
#include "core/csv.h"
#include "core/error.h"
#include "io/gnss_csv.h"
#include "render/figures.h"

namespace adt::bench {

namespace fs = std::filesystem;

int CommandRun(const RunArgs& args, const std::atomic<bool>* cancel) {
  std::vector<std::string> overrides = args.overrides;
  if (args.seed_given) overrides.push_back("seed=" + std::to_string(args.seed));
  const Scenario scenario = LoadScenarioFile(args.scenario, overrides);
  RunConfig config;
  config.out_dir = args.out_dir.empty() ? (fs::path(scenario.output.dir) / scenario.name).string() : args.out_dir;
  config.progress = !args.quiet;
  config.allow_plots = !args.no_plots;
  config.html_report = !args.no_report;
  config.cancel = cancel;
  config.jobs = args.jobs;
  config.force = args.force;
  config.wait_for_lock = args.wait_for_lock;
  const RunResult r = RunScenario(scenario, config);
  if (!args.quiet) {
    std::cout << r.summary_text << "\n" << r.observation_report << r.smoother_report;
    if (!r.observation_report.empty()) {
      const RunTiming& t = r.timing;
      const double obs_total = t.obs_emulate_sec + t.obs_rinex_sec + t.obs_rtklib_sec + t.obs_parse_sec;
      auto share = [&](double x) { return obs_total > 0 ? 100.0 * x / obs_total : 0.0; };
      std::cout << "observation-level shares: emulation " << share(t.obs_emulate_sec) << " %, RINEX "
                << share(t.obs_rinex_sec) << " %, rnx2rtkp " << share(t.obs_rtklib_sec) << " %, parsing + oracle "
                << share(t.obs_parse_sec) << " % of " << obs_total << " s\n";
    }
    std::cout
              << "epochs " << r.epochs << ", wall " << r.timing.total_sec << " s (" << r.timing.realtime_factor
              << "x real time: simulate " << r.timing.simulate_sec << " s, gnss " << r.timing.gnss_sec
              << " s, estimate " << r.timing.estimate_sec << " s, write " << r.timing.write_sec << " s, plots "
              << r.timing.plot_sec << " s)\n"
              << "results in " << config.out_dir << "\n";
  }
  return 0;
}

int CommandValidate(const std::string& path, const std::vector<std::string>& overrides, bool print_resolved) {
  const Scenario scenario = LoadScenarioFile(path, overrides);
  if (print_resolved) {
    std::cout << ResolvedScenarioYaml(scenario);
  } else {
    std::cout << path << ": ok (" << scenario.name << ", " << scenario.duration_sec << " s, "
              << scenario.estimator.methods.size() << " methods)\n";
  }
  return 0;
}

int CommandSchema() {
  std::cout << ScenarioSchemaMarkdown();
  return 0;
}

int CommandEstimate(const EstimateArgs& args) {
  Scenario scenario = args.truck_yaml.empty() ? Scenario{} : LoadScenarioFile(args.truck_yaml);
  // Checks on the log before estimating: layout fit, methods without inputs.
  std::vector<GnssEpoch> log = io::ReadGnssCsv(args.gnss_csv);
  CheckLogLayout(log, scenario, args.force, args.gnss_csv);
  Reference reference;
  if (!args.reference.empty()) {
    reference = LoadReference(args.reference, log, scenario);
    std::cout << reference.note << "\n";
    for (const std::string& line : DropMethodsUsingTheReference(reference, &scenario)) std::cout << line << "\n";
  }
  for (const std::string& line : DropMethodsWithoutInputs(log, &scenario)) std::cout << line << "\n";
  if (scenario.estimator.methods.empty()) throw InputError(args.gnss_csv + ": no method has its inputs in this log");
  PrepareOutputDirectory(args.out_dir);
  const std::string table = StatusTableMarkdown(log);
  WriteFileAtomic((fs::path(args.out_dir) / "status.md").string(), "# Receiver statuses of " + args.gnss_csv + "\n\n" + table);
  std::cout << table;
  std::string summary;
  const std::size_t n = EstimateFromLog(std::move(log), args.gnss_csv, scenario, args.out_dir,
                                        args.reference.empty() ? nullptr : &reference.samples, &summary);
  std::cout << summary;
  std::cout << "estimated " << n << " epochs with " << scenario.estimator.methods.size() << " methods -> "
            << (fs::path(args.out_dir) / "estimates.csv").string() << "\n";
  return 0;
}

int CommandPlot(const std::string& results_dir) {
  const fs::path dir(results_dir);
  const Scenario scenario = LoadScenarioFile((dir / "resolved_scenario.yaml").string());
  const RunDirLock lock(results_dir);  // the figures are rewritten: no run may be writing here
  RunData run;
  run.name = scenario.name;
  run.antennas = scenario.truck.antennas;
  run.shape = TruckShapeOf(scenario.truck);
  eval::ReadRunFiles(results_dir, &run);
  // Truth sets the axes of every figure: a non-finite one would reach the renderer as a raw
  // library error instead of a message naming the row.
  for (std::size_t k = 0; k < run.truth.size(); ++k) {
    const TruthSample& t = run.truth[k];
    if (!t.X_WF.matrix().allFinite() || !t.X_WR.matrix().allFinite() || !t.p_WC_W.allFinite() ||
        !std::isfinite(t.heading_rad) || !std::isfinite(t.articulation_rad)) {
      throw InputError((dir / "truth.csv").string() + ": epoch " + std::to_string(k) + " (t = " +
                       FormatDouble(t.t_sec) + " s) has a non-finite truth value; the figures need finite truth");
    }
  }
  run.gnss = io::ReadGnssCsv((dir / "gnss.csv").string());
  run.gnss_errors = io::ReadGnssErrorCsv((dir / "gnss_errors.csv").string());
  if (run.gnss.size() != run.truth.size() || run.gnss_errors.size() != run.truth.size()) {
    throw InputError(results_dir + ": gnss.csv, gnss_errors.csv and truth.csv have different numbers of epochs");
  }
  // The same epochs as the run's own figures (output.plot_max_epochs).
  render::DecimateRun(&run, render::PlotStride(run.truth.size(), scenario.output.plot_max_epochs));
  // The reference path is not stored; rebuild it from the scenario (no physics is stepped).
  run.reference_path_W = ReferencePathOf(scenario);
  render::RenderAllFigures(run, (dir / "plots").string(), FigureOptionsOf(scenario));
  std::cout << "figures in " << (dir / "plots").string() << "\n";
  return 0;
}

int CommandReport(const std::string& dir) {
  std::cout << eval::WriteHtmlReport(dir).BriefReport() << "\n";
  return 0;
}

int CommandCalibrateObs(const CalibrateObsArgs& args) {
  const Scenario scenario = LoadScenarioFile(args.scenario, args.overrides);
  const std::string out =
      args.out_dir.empty() ? (fs::path(scenario.output.dir) / (scenario.name + "_calibration")).string() : args.out_dir;
  std::cout << ObservationCalibrationReport(scenario, out, args.jobs) << "report in " << out << "/calibration.md\n";
  return 0;
}

std::uint64_t ParseSeedArgument(const std::string& text) {
  std::uint64_t value = 0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || result.ec != std::errc() || result.ptr != text.data() + text.size()) {
    throw InputError("--seed: '" + text + "' is not an integer in [0, 18446744073709551615]");
  }
  return value;
}

void CheckStdoutWritten() {
  std::cout.flush();
  const bool stream_ok = static_cast<bool>(std::cout);
  errno = 0;
  const bool flushed = std::fflush(stdout) == 0 && std::ferror(stdout) == 0;
  if (!stream_ok || !flushed) {
    throw RunError(std::string("cannot write to standard output") + (errno != 0 ? std::string(": ") + std::strerror(errno) : ""));
  }
}

}  // namespace adt::bench
