// Regression suites: a set of scenario runs whose metrics are held against committed golden bands
// (results/golden/), explicit bounds, and expected outcomes, reported as JUnit XML (one testcase
// per criterion, with actual and expected values) and a Markdown verdict table.
//
// Suite file (docs/SWEEPS.md, "Regression"):
//   name: default
//   golden: ../../results/golden/default.yaml   # relative to the suite file
//   cases:
//     - name: figure8_seed1
//       scenario: ../figure8.yaml
//       set: {seed: 1, duration_sec: 300}
//       checks:
//         - {metric: truth.proposed.heading_deg.rms, golden: {rel_tol: 0.3, abs_tol: 0.002}}
//         - {metric: truth.proposed.heading_deg.rms, max: 0.05}
//       expect:                                # expected outcomes: the case fails without them
//         - {metric: truth.proposed.heading_deg.availability_pct, min: 99, what: "heading always available"}
//
// Golden file: per case, per metric {value, rel_tol, abs_tol}; a golden check passes when
// |actual - value| <= max(abs_tol, rel_tol * |value|). `--update-golden` rewrites the values from
// this run (keeping the tolerances) and prints the differences. `--bit-exact` reruns every case
// and compares the output files byte for byte (the same-build determinism tier).
#pragma once

#include <atomic>
#include <string>

namespace adt::bench {

struct RegressArgs {
  std::string suite_file;
  std::string out_dir = "results/regress";
  std::string junit_path;  // default <out_dir>/junit.xml
  bool update_golden = false;
  bool bit_exact = false;
  int jobs = 1;
};

int CommandRegress(const RegressArgs& args, const std::atomic<bool>* cancel);

}  // namespace adt::bench
