#!/usr/bin/env bash
# The C library (capi/) end to end: builds libgrasp_capi.a, proves by a
# link that no panic is reachable (and that the proof can fail), compiles
# the C11 and C++17 examples with warnings as errors and sanitizers, runs
# them, and compares example1's numbers with `grasp analyze --json` (ranks,
# nullities, classes, verdicts exactly; d_lp2 and lp3_d to 1e-9), also with
# partial form closure on rows 1-3, and grip's three gk_solver_forces cycles
# with `grasp forces --json` (statuses and blocking limits exactly, the
# numbers to 1e-9); then the same two programs against the library built
# in f32 (feature f32, GK_F32 defined), to 1e-5. Prints both controllers'
# cycle times.
set -euo pipefail
cd "$(dirname "$0")/.."
out=target/capi-examples
mkdir -p "$out"
cargo build --release -q -p grasp-capi
cargo build --release -q -p grasp-host
lib=target/release/libgrasp_capi.a

echo "-- no reachable panic: the library's panic handler calls gk_reachable_panic, defined nowhere"
# The examples below link libgrasp_capi.a with --gc-sections and no
# definition of gk_reachable_panic: they link only because no code they can
# reach panics. The proof can fail: a library built with a planted,
# reachable out-of-bounds index must not link into a program that calls it.
planted=$(mktemp -d)
trap 'rm -rf "$planted"' EXIT
cargo build --release -q -p grasp-capi --features planted-panic
cp "$lib" "$planted/libplanted.a"
cargo build --release -q -p grasp-capi
printf 'unsigned gk_planted_panic(unsigned long i);\nint main(void) { return (int)gk_planted_panic(5); }\n' > "$planted/planted.c"
if gcc -std=c11 -O2 "$planted/planted.c" "$planted/libplanted.a" -Wl,--gc-sections -lm \
    -o "$planted/planted" 2> "$planted/link.err"; then
  echo "a program reaching a planted panic linked: the no-panic link proof is broken" >&2
  exit 1
fi
grep -q 'undefined reference to .gk_reachable_panic' "$planted/link.err"
echo "planted panic: link fails on gk_reachable_panic (as it must)"

echo "-- compile (C11 and C++17, -Wall -Wextra -Werror -pedantic, ASan + UBSan)"
flags=(-Wall -Wextra -Werror -pedantic -fsanitize=address,undefined -fno-sanitize-recover=all -Icapi/include)
link=(-Wl,--gc-sections -lm -lpthread -ldl)
gcc -std=c11 -O2 "${flags[@]}" capi/examples/example1.c "$lib" "${link[@]}" -o "$out/example1"
gcc -std=c11 -O2 "${flags[@]}" capi/examples/grip.c "$lib" "${link[@]}" -o "$out/grip"
g++ -std=c++17 -O2 "${flags[@]}" capi/examples/controller.cpp "$lib" "${link[@]}" -o "$out/controller"
# The header also compiles as C++ on its own and as strict C11.
echo '#include "grasp_kernel.h"' | g++ -std=c++17 -Wall -Wextra -Werror -pedantic -Icapi/include -x c++ -fsyntax-only -
echo '#include "grasp_kernel.h"' | gcc -std=c11 -Wall -Wextra -Werror -pedantic -Icapi/include -x c -fsyntax-only -

echo "-- example1 against grasp analyze --json"
"$out/example1" > "$out/example1.txt"
./target/release/grasp analyze fixtures/example-1-sf-hf.toml --json > "$out/example1.json"
{ cat fixtures/example-1-sf-hf.toml; printf '\n[analysis]\nrows = [1, 2, 3]\n'; } > "$out/example1-rows.toml"
./target/release/grasp analyze "$out/example1-rows.toml" --json > "$out/example1-rows.json"
python3 scripts/capi-compare.py "$out/example1.txt" "$out/example1.json" "$out/example1-rows.json"
grep '^bad_config\.' "$out/example1.txt"
grep '^bad\.' "$out/example1.txt"

echo "-- grip (gk_solver_forces) against grasp forces --json"
"$out/grip" > "$out/grip.txt"
cube=fixtures/newcomer-parallel-jaw-cube.toml
weight=(--wrench 0,-4.905,0,0,0,0 --json)
./target/release/grasp forces "$cube" "${weight[@]}" --safety 1.5 > "$out/grip.json"
./target/release/grasp forces "$cube" "${weight[@]}" --safety 1.5 --tau-max 7 > "$out/torque.json"
./target/release/grasp forces "$cube" "${weight[@]}" --objective margin --budget 2 > "$out/margin.json"
python3 scripts/capi-compare-forces.py "$out/grip.txt" "$out/grip.json" "$out/torque.json" "$out/margin.json"
grep '^bad\.' "$out/grip.txt"

echo "-- the f32 library (cargo feature f32, GK_F32 in C) against the same runs, to 1e-5"
cargo build --release -q -p grasp-capi --features f32 --target-dir target/capi-f32
# The library's own tests in that scalar (cargo test runs them in f64).
cargo test --release -q -p grasp-capi --features f32 --lib --target-dir target/capi-f32
lib32=target/capi-f32/release/libgrasp_capi.a
for ex in example1 grip; do
  gcc -std=c11 -O2 -DGK_F32 "${flags[@]}" "capi/examples/$ex.c" "$lib32" "${link[@]}" -o "$out/$ex-f32"
  "$out/$ex-f32" > "$out/$ex-f32.txt"
done
grep -q '^scalar_bits 32$' "$out/grip-f32.txt"
grep -q '^scalar_bits 64$' "$out/grip.txt"
GK_TOL=1e-5 python3 scripts/capi-compare.py "$out/example1-f32.txt" "$out/example1.json" "$out/example1-rows.json"
GK_TOL=1e-5 python3 scripts/capi-compare-forces.py "$out/grip-f32.txt" "$out/grip.json" "$out/torque.json" "$out/margin.json"

echo "-- controllers (sanitized run, then timing without sanitizers)"
"$out/controller" > /dev/null
g++ -std=c++17 -O2 -Wall -Wextra -Werror -pedantic -Icapi/include capi/examples/controller.cpp \
  "$lib" "${link[@]}" -o "$out/controller-plain"
echo "C++ (C API):"
"$out/controller-plain" | grep -E 'resisted|cycle time'
echo "Rust:"
cargo run --release -q -p grasp-kernel --example controller | grep -E 'resisted|cycle time'
