#!/usr/bin/env bash
# Builds (if needed) and runs the Google Benchmark targets, printing the figures
# that docs/performance.md records.
#
# Usage: scripts/bench.sh [section...]      (default: every section)
#   BUILD_DIR=build-x scripts/bench.sh coverage
#   BENCH_ARGS="--benchmark_filter=FovMask" scripts/bench.sh coverage
# Env: BUILD_DIR (default build), BENCH_ARGS (extra Google Benchmark flags),
#      BENCH_REPS (repetitions; median and best reported; default 5).
#
# Each module adds a `section_<name>` function and its name to SECTIONS.
set -euo pipefail
cd "$(dirname "$0")/.."

BUILD_DIR=${BUILD_DIR:-build}
BENCH_REPS=${BENCH_REPS:-5}
SECTIONS=(coverage)

ensure_built() {
  if [ ! -f "$BUILD_DIR/build.ninja" ] && [ ! -f "$BUILD_DIR/Makefile" ]; then
    cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release
  fi
  cmake --build "$BUILD_DIR" --target "$@" -j"$(nproc)"
}

# run_bench <executable> [flags...]: BENCH_REPS repetitions; prints, per
# benchmark, the median and the best repetition of each rate (items/s and the
# user counters ending in _per_second). The best repetition is the least
# disturbed by other processes on a shared machine; the raw JSON stays in
# $BUILD_DIR/bench/<executable>.json.
run_bench() {
  local name="$1"
  shift
  local exe="$BUILD_DIR/tests/benchmarks/$name"
  local out="$BUILD_DIR/bench/$name.json"
  mkdir -p "$BUILD_DIR/bench"
  # shellcheck disable=SC2086
  "$exe" --benchmark_repetitions="$BENCH_REPS" --benchmark_out="$out" \
    --benchmark_out_format=json "$@" ${BENCH_ARGS:-} > /dev/null 2> "$BUILD_DIR/bench/$name.log"
  python3 - "$out" <<'PY'
import json, statistics, sys
from collections import OrderedDict
runs = OrderedDict()
for b in json.load(open(sys.argv[1]))["benchmarks"]:
    if b.get("run_type") != "iteration" or b.get("error_occurred"):
        continue
    runs.setdefault(b["run_name"], []).append(b)
def si(v):
    for unit, f in (("G", 1e9), ("M", 1e6), ("k", 1e3)):
        if v >= f:
            return "%.3g%s" % (v / f, unit)
    return "%.3g" % v
print("%-58s %-22s %s" % ("benchmark", "label", "rate/s: median (best of %d)" % len(next(iter(runs.values()), []))))
for name, reps in runs.items():
    keys = [k for k in reps[0] if k == "items_per_second" or k.endswith("_per_second")]
    parts = []
    for k in keys:
        vals = [r[k] for r in reps if k in r]
        if max(vals) == 0:
            continue
        label = k.replace("_per_second", "").replace("items", "tests")
        parts.append("%s %s (%s)" % (label, si(statistics.median(vals)), si(max(vals))))
    print("%-58s %-22s %s" % (name, reps[0].get("label", "")[:22], ", ".join(parts)))
PY
}

header() {
  echo
  echo "== $1"
  echo "   $(uname -m), $(nproc) cores, load average:$(uptime | sed 's/.*load average://')"
}

# ---------------------------------------------------------------- coverage
# FOV tests/s: items_per_second = point-camera tests (seed lab: 21 204 points,
# paper 001 reduced Kinect FOV). Occlusion: rays_per_second = segments cast to
# Embree (points that pass the FOV test), seed lab with 5 furniture boxes.
section_coverage() {
  ensure_built vantage_bench_coverage
  header "coverage (vantage_bench_coverage)"
  run_bench vantage_bench_coverage
}

# ---------------------------------------------------------------- paper_pso
# The paper's placement algorithm (paper 001: add, readjust, final step) on the
# seed lab, one whole run per seed 1..10 with the default PaperOptions: wall
# seconds per run, cameras, uncovered (must be 0), sum n, min margin (mm). Then
# the evaluation hot paths (one add-step / readjust evaluation) and the NLopt
# refinement of a loop result. Whole runs are timed once each (no repetitions).
SECTIONS+=(paper_pso)
section_paper_pso() {
  ensure_built vantage_bench_layout
  header "paper_pso (vantage_bench_layout)"
  # shellcheck disable=SC2086
  "$BUILD_DIR/tests/benchmarks/vantage_bench_layout" \
    --benchmark_filter='BM_PaperSeedLab|BM_RefineSeedLab' ${BENCH_ARGS:-}
  run_bench vantage_bench_layout --benchmark_filter='Evaluation'
}

# ---------------------------------------------------------------- main
selected=("$@")
[ ${#selected[@]} -gt 0 ] || selected=("${SECTIONS[@]}")
for s in "${selected[@]}"; do
  if ! declare -F "section_$s" > /dev/null; then
    echo "bench.sh: unknown section '$s' (known: ${SECTIONS[*]})" >&2
    exit 2
  fi
  "section_$s"
done
