#!/usr/bin/env python3
"""List the Rust functions longer than a limit (default 100 lines), signature to closing brace.

`python3 scripts/long_functions.py [--limit N] [PATH...]` (default: every .rs file of the
workspace outside target/). Exits 1 when one is found, so that CI keeps the rule. A function is a
line `fn NAME` (any visibility, qualifiers and indentation) up to the first line after it that
closes at the same indentation: rustfmt's layout, which the test command enforces.
"""
import argparse
import pathlib
import re
import sys

FN = re.compile(r"^(\s*)(pub(\([^)]*\))?\s+)?((const|async|unsafe|extern\s+\"C\")\s+)*fn\s+(\w+)")


def functions(path):
    lines = path.read_text(encoding="utf-8").splitlines()
    for i, line in enumerate(lines):
        m = FN.match(line)
        if not m or line.rstrip().endswith(";"):
            continue
        indent = m.group(1)
        for j in range(i, len(lines)):
            if lines[j] == indent + "}" or (j == i and line.rstrip().endswith("}")):
                yield m.group(6), i + 1, j - i + 1
                break


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--limit", type=int, default=100)
    ap.add_argument("paths", nargs="*")
    args = ap.parse_args()
    root = pathlib.Path(__file__).resolve().parent.parent
    given = [pathlib.Path(p).resolve() for p in args.paths] or [root]
    paths = [
        f
        for g in given
        for f in ([g] if g.is_file() else g.rglob("*.rs"))
        if "target" not in f.relative_to(root).parts
    ]
    long = []
    for path in sorted(paths):
        for name, line, length in functions(path):
            if length > args.limit:
                long.append((length, f"{path.relative_to(root)}:{line}", name))
    for length, where, name in sorted(long, reverse=True):
        print(f"{length:5d} lines  {where}  fn {name}")
    if long:
        print(f"{len(long)} functions over {args.limit} lines")
        return 1
    print(f"no function over {args.limit} lines")
    return 0


if __name__ == "__main__":
    sys.exit(main())
