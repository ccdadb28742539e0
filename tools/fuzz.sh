#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan, the build-asan/ tree of the sanitizer job) and runs each for SECONDS (default 60)
# on a copy of its seed corpus in tests/fuzz/corpus/<name>. Fails if any target finds a crash.
set -euo pipefail
seconds=${1:-60}
cd "$(dirname "$0")/.."
for p in clang-14 libclang-rt-14-dev; do
  dpkg -s "$p" >/dev/null 2>&1 || { apt-get update -qq; DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "$p"; }
done
bash tools/configure-asan.sh >/dev/null
targets=$(sed -n 's/^ *"\(fuzz_[a-z_]*\):.*/\1/p' tests/fuzz/CMakeLists.txt)
cmake --build build-asan -j "$(nproc)" --target $targets
for t in $targets; do
  corpus=build-asan/corpus/${t#fuzz_}
  mkdir -p "$corpus"
  cp tests/fuzz/corpus/${t#fuzz_}/* "$corpus"/ 2>/dev/null || true
  echo "== $t for ${seconds}s" >&2
  rc=0
  ./build-asan/tests/fuzz/$t -max_total_time="$seconds" -max_len=4096 -print_final_stats=1 \
    "$corpus" >"build-asan/$t.log" 2>&1 || rc=$?
  grep -E "^(stat::number_of_executed_units|stat::peak_rss_mb)|ERROR|SUMMARY" "build-asan/$t.log" >&2 || true
  if [ $rc -ne 0 ]; then
    tail -40 "build-asan/$t.log" >&2
    echo "fuzz: $t failed (exit $rc); the crashing input is in the working directory" >&2
    exit 1
  fi
done
