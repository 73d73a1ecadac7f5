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

# ---------------------------------------------------------------- simulate
# Closed loop (`vantage simulate`) on the seed lab with the planned layout and
# the paper's experiment path: the acceptance figures (fused head position and
# yaw error, quadrotor vs thresholded goal) for both fusion modes on the same
# seeds, and the speed (x real time per wall and per CPU second; detection of
# one frame per camera + fusion + control per camera period).
# Env: SIM_SEEDS (default "1 2 3"), SIM_ARGS (extra `vantage simulate` flags),
#      SIM_LAYOUT (default $BUILD_DIR/seed-lab-layout.json, planned if missing),
#      SIM_OUT (default $BUILD_DIR/bench-simulate). The two fusion modes run as
#      two parallel processes.
SECTIONS+=(simulate)
section_simulate() {
  ensure_built vantage
  local vantage="$BUILD_DIR/cli/vantage"
  local layout="${SIM_LAYOUT:-$BUILD_DIR/seed-lab-layout.json}"
  if [ ! -f "$layout" ]; then
    echo "planning $layout (vantage plan, ~2 min)"
    "$vantage" plan examples/seed-lab/scene.yaml -o "$layout" --no-progress > /dev/null
  fi
  header "simulate (vantage simulate, seed lab, paper path, $layout)"
  local out="${SIM_OUT:-$BUILD_DIR/bench-simulate}"
  mkdir -p "$out"
  echo "   args: ${SIM_ARGS:-(defaults)}; output: $out"
  local f
  for f in paper kalman; do
    (
      for seed in ${SIM_SEEDS:-1 2 3}; do
        # shellcheck disable=SC2086
        "$vantage" simulate examples/seed-lab/scene.yaml "$layout" --fusion "$f" \
          --seed "$seed" -o "$out/$f-$seed" --no-progress ${SIM_ARGS:-} > "$out/$f-$seed.txt"
      done
    ) &
  done
  wait
  python3 - "$out" <<'PY'
import json, pathlib, sys
out = pathlib.Path(sys.argv[1])
print(f"{'run':<10} {'head m':>7} {'yaw rad':>7} {'quad m':>7} {'goal m (sd)':>13} "
      f"{'goal rad (sd)':>14} {'min cams p/q':>12} {'no cam s p/q':>12} {'idsw':>5} "
      f"{'x rt':>5} {'x cpu':>5} {'ms/period':>9}")
for d in sorted(p for p in out.iterdir() if (p / "metrics.json").exists()):
    m = json.loads((d / "metrics.json").read_text())
    t = json.loads((d / "timing.json").read_text())
    p, q, g = m["person"], m["quadrotor"], m["quadrotor_vs_goal"]
    print(f"{d.name:<10} {p['head_position_error_m']['mean']:7.3f} "
          f"{p['yaw_error_rad']['mean']:7.3f} {q['position_error_m']['mean']:7.3f} "
          f"{g['position_error_m']['mean']:6.3f} ({g['position_error_m']['sd']:.3f}) "
          f"{g['yaw_error_rad']['mean']:6.3f} ({g['yaw_error_rad']['sd']:.3f}) "
          f"{p['cameras_fov']['min']:>6}/{q['cameras_fov']['min']:<5} "
          f"{p['cameras_detecting']['time_none_s']:>5.2f}/{q['cameras_detecting']['time_none_s']:<6.2f} "
          f"{p['id_switches'] + q['id_switches']:>5} {t['realtime_factor']:5.2f} "
          f"{t['cpu_realtime_factor']:5.2f} {t['pipeline_ms_per_period']:9.2f}")
PY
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
