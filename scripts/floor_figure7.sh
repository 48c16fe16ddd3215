#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The paper's figure 7: the floor extracted by randomized Hough transform in random rendered
# scenes, the simulated robot's joint sensors off by +-2 degrees each, scored against ground
# truth by range band, beside the plane kinematics alone gives. Prints the table and writes
# floor_histograms.png and floor_evaluation.json.
# Usage: [SCENES=30] [SEED=1] scripts/floor_figure7.sh [OUT_DIR]   (default out/floor; a
# relative OUT_DIR is taken from the repository root)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh release >&2   # stdout: the table only; a failed build still shows its log
bin=build/release/sim/cli/stereowalk
out=${1:-out/floor}
"$bin" evaluate-floor --scenes "${SCENES:-30}" --seed "${SEED:-1}" --calibration-error 2 \
  --out "$out"
echo "floor_figure7: histograms in $out/floor_histograms.png (numbers in $out/floor_evaluation.json)"
