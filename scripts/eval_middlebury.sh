#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Scores the stereo model, OpenCV StereoBM and StereoSGBM (same window and range) on the
# Middlebury pairs in tests/data/middlebury (non-occluded pixels) and prints a Markdown table.
# Usage: scripts/eval_middlebury.sh [--config FILE.json] > table.md
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh release >/dev/null
bin=build/release/sim/cli/stereowalk
data=tests/data/middlebury
extra=("$@")
echo "| scene | method | bad-1 (%) | bad-2 (%) | density (%) | sub-pixel RMS (px) |"
echo "|---|---|---:|---:|---:|---:|"
for scene in tsukuba venus teddy cones; do
  case $scene in tsukuba) scale=16 ;; venus) scale=8 ;; *) scale=4 ;; esac
  left=$(ls $data/$scene/left.*)
  right=$(ls $data/$scene/right.*)
  "$bin" evaluate "$left" "$right" --truth $data/$scene/gt.pgm --truth-scale $scale \
    --mask $data/$scene/nonocc.png --json "${extra[@]}" |
    python3 -c '
import json, sys
scene = sys.argv[1]
names = {"model": "stereowalk model", "opencv_stereobm": "OpenCV StereoBM",
         "opencv_stereosgbm": "OpenCV StereoSGBM"}
for key, m in json.load(sys.stdin).items():
    print("| %s | %s | %.2f | %.2f | %.1f | %.3f |" % (scene, names[key], 100 * m["bad1"],
          100 * m["bad2"], 100 * m["density"], m["rms_subpixel"]))
' "$scene"
done
