// Scenario sweeps: a base scenario, parameters varied by YAML key path, repetitions (seeds) per
// combination, expanded into a fixed list of runs "run i of N" that can be split across local
// processes, shards, Slurm job arrays, Kubernetes Indexed Jobs or CI matrices, and merged back.
//
// Sweep file (see docs/SWEEPS.md):
//   name: clas_shared_fraction
//   base: ../figure8.yaml          # relative to the sweep file
//   seed: 100                      # base seed; run i's seed = hash(seed, i)
//   repetitions: 3                 # runs per combination (innermost)
//   set: {duration_sec: 120, output.plots: false}   # applied to every run
//   parameters:                    # Cartesian product, first parameter varies slowest
//     - {key: gnss.clas.shared_fraction, values: [0.0, 0.5, 0.9]}
//     - {key: route.speed_mps, range: {start: 1.0, stop: 5.0, step: 2.0}}
//     - {key: gnss.clas.white_sigma_m, draw: {distribution: uniform, min: 0.001, max: 0.01, count: 4, seed: 3}}
//   metrics: [truth.proposed.heading_deg.rms]       # summary columns (default: a standard set)
//
// Expansion order: index i = combination * repetitions + repetition, combinations in row-major
// order of the parameter list. A run's seed depends only on the base seed and i, never on the
// shard or the number of jobs, so any split gives the same results.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace adt::bench {

struct SweepParameter {
  std::string key;                  // YAML key path in the scenario
  std::vector<std::string> values;  // YAML text of each value, after expansion of ranges/draws
};

struct SweepRun {
  std::size_t index = 0;
  std::uint64_t seed = 0;
  std::vector<std::pair<std::string, std::string>> assignments;  // key, YAML value text
};

struct Sweep {
  std::string file;       // the sweep file as given
  std::string name;
  std::string base_path;  // resolved against the sweep file's directory
  std::string base_hash;  // of the base scenario's text (in the manifest: shards must agree)
  std::uint64_t seed = 1;
  int repetitions = 1;
  std::vector<std::string> fixed;  // "key=value" overrides for every run
  std::vector<SweepParameter> parameters;
  std::vector<std::string> metrics;  // summary metric keys (FlattenMetrics names)
  std::vector<SweepRun> runs;        // the expansion
};

// Loads a sweep file and expands it. Strict like scenario files: InputError naming file/line/key.
Sweep LoadSweepFile(const std::string& path);
// Everything a run would reject, before the first run starts: every parameter combination loads
// and builds (ValidateScenario), parameters do not repeat `set:` keys or the per-run seed/name,
// and every summary metric is a key the runs produce. InputError naming the sweep file. With
// bytes_per_combination, the estimated output size of one run of each combination
// (EstimatedOutputBytes), in the order of the runs.
void CheckSweep(const Sweep& sweep, std::vector<std::uint64_t>* bytes_per_combination = nullptr);
// The seed of run i.
std::uint64_t SweepRunSeed(std::uint64_t base_seed, std::size_t index);
// The overrides that turn the base scenario into run i ("key=value" strings, seed and name included).
std::vector<std::string> RunOverrides(const Sweep& sweep, const SweepRun& run);
// The text of sweep_manifest.yaml: the expansion, one run per line (`  - {index: i, seed: s,
// values: [...]}`), identical in every shard of the same sweep.
std::string ManifestYaml(const Sweep& sweep);
// Directory name of run i: "run-000042".
std::string RunDirName(std::size_t index);

// A subset of the runs: shard k of n (0-based), round-robin (run i belongs to shard i mod n).
struct Shard {
  std::size_t index = 0;
  std::size_t count = 1;
};
// Parses "k/N" (0-based k) or "auto" (scheduler environment: SLURM_ARRAY_TASK_ID with
// SLURM_ARRAY_TASK_COUNT, JOB_COMPLETION_INDEX with ADT_SHARD_COUNT, CI_NODE_INDEX (1-based) with
// CI_NODE_TOTAL, GTEST_SHARD_INDEX with GTEST_TOTAL_SHARDS). Throws InputError.
Shard ParseShard(const std::string& text);

struct SweepArgs {
  std::string sweep_file;
  std::string out_dir;
  int jobs = 1;
  bool count_only = false;
  std::vector<std::size_t> indices;  // --index (repeatable); empty: all of the shard
  std::string shard;                 // --shard k/N | auto; empty: 0/1
  bool quiet = false;
};

struct SweepOutcome {
  std::size_t selected = 0;   // runs this invocation was responsible for
  std::size_t skipped = 0;    // already finished with the same resolved scenario
  std::size_t succeeded = 0;  // finished now
  std::size_t failed = 0;     // recorded with their error
  bool interrupted = false;
};

// Runs the selected runs (each in its own child process, `jobs` at a time). Returns exit code
// semantics through the outcome: failures are recorded in runs/<dir>/error.txt.
SweepOutcome RunSweep(const SweepArgs& args, const std::atomic<bool>* cancel);
int CommandSweep(const SweepArgs& args, const std::atomic<bool>* cancel);

// Merges the results of one or more sweep output directories (shards) into out_dir:
// summary.csv, summary.json, summary.md (+ sweep figures when available). Streams the runs: memory
// does not grow with their number (figures are drawn for at most 10000 combinations).
int CommandMerge(const std::vector<std::string>& dirs, const std::string& out_dir);

}  // namespace adt::bench
