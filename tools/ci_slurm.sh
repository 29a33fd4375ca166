#!/usr/bin/env bash
# The cluster path end to end, as a user runs it: brings up a one-node Slurm cluster on loopback
# (tools/slurm_local.sh), runs the smoke sweep through tools/slurm_sweep.sh as a job array plus a
# merge job, requires the merged summary to be byte-identical to a local `--jobs 2` run, then runs
# a sweep whose last run physics forbids and requires the merge to name that task and carry the
# run's error. Stops the daemons on exit.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/bootstrap.sh install slurm-wlm munge
BIN=${ADT_BUILD_DIR:-build}/apps/adtbench
SWEEP=scenarios/sweeps/smoke.yaml
WORK=$(mktemp -d)
cleanup() {
  tools/slurm_local.sh down "$WORK/cluster" >/dev/null 2>&1 || true
  rm -rf "$WORK"
}
trap cleanup EXIT

tools/slurm_local.sh up "$WORK/cluster"
eval "$(tools/slurm_local.sh env "$WORK/cluster")"

fail() { echo "ci_slurm: $*" >&2; exit 1; }

# 1. The same sweep locally and through Slurm: byte-identical merged summaries.
"$BIN" sweep "$SWEEP" --out "$WORK/local" --jobs 2 --quiet
"$BIN" merge "$WORK/local" --out "$WORK/local/merged" >/dev/null
start=$(date +%s%N)
tools/slurm_sweep.sh "$SWEEP" --out "$WORK/slurm" --tasks 4 --wait >"$WORK/slurm.log" 2>&1 ||
  { cat "$WORK/slurm.log"; fail "the Slurm sweep failed"; }
elapsed=$(awk -v a="$start" -v b="$(date +%s%N)" 'BEGIN { printf "%.1f", (b - a) / 1e9 }')
for f in summary.csv summary.json summary.md; do
  cmp "$WORK/local/merged/$f" "$WORK/slurm/merged/$f" || fail "$f through Slurm differs from the local run"
done
echo "ci_slurm: smoke sweep through a 4-task array + merge job in ${elapsed} s; summaries identical to the local run"

# 2. One task fails (scenarios/sweeps/ci_failing.yaml: its last run stalls on a +30 % grade): the
# merge job must fail and name the task with its error.
FAILING=scenarios/sweeps/ci_failing.yaml
runs=$("$BIN" sweep "$FAILING" --count)
if tools/slurm_sweep.sh "$FAILING" --out "$WORK/failing" --tasks "$runs" --wait >"$WORK/failing.log" 2>&1; then
  cat "$WORK/failing.log"; fail "a sweep with a failing task was reported as a success"
fi
task=$((runs - 1))
grep -q "task $task of the array failed" "$WORK/failing.log" ||
  { cat "$WORK/failing.log"; fail "the merge did not name the failed task $task"; }
grep -q "cannot hold the commanded" "$WORK/failing/merged/summary.json" ||
  { cat "$WORK/failing.log"; fail "the merged summary does not carry the failed run's error"; }
ok=$(grep -c '"status": "ok"' "$WORK/failing/merged/summary.json" || true)
[ "$ok" -eq $((runs - 1)) ] || fail "expected $((runs - 1)) successful runs in the merged summary, found $ok"
echo "ci_slurm: the failing task $task was reported by the merge job, its run's error in the merged summary"
