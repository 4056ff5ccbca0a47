#!/usr/bin/env python3
"""Lists the functions of Rust files longer than a limit (default 80 lines), longest first.

A function starts at a line whose code begins with `fn` (after `pub`, `pub(crate)`,
`async`, `const`, `unsafe`) and ends at the first later line that closes a brace at the
same indentation. Used to keep `src/render/gpu/` readable (docs/architecture.md).

    python3 tools/fn_lengths.py [--limit N] FILE_OR_DIR...
"""
import os
import re
import sys

START = re.compile(r"^(\s*)(pub(\([^)]*\))?\s+)?((const|async|unsafe)\s+)*fn\s+(\w+)")


def functions(path):
    lines = open(path, encoding="utf-8").read().split("\n")
    for i, line in enumerate(lines):
        m = START.match(line)
        if not m:
            continue
        indent = m.group(1)
        # A declaration without a body (trait item) ends on its own line with `;`.
        j = i
        while j < len(lines) and "{" not in lines[j] and not lines[j].rstrip().endswith(";"):
            j += 1
        if j >= len(lines) or lines[j].rstrip().endswith(";"):
            continue
        end = j
        while end < len(lines) and not (lines[end].startswith(indent + "}") and end > i):
            if end == j and lines[j].rstrip().endswith("}") and lines[j].count("{") == lines[j].count("}"):
                break
            end += 1
        yield m.group(6), i + 1, end - i + 1


def main():
    args = sys.argv[1:]
    limit = 80
    if args[:1] == ["--limit"]:
        limit, args = int(args[1]), args[2:]
    found = []
    for target in args:
        paths = [target]
        if os.path.isdir(target):
            paths = [os.path.join(d, f) for d, _, fs in os.walk(target) for f in fs if f.endswith(".rs")]
        for path in sorted(paths):
            for name, line, length in functions(path):
                if length > limit:
                    found.append((length, f"{path}:{line}", name))
    for length, place, name in sorted(found, reverse=True):
        print(f"{length:5} {place} {name}")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
