#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Formal proofs of the RTL with Yosys's SMT flow (yosys-smtbmc, solver z3): a harness of
# tests/formal/ read with `read_verilog -formal -sv`, then the base case (bounded model check
# from reset, DEPTH steps) and the induction step (DEPTH steps from any state that satisfies
# the assertions) of k-induction.
# Usage: scripts/formal.sh [-g GENERATED_DIR] [-o OUT_DIR] [-k DEPTH] PROOF [BUG]
#   DEPTH  the k of k-induction (default: the proof's); with BUG, the bound of the search for a
#          counterexample (default: the proof's bug depth, long enough for the bus to write)
#   PROOF  result_fifo (rtl/stereo_result_fifo.sv) or regs (stereo_mcu_bus, the generated
#          stereo_regs and stereo_param_set)
#   BUG    a seeded bug (`define STEREOWALK_FORMAL_BUG_<BUG>): the script then checks the proof
#          is not vacuous, and succeeds only when the base case finds a counterexample (its
#          trace: OUT_DIR/PROOF-BUG.vcd). RO_WRITE, RO_READ and PENDING mutate a copy of the
#          generated stereo_regs.sv (generated code has no hooks; see below).
#   GENERATED_DIR as scripts/lint.sh's (stereo_fixed_point.vh, stereo_regs.vh, stereo_regs.sv).
# Exits 0 when the proof holds (or, with BUG, fails as it must), 1 otherwise, 2 on usage.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
# shellcheck source=scripts/rtl_generated.sh
. "$root/scripts/rtl_generated.sh"

gen_arg= out= depth=
while getopts "g:o:k:" opt; do
  case $opt in
    g) gen_arg=$OPTARG ;;
    o) out=$OPTARG ;;
    k) depth=$OPTARG ;;
    *) exit 2 ;;
  esac
done
shift $((OPTIND - 1))
proof=${1:-}
bug=${2:-}
gen=$(rtl_generated_dir "$root" formal "$gen_arg")
out=${out:-$(mktemp -d)}
mkdir -p "$out"
name=$proof${bug:+-$bug}

case $proof in
  result_fifo)
    sources=("$root/rtl/stereo_result_fifo.sv" "$root/tests/formal/formal_result_fifo.sv")
    top=formal_result_fifo
    proof_depth=8 bug_depth=12 ;;
  regs)
    regs_sv=$gen/stereo_regs.sv
    # Seeded bugs of the generated block, as edits of a copy:
    #   RO_WRITE  a write to NUM_UNITS (ro) lands in SCRATCH as well
    #   RO_READ   STATUS.SYNC_LOST reads SCRATCH's bit 3
    #   PENDING   a shadowed write in a commit clock leaves PARAMS_PENDING clear
    edit=
    case $bug in
      RO_WRITE) edit="s|8'h0F: begin  // SCRATCH|8'h0E, 8'h0F: begin|" ;;
      RO_READ) edit='s|\[3\] = status_sync_lost_i;|[3] = scratch_q[3];|' ;;
      PENDING) edit='s|if (shadow_write) begin|if (shadow_write \&\& !commit_i) begin|' ;;
    esac
    if [ -n "$edit" ]; then
      regs_sv=$out/stereo_regs_$bug.sv
      sed "$edit" "$gen/stereo_regs.sv" >"$regs_sv"
      if cmp -s "$regs_sv" "$gen/stereo_regs.sv"; then
        echo "formal: the $bug mutation no longer applies to $gen/stereo_regs.sv" >&2
        exit 1
      fi
    fi
    sources=("$root/rtl/stereo_mcu_bus.sv" "$regs_sv" "$root/rtl/stereo_param_set.sv"
             "$root/tests/formal/formal_regs.sv")
    top=formal_regs
    proof_depth=6 bug_depth=16 ;;
  *)
    echo "usage: scripts/formal.sh [-g DIR] [-o DIR] [-k DEPTH] result_fifo|regs [BUG]" >&2
    exit 2 ;;
esac
if [ -n "$bug" ]; then depth=${depth:-$bug_depth}; else depth=${depth:-$proof_depth}; fi

# SYNTHESIS: the RTL's simulation assertions (`ifndef SYNTHESIS, concurrent, for Verilator) are
# left out; its `ifdef FORMAL blocks and the harness hold the formal ones.
defines=-DSYNTHESIS
[ -n "$bug" ] && defines+=" -DSTEREOWALK_FORMAL_BUG_$bug"
smt2=$out/$name.smt2
yosys -q -l "$out/$name.yosys.log" -p "read_verilog -formal -sv $defines -I$gen ${sources[*]};
  prep -top $top; async2sync; dffunmap; write_smt2 -wires $smt2"

# --unroll: z3 4.8 stalls (minutes at step 0) on the quantified step functions of the default
# encoding; unrolled, each proof takes about a second.
smtbmc() { yosys-smtbmc -s z3 --unroll "$@"; }
base() { smtbmc -t "$depth" "$@" "$smt2"; }
if [ -n "$bug" ]; then
  if base --dump-vcd "$out/$name.vcd" >"$out/$name.base.log" 2>&1; then
    echo "formal: $name: the proof still holds with the seeded bug (vacuous?)" >&2
    tail -3 "$out/$name.base.log" >&2
    exit 1
  fi
  if ! grep -q "Assert failed" "$out/$name.base.log"; then
    echo "formal: $name: yosys-smtbmc failed without a counterexample" >&2
    tail -20 "$out/$name.base.log" >&2
    exit 1
  fi
  echo "formal: $name: fails as it must, step $(grep -a -o "Checking assertions in step [0-9]*" \
    "$out/$name.base.log" | tail -1 | grep -o "[0-9]*$"): $(grep -a "Assert failed" \
    "$out/$name.base.log" | sed 's/^.*Assert failed in //' | tr '\n' ' ')"
  exit 0
fi
if ! base >"$out/$name.base.log" 2>&1; then
  echo "formal: $name: base case failed (depth $depth)" >&2
  grep -E "Assert failed|failed|Error" "$out/$name.base.log" >&2 ||
    tail -20 "$out/$name.base.log" >&2
  exit 1
fi
if ! smtbmc -i -t "$depth" "$smt2" >"$out/$name.induction.log" 2>&1; then
  echo "formal: $name: induction step failed (depth $depth)" >&2
  grep -E "Assert failed|failed|Error" "$out/$name.induction.log" >&2 ||
    tail -20 "$out/$name.induction.log" >&2
  exit 1
fi
echo "formal: $name: proven by $depth-induction"
