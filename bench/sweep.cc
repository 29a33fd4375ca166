#include "bench/sweep.h"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

#include "bench/eval/fault_metrics.h"
#include "bench/eval/json.h"
#include "bench/metric_keys.h"
#include "bench/pipeline.h"
#include "bench/progress.h"
#include "bench/run_dir.h"
#include "bench/scenario.h"
#include "bench/yaml_fields.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/rng.h"
#include "core/stats.h"
#include "render/image.h"
#include "render/sweep_figures.h"

namespace adt::bench {

namespace fs = std::filesystem;

namespace {

constexpr const char* kManifestFile = "sweep_manifest.yaml";
constexpr const char* kErrorFile = "error.txt";

const std::vector<std::string>& DefaultSummaryMetrics() {
  static const std::vector<std::string> kKeys = [] {
    std::vector<std::string> keys;
    for (const char* m : {"clas_only", "proposed", "rtk_reference"}) {
      for (const char* q : {"heading_deg.rms", "articulation_deg.rms", "east_m.rms", "north_m.rms", "up_m.rms",
                            "heading_deg.availability_pct"}) {
        keys.push_back(std::string("truth.") + m + "." + q);
      }
    }
    return keys;
  }();
  return kKeys;
}

std::vector<std::string> ExpandParameter(const YamlSource& src, const YAML::Node& node, const std::string& path,
                                         const std::string& key) {
  std::vector<std::string> values;
  const int kinds = (node["values"] ? 1 : 0) + (node["range"] ? 1 : 0) + (node["draw"] ? 1 : 0);
  if (kinds != 1) ThrowAt(src, node, path, "give exactly one of values, range or draw");
  if (const YAML::Node list = node["values"]) {
    if (!list.IsSequence() || list.size() == 0) ThrowAt(src, list, path + ".values", "expected a non-empty list");
    for (const auto& v : list) values.push_back(FlowText(v));
  } else if (const YAML::Node range = node["range"]) {
    CheckMapKeys(src, range, path + ".range", {"start", "stop", "step"});
    const double start = ParseDouble(src, range["start"], path + ".range.start");
    const double stop = ParseDouble(src, range["stop"], path + ".range.stop");
    const double step = ParseDouble(src, range["step"], path + ".range.step");
    if (!(step > 0) || stop < start) ThrowAt(src, range, path + ".range", "needs step > 0 and stop >= start");
    const double n = std::floor((stop - start) / step + 1e-9) + 1;
    if (n > 100000) ThrowAt(src, range, path + ".range", "expands to more than 100000 values");
    for (int i = 0; i < static_cast<int>(n); ++i) values.push_back(FormatDouble(start + i * step));
  } else {
    const YAML::Node draw = node["draw"];
    CheckMapKeys(src, draw, path + ".draw", {"distribution", "min", "max", "mean", "std", "count", "seed"});
    const std::string dist = ParseString(src, draw["distribution"], path + ".draw.distribution");
    const std::int64_t count = ParseInt(src, draw["count"], path + ".draw.count");
    if (count < 1 || count > 100000) ThrowAt(src, draw["count"], path + ".draw.count", "must be in [1, 100000]");
    const std::uint64_t seed = draw["seed"] ? ParseUint64(src, draw["seed"], path + ".draw.seed") : 1;
    RandomStream rng(seed, "sweep/draw/" + key);
    for (std::int64_t i = 0; i < count; ++i) {
      double x = 0.0;
      if (dist == "uniform" || dist == "log_uniform") {
        const double lo = ParseDouble(src, draw["min"], path + ".draw.min");
        const double hi = ParseDouble(src, draw["max"], path + ".draw.max");
        if (!(hi > lo) || (dist == "log_uniform" && !(lo > 0))) {
          ThrowAt(src, draw, path + ".draw", "needs max > min (and min > 0 for log_uniform)");
        }
        x = dist == "uniform" ? rng.Uniform(lo, hi) : std::exp(rng.Uniform(std::log(lo), std::log(hi)));
      } else if (dist == "normal") {
        const double mean = ParseDouble(src, draw["mean"], path + ".draw.mean");
        const double sd = ParseDouble(src, draw["std"], path + ".draw.std");
        if (!(sd >= 0)) ThrowAt(src, draw["std"], path + ".draw.std", "must be >= 0");
        x = rng.Normal(mean, sd);
      } else {
        ThrowAt(src, draw["distribution"], path + ".draw.distribution",
                "unknown distribution '" + dist + "'; expected one of: uniform, log_uniform, normal");
      }
      values.push_back(FormatDouble(x));
    }
  }
  return values;
}

std::string ManifestYaml(const Sweep& sweep) {
  std::ostringstream os;
  os << "# Expansion of the sweep; identical in every shard of the same sweep.\n";
  os << "name: " << QuoteYamlString(sweep.name) << "\n";
  os << "base: " << QuoteYamlString(sweep.base_path) << "\n";
  os << "base_hash: " << QuoteYamlString(sweep.base_hash) << "\n";
  os << "seed: " << sweep.seed << "\nrepetitions: " << sweep.repetitions << "\n";
  os << "set: [";
  for (std::size_t f = 0; f < sweep.fixed.size(); ++f) os << (f ? ", " : "") << QuoteYamlString(sweep.fixed[f]);
  os << "]\n";
  os << "parameters: [";
  for (std::size_t p = 0; p < sweep.parameters.size(); ++p) os << (p ? ", " : "") << QuoteYamlString(sweep.parameters[p].key);
  os << "]\nmetrics: [";
  for (std::size_t m = 0; m < sweep.metrics.size(); ++m) os << (m ? ", " : "") << QuoteYamlString(sweep.metrics[m]);
  os << "]\nruns:\n";
  for (const auto& run : sweep.runs) {
    os << "  - {index: " << run.index << ", seed: " << run.seed << ", values: [";
    for (std::size_t a = 0; a < run.assignments.size(); ++a) {
      os << (a ? ", " : "") << QuoteYamlString(run.assignments[a].second);
    }
    os << "]}\n";
  }
  return os.str();
}

// A finished run: run.json of this scenario and sweep, every file it lists matching its size and
// checksum. Anything else is run again; *why says what did not match (empty: nothing there yet).
bool RunIsFinished(const fs::path& run_dir, const std::string& scenario_hash, const std::string& manifest_hash,
                   std::string* why) {
  why->clear();
  if (!fs::exists(run_dir / kRunMarkerFile)) return false;
  RunManifest m;
  if (!VerifyRunManifest(run_dir.string(), &m, why)) return false;
  if (m.scenario_hash != scenario_hash) {
    *why = "it was run with a different scenario";
    return false;
  }
  if (m.sweep_manifest_hash != manifest_hash) {
    *why = "it belongs to a different sweep";
    return false;
  }
  return true;
}

// Executes one run in this (child) process. Returns the exit status for _exit.
int ExecuteRun(const Scenario& scenario, const fs::path& run_dir, const std::string& manifest_hash,
               const std::atomic<bool>* cancel) {
  try {
    RunConfig config;
    config.out_dir = run_dir.string();
    config.cancel = cancel;
    config.caller_holds_lock = true;  // the sweep took the run directory's lock before forking
    config.sweep_manifest_hash = manifest_hash;
    RunScenario(scenario, config);  // writes metrics.csv (kFlatMetricsFile) before run.json
    return 0;
  } catch (const std::exception& e) {
    try {
      WriteFileAtomic((run_dir / kErrorFile).string(), std::string(e.what()) + "\n");
    } catch (...) {
    }
    return 1;
  }
}

}  // namespace

std::uint64_t SweepRunSeed(std::uint64_t base_seed, std::size_t index) {
  return Mix64(Mix64(base_seed) ^ (0x5eedULL + static_cast<std::uint64_t>(index)));
}

std::string RunDirName(std::size_t index) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "run-%06zu", index);
  return buf;
}

Sweep LoadSweepFile(const std::string& path) {
  const YamlSource src{path};
  const YAML::Node root = ParseYamlFile(path);
  CheckMapKeys(src, root, "", {"name", "base", "seed", "repetitions", "set", "parameters", "metrics"});
  Sweep sweep;
  sweep.file = path;
  sweep.name = root["name"] ? ParseString(src, root["name"], "name") : fs::path(path).stem().string();
  if (!root["base"]) ThrowAt(src, root, "base", "missing: the base scenario file");
  const fs::path base = ParseString(src, root["base"], "base");
  sweep.base_path = (base.is_absolute() ? base : fs::path(path).parent_path() / base).lexically_normal().string();
  try {
    sweep.base_hash = ContentHash(ReadTextFile(sweep.base_path));
  } catch (const InputError& e) {
    ThrowAt(src, root["base"], "base", e.what());
  }
  if (root["seed"]) sweep.seed = ParseUint64(src, root["seed"], "seed");
  if (root["repetitions"]) {
    const std::int64_t r = ParseInt(src, root["repetitions"], "repetitions");
    if (r < 1 || r > 100000) ThrowAt(src, root["repetitions"], "repetitions", "must be in [1, 100000]");
    sweep.repetitions = static_cast<int>(r);
  }
  if (const YAML::Node set = root["set"]) {
    if (!set.IsMap()) ThrowAt(src, set, "set", "expected a map of scenario keys");
    if (set["seed"]) {
      ThrowAt(src, set["seed"], "set.seed", "every run gets its own seed (hash of the sweep's seed and the run index); "
              "set the sweep's top-level `seed`, or vary it with a `seed` parameter");
    }
    FlattenOverrides(set, "", &sweep.fixed);
  }
  if (const YAML::Node params = root["parameters"]) {
    if (!params.IsSequence()) ThrowAt(src, params, "parameters", "expected a list");
    for (std::size_t i = 0; i < params.size(); ++i) {
      const std::string p = JoinIndex("parameters", i);
      CheckMapKeys(src, params[i], p, {"key", "values", "range", "draw"});
      SweepParameter param;
      param.key = ParseString(src, params[i]["key"], p + ".key");
      param.values = ExpandParameter(src, params[i], p, param.key);
      // A seed parameter is honoured: it is the run's seed (and then repetitions would repeat runs).
      if (param.key == "seed") {
        for (const auto& v : param.values) {
          ParseUint64(src, YAML::Load(v), p + ".values");
        }
        if (root["repetitions"] && sweep.repetitions > 1) {
          ThrowAt(src, root["repetitions"], "repetitions", "a `seed` parameter sets each run's seed: repetitions must be 1");
        }
      }
      sweep.parameters.push_back(std::move(param));
    }
  }
  if (const YAML::Node metrics = root["metrics"]) {
    if (!metrics.IsSequence()) ThrowAt(src, metrics, "metrics", "expected a list of metric keys");
    for (std::size_t i = 0; i < metrics.size(); ++i) sweep.metrics.push_back(ParseString(src, metrics[i], JoinIndex("metrics", i)));
  } else {
    sweep.metrics = DefaultSummaryMetrics();
  }
  // Expansion: row-major over parameters (first slowest), repetitions innermost.
  std::size_t combinations = 1;
  for (const auto& p : sweep.parameters) {
    combinations *= p.values.size();
    if (combinations > 1000000) ThrowAt(src, root["parameters"], "parameters", "expands to more than 1e6 runs");
  }
  const std::size_t total = combinations * static_cast<std::size_t>(sweep.repetitions);
  if (total > 1000000) ThrowAt(src, root, "repetitions", "parameters x repetitions expand to more than 1e6 runs");
  for (std::size_t i = 0; i < total; ++i) {
    SweepRun run;
    run.index = i;
    run.seed = SweepRunSeed(sweep.seed, i);
    std::size_t c = i / static_cast<std::size_t>(sweep.repetitions);
    for (std::size_t p = sweep.parameters.size(); p-- > 0;) {
      const auto& values = sweep.parameters[p].values;
      run.assignments.insert(run.assignments.begin(), {sweep.parameters[p].key, values[c % values.size()]});
      if (sweep.parameters[p].key == "seed") run.seed = std::stoull(values[c % values.size()]);
      c /= values.size();
    }
    sweep.runs.push_back(std::move(run));
  }
  return sweep;
}

std::vector<std::string> RunOverrides(const Sweep& sweep, const SweepRun& run) {
  std::vector<std::string> overrides = sweep.fixed;
  for (const auto& [key, value] : run.assignments) {
    if (key != "seed") overrides.push_back(key + "=" + value);
  }
  overrides.push_back("seed=" + std::to_string(run.seed));
  overrides.push_back("name=" + RunDirName(run.index));
  return overrides;
}

void CheckSweep(const Sweep& sweep) {
  const std::string where = sweep.file + ": ";
  for (const auto& p : sweep.parameters) {
    if (p.key == "seed" || p.key == "name") {
      throw InputError(where + "parameter '" + p.key + "' is set per run by the sweep (use the sweep's seed)");
    }
    for (const auto& f : sweep.fixed) {
      if (f.substr(0, f.find('=')) == p.key) {
        throw InputError(where + "parameter '" + p.key + "' is also given in set: (one of them would silently win)");
      }
    }
  }
  for (std::size_t a = 0; a < sweep.parameters.size(); ++a) {
    for (std::size_t b = a + 1; b < sweep.parameters.size(); ++b) {
      if (sweep.parameters[a].key == sweep.parameters[b].key) {
        throw InputError(where + "parameter '" + sweep.parameters[a].key + "' is listed twice");
      }
    }
  }
  // Every combination (repetitions differ only in seed and name) loads and builds (LoadScenarioFile
  // runs ValidateScenario).
  Scenario first;
  for (std::size_t i = 0; i < sweep.runs.size(); i += static_cast<std::size_t>(sweep.repetitions)) {
    const SweepRun& run = sweep.runs[i];
    try {
      const Scenario scenario = LoadScenarioFile(sweep.base_path, RunOverrides(sweep, run));
      if (i == 0) first = scenario;
    } catch (const InputError& e) {
      std::string values;
      for (const auto& [key, value] : run.assignments) values += (values.empty() ? "" : ", ") + key + "=" + value;
      throw InputError(where + "run " + std::to_string(i) + (values.empty() ? "" : " (" + values + ")") + ": " +
                       e.what());
    }
  }
  // Summary metrics: keys of the flat metrics of a run with these methods (faults.* depend on the
  // faults a run meets, so only their method part is checked).
  std::vector<std::string> methods;
  for (const auto& m : first.estimator.methods) methods.push_back(m.name);
  std::vector<std::string> known;
  for (const auto& [k, v] : FlattenMetrics(eval::MetricsAccumulator(methods).Finish(),
                                           nullptr)) {
    known.push_back(k);
  }
  for (const auto& key : sweep.metrics) {
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    bool fault_key = false;
    for (const auto& m : methods) fault_key = fault_key || key.rfind("faults." + m + ".", 0) == 0;
    if (fault_key) continue;
    const std::string guess = ClosestMatch(key, known);
    throw InputError(where + "metrics: '" + key + "' is not a metric of these runs" +
                     (guess.empty() ? "" : " (did you mean '" + guess + "'?)"));
  }
}

Shard ParseShard(const std::string& text) {
  auto number = [&](const char* value, const char* what) -> long long {
    char* end = nullptr;
    const long long v = std::strtoll(value, &end, 10);
    if (value[0] == '\0' || *end != '\0' || v < 0) {
      throw InputError(std::string("--shard: ") + what + " is not a non-negative integer: '" + value + "'");
    }
    return v;
  };
  Shard shard;
  if (text.empty()) return shard;
  if (text == "auto") {
    struct Convention {
      const char* index;
      const char* count;
      int base;
    };
    const Convention conventions[] = {{"SLURM_ARRAY_TASK_ID", "SLURM_ARRAY_TASK_COUNT", 0},
                                      {"JOB_COMPLETION_INDEX", "ADT_SHARD_COUNT", 0},
                                      {"CI_NODE_INDEX", "CI_NODE_TOTAL", 1},
                                      {"GTEST_SHARD_INDEX", "GTEST_TOTAL_SHARDS", 0}};
    for (const auto& c : conventions) {
      const char* index = std::getenv(c.index);
      if (index == nullptr) continue;
      const char* count = std::getenv(c.count);
      if (count == nullptr) {
        throw InputError(std::string("--shard auto: ") + c.index + " is set but " + c.count + " is not");
      }
      const long long k = number(index, c.index) - c.base;
      const long long n = number(count, c.count);
      if (n < 1 || k < 0 || k >= n) {
        throw InputError(std::string("--shard auto: ") + c.index + "=" + index + " is outside " + c.count + "=" + count);
      }
      shard.index = static_cast<std::size_t>(k);
      shard.count = static_cast<std::size_t>(n);
      return shard;
    }
    throw InputError(
        "--shard auto: no scheduler index found (SLURM_ARRAY_TASK_ID, JOB_COMPLETION_INDEX, CI_NODE_INDEX, "
        "GTEST_SHARD_INDEX)");
  }
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) throw InputError("--shard: expected k/N or auto, got '" + text + "'");
  const long long k = number(text.substr(0, slash).c_str(), "k");
  const long long n = number(text.substr(slash + 1).c_str(), "N");
  if (n < 1 || k >= n) throw InputError("--shard: need 0 <= k < N, got '" + text + "'");
  shard.index = static_cast<std::size_t>(k);
  shard.count = static_cast<std::size_t>(n);
  return shard;
}

SweepOutcome RunSweep(const SweepArgs& args, const std::atomic<bool>* cancel) {
  const Sweep sweep = LoadSweepFile(args.sweep_file);
  const Shard shard = ParseShard(args.shard);
  std::vector<std::size_t> selected;
  if (!args.indices.empty()) {
    for (std::size_t i : args.indices) {
      if (i >= sweep.runs.size()) {
        throw InputError("--index " + std::to_string(i) + " is outside the sweep's " +
                         std::to_string(sweep.runs.size()) + " runs");
      }
      selected.push_back(i);
    }
  } else {
    for (std::size_t i = shard.index; i < sweep.runs.size(); i += shard.count) selected.push_back(i);
  }
  // Everything a run would reject is rejected here, before any work (exit 2).
  CheckSweep(sweep);

  const fs::path out(args.out_dir);
  PrepareOutputDirectory(args.out_dir);
  const std::string manifest = ManifestYaml(sweep);
  const fs::path manifest_path = out / kManifestFile;
  if (fs::exists(manifest_path) && ReadTextFile(manifest_path.string()) != manifest) {
    throw InputError("sweep: '" + args.out_dir + "' holds a different sweep (its " + kManifestFile +
                     " differs: sweep file, base scenario or set: changed); use another --out");
  }
  if (!fs::exists(manifest_path)) WriteFileAtomic(manifest_path.string(), manifest);
  const std::string manifest_hash = ContentHash(manifest);

  SweepOutcome outcome;
  outcome.selected = selected.size();
  struct Child {
    std::size_t index;
    RunDirLock lock;  // held until the child is reaped: one writer per run directory
  };
  std::map<pid_t, Child> children;
  Progress progress(sweep.name, !args.quiet && Progress::StderrIsTerminal(), 0.5, 0.0);
  std::size_t done = 0;
  const auto started = std::chrono::steady_clock::now();
  auto report = [&] {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    const double per_min = elapsed > 0 ? 60.0 * static_cast<double>(outcome.succeeded + outcome.failed) / elapsed : 0;
    char detail[96];
    std::snprintf(detail, sizeof(detail), "%zu/%zu runs, %.1f runs/min", done, selected.size(), per_min);
    progress.Update(static_cast<double>(done), static_cast<double>(selected.size()), detail);
  };
  auto reap = [&](bool block) {
    int status = 0;
    const pid_t pid = waitpid(-1, &status, block ? 0 : WNOHANG);
    if (pid <= 0) return false;
    auto it = children.find(pid);
    if (it == children.end()) return true;
    const std::size_t index = it->second.index;
    ++done;
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
      ++outcome.succeeded;
    } else {
      ++outcome.failed;
      const fs::path err = out / "runs" / RunDirName(index) / kErrorFile;
      if (!fs::exists(err)) {
        const std::string why = WIFSIGNALED(status) ? "run crashed with signal " + std::to_string(WTERMSIG(status))
                                                    : "run failed with exit status " + std::to_string(WEXITSTATUS(status));
        WriteFileAtomic(err.string(), why + "\n");
      }
    }
    children.erase(it);  // releases the run directory's lock
    report();
    return true;
  };

  const int jobs = std::max(1, args.jobs);
  const pid_t sweep_pid = ::getpid();
  // Runs whose directory another process holds are retried at the end, waiting for their lock.
  std::vector<std::size_t> queue = selected;
  std::vector<std::size_t> busy;
  bool waiting_pass = false;
  while (true) {
    for (std::size_t i : queue) {
      if (cancel != nullptr && cancel->load()) {
        outcome.interrupted = true;
        break;
      }
      const SweepRun& run = sweep.runs[i];
      const fs::path run_dir = out / "runs" / RunDirName(i);
      const Scenario scenario = LoadScenarioFile(sweep.base_path, RunOverrides(sweep, run));
      fs::create_directories(run_dir);
      RunDirLock lock;
      int holder = 0;
      while (!RunDirLock::TryAcquire(run_dir.string(), &lock, &holder)) {
        if (!waiting_pass) break;
        if (cancel != nullptr && cancel->load()) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
      if (!lock.held()) {
        if (!waiting_pass) busy.push_back(i);
        continue;
      }
      std::string why;
      if (RunIsFinished(run_dir, HashText(ResolvedScenarioYaml(scenario)), manifest_hash, &why)) {
        ++outcome.skipped;
        ++done;
        continue;
      }
      if (!why.empty() && !args.quiet) {
        std::cerr << "sweep: " << RunDirName(i) << ": " << why << "; running it again\n";
      }
      std::error_code ec;
      fs::remove(run_dir / kErrorFile, ec);
      while (static_cast<int>(children.size()) >= jobs) reap(true);
      std::fflush(nullptr);
      const pid_t pid = fork();
      if (pid < 0) throw RunError("cannot start a run process (fork failed)");
      if (pid == 0) {
        // Child: dies with the sweep (kill -9 included), so no orphan writes into a run directory
        // a resumed sweep is writing. The check after prctl closes the race with a parent that died
        // before it.
        if (::prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || ::getppid() != sweep_pid) _exit(1);
        // Keep only this run's lock: the other children's would otherwise outlive them here.
        for (auto& [other_pid, other] : children) other.lock.CloseInChild();
        // SIGINT from the terminal reaches it too; it stops its run, leaving no run.json.
        _exit(ExecuteRun(scenario, run_dir, manifest_hash, cancel));
      }
      children.emplace(pid, Child{i, std::move(lock)});
    }
    if (outcome.interrupted || busy.empty() || waiting_pass) break;
    queue = std::move(busy);
    busy.clear();
    waiting_pass = true;
    // Our own children may hold some of these: let them finish first.
    while (!children.empty()) reap(true);
  }
  while (!children.empty()) reap(true);
  progress.Finish();
  if (cancel != nullptr && cancel->load()) outcome.interrupted = true;
  return outcome;
}

int CommandSweep(const SweepArgs& args, const std::atomic<bool>* cancel) {
  if (args.count_only) {
    std::cout << LoadSweepFile(args.sweep_file).runs.size() << "\n";
    return 0;
  }
  if (args.out_dir.empty()) throw InputError("sweep: --out DIR is required");
  const SweepOutcome o = RunSweep(args, cancel);
  if (!args.quiet) {
    std::cout << "sweep: " << o.selected << " runs selected, " << o.succeeded << " finished, " << o.skipped
              << " already done, " << o.failed << " failed" << (o.interrupted ? " (interrupted)" : "") << "\n";
  }
  if (o.interrupted) return 1;
  return o.failed > 0 ? 1 : 0;
}

// ----------------------------------------------------------------------------------------------
// Merge

namespace {

struct MergedRun {
  std::string status = "missing";  // ok | failed | missing
  std::string error;
  FlatMetrics metrics;
};

FlatMetrics ReadFlatMetrics(const std::string& path) {
  const CsvTable t = CsvTable::Read(path);
  const std::size_t k = t.Column("key");
  const std::size_t v = t.Column("value");
  FlatMetrics out;
  for (std::size_t r = 0; r < t.rows(); ++r) out.emplace_back(t.Text(r, k), t.Number(r, v));
  return out;
}

FlatMetrics SelectMetrics(const FlatMetrics& all, const std::vector<std::string>& keys) {
  FlatMetrics out;
  for (const auto& [k, v] : all) {
    if (std::find(keys.begin(), keys.end(), k) != keys.end()) out.emplace_back(k, v);
  }
  return out;
}

// The fields merge reads, with their types: a damaged manifest is an InputError naming it, not a
// yaml-cpp "invalid node" escaping.
void CheckManifest(const YamlSource& src, const YAML::Node& manifest) {
  auto fail = [&](const std::string& why) {
    throw InputError(src.file + ": not a sweep manifest adtbench wrote (" + why + ")");
  };
  if (!manifest.IsMap()) fail("not a map");
  for (const char* key : {"name", "repetitions", "parameters", "metrics", "runs"}) {
    if (!manifest[key]) fail(std::string("no ") + key);
  }
  if (!manifest["parameters"].IsSequence() || !manifest["metrics"].IsSequence() || !manifest["runs"].IsSequence()) {
    fail("parameters, metrics and runs must be lists");
  }
  ParseUint64(src, manifest["repetitions"], "repetitions");
  const std::size_t params = manifest["parameters"].size();
  for (std::size_t i = 0; i < manifest["runs"].size(); ++i) {
    const YAML::Node run = manifest["runs"][i];
    if (!run.IsMap() || !run["index"] || !run["seed"] || !run["values"] || !run["values"].IsSequence() ||
        run["values"].size() != params) {
      fail("run " + std::to_string(i) + " lacks index, seed or its parameter values");
    }
    if (ParseUint64(src, run["index"], JoinIndex("runs", i) + ".index") != i) fail("runs out of order");
    ParseUint64(src, run["seed"], JoinIndex("runs", i) + ".seed");
  }
}

// Mean/min/max of each metric over the repetitions of each combination, as a Markdown table and
// as figures: a metric against the parameter (one parameter) or a heat map (two parameters).
void WriteAggregates(const YAML::Node& manifest, const std::vector<std::string>& params,
                     const std::vector<std::string>& metric_keys, const std::vector<MergedRun>& merged,
                     const fs::path& out, std::ostringstream* md) {
  const std::size_t reps = std::max<std::size_t>(1, manifest["repetitions"].as<std::size_t>());
  const YAML::Node runs = manifest["runs"];
  const std::size_t combos = runs.size() / reps;
  if (combos == 0) return;
  struct Agg {
    double mean = std::nan(""), lo = std::nan(""), hi = std::nan("");
    MeanInterval ci;  // n, mean and the 95 % Student interval over the repetitions
  };
  std::vector<std::vector<Agg>> agg(combos, std::vector<Agg>(metric_keys.size()));
  std::vector<std::size_t> ok_count(combos, 0);
  for (std::size_t c = 0; c < combos; ++c) {
    for (std::size_t m = 0; m < metric_keys.size(); ++m) {
      double sum = 0.0;
      std::size_t n = 0;
      Agg& a = agg[c][m];
      std::vector<double> sample;
      for (std::size_t r = c * reps; r < (c + 1) * reps; ++r) {
        double v = std::nan("");
        if (merged[r].status != "ok" || !FindMetric(merged[r].metrics, metric_keys[m], &v) || !std::isfinite(v)) continue;
        sum += v;
        ++n;
        sample.push_back(v);
        a.lo = n == 1 ? v : std::min(a.lo, v);
        a.hi = n == 1 ? v : std::max(a.hi, v);
      }
      if (n > 0) a.mean = sum / static_cast<double>(n);
      a.ci = ComputeMeanInterval(sample);
      ok_count[c] = std::max(ok_count[c], n);
    }
  }
  auto value_of = [&](std::size_t c, std::size_t p) { return runs[c * reps]["values"][p].Scalar(); };
  *md << "\n## Mean and 95 % interval over the " << reps << " repetitions of each combination\n\n"
      << "Each cell: mean [95 % Student interval of the mean] (n = runs with a value).\n\n|";
  for (const auto& p : params) *md << " " << p << " |";
  *md << " runs ok |";
  for (const auto& k : metric_keys) *md << " " << k << " |";
  *md << "\n|";
  for (std::size_t c = 0; c < params.size() + 1 + metric_keys.size(); ++c) *md << "---|";
  *md << "\n";
  std::vector<std::string> header;
  for (const auto& p : params) header.push_back(p);
  for (const auto& k : metric_keys) {
    for (const char* col : {".n", ".mean", ".ci95_lo", ".ci95_hi"}) header.push_back(k + col);
  }
  CsvWriter agg_csv((out / "summary_intervals.csv").string(), header);
  for (std::size_t c = 0; c < combos; ++c) {
    *md << "|";
    std::vector<std::string> cells;
    for (std::size_t p = 0; p < params.size(); ++p) {
      *md << " " << value_of(c, p) << " |";
      cells.push_back(value_of(c, p));
    }
    *md << " " << ok_count[c] << " |";
    for (const auto& a : agg[c]) {
      char buf[96];
      if (a.ci.n > 1) {
        std::snprintf(buf, sizeof(buf), "%.4g [%.4g, %.4g] (n %zu)", a.ci.mean, a.ci.lo, a.ci.hi, a.ci.n);
      } else if (a.ci.n == 1) {
        std::snprintf(buf, sizeof(buf), "%.4g (n 1, no interval)", a.ci.mean);
      } else {
        std::snprintf(buf, sizeof(buf), "n/a");
      }
      *md << " " << buf << " |";
      cells.push_back(std::to_string(a.ci.n));
      for (double x : {a.ci.mean, a.ci.lo, a.ci.hi}) cells.push_back(a.ci.n > 0 ? FormatDouble(x) : "nan");
    }
    *md << "\n";
    agg_csv.TextRow(cells);
  }
  agg_csv.Commit();

  // Figures: group metric keys "<ref>.<method>.<rest>" by (ref, rest), methods as series.
  const fs::path fig_dir = out / "figures";
  std::vector<std::string> written;
  auto split = [](const std::string& key, std::string* group, std::string* method) {
    const std::size_t a = key.find('.');
    const std::size_t b = a == std::string::npos ? a : key.find('.', a + 1);
    if (b == std::string::npos) return false;
    *group = key.substr(0, a) + "." + key.substr(b + 1);
    *method = key.substr(a + 1, b - a - 1);
    return true;
  };
  auto file_of = [&](const std::string& name) {
    std::string f = name;
    for (char& ch : f) {
      if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '-' && ch != '_') ch = '_';
    }
    return (fig_dir / (f + ".png")).string();
  };
  if (params.size() == 1) {
    std::vector<double> x(combos);
    for (std::size_t c = 0; c < combos; ++c) {
      char* end = nullptr;
      const std::string v = value_of(c, 0);
      x[c] = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0') return;  // categorical parameter: the table says it all
    }
    std::vector<std::string> groups;
    for (const auto& k : metric_keys) {
      std::string g, m;
      if (split(k, &g, &m) && std::find(groups.begin(), groups.end(), g) == groups.end()) groups.push_back(g);
    }
    fs::create_directories(fig_dir);
    for (const auto& g : groups) {
      render::SweepLinePlot plot;
      plot.title = g + " against " + params[0];
      plot.x_label = params[0];
      plot.x = x;
      plot.y_label = g;
      for (std::size_t m = 0; m < metric_keys.size(); ++m) {
        std::string kg, method;
        if (!split(metric_keys[m], &kg, &method) || kg != g) continue;
        render::SweepSeries s;
        s.label = method;
        for (std::size_t c = 0; c < combos; ++c) {
          s.mean.push_back(agg[c][m].mean);
          s.lo.push_back(agg[c][m].lo);
          s.hi.push_back(agg[c][m].hi);
        }
        plot.series.push_back(std::move(s));
      }
      render::WritePngAtomic(render::RenderSweepLinePlot(plot), file_of(g));
      written.push_back(file_of(g));
    }
  } else if (params.size() == 2) {
    std::vector<std::string> xs, ys;
    for (std::size_t c = 0; c < combos; ++c) {
      if (std::find(xs.begin(), xs.end(), value_of(c, 0)) == xs.end()) xs.push_back(value_of(c, 0));
      if (std::find(ys.begin(), ys.end(), value_of(c, 1)) == ys.end()) ys.push_back(value_of(c, 1));
    }
    if (xs.size() * ys.size() != combos) return;
    fs::create_directories(fig_dir);
    for (std::size_t m = 0; m < metric_keys.size(); ++m) {
      render::SweepHeatMap map;
      map.title = metric_keys[m] + " (mean over repetitions)";
      map.x_label = params[0];
      map.y_label = params[1];
      map.x_values = xs;
      map.y_values = ys;
      map.values.assign(ys.size(), std::vector<double>(xs.size(), std::nan("")));
      for (std::size_t c = 0; c < combos; ++c) map.values[c % ys.size()][c / ys.size()] = agg[c][m].mean;
      render::WritePngAtomic(render::RenderSweepHeatMap(map), file_of(metric_keys[m]));
      written.push_back(file_of(metric_keys[m]));
    }
  }
  if (!written.empty()) {
    *md << "\nFigures:";
    for (const auto& w : written) *md << " `figures/" << fs::path(w).filename().string() << "`";
    *md << "\n";
  }
}

}  // namespace

int CommandMerge(const std::vector<std::string>& dirs, const std::string& out_dir) {
  if (dirs.empty()) throw InputError("merge: give at least one sweep output directory");
  std::string manifest_text;
  for (const auto& d : dirs) {
    const fs::path m = fs::path(d) / kManifestFile;
    if (!fs::exists(m)) throw InputError("merge: '" + d + "' has no " + kManifestFile + " (not a sweep output)");
    const std::string text = ReadTextFile(m.string());
    if (manifest_text.empty()) {
      manifest_text = text;
    } else if (text != manifest_text) {
      throw InputError("merge: '" + d + "' holds a different sweep than '" + dirs[0] + "'");
    }
  }
  const YamlSource src{(fs::path(dirs[0]) / kManifestFile).string()};
  const YAML::Node manifest = ParseYamlText(manifest_text, src);
  CheckManifest(src, manifest);
  const std::string manifest_hash = ContentHash(manifest_text);
  std::vector<std::string> params;
  for (const auto& p : manifest["parameters"]) params.push_back(p.Scalar());
  std::vector<std::string> metric_keys;
  for (const auto& m : manifest["metrics"]) metric_keys.push_back(m.Scalar());
  const YAML::Node runs = manifest["runs"];

  std::vector<MergedRun> merged(runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    for (const auto& d : dirs) {
      const fs::path run_dir = fs::path(d) / "runs" / RunDirName(i);
      if (fs::exists(run_dir / kRunMarkerFile)) {
        // A run counts only if its files are the ones its run.json vouches for, of this sweep.
        RunManifest m;
        std::string why;
        if (!VerifyRunManifest(run_dir.string(), &m, &why)) {
          throw RunError("merge: " + run_dir.string() + ": " + why + "; rerun the sweep (it runs such runs again)");
        }
        if (m.sweep_manifest_hash != manifest_hash || m.seed != runs[i]["seed"].as<std::uint64_t>()) {
          throw RunError("merge: " + run_dir.string() + " was run by a different sweep (scenario, set: or seed differ "
                         "from " + kManifestFile + ")");
        }
        merged[i].status = "ok";
        // Only the summary's metrics are kept: memory stays bounded by runs x summary columns.
        merged[i].metrics = SelectMetrics(ReadFlatMetrics((run_dir / kFlatMetricsFile).string()), metric_keys);
        break;
      }
      if (fs::exists(run_dir / kErrorFile)) {
        merged[i].status = "failed";
        merged[i].error = ReadTextFile((run_dir / kErrorFile).string());
        while (!merged[i].error.empty() && merged[i].error.back() == '\n') merged[i].error.pop_back();
      }
    }
  }

  PrepareOutputDirectory(out_dir);
  const fs::path out(out_dir);
  std::vector<std::string> header = {"index", "seed", "status"};
  for (const auto& p : params) {
    if (p != "seed") header.push_back(p);  // a seed parameter is the seed column
  }
  for (const auto& m : metric_keys) header.push_back(m);
  CsvWriter csv((out / "summary.csv").string(), header);
  eval::Json json;
  json["sweep"] = manifest["name"].Scalar();
  json["runs"] = eval::Json::array();
  std::ostringstream md;
  md << "# Sweep " << manifest["name"].Scalar() << "\n\n" << runs.size() << " runs.\n\n| index | status |";
  for (const auto& p : params) md << " " << p << " |";
  for (const auto& m : metric_keys) md << " " << m << " |";
  md << "\n|---|---|";
  for (std::size_t c = 0; c < params.size() + metric_keys.size(); ++c) md << "---|";
  md << "\n";
  std::size_t ok = 0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const YAML::Node run = runs[i];
    std::vector<std::string> cells = {run["index"].Scalar(), run["seed"].Scalar(), merged[i].status};
    eval::Json jrun;
    jrun["index"] = run["index"].as<std::uint64_t>();
    jrun["seed"] = run["seed"].as<std::uint64_t>();
    jrun["status"] = merged[i].status;
    if (!merged[i].error.empty()) jrun["error"] = merged[i].error;
    md << "| " << i << " | " << merged[i].status << " |";
    eval::Json jparams = eval::Json::object();
    for (std::size_t p = 0; p < params.size(); ++p) {
      const std::string value = run["values"][p].Scalar();
      if (params[p] != "seed") cells.push_back(value);
      jparams[params[p]] = value;
      md << " " << value << " |";
    }
    eval::Json jmetrics = eval::Json::object();
    for (std::size_t m = 0; m < metric_keys.size(); ++m) {
      double value = std::nan("");
      FindMetric(merged[i].metrics, metric_keys[m], &value);
      cells.push_back(FormatDouble(value));
      jmetrics[metric_keys[m]] = value;
      char buf[32];
      std::snprintf(buf, sizeof(buf), "%.4g", value);
      md << " " << (std::isfinite(value) ? buf : "n/a") << " |";
    }
    jrun["parameters"] = std::move(jparams);
    jrun["metrics"] = std::move(jmetrics);
    json["runs"].push_back(std::move(jrun));
    md << "\n";
    csv.TextRow(cells);
    ok += merged[i].status == "ok";
  }
  WriteAggregates(manifest, params, metric_keys, merged, out, &md);
  csv.Commit();
  // One run per line: a 1e6-run summary stays greppable and diffable.
  WriteFileAtomic((out / "summary.json").string(), eval::JsonText(json, /*inline_depth=*/2));
  WriteFileAtomic((out / "summary.md").string(), md.str());
  std::cout << "merged " << runs.size() << " runs (" << ok << " ok, " << (runs.size() - ok)
            << " failed or missing) into " << out_dir << "\n";
  return ok == runs.size() ? 0 : 1;
}

}  // namespace adt::bench
