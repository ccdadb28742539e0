#!/usr/bin/env bash
# One-shot set-up on a fresh Debian machine (as root): installs the missing Debian packages,
# configures and builds, then runs the job named by the first argument:
#   paper     the paper reproduction: writes reports/paper/*.md and their SVG plots
#   test      the whole test suite (ctest), as CI runs it
#   sanitize  the test suite under AddressSanitizer + UBSan, built with clang in build-asan/ (the
#             same tree tools/fuzz.sh uses for the fuzz targets); tests tagged [long] are skipped
set -euo pipefail
job=${1:-}
case "$job" in paper|test|sanitize) ;; *) echo "usage: tools/setup.sh paper|test|sanitize" >&2; exit 2 ;; esac
cd "$(dirname "$0")/.."

packages="cmake ninja-build g++ pkg-config libeigen3-dev libceres-dev libnlopt-cxx-dev libfmt-dev
  catch2 libcli11-dev libtomlplusplus-dev nlohmann-json3-dev libsundials-dev libbenchmark-dev
  librsvg2-bin liburdfdom-dev liborocos-kdl-dev libboost-dev libopenmpi-dev openmpi-bin libmatio-dev
  pybind11-dev python3-dev python3-numpy"
[ "$job" = sanitize ] && packages="$packages clang-14 libclang-rt-14-dev"
missing=""
for p in $packages; do
  dpkg -s "$p" >/dev/null 2>&1 || missing="$missing $p"
done
if [ -n "$missing" ]; then
  echo "installing:$missing" >&2
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $missing
fi

# CVODE at -O2: Debian's libsundials is compiled without optimisation, so the build compiles the
# CVODE parts it uses from Debian's own source package of the same version (cmake/ermcsiSundials.cmake)
# when it has been fetched into .deps/. Fetching needs a deb-src entry (added here, mirroring the
# deb entries) and dpkg-dev; if that fails (no network), the build links the system's libsundials.
fetch_sundials_source() {
  ls -d .deps/sundials-[0-9]*/src/cvode >/dev/null 2>&1 && return 0
  dpkg -s dpkg-dev >/dev/null 2>&1 || DEBIAN_FRONTEND=noninteractive apt-get install -y -qq dpkg-dev
  if ! apt-get source --print-uris -qq sundials >/dev/null 2>&1; then
    local src=/etc/apt/sources.list.d/ermcsi-deb-src.sources
    if [ -f /etc/apt/sources.list.d/debian.sources ]; then
      sed 's/^Types: deb$/Types: deb-src/' /etc/apt/sources.list.d/debian.sources > "$src"
    elif [ -f /etc/apt/sources.list ]; then
      sed -n 's/^deb \(.*\)/deb-src \1/p' /etc/apt/sources.list > /etc/apt/sources.list.d/ermcsi-deb-src.list
    fi
    apt-get update -qq
  fi
  mkdir -p .deps
  (cd .deps && apt-get source -qq sundials >/dev/null 2>&1) ||
    echo "setup: could not fetch Debian's sundials source; linking the system's libsundials" >&2
}
fetch_sundials_source

jobs=$(nproc 2>/dev/null || echo 2)
if [ "$job" = sanitize ]; then
  bash tools/configure-asan.sh
  cmake --build build-asan -j "$jobs"
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan --output-on-failure -j "$jobs"
  exit 0
fi
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$jobs"
case "$job" in
  paper) cmake --build build --target paper ;;
  test) ctest --test-dir build --output-on-failure -j "$jobs" ;;
esac
