#!/usr/bin/env python3
"""Compares two output trees (from scripts/compare-runs.sh) file by file.

Every ``*.json`` is compared as a tree, every ``*.csv`` cell by cell (as text, or as the same
f64 written in another form), after removing what
legitimately differs between two runs of two builds: wall times, throughputs, versions,
commits, provenance and the output folder's own path. Anything else must be identical,
number for number. Exit status 1 (and a list) when a file differs or is missing.
"""
import json
import sys
from pathlib import Path

IGNORED_KEYS = {
    "provenance",
    "version",
    "git_commit",
    "wall_seconds",
    "wall_s",
    "particle_steps_per_second",
    "steps_per_second",
    "records_per_second",
    "created_unix_s",
    "elapsed_s",
}


def strip(value, roots):
    if isinstance(value, dict):
        return {k: strip(v, roots) for k, v in value.items() if k not in IGNORED_KEYS and "wall" not in k}
    if isinstance(value, list):
        return [strip(v, roots) for v in value]
    if isinstance(value, str):
        for r in roots:
            value = value.replace(r, "<out>")
        return value
    return value


def same_cell(x: str, y: str) -> bool:
    """Equal text, or the same number written in another form (``0.0005`` and ``5e-4``:
    the number formatter's plain/exponent choice is not a difference in the number)."""
    if x == y:
        return True
    try:
        return float(x) == float(y)
    except ValueError:
        return False


def same_csv(a: str, b: str) -> bool:
    la, lb = a.splitlines(), b.splitlines()
    if len(la) != len(lb):
        return False
    for x, y in zip(la, lb):
        cx, cy = x.split(","), y.split(",")
        if len(cx) != len(cy) or not all(same_cell(p, q) for p, q in zip(cx, cy)):
            return False
    return True


def main(old: Path, new: Path) -> int:
    roots = [str(old), str(new)]
    bad = []
    files = sorted(p.relative_to(old) for p in old.rglob("*") if p.suffix in (".json", ".csv"))
    for rel in files:
        a, b = old / rel, new / rel
        if not b.exists():
            bad.append(f"{rel}: missing in {new}")
            continue
        if rel.suffix == ".json":
            ja = strip(json.loads(a.read_text()), roots)
            jb = strip(json.loads(b.read_text()), roots)
            if ja != jb:
                bad.append(f"{rel}: differs")
        elif not same_csv(a.read_text().replace(str(old), "<out>"), b.read_text().replace(str(new), "<out>")):
            bad.append(f"{rel}: differs")
    extra = sorted(
        p.relative_to(new) for p in new.rglob("*") if p.suffix in (".json", ".csv") and not (old / p.relative_to(new)).exists()
    )
    bad += [f"{rel}: only in {new}" for rel in extra]
    print(f"compared {len(files)} file(s): {len(bad)} difference(s)")
    for line in bad:
        print("  " + line)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(Path(sys.argv[1]), Path(sys.argv[2])))
