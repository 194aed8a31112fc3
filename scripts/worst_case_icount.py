#!/usr/bin/env python3
"""One family's rows of scripts/worst-case-icount.sh's table.

    python3 scripts/worst_case_icount.py DUMP_DIR FAMILY

DUMP_DIR holds callgrind's dumps of `worst_case family FAMILY N`, one after
each of `Runner`'s `stage_*` calls (`--dump-after='*Runner::stage_*'`); in
dump order each grasp gives begin, analyze, load, resist, grip.
"""
import os
import re
import sys

STAGES = ["analyze", "load", "resist", "grip"]
LABELS = {
    "analyze": "full analysis",
    "load": "load",
    "resist": "contact forces (`resist`)",
    "grip": "least grip, cold (`forces`)",
}


def spread(values):
    """Median, 99th percentile (nearest rank) and maximum."""
    s = sorted(values)

    def rank(p):
        return s[min(len(s) - 1, max(0, -(-p * len(s) // 100) - 1))]

    return rank(50), rank(99), s[-1]


def fmt(x):
    return f"{x / 1e6:.2f} M" if x >= 1e6 else f"{x / 1e3:.1f} k"


def main():
    d, fam = sys.argv[1], sys.argv[2]
    dumps = []
    for f in os.listdir(d):
        m = re.match(r"callgrind\.out\.\d+\.(\d+)$", f)
        if not m:
            continue
        text = open(os.path.join(d, f)).read()
        trig = re.search(r"^desc: Trigger: --dump-after=\S*Runner::stage_(\w+)", text, re.M)
        tot = re.search(r"^totals: (\d+)", text, re.M)
        if trig and tot:
            dumps.append((int(m.group(1)), trig.group(1), int(tot.group(1))))
    dumps.sort()
    per = {s: [] for s in STAGES}
    k = -1
    for _, stage, n in dumps:
        if stage == "begin":
            k += 1
        elif stage in per:
            per[stage].append((n, k))
    if k < 0:
        sys.exit(f"{fam}: no dumps in {d}")
    for s in STAGES:
        if len(per[s]) != k + 1:
            sys.exit(f"{fam}: {len(per[s])} dumps of {s} for {k + 1} grasps")
        v = [n for n, _ in per[s]]
        med, p99, mx = spread(v)
        worst = max(per[s])[1]
        print(
            f"| {fam} | {LABELS[s]} | {len(v)} | {fmt(med)} | {fmt(p99)} | {fmt(mx)} "
            f"| {mx / med:.2f} | `one {fam} {worst}` |"
        )


if __name__ == "__main__":
    main()
