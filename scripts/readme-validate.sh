#!/usr/bin/env bash
# Regenerates the README's "The chapter, reproduced" table from a real run of
# `grasp validate --markdown`.
#   scripts/readme-validate.sh           rewrite README.md in place
#   scripts/readme-validate.sh --check   exit 1 (printing the diff) if README.md is stale
set -euo pipefail
cd "$(dirname "$0")/.."
table=$(cargo run --release -q -p grasp-host -- validate --markdown)
new=$(mktemp)
trap 'rm -f "$new"' EXIT
awk -v table="$table" '
  /<!-- validate:start -->/ { print; print table; skip = 1; next }
  /<!-- validate:end -->/ { skip = 0 }
  !skip { print }
' README.md > "$new"
if [ "${1:-}" = "--check" ]; then
  if ! diff -u README.md "$new"; then
    echo "README.md's validation table is stale: run scripts/readme-validate.sh" >&2
    exit 1
  fi
  echo "README.md's validation table is up to date"
else
  cp "$new" README.md
fi
