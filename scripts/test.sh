#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Installs what is missing, builds, and runs the whole test suite. Usage: scripts/test.sh [PRESET]
# Prints how long each phase took (CI keeps the whole run well under 20 minutes).
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${1:-release}
phase_start=$SECONDS
phase() {  # phase NAME: the time since the last phase
  echo "test.sh [$preset]: $1 took $((SECONDS - phase_start)) s"
  phase_start=$SECONDS
}
scripts/deps.sh
phase "dependencies"
scripts/build.sh "$preset"
phase "build"
ctest --preset "$preset"
phase "tests"
# libFuzzer on the firmware's packet handling, bounded (it is built with its own ASan + UBSan,
# so once per CI run: with the release suite).
if [ "$preset" != asan ]; then
  scripts/fuzz_firmware.sh 30 "build/$preset/regmap/generated"
  phase "fuzzing"
fi
