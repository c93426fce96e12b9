#!/usr/bin/env bash
# tipforge quick start (README.md). On a fresh Debian 12 machine, as root:
#   ./quickstart.sh example   install what is missing, build, design fingertips for examples/baxter
#                             (printable STL and 3MF files in out/baxter)
#   ./quickstart.sh test      install what is missing, build, run the whole test suite
#                             and fuzz each input reader for FUZZ_SECONDS (libFuzzer, clang)
# Environment: BUILD_DIR (default build), OUT_DIR (default out/baxter), JOBS (default 2),
#              FUZZ_DIR (default build-fuzz), FUZZ_SECONDS (default 10; 0 skips the fuzzing).
set -euo pipefail
cd "$(dirname "$0")"
mode="${1:-}"
BUILD_DIR="${BUILD_DIR:-build}"
OUT_DIR="${OUT_DIR:-out/baxter}"
JOBS="${JOBS:-2}"
FUZZ_DIR="${FUZZ_DIR:-build-fuzz}"
FUZZ_SECONDS="${FUZZ_SECONDS:-10}"

packages=(build-essential cmake pkg-config ccache git
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev libeigen3-dev libnlopt-cxx-dev libnlopt-dev
  libassimp-dev libccd-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libnanoflann-dev
  libcairo2-dev fonts-dejavu-core libzip-dev libtbb-dev libglpk-dev libgtest-dev libgmock-dev libbenchmark-dev
  coinor-csdp libopenblas0-serial)
# coinor-csdp: the csdp program solves the semidefinite clustering bound (docs/design-notes.md,
# "Clustering bound"). libopenblas0-serial: takes over libblas.so.3 / liblapack.so.3 from the
# reference BLAS, which makes csdp's dense Schur complement factorisation 4x faster (one thread).
if [ "$mode" = test ]; then
  # check_urdf (liburdfdom-tools) and xmllint (libxml2-utils) check the tips' URDF and xacro files.
  # parallel: the GNU parallel scale-out script's test (docs/scale-out.md).
  # slurm-wlm and munge: the Slurm job-array script's test starts a single-node Slurm itself (root only).
  packages+=(admesh prusa-slicer chromium liburdfdom-tools libxml2-utils parallel slurm-wlm munge)
  # clang and libFuzzer: the fuzz targets of tests/fuzz (docs/contributing.md, "Fuzzing").
  packages+=(clang libclang-rt-14-dev)
fi

install_missing() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "quickstart: installing ${missing[*]}"
    local sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
  fi
}

# build [TARGET]: configure, then build TARGET (default: everything, tests included).
build() {
  cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release
  cmake --build "$BUILD_DIR" -j "$JOBS" ${1:+--target "$1"}
}

# fuzz: the libFuzzer targets of tests/fuzz, built with clang, ASan and UBSan in a tree of their
# own, each fuzzing its reader for FUZZ_SECONDS from the committed corpus (a crash, sanitizer
# report, 10 s hang or 2 GB input fails the test).
fuzz() {
  [ "$FUZZ_SECONDS" -gt 0 ] || return 0
  CC=clang CXX=clang++ cmake -S . -B "$FUZZ_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTIPFORGE_BUILD_FUZZERS=ON \
    -DTIPFORGE_BUILD_TESTS=OFF -DTIPFORGE_BUILD_BENCHMARKS=OFF -DTIPFORGE_WERROR=OFF \
    -DTIPFORGE_FUZZ_SECONDS="$FUZZ_SECONDS"
  cmake --build "$FUZZ_DIR" -j "$JOBS" --target fuzzers
  ctest --test-dir "$FUZZ_DIR" --output-on-failure -j "$JOBS"
}

case "$mode" in
  example)
    install_missing
    build tipforge
    "$BUILD_DIR/src/cli/tipforge" design examples/baxter/job.yaml --out "$OUT_DIR"
    echo "quickstart: printable fingertips (tip_*.stl, tip_*.3mf) are in $OUT_DIR"
    ;;
  test)
    install_missing
    build
    ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$JOBS"
    fuzz
    ;;
  *)
    echo "usage: $0 example|test" >&2
    exit 1
    ;;
esac
