#!/usr/bin/env bash
# Builds scripts/bake-check (a `no_std` library that `include!`s firmware/models/torus_knot.rs,
# the output of `phong-sim bake`, and uses its MESH) for thumbv6m-none-eabi (Cortex-M0,
# RP2040): the baked file compiles in firmware. Then, if llvm-objdump is at hand (rustup
# component llvm-tools), checks that each baked array sits in .rodata (flash, not RAM) with
# the size the file's header states. Bakes nothing: tests/bake.rs checks that the committed
# file is up to date. Builds into $CARGO_TARGET_DIR (default: the root's target/).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$root/target}"
model=firmware/models/torus_knot.rs

rustup target add thumbv6m-none-eabi
cargo build --manifest-path scripts/bake-check/Cargo.toml --release --target thumbv6m-none-eabi

rlib="$CARGO_TARGET_DIR/thumbv6m-none-eabi/release/libbake_check.rlib"
[ -f "$rlib" ] || { echo "check-bake-thumbv6m: $rlib was not built" >&2; exit 1; }

bin="$(rustc --print sysroot)/lib/rustlib/$(rustc -vV | sed -n 's/^host: //p')/bin"
if [ -x "$bin/llvm-objdump" ]; then
    symbols=$("$bin/llvm-objdump" -t "$rlib" 2>/dev/null)
    for name in POSITIONS NORMALS TRIANGLES MESH; do
        # The header's line "//     NAME   BYTES", and the symbol's section and size (hex).
        want=$(awk -v n="$name" '$1 == "//" && $2 == n { print $3; exit }' "$model")
        line=$(grep -E "5model[0-9]+${name}17h" <<<"$symbols" | head -n 1 || true)
        section=$(awk '{ print $4 }' <<<"$line")
        hex=$(awk '{ print $5 }' <<<"$line")
        size=$((16#${hex:-0}))
        if [[ "$section" != .rodata* || "$size" != "$want" ]]; then
            echo "check-bake-thumbv6m: $name is $size bytes in ${section:-(not found)};" \
                "the header of $model says $want in flash" >&2
            exit 1
        fi
        echo "check-bake-thumbv6m: $name: $size bytes in .rodata, as the header says"
    done
else
    echo "check-bake-thumbv6m: no llvm-objdump (rustup component add llvm-tools):" \
        "sections not checked"
fi
echo "check-bake-thumbv6m: $model builds for thumbv6m-none-eabi"
