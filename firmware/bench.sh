#!/usr/bin/env bash
# The Cortex-M benchmark of phong, end to end (called by .ci/run; see README.md):
#   1. installs what it needs (rustup targets, qemu-system-arm, llvm-size/llvm-nm),
#   2. builds the QEMU benchmark for Cortex-M0 (micro:bit) and Cortex-M4F (MPS2-AN386), one
#      image per pixel format (a Cortex-M0 image holding all three does not fit 256 KB), and
#      one more per target with the 240 x 240 full frames (feature frame240: 230 KB of
#      framebuffer and depth buffer; the Cortex-M0 one links for MPS2-AN385, which runs the
#      same thumbv6m code with 4 MB of RAM; it also draws those frames in bands with the
#      vertex cache), one Cortex-M0 image for the micro:bit (feature bands: the same frames
#      drawn by phong::Bands in bands of bench_scene::BAND_ROWS lines, in 16 KB of RAM; and
#      feature bands-sphere: the sphere alone in bench_scene::SPHERE_BAND_ROWS lines), the
#      RP2040 + ST7789 example (with and without its draw call, for the size of the core's
#      draw code) and the host checker,
#   3. runs every image in QEMU with -icount shift=0 (instruction counting),
#   4. checks every picture checksum (and the counters of the vertex cache's set-up cases,
#      which draw nothing) against the host's render of the same code (a banded picture
#      against the whole frame's too), and prints the table and the machine-readable BENCH
#      lines (scope=span/frame/scene, scope=setup, size), then the banded frames as ratios
#      to the whole frame.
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
# The frame240 images (240 x 240 frames with a depth buffer) need 230 KB of RAM: the
# Cortex-M0 code runs them on the MPS2-AN385 (Cortex-M3, 4 MB; ARMv6-M code unchanged).
declare -A MACHINE240=([m0]=mps2-an385 [m4f]=mps2-an386)
FORMATS="rgb565 rgb888 gray8"

step "build: QEMU benchmark images (release, LTO, opt-level from Cargo.toml)"
for t in m0 m4f; do
    for f in $FORMATS; do
        cargo build --locked --release -p qemu-bench --target "${TRIPLE[$t]}" \
            --no-default-features --features "$f" \
            || die "build of qemu-bench $t $f failed"
        cp "target/${TRIPLE[$t]}/release/qemu-bench" "$OUT/qemu-bench-$t-$f.elf"
    done
    cargo build --locked --release -p qemu-bench --target "${TRIPLE[$t]}" \
        --no-default-features --features frame240 \
        || die "build of qemu-bench $t frame240 failed"
    cp "target/${TRIPLE[$t]}/release/qemu-bench" "$OUT/qemu-bench-$t-frame240.elf"
done
# The banded 240 x 240 frames on the micro:bit (Cortex-M0 only: 16 KB of RAM is its limit).
cargo build --locked --release -p qemu-bench --target thumbv6m-none-eabi \
    --no-default-features --features bands \
    || die "build of qemu-bench m0 bands failed"
cp target/thumbv6m-none-eabi/release/qemu-bench "$OUT/qemu-bench-m0-bands.elf"
# The sphere alone on the micro:bit, in the taller bands its smaller row index leaves room for.
cargo build --locked --release -p qemu-bench --target thumbv6m-none-eabi \
    --no-default-features --features bands-sphere \
    || die "build of qemu-bench m0 bands-sphere failed"
cp target/thumbv6m-none-eabi/release/qemu-bench "$OUT/qemu-bench-m0-bands-sphere.elf"

step "build: RP2040 + ST7789 example (both drawing paths; and without its draw call)"
cargo build --locked --release -p rp2040-st7789 --target thumbv6m-none-eabi || die "rp2040 example build failed"
cp target/thumbv6m-none-eabi/release/rp2040-st7789 "$OUT/rp2040-st7789.elf"
cargo build --locked --release -p rp2040-st7789 --target thumbv6m-none-eabi --features direct \
    || die "rp2040 example (direct) build failed"
cp target/thumbv6m-none-eabi/release/rp2040-st7789 "$OUT/rp2040-st7789-direct.elf"
# The size of the core's draw code as an application links it: the example's .text minus
# that of the same example with its draw call compiled out (feature no-draw). For the
# Cortex-M4F figure the same source is built for thumbv7em-none-eabihf (it links; no board
# runs it: only the difference of the two builds is used). The example builds only the
# loops its scene needs (its phong::Variants); the feature all-variants builds every loop,
# as a draw with the model a run-time phong::Shading does (core_text_all).
cp "$OUT/rp2040-st7789.elf" "$OUT/rp2040-st7789-m0.elf"
for t in m0 m4f; do
    for v in "" no-draw all-variants; do
        [ "$t$v" = m0 ] && continue # the default Cortex-M0 build, just above
        cargo build --locked --release -p rp2040-st7789 --target "${TRIPLE[$t]}" ${v:+--features "$v"} \
            || die "rp2040 example $t ${v:-default} build failed"
        cp "target/${TRIPLE[$t]}/release/rp2040-st7789" "$OUT/rp2040-st7789-$t${v:+-$v}.elf"
    done
done

step "build: host checker"
cargo build --locked --profile host -p host-check || die "host-check build failed"

step "run: QEMU, -icount shift=0"
# One image in QEMU with instruction counting: its log written, the lines named by LINES
# echoed, a failed run fatal (the images fail their own run on a checksum they cannot make
# or a stack that reached the statics).
run_image() { # MACHINE ELF LOG LABEL SECONDS LINES
    local rc
    set +e
    timeout "$5" qemu-system-arm -machine "$1" -nographic -monitor none -serial none \
        -semihosting-config enable=on,target=native -icount shift=0 \
        -kernel "$2" > "$3" 2>&1
    rc=$?
    set -e
    grep -E "^($6)" "$3" | sed "s/^/  $4: /" || true
    [ "$rc" -eq 0 ] || { tail -5 "$3" >&2; die "QEMU run $4 exited with $rc (124 = timeout)"; }
}
LOGS_m0=""; LOGS_m4f=""
for t in m0 m4f; do
    for f in $FORMATS; do
        log="$OUT/$t-$f.log"
        run_image "${MACHINE[$t]}" "$OUT/qemu-bench-$t-$f.elf" "$log" "$t $f" 180 "CAL|MEM|ERROR"
        if [ "$t" = m0 ]; then LOGS_m0="$LOGS_m0${LOGS_m0:+,}$log"; else LOGS_m4f="$LOGS_m4f${LOGS_m4f:+,}$log"; fi
    done
    log="$OUT/$t-frame240.log"
    run_image "${MACHINE240[$t]}" "$OUT/qemu-bench-$t-frame240.elf" "$log" "$t frame240" 300 "INFO|CAL|MEM|ERROR"
    if [ "$t" = m0 ]; then LOGS_m0="$LOGS_m0,$log"; else LOGS_m4f="$LOGS_m4f,$log"; fi
done
# The micro:bit's banded frames: each image's MEM line shows the RAM (bands, row index,
# stack).
for b in bands bands-sphere; do
    log="$OUT/m0-$b.log"
    run_image microbit "$OUT/qemu-bench-m0-$b.elf" "$log" "m0 $b" 300 "INFO|CAL|MEM|ERROR"
    LOGS_m0="$LOGS_m0,$log"
done

step "check against the host render, and the figures"
target/host/host-check report "m0=$LOGS_m0" "m4f=$LOGS_m4f" | tee "$OUT/report.txt" \
    || die "host check failed (see above)"
# The set-up figures per unit (vertex, culled triangle, drawn triangle, span), six per target.
n=$(grep -c '^BENCH target=[a-z0-9]* scope=setup what=[a-z_]* instr=[0-9]*$' "$OUT/report.txt" || true)
[ "$n" -eq 12 ] || die "expected 12 scope=setup BENCH lines (6 per target) in the report, got $n"
# The micro:bit's banded frames (issue 9), one line per scene in the bands image's height,
# and the sphere's in its own.
n=$(grep -c '^BENCH target=m0 model=phong tier=fast format=rgb565 scope=scene scene=[a-z0-9]* depth=on bands=[0-9]* instr_per_frame=[0-9]* ' "$OUT/report.txt" || true)
[ "$n" -eq 3 ] || die "expected 3 banded micro:bit BENCH lines (sphere240, torus240; sphere240 in its own height) in the report, got $n"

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
for e in rp2040-st7789 rp2040-st7789-direct rp2040-st7789-m0-no-draw rp2040-st7789-m0-all-variants rp2040-st7789-m4f rp2040-st7789-m4f-no-draw rp2040-st7789-m4f-all-variants; do
    echo "  $e: $("$LLVM_SIZE" -A "$OUT/$e.elf" | awk '$1 == ".text" { t = $2 } $1 == ".rodata" { r = $2 } $1 == ".bss" { b = $2 } END { print ".text=" t " .rodata=" r " .bss=" b }')"
done
text_of() { "$LLVM_SIZE" -A "$1" | awk '$1 == ".text" { t = $2 } END { print t + 0 }'; }
# core_text: the core's draw code as the RP2040 example links it (the example's .text minus
# the no-draw build's); core_text_all: the same with every loop built; image_text: the rgb565 benchmark image's .text; stack_peak: the
# deepest stack of that image's run (its MEM line: free RAM painted, scanned at the end);
# stack_draw: the part of it below the stack pointer at the harness's call of a case's
# bench_scene::run (the case as an application would write it, Frame, Canvas or Bands and
# the draw with its shader, without the harness's own frames; before stage 49 the case's
# own frame was inlined into the harness's main and not counted).
for t in m0 m4f; do
    full=$(text_of "$OUT/rp2040-st7789-$t.elf")
    bare=$(text_of "$OUT/rp2040-st7789-$t-no-draw.elf")
    all=$(text_of "$OUT/rp2040-st7789-$t-all-variants.elf")
    [ "$full" -gt "$bare" ] && [ "$bare" -gt 0 ] || die "rp2040 example $t: .text $full not above the no-draw build's $bare"
    image=$(text_of "$OUT/qemu-bench-$t-rgb565.elf")
    peak=$(sed -n 's/^MEM .*stack_peak=\([0-9][0-9]*\).*/\1/p' "$OUT/$t-rgb565.log")
    [ -n "$peak" ] || die "no stack_peak in $OUT/$t-rgb565.log"
    draw=$(sed -n 's/^MEM .*stack_draw=\([0-9][0-9]*\).*/\1/p' "$OUT/$t-rgb565.log")
    [ -n "$draw" ] || die "no stack_draw in $OUT/$t-rgb565.log"
    echo "  $t: core draw code $((full - bare)) (rp2040-st7789 $full - no-draw $bare; every loop built: $((all - bare))), rgb565 image .text $image, stack peak $peak (of it below the case call: $draw)"
    BENCH_SIZE="${BENCH_SIZE}BENCH target=$t size core_text=$((full - bare)) core_text_all=$((all - bare)) image_text=$image stack_peak=$peak stack_draw=$draw"$'\n'
done
# The stack of one draw: each case's own (its STACK line: the RAM repainted before the case,
# read back after it, below the stack pointer at its call of bench_scene::run), the deepest
# over the rgb565 image's cases of each model and tier (the micro:bit's banded Phong fast
# frames: over the bands image's cases). stack_draw above is the deepest of them all.
stack_of() { # LOG PATTERN [EXCLUDE]: the deepest STACK bytes= of the cases whose key
    # matches PATTERN (and not EXCLUDE)
    awk -v pat="$2" -v ex="${3:-^\$}" '/^STACK / && $0 ~ pat && $0 !~ ex { sub(/.*bytes=/, ""); if ($0 + 0 > m) m = $0 + 0 } END { print m + 0 }' "$1"
}
for t in m0 m4f; do
    log="$OUT/$t-rgb565.log"
    line="BENCH target=$t stack"
    for m in "phong tier=fast" "phong tier=exact" "gouraud tier=fast" "faceted tier=fast"; do
        b=$(stack_of "$log" "model=$m " "scene=(clip|near) | scratch=on")
        [ "$b" -gt 0 ] || die "no STACK line for $m in $log"
        line="$line ${m%% *}_${m##*=}=$b"
    done
    # The draws that clip, over every model and tier: to the guard band (orthographic), and
    # to the near plane (perspective).
    for c in clip near; do
        b=$(stack_of "$log" "scene=$c " " scratch=on")
        [ "$b" -gt 0 ] || die "no STACK line for scene=$c in $log"
        [ $c = clip ] && line="$line clip_ortho=$b" || line="$line clip_near=$b"
    done
    # The same draws with a phong::Scratch (scratch=on: the recent vertices and the
    # clipper's polygons in the caller's RAM, not on the stack): those that do not clip
    # (sphere, cone; every model and tier), and those that do.
    b=$(stack_of "$log" "scene=(sphere|cone) .* scratch=on")
    [ "$b" -gt 0 ] || die "no STACK line for a scratch=on draw in $log"
    line="$line scratch=$b"
    for c in clip near; do
        b=$(stack_of "$log" "scene=$c .* scratch=on")
        [ "$b" -gt 0 ] || die "no STACK line for scene=$c scratch=on in $log"
        [ $c = clip ] && line="$line clip_ortho_scratch=$b" || line="$line clip_near_scratch=$b"
    done
    b=$(stack_of "$OUT/$t-frame240.log" "scene=(sphere|torus)240 model=phong tier=fast " " bands=")
    [ "$b" -gt 0 ] || die "no STACK line for the 240 x 240 Phong fast frames in $OUT/$t-frame240.log"
    line="$line phong_fast_240=$b"
    if [ "$t" = m0 ]; then
        b=$(stack_of "$OUT/m0-bands.log" " bands=")
        [ "$b" -gt 0 ] || die "no banded STACK line in $OUT/m0-bands.log"
        s=$(stack_of "$OUT/m0-bands-sphere.log" " bands=")
        [ "$s" -gt 0 ] || die "no banded STACK line in $OUT/m0-bands-sphere.log"
        [ "$s" -gt "$b" ] && b=$s
        line="$line phong_fast_bands_microbit=$b"
    fi
    BENCH_SIZE="${BENCH_SIZE}${line}"$'\n'
done
printf '%s' "$BENCH_SIZE" | tee -a "$OUT/report.txt"

step "banded 240 x 240 frames (Phong fast, Rgb565, depth on), Cortex-M0 code, as ratios to the whole frame on mps2-an385"
# From the scope=scene BENCH lines of this run: the whole frame, then each banded draw
# (bands of K lines; vertex cache, the core's row index, or neither), with its machine.
awk '
    /^BENCH target=m0 model=phong tier=fast format=rgb565 scope=scene / {
        delete f
        for (i = 2; i <= NF; i++) { split($i, kv, "="); f[kv[1]] = kv[2] }
        s = f["scene"]
        if (!("bands" in f)) { whole[s] = f["instr_per_frame"]; next }
        v = ("vertices" in f) ? f["vertices"] : "index"
        n[s]++; what[s, n[s]] = sprintf("bands=%s %s", f["bands"], v)
        mach[s, n[s]] = f["machine"]; instr[s, n[s]] = f["instr_per_frame"]
    }
    END {
        printf "  %-10s %-20s %-11s %13s %8s\n", "scene", "drawing", "machine", "instr/frame", "x whole"
        split("sphere240 torus240", order, " ")
        for (k = 1; k <= 2; k++) {
            s = order[k]
            if (!(s in whole)) continue
            printf "  %-10s %-20s %-11s %13d %8.3f\n", s, "whole frame", "mps2-an385", whole[s], 1
            for (i = 1; i <= n[s]; i++)
                printf "  %-10s %-20s %-11s %13d %8.3f\n", s, what[s, i], mach[s, i], instr[s, i], instr[s, i] / whole[s]
        }
    }' "$OUT/report.txt" | tee "$OUT/bands.txt"
[ "$(wc -l < "$OUT/bands.txt")" -gt 1 ] || die "no banded frame figures in the report"

step "done: every picture bit-identical to the host; logs and report in target/bench/"
