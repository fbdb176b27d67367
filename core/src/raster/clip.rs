//! Polygon clipping in view space (Sutherland-Hodgman): the near plane for perspective, and
//! the guard band that keeps projected coordinates inside the rasterizer's proven range.
//!
//! Each vertex carries its weights on the source triangle's three corners; every attribute
//! of a new vertex (position, normal, Gouraud shade) is read off those weights, so it is
//! interpolated linearly along the cut edge, as the contract asks. An intersection is always
//! computed from the inside endpoint toward the outside one, so two triangles that share a
//! cut edge get the same new vertex, bit for bit, and stay watertight.

use crate::fixed_point::UNIT_ONE;
use crate::math::map3;
use crate::raster::plane::area2;
use crate::vertex::{plane_side, Plane, ViewPos, ViewVertex};

/// A polygon vertex during clipping.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ClipVertex {
    pub pos: ViewPos,
    /// Weights on the source corners, Q2.30.
    pub w: [i32; 3],
}

/// At most 3 corners plus one per plane.
pub(crate) const MAX_POLY: usize = 8;

/// A clipped polygon.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Polygon {
    pub v: [ClipVertex; MAX_POLY],
    pub n: usize,
}

/// A clipped polygon's corners on screen: position in 1/256 px and depth code.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Corners {
    pub sx: [i32; MAX_POLY],
    pub sy: [i32; MAX_POLY],
    pub sd: [u32; MAX_POLY],
}

impl Corners {
    /// All at the origin.
    pub const EMPTY: Corners = Corners {
        sx: [0; MAX_POLY],
        sy: [0; MAX_POLY],
        sd: [0; MAX_POLY],
    };

    /// The corners of piece `i` (from 1) of the polygon's fan from its first corner,
    /// `[0, i, i + 1]`, or `None` where its screen area is 0 (nothing to draw): both
    /// clippers' pieces (`crate::render`'s `draw_pieces`, [`ClipScratch::next_piece`]).
    #[inline(always)]
    pub(crate) fn fan_piece(&self, i: usize) -> Option<[usize; 3]> {
        let k = [0, i, i + 1];
        let (x, y) = (
            map3(k, |j| self.sx[j] as i64),
            map3(k, |j| self.sy[j] as i64),
        );
        (area2(x, y) != 0).then_some(k)
    }
}

/// The clipper's part of a [`crate::Scratch`]: the polygons of a triangle that reaches past
/// the guard band or the near plane, cut plane by plane between `poly` and `spare`, the
/// corners of `poly` projected, and the piece of its fan being drawn. 936 bytes on a 32-bit
/// target (two polygons of [`MAX_POLY`] corners, 328 bytes each, their screen corners, 96,
/// the piece's three corners, 144, their weights, 36, and the fan's next piece).
#[derive(Clone, Debug)]
pub(crate) struct ClipScratch {
    /// The clipped polygon.
    pub(crate) poly: Polygon,
    /// Its corners on screen.
    pub(crate) corners: Corners,
    /// The other polygon of each cut.
    pub(crate) spare: Polygon,
    /// The corners of the piece being drawn ([`ClipScratch::next_piece`]): view position,
    /// screen position and depth code.
    pub(crate) piece: [ViewVertex; 3],
    /// Their weights on the source corners ([`crate::shade::Drawn::w`]).
    pub(crate) w: [[i32; 3]; 3],
    /// The next piece [`ClipScratch::next_piece`] takes.
    pub(crate) next: usize,
}

impl ClipScratch {
    /// Empty.
    pub(crate) const EMPTY: ClipScratch = ClipScratch {
        poly: Polygon::EMPTY,
        corners: Corners::EMPTY,
        spare: Polygon::EMPTY,
        piece: [ViewVertex::ZERO; 3],
        w: [[0; 3]; 3],
        next: 0,
    };

    /// The next piece of the clipped polygon's fan (from its first corner, starting where
    /// [`Self::next`] is 0) into [`Self::piece`] and [`Self::w`], passing over the pieces
    /// whose screen area is 0; `false` when none is left. Out of line: inline, its copies
    /// took slots of the front end's frame, under every draw.
    #[inline(never)]
    pub(crate) fn next_piece(&mut self) -> bool {
        while self.next + 2 < self.poly.n {
            self.next += 1;
            let c = &self.corners;
            let Some(k) = c.fan_piece(self.next) else {
                continue;
            };
            for (n, &j) in k.iter().enumerate() {
                let v = &self.poly.v[j];
                self.piece[n] = ViewVertex::on_screen(v.pos, c.sx[j], c.sy[j], c.sd[j]);
                self.w[n] = v.w;
            }
            return true;
        }
        false
    }
}

impl Polygon {
    /// No corners.
    pub const EMPTY: Polygon = Polygon {
        v: [ClipVertex {
            pos: [0; 3],
            w: [0; 3],
        }; MAX_POLY],
        n: 0,
    };

    /// Makes this polygon the triangle `pos`, each corner weighing one on itself (in place:
    /// a polygon built and returned was one more 328-byte copy on the clipper's stack).
    pub fn set_triangle(&mut self, pos: [&ViewPos; 3]) {
        for (i, p) in pos.iter().enumerate() {
            self.v[i] = ClipVertex {
                pos: **p,
                w: [0; 3],
            };
            self.v[i].w[i] = UNIT_ONE;
        }
        self.n = 3;
    }
}

/// The point where the edge from `a` (inside, `ga >= 0`) to `b` (outside, `gb < 0`) meets
/// the plane, into `out` (in place: returned, it was a 40-byte temporary in the clipper's
/// frame).
fn intersect(a: &ClipVertex, ga: i128, b: &ClipVertex, gb: i128, out: &mut ClipVertex) {
    // t = ga / (ga - gb) in [0, 1), as Q.32; shift both sides down first so the Q.32
    // numerator stays inside an i128.
    let (mut ga, mut den) = (ga, ga - gb);
    while den >= 1 << 90 {
        ga >>= 1;
        den >>= 1;
    }
    let t = ratio(ga, den);
    let lerp = |x: i128, y: i128| x + (((y - x) * t) >> 32);
    for i in 0..3 {
        out.pos[i] = lerp(a.pos[i] as i128, b.pos[i] as i128) as i64;
        out.w[i] = lerp(a.w[i] as i128, b.w[i] as i128) as i32;
    }
}

/// `(ga << 32) / max(den, 1)` for `0 <= ga <= den < 2^90` (an edge's sides after
/// [`intersect`]'s shifts, which may make them equal), by 32 steps of long division: the
/// same quotient as the 128-bit division (both truncate a non-negative quotient), whose
/// inline code on Cortex-M0 took a 190-byte frame, the deepest of the clipper. (Clipped
/// edges are rare: the steps' few hundred instructions do not show in a frame.)
fn ratio(ga: i128, den: i128) -> i128 {
    let den = den.max(1);
    // The whole part (0 or 1), then the 32 fraction bits, with 0 <= r < den < 2^90 (so
    // `r << 1` fits).
    debug_assert!(0 <= ga && ga <= den && den < 1 << 90);
    let whole = (ga >= den) as i128;
    let (mut r, mut t) = (ga - whole * den, whole);
    for _ in 0..32 {
        r <<= 1;
        t <<= 1;
        if r >= den {
            r -= den;
            t |= 1;
        }
    }
    t
}

/// Clips `poly` to `plane` (keeps `plane . p >= 0`), starting from its first corner, into
/// `out` (written in place, not returned: see [`Polygon::set_triangle`]).
pub(crate) fn clip(poly: &Polygon, plane: &Plane, out: &mut Polygon) {
    // (A corner past `MAX_POLY` is dropped, as a guard: a convex polygon cut by one plane
    // gains at most one corner, and `MAX_POLY` has room for a triangle and one a plane.)
    out.n = 0;
    for i in 0..poly.n {
        let a = &poly.v[i];
        let b = &poly.v[(i + 1) % poly.n];
        let (ga, gb) = (plane_side(plane, &a.pos), plane_side(plane, &b.pos));
        if ga >= 0 {
            if out.n < MAX_POLY {
                out.v[out.n] = *a;
                out.n += 1;
            }
            if gb < 0 && out.n < MAX_POLY {
                intersect(a, ga, b, gb, &mut out.v[out.n]);
                out.n += 1;
            }
        } else if gb >= 0 && out.n < MAX_POLY {
            intersect(b, gb, a, ga, &mut out.v[out.n]);
            out.n += 1;
        }
    }
}

/// True when every corner is inside `plane`.
pub(crate) fn inside(poly: &Polygon, plane: &Plane) -> bool {
    poly.v[..poly.n]
        .iter()
        .all(|v| plane_side(plane, &v.pos) >= 0)
}

#[cfg(test)]
mod tests {
    use super::ratio;
    use crate::math::xorshift64;

    /// The long division gives the 128-bit division's quotient: at the ends of its domain
    /// (`ga` 0, `den - 1` and `den`; `den` 1 and `2^90 - 1`) and at 200 000 seeded pairs
    /// with `den` of every bit length up to 90.
    #[test]
    fn ratio_is_the_128_bit_quotient() {
        let check = |ga: i128, den: i128| {
            assert_eq!(ratio(ga, den), (ga << 32) / den.max(1), "ga {ga} den {den}");
        };
        let top = (1i128 << 90) - 1;
        for den in [1, 2, 3, 1 << 31, (1 << 32) + 1, 1 << 62, top - 1, top] {
            for ga in [0, den / 2, den - 1, den] {
                check(ga, den);
            }
        }
        let mut seed = 0x5eed_c11f_0000_0001_u64;
        for _ in 0..200_000 {
            let bits = 1 + (xorshift64(&mut seed) % 90) as u32;
            let wide = ((xorshift64(&mut seed) as i128) << 64) | xorshift64(&mut seed) as i128;
            let den = (wide & ((1i128 << bits) - 1)).max(1);
            let ga = (((xorshift64(&mut seed) as i128) << 64) | xorshift64(&mut seed) as i128)
                .rem_euclid(den + 1);
            check(ga, den);
        }
    }
}
