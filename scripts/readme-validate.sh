#!/usr/bin/env bash
# Regenerates the README's "The chapter, reproduced" table from a real run of
# `grasp validate --markdown`.
set -euo pipefail
cd "$(dirname "$0")/.."
table=$(cargo run --release -q -p grasp-host -- validate --markdown)
awk -v table="$table" '
  /<!-- validate:start -->/ { print; print table; skip = 1; next }
  /<!-- validate:end -->/ { skip = 0 }
  !skip { print }
' README.md > README.md.new
mv README.md.new README.md
