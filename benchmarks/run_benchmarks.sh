#!/usr/bin/env bash
# Every benchmark of docs/PERFORMANCE.md in one go, printed as Markdown:
#   1. per-epoch solve time per method and back-end (estimator/solve_benchmark) next to the
#      hand-written 12x12 Gauss-Newton lower bound (benchmarks/gn_lower_bound);
#   2. physics steps/s (sim/truck/physics_benchmark); figure rendering (render/render_benchmark);
#   3. whole-pipeline real-time factor and peak RSS of `adtbench run` on the figure-8 for 1, 10 and
#      60 simulated minutes, without and with plots (/usr/bin/time -v);
#   4. sweep wall time with --jobs 1 and --jobs 2 (scenarios/sweeps/smoke.yaml) and the speed-up;
#   5. throughput against the targets (benchmarks/pipeline_benchmark): the 10-minute figure-8 and
#      the default haul road, per stage wall and CPU time, real-time factor / target (300x, 200x).
#
# Usage: benchmarks/run_benchmarks.sh [build_dir=build-hard] [out_dir=<build_dir>/benchmark-results]
#   ADT_BENCH_MINUTES="1 10 60"  run lengths of part 3
#   ADT_BENCH_PARTS="solve physics render pipeline sweep throughput"  which parts to run
# Wall-clock numbers: run on an otherwise idle machine; the header records the load average.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build-hard}
OUT=${2:-$BUILD/benchmark-results}
MINUTES=${ADT_BENCH_MINUTES:-"1 10 60"}
PARTS=${ADT_BENCH_PARTS:-"solve physics render pipeline sweep throughput"}
mkdir -p "$OUT"
BIN="$BUILD/apps/adtbench"
[ -x "$BIN" ] || { echo "run_benchmarks: $BIN missing (build the adtbench target first)" >&2; exit 1; }
if [ ! -x /usr/bin/time ]; then
  sudo=""; [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get install -y -q time
fi
has() { [[ " $PARTS " == *" $1 "* ]]; }

# The lower bound: built by the main tree if it includes benchmarks/, else standalone against it.
GN="$BUILD/benchmarks/gn_lower_bound"
if [ ! -x "$GN" ] && has solve; then
  cmake -S benchmarks -B "$BUILD/benchmarks-standalone" -G Ninja -DADT_BUILD_DIR="$(realpath "$BUILD")" > /dev/null
  cmake --build "$BUILD/benchmarks-standalone" > /dev/null
  GN="$BUILD/benchmarks-standalone/gn_lower_bound"
fi

echo "# adtbench benchmarks ($(date -u +%Y-%m-%dT%H:%MZ), $(git rev-parse --short HEAD))"
echo
echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores," \
  "$(free -g | awk '/Mem:/{print $2}') GB; load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
echo

if has solve; then
  echo "## Per-epoch solve (20000 synthetic epochs)"
  echo; echo '```'; "$BUILD/estimator/solve_benchmark" 20000; echo '```'; echo
  echo '```'; "$GN" 20000; echo '```'; echo
fi
if has physics; then
  echo "## Physics"; echo; echo '```'; "$BUILD/sim/truck/physics_benchmark"; echo '```'; echo
fi
if has render; then
  echo "## Rendering"; echo; echo '```'
  "$BUILD/render/render_benchmark" --benchmark_min_time=0.5 2>/dev/null | grep -v '^\*\*\*'
  echo '```'; echo
fi

# run_one <minutes> <plots yes|no>: prints one table row.
run_one() {
  local min=$1 plots=$2 dir="$OUT/run-${1}min-plots-$2" log="$OUT/run-${1}min-plots-$2.log"
  local flags=()
  [ "$plots" = no ] && flags+=(--no-plots)
  /usr/bin/time -v "$BIN" run scenarios/figure8.yaml --set duration_sec=$((min * 60)) --out "$dir" "${flags[@]}" \
    > "$log.stdout" 2> "$log"
  local line cpu rss
  line=$(grep '^epochs ' "$log.stdout")
  # user + system CPU seconds: unlike wall time, robust against other load on the machine.
  cpu=$(awk -F': ' '/User time|System time/{s += $2} END {print s}' "$log")
  rss=$(grep 'Maximum resident set size' "$log" | awk '{print $NF}')
  # "epochs N, wall T s (Fx real time: simulate a s, gnss b s, estimate c s, write d s, plots e s)"
  echo "$line" | sed -E 's/[(),:]/ /g' | awk -v m="$min" -v p="$plots" -v rss="$rss" -v cpu="$cpu" '{
    printf "| %d min | %s | %s | %.1f | %.1f | %.2f | %.0f | %s | %s | %s | %s | %s | %.1f |\n",
      m, p, $2, $4, $6, cpu, m * 60 / cpu, $10, $13, $16, $19, $22, rss / 1024 }'
}

if has pipeline; then
  echo "## Pipeline: adtbench run scenarios/figure8.yaml --set duration_sec=<60 x min> [--no-plots]"
  echo
  echo "| run | plots | epochs | wall s | x real time (wall) | CPU s | x real time (CPU) | simulate s | gnss s | estimate s | write s | plots s | peak RSS MB |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|"
  for m in $MINUTES; do run_one "$m" no; done
  for m in $MINUTES; do run_one "$m" yes; done
  echo
fi

if has sweep; then
  echo "## Sweep: adtbench sweep scenarios/sweeps/smoke.yaml (8 runs of 20 s)"
  echo
  echo "| jobs | wall s |"
  echo "|---|---|"
  declare -A wall
  for j in 1 2; do
    rm -rf "$OUT/sweep-j$j"
    local_start=$(date +%s.%N)
    "$BIN" sweep scenarios/sweeps/smoke.yaml --jobs $j -q --out "$OUT/sweep-j$j"
    wall[$j]=$(echo "$(date +%s.%N) - $local_start" | bc -l)
    printf "| %d | %.2f |\n" "$j" "${wall[$j]}"
    # The speed-up needs two free cores; record how busy the machine was.
    echo "(load average after --jobs $j: $(cut -d' ' -f1-3 /proc/loadavg))" >&2
  done
  printf "\nspeed-up 1 -> 2 jobs: %.2fx\n" "$(echo "${wall[1]} / ${wall[2]}" | bc -l)"
fi

if has throughput; then
  PB="$BUILD/benchmarks/pipeline_benchmark"
  if [ -x "$PB" ]; then
    echo; "$PB" --repeat 3 | sed -e 's/^## /### /' -e 's/^# /## /'
  else
    echo "run_benchmarks: $PB missing (build the pipeline_benchmark target); throughput skipped" >&2
  fi
fi
