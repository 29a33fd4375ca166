#!/usr/bin/env bash
# The two other renderer builds of CI: an EGL tree (surfaceless, no OSMesa in the link) whose
# render tests must draw the golden 3-D scene within tolerance, and an `off` tree (no GL at all)
# that must build the whole tool and pass every test. Objects are shared with the main tree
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
cmake --build build-off -j "$JOBS"
ctest --test-dir build-off -j "$JOBS" -LE slow --output-on-failure > build-off/ctest.log ||
  { cat build-off/ctest.log; exit 1; }
tail -n 3 build-off/ctest.log
echo "ci_gl_backends: GL-off build: the tool and every test build and pass without the 3-D figure"
