#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The main job: installs what is missing, builds, and walks the simulated robot across the
# ROBODEX stage (the paper's figure 10) seeing only through the simulated stereo board with the
# Verilated RTL as its FPGA. Usage: scripts/demo.sh [OUT_DIR=out/demo] [ENGINE=rtl]
# (ENGINE=model runs the bit-accurate model instead: the same frames, about 10x faster.)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/deps.sh
scripts/build.sh release
out=${1:-out/demo}
engine=${2:-rtl}
bin=build/release/sim/cli/stereowalk
status=0
"$bin" nav --world robodex --engine "$engine" --out "$out" || status=$?
echo "demo: outputs in $out:"
echo "  metrics.json      reached, collisions, clearance, path length, frames, time per stage"
echo "  run.avi           camera image | disparity | grid with the plan (any video player)"
echo "  snapshots/*.png   the grid with the planned path every 30 frames (figure 11 style)"
echo "  map.png           the final grid; map.yaml + map.pgm: the same for ROS map_server"
echo "  trajectory.csv    true and estimated pose, head angles and clearance per frame"
exit "$status"
