// adtbench: the command line. Parses arguments and calls the bench; nothing else lives here.
// Exit codes: 0 ok, 1 failure (physics blow-up, I/O error, a check that did not pass), 2 bad input,
// 3 a regression case run erred (crash or blow-up; the other cases still ran).
#include <CLI/CLI.hpp>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "bench/commands.h"
#include "bench/import.h"
#include "bench/regress.h"
#include "bench/reproduce.h"
#include "bench/study/study.h"
#include "bench/sweep.h"
#include "core/error.h"

namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void OnInterrupt(int) { g_interrupted.store(true); }

}  // namespace

// The page a person opens, written after a merge, study or suite whatever its verdict (a failed
// suite is when it is read most). A command that stopped before writing anything has no page.
int WithReport(int code, const std::string& dir) {
  if (code != 0 && code != 1) return code;
  try {
    adt::bench::CommandReport(dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "adtbench: no report.html: %s\n", e.what());
  }
  return code;
}

int main(int argc, char** argv) {
  CLI::App app{
      "adtbench: simulation and test bench for GNSS state estimation of articulated dump trucks\n"
      "(CLAS + moving-base RTK factor graph, after Suzuki et al., ION GNSS+ 2024)."};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Print help for every subcommand");

  adt::bench::RunArgs run_args;
  CLI::App* run = app.add_subcommand("run", "Simulate, emulate GNSS, estimate with every method, report.");
  run->add_option("scenario", run_args.scenario, "Scenario YAML file (e.g. scenarios/figure8.yaml)")->required();
  run->add_option("--out", run_args.out_dir,
                  "Directory of this run's results (default: <output.dir>/<name> from the scenario)");
  std::string seed_text;  // parsed strictly (CLI11 would clamp -1 and 2^64 to 2^64-1)
  run->add_option("--seed", seed_text, "Override the scenario seed (0 .. 2^64-1)");
  run->add_option("--set", run_args.overrides,
                  "Override a scenario key: --set gnss.clas.shared_fraction=0 (repeatable)");
  run->add_flag("--no-plots", run_args.no_plots, "Skip the figures");
  run->add_flag("--no-report", run_args.no_report, "Skip report.html (the page with every table and figure)");
  run->add_flag("-q,--quiet", run_args.quiet, "Print nothing but errors");
  run->add_option("-j,--jobs", run_args.jobs, "Parallel rnx2rtkp processes (gnss.moving_base.source: rtklib)")
      ->check(CLI::PositiveNumber);
  run->add_flag("--force", run_args.force,
                "Write into a non-empty directory that adtbench did not write (only its own file names are replaced)");
  run->add_flag("--wait", run_args.wait_for_lock, "If another adtbench process writes the directory, wait for it");

  std::string validate_path;
  std::vector<std::string> validate_overrides;
  bool validate_print = false;
  CLI::App* validate = app.add_subcommand("validate", "Check a scenario file; print the resolved scenario with --print.");
  validate->add_option("scenario", validate_path, "Scenario YAML file")->required();
  validate->add_option("--set", validate_overrides, "Override a scenario key (repeatable)");
  validate->add_flag("--print", validate_print, "Print the resolved scenario (every default filled in)");

  CLI::App* schema = app.add_subcommand("schema", "Print the Markdown table of every scenario key.");

  adt::bench::EstimateArgs estimate_args;
  CLI::App* estimate = app.add_subcommand(
      "estimate", "Run the estimation methods on logged GNSS solutions (gnss.csv format, see io/GNSS_CSV.md).");
  estimate->add_option("gnss_csv", estimate_args.gnss_csv, "GNSS log in the bench's CSV format")->required();
  estimate->add_option("--truck", estimate_args.truck_yaml,
                       "Scenario or truck YAML with the antenna layout and estimator options (default: built-in)");
  estimate->add_option("--out", estimate_args.out_dir, "Output directory (default: results/estimate)");
  estimate->add_option("--reference", estimate_args.reference,
                       "Evaluate like a run (metrics, summary, figures) against: 'rtk' (the log's own "
                       "reference-station RTK, all four antennas fix), a gnss.csv (its rtk1..rtk4 groups) or a "
                       "truth.csv; t_sec on the log's axis (docs/REAL_DATA.md)");
  estimate->add_flag("--force", estimate_args.force, "Estimate even if the baselines do not fit the truck layout");

  adt::bench::ImportArgs import_args;
  CLI::App* import = app.add_subcommand(
      "import", "Build a gnss.csv from receiver logs (RTKLIB .pos, NMEA 0183, u-blox UBX; see docs/REAL_DATA.md).");
  import->add_option("--clas", import_args.clas, "CLAS log of an antenna: 1=FILE (repeatable)");
  import->add_option("--rtk", import_args.rtk, "Reference-station RTK log of an antenna: 1=FILE (repeatable)");
  import->add_option("--mb", import_args.mb, "Moving-base log of a pair, base then rover: 12=FILE (repeatable)");
  import->add_option("--origin", import_args.origin, "Origin of the local frame: LAT,LON,H (deg, deg, m) or 'first'");
  import->add_option("--rate-hz", import_args.rate_hz, "Epoch grid rate (default: from the first file)");
  import->add_option("--tolerance-sec", import_args.tolerance_sec, "Largest distance of a record from its grid epoch "
                                                                   "(default: a quarter of the period)");
  import->add_option("--truck", import_args.truck_yaml, "Scenario or truck YAML with the antenna layout for the check");
  import->add_flag("--force", import_args.force, "Write the file even if the baselines do not fit the layout");
  import->add_option("--out", import_args.out, "Output gnss.csv (default: gnss.csv)");
  import->add_flag("-q,--quiet", import_args.quiet, "Print nothing but errors");

  std::string plot_dir;
  CLI::App* plot = app.add_subcommand("plot", "Redraw a run's figures from its CSV files, without rerunning.");
  plot->add_option("results_dir", plot_dir, "A run's results directory")->required();

  std::string report_dir;
  CLI::App* report = app.add_subcommand(
      "report", "Write DIR/report.html: one self-contained page (tables, figures, inputs) of a run, merged sweep, "
                "study or regression directory.");
  report->add_option("dir", report_dir, "A results directory")->required();

  adt::bench::SweepArgs sweep_args;
  CLI::App* sweep = app.add_subcommand("sweep", "Run a scenario sweep (all of it, a shard, or single runs).");
  sweep->add_option("sweep", sweep_args.sweep_file, "Sweep YAML file (see docs/SWEEPS.md)")->required();
  sweep->add_option("--out", sweep_args.out_dir, "Output directory of the sweep (shards may share it)");
  sweep->add_option("-j,--jobs", sweep_args.jobs, "Runs in parallel on local cores")->check(CLI::PositiveNumber);
  sweep->add_flag("--count", sweep_args.count_only, "Print the number of runs N and exit");
  sweep->add_option("--index", sweep_args.indices, "Run only run i (0-based, repeatable)");
  sweep->add_option("--shard", sweep_args.shard,
                    "Run shard k/N (runs i with i mod N == k), or 'auto' from SLURM_ARRAY_TASK_ID, "
                    "JOB_COMPLETION_INDEX, CI_NODE_INDEX or GTEST_SHARD_INDEX");
  sweep->add_flag("-q,--quiet", sweep_args.quiet, "No progress or summary");

  std::vector<std::string> merge_dirs;
  std::string merge_out;
  CLI::App* merge = app.add_subcommand("merge", "Merge sweep shards into summary.csv, summary.json, summary.md.");
  merge->add_option("dirs", merge_dirs, "Sweep output directories (one per shard, or one shared)")->required();
  merge->add_option("--out", merge_out, "Where to write the summary (default: the first directory)");

  adt::bench::RegressArgs regress_args;
  CLI::App* regress = app.add_subcommand("regress", "Run a regression suite against golden bands; JUnit XML out.");
  regress->add_option("suite", regress_args.suite_file, "Suite YAML (e.g. scenarios/regress/default.yaml)")->required();
  regress->add_option("--out", regress_args.out_dir, "Where the suite's runs go (default: results/regress)");
  regress->add_option("--junit", regress_args.junit_path, "JUnit XML path (default: <out>/junit.xml)");
  regress->add_option("--golden", regress_args.golden_path, "Golden file (default: the suite's `golden`)");
  regress->add_option("--tier", regress_args.tier, "all (default), exact (output hashes) or statistical (N seeds)")
      ->check(CLI::IsMember({"all", "exact", "statistical"}));
  regress->add_option("--seeds", regress_args.seeds, "Seeds per case in the statistical tier (default: the suite's)")
      ->check(CLI::PositiveNumber);
  regress->add_option("--seed-offset", regress_args.seed_offset, "Add this to every seed (a seed-only change)");
  regress->add_option("--set", regress_args.overrides,
                      "Override a scenario key in every case (repeatable; estimator.methods[name|*].key=value)");
  regress->add_option("-j,--jobs", regress_args.jobs, "Runs in parallel, each in its own process")
      ->check(CLI::PositiveNumber);
  regress->add_flag("--update-golden", regress_args.update_golden,
                    "Show what the golden would become; with --yes write it (refused while a hard bound fails)");
  regress->add_flag("--yes", regress_args.yes, "Confirm --update-golden: write the golden");
  regress->add_flag("--dry-run", regress_args.dry_run, "Show the golden differences; write nothing at all");
  regress->add_flag("--prune", regress_args.prune, "With --update-golden: drop golden cases not in the suite (listed)");
  regress->add_flag("--keep-outputs", regress_args.keep_outputs, "Keep the exact tier's CSV files (deleted after hashing)");

  adt::bench::CalibrateObsArgs calibrate_args;
  CLI::App* calibrate = app.add_subcommand(
      "calibrate-obs", "Moving base of one trajectory: solution-level emulator vs rnx2rtkp on emulated observations.");
  calibrate->add_option("scenario", calibrate_args.scenario, "Scenario YAML (e.g. scenarios/observation/degraded_figure8.yaml)")
      ->required();
  calibrate->add_option("--out", calibrate_args.out_dir, "Output directory (default: <output.dir>/<name>_calibration)");
  calibrate->add_option("--set", calibrate_args.overrides, "Override a scenario key (repeatable)");
  calibrate->add_option("-j,--jobs", calibrate_args.jobs, "Parallel rnx2rtkp processes")->check(CLI::PositiveNumber);

  adt::bench::StudyArgs study_args;
  CLI::App* study = app.add_subcommand(
      "study", "Robustness studies: `study ambiguity` runs scenarios/robustness with every wrong-fix defence "
               "and writes report.md and figures.");
  study->add_option("study", study_args.study, "Which study (ambiguity)")->check(CLI::IsMember({"ambiguity"}));
  study->add_option("--out", study_args.out_dir, "Output directory (default: results/study_ambiguity)");
  study->add_option("--scenarios", study_args.scenario_dir, "Directory of the fault scenarios (default: scenarios/robustness)");
  study->add_flag("--quick", study_args.quick, "CI size: 120 s clean run, 3 rates, 3 seeds");
  study->add_flag("--closed-loop", study_args.closed_loop,
                  "Instead: road metrics with the truck driven on each defence's estimate, beside open loop");
  study->add_option("--seeds", study_args.seeds, "Seeds per scenario (default 10, 3 with --quick)")
      ->check(CLI::PositiveNumber);

  adt::bench::ReproduceArgs reproduce_args;
  CLI::App* reproduce = app.add_subcommand(
      "reproduce", "`reproduce paper`: the paper's Tables 1 and 2 over seeds (figure8 and static as resumable, "
                   "shardable sweeps); writes paper_tables.md/.json and paper_distributions.png.");
  reproduce->add_option("what", reproduce_args.what, "What to reproduce (paper)")
      ->required()
      ->check(CLI::IsMember({"paper"}));
  reproduce->add_option("--seeds", reproduce_args.seeds, "Seeds (runs) per test (default 50)")->check(CLI::Range(2, 100000));
  reproduce->add_option("--out", reproduce_args.out_dir, "Output directory (default: results/reproduce_paper)");
  reproduce->add_option("--scenarios", reproduce_args.scenario_dir,
                        "Directory with figure8.yaml and static.yaml (default: scenarios)");
  reproduce->add_option("--set", reproduce_args.overrides,
                        "Override a scenario key in every run (repeatable), e.g. --set duration_sec=5");
  reproduce->add_option("-j,--jobs", reproduce_args.jobs, "Runs in parallel, each in its own process")
      ->check(CLI::PositiveNumber);
  reproduce->add_option("--shard", reproduce_args.shard,
                        "Run only shard k/N of each test's runs (or 'auto', as `sweep --shard`); the report is "
                        "written by a later call once every run has finished");
  reproduce->add_flag("-q,--quiet", reproduce_args.quiet, "No progress or summary");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "adtbench: %s (see --help)\n", e.what());
    return 2;
  }

  std::signal(SIGINT, OnInterrupt);
  std::signal(SIGTERM, OnInterrupt);
  try {
    int code = 2;
    if (*run) {
      run_args.seed_given = run->count("--seed") > 0;
      if (run_args.seed_given) run_args.seed = adt::bench::ParseSeedArgument(seed_text);
      code = adt::bench::CommandRun(run_args, &g_interrupted);
    } else if (*validate) {
      code = adt::bench::CommandValidate(validate_path, validate_overrides, validate_print);
    } else if (*schema) {
      code = adt::bench::CommandSchema();
    } else if (*estimate) {
      code = adt::bench::CommandEstimate(estimate_args);
    } else if (*import) {
      code = adt::bench::CommandImport(import_args);
    } else if (*plot) {
      code = adt::bench::CommandPlot(plot_dir);
    } else if (*sweep) {
      code = adt::bench::CommandSweep(sweep_args, &g_interrupted);
    } else if (*report) {
      code = adt::bench::CommandReport(report_dir);
    } else if (*merge) {
      const std::string out = merge_out.empty() ? merge_dirs.front() : merge_out;
      code = WithReport(adt::bench::CommandMerge(merge_dirs, out), out);
    } else if (*regress) {
      code = WithReport(adt::bench::CommandRegress(regress_args, &g_interrupted), regress_args.out_dir);
    } else if (*study) {
      code = WithReport(adt::bench::CommandStudy(study_args, &g_interrupted), study_args.out_dir);
    } else if (*reproduce) {
      code = adt::bench::CommandReproduce(reproduce_args, &g_interrupted);
    } else if (*calibrate) {
      code = adt::bench::CommandCalibrateObs(calibrate_args);
    }
    // A full disk or a closed pipe behind stdout must not pass for success (validate --print > file).
    adt::bench::CheckStdoutWritten();
    return code;
  } catch (const adt::InputError& e) {
    std::fprintf(stderr, "adtbench: %s\n", e.what());
    return 2;
  } catch (const adt::RunError& e) {
    std::fprintf(stderr, "adtbench: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "adtbench: error: %s\n", e.what());
    return 1;
  }
  return 2;
}
