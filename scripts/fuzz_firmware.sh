#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Fuzzes the firmware's serial link with libFuzzer: firmware/src (C) on the test board of
# tests/firmware (FPGA registers, two camera sensors), oracle in tests/firmware/fuzz_link.hpp.
# Builds with clang (-fsanitize=fuzzer,address,undefined) in a temporary directory, runs on a copy
# of tests/firmware/fuzz_corpus for a bounded time, prints one summary line; on a crash, a hang
# or an oracle failure prints the log, keeps the reproducer and exits non-zero.
#
# Usage: scripts/fuzz_firmware.sh [SECONDS] [REGMAP_GENERATED_DIR]
#   SECONDS               -max_total_time (default 60)
#   REGMAP_GENERATED_DIR  a build's regmap/generated (holds stereowalk/regmap/*.h*); default:
#                         generated from regmap/*.toml into the temporary directory
# Environment: FUZZ_CC, FUZZ_CXX (default clang, clang++); FUZZ_KEEP=1 keeps the directory.
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD
seconds=${1:-60}
generated=${2:-}
cc=${FUZZ_CC:-clang}
cxx=${FUZZ_CXX:-clang++}

work=$(mktemp -d "${TMPDIR:-/tmp}/fuzz_firmware.XXXXXX")
keep=${FUZZ_KEEP:-0}
trap '[ "$keep" = 1 ] || rm -rf "$work"' EXIT

if [ -z "$generated" ]; then
  generated=$work/generated
  mkdir -p "$generated/stereowalk/regmap"
  python3 regmap/gen_regmap.py regmap/stereo_regs.toml \
    --c "$generated/stereowalk/regmap/stereo_regs.h" \
    --cpp "$generated/stereowalk/regmap/stereo_regs.hpp"
  python3 regmap/gen_regmap.py regmap/camera_regs.toml \
    --c "$generated/stereowalk/regmap/camera_regs.h" \
    --cpp "$generated/stereowalk/regmap/camera_regs.hpp" --cpp-namespace stereowalk::regmap::camera
fi
for h in stereo_regs.h stereo_regs.hpp camera_regs.h camera_regs.hpp; do
  if [ ! -f "$generated/stereowalk/regmap/$h" ]; then
    echo "fuzz_firmware: $generated/stereowalk/regmap/$h is missing" >&2
    exit 1
  fi
done

includes=(-I"$repo/firmware/include" -I"$repo/firmware/port/host/include" -I"$repo/sim/board/include"
  -I"$repo/hls_cpp/include" -I"$generated" -I"$repo/tests/firmware")
sanitize=(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
coverage=(-fsanitize=fuzzer-no-link)
common=(-g -O1 -Wall -Wextra "${sanitize[@]}" "${includes[@]}" -DSTEREOWALK_WINDOW=7)

# Compiles in parallel; the firmware, the host port, the board and the harness are instrumented
# for coverage, the model (only EngineParams::defaults() is used) is not.
mkdir -p "$work/obj"
pids=()
compile() {  # LOG OBJ COMMAND...
  local log=$1 obj=$2
  shift 2
  "$@" -c -o "$obj" >"$log" 2>&1 &
  pids+=($!)
}
objs=()
for src in firmware/src/*.c; do
  obj=$work/obj/$(basename "$src" .c).o
  compile "$obj.log" "$obj" "$cc" -std=c99 -x c "${common[@]}" "${coverage[@]}" "$repo/$src"
  objs+=("$obj")
done
for src in firmware/port/host/host_port.cpp sim/board/src/fpga_registers.cpp tests/firmware/fuzz_link.cpp; do
  obj=$work/obj/$(basename "$src" .cpp).o
  compile "$obj.log" "$obj" "$cxx" -std=c++20 "${common[@]}" "${coverage[@]}" -DFUZZ_LINK_LIBFUZZER \
    "$repo/$src"
  objs+=("$obj")
done
# The model's sources the register block needs (EngineParams; the map RAM's grids).
for src in hls_cpp/src/stereo_model.cpp hls_cpp/src/rectify.cpp; do
  obj=$work/obj/$(basename "$src" .cpp).o
  compile "$obj.log" "$obj" "$cxx" -std=c++20 "${common[@]}" "$repo/$src"
  objs+=("$obj")
done
failed=0
for pid in "${pids[@]}"; do wait "$pid" || failed=1; done
if [ "$failed" -ne 0 ]; then
  cat "$work"/obj/*.log >&2
  exit 1
fi
cat "$work"/obj/*.log | grep -E 'warning:' >&2 || true
if ! "$cxx" -fsanitize=fuzzer,address,undefined "${objs[@]}" -o "$work/fuzz_link" >"$work/link.log" 2>&1; then
  cat "$work/link.log" >&2
  exit 1
fi

cp -r tests/firmware/fuzz_corpus "$work/corpus"
mkdir -p "$work/artifacts"
status=0
"$work/fuzz_link" -max_total_time="$seconds" -timeout=2 -rss_limit_mb=1024 -print_final_stats=1 \
  -artifact_prefix="$work/artifacts/" "$work/corpus" >"$work/fuzz.log" 2>&1 || status=$?
if [ "$status" -ne 0 ] || [ -n "$(ls -A "$work/artifacts")" ]; then
  keep=1
  tail -n 60 "$work/fuzz.log" >&2
  echo "fuzz_firmware: FAILED (exit $status); reproducers in $work/artifacts:" >&2
  ls "$work/artifacts" >&2
  echo "  rerun one: $work/fuzz_link $work/artifacts/<file>" >&2
  exit 1
fi

# "#123456<TAB>DONE   cov: 512 ft: 1400 corp: 180/4Kb lim: 200 exec/s: 20576 rss: 60Mb"
done_line=$(grep -E '^#[0-9]+[[:space:]]+DONE' "$work/fuzz.log" | tail -n 1 || true)
runs=$(sed -nE 's/^#([0-9]+).*/\1/p' <<<"$done_line")
cov=$(sed -nE 's/.* cov: ([0-9]+).*/\1/p' <<<"$done_line")
ft=$(sed -nE 's/.* ft: ([0-9]+).*/\1/p' <<<"$done_line")
corp=$(sed -nE 's/.* corp: ([0-9]+).*/\1/p' <<<"$done_line")
eps=$(sed -nE 's/.* exec\/s: ([0-9]+).*/\1/p' <<<"$done_line")
echo "fuzz_firmware: ${runs:-?} runs in ${seconds} s (${eps:-?} exec/s), cov ${cov:-?} ft ${ft:-?}," \
  "corpus ${corp:-?} inputs, no crash"
