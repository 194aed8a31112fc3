#!/usr/bin/env bash
# The workspace's `rust-version` is the true minimum: the largest
# `rust-version` any dependency declares, over the normal and build
# dependencies of every workspace member (what a user's build compiles;
# dev-dependencies only build the tests). `cargo +VERSION` cannot be run
# here, so this is the check: it prints every dependency at that maximum
# and exits 1 when the workspace's value differs from it (too low: the
# declared minimum does not build; too high: it claims more than needed).
#
#   scripts/msrv.sh           check
#   scripts/msrv.sh --print   only print the maximum and who declares it
set -euo pipefail
cd "$(dirname "$0")/.."
cargo metadata --format-version 1 --locked | python3 -c '
import json, sys
meta = json.load(sys.stdin)
pkgs = {p["id"]: p for p in meta["packages"]}
nodes = {n["id"]: n for n in meta["resolve"]["nodes"]}
members = set(meta["workspace_members"])
def key(v):
    return tuple(int(x) for x in (v.split(".") + ["0", "0"])[:3])
# Normal and build edges from the members, transitively.
seen, todo = set(), list(members)
while todo:
    i = todo.pop()
    for d in nodes[i]["deps"]:
        kinds = {k["kind"] for k in d["dep_kinds"]}
        if kinds & {None, "build"} and d["pkg"] not in seen:
            seen.add(d["pkg"])
            todo.append(d["pkg"])
deps = [pkgs[i] for i in seen if i not in members]
declared = [(key(p["rust_version"]), p["name"], p["version"], p["rust_version"]) for p in deps if p.get("rust_version")]
top = max(declared)[0]
need = ".".join(str(x) for x in top).removesuffix(".0") if top[2] == 0 else ".".join(map(str, top))
who = sorted(f"{n} {v} (rust-version {r})" for k, n, v, r in declared if k == top)
ours = {pkgs[i].get("rust_version") for i in members}
print(f"msrv: {len(deps)} dependencies, {len(declared)} declare a rust-version; the largest is {need}: " + ", ".join(who))
if len(sys.argv) > 1 and sys.argv[1] == "--print":
    sys.exit(0)
if ours != {need} and {key(o) for o in ours if o} != {top}:
    sys.exit(f"msrv: the workspace declares rust-version {sorted(map(str, ours))}, the dependencies need exactly {need}")
print(f"msrv: the workspace rust-version {need} is the dependencies\u0027 maximum")
' "${1:-}"
