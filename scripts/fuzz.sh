#!/usr/bin/env bash
# Bounded fuzz run of the two cargo-fuzz targets (fuzz/): `analysis` (a grasp
# from arbitrary bytes through the whole kernel analysis, with consistency
# assertions) and `fixture` (the TOML fixture parser and the report).
#
#   scripts/fuzz.sh [SECONDS_PER_TARGET]      default 60
#
# Needs the nightly toolchain; installs cargo-fuzz if absent. New inputs go to
# a scratch corpus (the committed corpus in fuzz/corpus/ is only read; pass
# FUZZ_MERGE=1 to merge new coverage back into it). Prints the executions
# per target; exits non-zero on any crash or timeout (libFuzzer writes the
# input to fuzz/artifacts/TARGET/).
set -euo pipefail
cd "$(dirname "$0")/.."
secs="${1:-60}"
if ! cargo +nightly --version >/dev/null 2>&1; then
  echo "fuzz.sh: the nightly toolchain is required (rustup toolchain install nightly)" >&2
  exit 2
fi
if ! cargo +nightly fuzz --version >/dev/null 2>&1; then
  cargo install cargo-fuzz
fi
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$PWD/target/fuzz}"
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
status=0
for t in analysis fixture; do
  mkdir -p "$scratch/$t" "fuzz/corpus/$t"
  log="$scratch/$t.log"
  echo "== fuzz $t for ${secs}s"
  if (cd fuzz && cargo +nightly fuzz run -O "$t" "$scratch/$t" "corpus/$t" -- \
        -max_total_time="$secs" -timeout=10 -rss_limit_mb=4096 -print_final_stats=1) >"$log" 2>&1; then
    result=ok
  else
    result=FAILED
    status=1
    grep -E "ERROR|panicked|Test unit written|timeout" "$log" | head -20 >&2 || true
  fi
  runs=$(grep -Eo 'stat::number_of_executed_units: *[0-9]+' "$log" | grep -Eo '[0-9]+$' | tail -1)
  crashes=$(ls fuzz/artifacts/"$t" 2>/dev/null | grep -c -E '^(crash|timeout|oom|leak)-' || true)
  echo "$t: $result, ${runs:-?} executions in ${secs}s, artifacts: ${crashes:-0}"
  if [ "${FUZZ_MERGE:-0}" = 1 ]; then
    (cd fuzz && cargo +nightly fuzz cmin -O "$t" "corpus/$t" >/dev/null 2>&1 || true)
    cp -n "$scratch/$t"/* "fuzz/corpus/$t"/ 2>/dev/null || true
    (cd fuzz && cargo +nightly fuzz cmin -O "$t" "corpus/$t" >/dev/null 2>&1 || true)
  fi
done
exit $status
