#!/usr/bin/env bash
# Set up washboard on Debian 12 and run it: installs the Debian packages the build needs
# (only the missing ones; `apt-get update` at most once), configures and builds Release in
# build/, then does what the first argument says:
#
#   scripts/setup.sh          set up and build only
#   scripts/setup.sh run      ... then run the main job (washboard report → out/report/)
#   scripts/setup.sh test     ... then run the whole test suite (also installs test tools)
#
# Idempotent: a second run installs nothing and rebuilds only what changed.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"
what=${1:-build}
jobs=$(nproc 2>/dev/null || echo 2)

build_packages=(
  build-essential cmake pkg-config git
  libceres-dev libeigen3-dev
  libosmesa6-dev libpng-dev libfreetype-dev fonts-dejavu-core
  libfftw3-dev libtomlplusplus-dev nlohmann-json3-dev libcli11-dev libkainjow-mustache-dev
  libssl-dev libbenchmark-dev catch2
  libopenmpi-dev openmpi-bin
)
# Tools the tests use beyond the build: a headless browser for the report's page test.
test_packages=(chromium)

packages=("${build_packages[@]}")
[[ $what == test ]] && packages+=("${test_packages[@]}")

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q '^install ok installed$' || missing+=("$p")
done
if ((${#missing[@]})); then
  sudo=()
  [[ $(id -u) -ne 0 ]] && sudo=(sudo)
  echo "setup: installing ${missing[*]}" >&2
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The MPI build: started without an MPI launcher it is the ordinary program (it does not
# start MPI), so `run` and `test` share one build, and the tests cover `mpirun` too.
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DWASHBOARD_MPI=ON >/dev/null
cmake --build build -j "$jobs"

case $what in
  build) ;;
  run) ./build/washboard report ;;
  test) ctest --test-dir build --output-on-failure -j "$jobs" ;;
  *) echo "usage: scripts/setup.sh [build|run|test]" >&2; exit 2 ;;
esac
