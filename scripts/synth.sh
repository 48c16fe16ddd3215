#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Resource estimate of the whole FPGA: Yosys 0.23 `synth_xilinx -family xc7` (7-series) of
# stereo_engine at its default parameters; writes docs/resources.md (generated; do not edit):
# resources, per-module breakdown, memory mapping, DSP pipelining, logic depth (`ltp`) and the
# comparison with AMD's published Vitis Vision StereoBM figures.
#
# Two Yosys runs, one after the other:
#   kept  the modules in `keep` below stay separate netlists (keep_hierarchy), the rest is
#         flattened into the top: each kept module is synthesized once and counted once per
#         instance. The per-module table and the memory mapping.
#   flat  `synth_xilinx -flatten`: the whole engine as one netlist, optimized across every
#         module boundary (the 64 units' identical registers merged, the configuration's
#         constants propagated). The totals, the DSP registers and the logic depth.
#
# Usage: scripts/synth.sh [--quick] [GENERATED_DIR]
#   --quick: only the kept run; its sum is then the total (a few percent high, see the doc).
#   GENERATED_DIR holds stereo_fixed_point.vh, stereo_regs.vh and
#   stereo_regs.sv (the build's rtl/generated; default build/release/rtl/generated, configured
#   and generated if missing). Yosys runs under `nice`, one run at a time: about 10 + 14 minutes
#   on one core (--quick: 10). SYNTH_WORK=DIR keeps the Yosys scripts, logs and outputs in DIR.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
quick=0
if [ "${1:-}" = --quick ]; then
  quick=1
  shift
fi
# shellcheck source=scripts/rtl_generated.sh
. "$root/scripts/rtl_generated.sh"
gen=$(rtl_generated_dir "$root" synth "${1:-}")
command -v yosys >/dev/null || { echo "synth: yosys not found" >&2; exit 2; }
command -v python3 >/dev/null || { echo "synth: python3 not found" >&2; exit 2; }

out=$root/docs/resources.md
if [ -n "${SYNTH_WORK:-}" ]; then
  mkdir -p "$SYNTH_WORK"
  work=$(cd "$SYNTH_WORK" && pwd)
else
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
fi
[ -d "$work" ] || { echo "synth: no work directory" >&2; exit 2; }

top=stereo_engine
keep=(stereo_census stereo_cost_unit stereo_line_delay stereo_min_search stereo_lr_check
      stereo_pixel_finish stereo_bt656_formatter stereo_rectifier)
sources=("$root"/rtl/*.sv "$gen/stereo_regs.sv")
keep_patterns=()
for m in "${keep[@]}"; do keep_patterns+=("*$m"); done
synth="synth_xilinx -family xc7 -noiopad -flatten -top $top"
# Flip-flops, shift registers, RAMs and the clock buffer: the ends of a combinational path.
seq_cells='t:FD* t:RAMB18E1 t:RAMB36E1 t:SRL16E t:SRLC32E t:RAM32M t:RAM64M t:RAM*X1S t:RAM*X1D t:BUFG'
# DSP registers and logic depth, on the netlist flattened after synthesis.
figures_ys=(
  "setattr -mod -unset keep_hierarchy *"
  "flatten"
  "tee -q -o $work/dsp_all.txt select -count t:DSP48E1"
  "tee -q -o $work/dsp_nomp.txt select -count t:DSP48E1 r:MREG=0 %i r:PREG=0 %i"
  "tee -q -o $work/dsp_noreg.txt select -count t:DSP48E1 r:AREG=0 %i r:BREG=0 %i r:MREG=0 %i r:PREG=0 %i"
  "delete $seq_cells"
  "tee -q -o $work/ltp_dsp.txt ltp"
  "delete t:DSP48E1"
  "tee -q -o $work/ltp.txt ltp"
)

{
  echo "read_verilog -sv -I$gen ${sources[*]}"
  echo "hierarchy -check -top $top"
  echo "setattr -mod -set keep_hierarchy 1 ${keep_patterns[*]}"
  echo "$synth"
  echo "tee -q -o $work/kept_stat.json stat -json -tech xilinx -top $top"
  [ $quick -eq 0 ] || printf '%s\n' "${figures_ys[@]}"
} >"$work/kept.ys"
{
  echo "read_verilog -sv -I$gen ${sources[*]}"
  echo "$synth"
  echo "tee -q -o $work/flat_stat.json stat -json -tech xilinx -top $top"
  printf '%s\n' "${figures_ys[@]}"
} >"$work/flat.ys"

run_yosys() {  # NAME: runs NAME.ys into NAME.log, its seconds into NAME.seconds (all in $work)
  local name=$1 t0
  echo "synth: yosys $name run (log: $work/$name.log) ..." >&2
  t0=$(date +%s)
  if ! (cd "$gen" && nice yosys -q -l "$work/$name.log" -s "$work/$name.ys" >/dev/null 2>&1); then
    echo "synth: yosys $name run failed; the end of its log:" >&2
    tail -n 40 "$work/$name.log" >&2
    exit 1
  fi
  echo $(( $(date +%s) - t0 )) >"$work/$name.seconds"
}
rm -f "$work/kept.seconds" "$work/flat.seconds" "$work/kept_stat.json" "$work/flat_stat.json"
run_yosys kept
[ $quick -eq 1 ] || run_yosys flat

python3 - "$work" "$out" "$root" "$top" "${keep[@]}" <<'PY'
import json, re, sys
from pathlib import Path

work, out, root, top = Path(sys.argv[1]), Path(sys.argv[2]), Path(sys.argv[3]), sys.argv[4]
keep = sys.argv[5:]
quick = not (work / "flat_stat.json").exists()
seconds = {n: int((work / f"{n}.seconds").read_text()) for n in ("kept", "flat")
           if (work / f"{n}.seconds").exists()}
logs = {n: (work / f"{n}.log").read_text(errors="replace") for n in seconds}


def base(name):  # "$paramod$<hash>\stereo_cost_unit" -> "stereo_cost_unit"
    return name.split("\\")[-1]


def load_stat(fname):
    stat = json.loads((work / fname).read_text())["modules"]
    return {base(n): m["num_cells_by_type"] for n, m in stat.items()}


def inclusive(modules, name):
    total = {}
    for cell, n in modules[name].items():
        sub = base(cell)
        if sub in modules:
            for c, k in inclusive(modules, sub).items():
                total[c] = total.get(c, 0) + n * k
        else:
            total[cell] = total.get(cell, 0) + n
    return total


LUTRAM_LUTS = {"RAM32M": 4, "RAM64M": 4, "RAM32X1D": 2, "RAM64X1D": 2, "RAM128X1D": 4,
               "RAM32X1S": 1, "RAM64X1S": 1, "RAM128X1S": 2, "RAM256X1S": 4}
KNOWN = {"SRL16E", "SRLC32E", "FDRE", "FDSE", "FDCE", "FDPE", "CARRY4", "MUXF7", "MUXF8", "INV",
         "RAMB18E1", "RAMB36E1", "DSP48E1", "BUFG"} | set(LUTRAM_LUTS)


def figures(c):
    g = lambda k: c.get(k, 0)
    luts = {f"LUT{i}": g(f"LUT{i}") for i in range(1, 7)}
    f = {
        "lut_logic": sum(luts.values()),
        "srl": g("SRL16E") + g("SRLC32E"),
        "lutram": sum(g(k) * w for k, w in LUTRAM_LUTS.items()),
        "ff": g("FDRE") + g("FDSE") + g("FDCE") + g("FDPE"),
        "carry4": g("CARRY4"), "muxf7": g("MUXF7"), "muxf8": g("MUXF8"), "inv": g("INV"),
        "ramb18": g("RAMB18E1"), "ramb36": g("RAMB36E1"), "dsp": g("DSP48E1"),
    }
    f["lut_total"] = f["lut_logic"] + f["srl"] + f["lutram"]
    f["bram36"] = f["ramb36"] + f["ramb18"] / 2
    f.update(luts)
    f["other"] = {k: v for k, v in c.items() if k not in KNOWN and k not in luts}
    return f


kept_modules = load_stat("kept_stat.json")
kept_total = figures(inclusive(kept_modules, top))
total = kept_total if quick else figures(inclusive(load_stat("flat_stat.json"), top))

# ---- configuration: the top's parameter defaults, as the RTL has them --------------------------
engine_sv = (root / "rtl" / "stereo_engine.sv").read_text()
params = dict(re.findall(r"parameter\s+integer\s+(\w+)\s*=\s*(\d+)\s*;", engine_sv))
units = int(params.get("NumUnits", 64))

# ---- memories: the kept run's table (one line per module); every run checked -----------------
MEM_RE = re.compile(r"^mapping memory (\S+) via (\S+)$|^using FF mapping for memory (\S+)$", re.M)
KIND = {"$__XILINX_BLOCKRAM_SDP_": "block RAM (simple dual port)",
        "$__XILINX_BLOCKRAM_TDP_": "block RAM (true dual port)",
        "$__XILINX_LUTRAM_SDP_": "LUT RAM", "$__XILINX_LUTRAM_DP_": "LUT RAM",
        "$__XILINX_LUTRAM_SP_": "LUT RAM"}


def memories(log):
    rows = []
    for m in MEM_RE.finditer(log):
        name = base(m.group(1) or m.group(3))
        kind = KIND.get(m.group(2), m.group(2)) if m.group(2) else "flip-flops"
        mod, _, mem = name.rpartition(".")
        rows.append((mod, mem, kind))
    return rows


mem_rows = memories(logs["kept"])
# The RTL's RAMs and ROMs are named *mem* or rom (the rest are two-entry parameter banks, *_q).
not_bram = sorted({f"{m[0]}.{m[1]} ({m[2]})" for log in logs.values() for m in memories(log)
                   if re.search(r"mem|rom", m[1]) and "block RAM" not in m[2]})
replaced = sorted({r for log in logs.values()
                   for r in re.findall(r"Warning: Replacing memory \\(\S+) with list", log)})
not_bram += [f"{r} (registers, front end)" for r in replaced if not re.search(r"_(q|view)$", r)]

# ---- warnings, summarized -----------------------------------------------------------------------
warnings = {w for log in logs.values() for w in re.findall(r"^Warning: (.*)$", log, re.M)}
# (named after the kept run's modules; the flat run has the same memories)
resizing = sorted({re.sub(r"\.\d+\.\d+\.\w+$", "", base(w.split()[3]))
                   for w in re.findall(r"^Warning: (Resizing cell port .*)$", logs["kept"], re.M)})
other_warnings = sorted(w for w in warnings if not w.startswith(("Resizing cell port",
                                                                  "Replacing memory")))
abc_comb = max(len(re.findall(r"ABC: Warning: The network is combinational", log))
               for log in logs.values())


# ---- DSP registers, logic depth -----------------------------------------------------------------
def count(fname):
    m = re.search(r"(\d+) objects", (work / fname).read_text())
    return int(m.group(1)) if m else 0


dsp_all, dsp_nomp, dsp_noreg = count("dsp_all.txt"), count("dsp_nomp.txt"), count("dsp_noreg.txt")


def ltp(fname):
    text = (work / fname).read_text()
    m = re.search(r"Longest topological path in \S+ \(length=(-?\d+)\):", text)
    names = re.findall(r"^\s*\d+: (\S+(?: \[\d+\])?)", text, re.M)
    public = [n[1:] for n in names if n.startswith("\\")]
    scopes = []
    for n in public:
        scope = n.split(" ")[0].rsplit(".", 1)[0] if "." in n else top
        if scope not in scopes:
            scopes.append(scope)
    return {"length": int(m.group(1)) if m else None, "first": public[0] if public else "?",
            "last": public[-1] if public else "?", "scopes": scopes,
            "loops": len(re.findall(r"Detected loop", text))}


depth, depth_dsp = ltp("ltp.txt"), ltp("ltp_dsp.txt")

# ---- per-module rows (kept run) -------------------------------------------------------------
rows = []
top_cells = kept_modules[top]
for name in keep:
    inst = sum(n for cell, n in top_cells.items() if base(cell) == name)
    if name in kept_modules and inst:
        rows.append((f"`{name}`", inst, figures(inclusive(kept_modules, name))))
rows.append(("rest, flattened into the top", 1,
             figures({c: n for c, n in top_cells.items() if base(c) not in kept_modules})))


def fmt(x):
    if isinstance(x, float) and x != int(x):
        return f"{x:,.1f}"
    return f"{int(x):,}"


def pct(a, b):
    return f" ({100 * (a - b) / b:+.0f} %)" if b else ""


def minsec(s):
    return f"{s // 60} min {s % 60:02d} s"


L = []
w = L.append
w("# FPGA resources (generated)")
w("")
w("Generated by `scripts/synth.sh" + (" --quick" if quick else "") + "` (Yosys `synth_xilinx "
  "-family xc7`); do not edit, re-run the script.")
w("")
w("## What was synthesized")
w("")
cfg = ", ".join(f"{k} {v}" for k, v in params.items())
w(f"`{top}` at its default parameters ({cfg}), out of "
  "context (`-noiopad`: no I/O buffers), by Yosys 0.23 `synth_xilinx -family xc7 -flatten` "
  "(7-series: LUT6, CARRY4, DSP48E1, RAMB18E1/RAMB36E1) with its default options: block RAM, "
  "LUT RAM, shift-register and DSP inference on, no retiming. Two runs:")
w("")
if not quick:
    w("- **flat**: the whole engine as one netlist, optimized across every module boundary. The "
      "totals, the DSP registers and the logic depth below are this run's.")
w("- **kept**: " + ", ".join(f"`{m}`" for m in keep) + " stay separate netlists "
  "(`keep_hierarchy`), each synthesized once and counted once per instance; everything else "
  "(`stereo_core`'s own logic: the DISP_OFFSET delay, the 64-column right-code histories, the "
  "range mask; `stereo_input_sync`, `stereo_regs`, `stereo_mcu_bus`, `stereo_reset_sync`) is "
  "flattened into the top. The "
  "per-module table and the memory mapping are this run's. Its sum is higher than the flat "
  "run: nothing is shared or propagated across a kept module's ports, so each of the 64 units "
  "keeps its own copy of the control pipeline (valid, address, first-row/column flags) that the "
  "flat netlist merges into one, and ABC maps the smaller netlists differently (more "
  "MUXF7/MUXF8 wide functions)."
  + (" (`--quick`: only this run; its sum is the total.)" if quick else ""))
w("")
w("Run time of the script: " + ", ".join(f"{n} run {minsec(s)}" for n, s in seconds.items())
  + f" (Yosys under `nice`, one core; total {minsec(sum(seconds.values()))}).")
w("")
w("## Resources")
w("")
both = not quick
w("| resource | " + ("flat | kept (sum of the table below) | " if both else "count | ") + "notes |")
w("|---|" + ("---:|---:|" if both else "---:|") + "---|")


def line(label, key, note, show=fmt):
    if both:
        w(f"| {label} | {show(total[key])} | {show(kept_total[key])}"
          f"{pct(kept_total[key], total[key])} | {note} |")
    else:
        w(f"| {label} | {show(total[key])} | {note} |")


line("LUTs, total", "lut_total", "logic + shift registers + LUT RAM, as Vivado's \"Slice LUTs\"")
line("LUTs as logic", "lut_logic", f"LUT1 {fmt(total['LUT1'])}, LUT2 {fmt(total['LUT2'])}, "
     f"LUT3 {fmt(total['LUT3'])}, LUT4 {fmt(total['LUT4'])}, LUT5 {fmt(total['LUT5'])}, "
     f"LUT6 {fmt(total['LUT6'])} (flat)")
line("LUTs as shift registers", "srl", "SRL16E: fixed delay lines of 3..16 clocks")
line("LUTs as RAM", "lutram", "RAM32M (4 LUTs each): two-entry parameter banks")
line("INV cells", "inv", "inverters Yosys leaves as cells (before DSP, carry and RAM inputs), "
     "not in the LUT total; Vivado folds most of them into neighbouring LUTs, at most they "
     "would be LUT1s")
line("flip-flops", "ff", "FDRE/FDSE (no reset) + FDCE/FDPE (asynchronous reset)")
line("RAMB18E1", "ramb18", "18 Kb block RAM halves")
line("RAMB36E1", "ramb36", "")
line("block RAM, 36 Kb equivalents", "bram36", "RAMB36 + RAMB18 / 2")
line("DSP48E1", "dsp", "")
line("CARRY4", "carry4", "4-bit carry chains: adders, subtractors, comparators")
line("MUXF7", "muxf7", "7-input functions (ABC's wide LUTs, wide multiplexers)")
line("MUXF8", "muxf8", "8-input functions")
if total["other"]:
    w(f"| other | {', '.join(f'{k} {v}' for k, v in sorted(total['other'].items()))} | |")
w("")
w("## Per module (kept run)")
w("")
w("Per instance, submodules included; then all instances together and their share of the kept "
  "run's LUTs.")
w("")
w("| module | inst. | LUTs | FFs | RAMB18 | RAMB36 | DSP48E1 | CARRY4 | of the LUTs: SRL / LUT RAM "
  "| LUTs, all inst. | share | FFs, all inst. | DSPs, all inst. |")
w("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
for name, inst, f in rows:
    w(f"| {name} | {inst} | {fmt(f['lut_total'])} | {fmt(f['ff'])} | {fmt(f['ramb18'])} | "
      f"{fmt(f['ramb36'])} | {fmt(f['dsp'])} | {fmt(f['carry4'])} | "
      f"{fmt(f['srl'])} / {fmt(f['lutram'])} | {fmt(inst * f['lut_total'])} | "
      f"{100 * inst * f['lut_total'] / kept_total['lut_total']:.0f} % | "
      f"{fmt(inst * f['ff'])} | {fmt(inst * f['dsp'])} |")
w("")
w("## Memories (kept run)")
w("")
w("| module | memory | mapped to |")
w("|---|---|---|")
for mod, mem, kind in mem_rows:
    w(f"| `{mod}` | `{mem}` | {kind} |")
w("")
if not_bram:
    w("**Not in block RAM:** " + ", ".join(f"`{m}`" for m in not_bram) + ".")
else:
    w("Every RAM of the RTL (`mem`, `fifo_mem`, the rectifier's) is block RAM"
      + ("" if quick else ", in both runs") + "; the LUT RAM is the two-entry "
      "parameter banks of `stereo_core`. The census line RAMs (352 x 48), the 64 units' "
      "column-sum RAMs (352 x 9, one RAMB18 each), the code line delay (9 rows x 352 x 96 bits) "
      "and the 4096 x 26 FIFO; Vivado would pair RAMB18 halves into RAMB36E1 tiles, hence the "
      "36 Kb figure.")
w("")
w("## Logic depth" + (" (kept run, flattened after synthesis)" if quick else " (flat run)"))
w("")
w("Yosys's `sta` does not give a usable figure here: in 0.23 the Xilinx cell models have no "
  "timing arcs for CARRY4, MUXF7 and MUXF8, so it would skip every carry chain. The figure is "
  "`ltp` (longest topological path) on the flattened netlist after deleting every flip-flop, "
  "shift register, block RAM, LUT RAM and the clock buffer: the largest number of cells on one "
  "combinational path between two of them, each LUT, MUXF7/MUXF8, INV and CARRY4 (4 bits of "
  "carry) counting one. It is a logic-depth figure, not a timing result: no placement, routing, "
  "wire delay or clock constraint is involved, and the same number of cells can be a fast "
  "carry chain or a slow chain of LUTs.")
w("")


def depth_line(d, what):
    if d["length"] is None or d["length"] < 0:
        return f"- {what}: not found"
    s = (f"- {what}: **{d['length']} cells**, from `{d['first']}` to `{d['last']}`"
         f" (in {', '.join('`' + x + '`' for x in d['scopes'][:4])})")
    if d["loops"]:
        s += f"; ltp reported {d['loops']} combinational loops"
    return s + "."


w(depth_line(depth, "fabric logic, DSP48E1 ports ending a path too"))
w(depth_line(depth_dsp, "each DSP48E1 counted as one cell on the path (an upper bound: it "
             "treats DSPs with input registers as combinational)"))
w("")
w(f"{fmt(dsp_nomp)} of the {fmt(dsp_all)} DSP48E1 use neither the M (product) nor the P "
  f"(output) register, {fmt(dsp_noreg)} of them no internal register at all: their multiply, "
  "and for products split over two or four DSPs the cascade between them, takes place within "
  "one clock between fabric registers or the DSP's input registers. A high clock would need "
  "those registers.")
w("")
w("## Yosys messages")
w("")
w(f"- \"Replacing memory ... with list of registers\" (front end) for {len(replaced)} arrays: "
  + ", ".join(f"`{r}`" for r in replaced)
  + ": pipeline and shift-register arrays (`*_q`, `*_view`), registers by intent.")
if resizing:
    w("- \"Resizing cell port\" on the block RAM cells of " + ", ".join(f"`{r}`" for r in resizing)
      + ": unused data and write-enable bits of the RAMB18E1 ports; harmless.")
if abc_comb:
    w(f"- ABC \"The network is combinational\" ({abc_comb} times per run): ABC mapping purely "
      "combinational parts; harmless.")
for o in other_warnings:
    w(f"- `{o}`")
w("")

vv = {"lut": 19380, "ff": 20670, "bram": 13, "dsp": 7, "disp": 32}
w("## Beside AMD Vitis Vision StereoBM")
w("")
w("AMD publishes for the Vitis Vision library's `xf::cv::StereoBM` (the L2 `stereolbm` "
  "benchmark: Sobel prefilter, SAD block matching, winner-take-all with uniqueness and texture "
  "checks, sub-pixel interpolation; Alveo U200, 300 MHz, one pixel per clock, 32 disparities, "
  "32 parallel units, 1920x1080) 19,380 LUTs, 20,670 FFs, 13 BRAM and 7 DSP.")
w("")
w("| | this engine (Yosys estimate, 7-series) | Vitis Vision StereoBM (AMD, published) |")
w("|---|---:|---:|")
w(f"| LUTs | {fmt(total['lut_total'])} | {vv['lut']:,} |")
w(f"| FFs | {fmt(total['ff'])} | {vv['ff']:,} |")
w(f"| block RAM (36 Kb) | {fmt(total['bram36'])} | {vv['bram']} |")
w(f"| DSP | {fmt(total['dsp'])} | {vv['dsp']} |")
w(f"| disparities evaluated per clock | {units} | {vv['disp']} |")
w(f"| matching | 7x7 census, Hamming costs summed {params.get('Window')}x"
  f"{params.get('Window')}, left-right check | SAD of Sobel-x, 11x11 in the example's "
  "configuration |")
w(f"| frame | {params.get('Width')}x{params.get('Height')} | 1920x1080 |")
w("")
w("This is not like for like. Per pixel this engine makes two 7x7 census codes, and per "
  "disparity unit two 48-bit Hamming distances (the row entering and the row leaving the "
  "window), a column sum in block RAM and a running box over the window's columns, for "
  f"{units} disparities in parallel at one pixel per clock on a CIF frame; then a "
  f"{units}-way minimum and a second {units}-way minimum away from it, a chain of {units} "
  "running minima along the cost volume's diagonal for the left-right check, and one "
  "8 x 13 multiply (the uniqueness test). The other DSPs are the rectifier's. Their block "
  "RAM is mostly line buffers for 1920-pixel rows; ours is mostly the 64 per-unit column-sum "
  "RAMs and the code line delay. Their figures are "
  "Vivado's on UltraScale+ (LUT6, DSP48E2) after AMD's flow; ours a Yosys synthesis estimate "
  "for 7-series before Vivado's optimization, placement or timing closure, so differences of a "
  f"few tens of percent mean little. Per disparity: {total['lut_total'] / units:,.0f} LUTs and "
  f"{total['ff'] / units:,.0f} FFs here against {vv['lut'] / vv['disp']:,.0f} and "
  f"{vv['ff'] / vv['disp']:,.0f} there.")
w("")
out.write_text("\n".join(L))

print(f"synth: wrote {out}: {total['lut_total']:,} LUTs, {total['ff']:,} FFs, "
      f"{total['ramb18']} RAMB18 + {total['ramb36']} RAMB36, {total['dsp']} DSP48E1, "
      f"logic depth {depth['length']} cells; " + ", ".join(f"{n} {s} s" for n, s in seconds.items()))
if not_bram:
    print("synth: memories not in block RAM: " + ", ".join(not_bram), file=sys.stderr)
    sys.exit(1)
PY
