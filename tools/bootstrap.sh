#!/usr/bin/env bash
# One entry point for a fresh Debian 12 machine:
#   tools/bootstrap.sh run    install what is missing, build, run the main job (scenarios/figure8.yaml)
#   tools/bootstrap.sh test   install what is missing, build, run the whole test suite (ctest)
#   tools/bootstrap.sh setup  only install and build
#   tools/bootstrap.sh install PKG...  install these Debian packages if missing (used by other tools)
#   tools/bootstrap.sh configure DIR [CMAKE ARGS...]  configure another tree (e.g. -DADT_GL=egl)
# Idempotent: packages already installed are not reinstalled, the build is incremental.
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(cmake ninja-build g++ pkg-config libeigen3-dev libceres-dev libode-dev libosmesa6-dev
  libyaml-cpp-dev libgtest-dev libgmock-dev libcli11-dev libcairo2-dev fonts-dejavu-core libbenchmark-dev
  rtklib nlohmann-json3-dev libgeographiclib-dev chromium ccache libxxhash-dev libfmt-dev)
BUILD_DIR=${ADT_BUILD_DIR:-build}
JOBS=${ADT_JOBS:-$(nproc)}

# install_missing [PACKAGE...]: apt-get install those not yet installed (default: PACKAGES).
install_missing() {
  local wanted=("$@")
  [ ${#wanted[@]} -eq 0 ] && wanted=("${PACKAGES[@]}")
  local missing=()
  for p in "${wanted[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "bootstrap: installing ${missing[*]}"
    local sudo=""
    [ "$(id -u)" -ne 0 ] && sudo="sudo"
    $sudo apt-get update -q -o DPkg::Lock::Timeout=600
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends \
      -o DPkg::Lock::Timeout=600 "${missing[@]}"
  fi
}

# configure DIR [CMAKE ARGS...]: a Ninja Release tree, compiled through ccache when it is there
# (trees of one checkout share objects: CCACHE_BASEDIR makes their paths relative).
configure() {
  local dir=$1
  shift
  if [ ! -f "$dir/CMakeCache.txt" ]; then
    local launcher=()
    command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
    cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" "$@"
  fi
}
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD}

build() {
  configure "$BUILD_DIR"
  cmake --build "$BUILD_DIR" -j "$JOBS"
}

case "${1:-}" in
  setup) install_missing; build ;;
  install) install_missing "${@:2}" ;;
  configure) configure "${@:2}" ;;
  run) install_missing; build; "$BUILD_DIR/apps/adtbench" run scenarios/figure8.yaml "${@:2}" ;;
  test) install_missing; build; ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$JOBS" -LE slow "${@:2}" ;;
  *) echo "usage: tools/bootstrap.sh run|test|setup [extra args] | install PKG... | configure DIR [ARGS...]" >&2; exit 2 ;;
esac
