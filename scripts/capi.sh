#!/usr/bin/env bash
# The C library (capi/) end to end: builds libgrasp_capi.a, checks which
# functions can still reach a panic, compiles the C11 and C++17 examples with
# warnings as errors and sanitizers, runs them, and compares example1's
# numbers with `grasp analyze --json` (ranks, nullities, classes, verdicts
# exactly; d_lp2 and lp3_d to 1e-9). Prints both controllers' cycle times.
set -euo pipefail
cd "$(dirname "$0")/.."
out=target/capi-examples
mkdir -p "$out"
cargo build --release -q -p grasp-capi
cargo build --release -q -p grasp-host
lib=target/release/libgrasp_capi.a

echo "-- panic sites of the whole-program-optimised library (profile capi, fat LTO)"
cargo build --profile capi -q -p grasp-capi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
member=$(ar t target/capi/libgrasp_capi.a | grep '^grasp_capi')
(cd "$tmp" && ar x "$OLDPWD/target/capi/libgrasp_capi.a" "$member")
# Functions of the library with a relocation to a panicking function of core.
objdump -dr --no-show-raw-insn "$tmp/$member" \
  | awk '/^[0-9a-f]+ <.*>:$/ {fn = $2}
         /R_X86_64_.*(panicking|panic_const|panic_bounds|_fail|unwrap_failed|expect_failed)/ {print fn}' \
  | c++filt | sed -E 's/^<//; s/>:$//; s/::h[0-9a-f]{16}$//' | sort -u > "$tmp/sites"
if [ -s "$tmp/sites" ]; then
  cat "$tmp/sites" >&2
  echo "the functions above can reach a panic from the C API" >&2
  exit 1
fi
echo "no function of the library (kernel and C API, one LTO module) calls a panicking function of core"

echo "-- compile (C11 and C++17, -Wall -Wextra -Werror -pedantic, ASan + UBSan)"
flags=(-Wall -Wextra -Werror -pedantic -fsanitize=address,undefined -fno-sanitize-recover=all -Icapi/include)
link=(-Wl,--gc-sections -lm -lpthread -ldl)
gcc -std=c11 -O2 "${flags[@]}" -c capi/examples/panic_trap.c -o "$out/panic_trap.o"
gcc -std=c11 -O2 "${flags[@]}" capi/examples/example1.c "$out/panic_trap.o" "$lib" "${link[@]}" -o "$out/example1"
g++ -std=c++17 -O2 "${flags[@]}" capi/examples/controller.cpp "$out/panic_trap.o" "$lib" "${link[@]}" -o "$out/controller"
# The header also compiles as C++ on its own and as strict C11.
echo '#include "grasp_kernel.h"' | g++ -std=c++17 -Wall -Wextra -Werror -pedantic -Icapi/include -x c++ -fsyntax-only -
echo '#include "grasp_kernel.h"' | gcc -std=c11 -Wall -Wextra -Werror -pedantic -Icapi/include -x c -fsyntax-only -

echo "-- example1 against grasp analyze --json"
"$out/example1" > "$out/example1.txt"
./target/release/grasp analyze fixtures/example-1-sf-hf.toml --json > "$out/example1.json"
python3 scripts/capi-compare.py "$out/example1.txt" "$out/example1.json"
grep '^bad\.' "$out/example1.txt"

echo "-- controllers (sanitized run, then timing without sanitizers)"
"$out/controller" > /dev/null
gcc -std=c11 -O2 -c capi/examples/panic_trap.c -o "$out/panic_trap_plain.o"
g++ -std=c++17 -O2 -Wall -Wextra -Werror -pedantic -Icapi/include capi/examples/controller.cpp \
  "$out/panic_trap_plain.o" "$lib" "${link[@]}" -o "$out/controller-plain"
echo "C++ (C API):"
"$out/controller-plain" | grep -E 'resisted|cycle time'
echo "Rust:"
cargo run --release -q -p grasp-kernel --example controller | grep -E 'resisted|cycle time'
