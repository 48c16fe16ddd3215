#!/usr/bin/env bash
# Lints the RTL: `verilator --lint-only -Wall` on every rtl/*.sv and on the generated register
# block stereo_regs.sv (each file's module as the top, its submodules found in rtl/ and the
# generated dir), then Yosys generic synthesis of stereo_pixel_finish, stereo_regs and
# stereo_mcu_bus. Exits non-zero on any warning or error of either tool.
# Usage: scripts/lint.sh [GENERATED_DIR]
#   GENERATED_DIR holds stereo_fixed_point.vh, stereo_rsqrt_lut.memh, stereo_regs.vh and
#   stereo_regs.sv (the build's rtl/generated; default build/release/rtl/generated, configured
#   and generated if missing).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
gen=${1:-}
if [ -z "$gen" ]; then
  gen=$root/build/release/rtl/generated
  if [ ! -f "$gen/stereo_fixed_point.vh" ] || [ ! -f "$gen/stereo_rsqrt_lut.memh" ] ||
     [ ! -f "$gen/stereo_regs.vh" ] || [ ! -f "$gen/stereo_regs.sv" ]; then
    cd "$root"
    [ -f build/release/build.ninja ] || cmake --preset release >/dev/null
    cmake --build --preset release --target stereowalk_hw_tables stereowalk_regs_rtl >/dev/null
  fi
fi
for f in stereo_fixed_point.vh stereo_rsqrt_lut.memh stereo_regs.vh stereo_regs.sv; do
  if [ ! -f "$gen/$f" ]; then
    echo "lint: $gen/$f is missing" >&2
    exit 2
  fi
done
gen=$(cd "$gen" && pwd)

status=0
sources=("$root"/rtl/*.sv "$gen/stereo_regs.sv")
for src in "${sources[@]}"; do
  top=$(basename "$src" .sv)
  if ! out=$(verilator --lint-only -Wall "$root/rtl/lint.vlt" -I"$gen" -y "$root/rtl" -y "$gen" \
      --top-module "$top" "$src" 2>&1) || [ -n "$out" ]; then
    echo "lint: verilator: $top" >&2
    printf '%s\n' "$out" >&2
    status=1
  fi
done

# Yosys reads $readmemh paths relative to its working directory: run it in the generated dir.
# The whole engine is synthesized at a reduced size (the full one is scripts/synth.sh's job).
synth_tops=(stereo_pixel_finish stereo_regs stereo_mcu_bus stereo_engine)
script="read_verilog -sv -I$gen ${sources[*]}; design -save read"
for top in "${synth_tops[@]}"; do
  script+="; design -load read"
  if [ "$top" = stereo_engine ]; then
    script+="; chparam -set Width 24 -set Height 12 -set NumUnits 2 -set FifoDepth 16 stereo_engine"
  fi
  script+="; synth -top $top"
done
# Waived: Yosys tells of every unpacked array it builds from flip-flops; for shift registers and
# pipeline arrays (named *_q, *_view) that is the intent. RAMs are named *mem* and stay reported.
waive='^Warning: Replacing memory \\[A-Za-z0-9_]*_(q|view) with list of registers'
if raw=$(cd "$gen" && yosys -q -p "$script" 2>&1); then yosys_status=0; else yosys_status=$?; fi
out=$(printf '%s\n' "$raw" | grep -Ev "$waive" || true)
if [ "$yosys_status" -ne 0 ] || [ -n "$out" ]; then
  echo "lint: yosys: synth -top ${synth_tops[*]}" >&2
  printf '%s\n' "$out" >&2
  status=1
fi

[ $status -eq 0 ] && echo "lint: ${#sources[@]} files clean (verilator -Wall, yosys synth)"
exit $status
