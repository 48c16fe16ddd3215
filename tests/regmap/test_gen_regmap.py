#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Tests of regmap/gen_regmap.py: validation errors, and the five outputs checked by the tools that
consume them (C compiler, C++ compiler, SDCC if present, Verilator, Yosys if present). The
register block's behaviour is tested in Verilator by tests/rtl/test_mcu_regs.

Run by ctest as `regmap.generator`; also runs standalone: python3 tests/regmap/test_gen_regmap.py
Environment (all optional; defaults suit a checkout):
  STEREOWALK_REGMAP_GENERATOR  path of gen_regmap.py
  STEREOWALK_REGMAP_TOML       path of the good map (stereo_regs.toml)
  CC, CXX                      C and C++ compilers (default cc, c++)
  VERILATOR, SDCC, YOSYS       tools; tests needing them are skipped when not found
"""

from __future__ import annotations

import copy
import json
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import tomllib
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.normpath(os.path.join(HERE, "..", ".."))
GENERATOR = os.environ.get("STEREOWALK_REGMAP_GENERATOR",
                           os.path.join(REPO, "regmap", "gen_regmap.py"))
GOOD_MAP = os.environ.get("STEREOWALK_REGMAP_TOML",
                          os.path.join(REPO, "regmap", "stereo_regs.toml"))
CC = shlex.split(os.environ.get("CC") or "cc")
CXX = shlex.split(os.environ.get("CXX") or "c++")
VERILATOR = os.environ.get("VERILATOR") or shutil.which("verilator")
SDCC = os.environ.get("SDCC") or shutil.which("sdcc")
YOSYS = os.environ.get("YOSYS") or shutil.which("yosys")
BANNER = "generated from stereo_regs.toml by gen_regmap.py, do not edit"


def load_good() -> dict:
    with open(GOOD_MAP, "rb") as f:
        return tomllib.load(f)


# ------------------------------------------------------------------------------------------------
# A minimal TOML writer for the maps of these tests:
# scalars, [block], [[register]], [[register.field]]


def _value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, str):
        return json.dumps(v)  # JSON string escapes are valid TOML basic-string escapes
    raise TypeError(f"cannot write {v!r}")


def _scalars(table: dict) -> list[str]:
    return [f"{k} = {_value(v)}" for k, v in table.items() if not isinstance(v, (dict, list))]


def dump_toml(data: dict) -> str:
    lines = _scalars(data)
    for key, value in data.items():
        if isinstance(value, dict):
            lines += ["", f"[{key}]"] + _scalars(value)
    for reg in data.get("register", []):
        lines += ["", "[[register]]"] + _scalars(reg)
        for fld in reg.get("field", []):
            lines += ["[[register.field]]"] + _scalars(fld)
    for con in data.get("constraint", []):
        lines += ["", "[[constraint]]"] + _scalars(con)
    return "\n".join(lines) + "\n"


def reg(data: dict, name: str) -> dict:
    return next(r for r in data["register"] if r["name"] == name)


def fld(data: dict, reg_name: str, field_name: str) -> dict:
    return next(f for f in reg(data, reg_name)["field"] if f["name"] == field_name)


# ------------------------------------------------------------------------------------------------
# The expected contents, computed from the TOML independently of the generator


def expected_fields(data: dict) -> list[dict]:
    """Every field with its defaults applied and its generated names, by address then lsb."""
    out = []
    for r in sorted(data["register"], key=lambda r: r["address"]):
        for f in sorted(r["field"], key=lambda f: f["lsb"]):
            whole = f["name"] == r["name"]
            stem = r["name"] if whole else f"{r['name']}_{f['name']}"
            camel = "".join(p.capitalize() for p in stem.split("_"))
            out.append({
                "reg": r["name"], "name": f["name"], "address": r["address"], "lsb": f["lsb"],
                "width": f["width"], "access": f["access"], "reset": f["reset"],
                "min": f.get("min", 0), "max": f.get("max", (1 << f["width"]) - 1),
                "shadowed": f.get("shadowed", False),
                "constant": f.get("source") == "const",
                "mask": ((1 << f["width"]) - 1) << f["lsb"],
                "stem": stem, "cpp": "k" + camel, "key": stem.lower(),
            })
    return out


def run(cmd: list[str], cwd: str | None = None) -> subprocess.CompletedProcess:
    return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=300)


class GeneratorTestCase(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory(prefix="regmap-test-")
        self.tmp = self._tmp.name

    def tearDown(self):
        self._tmp.cleanup()

    def generate(self, data: dict | str, name: str = "stereo_regs.toml"):
        path = os.path.join(self.tmp, name)
        with open(path, "w", encoding="utf-8") as f:
            f.write(data if isinstance(data, str) else dump_toml(data))
        outs = {k: os.path.join(self.tmp, "out", n) for k, n in
                (("verilog", "stereo_regs.vh"), ("rtl", "stereo_regs.sv"), ("c", "stereo_regs.h"),
                 ("cpp", "stereo_regs.hpp"), ("markdown", "registers.md"))}
        cmd = [sys.executable, GENERATOR, path]
        for k, p in outs.items():
            cmd += [f"--{k}", p]
        return run(cmd), outs

    def assertRejected(self, data: dict | str, *patterns: str) -> str:
        """The generator exits 1, writes nothing, and stderr matches every pattern."""
        proc, outs = self.generate(data)
        self.assertEqual(proc.returncode, 1, f"expected exit 1\nstdout:{proc.stdout}\n"
                                             f"stderr:{proc.stderr}")
        for pattern in patterns:
            self.assertRegex(proc.stderr, pattern)
        self.assertIn("error", proc.stderr)
        for p in outs.values():
            self.assertFalse(os.path.exists(p), f"{p} written despite the error")
        return proc.stderr


# ------------------------------------------------------------------------------------------------


class ValidationTest(GeneratorTestCase):
    def setUp(self):
        super().setUp()
        self.data = load_good()

    def test_round_trip_of_the_test_writer(self):
        proc, _ = self.generate(self.data)
        self.assertEqual(proc.returncode, 0, proc.stderr)

    def test_toml_syntax_error(self):
        self.assertRejected("[block\nname = 1\n", r"TOML syntax error")

    def test_duplicate_register_name(self):
        dup = copy.deepcopy(reg(self.data, "SCRATCH"))
        dup["address"] = 0x10
        self.data["register"].append(dup)
        self.assertRejected(self.data, r"register SCRATCH: duplicate register name")

    def test_duplicate_address(self):
        reg(self.data, "SCRATCH")["address"] = 0x0E
        self.assertRejected(self.data,
                            r"register SCRATCH: duplicate address 0x0E \(also register NUM_UNITS\)")

    def test_duplicate_field_name(self):
        fld(self.data, "CTRL", "SOFT_RESET")["name"] = "ENABLE"
        self.assertRejected(self.data, r"register CTRL field ENABLE: duplicate field name")

    def test_address_out_of_range(self):
        for address in (256, -1):
            with self.subTest(address=address):
                reg(self.data, "SCRATCH")["address"] = address
                self.assertRejected(self.data, rf"register SCRATCH: address {address} is out of "
                                               r"range 0\.\.255")

    def test_fields_overlap(self):
        fld(self.data, "STATUS", "OVERFLOW")["lsb"] = 1
        self.assertRejected(self.data, r"register STATUS field OVERFLOW: bit 1 overlaps field "
                                       r"PARAMS_PENDING")

    def test_field_outside_the_byte(self):
        f = fld(self.data, "DISP_MIN", "DISP_MIN")
        f["lsb"] = 3
        self.assertRejected(self.data, r"register DISP_MIN field DISP_MIN: bits \[8:3\] .*outside "
                                       r"bits 0\.\.7")
        for lsb in (8, -1):
            with self.subTest(lsb=lsb):
                f["lsb"], f["width"] = lsb, 1
                f["reset"], f["min"], f["max"] = 0, 0, 1
                self.assertRejected(self.data, rf"register DISP_MIN field DISP_MIN: lsb {lsb} is "
                                               r"outside bits 0\.\.7")

    def test_width_below_one(self):
        for width in (0, -2):
            with self.subTest(width=width):
                fld(self.data, "CTRL", "ENABLE")["width"] = width
                self.assertRejected(self.data, rf"register CTRL field ENABLE: width {width} "
                                               r"must be at least 1")

    def test_values_must_fit_the_width(self):
        for key, value in (("reset", 64), ("min", 64), ("max", 64), ("reset", -1), ("max", -1)):
            with self.subTest(key=key, value=value):
                data = copy.deepcopy(self.data)
                fld(data, "DISP_MAX", "DISP_MAX")[key] = value
                self.assertRejected(data, rf"register DISP_MAX field DISP_MAX: {key} {value} does "
                                          r"not fit in 6 bits \(0\.\.63\)")
        # the defaults of a field without min/max span its width, so a 1-bit reset of 2 fails too
        fld(self.data, "CTRL", "ENABLE")["reset"] = 2
        self.assertRejected(self.data,
                            r"register CTRL field ENABLE: reset 2 does not fit in 1 bit ")

    def test_rw_reset_outside_its_range(self):
        fld(self.data, "DISP_MAX", "DISP_MAX")["reset"] = 1
        self.assertRejected(self.data, r"register DISP_MAX field DISP_MAX: reset 1 is outside the "
                                       r"legal range \[2, 63\]")

    def test_reset_outside_range_is_allowed_for_ro_fields(self):
        f = fld(self.data, "NUM_UNITS", "NUM_UNITS")
        f["min"], f["max"] = 1, 8  # reset 64
        proc, _ = self.generate(self.data)
        self.assertEqual(proc.returncode, 0, proc.stderr)

    def test_min_greater_than_max(self):
        f = fld(self.data, "DISP_MIN", "DISP_MIN")
        f["min"], f["max"] = 10, 5
        self.assertRejected(self.data, r"register DISP_MIN field DISP_MIN: min 10 is greater than "
                                       r"max 5")

    def test_min_greater_than_default_max(self):
        f = fld(self.data, "CTRL", "SOFT_RESET")  # w1p, 1 bit: default max 1
        f["min"] = 1
        f["max"] = 0
        self.assertRejected(self.data,
                            r"register CTRL field SOFT_RESET: min 1 is greater than max 0")

    def test_unknown_access(self):
        fld(self.data, "SCRATCH", "SCRATCH")["access"] = "wo"
        self.assertRejected(self.data, r"register SCRATCH field SCRATCH: unknown access 'wo' "
                                       r"\(allowed: rw, ro, w1p\)")

    def test_unknown_keys(self):
        cases = [
            (lambda d: fld(d, "CTRL", "ENABLE").__setitem__("defualt", 1),
             r"register CTRL field ENABLE: unknown key 'defualt'"),
            (lambda d: reg(d, "CTRL").__setitem__("adress", 2),
             r"register CTRL: unknown key 'adress'"),
            (lambda d: d["block"].__setitem__("vendor", "x"), r"\[block\]: unknown key 'vendor'"),
            (lambda d: d.__setitem__("extra", 1), r"stereo_regs.toml: unknown key 'extra'"),
        ]
        for mutate, pattern in cases:
            with self.subTest(pattern=pattern):
                data = copy.deepcopy(self.data)
                mutate(data)
                self.assertRejected(data, pattern)

    def test_missing_required_keys(self):
        cases = [(("CTRL", "ENABLE"), "reset"), (("CTRL", "ENABLE"), "access"),
                 (("CTRL", "ENABLE"), "width"), (("CTRL", "ENABLE"), "lsb"), (("CTRL",), "address")]
        for where, key in cases:
            with self.subTest(where=where, key=key):
                data = copy.deepcopy(self.data)
                table = fld(data, *where) if len(where) == 2 else reg(data, *where)
                del table[key]
                label = "register CTRL" + (" field ENABLE" if len(where) == 2 else "")
                self.assertRejected(data, rf"{label}: missing required key '{key}'")
        del self.data["block"]
        self.assertRejected(self.data, r"missing \[block\] table")

    def test_wrong_types(self):
        cases = [
            (lambda d: reg(d, "CTRL").__setitem__("address", "0x02"),
             r"register CTRL: 'address' must be an integer"),
            (lambda d: fld(d, "CTRL", "ENABLE").__setitem__("width", True),
             r"register CTRL field ENABLE: 'width' must be an integer, got bool"),
            (lambda d: fld(d, "CTRL", "ENABLE").__setitem__("shadowed", "yes"),
             r"register CTRL field ENABLE: 'shadowed' must be true or false"),
            (lambda d: fld(d, "CTRL", "ENABLE").__setitem__("description", 3),
             r"register CTRL field ENABLE: 'description' must be a string"),
        ]
        for mutate, pattern in cases:
            with self.subTest(pattern=pattern):
                data = copy.deepcopy(self.data)
                mutate(data)
                self.assertRejected(data, pattern)

    def test_bad_names(self):
        for name in ("ctrl", "DISP__MIN", "9LIVES", "A-B", "TRAILING_"):
            with self.subTest(name=name):
                data = copy.deepcopy(self.data)
                fld(data, "SCRATCH", "SCRATCH")["name"] = name
                reg(data, "SCRATCH")["name"] = name
                self.assertRejected(data, r"must be UPPER_SNAKE_CASE")

    def test_register_without_fields(self):
        del reg(self.data, "SCRATCH")["field"]
        self.assertRejected(self.data, r"register SCRATCH: has no fields")

    def test_generated_identifiers_must_not_collide(self):
        base = {"name": "X", "lsb": 0, "width": 1, "access": "rw", "reset": 0}
        cases = [
            # A_B.C and A.B_C both give STEREO_A_B_C_* and find_field("a_b_c")
            ([("A_B", 0x20, "C"), ("A", 0x21, "B_C")], r"register A field B_C: its Verilog name "
                                                       r"STEREO_A_B_C_LSB, .*find_field name a_b_c, "
                                                       r"RTL name a_b_c_o collide with register A_B "
                                                       r"field C"),
            # the register block's own ports and signals
            ([("BUS", 0x20, "RDATA")], r"register BUS field RDATA: its RTL name bus_rdata_o "
                                       r"collides with a fixed port or signal of the register "
                                       r"block"),
            ([("PARAMS_PENDING", 0x20, "PARAMS_PENDING")],
             r"register PARAMS_PENDING field PARAMS_PENDING: its RTL name params_pending_o "
             r"collides with a fixed port"),
            ([("FIELDS", 0x20, "FIELDS")], r"register FIELDS field FIELDS: its C\+\+ name kFields "
                                           r"collides with the field table"),
            ([("COUNT", 0x20, "COUNT")], r"register COUNT: its C name STEREO_REG_COUNT collides "
                                         r"with the register count"),
        ]
        for regs, pattern in cases:
            with self.subTest(regs=regs):
                data = copy.deepcopy(self.data)
                for rname, address, fname in regs:
                    data["register"].append({"name": rname, "address": address,
                                             "field": [dict(base, name=fname)]})
                self.assertRejected(data, pattern)

    def test_source_of_ro_fields(self):
        cases = [
            (lambda d: fld(d, "ID", "ID").__setitem__("source", "rom"),
             r"register ID field ID: unknown source 'rom' \(allowed: hw, const\)"),
            (lambda d: fld(d, "ID", "ID").__setitem__("source", 1),
             r"register ID field ID: 'source' must be a string"),
            (lambda d: fld(d, "SCRATCH", "SCRATCH").__setitem__("source", "const"),
             r"register SCRATCH field SCRATCH: 'source' applies to ro fields only \(this one is "
             r"rw\)"),
            (lambda d: fld(d, "CTRL", "SOFT_RESET").__setitem__("source", "hw"),
             r"register CTRL field SOFT_RESET: 'source' applies to ro fields only"),
        ]
        for mutate, pattern in cases:
            with self.subTest(pattern=pattern):
                data = copy.deepcopy(self.data)
                mutate(data)
                self.assertRejected(data, pattern)
        # "hw" is the default and may be written out
        fld(self.data, "WINDOW", "WINDOW")["source"] = "hw"
        proc, _ = self.generate(self.data)
        self.assertEqual(proc.returncode, 0, proc.stderr)

    def test_constraints(self):
        self.assertTrue(self.data.get("constraint"), "the map has a constraint to test")
        for key, value, message in (
                ("low", "DISP_MINN", r"constraint DISP_RANGE: low 'DISP_MINN' is not a field"),
                ("high", "STATUS_OVERFLOW", r"constraint DISP_RANGE: high 'STATUS_OVERFLOW' is "
                                            r"not writable"),
                ("min_gap", 300, r"constraint DISP_RANGE: min_gap 300 is out of range"),
                ("name", "disp range", r"UPPER_SNAKE_CASE"),
                ("unknown", 1, r"unknown")):
            with self.subTest(key=key):
                data = copy.deepcopy(self.data)
                data["constraint"][0][key] = value
                self.assertRejected(data, message)

    def test_only_rw_fields_are_shadowed(self):
        for reg_name, field_name, access in (("STATUS", "OVERFLOW", "ro"),
                                             ("CTRL", "SOFT_RESET", "w1p")):
            with self.subTest(access=access):
                data = copy.deepcopy(self.data)
                fld(data, reg_name, field_name)["shadowed"] = True
                self.assertRejected(data, rf"register {reg_name} field {field_name}: only rw "
                                          rf"fields can be shadowed \(this one is {access}\)")

    def test_every_problem_is_reported(self):
        fld(self.data, "DISP_MAX", "DISP_MAX")["reset"] = 1
        fld(self.data, "SCRATCH", "SCRATCH")["access"] = "wo"
        reg(self.data, "WINDOW")["address"] = 300
        stderr = self.assertRejected(self.data, "DISP_MAX", "SCRATCH", "WINDOW")
        self.assertEqual(len(stderr.strip().splitlines()), 3, stderr)


# ------------------------------------------------------------------------------------------------


class OutputsTest(GeneratorTestCase):
    """The good map generates, and each output says what the TOML says."""

    def setUp(self):
        super().setUp()
        self.data = load_good()
        with open(GOOD_MAP, encoding="utf-8") as f:
            proc, self.outs = self.generate(f.read())
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertEqual(proc.stderr, "")
        self.fields = expected_fields(self.data)
        self.registers = sorted(self.data["register"], key=lambda r: r["address"])

    def compile_and_run(self, compiler: list[str], flags: list[str], source: str,
                        suffix: str) -> str:
        src = os.path.join(self.tmp, "check" + suffix)
        exe = os.path.join(self.tmp, "check" + suffix.replace(".", "_"))
        with open(src, "w", encoding="utf-8") as f:
            f.write(source)
        proc = run(compiler + flags + ["-I", os.path.dirname(self.outs["c"]), src, "-o", exe])
        self.assertEqual(proc.returncode, 0, f"{' '.join(compiler + flags)} failed:\n"
                                             f"{proc.stdout}{proc.stderr}")
        self.assertEqual(proc.stderr, "", "warnings")
        proc = run([exe])
        self.assertEqual(proc.returncode, 0, proc.stdout + proc.stderr)
        return proc.stdout

    def test_banner_in_every_output(self):
        for path in self.outs.values():
            with open(path, encoding="utf-8") as f:
                self.assertIn(BANNER, f.read().splitlines()[0], path)

    def test_whole_register_fields_have_no_duplicated_name(self):
        with open(self.outs["c"]) as f:
            c = f.read()
        with open(self.outs["verilog"]) as f:
            v = f.read()
        self.assertIn("#define STEREO_DISP_MIN_MASK 0x3Fu", c)
        self.assertNotIn("STEREO_DISP_MIN_DISP_MIN", c + v)
        self.assertIn("localparam [7:0] STEREO_DISP_MIN_ADDR = 8'h04;", v)
        self.assertIn("localparam [5:0] STEREO_DISP_MAX_RESET = 6'h3F;", v)

    def test_c_header_values(self):
        lines = ["#include <stdio.h>", '#include "stereo_regs.h"', "int main(void) {",
                 "  unsigned a;",
                 '  printf("BLOCK %u %u %u\\n", STEREO_BLOCK_ID, STEREO_BLOCK_VERSION, '
                 "STEREO_REG_COUNT);"]
        expected = [f"BLOCK {self.data['block']['id']} {self.data['block']['version']} "
                    f"{len(self.registers)}"]
        for r in self.registers:
            lines.append(f'  printf("REG {r["name"]} %u\\n", STEREO_REG_{r["name"]});')
            expected.append(f"REG {r['name']} {r['address']}")
        for f in self.fields:
            n = f"STEREO_{f['stem']}"
            lines.append(f'  printf("FIELD {f["stem"]} %u %u %u %u %u\\n", {n}_LSB, {n}_MASK, '
                         f"{n}_RESET, {n}_MIN, {n}_MAX);")
            expected.append(f"FIELD {f['stem']} {f['lsb']} {f['mask']} {f['reset']} {f['min']} "
                            f"{f['max']}")
        lines += ["  for (a = 0; a < 300u; ++a) {",
                  "    if (STEREO_REG_IS_WRITABLE(a)) printf(\"W %u\\n\", a);",
                  "    if (STEREO_REG_IS_SHADOWED(a)) printf(\"S %u\\n\", a);",
                  "  }",
                  # a signed and an 8-bit argument must not warn either
                  "  { int i = 4; unsigned char b = 5;",
                  '    printf("X %d %d\\n", STEREO_REG_IS_WRITABLE(i) != 0, '
                  "STEREO_REG_IS_SHADOWED(b) != 0); }",
                  "  return 0;", "}", ""]
        for r in self.registers:
            if any(f["access"] in ("rw", "w1p") for f in r["field"]):
                expected.append(f"W {r['address']}")
            if any(f.get("shadowed", False) for f in r["field"]):
                expected.append(f"S {r['address']}")
        expected.append("X 1 1")
        out = self.compile_and_run(CC, ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic"],
                                   "\n".join(lines), ".c")
        self.assertEqual(out.splitlines(), expected)
        # spot checks against numbers read off the TOML by hand
        self.assertIn("REG DISP_MAX 5", out)
        self.assertIn("FIELD DISP_MAX 0 63 63 2 63", out)
        self.assertIn("FIELD CTRL_SOFT_RESET 1 2 0 0 1", out)

    def test_c_header_in_cplusplus(self):
        source = ('#include "stereo_regs.h"\n'
                  "static_assert(STEREO_REG_CTRL == 0x02u, \"\");\n"
                  "int main() { return STEREO_REG_IS_WRITABLE(STEREO_REG_CTRL) ? 0 : 1; }\n")
        self.compile_and_run(CXX, ["-std=c++17", "-Wall", "-Wextra", "-Wpedantic", "-Wconversion",
                                   "-Werror"], source, ".cc")

    @unittest.skipUnless(SDCC, "sdcc not found")
    def test_c_header_with_sdcc(self):
        src = os.path.join(self.tmp, "mcu.c")
        with open(src, "w") as f:
            f.write('#include "stereo_regs.h"\n'
                    "unsigned char clamp_write(unsigned char addr, unsigned char value) {\n"
                    "  if (!STEREO_REG_IS_WRITABLE(addr)) return 0;\n"
                    "  if (addr == STEREO_REG_DISP_MAX && value > STEREO_DISP_MAX_MAX)\n"
                    "    value = STEREO_DISP_MAX_MAX;\n"
                    "  return (unsigned char)(value & STEREO_DISP_MAX_MASK);\n"
                    "}\n")
        proc = run([SDCC, "-mmcs51", "--std-c99", "-c", "-I", os.path.dirname(self.outs["c"]),
                    src, "-o", os.path.join(self.tmp, "mcu.rel")], cwd=self.tmp)
        self.assertEqual(proc.returncode, 0, proc.stdout + proc.stderr)
        self.assertNotIn("warning", (proc.stdout + proc.stderr).lower())

    def test_cpp_header(self):
        lines = ['#include "stereo_regs.hpp"', "#include <cstdio>",
                 "namespace rm = stereowalk::regmap;",
                 'static_assert(rm::find_field("disp_max") != nullptr);',
                 'static_assert(rm::find_field("disp_max")->reset == 63);',
                 'static_assert(rm::find_field("disp_max")->address == 0x05);',
                 'static_assert(rm::find_field("disp_min")->address == 0x04);',
                 'static_assert(rm::find_field("ctrl_enable")->address == 0x02);',
                 'static_assert(rm::find_field("status_overflow")->mask() == 0x04);',
                 'static_assert(rm::find_field("DISP_MAX") == nullptr);',
                 'static_assert(rm::find_field("nope") == nullptr);',
                 "static_assert(rm::kDispMin.max == 61 && rm::kDispMin.shadowed);",
                 "static_assert(rm::kCtrlEnable.access == rm::Access::kReadWrite);",
                 "static_assert(rm::kCtrlSoftReset.access == rm::Access::kWrite1Pulse);",
                 "static_assert(rm::kStatusOverflow.access == rm::Access::kReadOnly);",
                 "static_assert(rm::kId.constant && rm::kVersion.constant);",
                 "static_assert(!rm::kStatusOverflow.constant && !rm::kWindow.constant);",
                 f"static_assert(rm::kBlockId == {self.data['block']['id']});",
                 f"static_assert(rm::kBlockVersion == {self.data['block']['version']});",
                 f"static_assert(rm::kFields.size() == {len(self.fields)});",
                 f"static_assert(rm::kRegisters.size() == {len(self.registers)});"]
        access = {"rw": 0, "ro": 1, "w1p": 2}
        for i, f in enumerate(self.fields):
            lines.append(f"static_assert(rm::kFields[{i}].name == rm::{f['cpp']}.name && "
                         f"rm::kFields[{i}].reg == rm::{f['cpp']}.reg);")
            lines.append(f'static_assert(rm::find_field("{f["key"]}") == &rm::kFields[{i}]);')
        lines += [
            "int main() {",
            "  for (const rm::FieldInfo& f : rm::kFields)",
            '    std::printf("F %.*s %.*s %u %u %u %d %u %u %u %d %d %u\\n", int(f.reg.size()), '
            "f.reg.data(), int(f.name.size()), f.name.data(), unsigned(f.address), "
            "unsigned(f.lsb), unsigned(f.width), int(f.access), unsigned(f.reset), "
            "unsigned(f.min), unsigned(f.max), int(f.shadowed), int(f.constant), "
            "unsigned(f.mask()));",
            "  for (const rm::RegisterInfo& r : rm::kRegisters)",
            '    std::printf("R %.*s %u\\n", int(r.name.size()), r.name.data(), '
            "unsigned(r.address));",
            "  return 0;", "}", ""]
        expected = [f"F {f['reg']} {f['name']} {f['address']} {f['lsb']} {f['width']} "
                    f"{access[f['access']]} {f['reset']} {f['min']} {f['max']} "
                    f"{int(f['shadowed'])} {int(f['constant'])} {f['mask']}" for f in self.fields]
        expected += [f"R {r['name']} {r['address']}" for r in self.registers]
        out = self.compile_and_run(CXX, ["-std=c++17", "-Wall", "-Wextra", "-Wpedantic",
                                         "-Wconversion", "-Wshadow", "-Werror"],
                                   "\n".join(lines), ".cpp")
        self.assertEqual(out.splitlines(), expected)

    def verilog_lint(self, expect: dict[str, int], tweak: str | None = None):
        """Lints a module that includes the .vh, XORs every localparam into its output and checks
        each value at elaboration ($error in a generate-if, which Verilator evaluates)."""
        with open(self.outs["verilog"]) as f:
            declared = re.findall(r"^localparam (\[\d+:0\]|integer) (\w+) = ", f.read(), re.M)
        self.assertEqual(sorted(n for _, n in declared), sorted(expect))
        body = []
        for i, (kind, name) in enumerate(declared):
            value = expect[name] + (1 if name == tweak else 0)
            literal = str(value) if kind == "integer" else \
                f"{int(kind[1:].split(':')[0]) + 1}'d{value}"
            body.append(f"  if ({name} != {literal}) begin : g_check_{i}\n"
                        f'    $error("{name} is %0d, expected {value}", {name});\n  end')
        xor = " ^ ".join(f"(^{name})" for _, name in declared)
        module = os.path.join(self.tmp, "regmap_lint.sv")
        with open(module, "w") as f:
            f.write("module regmap_lint (output logic o);\n"
                    '`include "stereo_regs.vh"\n'
                    f"  assign o = {xor};\n" + "\n".join(body) + "\nendmodule\n")
        return run([VERILATOR, "--lint-only", "-Wall", "-I" + os.path.dirname(self.outs["verilog"]),
                    module], cwd=self.tmp)

    @unittest.skipUnless(VERILATOR, "verilator not found")
    def test_verilog_include(self):
        expect = {"STEREO_BLOCK_ID": self.data["block"]["id"],
                  "STEREO_BLOCK_VERSION": self.data["block"]["version"]}
        for r in self.registers:
            expect[f"STEREO_{r['name']}_ADDR"] = r["address"]
        for f in self.fields:
            for key in ("lsb", "width", "reset", "min", "max"):
                expect[f"STEREO_{f['stem']}_{key.upper()}"] = f[key]
        for c in self.data.get("constraint", []):
            expect[f"STEREO_{c['name']}_MIN_GAP"] = c["min_gap"]
        proc = self.verilog_lint(expect)
        self.assertEqual(proc.returncode, 0, proc.stdout + proc.stderr)
        self.assertEqual(proc.stdout + proc.stderr, "")
        # the value checks are live: one wrong expectation fails the lint
        proc = self.verilog_lint(expect, tweak="STEREO_DISP_MAX_RESET")
        self.assertNotEqual(proc.returncode, 0)
        self.assertIn("STEREO_DISP_MAX_RESET is 63, expected 64", proc.stdout + proc.stderr)

    @unittest.skipUnless(VERILATOR, "verilator not found")
    def test_verilog_include_in_two_modules(self):
        """No include guard: every module of one compilation unit includes the file itself."""
        module = os.path.join(self.tmp, "two.sv")
        with open(module, "w") as f:
            f.write("module two_leaf (output logic [7:0] o);\n"
                    '`include "stereo_regs.vh"\n'
                    "  assign o = STEREO_CTRL_ADDR;\nendmodule\n"
                    "module two (output logic [7:0] o, output logic [7:0] p);\n"
                    '`include "stereo_regs.vh"\n'
                    "  two_leaf u_leaf (.o(o));\n"
                    "  assign p = STEREO_BLOCK_ID;\nendmodule\n")
        proc = run([VERILATOR, "--lint-only", "-Wall", "-Wno-DECLFILENAME", "--top-module", "two",
                    "-I" + os.path.dirname(self.outs["verilog"]), module], cwd=self.tmp)
        self.assertEqual((proc.returncode, proc.stdout + proc.stderr), (0, ""))

    def expected_rtl_ports(self, fields: list[dict]) -> dict[str, tuple[str, int]]:
        ports = {"clk_i": ("input", 1), "rst_ni": ("input", 1), "bus_wr_i": ("input", 1),
                 "bus_rd_i": ("input", 1), "bus_addr_i": ("input", 8),
                 "bus_wdata_i": ("input", 8), "bus_rdata_o": ("output", 8),
                 "commit_i": ("input", 1), "params_pending_o": ("output", 1)}
        for f in fields:
            if f["access"] in ("rw", "w1p"):
                ports[f["key"] + "_o"] = ("output", f["width"])
            elif not f["constant"]:
                ports[f["key"] + "_i"] = ("input", f["width"])
        return ports

    @staticmethod
    def rtl_ports(path: str) -> dict[str, tuple[str, int]]:
        with open(path, encoding="utf-8") as f:
            text = f.read()
        header = text[text.index("\nmodule "):text.index("\n);")]
        ports = {}
        for m in re.finditer(r"^  (input|output) +logic(?: \[(\d+):0\])? +(\w+),?$", header, re.M):
            ports[m.group(3)] = (m.group(1), int(m.group(2)) + 1 if m.group(2) else 1)
        return ports

    def test_rtl_ports(self):
        ports = self.rtl_ports(self.outs["rtl"])
        self.assertEqual(ports, self.expected_rtl_ports(self.fields))
        # the names the engine top instantiates
        for name, direction, width in (
                ("ctrl_enable_o", "output", 1), ("ctrl_soft_reset_o", "output", 1),
                ("status_params_rejected_i", "input", 1), ("disp_max_o", "output", 6),
                ("output_mode_o", "output", 2), ("frame_count_lo_i", "input", 8),
                ("num_units_i", "input", 8), ("scratch_o", "output", 8)):
            self.assertEqual(ports.get(name), (direction, width), name)
        self.assertNotIn("id_i", ports)
        self.assertNotIn("version_i", ports)

    # Maps that exercise the corners of the RTL generator: multi-bit w1p and ro fields, a
    # register with only a w1p field, partly constant registers, addresses 0x00 and 0xFF, data
    # bits no field writes, no shadowed field, no writable field at all.
    @staticmethod
    def corner_maps() -> dict[str, dict]:
        def field(name, lsb, width, access, reset=0, **extra):
            return dict({"name": name, "lsb": lsb, "width": width, "access": access,
                         "reset": reset}, **extra)
        block = {"name": "stereo", "id": 1, "version": 2}
        return {
            "unshadowed": {"block": block, "register": [
                {"name": "A", "address": 0x00, "field": [field("X", 2, 3, "rw", 5)]},
                {"name": "P", "address": 0x10, "field": [field("GO", 6, 2, "w1p")]},
                {"name": "K", "address": 0xFF, "field": [field("H", 0, 4, "ro"),
                                                         field("C", 4, 4, "ro", 9,
                                                               source="const")]}]},
            "shadowed_runs": {"block": block, "register": [
                {"name": f"S{a:02X}", "address": a, "field": [
                    field("V", 0, 8, "rw", a, shadowed=True)]} for a in (0x00, 0x01, 0x05, 0xFE,
                                                                         0xFF)]},
            "read_only": {"block": block, "register": [
                {"name": "ID", "address": 0x00, "field": [field("ID", 0, 8, "ro", 1,
                                                                source="const")]},
                {"name": "IN", "address": 0x01, "field": [field("IN", 1, 3, "ro")]}]},
        }

    def generate_corner(self, name: str, data: dict) -> str:
        proc, outs = self.generate(data, name=f"{name}.toml")
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertEqual(self.rtl_ports(outs["rtl"]),
                         self.expected_rtl_ports(expected_fields(data)))
        return outs["rtl"]

    @unittest.skipUnless(VERILATOR, "verilator not found")
    def test_rtl_lint(self):
        cases = [("stereo", self.outs["rtl"])]
        for name, data in self.corner_maps().items():
            with self.subTest(map=name):
                cases.append((name, self.generate_corner(name, data)))
        for name, path in cases:
            with self.subTest(map=name):
                proc = run([VERILATOR, "--lint-only", "-Wall", path], cwd=self.tmp)
                self.assertEqual((proc.returncode, proc.stdout + proc.stderr), (0, ""))

    @unittest.skipUnless(YOSYS, "yosys not found")
    def test_rtl_yosys(self):
        cases = [("stereo", self.outs["rtl"])]
        for name, data in self.corner_maps().items():
            cases.append((name, self.generate_corner(name, data)))
        for name, path in cases:
            with self.subTest(map=name):
                proc = run([YOSYS, "-q", "-p", f"read_verilog -sv {path}; synth -top stereo_regs"],
                           cwd=self.tmp)
                self.assertEqual((proc.returncode, proc.stdout + proc.stderr), (0, ""))

    def test_markdown(self):
        with open(self.outs["markdown"], encoding="utf-8") as f:
            md = f.read()
        self.assertRegex(md, r"(?m)^# ")
        self.assertIn("8-bit address, 8-bit data", md)
        rows = [line for line in md.splitlines() if line.startswith("| `0x")]
        self.assertIn("| `0x05` | `DISP_MAX` | `DISP_MAX` | `[5:0]` | rw | 63 | 2..63 | yes |",
                      md)
        self.assertIn("| `0x02` | `CTRL` | `SOFT_RESET` | `[1]` | w1p | 0 | 0..1 | no |", md)
        self.assertIn("| `0x00` | `ID` | `ID` | `[7:0]` | ro (const) | 83 | — | no |", md)
        self.assertIn("| `0x0D` | `WINDOW` | `WINDOW` | `[7:0]` | ro | 9 | — | no |", md)
        for f in self.fields:
            self.assertTrue(any(f"| `{f['reg']}` | `{f['name']}` |" in row for row in rows),
                            f["stem"])

    def test_descriptions_are_escaped(self):
        nasty = 'a */ b /* c "q" \\ d ??/ e | f \u2264 g\n  h `define X \\'
        data = copy.deepcopy(self.data)
        data["block"]["description"] = nasty
        reg(data, "CTRL")["description"] = nasty
        fld(data, "CTRL", "ENABLE")["description"] = nasty
        fld(data, "DISP_MIN", "DISP_MIN")["description"] = nasty
        proc, outs = self.generate(data)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.outs = outs
        self.compile_and_run(CC, ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic"],
                             '#include "stereo_regs.h"\nint main(void) { return 0; }\n', ".c")
        self.compile_and_run(
            CXX, ["-std=c++17", "-Wall", "-Wextra", "-Wpedantic", "-Wconversion", "-Werror"],
            '#include "stereo_regs.hpp"\n'
            'static_assert(stereowalk::regmap::kCtrlEnable.description == '
            '"a */ b /* c \\"q\\" \\\\ d ?\\?/ e | f \\u2264 g h `define X \\\\");\n'
            "int main() { return 0; }\n", ".cpp")
        with open(outs["markdown"], encoding="utf-8") as f:
            row = next(line for line in f if "`ENABLE`" in line)
        self.assertEqual(row.count("|") - row.count("\\|"), 10, row)  # the | is escaped
        if VERILATOR:
            module = os.path.join(self.tmp, "m.sv")
            with open(module, "w") as f:
                f.write('module m (output logic [7:0] o);\n`include "stereo_regs.vh"\n'
                        "  assign o = STEREO_CTRL_ADDR;\nendmodule\n")
            proc = run([VERILATOR, "--lint-only", "-Wall", "-Wno-UNUSEDPARAM",  # only the syntax
                        "-I" + os.path.dirname(outs["verilog"]), module], cwd=self.tmp)
            self.assertEqual(proc.returncode, 0, proc.stdout + proc.stderr)

    def test_validate_only_and_deterministic_output(self):
        proc = run([sys.executable, GENERATOR, GOOD_MAP])
        self.assertEqual((proc.returncode, proc.stdout, proc.stderr), (0, "", ""))
        with open(GOOD_MAP, encoding="utf-8") as f:
            text = f.read()
        first = {}
        for k, p in self.outs.items():
            with open(p, encoding="utf-8") as f:
                first[k] = f.read()
        # elsewhere, under another directory: same bytes (no paths, no dates in the outputs)
        sub = os.path.join(self.tmp, "elsewhere")
        os.mkdir(sub)
        proc, outs = self.generate(text, name=os.path.join("elsewhere", "stereo_regs.toml"))
        self.assertEqual(proc.returncode, 0, proc.stderr)
        for k, p in outs.items():
            with open(p, encoding="utf-8") as f:
                self.assertEqual(f.read(), first[k], k)


if __name__ == "__main__":
    unittest.main(verbosity=2)
