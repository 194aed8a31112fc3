#!/usr/bin/env bash
# The README's memory tables, from a real run of the link check
# (kernel/link-check: workspaces in statics, stack painted and measured).
#
#   scripts/readme-memory.sh           rewrite the tables between the markers,
#                                      and the sizes quoted in two other tables
#                                      (scripts/readme_sizes.py)
#   scripts/readme-memory.sh --check   exit 1 when the README's tables differ:
#                                      size_of rows exactly; peak-stack rows
#                                      within 256 bytes (the painted count moves
#                                      with the start-up stack's alignment, which
#                                      depends on the environment's size)
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -q --manifest-path kernel/link-check/Cargo.toml
tables=$(./kernel/link-check/target/release/grasp-link-check | sed '/^link check:/d')
if [ "${1:-}" = "--check" ]; then
  python3 - "$tables" <<'PY'
import re, sys
fresh = sys.argv[1]
readme = open("README.md").read()
m = re.search(r"<!-- memory:start -->\n(.*?)<!-- memory:end -->", readme, re.S)
if not m:
    sys.exit("README has no memory markers")
def rows(text):
    out = []
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 2 and cells[1].isdigit():
            out.append((cells[0], int(cells[1])))
    return out
old, new = rows(m.group(1)), rows(fresh)
stack_names = set(n for n, _ in rows(fresh.split("\n\n")[0]))
bad = []
if [n for n, _ in old] != [n for n, _ in new]:
    bad.append("the rows differ: %s vs %s" % ([n for n, _ in old], [n for n, _ in new]))
for (n, a), (_, b) in zip(old, new):
    tol = 256 if n in stack_names else 0
    if abs(a - b) > tol:
        bad.append("%s: README %d, link check %d" % (n, a, b))
if bad:
    print("\n".join(bad))
    sys.exit("README memory tables are stale: run scripts/readme-memory.sh")
print("README memory tables match the link check (%d rows)" % len(new))
PY
  python3 scripts/readme_sizes.py --check "$tables"
else
  awk -v tables="$tables" '
    /<!-- memory:start -->/ { print; print tables; skip = 1; next }
    /<!-- memory:end -->/ { skip = 0 }
    !skip { print }
  ' README.md > README.md.memory
  mv README.md.memory README.md
  python3 scripts/readme_sizes.py "$tables"
fi
