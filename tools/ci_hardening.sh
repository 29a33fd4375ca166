#!/usr/bin/env bash
# CI hardening step: the whole test suite under AddressSanitizer + UndefinedBehavior-
# Sanitizer in its own tree, then every libFuzzer target (clang) for a bounded time on the
# committed seed corpus. Fails on any test failure, sanitizer report or fuzzer finding.
#
#   tools/ci_hardening.sh            both steps in ONE clang tree (what .ci/run calls)
#   tools/ci_hardening.sh asan       only the sanitizer test run
#   tools/ci_hardening.sh fuzz       only the fuzzers
# One clang tree serves both (ASan+UBSan everywhere, -fsanitize=fuzzer-no-link for coverage; the
# tests link gtest_main, the fuzzers libFuzzer): a second full build would not fit CI's budget.
# Environment: ADT_HARDENING_DIR (build-hardening), ADT_FUZZ_SECONDS (60 per target), ADT_JOBS (nproc).
# Idempotent: installs clang only when missing, builds incrementally.
# A finding leaves its input in <fuzz dir>/findings/<target>/crash-*: replay it with
#   <fuzz dir>/fuzz/<target> <that file>
set -euo pipefail
cd "$(dirname "$0")/.."

ASAN_DIR=${ADT_HARDENING_DIR:-build-hardening}
FUZZ_DIR=$ASAN_DIR
FUZZ_SECONDS=${ADT_FUZZ_SECONDS:-60}
JOBS=${ADT_JOBS:-$(nproc)}
FUZZERS=(scenario_fuzzer override_fuzzer sweep_fuzzer gnss_csv_fuzzer rtklib_pos_fuzzer nmea_fuzzer ubx_fuzzer)

# halt_on_error + abort: a report is a failure, never a warning in a log nobody reads.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# Process-lifetime caches of system libraries (fontconfig's pattern cache behind cairo's font
# lookup, OSMesa's per-context state) are reported as leaks at exit; they are not ours and bounded
# (< 2 kB per process). Everything else still fails.
LSAN_SUPP=$(mktemp /tmp/adt-lsan-XXXXXX.supp)
trap 'rm -f "$LSAN_SUPP"' EXIT
printf 'leak:libfontconfig.so\nleak:libOSMesa.so\n' > "$LSAN_SUPP"
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$LSAN_SUPP:print_suppressions=0}

install_clang() { tools/bootstrap.sh install clang libclang-rt-14-dev; }
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD}
export CCACHE_NOHASHDIR=${CCACHE_NOHASHDIR:-1}  # -g objects shared across checkouts

configure() {
  install_clang
  if [ ! -f "$ASAN_DIR/CMakeCache.txt" ]; then
    # Through ccache where installed (CCACHE_BASEDIR: paths relative to the checkout).
    local launcher=()
    command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
    CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD} CC=clang CXX=clang++ cmake -S . -B "$ASAN_DIR" -G Ninja \
      -DCMAKE_BUILD_TYPE=RelWithDebInfo "${launcher[@]}" \
      -DADT_SANITIZE=ON -DADT_BUILD_FUZZERS=ON -DADT_BUILD_BENCHMARKS=OFF \
      -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link"
  fi
}

step_asan() {
  configure
  echo "== ci_hardening: ASan+UBSan build in $ASAN_DIR"
  cmake --build "$ASAN_DIR" -j "$JOBS"
  echo "== ci_hardening: ctest under ASan+UBSan"
  # Long statistical and physics-matrix tests (conformance cells, emulator calibration, layout
  # runs: 15 of 25 CPU minutes under ASan) run in the Release suite; their code paths are the
  # pipeline's, which the end-to-end tests here still cover under the sanitizers.
  ctest --test-dir "$ASAN_DIR" --output-on-failure -j "$JOBS" -LE slow --timeout 600 \
    -E '^(Sampled/ConformanceCell\.|GnssCalibrationTest\.|AntennaLayoutRuns\.|GnssEmulatorTest\.EachErrorProcessHasItsSigmaAndTau)'
  # The end-to-end absurd-value walk is labelled slow for the Release suite; here it is the point.
  ctest --test-dir "$ASAN_DIR" --output-on-failure -L slow -R '^AbsurdScenario\.' --timeout 1200
}

step_fuzz() {
  configure
  echo "== ci_hardening: fuzzers (clang, ASan+UBSan, libFuzzer) in $FUZZ_DIR"
  cmake --build "$FUZZ_DIR" -j "$JOBS" --target "${FUZZERS[@]}"
  local failed=()
  for f in "${FUZZERS[@]}"; do
    local name=${f%_fuzzer}
    # Absolute paths: the fuzzer runs inside the build directory.
    local root
    root=$(pwd)
    local work="$root/$FUZZ_DIR/corpus-work/$name" findings="$root/$FUZZ_DIR/findings/$f"
    mkdir -p "$work" "$findings"
    # New inputs go to the work corpus; the committed seeds and regressions are read only.
    local seeds=("fuzz/corpus/$name")
    [ -d "fuzz/regressions/$name" ] && seeds+=("fuzz/regressions/$name")
    echo "-- $f for ${FUZZ_SECONDS}s"
    # A unit takes milliseconds (a scenario load checks the modules' options without building the
    # truck's ODE world); 10 s leaves room for a loaded machine, and a slower unit is a finding.
    if ! (cd "$FUZZ_DIR" && "fuzz/$f" -max_total_time="$FUZZ_SECONDS" -timeout=10 -rss_limit_mb=2048 \
          -malloc_limit_mb=2048 -max_len=8192 -print_final_stats=1 -artifact_prefix="$findings/" \
          "$work" "${seeds[@]/#/$root/}") > "$findings/log.txt" 2>&1; then
      failed+=("$f")
      tail -n 40 "$findings/log.txt"
    else
      grep -E '^(stat::number_of_executed_units|stat::new_units_added|#[0-9]+ *DONE)' "$findings/log.txt" || true
    fi
  done
  if [ ${#failed[@]} -gt 0 ]; then
    echo "ci_hardening: fuzzer findings in ${failed[*]} (inputs in $FUZZ_DIR/findings/)" >&2
    return 1
  fi
}

case "${1:-all}" in
  asan) step_asan ;;
  fuzz) step_fuzz ;;
  all) step_asan; step_fuzz ;;
  *) echo "usage: tools/ci_hardening.sh [all|asan|fuzz]" >&2; exit 2 ;;
esac
echo "ci_hardening: ok"
