#!/usr/bin/env python3
"""Lists Rust files over 600 lines and functions over 150 lines (docs/developing.md, "Sizes").

Usage: scripts/sizes.py [--check]   (--check: exit 1 when one is not in docs/developing.md's
table of reasons). A function is counted from its `fn` line to the line of its closing brace
(strings and comments are skipped when matching braces).
"""
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
FILE_LIMIT, FN_LIMIT = 600, 150
FN_RE = re.compile(r"^\s*(pub(\([^)]*\))?\s+)?(const\s+)?(async\s+)?(unsafe\s+)?(extern\s+\"C\"\s+)?fn\s+([A-Za-z0-9_]+)")


def strip(line, state):
    """The line without string/char literals and comments; state carries block comments."""
    out, i, n = [], 0, len(line)
    while i < n:
        if state["block"]:
            j = line.find("*/", i)
            if j < 0:
                return "".join(out)
            state["block"], i = False, j + 2
            continue
        c = line[i]
        if line.startswith("//", i):
            break
        if line.startswith("/*", i):
            state["block"], i = True, i + 2
            continue
        if c == '"':
            j = i + 1
            while j < n and line[j] != '"':
                j += 2 if line[j] == "\\" else 1
            i = j + 1
            continue
        if c == "'" and i + 2 < n and (line[i + 2] == "'" or line[i + 1] == "\\"):
            j = line.find("'", i + 2 if line[i + 1] == "\\" else i + 1)
            i = (j + 1) if j > 0 else n
            continue
        out.append(c)
        i += 1
    return "".join(out)


def functions(path):
    lines = path.read_text(encoding="utf-8", errors="replace").splitlines()
    state = {"block": False}
    code = [strip(l, state) for l in lines]
    found = []
    for i, l in enumerate(code):
        m = FN_RE.match(l)
        if not m:
            continue
        depth, started = 0, False
        for j in range(i, len(code)):
            if not started and ";" in code[j] and "{" not in code[j]:
                break  # a declaration without a body
            for c in code[j]:
                if c == "{":
                    depth, started = depth + 1, True
                elif c == "}":
                    depth -= 1
            if started and depth == 0:
                found.append((m.group(7), i + 1, j - i + 1))
                break
    return len(lines), found


def main():
    rows = []
    for p in sorted((ROOT / "crates").rglob("*.rs")):
        if "target" in p.parts:
            continue
        n, fns = functions(p)
        rel = p.relative_to(ROOT).as_posix()
        if n > FILE_LIMIT:
            rows.append((rel, None, n))
        for name, line, length in fns:
            if length > FN_LIMIT:
                rows.append((rel, f"{name} (line {line})", length))
    doc = (ROOT / "docs/developing.md").read_text(encoding="utf-8")
    missing = 0
    for rel, fn, n in rows:
        what = f"{rel}: {fn}" if fn else rel
        name = f"`{fn.split(' ')[0]}`" if fn else "(file)"
        listed = any(f"`{rel}`" in l and name in l for l in doc.splitlines() if l.startswith("|"))
        missing += not listed
        print(f"{n:5d}  {what}{'' if listed else '   (no reason in docs/developing.md)'}")
    if "--check" in sys.argv and missing:
        sys.exit(1)


if __name__ == "__main__":
    main()
