#!/usr/bin/env bash
# Instruction counts per call of every benchmarked stage, under callgrind.
#
#   scripts/icount.sh [OUT.csv]          (default docs/bench/icount.csv)
#   ICOUNT_ONLY='grip_cold|grip_warm' scripts/icount.sh
#                                        only the stages matching that
#                                        (extended) regex; the other rows of
#                                        OUT are kept as they are
#
# For each (stage, case) of `grasp-bench stages` it runs
# `grasp-bench icount STAGE CASE N` under `valgrind --tool=callgrind` with
# N = 1 and N = 1 + K and prints (Ir(1 + K) - Ir(1)) / K: the instructions
# of one call in steady state, with process start-up, fixture parsing and
# the first call's one-off work cancelled out. Counts are deterministic, so
# they are repeatable on a loaded machine where times are not.
# Builds with the bench profile (optimised, as criterion runs) into
# $CARGO_TARGET_DIR (default ./target).
set -euo pipefail
cd "$(dirname "$0")/.."
TARGET="${CARGO_TARGET_DIR:-target}"
OUT="${1:-docs/bench/icount.csv}"
K="${ICOUNT_K:-20}"
command -v valgrind >/dev/null || { echo "icount.sh: valgrind is not installed (apt-get install valgrind)" >&2; exit 2; }
cargo build --profile bench -p grasp-benches --bin grasp-bench >&2
BIN="$TARGET/release/grasp-bench"
[ -x "$TARGET/bench/grasp-bench" ] && BIN="$TARGET/bench/grasp-bench"
# The bench profile inherits release; cargo puts it under target/release.
[ -x "$BIN" ] || { echo "icount.sh: no binary at $BIN" >&2; exit 2; }
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
ir() { # stage case n -> total Ir
  valgrind --tool=callgrind --callgrind-out-file="$TMP/cg.out" "$BIN" icount "$1" "$2" "$3" >/dev/null 2>"$TMP/vg.err" \
    || { cat "$TMP/vg.err" >&2; exit 1; }
  awk '/^(summary|totals):/ { print $2; exit }' "$TMP/cg.out"
}
mkdir -p "$(dirname "$OUT")"
ONLY="${ICOUNT_ONLY:-}"
echo "stage,case,instructions_per_call" > "$OUT.tmp"
printf '%-20s %-24s %16s\n' stage case "instr/call"
"$BIN" stages | while read -r stage case; do
  if [ -n "$ONLY" ] && ! [[ "$stage" =~ ^($ONLY)$ ]]; then
    # Not measured this run: the row already in OUT, if any.
    [ -f "$OUT" ] && grep "^$stage,$case," "$OUT" >> "$OUT.tmp" || true
    continue
  fi
  a="$(ir "$stage" "$case" 1)"
  b="$(ir "$stage" "$case" $((1 + K)))"
  per=$(( (b - a) / K ))
  printf '%-20s %-24s %16d\n' "$stage" "$case" "$per"
  echo "$stage,$case,$per" >> "$OUT.tmp"
done
mv "$OUT.tmp" "$OUT"
echo "wrote $OUT" >&2
