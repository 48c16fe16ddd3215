#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Checks (or adds) the licence line of every tracked source file.

Every C, C++, SystemVerilog, Python, shell and CMake file the repository tracks starts with
`SPDX-License-Identifier: Apache-2.0` in its comment syntax (after a `#!` line, if any). The
data in tests/data keeps its own terms and is not touched.

Usage: scripts/spdx.py [--fix] [REPO]
  Without --fix: lists the files without the line on stderr, exit status 1 if there are any
  (77, ctest's skip, outside a git checkout).
  --fix: adds the line where it is missing.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

TAG = "SPDX-License-Identifier: Apache-2.0"
SLASH = {".c", ".h", ".cpp", ".hpp", ".sv", ".v", ".vh", ".svh", ".vlt"}
HASH = {".py", ".sh", ".cmake", ".toml"}
HASH_NAMES = {"CMakeLists.txt", "run"}  # run: .ci/run
EXCLUDED_DIRS = ("tests/data/",)


def comment_of(path: Path) -> str | None:
    if path.suffix in SLASH:
        return "// " + TAG
    if path.suffix in HASH or path.name in HASH_NAMES:
        return "# " + TAG
    return None


def has_tag(lines: list[str]) -> bool:
    return any(TAG in line for line in lines[:3])


def main(argv: list[str]) -> int:
    fix = "--fix" in argv
    rest = [a for a in argv if a != "--fix"]
    repo = Path(rest[0] if rest else Path(__file__).resolve().parent.parent)
    if not (repo / ".git").exists():
        # A source tree without its history (an archive): nothing says which files are tracked.
        print(f"spdx: {repo} is not a git checkout: not checked", file=sys.stderr)
        return 77
    try:
        tracked = subprocess.run(["git", "-C", str(repo), "ls-files"], check=True,
                                 capture_output=True, text=True).stdout.split("\n")
    except (OSError, subprocess.CalledProcessError) as e:
        print(f"spdx: {repo}: cannot list the tracked files ({e})", file=sys.stderr)
        return 2
    missing = []
    for name in filter(None, tracked):
        if name.startswith(EXCLUDED_DIRS):
            continue
        path = repo / name
        comment = comment_of(path)
        if comment is None or not path.is_file():
            continue
        text = path.read_text(encoding="utf-8")
        lines = text.split("\n")
        if has_tag(lines):
            continue
        missing.append(name)
        if fix:
            at = 1 if lines and lines[0].startswith("#!") else 0
            lines.insert(at, comment)
            path.write_text("\n".join(lines), encoding="utf-8")
    if missing and not fix:
        print(f"spdx: {len(missing)} tracked source files lack the line '{TAG}':",
              file=sys.stderr)
        for name in missing:
            print(f"  {name}", file=sys.stderr)
        print("spdx: add it with scripts/spdx.py --fix", file=sys.stderr)
        return 1
    if fix:
        print(f"spdx: added the licence line to {len(missing)} files")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
