#!/usr/bin/env bash
# The main job on the bundled examples (after scripts/setup.sh), everything written
# under out/ (OUT=... to change):
#   seed lab (paper 001): validate, plan the fewest cameras (with the lower bound),
#   check the layout (coverage heat map), installer exports (CSV, SVG plan, PDF pack,
#   the offline HTML 3-D view),
#   the as-built check of the bundled calibration example, and a 30 s closed-loop
#   simulation of the tracker on the planned layout (metrics, log, plots);
#   office (L-shaped room, pillar, table mesh, occlusion on): validate and plan.
# Usage: scripts/demo.sh [--quick]   (--quick skips the simulation)
set -euo pipefail
cd "$(dirname "$0")/.."
V=build/cli/vantage
OUT=${OUT:-out}
quick=0
[ "${1:-}" = "--quick" ] && quick=1

lab=examples/seed-lab/scene.yaml
mkdir -p "$OUT/seed-lab" "$OUT/office"
echo "== seed lab: validate"
$V validate "$lab"
echo
echo "== seed lab: plan (set cover on a candidate grid, exact ILP, bounds, NLopt refinement)"
$V plan "$lab" -o "$OUT/seed-lab/layout.json" --log "$OUT/seed-lab/plan.jsonl"
echo
echo "== seed lab: check the written layout"
$V check "$lab" "$OUT/seed-lab/layout.json" --map "$OUT/seed-lab/coverage.png"
echo
echo "== seed lab: installer exports"
for f in csv svg pdf html; do
  $V export "$lab" "$OUT/seed-lab/layout.json" -o "$OUT/seed-lab/layout.$f"
done
echo
echo "== seed lab: as-built check of the bundled calibration example (two cameras off: exit 1)"
rc=0
$V verify "$lab" examples/seed-lab/asbuilt-example-layout.json \
  examples/seed-lab/asbuilt-example.yaml || rc=$?
[ "$rc" -eq 1 ] || { echo "demo: verify should report the two bad cameras (exit 1), got $rc" >&2; exit 1; }
if [ "$quick" -eq 0 ]; then
  echo
  echo "== seed lab: closed-loop simulation (30 s of the paper's path, Kalman fusion)"
  $V simulate "$lab" "$OUT/seed-lab/layout.json" --duration 30 -o "$OUT/seed-lab/simulation"
fi
echo
echo "== office: validate and plan (occlusion on; ILP budget 20 s)"
$V validate examples/office/scene.yaml
$V plan examples/office/scene.yaml -o "$OUT/office/layout.json" --ilp-time-limit 20 || true
$V check examples/office/scene.yaml "$OUT/office/layout.json" --map "$OUT/office/coverage.png" || true
echo
echo "Outputs are in $OUT/: layout.json, coverage.png, layout.csv/svg/pdf/html (open the .html in a browser), simulation/."
