#!/usr/bin/env bash
# Runs a sweep on a Slurm cluster: one job-array task per shard (`adtbench sweep --shard auto`)
# and a merge job that starts when every task has ended, however it ended, so that failures
# reach the merged summary with the failed task's error instead of cancelling the merge.
#
#   tools/slurm_sweep.sh SWEEP.yaml --out DIR [--tasks N] [--cpus-per-task C] [--partition P]
#                        [--array-limit K] [--time T] [--bin PATH] [--wait]
#
# Writes DIR/slurm/{task.sbatch,merge.sbatch}, submits them, prints "array job A, merge job M".
# The sweep's runs go to DIR/sweep (shared by every task), the merged summary to DIR/merged.
# Task i logs to DIR/slurm/task-i.{out,err} and leaves its exit status in DIR/slurm/task-i.status;
# the merge writes DIR/merged/summary.{csv,json,md}, prints every failed task with the end of its
# error log, and fails when a run failed or is missing. With --wait the script follows the merge
# job to its end and exits with its status (0 only if every run of the sweep succeeded).
set -euo pipefail

usage() {
  sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
}
die() { echo "slurm_sweep: $*" >&2; exit 2; }

sweep="" out="" tasks=4 cpus=1 partition="" array_limit="" time_limit="" wait=0
bin=""
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out=${2:?}; shift 2 ;;
    --tasks) tasks=${2:?}; shift 2 ;;
    --cpus-per-task) cpus=${2:?}; shift 2 ;;
    --partition) partition=${2:?}; shift 2 ;;
    --array-limit) array_limit=${2:?}; shift 2 ;;
    --time) time_limit=${2:?}; shift 2 ;;
    --bin) bin=${2:?}; shift 2 ;;
    --wait) wait=1; shift ;;
    -h|--help) usage ;;
    -*) die "unknown option $1 (see --help)" ;;
    *) [ -z "$sweep" ] || die "one sweep file only (got '$sweep' and '$1')"; sweep=$1; shift ;;
  esac
done
[ -n "$sweep" ] || usage
[ -n "$out" ] || die "--out DIR is required"
[ -f "$sweep" ] || die "$sweep: no such sweep file"
[[ "$tasks" =~ ^[1-9][0-9]*$ ]] || die "--tasks must be a positive integer, got '$tasks'"
[[ "$cpus" =~ ^[1-9][0-9]*$ ]] || die "--cpus-per-task must be a positive integer, got '$cpus'"
[ -z "$array_limit" ] || [[ "$array_limit" =~ ^[1-9][0-9]*$ ]] || die "--array-limit must be a positive integer"
command -v sbatch >/dev/null || die "sbatch not found: is this a Slurm login node (Debian: slurm-client)?"

top=$(cd "$(dirname "$0")/.." && pwd)
[ -n "$bin" ] || bin="$top/${ADT_BUILD_DIR:-build}/apps/adtbench"
[ -x "$bin" ] || die "$bin: adtbench not built (tools/bootstrap.sh setup)"
sweep=$(cd "$(dirname "$sweep")" && pwd)/$(basename "$sweep")
runs=$("$bin" sweep "$sweep" --count) || die "$sweep: the sweep does not load (see above)"
[ "$tasks" -le "$runs" ] || tasks=$runs
mkdir -p "$out/slurm"
out=$(cd "$out" && pwd)
log="$out/slurm"
runs_dir="$out/sweep"  # the sweep's own directory: adtbench refuses one holding files it did not write

array="0-$((tasks - 1))"
[ -z "$array_limit" ] || array="$array%$array_limit"
opts=()
[ -z "$partition" ] || opts+=(--partition="$partition")
[ -z "$time_limit" ] || opts+=(--time="$time_limit")

cat > "$log/task.sbatch" <<EOF
#!/usr/bin/env bash
#SBATCH --job-name=adt-sweep
#SBATCH --array=$array
#SBATCH --cpus-per-task=$cpus
#SBATCH --output=$log/task-%a.out
#SBATCH --error=$log/task-%a.err
# One shard of $sweep ($runs runs in $tasks shards); the shard comes from SLURM_ARRAY_TASK_ID.
status=0
"$bin" sweep "$sweep" --out "$runs_dir" --shard auto --jobs "\${SLURM_CPUS_PER_TASK:-1}" --quiet || status=\$?
echo "\$status" > "$log/task-\${SLURM_ARRAY_TASK_ID}.status"
exit "\$status"
EOF

cat > "$log/merge.sbatch" <<EOF
#!/usr/bin/env bash
#SBATCH --job-name=adt-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=$log/merge.out
#SBATCH --error=$log/merge.err
# Merges every shard of $sweep; reports the tasks that failed with the end of their error log.
failed=0
for i in \$(seq 0 $((tasks - 1))); do
  status=\$(cat "$log/task-\$i.status" 2>/dev/null || echo "none (the task did not finish)")
  if [ "\$status" != 0 ]; then
    failed=\$((failed + 1))
    echo "task \$i of the array failed with exit status \$status; its error log ($log/task-\$i.err) ends:"
    tail -n 5 "$log/task-\$i.err" 2>/dev/null | sed 's/^/  /'
  fi
done
status=0
"$bin" merge "$runs_dir" --out "$out/merged" || status=\$?
if [ "\$failed" -gt 0 ] && [ "\$status" -eq 0 ]; then status=1; fi
echo "merge: \$failed of $tasks tasks failed; merged summary in $out/merged"
exit "\$status"
EOF

array_id=$(sbatch --parsable "${opts[@]}" "$log/task.sbatch") || die "sbatch refused the task array"
array_id=${array_id%%;*}
merge_id=$(sbatch --parsable "${opts[@]}" --dependency="afterany:$array_id" --kill-on-invalid-dep=yes \
  "$log/merge.sbatch") || die "sbatch refused the merge job"
merge_id=${merge_id%%;*}
echo "slurm_sweep: $runs runs in $tasks tasks: array job $array_id, merge job $merge_id (logs in $log)"
[ "$wait" -eq 1 ] || exit 0

# sbatch --wait reports 0 for a merge cancelled by its dependency and polls slowly: follow the
# merge job's own state instead.
while :; do
  state=$(scontrol show job "$merge_id" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | head -n 1)
  case "$state" in
    COMPLETED|FAILED|CANCELLED|TIMEOUT|NODE_FAIL|OUT_OF_MEMORY|PREEMPTED|BOOT_FAIL|DEADLINE) break ;;
    "") echo "slurm_sweep: merge job $merge_id is no longer known to Slurm" >&2; exit 1 ;;
  esac
  sleep 0.5
done
cat "$log/merge.out" 2>/dev/null || true
echo "slurm_sweep: merge job $merge_id $state"
[ "$state" = COMPLETED ]
