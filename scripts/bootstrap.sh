#!/usr/bin/env bash
# One entry point from a fresh Debian bookworm machine to results:
#   scripts/bootstrap.sh main      install, build, run the default case
#   scripts/bootstrap.sh test      install, build, run the test suite
#   scripts/bootstrap.sh validate  install, build, run the long validation runs
#   scripts/bootstrap.sh bench     install, build, run the benchmarks
#   scripts/bootstrap.sh build     install and build only
#   scripts/bootstrap.sh lint      install, run scripts/lint.sh [format]
#                                  [python] [petsc] [tidy] (default: all four)
#   scripts/bootstrap.sh sanitize  install, Debug build with AddressSanitizer
#                                  and UndefinedBehaviorSanitizer of the unit
#                                  tests only (in build-sanitize/), run them
#                                  (ctest label "unit")
# Installing is idempotent: packages already present are not touched.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${ANXFSI_BUILD_DIR:-$here/build}
sanitize_build=${ANXFSI_SANITIZE_BUILD_DIR:-$here/build-sanitize}
jobs=${ANXFSI_JOBS:-$(nproc)}

# Debian packages the project needs (and nothing from any other registry).
# python3-paraview has pvpython (Debian's `paraview` has only the GUI); its
# render window needs an X server, so headless machines render in Xvfb.
packages=(
  build-essential cmake pkg-config git
  fenicsx libdolfinx-dev python3-ffcx python3-ufl python3-basix python3-numpy
  gmsh libgmsh-dev libtet1.5-dev
  libtomlplusplus-dev libcli11-dev libgtest-dev
  openmpi-bin python3-matplotlib python3-h5py
  python3-paraview xvfb xauth
  libopenblas0-serial
  slurm-wlm munge # tests/cli/slurm.sh starts its own single-node Slurm
  clang-format clang-tidy pyflakes3 # scripts/lint.sh
)

install_packages() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed" ||
      missing+=("$p")
  done
  if ((${#missing[@]})); then
    echo "anxfsi: installing ${missing[*]}"
    local sudo=""
    [ "$(id -u)" -eq 0 ] || sudo=sudo
    $sudo apt-get update -q
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q \
      --no-install-recommends "${missing[@]}"
  fi
}

# Open MPI refuses root without these; harmless otherwise.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_rmaps_base_oversubscribe=1
# One thread per rank: the two cores belong to the MPI ranks.
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1

configure_and_build() {
  cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build" -j "$jobs"
}

# The unit tests under ASan + UBSan: our C++ at -O0 with asserts, the FFCx
# kernels -O2 as usual (CMakeLists.txt). Only what those tests link is
# built. The sanitizers' run-time options are set per test by
# tests/CMakeLists.txt.
sanitize() {
  cmake -S "$here" -B "$sanitize_build" -DCMAKE_BUILD_TYPE=Debug \
    -DANXFSI_SANITIZE=ON >/dev/null
  cmake --build "$sanitize_build" --target anxfsi_unit_tests -j "$jobs"
  cd "$sanitize_build" && ctest --output-on-failure -L unit -j "$jobs" "$@"
}

cmd=${1:-main}
shift || true
install_packages
# Linting reads the sources (clang-tidy configures a build of its own).
[ "$cmd" = lint ] && exec "$here/scripts/lint.sh" "$@"
# The sanitizer build is a build of its own.
if [ "$cmd" = sanitize ]; then
  sanitize "$@"
  exit
fi
configure_and_build
case "$cmd" in
  build) ;;
  main)
    exec "$here/scripts/run-main.sh" "$@" ;;
  test)
    cd "$build" && ctest --output-on-failure -LE long -j "$jobs" "$@" ;;
  validate)
    cd "$build" && ctest --output-on-failure -L long "$@" ;;
  bench)
    exec "$here/scripts/run-bench.sh" "$@" ;;
  *)
    echo "usage: scripts/bootstrap.sh main|test|validate|bench|build|lint|sanitize" >&2
    exit 2 ;;
esac
