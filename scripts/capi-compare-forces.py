#!/usr/bin/env python3
"""Compares capi/examples/grip.c's "key value" lines with the `forces` object
of `grasp forces --json` for the same three cycles: the status and the
blocking families exactly, grip, margin, lambda, tau and the friction use
to GK_TOL (1 + |value|), 1e-9 unless set (the f32 library's run uses
1e-5); a value the JSON writes as null must be "null".
Usage: capi-compare-forces.py GRIP_OUTPUT GRIP_JSON TORQUE_JSON MARGIN_JSON"""
import json
import os
import sys

TOL = float(os.environ.get("GK_TOL", "1e-9"))

lines = [line.split(" ", 1) for line in open(sys.argv[1]).read().splitlines()]
runs = {
    name: json.load(open(path))["forces"]
    for name, path in zip(("grip", "torque", "margin"), sys.argv[2:5])
}
c = {}
for key, value in lines:
    # friction_use has one line per contact, in order.
    if key.endswith(".friction_use"):
        n = sum(1 for k in c if k.startswith(key + "."))
        key = "%s.%d" % (key, n + 1)
    c[key] = value

bad = []


compared = 0


def same(key, want, got):
    global compared
    compared += 1
    if want is None:
        ok = got == "null"
    elif isinstance(want, str):
        ok = got == want
    else:
        ok = got != "null" and abs(float(got) - want) <= TOL * (1 + abs(want))
    if not ok:
        bad.append("%s: C %s, grasp forces %s" % (key, got, want))


checked = 0
for name, f in runs.items():
    same(name + ".status", f["status"], c.get(name + ".status"))
    same(name + ".reason", ",".join(f.get("reason") or []) or "-", c.get(name + ".reason"))
    for key in ("grip", "margin"):
        same("%s.%s" % (name, key), f[key], c.get("%s.%s" % (name, key)))
    for key in ("lambda", "tau", "friction_use"):
        for i, v in enumerate(f[key]):
            k = "%s.%s.%d" % (name, key, i + 1)
            same(k, v, c.get(k))
    checked += 1
if bad:
    sys.exit("capi grip.c against grasp forces:\n  " + "\n  ".join(bad))
print("grip.c matches grasp forces --json: %d cycles, %d values" % (checked, compared))
