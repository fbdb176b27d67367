#!/usr/bin/env python3
"""What changed between two `bench.sh` runs: the BENCH lines of both, paired by their key
(every field but the measured figures), with the old and new figure and the change.

    ./bench-diff.py OLD.bench NEW.bench          # the lines whose figures moved
    ./bench-diff.py OLD.bench NEW.bench --all    # every line

Instruction counts are deterministic, so any change is the code's (the per-pixel span
figures move by a few hundredths between builds whose code differs elsewhere: the span
difference of two patches shares cache lines and literal pools with the rest).
Not part of CI."""
import re
import sys

# The fields that are figures, not part of a line's key.
FIGURES = {
    "instr_per_px", "instr_per_frame", "instr", "pixels", "core_text", "core_text_all",
    "image_text", "stack_peak", "stack_draw", "bytes", "text", "rodata", "tables",
    "ratio", "x_whole", "vs_whole", "bss", "stack_free", "peak",
}


def lines(path):
    out = {}
    for line in open(path, encoding="utf-8"):
        if not line.startswith("BENCH "):
            continue
        fields = line.split()[1:]
        key, figs = [], []
        for f in fields:
            name, _, value = f.partition("=")
            if name in FIGURES and re.fullmatch(r"-?[0-9.]+", value):
                figs.append((name, float(value)))
            else:
                key.append(f)
        k = " ".join(key)
        # Repeated keys (several figures on separate lines) keep their order.
        n = 0
        while (k, n) in out:
            n += 1
        out[(k, n)] = figs
    return out


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    if len(args) != 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    every = "--all" in sys.argv
    old, new = lines(args[0]), lines(args[1])
    for k in sorted(set(old) | set(new), key=lambda k: (k[0], k[1])):
        a, b = old.get(k), new.get(k)
        if a is None or b is None:
            print(f"{'only new' if a is None else 'only old'}: {k[0]}")
            continue
        for (name, x), (_, y) in zip(a, b):
            if x == y and not every:
                continue
            change = f"{(y - x) / x * 100:+.2f} %" if x else ""
            print(f"{k[0]} {name}: {x:g} -> {y:g} {change}")


if __name__ == "__main__":
    main()
