#!/usr/bin/env bash
# Where a whole 240 x 240 frame's instructions go, by function (not per pixel: see
# profile.sh for that). Builds the frame240 image (or, with IMAGE `bands`, the micro:bit's
# banded one) with only the cases whose key contains every token of FILTER, runs it on QEMU
# mps2-an385 (M0 code; `bands`: microbit) or mps2-an386 (M4F) with an execution trace, and
# sums the executed instructions per function (from llvm-nm). Manual, not in CI: the trace
# of one torus240 frame is about 1.3 GB per 76 M instructions (deleted afterwards).
#   ./profile-frame.sh m0 "sphere240 model=phong tier=fast"
#   ./profile-frame.sh m0 "torus240 vertices=cache"          # banded, with the vertex cache
#   ./profile-frame.sh m0 "torus240 vertices=index" bands    # banded on the micro:bit
#   ./profile-frame.sh m4f "scene=cone model=phong tier=exact" gray8   # a format image's case
#   CALLS=__aeabi_lmul ./profile-frame.sh m0 torus240          # and who calls a function
#   HOT=phong::render::front_end ./profile-frame.sh m0 torus240  # a function's source lines
#   TOP=60 ./profile-frame.sh m0 torus240                           # more functions (25 by default)
set -euo pipefail
cd "$(dirname "$0")"
[ $# -eq 2 ] || [ $# -eq 3 ] || { echo "usage: $0 m0|m4f FILTER [frame240|bands|rgb565|rgb888|gray8]" >&2; exit 2; }
image=${3:-frame240}
case $1 in
    m0) triple=thumbv6m-none-eabi machine=mps2-an385 ;;
    m4f) triple=thumbv7em-none-eabihf machine=mps2-an386 ;;
    *) echo "target must be m0 or m4f" >&2; exit 2 ;;
esac
case $image in
    frame240) ;;
    bands) [ "$1" = m0 ] || { echo "the bands image is Cortex-M0 only" >&2; exit 2; }; machine=microbit ;;
    # A format image's small cases (48 x 48 frames, spans), on the machines bench.sh uses.
    rgb565|rgb888|gray8) [ "$1" = m0 ] && machine=microbit ;;
    *) echo "image must be frame240, bands, rgb565, rgb888 or gray8" >&2; exit 2 ;;
esac
out=target/profile-frame/$1-$image
mkdir -p "$out"
BENCH_ONLY="$2" cargo build --locked --release -p qemu-bench --target $triple \
    --no-default-features --features "$image"
cp target/$triple/release/qemu-bench "$out/image.elf"
nm=$(ls "$(rustc --print sysroot)"/lib/rustlib/*/bin/llvm-nm 2>/dev/null | head -1 || true)
[ -n "$nm" ] || nm=$(command -v llvm-nm)
export OBJDUMP=${nm%llvm-nm}llvm-objdump
"$nm" -S --radix=d -C "$out/image.elf" > "$out/nm.txt"
timeout 3600 qemu-system-arm -machine $machine -nographic -monitor none -serial none \
    -semihosting-config enable=on,target=native -icount shift=0 \
    -d in_asm,exec,nochain -D "$out/trace.log" -kernel "$out/image.elf" > "$out/stdout.log"
grep '^CASE' "$out/stdout.log"
python3 - "$out" <<'PY'
import bisect, collections, re, sys
out = sys.argv[1]
# Each translated block's instructions (in_asm), then one "Trace" line per execution (exec).
# With CALLS set (a function name's prefix), also which functions enter it, and how often:
# the block executed just before each entry from outside (a call's site).
calls_of = __import__('os').environ.get('CALLS', '')
order = []
blocks, cur, runs = {}, None, collections.Counter()
ins = re.compile(r'^0x([0-9a-f]{8}):')
trace = re.compile(r'^Trace \d+: \S+ \[[0-9a-f]+/([0-9a-f]{8})/')
with open(f'{out}/trace.log') as f:
    for line in f:
        if line.startswith('Trace'):
            m = trace.match(line)
            if m:
                runs[int(m.group(1), 16)] += 1
                if calls_of:
                    order.append(int(m.group(1), 16))
            cur = None
        elif line.startswith('IN:'):
            cur = []
        elif cur is not None and (m := ins.match(line)):
            a = int(m.group(1), 16)
            if not cur:
                blocks[a] = cur
            cur.append(a)
syms = sorted((int(p[0]), int(p[1]), p[3].strip()) for p in
              (l.split(None, 3) for l in open(f'{out}/nm.txt')) if len(p) == 4 and p[2] in 'tTwW')
starts = [s[0] for s in syms]
def name(a):
    i = bisect.bisect_right(starts, a | 1) - 1
    return syms[i][2] if i >= 0 and a < syms[i][0] + syms[i][1] + 2 else '?'
per = collections.Counter()
for pc, n in runs.items():
    for a in blocks.get(pc, []):
        per[name(a)] += n
total = sum(per.values())
def short(fn):
    # A long name by its head and its tail: the monomorphised shaders' names differ only
    # in their method (begin, setup, go) at the end.
    return fn if len(fn) <= 100 else fn[:60] + '...' + fn[-50:]
print(f'{total} instructions in the whole run (start-up, stack painting and checksums included)')
for fn, n in per.most_common(int(__import__("os").environ.get("TOP", "25"))):
    print(f'{n:>12} {100 * n / total:5.1f} %  {short(fn)}')
hot = __import__('os').environ.get('HOT', '')
if hot:
    # Per source line of the functions whose name starts with HOT: the disassembly with
    # line information (`llvm-objdump -l`, from the image's debug info), each instruction
    # charged with its executions.
    import subprocess
    at = collections.Counter()
    for pc, n in runs.items():
        for a in blocks.get(pc, []):
            if name(a).startswith(hot):
                at[a] += n
    fns = [s for s in syms if s[2].startswith(hot)]
    lines, where = collections.Counter(), '?'
    objdump = __import__('os').environ['OBJDUMP']
    for lo, size, _ in fns:
        dis = subprocess.run([objdump, '-d', '-l', '--no-show-raw-insn',
                              f'--start-address={lo & ~1}', f'--stop-address={(lo & ~1) + size}',
                              f'{out}/image.elf'], capture_output=True, text=True).stdout
        for l in dis.splitlines():
            if l.startswith('; ') and '.rs:' in l:
                where = l[2:].split('/')[-2] + '/' + l[2:].split('/')[-1]
            elif (m := re.match(r'^\s*([0-9a-f]+):', l)):
                lines[where] += at.get(int(m.group(1), 16), 0)
    print(f'{hot}*, by source line (instructions executed):')
    for w, n in lines.most_common(40):
        print(f'{n:>12}  {w}')
if calls_of:
    entries, prev = collections.Counter(), '?'
    for pc in order:
        f = name(pc)
        if f.startswith(calls_of) and not prev.startswith(calls_of):
            entries[prev] += 1
        prev = f
    print(f'calls of {calls_of}*, by caller:')
    for fn, n in entries.most_common(15):
        print(f'{n:>12}  {short(fn)}')
PY
rm -f "$out/trace.log"
