#!/usr/bin/env bash
# The two other renderer builds of CI: an EGL tree (surfaceless, no OSMesa in the link) whose
# render tests must draw the golden 3-D scene within tolerance, and an `off` tree (no GL at all)
# that must build the tool, pass the figure and pipeline tests and complete a run. Objects are shared with the main tree
# through ccache where it is installed, so each costs little more than its render library.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/bootstrap.sh install libegl-dev libopengl-dev libegl-mesa0
JOBS=${ADT_JOBS:-$(nproc)}

tools/bootstrap.sh configure build-egl -DADT_GL=egl -DADT_BUILD_BENCHMARKS=OFF
render_tests=(render_ticks_test render_figure_test render_gl_context_test render_gl_backend_test render_image_test
  render_figures_test render_sweep_figures_test)
cmake --build build-egl -j "$JOBS" --target "${render_tests[@]}"
for t in "${render_tests[@]}"; do
  build-egl/test/render/"$t" --gtest_brief=1 >/dev/null || { build-egl/test/render/"$t"; exit 1; }
done
echo "ci_gl_backends: EGL build: ${#render_tests[@]} render test programs pass (golden scene within tolerance)"

tools/bootstrap.sh configure build-off -DADT_GL=off -DADT_BUILD_BENCHMARKS=OFF
# The tool and the tests that touch figures: everything else does not depend on the GL backend
# (the Release tree already ran it), and a third full suite would cost CI minutes for nothing.
off_tests=(render_ticks_test render_figure_test render_gl_backend_test render_image_test render_figures_test
  render_sweep_figures_test pipeline_test)
cmake --build build-off -j "$JOBS" --target adtbench "${off_tests[@]}"
for t in "${off_tests[@]}"; do
  bin=$(find build-off/test -name "$t" -type f -perm -u+x | head -n 1)
  [ -n "$bin" ] || { echo "ci_gl_backends: $t was not built in build-off" >&2; exit 1; }
  "$bin" --gtest_brief=1 >/dev/null || { "$bin"; exit 1; }
done
off_run=$(mktemp -d /tmp/adt-gl-off-XXXXXX)
trap 'rm -rf "$off_run"' EXIT
build-off/apps/adtbench run scenarios/figure8.yaml --set duration_sec=20 --no-report --out "$off_run/run" > "$off_run/log.txt" 2>&1 ||
  { cat "$off_run/log.txt"; exit 1; }
[ -f "$off_run/run/run.json" ] || { echo "ci_gl_backends: the GL-off run wrote no run.json" >&2; exit 1; }
echo "ci_gl_backends: GL-off build: the tool builds, ${#off_tests[@]} figure/pipeline test programs pass, a run completes without the 3-D figure"
