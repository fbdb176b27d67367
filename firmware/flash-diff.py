#!/usr/bin/env python3
"""Where the core's flash goes in the RP2040 example (manual, for flash work; `bench.sh`
prints the total as `core_text`). Builds the example with and without its draw call
(feature `no-draw`) for TARGET (m0 or m4f), prints `.text` of both, their difference, and
per function the bytes the draw adds, largest first. With a REGEX, also the instructions of
the functions whose name matches it by source line (LTO inlines most of the core into a
few big functions; the line says what was inlined).

    python3 flash-diff.py m0                # the per-function table
    python3 flash-diff.py m0 'Canvas.*run'  # and the source lines inside Canvas::run
"""
import bisect, collections, re, subprocess, sys

TRIPLE = {'m0': 'thumbv6m-none-eabi', 'm4f': 'thumbv7em-none-eabihf'}
target = sys.argv[1] if len(sys.argv) > 1 else 'm0'
regex = re.compile(sys.argv[2]) if len(sys.argv) > 2 else None
triple = TRIPLE[target]


def build(features):
    cmd = ['cargo', 'build', '-q', '--locked', '--release', '-p', 'rp2040-st7789', '--target', triple]
    if features:
        cmd += ['--features', features]
    subprocess.run(cmd, check=True)
    elf = f'target/{triple}/release/rp2040-st7789'
    copy = f'target/{triple}/release/rp2040-st7789{"-" + features if features else ""}.flash-diff.elf'
    subprocess.run(['cp', elf, copy], check=True)
    return copy


def functions(elf):
    out = subprocess.run(['llvm-nm', '-S', '--radix=x', '-C', elf], capture_output=True, text=True, check=True)
    syms = []
    for line in out.stdout.splitlines():
        p = line.split(None, 3)
        if len(p) == 4 and p[2] in 'tT':
            syms.append((int(p[0], 16), int(p[1], 16), re.sub(r'::h[0-9a-f]{16}$', '', p[3])))
    return sorted(syms)


def text(elf):
    out = subprocess.run(['llvm-size', '-A', elf], capture_output=True, text=True, check=True).stdout
    return next(int(l.split()[1]) for l in out.splitlines() if l.startswith('.text'))


full, bare = build(''), build('no-draw')
print(f'.text {text(full)} with the draw, {text(bare)} without: core_text {text(full) - text(bare)}')
fs, bs = functions(full), functions(bare)
size = collections.Counter()
for _, s, n in fs:
    size[n] += s
for _, s, n in bs:
    size[n] -= s
for n, d in sorted(size.items(), key=lambda kv: -kv[1]):
    if d > 0:
        print(f'{d:7}  {n[:130]}')
if regex:
    starts = [a for a, _, _ in fs]
    src, lines = '?', collections.Counter()
    dis = subprocess.run(['llvm-objdump', '-d', '-l', '--no-show-raw-insn', full], capture_output=True, text=True).stdout
    for line in dis.splitlines():
        if line.startswith('; /'):
            src = re.sub(r'.*/(core/src|library)/', '', line[2:])
            continue
        m = re.match(r'^ *([0-9a-f]+):\s', line)
        if not m:
            continue
        a = int(m.group(1), 16)
        i = bisect.bisect_right(starts, a) - 1
        if i >= 0 and a < fs[i][0] + fs[i][1] and regex.search(fs[i][2]):
            lines[(fs[i][2], src)] += 1
    for (f, s), n in lines.most_common(60):
        print(f'{n:6} instr  {s:40}  {f[:80]}')
