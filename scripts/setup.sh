#!/usr/bin/env bash
# Set up washboard on Debian (12, 13, testing) and run it: installs the Debian packages the
# build needs (only the missing ones; `apt-get update` at most once, and only when one is
# missing), configures and builds Release in build/, then does what the first argument says:
#
#   scripts/setup.sh          set up and build the program only
#   scripts/setup.sh run      ... then run the main job (washboard report → out/report/)
#   scripts/setup.sh test     ... also the tests and benchmarks, then run the whole test suite
#
# Idempotent: a second run installs nothing and rebuilds only what changed.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"
what=${1:-build}
case $what in
  build | run | test) ;;
esac
jobs=$(nproc 2>/dev/null || echo 2)

# What the program needs, on every system under the same names; ccache (build/.ccache) so
# that `test` after `run`, and the EGL-only build below, compile only what differs.
build_packages=(
  build-essential cmake pkg-config git
  libceres-dev libeigen3-dev
  libegl-dev libegl-mesa0 libgl-dev libgl1-mesa-dri
  libpng-dev libfreetype-dev fonts-dejavu-core
  libfftw3-dev libtomlplusplus-dev nlohmann-json3-dev libcli11-dev libkainjow-mustache-dev
  libssl-dev
  libopenmpi-dev openmpi-bin
  ccache
)
# Installed where the system has them: OSMesa is gone from Mesa 25.1 (Debian testing); without
# it the build (-DWASHBOARD_GL=auto) is EGL-only by itself.
optional_packages=(libosmesa6-dev)
# What the tests and benchmarks need beyond the program: the test framework (Catch2 2 or 3,
# tests/catch.h takes either) and Google Benchmark; and, where the system packages it, a
# headless browser for the compare page's test (Ubuntu ships Chromium as a snap only: the
# test is skipped there, saying so).
# clang and its sanitizer runtimes build the sanitizer tree (below); llvm brings the
# llvm-symbolizer they need to name a report's frames and to match the leak suppressions
# (without it each such check prints a warning on stderr, which tests that count lines fail).
test_packages=(catch2 libbenchmark-dev clang libclang-rt-dev llvm)
optional_test_packages=(chromium)

installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q '^install ok installed$'; }
available() { apt-cache show --no-all-versions "$1" >/dev/null 2>&1; }

packages=("${build_packages[@]}")
if [[ $what == test ]]; then
  packages+=("${test_packages[@]}")
  optional_packages+=("${optional_test_packages[@]}")
fi

missing=()
for p in "${packages[@]}"; do
  installed "$p" || missing+=("$p")
done
sudo=()
[[ $(id -u) -ne 0 ]] && sudo=(sudo)
if ((${#missing[@]})); then
  "${sudo[@]}" apt-get update -qq
fi
# An optional package is looked up in the package lists as they are (updated above if
# anything was missing): a system without it asks nothing on the next run.
for p in "${optional_packages[@]}"; do
  if ! installed "$p"; then
    if available "$p"; then
      missing+=("$p")
    else
      echo "setup: $p is not in this system's packages; building without it" >&2
    fi
  fi
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  # Through env: sudo does not pass the caller's environment on.
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive \
    apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# ccache where installed (its cache in build/ unless CCACHE_DIR says otherwise).
launcher=()
if command -v ccache >/dev/null 2>&1; then
  export CCACHE_DIR=${CCACHE_DIR:-$here/build/.ccache} CCACHE_BASEDIR=${CCACHE_BASEDIR:-$here}
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi

# The MPI build: started without an MPI launcher it is the ordinary program (it does not
# start MPI), so `run` and `test` share one build, and the tests cover `mpirun` too.
# `build` and `run` configure the program alone; `test` adds the tests and benchmarks to the
# same build (the program's objects are shared, so switching rebuilds nothing of it).
with_tests=OFF
[[ $what == test ]] && with_tests=ON
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DWASHBOARD_MPI=ON \
  -DBUILD_TESTING=$with_tests -DWASHBOARD_BENCH=$with_tests "${launcher[@]}" >/dev/null
cmake --build build -j "$jobs"

# The fast tests again under AddressSanitizer + UndefinedBehaviorSanitizer (labels: every
# stage but render, whose work happens inside Mesa, which is not instrumented, and report,
# whose end-to-end tests each build whole reports: under the sanitizers the report's code
# runs inside the instrumented program through the app tests that build reports (faults,
# output safety, interrupts, the CLI), as do pipeline's stages, whose unit tests would cost
# 30 s of CPU to build instrumented; nothing labelled slow), and the fuzz-regression
# replay. Only the executables those tests need are built: the whole job must stay under 30
# minutes on 2 cores.
sanitized_tests() {
  # -O1 -g1 (line tables: enough for the sanitizers' stack traces): the instrumented build
  # compiles in about 40 % of the time -O2 -g takes (fit/fit.cpp: 38 s against 110 s).
  # With clang, which compiles the instrumented tree in about two thirds of g++'s CPU time
  # (docs/architecture.md §11), and whose warnings then hold our code too. CC and CXX choose
  # the compiler of a new build-asan only: one configured before keeps its own.
  CC=clang CXX=clang++ cmake -S . -B build-asan -DWASHBOARD_SANITIZE=ON -DWASHBOARD_BENCH=OFF \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
    "${launcher[@]}" >/dev/null
  cmake --build build-asan -j "$jobs" --target washboard test_core test_fit test_sim test_profile \
    test_config test_app \
    fuzz_replay_consolidation_csv fuzz_replay_config_toml fuzz_replay_set_override \
    fuzz_replay_profile_data fuzz_replay_compare_summary fuzz_replay_compare_png
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
    LSAN_OPTIONS="suppressions=$here/tests/sanitizer/lsan.supp:print_suppressions=0" \
    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan -L '^(core|fit|sim|profile|config|app|fuzz)$' -LE '^slow$' \
    -E 'toml\+\+' --output-on-failure -j "$jobs"
}

# The build without OSMesa (gone from Mesa 25.1): EGL only, the OSMesa package not even
# looked up, in build-egl (where the main build has OSMesa; where it has not, the main build
# is that build already, and its render tests ran above). It builds the program and the render tests only (the other
# stages' tests do not depend on the GL backend), runs the render tests (golden pixels
# included), and draws the report tests' reduced report, which `washboard compare` then
# holds against the same report drawn by the main build with OSMesa: same figures, same
# numbers, or the step fails.
egl_only_tests() {
  # With the main build's other options (MPI), so that ccache serves every object but render's.
  cmake -S . -B build-egl -DWASHBOARD_GL=egl -DWASHBOARD_BENCH=OFF -DCMAKE_BUILD_TYPE=Release \
    -DWASHBOARD_MPI=ON "${launcher[@]}" >/dev/null
  cmake --build build-egl -j "$jobs" --target washboard test_render
  if grep -qi osmesa build-egl/compile_commands.json || ldd build-egl/washboard | grep -qi osmesa; then
    echo "setup: the EGL-only build uses OSMesa" >&2
    exit 1
  fi
  ctest --test-dir build-egl -L '^render$' --output-on-failure -j "$jobs"
  local reduced=(--config samples/paper.toml --quiet --no-cache
    --set solver.duration_s=600 --set 'solver.grid="per-wavelength"'
    --set 'case.fig9.snapshots_s=[0, 300, 600]'
    --set 'case.fig10.snapshots_s=[0, 600]' --set fit.monte_carlo_realisations=20
    --set 'sweep={method="quasi-static", wavelength_m={from=0.5, to=2.0, count=4}, damping_kg_s={from=1e4, to=1e5, count=3, spacing="log"}}'
    --set 'wavelength_selection={length_m=5.0, n_min_cycles_per_m=0.4, n_max_cycles_per_m=3.0, speeds_m_s=[8.0, 12.0], snapshots=6}'
    --set 'uncertainty={samples=6, points=3}' --set 'mixed_traffic={shares=[0.0, 0.5]}')
  ./build/washboard report --gl-backend osmesa --out build-egl/report-osmesa "${reduced[@]}" >/dev/null
  ./build-egl/washboard report --out build-egl/report-egl "${reduced[@]}" >/dev/null
  ./build-egl/washboard compare build-egl/report-osmesa build-egl/report-egl --out build-egl/compare
}

case $what in
  build) ;;
  run) ./build/washboard report ;;
  test)
    ctest --test-dir build --output-on-failure -j "$jobs"
    if grep -q 'WASHBOARD_HAVE_OSMESA' build/compile_commands.json; then
      egl_only_tests
    else
      echo "setup: the main build is EGL-only (no OSMesa here): no second build to compare" >&2
    fi
    sanitized_tests ;;
esac
