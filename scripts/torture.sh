#!/usr/bin/env bash
# Reliability torture run (issue 13): malformed and extreme inputs through the
# built CLI, each under a 4 GiB address-space cap (ulimit -v 4194304) and a
# timeout of its --time-limit + 2 s (20 s without one). Prints one line per case:
#   exit code, wall time (s), whether an output file appeared, first stderr line.
# A case fails when it crashes (signal), hangs (timeout), exits 3 (internal
# error) or leaves an output file behind after a non-zero exit; the script then
# exits 1. `plan` with `requirements.k: 1000` is reported, not judged (planner
# timing). Usage: scripts/torture.sh [path/to/vantage]   (default build/cli/vantage)
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
vantage=${1:-$root/build/cli/vantage}
[[ -x $vantage ]] || { echo "torture: no vantage binary at $vantage" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 2
lab=$root/examples/seed-lab/scene.yaml
layout=$root/examples/seed-lab/asbuilt-example-layout.json
failures=0

# --- inputs ---------------------------------------------------------------------
# Seed-lab variants: sub NAME 'python expression of s' writes NAME.yaml.
sub() {
  python3 - "$lab" "$1.yaml" "$2" <<'EOF'
import sys
s = open(sys.argv[1]).read()
s = eval(sys.argv[3])
open(sys.argv[2], "w").write(s)
EOF
}
rail='vertices: [[0, 0], [3, 0], [3, 3.5], [0, 3.5], [0, 0.27]]'
sub k1000 "s.replace('k: 1\n', 'k: 1000\n')"
sub rail-1e6 "s.replace('$rail', 'vertices: [[0, 0], [1e6, 0]]')"
sub rail-1e20 "s.replace('$rail', 'vertices: [[0, 0], [1e20, 0]]')"
sub rail-back "s.replace('$rail', 'vertices: [[0, 0], [3, 0], [1, 0]]')"
sub rail-edge "s.replace('$rail', 'vertices: [[0, 0], [3, 0], [3, 1e-12]]')"
sub height "s.replace('height: 2.55', 'height: -1e308')"
sub roi-step "s.replace('step: 0.1', 'step: 0.01')"
sub roi-corner "s.replace('max: [3, 3.5, 2.5]', 'max: [1e308, 3.5, 2.5]')"
sub roi-far "s.replace('max: [3, 3.5, 2.5]}', 'max: [3, 3.5, 2.5]}\n    - {min: [9000, 0, 1], max: [9001, 1, 2]}')"
sub face-step "s.replace('enabled: false  #', 'enabled: true  #').replace('direction_step_deg: 1', 'direction_step_deg: 1e-6')"
sub face-on "s.replace('enabled: false  #', 'enabled: true  #')"
sub second-doc "s + '---\nversion: 2\n'"
sub str57 "s.replace('k: 1\n', 'k: !!str 1\n')"
sub tab "s.replace('  hfov_deg: 57', '\thfov_deg: 57')"
sub quote "s.replace('name: kinect-v1', 'name: \"kinect-v1')"
sub rail-z "s.replace('    closed: false', '    z: 2\n    closed: false')"
sub mesh-index "s.replace('room: {}', 'room: {meshes: [{file: bad.obj}]}')"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n' >bad.obj
sub octomap "s.replace('    - {min: [0, 0, 0.7], max: [3, 3.5, 2.5]}', '    - {min: [0, 0, 0.7], max: [3, 3.5, 2.5]}\n  octomap: {file: bad.bt}')"
printf '# Octomap OcTree binary file\nid OcTree\nres 0.1\ndata\n\x01\x02' >bad.bt
python3 - "$lab" <<'EOF'
import sys
s = open(sys.argv[1]).read()
boxes = "".join("    - {min: [%g, %g, 0], max: [%g, %g, 0.01]}\n" % (
    (i % 600) * 0.005, (i // 600) * 0.005, (i % 600) * 0.005 + 0.004,
    (i // 600) * 0.005 + 0.004) for i in range(300000))
open("boxes-300k.yaml", "w").write(s.replace("room: {}", "room:\n  boxes:\n" + boxes))
EOF
python3 - "$layout" <<'EOF'
import json, sys
lay = json.load(open(sys.argv[1]))
cam = lay["cameras"][0]
many = dict(lay, cameras=[dict(cam, id="c%d" % i) for i in range(20000)])
json.dump(many, open("cams-20000.json", "w"))
json.dump(dict(lay, cameras=[dict(cam, id="x" * 100000)]), open("long-id.json", "w"))
text = json.dumps(dict(lay, metadata={"stats": None}))
open("nested.json", "w").write(text.replace('"stats": null', '"stats": ' + "[" * 100000 + "]" * 100000))
no_version = dict(lay); del no_version["version"]; del no_version["format"]
json.dump(no_version, open("no-version.json", "w"))
EOF
person() {
  printf 'start: {x: 0.5, y: 1.75, yaw_deg: 0}\n%s\nactions:\n%s\n' "$2" "$3" >"$1.yaml"
}
person stand-1e308 "" "  - stand_s: 1e308"
person hold-1e308 "" "  - raise_hand: right
    hold_s: 1e308"
person speed-1e-300 "" "  - walk_to: [1.5, 0.6]
    speed_mps: 1e-300"
person turn-1e-300 "turn_rate_deg_s: 1e-300" "  - turn_to_deg: 90"
person stand-1e6 "" "  - stand_s: 1e6"
person walk-1e6 "" "  - walk_to: [1e6, 0.6]"
printf 'metadata: {tool: a, tool: b}\ncameras:\n  - id: cam1\n    position: [0, 0, 2.55]\n    yaw_pitch_roll_deg: [63, 18, 0]\n' >dup-meta.yaml
: >empty-asbuilt.yaml
mkdir -p rec-t rec-none
{ head -1 "$root/fuzz/corpus/recording_index/t-large.jsonl"
  echo '{"camera": 0, "t": 100000, "file": "cam-0/000000.pgm"}'; } >rec-t/index.jsonl

# --- running --------------------------------------------------------------------
# run NAME OUTPUT TIME_LIMIT CMD...: OUTPUT is the file or folder the command
# would write ("-": none); TIME_LIMIT the command's --time-limit ("-": none).
run() {
  local name=$1 out=$2 limit=$3
  shift 3
  local timeout=20
  [[ $limit != - ]] && timeout=$(python3 -c "print($limit + 2)")
  [[ $out != - ]] && rm -rf "$out"
  local t0 t1 rc
  t0=$(date +%s.%N)
  (ulimit -v 4194304 && exec timeout -s KILL "$timeout" "$@") </dev/null >stdout.txt 2>stderr.txt
  rc=$?
  t1=$(date +%s.%N)
  report "$name" "$out" "$rc" "$(python3 -c "print(f'{$t1 - $t0:.1f}')")"
}
# report NAME OUTPUT RC SECONDS: prints the line and judges it.
report() {
  local name=$1 out=$2 rc=$3 secs=$4 made=no verdict=ok
  [[ $out != - && -e $out ]] && made=yes
  if ((rc == 137 || rc == 124)); then verdict=HANG
  elif ((rc >= 128)); then verdict=CRASH
  elif ((rc == 3)); then verdict=INTERNAL
  elif ((rc != 0)) && [[ $made == yes ]]; then verdict=LEFT-OUTPUT
  fi
  [[ $name == plan-k1000 ]] && verdict="($verdict: planner timing, reported only)"
  [[ $verdict == ok || $verdict == \(* ]] || failures=$((failures + 1))
  printf '| %s | %s | %s | %s | %s | %s |\n' "$name" "$rc" "$secs" "$made" \
    "$(head -1 stderr.txt | sed "s#$work/##g; s#$root/##g" | cut -c1-150 | sed 's/|/\\|/g')" "$verdict"
}

echo "| case | exit | wall s | output | first line of stderr | verdict |"
echo "|---|---|---|---|---|---|"
run threads-100000 out.json - "$vantage" plan "$lab" -o out.json --threads 100000
run plan-k1000 out.json 20 "$vantage" plan k1000.yaml -o out.json --time-limit 20
for p in stand-1e308 hold-1e308 speed-1e-300 turn-1e-300 stand-1e6 walk-1e6; do
  run "simulate-$p" sim - "$vantage" simulate "$lab" "$layout" --path "$p.yaml" -o sim --no-plots
done
run export-20000-cameras x.pdf - "$vantage" export "$lab" cams-20000.json -o x.pdf
run export-100000-char-id x.pdf - "$vantage" export "$lab" long-id.json -o x.pdf
run validate-300k-boxes - - "$vantage" validate boxes-300k.yaml
run plan-rail-1e6 out.json - "$vantage" plan rail-1e6.yaml -o out.json
run plan-rail-1e20 out.json - "$vantage" plan rail-1e20.yaml -o out.json
run validate-roi-step-0.01 - - "$vantage" validate roi-step.yaml
run plan-roi-step-0.01 out.json - "$vantage" plan roi-step.yaml -o out.json
run plan-face-step-1e-6 out.json - "$vantage" plan face-step.yaml -o out.json --face
run plan-face-step-arg-1e-9 out.json - "$vantage" plan face-on.yaml -o out.json --face --face-step 1e-9
run plan-s-step-1e-6 out.json - "$vantage" plan "$lab" -o out.json --s-step 1e-6
run plan-pitch-yaw-step-1e-3 out.json - "$vantage" plan "$lab" -o out.json --pitch-step 1e-3 --yaw-step 1e-3
run check-nested-100000 - - "$vantage" check "$lab" nested.json
run track-frame-t-100000 tracks - "$vantage" track "$lab" "$layout" rec-t -o tracks
run check-dev-full - - sh -c "exec '$vantage' check '$lab' '$layout' >/dev/full"
run validate-rail-doubles-back - - "$vantage" validate rail-back.yaml
run validate-rail-edge-1e-12 - - "$vantage" validate rail-edge.yaml
run validate-height-1e308 - - "$vantage" validate height.yaml
run validate-second-document - - "$vantage" validate second-doc.yaml
run validate-str-57 - - "$vantage" validate str57.yaml
run verify-duplicate-metadata - - "$vantage" verify "$lab" "$layout" dup-meta.yaml
run plan-k-0 out.json - "$vantage" plan "$lab" -o out.json --k 0
run plan-time-limit-negative out.json - "$vantage" plan "$lab" -o out.json --time-limit -1
run validate-roi-corner-1e308 - - "$vantage" validate roi-corner.yaml
run validate-roi-box-9-km-away - - "$vantage" validate roi-far.yaml
run validate-octomap-garbage - - "$vantage" validate octomap.yaml
run validate-unclosed-quote - - "$vantage" validate quote.yaml
run validate-mesh-face-index - - "$vantage" validate mesh-index.yaml
run verify-empty-asbuilt - - "$vantage" verify "$lab" "$layout" empty-asbuilt.yaml
run track-missing-index tracks - "$vantage" track "$lab" "$layout" rec-none -o tracks
run validate-tab - - "$vantage" validate tab.yaml
run validate-rails-z - - "$vantage" validate rail-z.yaml
run check-layout-without-version - - "$vantage" check "$lab" no-version.json

# SIGTERM 3 s into a plan: a graceful stop, the best layout written.
rm -f term.json
t0=$(date +%s.%N)
(ulimit -v 4194304 && exec timeout -s KILL 22 "$vantage" plan "$lab" -o term.json --time-limit 20 --no-progress) \
  </dev/null >stdout.txt 2>stderr.txt &
pid=$!
sleep 3
kill -TERM "$(pgrep -P "$pid" -x vantage || echo "$pid")" 2>/dev/null
wait "$pid"
rc=$?
t1=$(date +%s.%N)
report plan-sigterm-after-3s term.json "$rc" "$(python3 -c "print(f'{$t1 - $t0:.1f}')")"
[[ -s term.json ]] || { echo "plan-sigterm-after-3s: no layout written" >&2; failures=$((failures + 1)); }

echo "torture: $failures failing case(s)" >&2
((failures == 0))
