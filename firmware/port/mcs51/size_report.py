#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""The 8051 image's size against its budget, from what SDCC's linker wrote.

    size_report.py --mem stereowalk_fw.mem [--rel a.rel ...] --code-budget 8192
        --iram-budget 256 --stack-reserve N --xram-budget 1024 [--title T] [--output FILE]

  code      the ROM the image occupies: vectors, start-up, code and constants (the .mem's
            ROM/EPROM/FLASH line)
  internal  every byte of the 256 the .mem's map marks used (register bank, data, bits,
            overlays, idata), plus the stack reserve: the stack is what is left, so it must be
            at least the reserve (see CMakeLists.txt for how much the firmware needs)
  xram      external RAM (the .mem's EXTERNAL RAM and PAGED EXT. RAM lines); the FPGA's
            registers at 0x8000 are not RAM and are not counted

The .rel files, if given, add a table of what each module takes (the libraries SDCC links and
its start-up make up the rest). Prints the report, writes it to --output too, and exits 1 when
something is over its budget (2 when the files cannot be read).
"""
import argparse
import os
import re
import sys

# The .mem's internal RAM map: one character a byte.
MAP_KINDS = {
    "0": "registers", "1": "registers", "2": "registers", "3": "registers",
    "T": "bits", "B": "bits", "Q": "overlay", "I": "idata", "A": "absolute", "S": "stack",
    " ": "free",
}


def parse_mem(text):
    cells = []
    for line in text.splitlines():
        m = re.match(r"0x[0-9a-fA-F]{2}:\|(.*)\|\s*$", line)
        if m:
            cells += m.group(1).split("|")
    if len(cells) not in (128, 256):
        raise ValueError("no internal RAM map")
    kinds = {}
    direct = 0
    for address, c in enumerate(cells):
        kind = MAP_KINDS.get(c, "data" if c.islower() else "other")
        kinds[kind] = kinds.get(kind, 0) + 1
        if address < 0x80 and kind not in ("free", "stack"):
            direct += 1
    stack = re.search(r"Stack starts at: (0x[0-9a-fA-F]+) \(sp set to 0x[0-9a-fA-F]+\) with "
                      r"(\d+) bytes available", text)
    if not stack:
        raise ValueError("no stack line")

    def other(name):
        m = re.search(r"^\s*%s\s+(?:0x[0-9a-fA-F]+\s+0x[0-9a-fA-F]+\s+)?(\d+)\s+(\d+)" % name,
                      text, re.M)
        if not m:
            raise ValueError("no %s line" % name)
        return int(m.group(1))

    return {
        "cells": len(cells),
        "kinds": kinds,
        "direct": direct,
        "stack_start": int(stack.group(1), 16),
        "stack_available": int(stack.group(2)),
        "code": other(r"ROM/EPROM/FLASH"),
        "xram": other(r"EXTERNAL RAM"),
        "pdata": other(r"PAGED EXT\. RAM"),
    }


CODE_AREAS = ("CSEG", "CONST", "HOME", "GSINIT", "GSINIT0", "GSINIT1", "GSINIT2", "GSINIT3",
              "GSINIT4", "GSINIT5", "GSFINAL", "XINIT")


def parse_rel(path):
    sizes = {}
    with open(path, errors="replace") as f:
        for line in f:
            m = re.match(r"A (\S+) size ([0-9A-Fa-f]+) flags", line)
            if m:
                sizes[m.group(1)] = sizes.get(m.group(1), 0) + int(m.group(2), 16)
    return {
        "code": sum(sizes.get(a, 0) for a in CODE_AREAS),
        "data": sizes.get("DSEG", 0),
        "overlay": sizes.get("OSEG", 0),
        "idata": sizes.get("ISEG", 0),
        "bits": sizes.get("BSEG", 0),
        "xram": sizes.get("XSEG", 0) + sizes.get("PSEG", 0) + sizes.get("XISEG", 0),
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--mem", required=True)
    ap.add_argument("--rel", nargs="*", default=[])
    ap.add_argument("--code-budget", type=int, required=True)
    ap.add_argument("--iram-budget", type=int, required=True)
    ap.add_argument("--stack-reserve", type=int, required=True)
    ap.add_argument("--xram-budget", type=int, required=True)
    ap.add_argument("--title", default="")
    ap.add_argument("--output")
    args = ap.parse_args()

    try:
        with open(args.mem) as f:
            mem = parse_mem(f.read())
        modules = [(os.path.basename(p), parse_rel(p)) for p in args.rel]
    except (OSError, ValueError) as e:
        print("size_report: %s: %s" % (args.mem, e), file=sys.stderr)
        return 2

    k = mem["kinds"]
    static = mem["cells"] - k.get("free", 0) - k.get("stack", 0)
    internal = static + args.stack_reserve
    xram = mem["xram"] + mem["pdata"]
    rows = [("code", mem["code"], args.code_budget),
            ("internal RAM", internal, args.iram_budget),
            ("external RAM", xram, args.xram_budget)]
    over = [name for name, used, budget in rows if used > budget]
    if mem["stack_available"] < args.stack_reserve:
        over.append("stack")

    out = []
    if args.title:
        out.append(args.title)
    out.append("%-14s %6s %7s %6s" % ("", "used", "budget", "left"))
    for name, used, budget in rows:
        out.append("%-14s %6d %7d %6d%s" % (name, used, budget, budget - used,
                                            "  OVER" if used > budget else ""))
    out.append("internal RAM: registers %d, data %d, bits %d, overlays %d, idata %d, stack "
               "reserve %d (%d bytes are left for the stack, from 0x%02X)" % (
                   k.get("registers", 0), k.get("data", 0), k.get("bits", 0),
                   k.get("overlay", 0), k.get("idata", 0) + k.get("absolute", 0),
                   args.stack_reserve, mem["stack_available"], mem["stack_start"]))
    out.append("directly addressable RAM (0x00-0x7F; data and overlays must be there): %d of "
               "128 used" % mem["direct"])
    if xram:
        out.append("external RAM: %d, of which %d paged (pdata)" % (xram, mem["pdata"]))
    if modules:
        out.append("")
        out.append("%-16s %6s %5s %8s %6s %5s %6s" % ("module", "code", "data", "overlay",
                                                     "idata", "bits", "xram"))
        for name, m in modules:
            out.append("%-16s %6d %5d %8d %6d %5d %6d" % (
                name, m["code"], m["data"], m["overlay"], m["idata"], m["bits"], m["xram"]))
        out.append("(overlays share one area, as large as the largest; the rest of the code is "
                   "SDCC's start-up and library)")
    if over:
        out.append("OVER BUDGET: " + ", ".join(over))
    text = "\n".join(out) + "\n"
    sys.stdout.write(text)
    if args.output:
        with open(args.output, "w") as f:
            f.write(text)
    return 1 if over else 0


if __name__ == "__main__":
    sys.exit(main())
