#!/usr/bin/env bash
# Configures build-asan/: clang 14 with AddressSanitizer + UBSan and libFuzzer instrumentation.
# Shared by `tools/setup.sh sanitize` (the test suite) and `tools/fuzz.sh` (the fuzz targets), so
# the library is compiled once for both. -O1 keeps sanitizer builds and runs reasonably fast.
# CC too: CVODE, when compiled from the fetched source (cmake/ermcsiSundials.cmake), is C and
# takes the same instrumentation flags, which only clang understands.
set -euo pipefail
cd "$(dirname "$0")/.."
CC=clang-14 CXX=clang++-14 cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS_RELEASE="-O1 -g1 -DNDEBUG" -DCMAKE_C_FLAGS_RELEASE="-O1 -g1 -DNDEBUG" \
  -DERMCSI_FUZZ=ON -DERMCSI_SANITIZE=ON \
  -DERMCSI_BUILD_BENCH=OFF -DERMCSI_SKIP_LONG_TESTS=ON
