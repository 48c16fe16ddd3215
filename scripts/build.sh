#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Configures (once) and builds one preset (default: release). Usage: scripts/build.sh [PRESET]
# Quiet on success apart from compiler warnings; the full log on failure.
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${1:-release}
log=$(mktemp)
trap 'rm -f "$log"' EXIT
if [ ! -f "build/$preset/build.ninja" ]; then
  if ! cmake --preset "$preset" >"$log" 2>&1; then cat "$log"; exit 1; fi
fi
if ! cmake --build --preset "$preset" -- -j"$(nproc)" >"$log" 2>&1; then
  cat "$log"
  exit 1
fi
grep -E 'warning:' "$log" || true
