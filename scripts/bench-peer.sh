#!/usr/bin/env bash
# The numpy/scipy peer: the same pipeline in Python (benches/peers/pipeline.py),
# on the same grasps, timed per call; prints the ratio against the kernel's
# criterion medians when they exist.
#
#   scripts/bench-peer.sh [OUT.csv]       (default docs/bench/peer.csv)
#
# Installs numpy and scipy from PyPI into a venv under $CARGO_TARGET_DIR
# (default ./target)/peer-venv, never into the system Python and never
# committed. PYTHON picks the interpreter (default python3, >= 3.9).
set -euo pipefail
cd "$(dirname "$0")/.."
TARGET="${CARGO_TARGET_DIR:-target}"
OUT="${1:-docs/bench/peer.csv}"
VENV="$TARGET/peer-venv"
if [ ! -x "$VENV/bin/python" ]; then
  "${PYTHON:-python3}" -m venv "$VENV"
fi
"$VENV/bin/python" -m pip install --quiet --disable-pip-version-check "numpy>=1.24" "scipy>=1.11"
cargo build --profile bench -p grasp-benches --bin grasp-bench >&2
mkdir -p "$TARGET/peer" "$(dirname "$OUT")"
"$TARGET/release/grasp-bench" export "$TARGET/peer/cases.json"
"$VENV/bin/python" benches/peers/pipeline.py "$TARGET/peer/cases.json" "$OUT" "$TARGET/criterion"
