#!/usr/bin/env bash
# Lints the RTL: `verilator --lint-only -Wall` on every rtl/*.sv (each file's module as the top,
# its submodules found in rtl/), then Yosys generic synthesis of stereo_pixel_finish. Exits
# non-zero on any warning or error of either tool.
# Usage: scripts/lint.sh [GENERATED_DIR]
#   GENERATED_DIR holds stereo_fixed_point.vh and stereo_rsqrt_lut.memh (the build's
#   rtl/generated; default build/release/rtl/generated, configured and generated if missing).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
gen=${1:-}
if [ -z "$gen" ]; then
  gen=$root/build/release/rtl/generated
  if [ ! -f "$gen/stereo_fixed_point.vh" ] || [ ! -f "$gen/stereo_rsqrt_lut.memh" ]; then
    cd "$root"
    [ -f build/release/build.ninja ] || cmake --preset release >/dev/null
    cmake --build --preset release --target stereowalk_hw_tables >/dev/null
  fi
fi
for f in stereo_fixed_point.vh stereo_rsqrt_lut.memh; do
  if [ ! -f "$gen/$f" ]; then
    echo "lint: $gen/$f is missing" >&2
    exit 2
  fi
done
gen=$(cd "$gen" && pwd)

status=0
sources=("$root"/rtl/*.sv)
for src in "${sources[@]}"; do
  top=$(basename "$src" .sv)
  if ! out=$(verilator --lint-only -Wall "$root/rtl/lint.vlt" -I"$gen" -y "$root/rtl" \
      --top-module "$top" "$src" 2>&1) || [ -n "$out" ]; then
    echo "lint: verilator: $top" >&2
    printf '%s\n' "$out" >&2
    status=1
  fi
done

# Yosys reads $readmemh paths relative to its working directory: run it in the generated dir.
if ! out=$(cd "$gen" && yosys -q -p "read_verilog -sv -I$gen ${sources[*]}; \
    synth -top stereo_pixel_finish" 2>&1) || [ -n "$out" ]; then
  echo "lint: yosys: synth -top stereo_pixel_finish" >&2
  printf '%s\n' "$out" >&2
  status=1
fi

[ $status -eq 0 ] && echo "lint: ${#sources[@]} files clean (verilator -Wall, yosys synth)"
exit $status
