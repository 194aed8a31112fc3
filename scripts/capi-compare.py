#!/usr/bin/env python3
"""Compares capi/examples/example1.c's "key value" lines with
`grasp analyze --json`: counts and flags exactly, d* to 1e-9 (absolute).
Keys "partial.K" are compared with the JSON of the same fixture analysed
with `[analysis] rows = [1, 2, 3]`.
The tolerance is GK_TOL (default 1e-9; the f32 library's run uses 1e-5).
Usage: capi-compare.py EXAMPLE1_OUTPUT ANALYZE_JSON PARTIAL_JSON"""
import json
import math
import os
import sys

TOL = float(os.environ.get("GK_TOL", "1e-9"))

c = dict(line.split(" ", 1) for line in open(sys.argv[1]).read().splitlines())
full = json.load(open(sys.argv[2]))
partial = json.load(open(sys.argv[3]))
REAL = (
    "force_closure.d_lp2",
    "force_closure.lp3_d",
    "form_closure.d",
    "force_closure.exact.d_inscribed",
    "force_closure.exact.d_circumscribed",
)


def rust(key):
    r = full
    if key.startswith("partial."):
        r, key = partial, key[len("partial."):]
        if key == "form_closure.rank_Gn":
            return r["form_closure"]["rank_Gn"]
    if key == "rank.Gn":
        return r["form_closure"]["rank_Gn"]
    v = r
    for k in key.split("."):
        v = v[k]
    return v


bad = []
for key, text in c.items():
    if key.startswith(("bad.", "basis.", "bad_config.", "scalar_bits")):
        continue
    want = rust(key)
    if want is None or text == "null":
        ok = want is None and text == "null"
    elif isinstance(want, bool):
        ok = text == ("true" if want else "false")
    elif isinstance(want, str):
        ok = text == want
    elif key in REAL:
        ok = math.isclose(float(text), float(want), rel_tol=0, abs_tol=TOL)
    else:
        ok = int(text) == want
    if not ok:
        bad.append(f"{key}: C {text}, Rust {want}")
if "force_closure.exact.verdict" not in c:
    bad.append("force_closure.exact.verdict: not printed (gk_analyzer_set_exact)")
if bad or len(c) < 30:
    sys.exit("example1 differs from grasp analyze:\n" + "\n".join(bad or ["too few keys"]))
print(f"example1: {len(c)} values agree with grasp analyze --json "
      f"(d_lp2 = {c['force_closure.d_lp2']})")
