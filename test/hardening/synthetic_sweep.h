// A sweep output directory written without running anything: the real manifest of a real sweep
// file, and per run a metrics.csv plus the run.json that vouches for it (or an error.txt, or
// nothing), so `merge` can be tested and measured on many runs in seconds. Deterministic: the same
// options give the same bytes, so a merge of it can be compared with a recorded result.
#pragma once

#include <cstddef>
#include <string>

namespace adt::test {

struct SyntheticSweepOptions {
  int parameters = 1;               // 1: one numeric parameter (line figures); 2: a grid (heat maps)
  std::size_t values = 5;           // values of the first parameter (the second has 3)
  int repetitions = 3;
  std::size_t failed_every = 7;     // run i failed if i % failed_every == 3 (0: none)
  std::size_t missing_every = 11;   // run i missing if i % missing_every == 5 (0: none)
  std::size_t extra_metric_rows = 60;  // rows in metrics.csv beyond the summary's (a real run has ~300)
};

// Writes `<dir>/sweep.yaml`, `<dir>/base.yaml` and the sweep output `<dir>/out`; returns the latter.
std::string WriteSyntheticSweep(const std::string& dir, const SyntheticSweepOptions& options);

}  // namespace adt::test
