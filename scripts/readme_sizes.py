#!/usr/bin/env python3
"""The front-door sizes the README quotes outside its memory tables.

    python3 scripts/readme_sizes.py TABLES            rewrite them in README.md
    python3 scripts/readme_sizes.py --check TABLES    exit 1 when one differs

TABLES is the link check's output (scripts/readme-memory.sh passes it): its
`Analyzer<caps::X>` and `ContactForceSolver<caps::X>` rows give the capacity
table of "Using the kernel"; capi/include/grasp_kernel.h's GK_*_SIZE
constants (which `cargo test -p grasp-capi` checks against the Rust types)
give the C API's size table of "From C and C++".
"""
import re
import sys


def grouped(n):
    return f"{n:,}"


def rows_wanted(tables, header):
    sizes = {k: int(v) for k, v in re.findall(r"^\| `([^`]+)` \| (\d+) \|$", tables, re.M)}
    defs = {k: int(v) for k, v in re.findall(r"#define (GK_\w+_SIZE) (\d+)", header)}
    want = []
    for preset in ("Shipped", "Small"):
        # | `caps::Shipped` (the CLI's) | 16 | 32 | 8 | 467,728 B (its solver included) | 301,088 B |
        row = re.compile(
            r"^(\| `caps::" + preset + r"` [^|]*\|[^|]*\|[^|]*\|[^|]*\| )[\d,]+"
            r"( B \(its solver included\) \| )[\d,]+( B \|)$",
            re.M,
        )
        a = sizes[f"Analyzer<caps::{preset}>"]
        s = sizes[f"ContactForceSolver<caps::{preset}>"]
        want.append((f"caps::{preset} row", row, (grouped(a), grouped(s))))
    for label, name in (
        ("grasp (`GK_GRASP_*_SIZE`)", "GRASP"),
        ("analyzer (`GK_ANALYZER_*_SIZE`, its solver included)", "ANALYZER"),
        ("contact-force solver (`GK_SOLVER_*_SIZE`)", "SOLVER"),
    ):
        row = re.compile(r"^(\| " + re.escape(label) + r" \| )[\d,]+( \| )[\d,]+( \|)$", re.M)
        small, shipped = defs[f"GK_{name}_SMALL_SIZE"], defs[f"GK_{name}_SHIPPED_SIZE"]
        want.append((f"C API {name.lower()} row", row, (grouped(small), grouped(shipped))))
    return want


def main():
    args = sys.argv[1:]
    check = bool(args) and args[0] == "--check"
    if check:
        args = args[1:]
    if len(args) != 1:
        sys.exit(__doc__)
    readme = open("README.md").read()
    header = open("capi/include/grasp_kernel.h").read()
    missing, stale = [], []
    wanted = rows_wanted(args[0], header)
    for name, row, (x, y) in wanted:
        found = row.findall(readme)
        if len(found) != 1:
            missing.append(f"{name}: found {len(found)} times in README.md, expected once")
            continue
        line = row.search(readme).group(0)
        fresh = row.sub(lambda m: m.group(1) + x + m.group(2) + y + m.group(3), readme)
        if fresh != readme:
            stale.append(f"{name}: README has `{line}`, the sizes are {x} and {y}")
        readme = fresh
    if missing:
        sys.exit("\n".join(missing))
    if check:
        if stale:
            print("\n".join(stale))
            sys.exit("README's quoted sizes are stale: run scripts/readme-memory.sh")
        print(f"README's quoted front-door sizes match ({len(wanted)} rows)")
    else:
        open("README.md", "w").write(readme)

if __name__ == "__main__":
    main()
