#!/usr/bin/env bash
# The README's memory tables, from a real run of the link check
# (kernel/link-check: workspaces in statics, stack painted and measured).
#
#   scripts/readme-memory.sh           rewrite the tables between the markers
#   scripts/readme-memory.sh --check   exit 1 when the README's tables differ
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -q --manifest-path kernel/link-check/Cargo.toml
tables=$(./kernel/link-check/target/release/grasp-link-check | sed '/^link check:/d')
awk -v tables="$tables" '
  /<!-- memory:start -->/ { print; print tables; skip = 1; next }
  /<!-- memory:end -->/ { skip = 0 }
  !skip { print }
' README.md > README.md.memory
if [ "${1:-}" = "--check" ]; then
  if ! diff -u README.md README.md.memory; then
    rm -f README.md.memory
    echo "README memory tables are stale: run scripts/readme-memory.sh" >&2
    exit 1
  fi
  rm -f README.md.memory
  echo "README memory tables match the link check"
else
  mv README.md.memory README.md
fi
