#!/usr/bin/env bash
# One command for the README's "## Performance" section:
#
#   scripts/bench-report.sh            full run (about 30 minutes on a 2-core machine: the
#                                      stage benches run BENCH_RUNS = 3 times, the sweeps once)
#   scripts/bench-report.sh --quick    smoke run (criterion --quick; numbers are rough)
#
# 1. criterion: cargo bench -p grasp-benches --bench kernel (every stage, the
#    peers in the same groups, the scaling sweeps);
# 2. scripts/icount.sh: callgrind instruction counts per call -> docs/bench/icount.csv;
# 3. scripts/bench-peer.sh: the numpy/scipy pipeline -> docs/bench/peer.csv;
# 4. grasp-bench readme: docs/bench/scaling.{csv,svg} and the README text
#    between <!-- bench:start --> and <!-- bench:end --> (appended under
#    "## Performance" at the end of README.md when the markers are missing).
#
# Criterion results live in $CARGO_TARGET_DIR (default ./target)/criterion.
# BENCH_NOTE="..." adds a bold note to the section (e.g. that the machine was loaded).
set -euo pipefail
cd "$(dirname "$0")/.."
TARGET="${CARGO_TARGET_DIR:-target}"
QUICK=()
NOTE="${BENCH_NOTE:-}"
for a in "$@"; do
  case "$a" in
    --quick) QUICK=(--quick); NOTE="${NOTE:+$NOTE; }quick mode (criterion --quick): smoke-run numbers, not for quoting" ;;
    *) echo "usage: scripts/bench-report.sh [--quick]" >&2; exit 2 ;;
  esac
done
# Run 1: every group, with the scaling sweeps. Runs 2..BENCH_RUNS: the
# stage groups again (the machine's speed drifts between minutes; the report
# takes, per group and case, the run with the lowest kernel median and that
# run's peer, and lists every run's medians for the targets).
RUNS="${BENCH_RUNS:-3}"
[ "${#QUICK[@]}" -gt 0 ] && RUNS=1
SNAP="$TARGET/criterion-runs"
rm -rf "$SNAP"
DIRS=""
for r in $(seq 1 "$RUNS"); do
  if [ "$r" -eq 1 ]; then
    cargo bench -p grasp-benches --bench kernel -- "${QUICK[@]}"
  else
    cargo bench -p grasp-benches --bench kernel -- \
      '^(frames|assembly|selection|svd|subspaces|lp1|lp2|lp3|contact_forces|full)/'
  fi
  mkdir -p "$SNAP/$r"
  cp -r "$TARGET/criterion" "$SNAP/$r/"
  DIRS="${DIRS:+$DIRS:}$SNAP/$r"
done
scripts/icount.sh docs/bench/icount.csv
scripts/bench-peer.sh docs/bench/peer.csv
BENCH_DATE="$(date -u +%Y-%m-%d)" BENCH_ARGS="$*" BENCH_NOTE="$NOTE" BENCH_RUN_DIRS="$DIRS" \
  "$TARGET/release/grasp-bench" readme "$TARGET" docs/bench README.md
echo "README.md ## Performance rewritten from this run" >&2
