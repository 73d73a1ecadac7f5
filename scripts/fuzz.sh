#!/usr/bin/env bash
# Builds the libFuzzer targets of the file parsers (clang++-14, ASan + UBSan) in
# build-fuzz/ and runs each for SECONDS (default 60). Seeds: fuzz/corpus/<parser>
# (the examples and the tests' bad inputs); the growing corpus stays in
# build-fuzz/corpus/<parser>. Exits non-zero on the first finding (crash, leak,
# timeout, out-of-memory); the input is saved as build-fuzz/artifacts/<parser>-*.
# Usage: scripts/fuzz.sh [SECONDS] [PARSER...]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
parsers=("$@")
((${#parsers[@]})) || parsers=(scene layout asbuilt person_script recording_index)

CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DVANTAGE_BUILD_FUZZERS=ON >/dev/null
cmake --build build-fuzz -j2

mkdir -p build-fuzz/artifacts
for p in "${parsers[@]}"; do
  corpus=build-fuzz/corpus/$p
  mkdir -p "$corpus"
  echo "fuzz: $p for ${seconds}s" >&2
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
    "build-fuzz/fuzz/fuzz_$p" "$corpus" "fuzz/corpus/$p" \
    -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
    -print_final_stats=1 -artifact_prefix="build-fuzz/artifacts/$p-" 2>"build-fuzz/$p.log" ||
    { tail -40 "build-fuzz/$p.log" >&2; echo "fuzz: $p found a problem" >&2; exit 1; }
  grep -E "^stat::number_of_executed_units|^#[0-9]+ *DONE" "build-fuzz/$p.log" >&2 || true
done
