#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Register-map generator of the stereo engine.

Reads the register map (stereo_regs.toml), validates it, and writes any of:
  --verilog  stereo_regs.vh   localparams, to be `include'd inside a module
  --rtl      stereo_regs.sv   the register block (module stereo_regs) for the 8-bit bus
  --c        stereo_regs.h    C99 macros for the 8051 firmware (SDCC) and gcc
  --cpp      stereo_regs.hpp  C++17 constexpr tables, namespace stereowalk::regmap
  --markdown registers.md     the register table for docs/

Usage: gen_regmap.py MAP.toml [--verilog OUT.vh] [--rtl OUT.sv] [--c OUT.h] [--cpp OUT.hpp]
                              [--markdown OUT.md]
With no output option the map is only validated. On any error nothing is written, every problem
is printed on stderr (naming the register and field), and the exit status is 1.

Python 3.11+ standard library only.
"""

from __future__ import annotations

import argparse
import os
import re
import sys
import tempfile
import textwrap
from dataclasses import dataclass, field as dc_field

if sys.version_info < (3, 11):
    sys.exit("gen_regmap.py: error: Python 3.11 or newer is required (for tomllib), found "
             + sys.version.split()[0])

import tomllib  # noqa: E402  (after the version check on purpose)

GENERATOR = "gen_regmap.py"
DATA_BITS = 8          # the bus: 8-bit address, 8-bit data
ADDRESS_MAX = 0xFF
ACCESS_KINDS = ("rw", "ro", "w1p")
# Where an ro field's value comes from: an input port of the register block, or the map itself
# (the reset value, no port: ID, VERSION).
SOURCE_KINDS = ("hw", "const")
CPP_ACCESS = {"rw": "Access::kReadWrite", "ro": "Access::kReadOnly", "w1p": "Access::kWrite1Pulse"}
NAME_RE = re.compile(r"[A-Z][A-Z0-9]*(?:_[A-Z0-9]+)*")
BLOCK_NAME_RE = re.compile(r"[a-z][a-z0-9]*(?:_[a-z0-9]+)*")

TOP_KEYS = {"block", "register", "constraint"}
CONSTRAINT_KEYS = {"name", "description", "low", "high", "min_gap"}
BLOCK_KEYS = {"name", "description", "id", "version"}
REGISTER_KEYS = {"name", "address", "description", "field"}
FIELD_KEYS = {"name", "lsb", "width", "access", "reset", "min", "max", "shadowed", "source",
              "description"}


class MapError(Exception):
    """The register map is invalid; carries every problem found."""

    def __init__(self, problems: list[str]):
        super().__init__("\n".join(problems))
        self.problems = problems


@dataclass
class Field:
    reg: "Register"
    name: str
    lsb: int
    width: int
    access: str
    reset: int
    min: int
    max: int
    shadowed: bool
    source: str  # ro fields: "hw" or "const"; "" for rw and w1p
    description: str

    @property
    def whole(self) -> bool:
        """The field named like its register: its names carry the register name only."""
        return self.name == self.reg.name

    @property
    def stem(self) -> str:
        """REG or REG_FIELD (upper case), the part after the block prefix."""
        return self.reg.name if self.whole else f"{self.reg.name}_{self.name}"

    @property
    def msb(self) -> int:
        return self.lsb + self.width - 1

    @property
    def mask(self) -> int:
        return ((1 << self.width) - 1) << self.lsb

    @property
    def writable(self) -> bool:
        return self.access in ("rw", "w1p")

    @property
    def constant(self) -> bool:
        """An ro field fixed by the map: reads its reset value, no hardware input."""
        return self.source == "const"

    @property
    def port(self) -> str:
        """The register block's port: <key>_o (rw, w1p), <key>_i (ro from hardware), none."""
        if self.access == "ro":
            return "" if self.constant else f"{snake_key(self)}_i"
        return f"{snake_key(self)}_o"


@dataclass
class Register:
    name: str
    address: int
    description: str
    fields: list[Field] = dc_field(default_factory=list)

    @property
    def reset(self) -> int:
        value = 0
        for f in self.fields:
            value |= f.reset << f.lsb
        return value


@dataclass
class Constraint:
    """A rule between two fields: high >= low + min_gap (whole-register fields)."""
    name: str
    description: str
    low: "Field"
    high: "Field"
    min_gap: int


@dataclass
class Block:
    name: str
    description: str
    id: int
    version: int
    registers: list[Register]
    source: str  # base name of the map file, for the banners
    constraints: list[Constraint] = dc_field(default_factory=list)

    @property
    def prefix(self) -> str:
        return self.name.upper()

    @property
    def fields(self) -> list[Field]:
        return [f for r in self.registers for f in r.fields]


# ------------------------------------------------------------------------------------------------
# Loading and validation


def _is_int(value: object) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _text(value: str) -> str:
    """Descriptions are one-line prose: whitespace runs (newlines included) become one space."""
    return " ".join(value.split())


def load(path: str) -> Block:
    """Parses and validates the map; raises MapError listing every problem."""
    source = os.path.basename(path)
    try:
        with open(path, "rb") as f:
            data = tomllib.load(f)
    except OSError as e:
        raise MapError([f"cannot read {path}: {e.strerror}"]) from None
    except tomllib.TOMLDecodeError as e:
        raise MapError([f"{source}: TOML syntax error: {e}"]) from None

    problems: list[str] = []

    def err(where: str, what: str) -> None:
        problems.append(f"{where}: {what}")

    def unknown_keys(where: str, table: dict, allowed: set[str]) -> None:
        for key in sorted(set(table) - allowed):
            err(where, f"unknown key '{key}' (allowed: {', '.join(sorted(allowed))})")

    def get_int(where: str, table: dict, key: str, lo: int | None = None, hi: int | None = None,
                required: bool = True) -> int | None:
        if key not in table:
            if required:
                err(where, f"missing required key '{key}'")
            return None
        value = table[key]
        if not _is_int(value):
            err(where, f"'{key}' must be an integer, got {type(value).__name__} {value!r}")
            return None
        if (lo is not None and value < lo) or (hi is not None and value > hi):
            err(where, f"{key} {value} is out of range {lo}..{hi}")
            return None
        return value

    def get_str(where: str, table: dict, key: str, default: str | None = None) -> str | None:
        if key not in table:
            if default is None:
                err(where, f"missing required key '{key}'")
            return default
        value = table[key]
        if not isinstance(value, str):
            err(where, f"'{key}' must be a string, got {type(value).__name__} {value!r}")
            return None
        return value

    unknown_keys(source, data, TOP_KEYS)

    # [block]
    block_tbl = data.get("block")
    block_name, block_desc, block_id, block_version = "stereo", "", None, None
    if not isinstance(block_tbl, dict):
        err(source, "missing [block] table" if block_tbl is None else "'block' must be a table")
    else:
        where = "[block]"
        unknown_keys(where, block_tbl, BLOCK_KEYS)
        name = get_str(where, block_tbl, "name")
        if name is not None:
            if BLOCK_NAME_RE.fullmatch(name):
                block_name = name
            else:
                err(where, f"name {name!r} must be lower-case snake_case (it prefixes every "
                           "generated identifier)")
        block_desc = _text(get_str(where, block_tbl, "description", "") or "")
        block_id = get_int(where, block_tbl, "id", 0, ADDRESS_MAX)
        block_version = get_int(where, block_tbl, "version", 0, ADDRESS_MAX)

    # [[register]]
    reg_list = data.get("register")
    registers: list[Register] = []
    if reg_list is None:
        err(source, "no [[register]] entries")
        reg_list = []
    elif not isinstance(reg_list, list) or not all(isinstance(r, dict) for r in reg_list):
        err(source, "'register' must be an array of tables ([[register]])")
        reg_list = []

    names_seen: dict[str, int] = {}
    addresses_seen: dict[int, str] = {}
    for index, reg_tbl in enumerate(reg_list):
        raw_name = reg_tbl.get("name")
        where = f"register {raw_name}" if isinstance(raw_name, str) else f"register #{index + 1}"
        unknown_keys(where, reg_tbl, REGISTER_KEYS)
        name = get_str(where, reg_tbl, "name")
        if name is not None and not NAME_RE.fullmatch(name):
            err(where, f"name {name!r} must be UPPER_SNAKE_CASE (A-Z, 0-9, single '_' between "
                       "words)")
            name = None
        if name is not None:
            if name in names_seen:
                err(where, f"duplicate register name (also register #{names_seen[name] + 1})")
            else:
                names_seen[name] = index
        address = get_int(where, reg_tbl, "address", 0, ADDRESS_MAX)
        if address is not None:
            if address in addresses_seen:
                err(where, f"duplicate address 0x{address:02X} (also register "
                           f"{addresses_seen[address]})")
            else:
                addresses_seen[address] = name or f"#{index + 1}"
        description = _text(get_str(where, reg_tbl, "description", "") or "")
        reg = Register(name or f"#{index + 1}", address if address is not None else -1,
                       description)

        field_list = reg_tbl.get("field")
        if field_list is None:
            err(where, "has no fields ([[register.field]])")
            field_list = []
        elif not isinstance(field_list, list) or not all(isinstance(f, dict) for f in field_list):
            err(where, "'field' must be an array of tables ([[register.field]])")
            field_list = []

        field_names: set[str] = set()
        bits_owner: dict[int, str] = {}
        for findex, f_tbl in enumerate(field_list):
            raw_fname = f_tbl.get("name")
            fwhere = (f"{where} field {raw_fname}" if isinstance(raw_fname, str)
                      else f"{where} field #{findex + 1}")
            unknown_keys(fwhere, f_tbl, FIELD_KEYS)
            fname = get_str(fwhere, f_tbl, "name")
            if fname is not None and not NAME_RE.fullmatch(fname):
                err(fwhere, f"name {fname!r} must be UPPER_SNAKE_CASE (A-Z, 0-9, single '_' "
                            "between words)")
                fname = None
            if fname is not None:
                if fname in field_names:
                    err(fwhere, "duplicate field name in this register")
                field_names.add(fname)

            lsb = get_int(fwhere, f_tbl, "lsb")
            width = get_int(fwhere, f_tbl, "width")
            bits_ok = lsb is not None and width is not None
            if width is not None and width < 1:
                err(fwhere, f"width {width} must be at least 1")
                bits_ok = False
            if lsb is not None and not 0 <= lsb < DATA_BITS:
                err(fwhere, f"lsb {lsb} is outside bits 0..{DATA_BITS - 1}")
                bits_ok = False
            elif bits_ok and lsb + width > DATA_BITS:
                err(fwhere, f"bits [{lsb + width - 1}:{lsb}] (lsb {lsb}, width {width}) go "
                            f"outside bits 0..{DATA_BITS - 1}")
                bits_ok = False
            if bits_ok:
                for bit in range(lsb, lsb + width):
                    if bit in bits_owner:
                        err(fwhere, f"bit {bit} overlaps field {bits_owner[bit]}")
                        break
                for bit in range(lsb, lsb + width):
                    bits_owner.setdefault(bit, fname or f"#{findex + 1}")

            access = get_str(fwhere, f_tbl, "access")
            if access is not None and access not in ACCESS_KINDS:
                err(fwhere, f"unknown access {access!r} (allowed: {', '.join(ACCESS_KINDS)})")
                access = None

            shadowed = f_tbl.get("shadowed", False)
            if not isinstance(shadowed, bool):
                err(fwhere, f"'shadowed' must be true or false, got {shadowed!r}")
                shadowed = False
            field_source = ""
            if "source" in f_tbl:
                raw_source = get_str(fwhere, f_tbl, "source")
                if raw_source is not None and raw_source not in SOURCE_KINDS:
                    err(fwhere, f"unknown source {raw_source!r} (allowed: "
                                f"{', '.join(SOURCE_KINDS)})")
                elif raw_source is not None and access is not None and access != "ro":
                    err(fwhere, f"'source' applies to ro fields only (this one is {access})")
                elif raw_source is not None:
                    field_source = raw_source
            elif access == "ro":
                field_source = "hw"
            if shadowed and access is not None and access != "rw":
                err(fwhere, f"only rw fields can be shadowed (this one is {access})")
            fdesc = _text(get_str(fwhere, f_tbl, "description", "") or "")

            # Values: each must fit the width; defaults span the whole width.
            values: dict[str, int | None] = {}
            for key in ("reset", "min", "max"):
                values[key] = get_int(fwhere, f_tbl, key, required=(key == "reset"))
                v = values[key]
                if v is not None and bits_ok and not 0 <= v < (1 << width):
                    err(fwhere, f"{key} {v} does not fit in {width} bit{'s' * (width != 1)} "
                                f"(0..{(1 << width) - 1})")
                    values[key] = None
            full = (1 << width) - 1 if bits_ok else None
            lo = values["min"] if "min" in f_tbl else 0
            hi = values["max"] if "max" in f_tbl else full
            reset = values["reset"]
            if lo is not None and hi is not None and lo > hi:
                err(fwhere, f"min {lo} is greater than max {hi}")
            elif (access == "rw" and reset is not None and lo is not None and hi is not None
                  and not lo <= reset <= hi):
                err(fwhere, f"reset {reset} is outside the legal range [{lo}, {hi}] of an rw field")

            if None not in (fname, lsb, width, access, reset, lo, hi) and bits_ok:
                reg.fields.append(Field(reg, fname, lsb, width, access, reset, lo, hi, shadowed,
                                        field_source, fdesc))
        reg.fields.sort(key=lambda f: f.lsb)
        registers.append(reg)

    block = Block(block_name, block_desc, block_id if block_id is not None else 0,
                  block_version if block_version is not None else 0,
                  sorted(registers, key=lambda r: r.address), source)

    # [[constraint]]: high >= low + min_gap, between two fields of the map
    con_list = data.get("constraint", [])
    if not isinstance(con_list, list) or not all(isinstance(c, dict) for c in con_list):
        err(source, "'constraint' must be an array of tables ([[constraint]])")
        con_list = []
    by_stem = {f.stem: f for f in block.fields}
    for i, c_tbl in enumerate(con_list):
        where = f"constraint #{i + 1}"
        unknown_keys(where, c_tbl, CONSTRAINT_KEYS)
        cname = get_str(where, c_tbl, "name")
        if cname is not None:
            where = f"constraint {cname}"
            if not NAME_RE.fullmatch(cname):
                err(where, "name must be UPPER_SNAKE_CASE")
        cdesc = _text(get_str(where, c_tbl, "description", "") or "")
        ends = []
        for key in ("low", "high"):
            stem = get_str(where, c_tbl, key)
            f = by_stem.get(stem) if stem is not None else None
            if stem is not None and f is None:
                err(where, f"{key} {stem!r} is not a field of the map")
            elif f is not None and not f.writable:
                err(where, f"{key} {stem!r} is not writable")
            ends.append(f)
        gap = get_int(where, c_tbl, "min_gap", 0, ADDRESS_MAX)
        if cname is not None and None not in ends and gap is not None:
            block.constraints.append(Constraint(cname, cdesc, ends[0], ends[1], gap))
    if not problems:
        _check_identifiers(block, problems)
    if problems:
        raise MapError([f"{source}: {p}" if not p.startswith(source) else p for p in problems])
    return block


def camel(name: str) -> str:
    return "".join(part.capitalize() for part in name.split("_"))


def cpp_name(f: Field) -> str:
    """CTRL.ENABLE -> kCtrlEnable; the whole-register field DISP_MIN -> kDispMin."""
    return "k" + (camel(f.reg.name) if f.whole else camel(f.reg.name) + camel(f.name))


def snake_key(f: Field) -> str:
    """find_field() key: "ctrl_enable", "disp_min"."""
    return f.stem.lower()


# The register block's ports and signals that do not belong to a field (see gen_rtl).
RTL_FIXED_NAMES = ("clk_i", "rst_ni", "bus_wr_i", "bus_rd_i", "bus_addr_i", "bus_wdata_i",
                   "bus_rdata_o", "commit_i", "params_pending_o", "bus_rdata_d", "bus_rdata_q",
                   "params_pending_q", "shadow_write", "unused_inputs")


def rtl_module_name(block: Block) -> str:
    return f"{block.name}_regs"


def rtl_storage(f: Field) -> str:
    """The flip-flops of an rw or w1p field."""
    return f"{snake_key(f)}_q"


def _check_identifiers(block: Block, problems: list[str]) -> None:
    """Distinct names in the map may still generate the same identifier (register A_B field C
    and register A field B_C both give A_B_C); each output language is checked on its own."""
    p = block.prefix
    spaces: dict[str, dict[str, str]] = {
        "Verilog": {f"{p}_BLOCK_ID": "the block id", f"{p}_BLOCK_VERSION": "the block version"},
        "RTL": {n: "a fixed port or signal of the register block"
                for n in RTL_FIXED_NAMES + (rtl_module_name(block),)},
        "C": {f"{p}_BLOCK_ID": "the block id", f"{p}_BLOCK_VERSION": "the block version",
              f"{p}_REG_COUNT": "the register count", f"{p}_REGS_H": "the include guard",
              f"{p}_REG_IS_WRITABLE": "a macro", f"{p}_REG_IS_SHADOWED": "a macro"},
        "C++": {"kBlockId": "the block id", "kBlockVersion": "the block version",
                "kFields": "the field table", "kRegisters": "the register table"},
        "find_field": {},
    }

    clashes: dict[tuple[str, str], list[str]] = {}  # (owner, other) -> "space name ident"

    def claim(space: str, ident: str, owner: str) -> None:
        names = spaces[space]
        if ident in names:
            seen = clashes.setdefault((owner, names[ident]), [])
            if not any(s.startswith(f"{space} ") for s in seen):  # one example per language
                seen.append(f"{space} name {ident}")
        else:
            names[ident] = owner

    for r in block.registers:
        owner = f"register {r.name}"
        claim("Verilog", f"{p}_{r.name}_ADDR", owner)
        claim("C", f"{p}_REG_{r.name}", owner)
        for f in r.fields:
            owner = f"register {r.name} field {f.name}"
            for suffix in ("LSB", "WIDTH", "RESET", "MIN", "MAX"):
                claim("Verilog", f"{p}_{f.stem}_{suffix}", owner)
            for suffix in ("LSB", "MASK", "RESET", "MIN", "MAX"):
                claim("C", f"{p}_{f.stem}_{suffix}", owner)
            claim("C++", cpp_name(f), owner)
            claim("find_field", snake_key(f), owner)
            if f.port:
                claim("RTL", f.port, owner)
            if f.writable:
                claim("RTL", rtl_storage(f), owner)
    for (owner, other), examples in clashes.items():
        problems.append(f"{owner}: its {', '.join(examples)} collide{'s' * (len(examples) == 1)} "
                        f"with {other}")


# ------------------------------------------------------------------------------------------------
# Output helpers


def banner(block: Block) -> str:
    return f"generated from {block.source} by {GENERATOR}, do not edit"


def comment_text(text: str) -> str:
    """Safe inside // and /* */ comments of C, C++ and Verilog: no comment delimiters, no
    trigraphs, and no backslash ending a line (a line splice in C and C++)."""
    text = text.replace("*/", "* /").replace("/*", "/ *").replace("??", "? ?")
    return text + "." if text.endswith("\\") else text


def cpp_string(text: str) -> str:
    out = []
    for ch in text:
        code = ord(ch)
        if ch in "\\\"":
            out.append("\\" + ch)
        elif ch == "?":
            out.append("\\?")  # never a trigraph, whatever the compiler mode
        elif 0x20 <= code < 0x7F:
            out.append(ch)
        else:  # octal escapes are at most 3 digits, so the next character cannot extend them
            out.extend(f"\\{b:03o}" for b in ch.encode("utf-8"))
    return '"' + "".join(out) + '"'


def bits(f: Field) -> str:
    return f"[{f.lsb}]" if f.width == 1 else f"[{f.msb}:{f.lsb}]"


def field_summary(f: Field) -> str:
    parts = [bits(f), f.access] + (["const"] if f.constant else []) + [f"reset {f.reset}"]
    if f.writable:
        parts.append(f"range {f.min}..{f.max}")
    if f.shadowed:
        parts.append("shadowed")
    text = ", ".join(parts)
    return text + (f": {f.description}" if f.description else "")


def address_condition(addresses: list[int], arg: str) -> str:
    """A C expression true when `arg` is one of `addresses`, with runs as range tests."""
    if not addresses:
        return f"((void)({arg}), 0)"
    runs: list[list[int]] = []
    for a in sorted(addresses):
        if runs and a == runs[-1][1] + 1:
            runs[-1][1] = a
        else:
            runs.append([a, a])
    value = f"(unsigned)({arg})"
    terms = []
    for lo, hi in runs:
        if lo == hi:
            terms.append(f"{value} == 0x{lo:02X}u")
        elif lo == 0:  # an unsigned value is never below 0; testing it would warn
            terms.append(f"{value} <= 0x{hi:02X}u")
        else:
            terms.append(f"({value} >= 0x{lo:02X}u && {value} <= 0x{hi:02X}u)")
    return "(" + " || ".join(terms) + ")"


def write_check(block: Block, addr: str, v: str) -> str:
    """A C expression: writing `v` to register `addr` is legal (see gen_c)."""
    a, x = f"(unsigned)({addr})", f"(unsigned)({v})"
    terms = []
    for r in block.registers:
        writable = [f for f in r.fields if f.writable]
        if not writable:
            continue
        mask = 0
        for f in writable:
            mask |= f.mask
        conds = [f"{a} == 0x{r.address:02X}u"]
        if mask != 0xFF:
            conds.append(f"({x} & 0x{(~mask) & 0xFF:02X}u) == 0u")
        for f in writable:
            field_value = f"(({x} >> {f.lsb}u) & 0x{(1 << f.width) - 1:02X}u)" if f.lsb or f.width < 8 \
                else x
            if f.min > 0:
                conds.append(f"{field_value} >= {f.min}u")
            if f.max < (1 << f.width) - 1:
                conds.append(f"{field_value} <= {f.max}u")
        terms.append("(" + " && ".join(conds) + ")")
    if not terms:
        return f"((void)({addr}), (void)({v}), 0)"
    return "(" + " || \\\n    ".join(terms) + ")"


# ------------------------------------------------------------------------------------------------
# Verilog


def gen_verilog(block: Block) -> str:
    p = block.prefix
    out = [
        f"// {banner(block)}",
        f"// Block {block.name}: {comment_text(block.description)}" if block.description else None,
        "//",
        "// localparams only and no include guard: `include this file inside the body of every",
        "// module that needs them (several modules of one compilation unit each include it).",
        "// _LSB and _WIDTH are integers; _ADDR, _RESET, _MIN and _MAX are sized literals.",
        "// A module uses only some of them (a lint.vlt waiver does not reach an include):",
        "// verilator lint_off UNUSEDPARAM",
        "",
        f"localparam [7:0] {p}_BLOCK_ID = 8'h{block.id:02X};",
        f"localparam [7:0] {p}_BLOCK_VERSION = 8'h{block.version:02X};",
    ]
    for r in block.registers:
        out.append("")
        out.append(f"// 0x{r.address:02X} {r.name}" +
                   (f": {comment_text(r.description)}" if r.description else ""))
        out.append(f"localparam [7:0] {p}_{r.name}_ADDR = 8'h{r.address:02X};")
        for f in r.fields:
            if not f.whole or len(r.fields) > 1:
                out.append(f"// {f.name} {comment_text(field_summary(f))}")
            else:
                out.append(f"// {comment_text(field_summary(f))}")
            rng = f"[{f.width - 1}:0]"
            n = f"{p}_{f.stem}"
            out.append(f"localparam integer {n}_LSB = {f.lsb};")
            out.append(f"localparam integer {n}_WIDTH = {f.width};")
            for suffix, v in (("RESET", f.reset), ("MIN", f.min), ("MAX", f.max)):
                digits = (f.width + 3) // 4
                out.append(f"localparam {rng} {n}_{suffix} = {f.width}'h{v:0{digits}X};")
    for c in block.constraints:
        out.append("")
        out.append(f"// {c.name}: {c.high.stem} >= {c.low.stem} + {c.min_gap}" +
                   (f": {comment_text(c.description)}" if c.description else ""))
        out.append(f"localparam integer {p}_{c.name}_MIN_GAP = {c.min_gap};")
    out += ["", "// verilator lint_on UNUSEDPARAM", ""]
    return "\n".join(line for line in out if line is not None)


# ------------------------------------------------------------------------------------------------
# Register block RTL


def address_runs(addresses: list[int]) -> list[tuple[int, int]]:
    runs: list[list[int]] = []
    for a in sorted(addresses):
        if runs and a == runs[-1][1] + 1:
            runs[-1][1] = a
        else:
            runs.append([a, a])
    return [(lo, hi) for lo, hi in runs]


def wrap_comment(text: str, first: str, rest: str) -> list[str]:
    """A comment wrapped at 99 columns (prefixes include the //)."""
    return textwrap.wrap(text, width=99, initial_indent=first, subsequent_indent=rest,
                         break_long_words=False, break_on_hyphens=False)


def verilog_address_condition(addresses: list[int], arg: str) -> str:
    terms = []
    for lo, hi in address_runs(addresses):
        if lo == hi:
            terms.append(f"{arg} == 8'h{lo:02X}")
        elif lo == 0:  # never below 0; Verilator -Wall would flag the constant comparison
            terms.append(f"{arg} <= 8'h{hi:02X}")
        elif hi == ADDRESS_MAX:
            terms.append(f"{arg} >= 8'h{lo:02X}")
        else:
            terms.append(f"{arg} >= 8'h{lo:02X} && {arg} <= 8'h{hi:02X}")
    if len(terms) == 1:
        return terms[0]
    return " || ".join(f"({t})" if "&&" in t else t for t in terms)


def sv_type(width: int) -> str:
    return "logic" if width == 1 else f"logic [{width - 1}:0]"


def sv_literal(width: int, value: int) -> str:
    return f"{width}'h{value:0{(width + 3) // 4}X}"


def sv_slice(name: str, f: Field) -> str:
    return f"{name}[{f.lsb}]" if f.width == 1 else f"{name}[{f.msb}:{f.lsb}]"


def section(title: str) -> str:
    head = f"  // ---- {title} "
    return head + "-" * max(4, 99 - len(head))


def gen_rtl(block: Block) -> str:
    module = rtl_module_name(block)
    fields = block.fields
    stored = [f for f in fields if f.writable]
    pulses = [f for f in fields if f.access == "w1p"]
    shadowed = [r.address for r in block.registers if any(f.shadowed for f in r.fields)]
    written_bits = {b for f in stored for b in range(f.lsb, f.msb + 1)}
    unused = ["bus_rd_i"]
    if not shadowed:
        unused.append("commit_i")
    if not stored:
        unused += ["bus_wr_i", "bus_wdata_i"]
    else:
        unused += [f"bus_wdata_i[{b}]" for b in range(DATA_BITS) if b not in written_bits]
    decl_width = max(len(sv_type(f.width)) for f in fields if f.port)
    decl_width = max(decl_width, len("logic [7:0]"))

    def port(direction: str, kind: str, name: str) -> str:
        return f"  {direction:<6} {kind:<{decl_width}} {name}"

    out = [
        f"// {banner(block)}",
        f"// Block {block.name}: {comment_text(block.description)}" if block.description else None,
        "//",
        "// The register block on the 8-bit register bus (bus_* already synchronous to clk_i,",
        "// single-cycle strobes; stereo_mcu_bus turns the 8051's strobes into them).",
        "// - Reads: bus_rdata_o is registered; every clock it takes the value of the register at",
        "//   bus_addr_i (unmapped addresses, w1p fields and bits without a field read 0). bus_rd_i",
        "//   has no side effect here.",
        "// - Writes (bus_wr_i): rw and w1p fields take the written bits (no range check here: the",
        "//   engine checks the shadowed set when it takes it). Writes to ro fields and unmapped",
        "//   addresses are ignored.",
        "// - Ports, one per field, named <register>_<field> (or <register> for a register's only",
        "//   field of the same name): rw fields output the value last written (the software view;",
        "//   the engine latches the shadowed ones at commit_i), a w1p field's output is high for",
        "//   the one cycle after a write of 1, ro fields driven by the hardware are inputs, ro",
        "//   constants of the map have no port.",
        "// - params_pending_o: set by a write to a register with a shadowed field, cleared by",
        "//   commit_i (one cycle at a frame start); a write in the commit_i cycle keeps it set.",
        "// Reset (rst_ni low, asynchronous): the map's reset values.",
        "//",
        "// Register map:",
    ]
    for r in block.registers:
        out += wrap_comment(f"0x{r.address:02X} {r.name}" +
                            (f": {comment_text(r.description)}" if r.description else ""),
                            "//   ", "//          ")
        for f in r.fields:
            label = f"{f.name} " if not f.whole or len(r.fields) > 1 else ""
            target = f"-> {f.port}" if f.port else "(no port)"
            out.append(f"//     {label}{bits(f)} {f.access}{' const' if f.constant else ''}"
                       f"{' shadowed' if f.shadowed else ''}, reset {f.reset} {target}")
    ports = [
        (port("input", "logic", "clk_i"), None),
        (port("input", "logic", "rst_ni"), None),
        (None, "register bus, synchronous to clk_i: single-cycle strobes"),
        (port("input", "logic", "bus_wr_i"), None),
        (port("input", "logic", "bus_rd_i"), None),
        (port("input", "logic [7:0]", "bus_addr_i"), None),
        (port("input", "logic [7:0]", "bus_wdata_i"), None),
        (port("output", "logic [7:0]", "bus_rdata_o"), None),
        (None, "one cycle at a frame start (the engine takes the shadowed values then)"),
        (port("input", "logic", "commit_i"), None),
        (None, "a shadowed register was written since the last commit_i"),
        (port("output", "logic", "params_pending_o"), None),
    ]
    for r in block.registers:
        with_port = [f for f in r.fields if f.port]
        if not with_port:
            continue
        ports.append((None, f"0x{r.address:02X} {r.name}"))
        for f in with_port:
            direction = "input" if f.access == "ro" else "output"
            ports.append((port(direction, sv_type(f.width), f.port), None))
    out.append(f"module {module} (")
    last = max(i for i, (decl, _) in enumerate(ports) if decl)
    for i, (decl, comment) in enumerate(ports):
        out.append(f"  // {comment}" if decl is None else decl + ("" if i == last else ","))
    out.append(");")

    if stored:
        out += ["", section("rw and w1p fields")]
        width = max(len(sv_type(f.width)) for f in stored)
        for f in stored:
            out.append(f"  {sv_type(f.width):<{width}} {rtl_storage(f)};")
        out += [
            "",
            "  always_ff @(posedge clk_i or negedge rst_ni) begin",
            "    if (!rst_ni) begin",
        ]
        for f in stored:
            out.append(f"      {rtl_storage(f)} <= {sv_literal(f.width, f.reset)};")
        out.append("    end else begin")
        for f in pulses:
            out.append(f"      {rtl_storage(f)} <= '0;  // w1p: high for one cycle only")
        out += ["      if (bus_wr_i) begin", "        case (bus_addr_i)"]
        for r in block.registers:
            wf = [f for f in r.fields if f.writable]
            if not wf:
                continue
            out.append(f"          8'h{r.address:02X}: begin  // {r.name}")
            for f in wf:
                out.append(f"            {rtl_storage(f)} <= {sv_slice('bus_wdata_i', f)};")
            out.append("          end")
        out += [
            "          default: ;  // ro registers and unmapped addresses",
            "        endcase",
            "      end",
            "    end",
            "  end",
            "",
        ]
        for f in stored:
            out.append(f"  assign {f.port} = {rtl_storage(f)};")

    out += ["", section("params_pending_o")]
    if shadowed:
        names = ", ".join(r.name for r in block.registers if any(f.shadowed for f in r.fields))
        out += wrap_comment(f"registers with a shadowed field: {names}", "  // ", "  //   ")
        out += [
            "  logic shadow_write;",
            "  logic params_pending_q;",
            f"  assign shadow_write = bus_wr_i && "
            f"({verilog_address_condition(shadowed, 'bus_addr_i')});",
            "",
            "  always_ff @(posedge clk_i or negedge rst_ni) begin",
            "    if (!rst_ni) begin",
            "      params_pending_q <= 1'b0;",
            "    end else if (shadow_write) begin",
            "      params_pending_q <= 1'b1;  // also in a commit_i cycle: it waits for the next one",
            "    end else if (commit_i) begin",
            "      params_pending_q <= 1'b0;",
            "    end",
            "  end",
            "",
            "  assign params_pending_o = params_pending_q;",
        ]
    else:
        out.append("  assign params_pending_o = 1'b0;  // no shadowed field in the map")

    out += ["", section("Read data")]
    out += [
        "  logic [7:0] bus_rdata_d;",
        "  logic [7:0] bus_rdata_q;",
        "",
        "  always_comb begin",
        "    bus_rdata_d = 8'h00;  // unmapped addresses, w1p fields and bits without a field",
        "    case (bus_addr_i)",
    ]
    for r in block.registers:
        rf = [f for f in r.fields if f.access != "w1p"]
        if not rf:
            continue
        out.append(f"      8'h{r.address:02X}: begin  // {r.name}")
        for f in rf:
            if f.constant:
                value = sv_literal(f.width, f.reset)
            elif f.access == "ro":
                value = f.port
            else:
                value = rtl_storage(f)
            out.append(f"        {sv_slice('bus_rdata_d', f)} = {value};")
        out.append("      end")
    out += [
        "      default: ;",
        "    endcase",
        "  end",
        "",
        "  always_ff @(posedge clk_i or negedge rst_ni) begin",
        "    if (!rst_ni) begin",
        "      bus_rdata_q <= 8'h00;",
        "    end else begin",
        "      bus_rdata_q <= bus_rdata_d;",
        "    end",
        "  end",
        "",
        "  assign bus_rdata_o = bus_rdata_q;",
        "",
        "  // Inputs without a use here: bus_rd_i (kept for the engine, which acts on reads itself)"
        if len(unused) == 1 else
        "  // Inputs without a use here: bus_rd_i (kept for the engine, which acts on reads"
        " itself),",
    ]
    if len(unused) > 1:
        out.append("  // and what this map does not need")
    out += [
        "  logic unused_inputs;",
        f"  assign unused_inputs = ^{{{', '.join(unused)}}};",
        "",
        "endmodule",
        "",
    ]
    return "\n".join(line for line in out if line is not None)


# ------------------------------------------------------------------------------------------------
# C99


def gen_c(block: Block) -> str:
    p = block.prefix
    guard = f"{p}_REGS_H"
    writable = [r.address for r in block.registers if any(f.writable for f in r.fields)]
    shadowed = [r.address for r in block.registers if any(f.shadowed for f in r.fields)]
    out = [
        f"/* {banner(block)} */",
        f"/* {comment_text(block.description)} (C99, for SDCC and gcc; macros only, no RAM). */"
        if block.description else "/* C99, for SDCC and gcc; macros only, no RAM. */",
        "/* _LSB: bit position, _MASK: field bits in place, _RESET/_MIN/_MAX: field values"
        " (not shifted). */",
        f"#ifndef {guard}",
        f"#define {guard}",
        "",
        "#ifdef __cplusplus",
        'extern "C" {',
        "#endif",
        "",
        f"#define {p}_BLOCK_ID 0x{block.id:02X}u",
        f"#define {p}_BLOCK_VERSION 0x{block.version:02X}u",
        f"#define {p}_REG_COUNT {len(block.registers)}u",
        "",
        "/* Register addresses */",
    ]
    width = max(len(f"{p}_REG_{r.name}") for r in block.registers) + 1
    for r in block.registers:
        desc = f"  /* {comment_text(r.description)} */" if r.description else ""
        out.append(f"#define {f'{p}_REG_{r.name}':<{width}}0x{r.address:02X}u{desc}")
    for r in block.registers:
        out.append("")
        out.append(f"/* 0x{r.address:02X} {r.name}" +
                   (f": {comment_text(r.description)}" if r.description else "") + " */")
        for f in r.fields:
            label = f"{f.name} " if not f.whole or len(r.fields) > 1 else ""
            out.append(f"/* {label}{comment_text(field_summary(f))} */")
            n = f"{p}_{f.stem}"
            out.append(f"#define {n}_LSB {f.lsb}u")
            out.append(f"#define {n}_MASK 0x{f.mask:02X}u")
            out.append(f"#define {n}_RESET {f.reset}u")
            out.append(f"#define {n}_MIN {f.min}u")
            out.append(f"#define {n}_MAX {f.max}u")
    out += [
        "",
        "/* Non-zero when a register has an rw or w1p field (the argument may be evaluated more",
        "   than once). */",
        f"#define {p}_REG_IS_WRITABLE(addr) {address_condition(writable, 'addr')}",
        "/* Non-zero when a register has a shadowed field: written values take effect at the next",
        "   frame start. */",
        f"#define {p}_REG_IS_SHADOWED(addr) {address_condition(shadowed, 'addr')}",
        *[line for c in block.constraints for line in (
            f"/* {c.name}: {c.high.stem} >= {c.low.stem} + {c.min_gap}" +
            (f": {comment_text(c.description)}" if c.description else "") + " */",
            f"#define {p}_{c.name}_MIN_GAP {c.min_gap}u")],
        "/* Non-zero when a register exists at addr. */",
        f"#define {p}_REG_IS_MAPPED(addr) {address_condition([r.address for r in block.registers], 'addr')}",
        "/* Non-zero when writing v to the register at addr is legal: the register is writable, v",
        "   sets no bit outside its writable fields, and every writable field's value is within its",
        "   range. For the firmware's check before any write (arguments evaluated more than once). */",
        f"#define {p}_REG_WRITE_OK(addr, v) {write_check(block, 'addr', 'v')}",
        "",
        "#ifdef __cplusplus",
        "}",
        "#endif",
        "",
        f"#endif /* {guard} */",
        "",
    ]
    return "\n".join(out)


# ------------------------------------------------------------------------------------------------
# C++17


def gen_cpp(block: Block, namespace: str = "stereowalk::regmap") -> str:
    fields = block.fields  # registers by address, fields by lsb
    out = [
        f"// {banner(block)}",
        f"// {comment_text(block.description)}: the register map as constexpr tables (C++17)."
        if block.description else "// The register map as constexpr tables (C++17).",
        "#pragma once",
        "",
        "#include <array>",
        "#include <cstddef>",
        "#include <cstdint>",
        "#include <string_view>",
        "",
        "// The table types are shared by every generated map (stereo engine, camera sensor).",
        "#ifndef STEREOWALK_REGMAP_TYPES_DEFINED",
        "#define STEREOWALK_REGMAP_TYPES_DEFINED",
        "namespace stereowalk::regmap {",
        "",
        "enum class Access { kReadWrite, kReadOnly, kWrite1Pulse };",
        "",
        "struct FieldInfo {",
        "  std::string_view reg;    // register name, e.g. \"CTRL\"",
        "  std::string_view name;   // field name, e.g. \"ENABLE\" (equals reg for a whole-register"
        " field)",
        "  std::uint8_t address;",
        "  std::uint8_t lsb;",
        "  std::uint8_t width;",
        "  Access access;",
        "  std::uint32_t reset;     // field value, not shifted",
        "  std::uint32_t min;       // legal values for a write, inclusive",
        "  std::uint32_t max;",
        "  bool shadowed;           // takes effect at the next frame start",
        "  bool constant;           // ro and fixed by the map: reads its reset value (ID, VERSION);",
        "                           // false for the ro fields the hardware drives",
        "  std::string_view description;",
        "",
        "  // The field's bits in place within the register: (2^width - 1) << lsb.",
        "  constexpr std::uint8_t mask() const {",
        "    return static_cast<std::uint8_t>(((1u << width) - 1u) << lsb);",
        "  }",
        "};",
        "",
        "struct RegisterInfo {",
        "  std::string_view name;",
        "  std::uint8_t address;",
        "  std::string_view description;",
        "};",
        "",
        "}  // namespace stereowalk::regmap",
        "#endif  // STEREOWALK_REGMAP_TYPES_DEFINED",
        "",
        f"namespace {namespace} {{",
        "",
        *([] if namespace == "stereowalk::regmap" else
          ["using stereowalk::regmap::Access;", "using stereowalk::regmap::FieldInfo;",
           "using stereowalk::regmap::RegisterInfo;", ""]),
        f"inline constexpr std::uint8_t kBlockId = 0x{block.id:02X};",
        f"inline constexpr std::uint8_t kBlockVersion = {block.version};",
        "",
    ]
    for f in fields:
        # A register's only field carries the register's description too (as in the Markdown).
        desc = (sentence_join(f.reg.description, f.description)
                if f.whole and len(f.reg.fields) == 1 else f.description)
        out.append(f"// 0x{f.reg.address:02X} {f.reg.name}" +
                   ("" if f.whole else f".{f.name}") + f" {bits(f)}")
        out.append(f"inline constexpr FieldInfo {cpp_name(f)}{{{cpp_string(f.reg.name)}, "
                   f"{cpp_string(f.name)}, 0x{f.reg.address:02X}, {f.lsb}, {f.width}, "
                   f"{CPP_ACCESS[f.access]}, {f.reset}, {f.min}, {f.max}, "
                   f"{'true' if f.shadowed else 'false'}, {'true' if f.constant else 'false'},")
        out.append(f"    {cpp_string(desc)}}};")
    for c in block.constraints:
        out.append(f"// {c.name}: {c.high.stem} >= {c.low.stem} + {c.min_gap}" +
                   (f": {comment_text(c.description)}" if c.description else ""))
        out.append(f"inline constexpr std::uint32_t k{camel(c.name.lower())}MinGap = {c.min_gap};")
    out.append("")
    out.append("// Every field, by address then lsb.")
    out.append(f"inline constexpr std::array<FieldInfo, {len(fields)}> kFields{{{{")
    for f in fields:
        out.append(f"    {cpp_name(f)},")
    out.append("}};")
    out.append("")
    out.append("// Every register, by address.")
    out.append(f"inline constexpr std::array<RegisterInfo, {len(block.registers)}> kRegisters{{{{")
    for r in block.registers:
        out.append(f"    {{{cpp_string(r.name)}, 0x{r.address:02X}, {cpp_string(r.description)}}},")
    out.append("}};")
    out += [
        "",
        "namespace detail {",
        "// find_field() keys, in the order of kFields.",
        f"inline constexpr std::array<std::string_view, {len(fields)}> kFieldKeys{{{{",
    ]
    for f in fields:
        out.append(f"    {cpp_string(snake_key(f))},")
    out += [
        "}};",
        "}  // namespace detail",
        "",
        "// The field named in lower-case snake case: \"disp_min\" (a whole-register field),",
        "// \"ctrl_enable\" (register CTRL, field ENABLE); nullptr if there is none.",
        "constexpr const FieldInfo* find_field(std::string_view key) {",
        "  for (std::size_t i = 0; i < kFields.size(); ++i) {",
        "    if (detail::kFieldKeys[i] == key) return &kFields[i];",
        "  }",
        "  return nullptr;",
        "}",
        "",
        f"}}  // namespace {namespace}",
        "",
    ]
    return "\n".join(out)


# ------------------------------------------------------------------------------------------------
# Markdown


def md_cell(text: str) -> str:
    return text.replace("\\", "\\\\").replace("|", "\\|")


def sentence_join(*parts: str) -> str:
    parts = tuple(p for p in parts if p)
    out = ""
    for part in parts:
        if out:
            out += " " if out.endswith((".", "!", "?", ":", ";")) else ". "
        out += part
    return out


def gen_markdown(block: Block) -> str:
    title = block.prefix.capitalize()
    out = [
        f"<!-- {banner(block)} -->",
        f"# {title} engine registers",
        "",
    ]
    if block.description:
        out.append(f"{sentence_join(block.description)}: block id `0x{block.id:02X}`, "
                   f"register-map version {block.version}.")
    else:
        out.append(f"Block id `0x{block.id:02X}`, register-map version {block.version}.")
    out += [
        "",
        "## Bus",
        "",
        "8-bit address, 8-bit data (8051 external-memory style).",
        "",
        "- **Access**: `rw` read/write; `ro` read-only, driven by the engine; `ro (const)` "
        "read-only constant of the map (reads its reset value); `w1p` write 1 to pulse (reads 0).",
        "- Writes store the written bits of the `rw` and `w1p` fields without a range check; "
        "writes to `ro` fields and to unmapped addresses are ignored. Unmapped addresses and bits "
        "without a field read 0.",
        "- **Shadowed** fields are written into a shadow copy and take effect at the next frame "
        "start only, so a frame is never computed with mixed parameters.",
        "- **Range** is the legal values (inclusive) that the firmware and the host check before "
        "any write.",
        "- **Reset** and **Range** are field values, not shifted into the field's bit position.",
        "",
        "## Register map",
        "",
        "| Address | Register | Field | Bits | Access | Reset | Range | Shadowed | Description |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in block.registers:
        single = len(r.fields) == 1 and r.fields[0].whole
        if not single:
            out.append(f"| `0x{r.address:02X}` | `{r.name}` | | `[7:0]` | | `0x{r.reset:02X}` "
                       "| | | "
                       f"{md_cell(r.description)} |")
        for f in r.fields:
            desc = sentence_join(r.description, f.description) if single else f.description
            rng = f"{f.min}..{f.max}" if f.writable else "—"
            out.append(f"| `0x{r.address:02X}` | `{r.name}` | `{f.name}` | `{bits(f)}` | "
                       f"{f.access}{' (const)' if f.constant else ''} | {f.reset} | {rng} | {'yes' if f.shadowed else 'no'} | "
                       f"{md_cell(desc)} |")
    if block.constraints:
        out += ["", "Rules between fields (checked by the firmware before it writes, and by the "
                    "engine at each frame start):", ""]
        for c in block.constraints:
            out.append(f"- `{c.name}`: `{c.high.stem} >= {c.low.stem} + {c.min_gap}`" +
                       (f". {md_cell(c.description)}" if c.description else ""))
    out.append("")
    return "\n".join(out)


# ------------------------------------------------------------------------------------------------


def write_atomically(path: str, text: str) -> None:
    directory = os.path.dirname(os.path.abspath(path))
    os.makedirs(directory, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=directory, prefix=".tmp-", suffix=os.path.basename(path))
    umask = os.umask(0)
    os.umask(umask)
    try:
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp creates 0600; give the usual mode
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog=GENERATOR, description="Validate the stereo register map and generate its "
        "Verilog, register-block RTL, C, C++ and Markdown views. With no output option, only validates.")
    parser.add_argument("map", metavar="MAP.toml", help="the register map")
    parser.add_argument("--verilog", metavar="OUT.vh", help="Verilog localparam include")
    parser.add_argument("--rtl", metavar="OUT.sv", help="register block (SystemVerilog)")
    parser.add_argument("--c", metavar="OUT.h", help="C99 header (8051 firmware)")
    parser.add_argument("--cpp", metavar="OUT.hpp", help="C++17 header")
    parser.add_argument("--markdown", metavar="OUT.md", help="Markdown register table")
    parser.add_argument("--cpp-namespace", metavar="NS", default="stereowalk::regmap",
                        help="namespace of the C++ tables (default stereowalk::regmap)")
    args = parser.parse_args(argv)

    try:
        block = load(args.map)
    except MapError as e:
        for problem in e.problems:
            print(f"{GENERATOR}: error: {problem}", file=sys.stderr)
        return 1

    outputs = [(args.verilog, gen_verilog), (args.rtl, gen_rtl), (args.c, gen_c),
               (args.cpp, lambda b: gen_cpp(b, args.cpp_namespace)), (args.markdown, gen_markdown)]
    texts = [(path, gen(block)) for path, gen in outputs if path]  # everything, then write
    for path, text in texts:
        try:
            write_atomically(path, text)
        except OSError as e:
            print(f"{GENERATOR}: error: cannot write {path}: {e.strerror}", file=sys.stderr)
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
