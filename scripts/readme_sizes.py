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
    # The f64 build's constants, then the f32 build's (`#if defined(GK_F32)`).
    f32_blocks = re.findall(r"#if defined\(GK_F32\)\n(.*?)#endif", header, re.S)
    f64_blocks = re.findall(r"#if !defined\(GK_F32\)\n(.*?)#endif", header, re.S)
    defs, defs32 = ({
        k: int(v)
        for block in blocks
        for k, v in re.findall(r"#define (GK_\w+_SIZE) (\d+)", block)
    } for blocks in (f64_blocks, f32_blocks))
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
        row = re.compile(
            r"^(\| " + re.escape(label) + r" \| )[\d,]+( \| )[\d,]+( \| )[\d,]+( \| )[\d,]+( \|)$",
            re.M,
        )
        values = tuple(
            grouped(d[f"GK_{name}_{preset}_SIZE"])
            for d in (defs, defs32)
            for preset in ("SMALL", "SHIPPED")
        )
        want.append((f"C API {name.lower()} row", row, values))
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
    for name, row, values in wanted:
        found = row.findall(readme)
        if len(found) != 1:
            missing.append(f"{name}: found {len(found)} times in README.md, expected once")
            continue
        line = row.search(readme).group(0)
        # The row's fixed text (groups 1..) around the values, in order.
        fresh = row.sub(
            lambda m: "".join(g + v for g, v in zip(m.groups(), values)) + m.groups()[-1],
            readme,
        )
        if fresh != readme:
            stale.append(f"{name}: README has `{line}`, the sizes are {', '.join(values)}")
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
