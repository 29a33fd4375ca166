#!/usr/bin/env bash
# Cluster efficiency: the 64-run sweep scenarios/sweeps/cluster64.yaml locally with --jobs N and
# through a one-node Slurm (N one-CPU array tasks + merge job, tools/slurm_sweep.sh), on the same
# machine in one run. Prints both wall times and efficiency = local wall / Slurm wall (1.0 = no
# cost of going through the scheduler). Usage: tools/bench_slurm.sh [N, default nproc]
set -euo pipefail
cd "$(dirname "$0")/.."
tools/bootstrap.sh install slurm-wlm munge
N=${1:-$(nproc)}
BIN=${ADT_BUILD_DIR:-build}/apps/adtbench
SWEEP=scenarios/sweeps/cluster64.yaml
WORK=$(mktemp -d)
trap 'tools/slurm_local.sh down "$WORK/cluster" >/dev/null 2>&1 || true; rm -rf "$WORK"' EXIT
now() { date +%s%N; }
t0=$(now)
"$BIN" sweep "$SWEEP" --out "$WORK/local" --jobs "$N" --quiet
"$BIN" merge "$WORK/local" --out "$WORK/local/merged" >/dev/null
t1=$(now)
tools/slurm_local.sh up "$WORK/cluster" >/dev/null
eval "$(tools/slurm_local.sh env "$WORK/cluster")"
t2=$(now)
tools/slurm_sweep.sh "$SWEEP" --out "$WORK/slurm" --tasks "$N" --wait >/dev/null
t3=$(now)
cmp -s "$WORK/local/merged/summary.csv" "$WORK/slurm/merged/summary.csv" || { echo "bench_slurm: summaries differ" >&2; exit 1; }
awk -v l=$((t1 - t0)) -v s=$((t3 - t2)) -v n="$N" 'BEGIN {
  printf "cluster64: 64 runs, local --jobs %d %.1f s, Slurm %d tasks + merge %.1f s (submission to merged summary), efficiency %.2f (target >= 0.90)\n", n, l / 1e9, n, s / 1e9, l / s }'
