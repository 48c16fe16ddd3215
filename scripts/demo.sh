#!/usr/bin/env bash
# Installs what is missing, builds, renders the default scene and runs the stereo engine on it.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/deps.sh
scripts/build.sh release
out=${1:-out/demo}
bin=build/release/sim/cli/stereowalk
"$bin" render --scene default --out "$out/scene"
"$bin" match "$out/scene/left.png" "$out/scene/right.png" --out "$out/match" \
  --ground-truth "$out/scene/gt_disparity.pfm"
echo "demo: scene (left.png, right.png, gt_disparity.pfm, nonocc.png, camera.yaml) in $out/scene"
echo "demo: engine output (disparity.pfm, disparity.png, reliability.png, flags.png, overview.png) in $out/match"
