// Regression suites in two tiers, each fit for its noise model, reported as JUnit XML (one
// testcase per criterion) and a Markdown verdict table.
//
// * Exact tier: each case once at its reference seed with every output; the hash of every output
//   file (and of the flat metrics) is held against the golden. Any difference fails and names the
//   first differing file, its first differing block of lines, and the first differing metric. It
//   proves that a refactor changes nothing; the hashes are updated deliberately.
// * Statistical tier: each banded metric over N seeds (no CSV written), compared with the golden
//   distribution by a one-sided test with a tolerance margin (non-inferiority): the case fails when
//   the lower (1 - alpha_k) confidence bound of "new minus golden" in the worse direction exceeds
//   max(abs_tol, rel_tol * |golden mean|). On the golden's own seeds the test is a paired t test
//   (common random numbers); on other seeds Welch's. alpha_k = alpha / (banded criteria of the
//   suite) (Bonferroni: a seed-only change fails the whole suite with probability <= alpha). The
//   verdict prints the band, the test and its power against a `detect` (default 10 %) worse mean,
//   computed from the golden's seed spread as if unpaired (a lower bound: pairing only adds power).
//   Hard bounds (max/min) hold on every seed; ablation criteria rerun the reference seed with a
//   change and require the metric to move by at least min_change.
//
// Suite file (docs/SWEEPS.md, "Regression"):
//   name: default
//   golden: ../../results/golden/default.yaml   # relative to the suite file
//   seeds: 16                                   # statistical tier: seeds per case (seed, seed+1, ...)
//   alpha: 0.01                                 # suite false-alarm probability of the statistical tier
//   detect: 0.10                                # relative change the printed power refers to
//   cases:
//     - name: figure8
//       scenario: ../figure8.yaml
//       set: {seed: 1}
//       checks:
//         - {metric: truth.proposed.heading_deg.rms, golden: {rel_tol: 0.03}}         # statistical band
//         - {metric: truth.proposed.heading_nees.mean, golden: {rel_tol: 0.1}, worse: both}
//         - {metric: truth.proposed.heading_deg.rms, max: 0.15}                       # every seed
//         - {metric: faults.proposed_robust.detected_pct, ablation: {set: {estimator.methods[proposed_robust].chi2_gate: false}},
//            min_change: 50, what: "the gate is what detects it"}
//       expect:
//         - {metric: ref.proposed.heading_deg.rms, max: 0.05, what: "paper's procedure"}
//
// Override paths may select estimation methods by name: `estimator.methods[proposed].clas_loss=none`
// or every method: `estimator.methods[*].use_baseline_length=false`.
//
// Golden file: per case the seeds, per banded metric the value of every seed (and the tolerances
// it was written with, for the record: the suite's tolerances are the ones used), and the exact
// tier's file hashes. Updates: `--update-golden` prints the differences and writes nothing;
// `--update-golden --yes` writes them, and refuses while any hard bound fails or any case errs.
// Cases of the golden that are not in the suite are kept and listed (removed only with --prune,
// and listed). `--dry-run` shows the differences and writes nothing at all (runs go to a
// temporary directory).
//
// Each run executes in its own process: a crash or a blow-up is an error testcase of its case,
// and the other cases still run. Exit codes: 0 pass, 1 a criterion failed (or an update was
// refused), 2 bad input (the suite is validated before any run: unknown keys, unknown metrics,
// duplicate criteria), 3 a case run erred.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "bench/scenario.h"

namespace adt::bench {

struct RegressArgs {
  std::string suite_file;
  std::string out_dir = "results/regress";
  std::string junit_path;        // default <out_dir>/junit.xml
  std::string golden_path;       // default: the suite's `golden`
  std::string tier = "all";      // all | exact | statistical
  int seeds = 0;                 // statistical tier seeds per case; 0 = the suite's
  std::uint64_t seed_offset = 0; // added to every seed (a seed-only change)
  std::vector<std::string> overrides;  // key=value applied to every case (sensitivity checks)
  bool update_golden = false;
  bool yes = false;      // with update_golden: write the golden
  bool dry_run = false;  // show what an update would change; write nothing
  bool prune = false;    // with update_golden: drop golden cases that are not in the suite (listed)
  bool keep_outputs = false;  // keep the exact tier's CSV files (deleted after hashing otherwise)
  int jobs = 1;
  // Called in each run's child process before the run (tests inject crashes and blow-ups here).
  std::function<void(const std::string& case_name)> before_run_for_test;
};

int CommandRegress(const RegressArgs& args, const std::atomic<bool>* cancel);

// Applies "key.path=value" overrides to a scenario file, where a path may select estimation
// methods by name (`estimator.methods[name].key`, `[*]` for all). Throws InputError.
Scenario LoadScenarioWithMethodOverrides(const std::string& path, const std::vector<std::string>& overrides);

}  // namespace adt::bench
