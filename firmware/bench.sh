#!/usr/bin/env bash
# The Cortex-M benchmark of phong, end to end (called by .ci/run; see README.md):
#   1. installs what it needs (rustup targets, qemu-system-arm, llvm-size/llvm-nm),
#   2. builds the QEMU benchmark for Cortex-M0 (micro:bit) and Cortex-M4F (MPS2-AN386), one
#      image per pixel format (a Cortex-M0 image holding all three does not fit 256 KB),
#      the RP2040 + ST7789 example and the host checker,
#   3. runs every image in QEMU with -icount shift=0 (instruction counting),
#   4. checks every picture checksum against the host's render of the same code, and
#      prints the table and the machine-readable BENCH lines.
# Any failure (install, build, QEMU, calibration, checksum, missing case) exits non-zero.
set -euo pipefail
cd "$(dirname "$0")"
FW="$(pwd)"
OUT="$FW/target/bench"
mkdir -p "$OUT"
START=$(date +%s)
step() { printf '\n=== [%3ds] %s\n' "$(( $(date +%s) - START ))" "$*"; }
die() { echo "bench.sh: ERROR: $*" >&2; exit 1; }

SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
APT_UPDATED=""
apt_install() {
    export DEBIAN_FRONTEND=noninteractive
    if [ -z "$APT_UPDATED" ]; then $SUDO apt-get update -qq; APT_UPDATED=1; fi
    $SUDO apt-get install -y -qq --no-install-recommends "$@"
}

step "tools"
if command -v rustup >/dev/null 2>&1; then
    rustup target add thumbv6m-none-eabi thumbv7em-none-eabihf
    rustup component add llvm-tools >/dev/null 2>&1 || echo "note: no llvm-tools component, trying Debian's llvm"
fi
command -v qemu-system-arm >/dev/null 2>&1 || apt_install qemu-system-arm
qemu-system-arm --version | head -1
echo "core revision: $(git -C "$FW/.." describe --always --dirty 2>/dev/null || echo unknown)"

find_tool() { # llvm-size / llvm-nm: rustup's llvm-tools first, then any on PATH
    local name=$1 sysroot cand
    sysroot="$(rustc --print sysroot)"
    for cand in "$sysroot"/lib/rustlib/*/bin/"$name" "$(command -v "$name" 2>/dev/null || true)" /usr/bin/"$name"-[0-9]*; do
        [ -n "$cand" ] && [ -x "$cand" ] && { echo "$cand"; return 0; }
    done
    return 1
}
if ! LLVM_SIZE=$(find_tool llvm-size) || ! LLVM_NM=$(find_tool llvm-nm); then
    apt_install llvm
    LLVM_SIZE=$(find_tool llvm-size) || die "no llvm-size"
    LLVM_NM=$(find_tool llvm-nm) || die "no llvm-nm"
fi

declare -A TRIPLE=([m0]=thumbv6m-none-eabi [m4f]=thumbv7em-none-eabihf)
declare -A MACHINE=([m0]=microbit [m4f]=mps2-an386)
FORMATS="rgb565 rgb888 gray8"

step "build: QEMU benchmark images (release, LTO, opt-level from Cargo.toml)"
for t in m0 m4f; do
    for f in $FORMATS; do
        cargo build --locked --release -p qemu-bench --target "${TRIPLE[$t]}" \
            --no-default-features --features "$f" \
            || die "build of qemu-bench $t $f failed"
        cp "target/${TRIPLE[$t]}/release/qemu-bench" "$OUT/qemu-bench-$t-$f.elf"
    done
done

step "build: RP2040 + ST7789 example (both drawing paths)"
cargo build --locked --release -p rp2040-st7789 --target thumbv6m-none-eabi || die "rp2040 example build failed"
cp target/thumbv6m-none-eabi/release/rp2040-st7789 "$OUT/rp2040-st7789.elf"
cargo build --locked --release -p rp2040-st7789 --target thumbv6m-none-eabi --features direct \
    || die "rp2040 example (direct) build failed"
cp target/thumbv6m-none-eabi/release/rp2040-st7789 "$OUT/rp2040-st7789-direct.elf"

step "build: host checker"
cargo build --locked --profile host -p host-check || die "host-check build failed"

step "run: QEMU, -icount shift=0"
LOGS_m0=""; LOGS_m4f=""
for t in m0 m4f; do
    for f in $FORMATS; do
        log="$OUT/$t-$f.log"
        set +e
        timeout 180 qemu-system-arm -machine "${MACHINE[$t]}" -nographic -monitor none -serial none \
            -semihosting-config enable=on,target=native -icount shift=0 \
            -kernel "$OUT/qemu-bench-$t-$f.elf" > "$log" 2>&1
        rc=$?
        set -e
        grep -E '^(CAL|MEM|ERROR)' "$log" | sed "s/^/  $t $f: /" || true
        [ "$rc" -eq 0 ] || { tail -5 "$log" >&2; die "QEMU run $t $f exited with $rc (124 = timeout)"; }
        if [ "$t" = m0 ]; then LOGS_m0="$LOGS_m0${LOGS_m0:+,}$log"; else LOGS_m4f="$LOGS_m4f${LOGS_m4f:+,}$log"; fi
    done
done

step "check against the host render, and the figures"
target/host/host-check report "m0=$LOGS_m0" "m4f=$LOGS_m4f" | tee "$OUT/report.txt" \
    || die "host check failed (see above)"

step "code size (rgb565 images: the core, both tiers, every model, the f32 competitor, harness)"
size_line() { # target elf
    local t=$1 elf=$2 text rodata bss core comp
    read -r text rodata bss < <("$LLVM_SIZE" -A "$elf" | awk '
        $1 == ".vector_table" || $1 == ".text" { text += $2 }
        $1 == ".rodata" { ro += $2 }
        $1 == ".bss" || $1 == ".data" || $1 == ".uninit" { bss += $2 }
        END { print text + 0, ro + 0, bss + 0 }')
    # The core's ROM tables as linked (phong::rom::*), and the compensation tables the core
    # builds at compile time into the benchmark's statics.
    core=$("$LLVM_NM" -S -C --radix=d "$elf" | awk '$3 ~ /^[rR]$/ && $4 ~ /^phong::rom::/ { s += ($2 + 0) } END { print s + 0 }')
    comp=$("$LLVM_NM" -S -C --radix=d "$elf" | awk '$3 ~ /^[rR]$/ && $4 ~ /::COMP[0-9]/ { s += ($2 + 0) } END { print s + 0 }')
    echo "  $t: .text=$text .rodata=$rodata (core ROM tables $core, compensation tables $comp) RAM statics=$bss"
    "$LLVM_NM" -S -C --radix=d "$elf" | awk '$3 ~ /^[rR]$/ && ($4 ~ /^phong::rom::/ || $4 ~ /::COMP[0-9]/) { n = $4; sub(/::h[0-9a-f]+$/, "", n); printf "      %-36s %6d\n", n, ($2 + 0) }'
    BENCH_SIZE="${BENCH_SIZE}BENCH target=$t size text=$text rodata=$rodata tables=$((core + comp))"$'\n'
}
BENCH_SIZE=""
for t in m0 m4f; do size_line "$t" "$OUT/qemu-bench-$t-rgb565.elf"; done
for e in rp2040-st7789 rp2040-st7789-direct; do
    echo "  $e: $("$LLVM_SIZE" -A "$OUT/$e.elf" | awk '$1 == ".text" { t = $2 } $1 == ".rodata" { r = $2 } $1 == ".bss" { b = $2 } END { print ".text=" t " .rodata=" r " .bss=" b }')"
done
printf '%s' "$BENCH_SIZE" | tee -a "$OUT/report.txt"

step "done: every picture bit-identical to the host; logs and report in target/bench/"
