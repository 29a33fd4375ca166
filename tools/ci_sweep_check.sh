#!/usr/bin/env bash
# Runs the smoke sweep unsplit (2 jobs) and split in two shards (1 job each), merges both and
# requires byte-identical summaries: a run's numbers must not depend on how a sweep is split.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${ADT_BUILD_DIR:-build}/apps/adtbench
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
"$BIN" sweep scenarios/sweeps/smoke.yaml --out "$OUT/unsplit" --jobs 2 --quiet
"$BIN" sweep scenarios/sweeps/smoke.yaml --out "$OUT/shards" --shard 0/2 --quiet
"$BIN" sweep scenarios/sweeps/smoke.yaml --out "$OUT/shards" --shard 1/2 --quiet
"$BIN" merge "$OUT/unsplit" --out "$OUT/merged_unsplit"
"$BIN" merge "$OUT/shards" --out "$OUT/merged_shards"
cmp "$OUT/merged_unsplit/summary.csv" "$OUT/merged_shards/summary.csv"
cmp "$OUT/merged_unsplit/summary.json" "$OUT/merged_shards/summary.json"
echo "sweep split check: $(($(wc -l < "$OUT/merged_unsplit/summary.csv") - 1)) runs, shards merge to the unsplit result"
