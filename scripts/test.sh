#!/usr/bin/env bash
# Runs the whole test suite of an existing build/ (scripts/setup.sh makes it).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --build build -j"$(nproc)"
ctest --test-dir build --output-on-failure -j"$(nproc)" "$@"
