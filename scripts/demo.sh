#!/usr/bin/env bash
# The main job on the bundled examples (after scripts/setup.sh): check each scene
# and print what it describes. Planning (`vantage plan`) lands in a later change.
set -euo pipefail
cd "$(dirname "$0")/.."
for scene in examples/seed-lab/scene.yaml examples/office/scene.yaml; do
  echo "== $scene"
  build/cli/vantage validate "$scene"
done
