#include "bench/sweep.h"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <thread>
#include <unordered_map>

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

void CheckSweep(const Sweep& sweep, std::vector<std::uint64_t>* bytes_per_combination) {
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
      if (bytes_per_combination != nullptr) bytes_per_combination->push_back(EstimatedOutputBytes(scenario));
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
  std::vector<std::uint64_t> bytes_per_combination;
  CheckSweep(sweep, &bytes_per_combination);

  const fs::path out(args.out_dir);
  PrepareOutputDirectory(args.out_dir);
  // Room for every selected run not yet written, before the first starts (each run checks again
  // for itself): a sweep that would fill the disk after hours is refused up front.
  std::uint64_t needed_bytes = 0;
  std::size_t to_write = 0;
  for (std::size_t i : selected) {
    if (fs::exists(out / "runs" / RunDirName(i) / kRunMarkerFile)) continue;
    needed_bytes += bytes_per_combination[i / static_cast<std::size_t>(sweep.repetitions)];
    ++to_write;
  }
  CheckFreeSpace(args.out_dir, needed_bytes, "the sweep's " + std::to_string(to_write) + " runs to go");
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
  // Cancelled (SIGINT/SIGTERM to the sweep alone, e.g. `kill` or a scheduler's stop): the children
  // have their own copy of the flag, so they are told by SIGTERM (each then stops at its next epoch
  // and writes no run.json), and killed if one has not stopped within kStopGraceSec. A blocking
  // waitpid would restart after the signal and wait for whole runs.
  constexpr double kStopGraceSec = 10.0;
  bool children_told = false;
  std::chrono::steady_clock::time_point told_at;
  auto stop_children = [&] {
    if (cancel == nullptr || !cancel->load() || children.empty()) return;
    if (!children_told) {
      for (const auto& [pid, child] : children) ::kill(pid, SIGTERM);
      children_told = true;
      told_at = std::chrono::steady_clock::now();
    } else if (std::chrono::duration<double>(std::chrono::steady_clock::now() - told_at).count() > kStopGraceSec) {
      for (const auto& [pid, child] : children) ::kill(pid, SIGKILL);
    }
  };
  auto reap = [&](bool block) {
    int status = 0;
    pid_t pid = 0;
    while (true) {
      stop_children();
      pid = waitpid(-1, &status, WNOHANG);
      if (pid != 0 || !block) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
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
      if (cancel != nullptr && cancel->load()) {  // arrived while waiting for a free slot
        outcome.interrupted = true;
        break;
      }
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
// Merge: streamed, a run at a time. Memory does not grow with the number of runs: the manifest is
// read line by line, each run's metrics are read, written to summary.csv / .json / .md and
// dropped, and the repetitions of one combination (contiguous) are aggregated when its last run
// is read. Only figure data (3 numbers per summary metric and combination) is kept, for at most
// kMaxFigureCombinations combinations.

namespace {

constexpr std::size_t kMaxFigureCombinations = 10000;

struct ManifestRun {
  std::string index_text, seed_text;
  std::uint64_t index = 0, seed = 0;
  std::vector<std::string> values;
};

// sweep_manifest.yaml as ManifestYaml writes it: a YAML header, the line `runs:`, then one run per
// line. Anything else is "not a sweep manifest adtbench wrote" (an InputError naming it).
class ManifestReader {
 public:
  explicit ManifestReader(const std::string& path) : src_{path}, in_(path, std::ios::binary) {
    if (!in_) throw InputError("cannot read '" + path + "'");
    std::string header, line;
    bool runs = false;
    while (std::getline(in_, line)) {
      ++line_;
      if (line == "runs:") {
        runs = true;
        break;
      }
      header += line + "\n";
    }
    if (!runs) Fail("no runs");
    header_ = ParseYamlText(header, src_);
    if (!header_.IsMap()) Fail("not a map");
    for (const char* key : {"name", "repetitions", "parameters", "metrics"}) {
      if (!header_[key]) Fail(std::string("no ") + key);
    }
    if (!header_["parameters"].IsSequence() || !header_["metrics"].IsSequence()) {
      Fail("parameters, metrics and runs must be lists");
    }
    ParseUint64(src_, header_["repetitions"], "repetitions");
    params_ = header_["parameters"].size();
    const std::streampos runs_at = in_.tellg();
    while (std::getline(in_, line)) count_ += !line.empty();
    in_.clear();
    in_.seekg(runs_at);
  }
  const YAML::Node& header() const { return header_; }
  std::size_t count() const { return count_; }

  // The next run; false after the last.
  bool Next(ManifestRun* run) {
    std::string line;
    while (std::getline(in_, line)) {
      ++line_;
      if (line.empty()) continue;
      const std::string what = "run " + std::to_string(next_) + " (line " + std::to_string(line_) + ")";
      YAML::Node node;
      try {
        node = YAML::Load(line);
      } catch (const YAML::Exception&) {
        Fail(what + " is not YAML");
      }
      if (!node.IsSequence() || node.size() != 1) Fail(what + " is not one list item");
      const YAML::Node r = node[0];
      if (!r.IsMap() || !r["index"] || !r["seed"] || !r["values"] || !r["values"].IsSequence() ||
          r["values"].size() != params_) {
        Fail("run " + std::to_string(next_) + " lacks index, seed or its parameter values");
      }
      try {
        run->index = r["index"].as<std::uint64_t>();
        run->seed = r["seed"].as<std::uint64_t>();
      } catch (const YAML::Exception&) {
        Fail(what + ": index and seed must be unsigned integers");
      }
      if (run->index != next_) Fail("runs out of order");
      run->index_text = r["index"].Scalar();
      run->seed_text = r["seed"].Scalar();
      run->values.clear();
      for (const auto& v : r["values"]) run->values.push_back(v.Scalar());
      ++next_;
      return true;
    }
    return false;
  }

 private:
  [[noreturn]] void Fail(const std::string& why) const {
    throw InputError(src_.file + ": not a sweep manifest adtbench wrote (" + why + ")");
  }
  YamlSource src_;
  std::ifstream in_;
  YAML::Node header_;
  std::size_t params_ = 0;
  std::size_t line_ = 0, count_ = 0, next_ = 0;
};

// The summary metrics of one run's metrics.csv, in the summary's order (NaN where absent; the
// first row of a key counts, as FindMetric reads).
std::vector<double> ReadSummaryMetrics(const std::string& path,
                                       const std::unordered_map<std::string, std::vector<std::size_t>>& slots,
                                       std::size_t count) {
  std::vector<double> out(count, std::nan(""));
  std::vector<bool> seen(count, false);
  const CsvTable t = CsvTable::Read(path);
  const std::size_t k = t.Column("key");
  const std::size_t v = t.Column("value");
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const auto it = slots.find(t.Text(r, k));
    if (it == slots.end()) continue;
    for (std::size_t m : it->second) {
      if (seen[m]) continue;
      seen[m] = true;
      out[m] = t.Number(r, v);
    }
  }
  return out;
}

struct Agg {
  double mean = std::nan(""), lo = std::nan(""), hi = std::nan("");
};

// A temporary file for the aggregate table, which summary.md prints after the per-run table.
class ScratchFile {
 public:
  ScratchFile() : file_(std::tmpfile()) {
    if (file_ == nullptr) throw RunError(std::string("cannot create a temporary file: ") + std::strerror(errno));
  }
  ~ScratchFile() { std::fclose(file_); }
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;
  void Write(const std::string& text) {
    if (std::fwrite(text.data(), 1, text.size(), file_) != text.size()) {
      throw RunError(std::string("cannot write a temporary file: ") + std::strerror(errno));
    }
  }
  void CopyTo(AtomicFile* out) {
    if (std::fflush(file_) != 0 || std::fseek(file_, 0, SEEK_SET) != 0) {
      throw RunError(std::string("cannot read back a temporary file: ") + std::strerror(errno));
    }
    std::vector<char> buf(1 << 16);
    std::size_t n = 0;
    while ((n = std::fread(buf.data(), 1, buf.size(), file_)) > 0) out->Write(std::string_view(buf.data(), n));
    if (std::ferror(file_)) throw RunError("cannot read back a temporary file");
  }

 private:
  std::FILE* file_;
};

// Figures: a metric against the parameter (one numeric parameter) or a heat map (two parameters),
// from each combination's mean/min/max. Returns the files written.
std::vector<std::string> WriteSweepFigures(const std::vector<std::string>& params,
                                           const std::vector<std::string>& metric_keys,
                                           const std::vector<std::vector<std::string>>& combo_values,
                                           const std::vector<std::vector<Agg>>& agg, const fs::path& out) {
  const std::size_t combos = combo_values.size();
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
      const std::string& v = combo_values[c][0];
      x[c] = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0') return written;  // categorical parameter: the table says it all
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
      if (std::find(xs.begin(), xs.end(), combo_values[c][0]) == xs.end()) xs.push_back(combo_values[c][0]);
      if (std::find(ys.begin(), ys.end(), combo_values[c][1]) == ys.end()) ys.push_back(combo_values[c][1]);
    }
    if (xs.size() * ys.size() != combos) return written;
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
  return written;
}

}  // namespace

int CommandMerge(const std::vector<std::string>& dirs, const std::string& out_dir) {
  if (dirs.empty()) throw InputError("merge: give at least one sweep output directory");
  // Every shard holds the same manifest (compared by checksum: the text is not kept).
  std::string manifest_hash;
  for (const auto& d : dirs) {
    const fs::path m = fs::path(d) / kManifestFile;
    if (!fs::exists(m)) throw InputError("merge: '" + d + "' has no " + kManifestFile + " (not a sweep output)");
    std::string hash;
    try {
      hash = DigestFile(d, kManifestFile).checksum;
    } catch (const RunError& e) {
      throw InputError(std::string("merge: ") + e.what());
    }
    if (manifest_hash.empty()) {
      manifest_hash = hash;
    } else if (hash != manifest_hash) {
      throw InputError("merge: '" + d + "' holds a different sweep than '" + dirs[0] + "'");
    }
  }
  ManifestReader manifest((fs::path(dirs[0]) / kManifestFile).string());
  const YAML::Node& head = manifest.header();
  const std::string name = head["name"].Scalar();
  std::vector<std::string> params;
  for (const auto& p : head["parameters"]) params.push_back(p.Scalar());
  std::vector<std::string> metric_keys;
  for (const auto& m : head["metrics"]) metric_keys.push_back(m.Scalar());
  std::unordered_map<std::string, std::vector<std::size_t>> slots;
  for (std::size_t m = 0; m < metric_keys.size(); ++m) slots[metric_keys[m]].push_back(m);
  const std::size_t total = manifest.count();
  const std::size_t reps = std::max<std::size_t>(1, head["repetitions"].as<std::size_t>());
  const std::size_t combos = total / reps;
  const bool keep_figure_data = combos <= kMaxFigureCombinations && (params.size() == 1 || params.size() == 2);

  PrepareOutputDirectory(out_dir);
  const fs::path out(out_dir);
  std::vector<std::string> header = {"index", "seed", "status"};
  for (const auto& p : params) {
    if (p != "seed") header.push_back(p);  // a seed parameter is the seed column
  }
  for (const auto& m : metric_keys) header.push_back(m);
  CsvWriter csv((out / "summary.csv").string(), header);
  AtomicFile json_file((out / "summary.json").string());
  eval::Json json_head;
  json_head["sweep"] = name;
  // One run per line: a 1e6-run summary stays greppable and diffable.
  eval::JsonArrayStream json(json_head, "runs", 2, [&](const std::string& t) { json_file.Write(t); });
  AtomicFile md((out / "summary.md").string());
  {
    std::ostringstream h;
    h << "# Sweep " << name << "\n\n" << total << " runs.\n\n| index | status |";
    for (const auto& p : params) h << " " << p << " |";
    for (const auto& m : metric_keys) h << " " << m << " |";
    h << "\n|---|---|";
    for (std::size_t c = 0; c < params.size() + metric_keys.size(); ++c) h << "---|";
    h << "\n";
    md.Write(h.str());
  }

  // Aggregates of each combination's repetitions: summary_intervals.csv and a table after the runs.
  std::optional<CsvWriter> agg_csv;
  ScratchFile agg_md;
  if (combos > 0) {
    std::vector<std::string> agg_header;
    for (const auto& p : params) agg_header.push_back(p);
    for (const auto& k : metric_keys) {
      for (const char* col : {".n", ".mean", ".ci95_lo", ".ci95_hi"}) agg_header.push_back(k + col);
    }
    agg_csv.emplace((out / "summary_intervals.csv").string(), agg_header);
  }
  std::vector<std::vector<std::string>> combo_values;  // figure data (keep_figure_data only)
  std::vector<std::vector<Agg>> combo_agg;
  std::vector<std::vector<double>> samples(metric_keys.size());  // this combination's finite values
  std::vector<std::string> first_values;                         // its parameter values

  std::size_t ok = 0;
  ManifestRun run;
  std::size_t i = 0;
  for (; manifest.Next(&run); ++i) {
    std::string status = "missing";  // ok | failed | missing
    std::string error;
    std::vector<double> values(metric_keys.size(), std::nan(""));
    for (const auto& d : dirs) {
      const fs::path run_dir = fs::path(d) / "runs" / RunDirName(i);
      if (fs::exists(run_dir / kRunMarkerFile)) {
        // A run counts only if its files are the ones its run.json vouches for, of this sweep.
        RunManifest m;
        std::string why;
        if (!VerifyRunManifest(run_dir.string(), &m, &why)) {
          throw RunError("merge: " + run_dir.string() + ": " + why + "; rerun the sweep (it runs such runs again)");
        }
        if (m.sweep_manifest_hash != manifest_hash || m.seed != run.seed) {
          throw RunError("merge: " + run_dir.string() + " was run by a different sweep (scenario, set: or seed differ "
                         "from " + kManifestFile + ")");
        }
        status = "ok";
        values = ReadSummaryMetrics((run_dir / kFlatMetricsFile).string(), slots, metric_keys.size());
        break;
      }
      if (fs::exists(run_dir / kErrorFile)) {
        status = "failed";
        error = ReadTextFile((run_dir / kErrorFile).string());
        while (!error.empty() && error.back() == '\n') error.pop_back();
      }
    }

    std::vector<std::string> cells = {run.index_text, run.seed_text, status};
    eval::Json jrun;
    jrun["index"] = run.index;
    jrun["seed"] = run.seed;
    jrun["status"] = status;
    if (!error.empty()) jrun["error"] = error;
    std::string row = "| " + std::to_string(i) + " | " + status + " |";
    eval::Json jparams = eval::Json::object();
    for (std::size_t p = 0; p < params.size(); ++p) {
      if (params[p] != "seed") cells.push_back(run.values[p]);
      jparams[params[p]] = run.values[p];
      row += " " + run.values[p] + " |";
    }
    eval::Json jmetrics = eval::Json::object();
    for (std::size_t m = 0; m < metric_keys.size(); ++m) {
      const double value = values[m];
      cells.push_back(FormatDouble(value));
      jmetrics[metric_keys[m]] = value;
      char buf[32];
      std::snprintf(buf, sizeof(buf), "%.4g", value);
      row += " " + (std::isfinite(value) ? std::string(buf) : std::string("n/a")) + " |";
    }
    jrun["parameters"] = std::move(jparams);
    jrun["metrics"] = std::move(jmetrics);
    json.Append(jrun);
    md.Write(row + "\n");
    csv.TextRow(cells);
    ok += status == "ok";

    // The combination's repetitions are runs c * reps .. (c + 1) * reps - 1.
    const std::size_t c = i / reps;
    if (c >= combos) continue;  // a partial last combination (never written by ManifestYaml)
    if (i % reps == 0) {
      first_values = run.values;
      for (auto& s : samples) s.clear();
    }
    if (status == "ok") {
      for (std::size_t m = 0; m < metric_keys.size(); ++m) {
        if (std::isfinite(values[m])) samples[m].push_back(values[m]);
      }
    }
    if (i % reps != reps - 1) continue;
    std::vector<std::string> agg_cells = first_values;
    std::size_t ok_count = 0;
    std::vector<Agg> aggs(metric_keys.size());
    std::string agg_row = "|";
    for (const auto& v : first_values) agg_row += " " + v + " |";
    std::string metric_cells;
    for (std::size_t m = 0; m < metric_keys.size(); ++m) {
      const std::vector<double>& sample = samples[m];
      Agg& a = aggs[m];
      if (!sample.empty()) {
        double sum = 0.0;
        for (double v : sample) sum += v;
        a.mean = sum / static_cast<double>(sample.size());
        a.lo = *std::min_element(sample.begin(), sample.end());
        a.hi = *std::max_element(sample.begin(), sample.end());
      }
      const MeanInterval ci = ComputeMeanInterval(sample);
      ok_count = std::max(ok_count, sample.size());
      char buf[96];
      if (ci.n > 1) {
        std::snprintf(buf, sizeof(buf), "%.4g [%.4g, %.4g] (n %zu)", ci.mean, ci.lo, ci.hi, ci.n);
      } else if (ci.n == 1) {
        std::snprintf(buf, sizeof(buf), "%.4g (n 1, no interval)", ci.mean);
      } else {
        std::snprintf(buf, sizeof(buf), "n/a");
      }
      metric_cells += " " + std::string(buf) + " |";
      agg_cells.push_back(std::to_string(ci.n));
      for (double x : {ci.mean, ci.lo, ci.hi}) agg_cells.push_back(ci.n > 0 ? FormatDouble(x) : "nan");
    }
    agg_md.Write(agg_row + " " + std::to_string(ok_count) + " |" + metric_cells + "\n");
    agg_csv->TextRow(agg_cells);
    if (keep_figure_data) {
      combo_values.push_back(first_values);
      combo_agg.push_back(std::move(aggs));
    }
  }
  if (i != total) throw RunError("merge: " + dirs[0] + "/" + kManifestFile + " changed while it was read");
  json.Finish();

  if (combos > 0) {
    std::ostringstream h;
    h << "\n## Mean and 95 % interval over the " << reps << " repetitions of each combination\n\n"
      << "Each cell: mean [95 % Student interval of the mean] (n = runs with a value).\n\n|";
    for (const auto& p : params) h << " " << p << " |";
    h << " runs ok |";
    for (const auto& k : metric_keys) h << " " << k << " |";
    h << "\n|";
    for (std::size_t c = 0; c < params.size() + 1 + metric_keys.size(); ++c) h << "---|";
    h << "\n";
    md.Write(h.str());
    agg_md.CopyTo(&md);
    agg_csv->Commit();
    if (keep_figure_data) {
      const std::vector<std::string> written = WriteSweepFigures(params, metric_keys, combo_values, combo_agg, out);
      if (!written.empty()) {
        std::string line = "\nFigures:";
        for (const auto& w : written) line += " `figures/" + fs::path(w).filename().string() + "`";
        md.Write(line + "\n");
      }
    } else if (params.size() == 1 || params.size() == 2) {
      md.Write("\nFigures: none (" + std::to_string(combos) + " combinations; figures are drawn for at most " +
               std::to_string(kMaxFigureCombinations) + ")\n");
    }
  }
  csv.Commit();
  json_file.Commit();
  md.Commit();
  std::cout << "merged " << total << " runs (" << ok << " ok, " << (total - ok) << " failed or missing) into "
            << out_dir << "\n";
  return ok == total ? 0 : 1;
}

}  // namespace adt::bench
