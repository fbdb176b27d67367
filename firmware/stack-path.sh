#!/usr/bin/env bash
# The deepest stack of one benchmark case, measured, with the call chain that reached it
# (manual, not in CI).
#
#   ./stack-path.sh                                   # tiny Phong fast, rgb565 image, micro:bit
#   ./stack-path.sh "scene=sphere model=gouraud tier=fast"
#   FEATURE=rgb888 ./stack-path.sh "scene=cone model=phong tier=exact"
#   FEATURE=frame240 MACHINE=mps2-an385 ./stack-path.sh "scene=sphere240 model=phong tier=fast"
#                                         (a 240 x 240 frame: a log of a few GB, minutes)
#
# QEMU logs the registers at the start of every translated block (`-d cpu,nochain`), so the
# run gives the stack pointer at every block the case executed. Replaying them, the chain
# of functions above the lowest stack pointer is the deepest path (each line: a function
# and the bytes its frame holds below its caller's, as far as a block boundary shows them).
# It also prints, for each function the front end calls, the deepest stack reached below
# it: the candidates a frame-size cut has to beat (`stack-frames.py` gives the same from the
# disassembly, but as an upper bound over every path, taken or not). The case's figure is
# its `STACK ... bytes=` line, as `bench.sh` reports it.
set -euo pipefail
cd "$(dirname "$0")"
filter=${1:-"scene=tiny model=phong tier=fast"}
feature=${FEATURE:-rgb565}
machine=${MACHINE:-microbit}
out=target/stack-path
mkdir -p "$out"
BENCH_ONLY="$filter" cargo build --locked --release -p qemu-bench --target thumbv6m-none-eabi \
    --no-default-features --features "$feature"
cp target/thumbv6m-none-eabi/release/qemu-bench "$out/image.elf"
timeout 1800 qemu-system-arm -machine "$machine" -nographic -monitor none -serial none \
    -semihosting-config enable=on,target=native -icount shift=0 \
    -d cpu,nochain -D "$out/cpu.log" -kernel "$out/image.elf" > "$out/stdout.log"
grep '^STACK' "$out/stdout.log" || { echo "no case matched \"$filter\"" >&2; exit 1; }
nm=$(ls "$(rustc --print sysroot)"/lib/rustlib/*/bin/llvm-nm 2>/dev/null | head -1 || true)
[ -n "$nm" ] || nm=$(command -v llvm-nm)
"$nm" -n -C "$out/image.elf" | grep -i ' t ' > "$out/symbols.txt"
python3 - "$out" <<'PY'
import bisect, re, sys
out = sys.argv[1]
syms = []
for line in open(f"{out}/symbols.txt"):
    addr, _, name = line.split(" ", 2)
    syms.append((int(addr, 16), re.sub(r"::h[0-9a-f]{16}$", "", name.strip())))
syms.sort()
addrs = [a for a, _ in syms]
def name(pc):
    return syms[bisect.bisect_right(addrs, pc) - 1][1]
def short(n):
    # `<A as B>::f` keeps `A` (the implementing type) and `f`; a path its last two parts.
    n = re.sub(r"\$LT\$|\$GT\$|\$u20\$", " ", n).replace("..", "::")
    parts = [p for p in re.split(r"::| as ", n) if p.strip()]
    return "::".join(p.strip() for p in parts[-2:])[:60]
# levels: stack pointer -> the function last seen running with it; a block at a higher
# stack pointer means the frames below it returned.
levels, deepest, below_front = {}, None, {}
for line in open(f"{out}/cpu.log"):
    if not line.startswith("R12="):
        continue
    f = line.split()
    sp, pc = int(f[1][4:], 16), int(f[3][4:], 16) & ~1
    for k in [k for k in levels if k < sp]:
        del levels[k]
    levels[sp] = name(pc)
    if deepest is None or sp < deepest[0]:
        deepest = (sp, dict(levels))
    front = [k for k in levels if levels[k].endswith(("render::front_end", "render::front_end_scratch"))]
    if front:
        under = sorted((k for k in levels if k < front[0]), reverse=True)
        if under:
            callee = levels[under[0]]
            if callee not in below_front or sp < below_front[callee][0]:
                below_front[callee] = (sp, under[0])
sp, lv = deepest
ks = sorted(lv, reverse=True)
print("deepest path (bytes of each frame, as far as block boundaries show them):")
for i, k in enumerate(ks):
    print(f"  {k - ks[i + 1] if i + 1 < len(ks) else 0:6d}  {lv[k][:110]}")
print("the front end's callees, each with the deepest stack below its call:")
for callee, (low, entry) in sorted(below_front.items(), key=lambda x: x[1][0])[:8]:
    print(f"  {entry - low:6d}  {short(callee)}")
PY
