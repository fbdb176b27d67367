#!/usr/bin/env python3
"""How many drawn pieces of `sphere240` and `torus240` an exact "no highlight" proof would
send to the fast tier's plain loop, against what `no_highlight` proves (the `plain` column
of `firmware/bench.sh`'s frame table). Not part of CI; an f64 estimate, for the next change
to the loop choice:

    python3 scripts/plain-pieces.py

For each front-facing triangle (orthographic view along -z) that is not one colour (every
vertex with N.L <= -2^-9), R.V of the interpolated, renormalised normal is sampled on a
barycentric grid; a piece whose largest sampled R.V stays below the fast power table's
cut-off (x_lo = 2^(-14/n)) less the proof's margin (PLAIN_MARGIN, 2^8 Q1.15 LSB) has no
specular term at any pixel. The meshes and transforms are the benchmark's
(firmware/bench-scene: the 16 x 8 sphere rotated -20 degrees about X and 30 about Y, n = 8;
the 48 x 24 torus around +y, R 1, r 0.4, rotated 60 about X and 20 about Y, n = 24), the light
(-1, 1.5, 2), the eye at +z.
"""
import math

LIGHT = (-1.0, 1.5, 2.0)
MARGIN = 2.0**8 / 2.0**15


def rotate(v, ax, ay):
    """Rx, then Ry (the core's Rz * Ry * Rx with no Z turn)."""
    x, y, z = v
    c, s = math.cos(ax), math.sin(ax)
    y, z = c * y - s * z, s * y + c * z
    c, s = math.cos(ay), math.sin(ay)
    x, z = c * x + s * z, -s * x + c * z
    return (x, y, z)


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def count(positions, normals, triangles, ax, ay, n, grid):
    ln = math.sqrt(dot(LIGHT, LIGHT))
    light = tuple(c / ln for c in LIGHT)
    lv = light[2]
    cut = 2.0 ** (-14.0 / n) - MARGIN
    pos = [rotate(p, ax, ay) for p in positions]
    nor = [rotate(p, ax, ay) for p in normals]
    drawn = solid = plain = 0
    for t in triangles:
        a, b, c = (pos[i] for i in t)
        # Counter-clockwise seen from the front (+z toward the eye): a positive z of the face
        # normal.
        if (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) <= 0:
            continue
        drawn += 1
        na, nb, nc = (nor[i] for i in t)
        if all(dot(v, light) <= -(2.0**-9) for v in (na, nb, nc)):
            solid += 1
            continue
        top = -2.0
        for u in range(grid + 1):
            for w in range(grid + 1 - u):
                p = [(u * na[k] + w * nb[k] + (grid - u - w) * nc[k]) / grid for k in range(3)]
                length = math.sqrt(dot(p, p))
                p = [x / length for x in p]
                nl = dot(p, light)
                if nl > 0:
                    top = max(top, 2 * nl * p[2] - lv)
        if top < cut:
            plain += 1
    return drawn, solid, plain


def sphere():
    segs, rings = 16, 8
    normals = [(0.0, 1.0, 0.0)]
    for i in range(1, rings):
        phi = math.pi * i / rings
        for j in range(segs):
            th = 2 * math.pi * j / segs
            normals.append((math.sin(phi) * math.cos(th), math.cos(phi), math.sin(phi) * math.sin(th)))
    normals.append((0.0, -1.0, 0.0))
    ring = lambda i, j: 1 + (i - 1) * segs + (j % segs)
    south = len(normals) - 1
    tris = []
    for j in range(segs):
        tris.append((0, ring(1, j + 1), ring(1, j)))
        for i in range(1, rings - 1):
            tris.append((ring(i, j), ring(i, j + 1), ring(i + 1, j + 1)))
            tris.append((ring(i, j), ring(i + 1, j + 1), ring(i + 1, j)))
        tris.append((ring(rings - 1, j), ring(rings - 1, j + 1), south))
    return normals, normals, tris


def torus():
    """firmware/bench-scene's: around +y, vertex (i, j) at tube angle i / 24 turn and axis
    angle j / 48 turn."""
    segs, rings, big, small = 48, 24, 1.0, 0.4
    at = lambda i, j: (i % rings) * segs + (j % segs)
    positions, normals = [None] * (segs * rings), [None] * (segs * rings)
    for i in range(rings):
        phi = 2 * math.pi * i / rings
        rho, y = big + small * math.cos(phi), small * math.sin(phi)
        for j in range(segs):
            th = 2 * math.pi * j / segs
            positions[at(i, j)] = (rho * math.cos(th), y, rho * math.sin(th))
            normals[at(i, j)] = (math.cos(phi) * math.cos(th), math.sin(phi), math.cos(phi) * math.sin(th))
    tris = []
    for i in range(rings):
        for j in range(segs):
            tris.append((at(i, j), at(i + 1, j + 1), at(i, j + 1)))
            tris.append((at(i, j), at(i + 1, j), at(i + 1, j + 1)))
    return positions, normals, tris


if __name__ == "__main__":
    for name, mesh, ax, ay, n, grid in [
        ("sphere240", sphere(), -20, 30, 8, 24),
        ("torus240", torus(), 60, 20, 24, 8),
    ]:
        drawn, solid, plain = count(*mesh, math.radians(ax), math.radians(ay), n, grid)
        print(f"{name}: {drawn} drawn, {solid} one colour, {plain} with no specular term "
              f"anywhere (an exact proof's plain pieces), {drawn - solid - plain} with one")
