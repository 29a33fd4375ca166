#include "test/hardening/synthetic_sweep.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "bench/pipeline.h"
#include "bench/run_dir.h"
#include "bench/sweep.h"
#include "core/csv.h"

namespace adt::test {

namespace fs = std::filesystem;

std::string WriteSyntheticSweep(const std::string& dir, const SyntheticSweepOptions& o) {
  fs::create_directories(dir);
  std::ofstream(fs::path(dir) / "base.yaml") << "name: b\nduration_sec: 2\noutput: {plots: false}\n";
  std::string values;
  for (std::size_t v = 0; v < o.values; ++v) values += (v ? ", " : "") + FormatDouble(1.0 + 0.5 * v);
  std::ofstream sweep_file(fs::path(dir) / "sweep.yaml");
  sweep_file << "name: synthetic\nbase: base.yaml\nseed: 3\nrepetitions: " << o.repetitions
             << "\nset: {duration_sec: 2}\nparameters:\n  - {key: route.speed_mps, values: [" << values << "]}\n";
  if (o.parameters == 2) sweep_file << "  - {key: label, values: [a, \"b, c\", \"d \\\"e\\\"\"]}\n";
  sweep_file.close();

  const bench::Sweep sweep = bench::LoadSweepFile((fs::path(dir) / "sweep.yaml").string());
  const fs::path out = fs::path(dir) / "out";
  fs::create_directories(out / "runs");
  const std::string manifest = bench::ManifestYaml(sweep);
  WriteFileAtomic((out / "sweep_manifest.yaml").string(), manifest);
  const std::string manifest_hash = bench::ContentHash(manifest);
  for (const auto& run : sweep.runs) {
    const std::size_t i = run.index;
    if (o.missing_every > 0 && i % o.missing_every == 5) continue;
    const fs::path run_dir = out / "runs" / bench::RunDirName(i);
    fs::create_directories(run_dir);
    if (o.failed_every > 0 && i % o.failed_every == 3) {
      WriteFileAtomic((run_dir / "error.txt").string(), "run 'b' failed: a reason, with \"quotes\"\n");
      continue;
    }
    CsvWriter csv((run_dir / bench::kFlatMetricsFile).string(), {"key", "value"});
    std::size_t row = 0;
    auto add = [&](const std::string& key) {
      // A smooth function of the run and the row; one summary value in 13 is NaN (no value).
      const double v = (i + 3 * row) % 13 == 0 && row < sweep.metrics.size()
                           ? std::nan("")
                           : 0.01 * (1.0 + std::sin(0.37 * static_cast<double>(i) + static_cast<double>(row)));
      csv.TextRow({key, FormatDouble(v)});
      ++row;
    };
    for (const auto& key : sweep.metrics) add(key);
    for (std::size_t k = 0; k < o.extra_metric_rows; ++k) add("truth.proposed.extra_" + std::to_string(k) + ".rms");
    csv.Commit();
    bench::RunManifest m;
    m.status = "complete";
    m.scenario = "b";
    m.scenario_hash = bench::ContentHash("scenario " + std::to_string(i));
    m.sweep_manifest_hash = manifest_hash;
    m.seed = run.seed;
    m.epochs = 20;
    m.simulated_sec = 2.0;
    m.files.push_back(bench::DigestFile(run_dir.string(), bench::kFlatMetricsFile));
    WriteFileAtomic((run_dir / bench::kRunMarkerFile).string(), bench::RunManifestJson(m));
  }
  return out.string();
}

}  // namespace adt::test
