#!/usr/bin/env bash
# Instructions per call of each of a run's four calls (the full analysis,
# the solver's load, the margin program `resist`, the cold least grip
# `forces`) over seeded random grasps, per family: median, p99 and largest
# (callgrind, deterministic). The README's table "Instructions over random
# grasps" is its output.
#
#   scripts/worst-case-icount.sh [N_CAPACITY [N_CHAPTER]]   (defaults 200, 2000)
#
# `worst_case family FAMILY N` runs grasps 0..N of the family through
# `grasp_host::worst_case::Runner`; callgrind dumps its counters after each
# of the runner's out-of-line `stage_*` calls, so a dump holds one call's
# instructions plus the few moves since the previous call returned
# (`stage_begin` takes the grasp's generation). About 0.16 s per capacity
# grasp under callgrind on the development machine (10,000: 26 min; the
# README's table, 10,000 per family: 38 min).
set -euo pipefail
cd "$(dirname "$0")/.."
N_CAP="${1:-200}"
N_CHAP="${2:-2000}"
cargo build --release -q -p grasp-benches --bin worst_case >&2
BIN="$PWD/target/release/worst_case"
OUT="$(mktemp -d)"
trap 'rm -rf "$OUT"' EXIT
echo "| grasps | call | calls | median | p99 | max | max / median | worst grasp |"
echo "|---|---|---:|---:|---:|---:|---:|---|"
for fam in $("$BIN" families); do
  n="$N_CHAP"
  [ "$fam" = 16sf-32q ] && n="$N_CAP" # the shipped capacity
  mkdir -p "$OUT/$fam"
  (cd "$OUT/$fam" && valgrind --tool=callgrind --dump-instr=no \
    --dump-after='*Runner::stage_*' "$BIN" family "$fam" "$n" > /dev/null 2> valgrind.log)
  echo "$fam: $n grasps [${SECONDS} s]" >&2
  # One family's dumps at a time (about 15 KB each, five per grasp).
  python3 scripts/worst_case_icount.py "$OUT/$fam" "$fam"
  rm -rf "${OUT:?}/$fam"
done
