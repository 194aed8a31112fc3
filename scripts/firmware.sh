#!/usr/bin/env bash
# The firmware program (firmware/: Example 1 on bare-metal Cortex-M) built
# for Cortex-M4F and Cortex-M7 (thumbv7em-none-eabihf) at opt-levels 3, s
# and z, at both capacity presets, with the kernel in f64 on both CPUs and
# in f32 (`--features f32`) on the M4F, whose FPU has single precision only
# (the M7's FPU has double precision: f64 is already in hardware there),
# each link a proof that no panic is reachable, each run under qemu (MPS2
# AN386 / AN500, -icount shift=0, semihosting). Prints the table of the
# README's "Firmware" section, f32 rows beside the f64 ones, and the
# double-precision software routines each f32 build still links.
#
# Needs the library sources of exactly this rustc (`-Zbuild-std` compiles
# core for the target; no target is installed through rustup here): Debian's
# `rust-src` of the same upstream version, from trixie-backports, fetched by
# apt through a temporary sources list, unpacked with dpkg-deb and put where
# `rustc --print sysroot` expects it (lib/rustlib/src/rust). When that
# sysroot is not writable, a shadow sysroot in the cache (rustc and its
# libraries copied, the rest linked) is used instead. When the exact version
# cannot be had it prints `firmware: SKIPPED (reason)` and exits 0; any
# other failure (qemu, a build, a link with a reachable panic, a mismatch
# against the chapter) exits non-zero.
#
#   scripts/firmware.sh            all 18 builds and runs, the table
#   FIRMWARE_QUICK=1 scripts/...   at "s" only: M4F f64 and f32, M7 f64, both presets
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
cache=${XDG_CACHE_HOME:-$HOME/.cache}/graspkernel-firmware
mkdir -p "$cache"

skip() {
  echo "firmware: SKIPPED ($1)"
  exit 0
}

version=$(rustc --version | awk '{print $2}')
sysroot=$(rustc --print sysroot)
suite=trixie-backports
stamp=.graspkernel-rust-src

# --- the library sources of exactly $version -------------------------------
have_src() { # $1: a sysroot
  local src="$1/lib/rustlib/src/rust"
  [ -f "$src/library/core/src/lib.rs" ] || return 1
  # rustup's own rust-src component is exact by construction; ours carries
  # a stamp naming the upstream version it was unpacked for.
  [ ! -f "$src/$stamp" ] || [ "$(cat "$src/$stamp")" = "$version" ]
}

fetch_src() { # unpacks Debian's rust-src of $version; sets $lib to its library/
  local apt="$cache/apt" deb
  deb=$(ls "$cache"/rust-src_"$version"+*_all.deb 2>/dev/null | head -n1 || true)
  if [ -z "$deb" ]; then
    command -v apt-get > /dev/null || skip "no apt-get to fetch Debian's rust-src $version"
    rm -rf "$apt"
    mkdir -p "$apt/lists/partial" "$apt/archives/partial"
    echo "deb [signed-by=/usr/share/keyrings/debian-archive-keyring.gpg] http://deb.debian.org/debian $suite main" \
      > "$apt/sources.list"
    local opts=(-o "Dir::Etc::SourceList=$apt/sources.list" -o Dir::Etc::SourceParts=/dev/null
      -o "Dir::State::Lists=$apt/lists" -o "Dir::Cache=$apt" -o "Dir::Cache::archives=$apt/archives"
      -o Dir::State::status=/dev/null -o APT::Sandbox::User=root)
    apt-get -q "${opts[@]}" update > "$apt/update.log" 2>&1 \
      || skip "apt could not read Debian's $suite index (see $apt/update.log)"
    local debver
    debver=$(apt-cache "${opts[@]}" madison rust-src 2>/dev/null | awk -F'|' '{gsub(/ /, "", $2); print $2}' \
      | grep -E "^${version//./\\.}\+" | head -n1 || true)
    [ -n "$debver" ] || skip "Debian's $suite has no rust-src $version (rustc is $version)"
    (cd "$cache" && apt-get -q "${opts[@]}" download "rust-src=$debver" > "$apt/download.log" 2>&1) \
      || skip "apt could not download rust-src $debver (see $apt/download.log)"
    deb=$(ls "$cache"/rust-src_"$version"+*_all.deb | head -n1)
  fi
  rm -rf "$cache/unpack"
  dpkg-deb -x "$deb" "$cache/unpack"
  lib=$(ls -d "$cache"/unpack/usr/src/rustc-"$version"/library 2>/dev/null || true)
  [ -n "$lib" ] || skip "$(basename "$deb") holds no library/ of rustc $version"
}

install_src() { # $1: a sysroot whose lib/rustlib/src/rust gets library/
  local lib="$2" dst="$1/lib/rustlib/src/rust"
  rm -rf "$dst.tmp"
  mkdir -p "$dst.tmp"
  cp -a "$lib" "$dst.tmp/library"
  echo "$version" > "$dst.tmp/$stamp"
  rm -rf "$dst"
  mv "$dst.tmp" "$dst"
}

rustc_bin=rustc
cargo_bin=cargo
use_shadow() { # $1: the shadow sysroot
  # rustup's cargo proxy puts the toolchain's lib/ first on LD_LIBRARY_PATH,
  # and rustc would load the driver (so the sysroot) from there: the
  # toolchain's own cargo is called instead, with the shadow's lib/.
  rustc_bin="$1/bin/rustc"
  cargo_bin="$sysroot/bin/cargo"
  export LD_LIBRARY_PATH="$1/lib"
}
if [ -n "${FIRMWARE_SHADOW_SYSROOT:-}" ] && have_src "$cache/sysroot-$version"; then
  use_shadow "$cache/sysroot-$version"
elif [ -n "${FIRMWARE_SHADOW_SYSROOT:-}" ] || ! have_src "$sysroot"; then
  fetch_src
  # FIRMWARE_SHADOW_SYSROOT=1 takes the shadow route even when the
  # sysroot is writable (to test it).
  if [ -z "${FIRMWARE_SHADOW_SYSROOT:-}" ] && mkdir -p "$sysroot/lib/rustlib/src" 2> /dev/null \
    && [ -w "$sysroot/lib/rustlib/src" ]; then
    install_src "$sysroot" "$lib"
  else
    # A shadow sysroot: rustc finds its sysroot from the location of its
    # own driver library, so rustc and lib/*.so are copied; the targets'
    # libraries are linked.
    shadow="$cache/sysroot-$version"
    if ! have_src "$shadow"; then
      rm -rf "$shadow"
      mkdir -p "$shadow/bin" "$shadow/lib/rustlib"
      cp "$sysroot/bin/rustc" "$shadow/bin/"
      cp -a "$sysroot"/lib/*.so* "$shadow/lib/"
      for d in "$sysroot"/lib/rustlib/*; do ln -s "$d" "$shadow/lib/rustlib/"; done
      rm -f "$shadow/lib/rustlib/src"
      install_src "$shadow" "$lib"
    fi
    use_shadow "$shadow"
  fi
  rm -rf "$cache/unpack"
fi
export RUSTC="$rustc_bin"
have_src "$("$RUSTC" --print sysroot)" || { echo "firmware: rust-src not found after install" >&2; exit 1; }

# --- qemu --------------------------------------------------------------------
if ! command -v qemu-system-arm > /dev/null; then
  echo "-- installing Debian's qemu-system-arm"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q qemu-system-arm > "$cache/qemu-install.log" 2>&1 || {
    cat "$cache/qemu-install.log" >&2
    echo "firmware: qemu-system-arm could not be installed" >&2
    exit 1
  }
fi

# --- builds and runs ---------------------------------------------------------
target=thumbv7em-none-eabihf
export RUSTC_BOOTSTRAP=1 CARGO_TERM_COLOR=never
cpus=(m4 m7)
opts=(3 s z)
if [ "${FIRMWARE_QUICK:-}" = 1 ]; then opts=(s); fi
declare -A cpu_flag=([m4]=cortex-m4 [m7]=cortex-m7)
declare -A machine=([m4]=mps2-an386 [m7]=mps2-an500)
declare -A name=([m4]=M4F [m7]=M7)
# The kernel's scalars built per CPU (f32 where the FPU is single precision).
declare -A precisions=([m4]="f64 f32" [m7]=f64)
# Clippy on the firmware program (both presets), as the workspace gets in
# .ci/run: it is outside the workspace and builds only for the Cortex-M
# target, so it is linted here, where that target's core can be built.
# clippy-driver finds the library sources through SYSROOT (the shadow
# sysroot when one is in use).
for features in "" small f32 small,f32; do
  if ! SYSROOT="$("$RUSTC" --print sysroot)" "$cargo_bin" clippy -q --manifest-path firmware/Cargo.toml \
    --target "$target" -Zbuild-std=core,compiler_builtins -Zbuild-std-features=compiler-builtins-mem \
    --target-dir "$root/target/firmware/clippy" ${features:+--features "$features"} -- -D warnings; then
    echo "firmware: clippy found warnings in firmware/${features:+ (--features $features)}" >&2
    exit 1
  fi
done
echo "firmware: clippy -D warnings clean (both presets, f64 and f32)"

rows=()
failed=0
soft_f64=()
for cpu in "${cpus[@]}"; do
  for opt in "${opts[@]}"; do
    for preset in Shipped Small; do
      for prec in ${precisions[$cpu]}; do
        dir="$root/target/firmware/$cpu-$prec-$opt"
        feats=()
        [ "$preset" = Small ] && feats+=(small)
        [ "$prec" = f32 ] && feats+=(f32)
        features=()
        [ "${#feats[@]}" = 0 ] || features=(--features "$(IFS=,; echo "${feats[*]}")")
        label="${name[$cpu]}, $prec, $preset, opt-level $opt"
        log="$dir/build-$preset.log"
        mkdir -p "$dir"
        if ! CARGO_TARGET_THUMBV7EM_NONE_EABIHF_RUSTFLAGS="-C target-cpu=${cpu_flag[$cpu]}" \
          CARGO_PROFILE_RELEASE_OPT_LEVEL="$opt" \
          "$cargo_bin" build --release -q --manifest-path firmware/Cargo.toml --target "$target" \
          -Zbuild-std=core,compiler_builtins -Zbuild-std-features=compiler-builtins-mem \
          --target-dir "$dir" "${features[@]}" > "$log" 2>&1; then
          cat "$log" >&2
          if grep -q grasp_kernel_reachable_panic "$log"; then
            echo "firmware: $label: a panic is reachable (the link needs grasp_kernel_reachable_panic)" >&2
          else
            echo "firmware: $label: build failed" >&2
          fi
          failed=1
          continue
        fi
        elf="$dir/$target/release/grasp-firmware"
        cp "$elf" "$dir/grasp-firmware-$preset"
        elf="$dir/grasp-firmware-$preset"
        out="$dir/run-$preset.log"
        if ! timeout 600 qemu-system-arm -machine "${machine[$cpu]}" -cpu "${cpu_flag[$cpu]}" \
          -nographic -monitor none -serial none -semihosting-config enable=on,target=native \
          -icount shift=0 -kernel "$elf" > "$out" 2>&1; then
          cat "$out" >&2
          echo "firmware: $label: the run failed" >&2
          failed=1
          continue
        fi
        grep -q '^firmware: PASS' "$out" || { cat "$out" >&2; echo "firmware: $label: no PASS" >&2; failed=1; continue; }
        grep -q "^firmware: Example 1, preset $preset, scalar $prec\$" "$out" \
          || { cat "$out" >&2; echo "firmware: $label: not the $preset / $prec build" >&2; failed=1; continue; }
        # Section sizes from the ELF's section headers (readelf reads any ELF).
        sizes=$(readelf -SW "$elf" | python3 -c '
import sys, re
s = {}
for line in sys.stdin:
    m = re.match(r"\s*\[\s*\d+\]\s+(\S+)\s+\S+\s+[0-9a-f]+\s+[0-9a-f]+\s+([0-9a-f]+)", line)
    if m:
        s[m.group(1)] = int(m.group(2), 16)
g = lambda k: s.get(k, 0)
text, ro, data, bss = g(".vector_table") + g(".text"), g(".rodata"), g(".data"), g(".bss")
print(text, ro, data, bss, data + bss, text + ro + data)')
        read -r text ro data bss ram flash <<< "$sizes"
        # Every static is all-zero at construction: nothing in .data, so
        # flash holds code and constants only and start-up copies nothing.
        if [ "$data" != 0 ]; then
          echo "firmware: $label: $data bytes of .data (a const fn new() is not all-zero)" >&2
          failed=1
        fi
        line=$(grep '^firmware: peak_stack=' "$out")
        peak=$(sed -E 's/.*peak_stack=([0-9]+).*/\1/' <<< "$line")
        ai=$(sed -E 's/.*analysis_insns=([0-9]+).*/\1/' <<< "$line")
        ci=$(sed -E 's/.*cycle_insns=([0-9]+).*/\1/' <<< "$line")
        rows+=("$(printf '| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |' \
          "${name[$cpu]}, $preset, opt-level $opt" "$prec" \
          "$text" "$ro" "$data" "$bss" "$ram" "$flash" "$peak" "$ai" "$ci")")
        # The double-precision software routines an f32 build still links
        # (compiler_builtins' __aeabi_d* and conversions to and from double,
        # libm's f64 functions): the f64 the kernel keeps by design (its
        # configuration, the reported d* and margins, rounded at each solve's
        # boundary), libm's sinf / cosf (f64 inside), the program's f64
        # inputs and checks.
        if [ "$prec" = f32 ]; then
          soft_f64+=("$label: $(readelf -sW "$elf" | awk '$4 == "FUNC" {print $8}' | c++filt | python3 -c '
import re, sys
names = set()
for line in sys.stdin:
    f = re.sub(r"\[[0-9a-f]+\]", "", line.strip())
    if re.match(r"__aeabi_(d[a-z0-9]*|[a-z]*2d)$", f):
        names.add(f)
    elif f.startswith("libm::math::") and ("<f64" in f or ("<" not in f and not f.endswith("f"))):
        names.add("libm::" + re.sub(r"::<.*", "", f).split("::")[-1])
print(" ".join(sorted(names)))')")
        fi
      done
    done
  done
done

echo "| build (Example 1 program, workspaces in statics) | scalar | .text | .rodata | .data | .bss | RAM | flash | peak stack | instructions / analysis | instructions / cycle |"
echo "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
printf '%s\n' "${rows[@]}" | python3 -c '
import sys
for line in sys.stdin:
    cells = line.rstrip("\n").split("|")
    print("|".join(f" {int(c):,} " if c.strip().isdigit() else c for c in cells))'
if [ "${#soft_f64[@]}" != 0 ]; then
  echo "f64 software routines linked by the f32 builds:"
  printf '  %s\n' "${soft_f64[@]}"
fi
if [ "$failed" != 0 ]; then
  echo "firmware: FAILED (see above)" >&2
  exit 1
fi
echo "firmware: every build linked with no reachable panic and passed under qemu"
