#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite. Usage: scripts/test.sh [PRESET]
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${1:-release}
scripts/deps.sh
scripts/build.sh "$preset"
ctest --preset "$preset"
# libFuzzer on the firmware's packet handling, bounded (it is built with its own ASan + UBSan,
# so once per CI run: with the release suite).
if [ "$preset" != asan ]; then
  scripts/fuzz_firmware.sh 60 "build/$preset/regmap/generated"
fi
