#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Lints the RTL: `verilator --lint-only -Wall --assert` (the assertions as the tests build
# them) on every rtl/*.sv and on the generated register block stereo_regs.sv (each file's
# module as the top, its submodules found in rtl/ and the generated dir), then Yosys generic
# synthesis of stereo_pixel_finish, stereo_regs, stereo_mcu_bus, the engine (inside its
# AXI4-Stream wrapper stereo_engine_axis) and the rectifier (also on its own) at reduced
# sizes. Exits non-zero on any warning or error of either tool.
# Usage: scripts/lint.sh [GENERATED_DIR]
#   GENERATED_DIR holds stereo_fixed_point.vh, stereo_regs.vh and
#   stereo_regs.sv (the build's rtl/generated; default build/release/rtl/generated, configured
#   and generated if missing).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
# shellcheck source=scripts/rtl_generated.sh
. "$root/scripts/rtl_generated.sh"
gen=$(rtl_generated_dir "$root" lint "${1:-}")

status=0
sources=("$root"/rtl/*.sv "$gen/stereo_regs.sv")
for src in "${sources[@]}"; do
  top=$(basename "$src" .sv)
  if ! out=$(verilator --lint-only -Wall --assert "$root/rtl/lint.vlt" -I"$gen" -y "$root/rtl" \
      -y "$gen" --top-module "$top" "$src" 2>&1) || [ -n "$out" ]; then
    echo "lint: verilator: $top" >&2
    printf '%s\n' "$out" >&2
    status=1
  fi
done

# The whole engine is synthesized at a reduced size (the full one is scripts/synth.sh's job),
# once, inside stereo_engine_axis (which passes its parameters on to stereo_engine).
synth_tops=(stereo_pixel_finish stereo_regs stereo_mcu_bus stereo_engine_axis stereo_rectifier)
script="read_verilog -sv -I$gen ${sources[*]}; design -save read"
for top in "${synth_tops[@]}"; do
  script+="; design -load read"
  if [ "$top" = stereo_engine_axis ]; then
    script+="; chparam -set Width 24 -set Height 24 -set FifoDepth 16 -set AxisFifoDepth 16"
    script+=" -set BandRows 8 stereo_engine_axis"  # the rectifier needs a grid row (16 lines)
  fi
  if [ "$top" = stereo_rectifier ]; then
    script+="; chparam -set Width 40 -set Height 24 -set BandRows 8 stereo_rectifier"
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
