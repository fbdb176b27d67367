#!/usr/bin/env python3
"""Stack frames of a Cortex-M image, from its disassembly (manual, not in CI).

    python3 firmware/stack-frames.py ELF            # the largest frames of the core's functions
    python3 firmware/stack-frames.py ELF REGEX      # and the deepest chain of direct calls
                                                    # from each function matching REGEX

A function's frame is its first `push` plus every `sub sp, #n` / `add sp, #-n` and every
`add sp, rN` whose register was loaded from a negative literal (the large frames of
Thumb-1). Chains follow `bl` only: calls through a function pointer or a `dyn` (the front
end's `BackEnd`: the shader's set-up and the span loop) are not followed, so a chain is a
lower bound of that path's depth, and the measured `stack_peak` / `stack_draw` of
`bench.sh` (painted RAM) is the figure for the runs it covers.
"""
import re
import struct
import subprocess
import sys
from pathlib import Path


def tool(name):
    sysroot = subprocess.run(["rustc", "--print", "sysroot"], capture_output=True, text=True).stdout.strip()
    for cand in Path(sysroot).glob(f"lib/rustlib/*/bin/{name}"):
        return str(cand)
    return name


def main():
    elf = sys.argv[1]
    root = sys.argv[2] if len(sys.argv) > 2 else None
    dis = subprocess.run([tool("llvm-objdump"), "-d", "--no-show-raw-insn", "-C", elf],
                         capture_output=True, text=True, check=True).stdout
    secs = subprocess.run([tool("llvm-readobj"), "--sections", elf],
                          capture_output=True, text=True, check=True).stdout
    data = Path(elf).read_bytes()
    sections, cur = [], {}
    for line in secs.splitlines():
        m = re.match(r"\s*(Address|Offset|Size): (0x[0-9A-Fa-f]+|\d+)", line)
        if m:
            cur[m.group(1)] = int(m.group(2), 0)
            if m.group(1) == "Size":
                sections.append((cur["Address"], cur["Offset"], cur["Size"]))

    def word(addr):
        for base, off, size in sections:
            if base and base <= addr < base + size:
                return struct.unpack("<i", data[off + addr - base:off + addr - base + 4])[0]
        return 0

    frame, calls, fn, lit = {}, {}, None, {}
    for line in dis.splitlines():
        m = re.match(r"^[0-9a-f]+ <(.*)>:", line)
        if m:
            fn, lit = m.group(1), {}
            frame[fn], calls[fn] = [0, 0], set()
            continue
        if fn is None:
            continue
        m = re.search(r"\tpush\t\{(.*)\}", line)
        if m and frame[fn][0] == 0:
            frame[fn][0] = 4 * len(m.group(1).split(","))
        m = re.search(r"\t(?:sub\tsp, #|add\tsp, #-)(0x[0-9a-f]+|\d+)", line)
        if m:
            frame[fn][1] += int(m.group(1), 0)
        m = re.search(r"\tldr\t(r\d+), \[pc, #0x[0-9a-f]+\]\s+@ 0x([0-9a-f]+)", line)
        if m:
            lit[m.group(1)] = word(int(m.group(2), 16))
        m = re.search(r"\tadd\tsp, (r\d+)$", line)
        if m and lit.get(m.group(1), 0) < 0:
            frame[fn][1] += -lit[m.group(1)]
        m = re.search(r"\tbl\t0x[0-9a-f]+ <(.*?)(\+0x[0-9a-f]+)?>", line)
        if m and m.group(1) != fn:
            calls[fn].add(m.group(1))

    size = {f: sum(v) for f, v in frame.items()}
    memo = {}

    def deepest(f, path=()):
        if f in memo:
            return memo[f]
        if f in path or f not in size:
            return 0, []
        best = (0, [])
        for c in calls[f]:
            d = deepest(c, path + (f,))
            if d[0] > best[0]:
                best = d
        memo[f] = (size[f] + best[0], [f] + best[1])
        return memo[f]

    short = lambda f: re.sub(r"::h[0-9a-f]{16}$", "", f)
    if root is None:
        core = sorted((f for f in size if f.startswith("phong::")), key=lambda f: -size[f])
        seen = set()
        for f in core:
            if short(f) not in seen and len(seen) < 20:
                seen.add(short(f))
                print(f"{size[f]:6d}  {short(f)}")
        return
    for r in [f for f in size if re.search(root, f)][:8]:
        total, chain = deepest(r)
        print(f"{total:6d}  deepest direct-call chain from {short(r)}")
        for f in chain:
            print(f"  {size[f]:6d}  {short(f)}")


if __name__ == "__main__":
    main()
