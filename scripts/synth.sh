#!/usr/bin/env bash
# Resource estimate of the whole FPGA: Yosys `synth_xilinx` (7-series) of stereo_engine at its
# default parameters, then the statistics, the memory mapping, the DSP pipelining and the logic
# depth (`ltp` on the flattened netlist), written to docs/resources.md (generated; do not edit).
#
# Route (one Yosys run): the modules in `keep` below stay separate netlists (keep_hierarchy), so
# the 64 identical stereo_match_unit instances are synthesized once and counted 64 times and the
# per-module table can be read from the result; everything else (stereo_core's glue,
# stereo_input_sync, the register block, ...) is flattened into the top, so that constants of the
# configuration cross those boundaries as they would in a flattening synthesis.
#
# Usage: scripts/synth.sh [GENERATED_DIR]
#   GENERATED_DIR holds stereo_fixed_point.vh, stereo_rsqrt_lut.memh, stereo_regs.vh and
#   stereo_regs.sv (the build's rtl/generated; default build/release/rtl/generated, configured
#   and generated if missing). Yosys runs under `nice`; about 8 minutes on one core.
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
    echo "synth: $gen/$f is missing" >&2
    exit 2
  fi
done
gen=$(cd "$gen" && pwd)
command -v yosys >/dev/null || { echo "synth: yosys not found" >&2; exit 2; }
command -v python3 >/dev/null || { echo "synth: python3 not found" >&2; exit 2; }

out=$root/docs/resources.md
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

top=stereo_engine
keep=(stereo_match_unit stereo_window_sums stereo_line_delay stereo_peak_search
      stereo_pixel_finish stereo_bt656_formatter)
sources=("$root"/rtl/*.sv "$gen/stereo_regs.sv")
keep_patterns=()
for m in "${keep[@]}"; do keep_patterns+=("*$m"); done
# Sequential cells, the clock buffer and LUT RAMs: the end points of a combinational path.
seq_cells='t:FD* t:RAMB18E1 t:RAMB36E1 t:SRL16E t:SRLC32E t:RAM32M t:RAM64M t:RAM*X1S t:RAM*X1D t:BUFG'

cat >"$work/synth.ys" <<EOF
read_verilog -sv -I$gen ${sources[*]}
hierarchy -check -top $top
setattr -mod -set keep_hierarchy 1 ${keep_patterns[*]}
synth_xilinx -family xc7 -noiopad -flatten -top $top
tee -q -o $work/stat.json stat -json -tech xilinx -top $top
setattr -mod -unset keep_hierarchy *
flatten
tee -q -o $work/dsp_all.txt select -count t:DSP48E1
tee -q -o $work/dsp_nomp.txt select -count t:DSP48E1 r:MREG=0 %i r:PREG=0 %i
tee -q -o $work/dsp_noreg.txt select -count t:DSP48E1 r:AREG=0 %i r:BREG=0 %i r:MREG=0 %i r:PREG=0 %i
delete $seq_cells
tee -q -o $work/ltp_dsp.txt ltp
delete t:DSP48E1
tee -q -o $work/ltp.txt ltp
EOF

echo "synth: yosys synth_xilinx -top $top (log: $work/yosys.log while it runs) ..." >&2
start=$(date +%s)
# Yosys reads $readmemh paths relative to its working directory: run it in the generated dir.
if ! (cd "$gen" && nice yosys -q -l "$work/yosys.log" -s "$work/synth.ys" >/dev/null 2>&1); then
  echo "synth: yosys failed; the end of its log:" >&2
  tail -n 40 "$work/yosys.log" >&2
  exit 1
fi
seconds=$(( $(date +%s) - start ))

python3 - "$work" "$out" "$seconds" "$root" "${keep[@]}" <<'PY'
import json, re, sys
from pathlib import Path

work, out, seconds, root = Path(sys.argv[1]), Path(sys.argv[2]), int(sys.argv[3]), Path(sys.argv[4])
keep = sys.argv[5:]
top = "stereo_engine"
log = (work / "yosys.log").read_text(errors="replace")
stat = json.loads((work / "stat.json").read_text())["modules"]

def base(name):  # "$paramod$<hash>\stereo_match_unit" -> "stereo_match_unit"
    return name.split("\\")[-1]

modules = {base(n): m["num_cells_by_type"] for n, m in stat.items()}

def inclusive(name):
    total = {}
    for cell, n in modules[name].items():
        sub = base(cell)
        if sub in modules:
            for c, k in inclusive(sub).items():
                total[c] = total.get(c, 0) + n * k
        else:
            total[cell] = total.get(cell, 0) + n
    return total

LUTRAM_LUTS = {"RAM32M": 4, "RAM64M": 4, "RAM32X1D": 2, "RAM64X1D": 2, "RAM128X1D": 4,
               "RAM32X1S": 1, "RAM64X1S": 1, "RAM128X1S": 2, "RAM256X1S": 4}

def figures(c):
    g = lambda k: c.get(k, 0)
    luts = {k: g(k) for k in ("LUT1", "LUT2", "LUT3", "LUT4", "LUT5", "LUT6")}
    f = {
        "lut_logic": sum(luts.values()),
        "srl": g("SRL16E") + g("SRLC32E"),
        "lutram": sum(g(k) * w for k, w in LUTRAM_LUTS.items()),
        "ff": g("FDRE") + g("FDSE") + g("FDCE") + g("FDPE"),
        "carry4": g("CARRY4"), "muxf7": g("MUXF7"), "muxf8": g("MUXF8"), "inv": g("INV"),
        "ramb18": g("RAMB18E1"), "ramb36": g("RAMB36E1"), "dsp": g("DSP48E1"), "bufg": g("BUFG"),
    }
    f["lut_total"] = f["lut_logic"] + f["srl"] + f["lutram"]
    f["bram36"] = f["ramb36"] + f["ramb18"] / 2
    f.update(luts)
    known = set(luts) | set(LUTRAM_LUTS) | {"SRL16E", "SRLC32E", "FDRE", "FDSE", "FDCE", "FDPE",
                                            "CARRY4", "MUXF7", "MUXF8", "INV", "RAMB18E1",
                                            "RAMB36E1", "DSP48E1", "BUFG"}
    f["other"] = {k: v for k, v in c.items() if k not in known}
    return f

total = figures(inclusive(top))

# ---- configuration: the top's parameter defaults, as the RTL has them --------------------------
engine_sv = (root / "rtl" / "stereo_engine.sv").read_text()
params = dict(re.findall(r"parameter\s+integer\s+(\w+)\s*=\s*(\d+)\s*;", engine_sv))

# ---- memories --------------------------------------------------------------------------------
mem_rows = []
for m in re.finditer(r"^mapping memory (\S+) via (\S+)$|^using FF mapping for memory (\S+)$",
                     log, re.M):
    name = m.group(1) or m.group(3)
    kind = m.group(2) or "flip-flops"
    kind = {"$__XILINX_BLOCKRAM_SDP_": "block RAM (simple dual port)",
            "$__XILINX_BLOCKRAM_TDP_": "block RAM (true dual port)",
            "$__XILINX_LUTRAM_SDP_": "LUT RAM", "$__XILINX_LUTRAM_DP_": "LUT RAM",
            "$__XILINX_LUTRAM_SP_": "LUT RAM"}.get(kind, kind)
    mod, _, mem = base(name).rpartition(".")
    mem_rows.append((mod, mem, kind))
# RAMs are named *mem* or rom (the rest are 2-entry parameter banks, *_q): all must be block RAM.
ff_rams = [r for r in mem_rows if re.search(r"mem|rom", r[1]) and "block RAM" not in r[2]]
replaced = sorted(set(re.findall(r"Warning: Replacing memory \\(\S+) with list of registers", log)))
replaced_rams = [r for r in replaced if not re.search(r"_(q|view)$", r)]

# ---- warnings, summarized -----------------------------------------------------------------------
warnings = re.findall(r"^Warning: (.*)$", log, re.M)
resizing = sorted({base(w.split()[3]).rsplit(".", 3)[0] for w in warnings
                   if w.startswith("Resizing cell port")})
other_warnings = sorted({w for w in warnings if not w.startswith("Resizing cell port")
                         and not w.startswith("Replacing memory")})
abc_comb = len(re.findall(r"ABC: Warning: The network is combinational", log))

# ---- DSP pipelining, logic depth ----------------------------------------------------------------
def count(fname):
    m = re.search(r"(\d+) objects", (work / fname).read_text())
    return int(m.group(1)) if m else 0

dsp_all, dsp_nomp, dsp_noreg = count("dsp_all.txt"), count("dsp_nomp.txt"), count("dsp_noreg.txt")

def ltp(fname):
    text = (work / fname).read_text()
    m = re.search(r"Longest topological path in \S+ \(length=(-?\d+)\):", text)
    steps = re.findall(r"^\s*\d+: (\S+(?: \[\d+\])?)(?: \(via (\S+)\))?$", text, re.M)
    loops = len(re.findall(r"Detected loop", text))
    names = [s[0] for s in steps]
    public = [n.lstrip("\\") for n in names if n.startswith("\\")]
    scopes = []
    for n in public:
        scope = n.rsplit(".", 1)[0] if "." in n else top
        if scope not in scopes:
            scopes.append(scope)
    return {"length": int(m.group(1)) if m else None, "first": public[0] if public else "?",
            "last": public[-1] if public else "?", "scopes": scopes, "loops": loops}

depth, depth_dsp = ltp("ltp.txt"), ltp("ltp_dsp.txt")

# ---- per-module table -----------------------------------------------------------------------
rows = []
top_cells = modules[top]
for name in keep:
    inst = sum(n for cell, n in top_cells.items() if base(cell) == name)
    if name in modules and inst:
        rows.append((name, inst, figures(inclusive(name))))
rest = figures({c: n for c, n in top_cells.items() if base(c) not in modules})
rows.append(("rest (flattened into the top)", 1, rest))

def fmt(x):
    return f"{x:,}" if isinstance(x, int) else (f"{x:,.1f}" if x != int(x) else f"{int(x):,}")

L = []
w = L.append
w("# FPGA resources (generated)")
w("")
w("Generated by `scripts/synth.sh` (Yosys `synth_xilinx -family xc7`); do not edit, re-run the "
  "script.")
w("")
w("## What was synthesized")
w("")
cfg = ", ".join(f"{k} {v}" for k, v in params.items())
w(f"`{top}` at its default parameters ({cfg}; `LutFile` the generated rsqrt table), "
  "out of context (`-noiopad`: no I/O buffers), Yosys 0.23 `synth_xilinx -family xc7` "
  "(7-series: LUT6, CARRY4, DSP48E1, RAMB18E1/RAMB36E1), with Yosys's default options "
  "(block RAM, LUT RAM, SRL and DSP inference on, no retiming).")
w("")
w("The modules " + ", ".join(f"`{m}`" for m in keep) + " keep their own netlists "
  "(`keep_hierarchy`): each is synthesized once and counted once per instance, which is what "
  "makes the run short (64 identical `stereo_match_unit`s) and gives the per-module table. "
  "Everything else (`stereo_core`'s own logic, `stereo_input_sync`, the right-image "
  "`stereo_rsqrt`, `stereo_regs`, `stereo_mcu_bus`, `stereo_reset_sync`) is flattened into the "
  "top, so the constants of this configuration (one pass per pixel: `first_pass = last_pass = 1`) "
  "propagate there. They do not cross into the kept modules: `stereo_peak_search` still holds "
  "its pass accumulator and `first_pass`/`last_pass` muxes, which a fully flattened synthesis "
  "would remove, so its figure is slightly high.")
w("")
w(f"Run time of the script: {seconds // 60} min {seconds % 60:02d} s (Yosys under `nice`, one "
  "core).")
w("")
w("## Resources")
w("")
w("| resource | count | notes |")
w("|---|---:|---|")
w(f"| LUTs, total | {fmt(total['lut_total'])} | logic + shift registers + LUT RAM, as Vivado's "
  "\"Slice LUTs\" counts them |")
w(f"| LUTs as logic | {fmt(total['lut_logic'])} | LUT1 {fmt(total['LUT1'])}, LUT2 "
  f"{fmt(total['LUT2'])}, LUT3 {fmt(total['LUT3'])}, LUT4 {fmt(total['LUT4'])}, LUT5 "
  f"{fmt(total['LUT5'])}, LUT6 {fmt(total['LUT6'])} |")
w(f"| LUTs as shift registers | {fmt(total['srl'])} | SRL16E (delay lines of 3..16 clocks) |")
w(f"| LUTs as RAM | {fmt(total['lutram'])} | RAM32M x 4 LUTs: the two-entry parameter banks |")
w(f"| INV cells | {fmt(total['inv'])} | inverters Yosys leaves as cells; not in the LUT total "
  "(Vivado absorbs most into LUTs or inverting flip-flop pins) |")
w(f"| flip-flops | {fmt(total['ff'])} | FDRE/FDSE (no reset / sync) and FDCE/FDPE "
  "(asynchronous reset) |")
w(f"| block RAM | {fmt(total['ramb18'])} RAMB18E1 + {fmt(total['ramb36'])} RAMB36E1 | "
  f"= {fmt(total['bram36'])} 36 Kb blocks |")
w(f"| DSP48E1 | {fmt(total['dsp'])} | {fmt(dsp_nomp)} without the M and P pipeline registers, "
  f"{fmt(dsp_noreg)} of them without any internal register |")
w(f"| CARRY4 | {fmt(total['carry4'])} | carry chains (4 bits each): adders, comparators |")
w(f"| MUXF7 / MUXF8 | {fmt(total['muxf7'])} / {fmt(total['muxf8'])} | wide multiplexers |")
if total["other"]:
    w(f"| other | {', '.join(f'{k} {v}' for k, v in sorted(total['other'].items()))} | |")
w("")
w("## Per module")
w("")
w("Per instance, submodules included; the last columns are all instances together and their "
  "share of the engine's LUTs.")
w("")
w("| module | inst. | LUTs | FFs | RAMB18 | RAMB36 | DSP48E1 | CARRY4 | of them SRL / LUT RAM | "
  "LUTs, all inst. | share | DSPs, all inst. |")
w("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
for name, inst, f in rows:
    label = f"`{name}`" if name in keep else name
    w(f"| {label} | {inst} | {fmt(f['lut_total'])} | {fmt(f['ff'])} | {fmt(f['ramb18'])} | "
      f"{fmt(f['ramb36'])} | {fmt(f['dsp'])} | {fmt(f['carry4'])} | "
      f"{fmt(f['srl'])} / {fmt(f['lutram'])} | {fmt(inst * f['lut_total'])} | "
      f"{100 * inst * f['lut_total'] / total['lut_total']:.0f} % | {fmt(inst * f['dsp'])} |")
w("")
w("## Memories")
w("")
w("| module | memory | mapped to |")
w("|---|---|---|")
for mod, mem, kind in mem_rows:
    w(f"| `{mod}` | `{mem}` | {kind} |")
w("")
if ff_rams or replaced_rams:
    w("**Not in block RAM:** " + ", ".join(f"`{m[0]}.{m[1]}` ({m[2]})" for m in ff_rams)
      + ", ".join(f"`{r}` (replaced by registers in the front end)" for r in replaced_rams))
else:
    w("Every RAM and ROM of the RTL (`col_mem`, `mem`, `rom`, `fifo_mem`) is block RAM. Yosys "
      "prefers RAMB18E1 halves; Vivado would pack pairs of them into RAMB36E1 tiles, hence the "
      "36 Kb figure above.")
w("")
w("## Logic depth")
w("")
w("Yosys's `sta` does not apply here: in 0.23 the Xilinx cell models have no timing arcs for "
  "CARRY4, MUXF7 and MUXF8, so its figure would leave out every carry chain. The number below is "
  "`ltp` (longest topological path) on the flattened netlist after removing every flip-flop, "
  "shift register, block RAM, LUT RAM and the clock buffer: the largest number of cells on one "
  "combinational path between two registers or memory ports, counting each LUT, MUXF7/MUXF8, "
  "INV and CARRY4 (4 bits of carry) as one. It is a logic-depth figure, not a timing result: no "
  "placement, routing, wire delays or clock constraint are involved, and a path of n cells can be "
  "fast (one carry chain) or slow (n LUT levels).")
w("")
def depth_line(d, what):
    if d["length"] is None or d["length"] < 0:
        return f"- {what}: not found"
    s = (f"- {what}: **{d['length']} cells**, from `{d['first']}` to `{d['last']}`"
         f" (in {', '.join('`' + x + '`' for x in d['scopes'][:4])})")
    if d["loops"]:
        s += f"; ltp reported {d['loops']} combinational loops"
    return s
w(depth_line(depth, "fabric logic (DSP48E1 ports also end a path)"))
w(depth_line(depth_dsp, "with each DSP48E1 counted as one cell on the path (an upper bound: "
             "DSPs with input registers are treated as combinational)"))
w("")
w(f"{fmt(dsp_nomp)} of the {fmt(dsp_all)} DSP48E1 have neither the M nor the P register, so "
  "their multiply (and, for split products, the cascade into the next DSP) lies in one clock "
  "between fabric or DSP input registers; timing closure at a high clock would need those "
  "registers.")
w("")
w("## Yosys messages")
w("")
w(f"- \"Replacing memory ... with list of registers\" (front end) for {len(replaced)} arrays: "
  + ", ".join(f"`{r}`" for r in replaced)
  + ". Pipeline and shift-register arrays (`*_q`, `*_view`), flip-flops by intent.")
if resizing:
    w("- \"Resizing cell port\" on the block RAM cells of " + ", ".join(f"`{r}`" for r in resizing)
      + ": the unused data and write-enable bits of the RAMB18E1 ports; harmless.")
if abc_comb:
    w(f"- ABC \"The network is combinational\" ({abc_comb} times): ABC runs on purely "
      "combinational parts; harmless.")
for o in other_warnings:
    w(f"- `{o}`")
w("")

vv = {"lut": 19380, "ff": 20670, "bram": 13, "dsp": 7}
w("## Beside AMD Vitis Vision StereoBM")
w("")
w("AMD publishes for its Vitis Vision `xf::cv::StereoBM` (L2 `stereolbm` benchmark: Sobel "
  "prefilter and SAD block matching, winner-take-all, uniqueness and texture checks, sub-pixel "
  "interpolation; Alveo U200, 300 MHz, 1 pixel per clock, 32 disparities, 32 parallel units, "
  "1920x1080) about 19,380 LUTs, 20,670 FFs, 13 BRAM and 7 DSP.")
w("")
w("| | this engine (Yosys, xc7) | Vitis Vision StereoBM (AMD, published) |")
w("|---|---:|---:|")
w(f"| LUTs | {fmt(total['lut_total'])} | ~{vv['lut']:,} |")
w(f"| FFs | {fmt(total['ff'])} | ~{vv['ff']:,} |")
w(f"| block RAM (36 Kb) | {fmt(total['bram36'])} | {vv['bram']} |")
w(f"| DSP | {fmt(total['dsp'])} | {vv['dsp']} |")
w(f"| disparities per clock | {params.get('NumUnits', '?')} | 32 |")
w(f"| frame | {params.get('Width')}x{params.get('Height')} | 1920x1080 |")
w("")
w(f"The figures are not like for like. This engine computes normalized cross-correlation: per "
  f"disparity unit a column RAM of sums of L*R products, two 8x8 products per pixel, the "
  f"covariance N*S_LR - S_L*S_R and a 31x30-bit score multiply by the right window's "
  f"1/sqrt(variance), for {params.get('NumUnits')} disparities in parallel at one pixel per clock "
  f"on a CIF frame, and then a 64-way top-two peak search with both neighbours' scores for the "
  f"sub-pixel fit; that is where the DSPs ({fmt(total['dsp'])}, about "
  f"{total['dsp'] / int(params.get('NumUnits', 64)):.1f} per disparity) and most LUTs go. SAD "
  "needs no multiplier (absolute differences and adders), keeps 8-bit Sobel values, and its 32 "
  "disparities cost a quarter of the comparisons of 64. Its block RAM is mostly line buffers for "
  "1920-pixel rows; ours is mostly the 64 per-unit column RAMs. Their numbers come from Vivado "
  "on UltraScale+ (LUT6, DSP48E2) after AMD's own flow; ours are a Yosys synthesis estimate for "
  "7-series before any Vivado optimization, placement or timing closure, so a few tens of percent "
  "either way are within the noise. Per disparity the fabric cost is of the same order "
  f"(~{total['lut_total'] / int(params.get('NumUnits', 64)):,.0f} LUTs here against "
  f"~{vv['lut'] / 32:,.0f} there); the difference that is real is the DSP count, the price of the "
  "normalization.")
w("")
out.write_text("\n".join(L))
print(f"synth: wrote {out} ({seconds} s): {total['lut_total']:,} LUTs, {total['ff']:,} FFs, "
      f"{total['ramb18']} RAMB18 + {total['ramb36']} RAMB36, {total['dsp']} DSP48E1, "
      f"logic depth {depth['length']}")
if ff_rams or replaced_rams:
    print("synth: memories not in block RAM: "
          + ", ".join(f"{m[0]}.{m[1]}" for m in ff_rams) + " ".join(replaced_rams),
          file=sys.stderr)
    sys.exit(1)
PY
