#!/usr/bin/env bash
# Sensitivity table of the regression suite: injects plausible changes through `--set` and records
# the verdict of each tier. Writes docs/REGRESSION.md (or $OUT).
#   tools/regress_sensitivity.sh [SEEDS]        # seeds per case for the statistical tier (default 6)
# The reference golden is written first into a scratch directory with the same seeds, so the table
# measures the suite exactly as CI runs it (paired seeds), only with SEEDS instead of the suite's.
set -euo pipefail
cd "$(dirname "$0")/.."
SEEDS=${1:-6}
BIN=${ADTBENCH:-build/apps/adtbench}
SUITE=scenarios/regress/default.yaml
OUT=${OUT:-docs/REGRESSION.md}
WORK=$(mktemp -d /tmp/adt-sensitivity.XXXXXX)
trap 'rm -rf "$WORK"' EXIT
GOLDEN="$WORK/golden.yaml"
run() {  # name, expected statistical verdict (pass|fail), args...
  local name=$1 expect=$2; shift 2
  local log="$WORK/$name.log"
  set +e
  "$BIN" regress "$SUITE" --golden "$GOLDEN" --seeds "$SEEDS" --out "$WORK/runs" -j2 "$@" >"$log" 2>&1
  local rc=$?
  set -e
  local exact stat
  exact=$(grep -m1 '^tier exact:' "$log" | sed 's/^tier exact: //' || true)
  stat=$(grep -m1 '^tier statistical:' "$log" | sed 's/^tier statistical: //' || true)
  local got=pass met=met
  case "$stat" in *failing*|"") got=fail ;; esac
  [ "$got" = "$expect" ] || met=MISSED
  echo "| $name | \`$*\` | ${exact:-n/a} | ${stat:-n/a} | $rc | must $expect: $met |" >>"$WORK/table.md"
  echo "$name: rc $rc; exact ${exact:-n/a}; statistical ${stat:-n/a}" >&2
}
"$BIN" regress "$SUITE" --golden "$GOLDEN" --seeds "$SEEDS" --out "$WORK/runs" -j2 --update-golden --yes >"$WORK/golden.log" 2>&1
run "unchanged (same build, same seeds)" pass
run "seed-only" pass --seed-offset 1000
run "MB noise x1.15" fail --set gnss.moving_base.fixed_sigma_h_m=0.002887 --set gnss.moving_base.fixed_sigma_v_m=0.007935
run "MB noise x1.3" fail --set gnss.moving_base.fixed_sigma_h_m=0.003263 --set gnss.moving_base.fixed_sigma_v_m=0.00897
run "MB noise x2" fail --set gnss.moving_base.fixed_sigma_h_m=0.00502 --set gnss.moving_base.fixed_sigma_v_m=0.0138
run "CLAS shared fraction 0.9" fail --set gnss.clas.shared_fraction=0.9
run "Huber off" fail --set "estimator.methods[*].clas_loss=none"
run "length factor off" fail --set "estimator.methods[*].use_baseline_length=false"
run "loop closure off" fail --set "estimator.methods[*].check_loop_closure=false"
run "fault search off" fail --set "estimator.methods[*].fault_search=false"
run "CLAS re-fix 13 -> 20 s" fail --set gnss.clas.status.refix_short_outage_sec=20
run "MB reported sigma x0.3" fail --set gnss.moving_base.reported_cov_scale_fix=0.3
run "physics step 5 -> 10 ms (no-op)" pass --set truck.physics.step_sec=0.01
run "Ceres back-end (no-op)" pass --set estimator.solver=ceres
{
  echo "# Regression sensitivity"
  echo
  echo "Produced by \`tools/regress_sensitivity.sh $SEEDS\` ($(date -u +%Y-%m-%d), commit $(git rev-parse --short HEAD)):"
  echo "each change is injected into every case of \`$SUITE\` with \`--set\` and the suite is run"
  echo "against a golden written by the same build with the same $SEEDS seeds per case (CI uses the suite's"
  echo "\`seeds\`). Columns: criteria passing per tier (the statistical tier is every band, every hard"
  echo "bound on every seed and every ablation; the exact tier the output hashes of each case's reference"
  echo "seed), and the exit code (0 pass, 1 a criterion failed, 3 a run erred)."
  echo
  echo "| change | injected with | exact tier | statistical tier | exit | acceptance (statistical tier) |"
  echo "|---|---|---|---|---|---|"
  cat "$WORK/table.md"
  echo
  echo "Acceptance: the unchanged build, the seed-only change and the two numerical no-ops must pass the"
  echo "statistical tier; every injected degradation must fail it. Misses: $(grep -c MISSED "$WORK/table.md" || true)."
  echo "The exact tier fails every change that alters an output, by design (loop closure changes only the"
  echo "cases that run a method with that check). How each tier tests is printed in every verdict line of"
  echo "\`adtbench regress\`."
} >"$OUT"
echo "wrote $OUT" >&2
