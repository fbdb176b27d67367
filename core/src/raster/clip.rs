//! Polygon clipping in view space (Sutherland-Hodgman): the near plane for perspective, and
//! the guard band that keeps projected coordinates inside the rasterizer's proven range.
//!
//! Each vertex carries its weights on the source triangle's three corners; every attribute
//! of a new vertex (position, normal, Gouraud shade) is read off those weights, so it is
//! interpolated linearly along the cut edge, as the contract asks. An intersection is always
//! computed from the inside endpoint toward the outside one, so two triangles that share a
//! cut edge get the same new vertex, bit for bit, and stay watertight.

use crate::fixed_point::UNIT_ONE;
use crate::vertex::{plane_side, Plane, ViewPos};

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
    pub fn set_triangle(&mut self, pos: [ViewPos; 3]) {
        for (i, p) in pos.iter().enumerate() {
            self.v[i] = ClipVertex { pos: *p, w: [0; 3] };
            self.v[i].w[i] = UNIT_ONE;
        }
        self.n = 3;
    }
}

/// The point where the edge from `a` (inside, `ga >= 0`) to `b` (outside, `gb < 0`) meets
/// the plane.
fn intersect(a: &ClipVertex, ga: i128, b: &ClipVertex, gb: i128) -> ClipVertex {
    // t = ga / (ga - gb) in [0, 1), as Q.32; shift both sides down first so the Q.32
    // numerator stays inside an i128.
    let (mut ga, mut den) = (ga, ga - gb);
    while den >= 1 << 90 {
        ga >>= 1;
        den >>= 1;
    }
    let t = (ga << 32) / den.max(1);
    let lerp = |x: i128, y: i128| x + (((y - x) * t) >> 32);
    ClipVertex {
        pos: core::array::from_fn(|i| lerp(a.pos[i] as i128, b.pos[i] as i128) as i64),
        w: core::array::from_fn(|i| lerp(a.w[i] as i128, b.w[i] as i128) as i32),
    }
}

/// Clips `poly` to `plane` (keeps `plane . p >= 0`), starting from its first corner, into
/// `out` (written in place, not returned: see [`Polygon::set_triangle`]).
pub(crate) fn clip(poly: &Polygon, plane: &Plane, out: &mut Polygon) {
    out.n = 0;
    let mut push = |v: ClipVertex| {
        if out.n < MAX_POLY {
            out.v[out.n] = v;
            out.n += 1;
        }
    };
    for i in 0..poly.n {
        let a = &poly.v[i];
        let b = &poly.v[(i + 1) % poly.n];
        let (ga, gb) = (plane_side(plane, &a.pos), plane_side(plane, &b.pos));
        if ga >= 0 {
            push(*a);
            if gb < 0 {
                push(intersect(a, ga, b, gb));
            }
        } else if gb >= 0 {
            push(intersect(b, gb, a, ga));
        }
    }
}

/// True when every corner is inside `plane`.
pub(crate) fn inside(poly: &Polygon, plane: &Plane) -> bool {
    poly.v[..poly.n]
        .iter()
        .all(|v| plane_side(plane, &v.pos) >= 0)
}
