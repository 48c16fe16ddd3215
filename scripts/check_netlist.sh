#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Synthesizes the camera input + datapath (tests/rtl/tb_stereo_core.sv) with Yosys at a small
# size, verilates the gate-level netlist and runs tests/rtl/test_core.cpp against it: checks
# that Yosys reads the RTL as Verilator does (bit-exact with the model after synthesis too).
# Slow (minutes), so not part of ctest.
# Usage: scripts/check_netlist.sh [GENERATED_DIR] [WIDTH HEIGHT]   (64 units, the only build)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
width=${2:-40}
height=${3:-20}
units=64
# shellcheck source=scripts/rtl_generated.sh
. "$root/scripts/rtl_generated.sh"
gen=$(rtl_generated_dir "$root" check_netlist "${1:-}")
window=$(sed -n 's/^STEREOWALK_WINDOW:STRING=//p' "$gen/../../CMakeCache.txt" 2>/dev/null || echo 9)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
core=(stereo_input_sync stereo_census stereo_line_delay stereo_cost_unit stereo_min_search
      stereo_lr_check stereo_pixel_finish stereo_core)
sources=()
for m in "${core[@]}"; do sources+=("$root/rtl/$m.sv"); done
sources+=("$root/tests/rtl/tb_stereo_core.sv")

echo "check_netlist: yosys synth of tb_stereo_core (${width}x${height}, window $window, $units units)"
(cd "$gen" && yosys -q -p "read_verilog -sv -I$gen ${sources[*]}; \
  chparam -set Width $width -set Height $height -set Window $window -set NumUnits $units tb_stereo_core; \
  synth -flatten -top tb_stereo_core; write_verilog -noattr $work/netlist.v") 2>&1 \
  | grep -Ev 'Replacing memory .*_(q|view) with list of registers' || true

echo "check_netlist: verilating the netlist with tests/rtl/test_core.cpp"
inc=$(ls -d /usr/include/gtest >/dev/null 2>&1 && echo /usr/include)
verilator --cc --exe --build -j 2 -Wno-fatal -Wno-lint -Wno-style --x-assign unique --x-initial unique \
  --top-module tb_stereo_core -Mdir "$work/obj" -o test_core_netlist \
  -CFLAGS "-std=c++20 -O1 -I$root/hls_cpp/include -I$root/tests/rtl -I$inc \
    -I$gen/../../regmap/generated -DSTEREOWALK_TB_WIDTH=$width -DSTEREOWALK_TB_HEIGHT=$height \
    -DSTEREOWALK_TB_WINDOW=$window -DSTEREOWALK_TB_UNITS=$units" \
  -LDFLAGS "-lgtest -lgtest_main -lpthread" \
  "$work/netlist.v" "$root/tests/rtl/test_core.cpp" "$root/hls_cpp/src/stereo_model.cpp" >"$work/build.log" 2>&1 \
  || { tail -30 "$work/build.log" >&2; exit 1; }
"$work/obj/test_core_netlist"
