#!/usr/bin/env python3
"""Lists the functions of the non-test C++ sources longer than a limit (issue 39 asks none over
120 lines but data tables), longest first: lines, file, first line, signature.

    python3 scripts/long-functions.py [LIMIT]

A scan of the text, not a parse: a function is a line at column 0 that opens a parameter list,
whose body's brace closes it (signatures over several lines included); lambdas count towards the
function they are in. Run it in the repository (it reads the files git tracks)."""
import re
import subprocess
import sys

SKIP = ("namespace", "struct", "class", "enum", "union", "extern", "using", "template",
        "static_assert", "#")


def functions(path):
    lines = open(path, encoding="utf-8").read().split("\n")
    i = 0
    while i < len(lines):
        line = lines[i]
        if (re.match(r"^[A-Za-z~].*\(", line) and not line.startswith(SKIP)
                and not line.rstrip().endswith(";")):
            j = i
            while j < len(lines) and j < i + 8 and not lines[j].rstrip().endswith((";", "{")):
                j += 1
            if j < len(lines) and lines[j].rstrip().endswith("{"):
                depth, k = 0, j
                while k < len(lines):
                    depth += lines[k].count("{") - lines[k].count("}")
                    if depth == 0:
                        break
                    k += 1
                yield k - i + 1, i + 1, line.strip()
                i = k + 1
                continue
        i += 1


def main():
    limit = int(sys.argv[1]) if len(sys.argv) > 1 else 120
    files = subprocess.check_output(["git", "ls-files", "*.cpp", "*.hpp"], text=True).split()
    found = []
    for f in files:
        if f.startswith(("tests/", "bench/", "examples/")):
            continue
        found += [(n, f, at, sig) for n, at, sig in functions(f) if n > limit]
    for n, f, at, sig in sorted(found, reverse=True):
        print(f"{n:4d}  {f}:{at}  {sig[:80]}")
    print(f"{len(found)} functions over {limit} lines")


if __name__ == "__main__":
    main()
