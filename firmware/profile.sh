#!/usr/bin/env bash
# Where the per-pixel instructions of a span loop go (see README.md, "Disassembly notes"):
#   ./profile.sh m0|m4f MODEL TIER FORMAT      e.g. ./profile.sh m0 phong fast rgb565
# builds the QEMU benchmark with only the 6-line patch cases of that model/tier/format
# (BENCH_ONLY, no repeats), runs it under QEMU with an execution trace
# (-d in_asm,exec,nochain) and prints, from the stretch-2 minus stretch-1 difference, the
# instructions per pixel by function, by class and by address. Not part of CI (bench.sh).
set -euo pipefail
cd "$(dirname "$0")"
[ $# -eq 4 ] || { echo "usage: $0 m0|m4f MODEL TIER FORMAT" >&2; exit 2; }
t=$1 model=$2 tier=$3 fmt=$4
case $t in
    m0) triple=thumbv6m-none-eabi machine=microbit ;;
    m4f) triple=thumbv7em-none-eabihf machine=mps2-an386 ;;
    *) echo "target must be m0 or m4f" >&2; exit 2 ;;
esac
out=target/profile/$t-$model-$tier-$fmt
mkdir -p "$out"
BENCH_ONLY="patch-w -h6 model=$model tier=$tier format=$fmt" \
    cargo build --locked --release -p qemu-bench --target $triple --no-default-features --features "$fmt"
elf=target/$triple/release/qemu-bench
cp "$elf" "$out/image.elf"
nm=$(ls "$(rustc --print sysroot)"/lib/rustlib/*/bin/llvm-nm 2>/dev/null | head -1 || true)
[ -n "$nm" ] || nm=$(command -v llvm-nm)
"$nm" -S --radix=d -C "$out/image.elf" > "$out/nm.txt"
timeout 600 qemu-system-arm -machine $machine -nographic -monitor none -serial none \
    -semihosting-config enable=on,target=native -icount shift=0 \
    -d in_asm,exec,nochain -D "$out/trace.log" -kernel "$out/image.elf" > "$out/stdout.log"
cargo build --locked --profile host -p host-check -q
target/host/host-check profile "$out/trace.log" "$out/stdout.log" "$out/nm.txt" | tee "$out/profile.txt"
rm -f "$out/trace.log"
