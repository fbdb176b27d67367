//! Stage 3: rasterization. Coverage at pixel centres with the contract's top-left rule, decided
//! by exactly evaluated edge functions, and screen-space barycentrics.
//!
//! All positions are in pixels with y down. The edge function of the directed edge `a -> b`
//! at `p` is `E(a, b, p) = (b.x - a.x)(p.y - a.y) - (b.y - a.y)(p.x - a.x)`; a triangle's
//! signed area (doubled) is `E(v0, v1, v2)`. `E > 0` means clockwise as seen on the screen
//! (y down): that is how the contract names the winding of back faces, and front faces (OBJ
//! counter-clockwise seen from the front) have `E(v0, v1, v2) < 0`.
#![allow(clippy::float_arithmetic, reason = "the reference is f64 by design")]

use std::cmp::Ordering;

/// Half an ulp of 1: the unit roundoff of f64.
const HALF_EPS: f64 = f64::EPSILON / 2.0;
/// A bound, a little above Shewchuk's `(3 + 16 eps) eps`, on the relative error of the
/// floating-point edge function (differences, products and the final difference).
const ORIENT_BOUND: f64 = 4.0 * HALF_EPS;

/// `(s, e)` with `s + e == a + b` exactly (Knuth's two-sum).
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bv = s - a;
    let av = s - bv;
    (s, (a - av) + (b - bv))
}

/// `(p, e)` with `p + e == a * b` exactly (barring underflow), by a fused multiply-add.
fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

/// The exact sign of `E(a, b, p)` for the given f64 coordinates.
///
/// A floating-point evaluation with a forward error bound decides almost every case; when the
/// value is within the bound of zero, the six products of the expanded form are split exactly
/// into twelve doubles and summed as a nonoverlapping expansion (Shewchuk's grow-expansion),
/// whose largest component has the sign of the exact sum. Exact barring overflow and underflow
/// of the products, which screen coordinates never reach.
pub fn orient(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> Ordering {
    let left = (b[0] - a[0]) * (p[1] - a[1]);
    let right = (b[1] - a[1]) * (p[0] - a[0]);
    let det = left - right;
    let bound = ORIENT_BOUND * (left.abs() + right.abs());
    if det > bound {
        return Ordering::Greater;
    }
    if -det > bound {
        return Ordering::Less;
    }
    // E = bx*py - bx*ay - ax*py - by*px + by*ax + ay*px (the ax*ay terms cancel).
    let products = [
        two_prod(b[0], p[1]),
        two_prod(-b[0], a[1]),
        two_prod(-a[0], p[1]),
        two_prod(-b[1], p[0]),
        two_prod(b[1], a[0]),
        two_prod(a[1], p[0]),
    ];
    let mut expansion = [0.0f64; 13];
    let mut len = 0;
    for (hi, lo) in products {
        for term in [lo, hi] {
            // grow-expansion with zero elimination: the components stay nonoverlapping and in
            // increasing magnitude.
            let mut q = term;
            let mut kept = 0;
            for k in 0..len {
                let (s, e) = two_sum(q, expansion[k]);
                q = s;
                if e != 0.0 {
                    expansion[kept] = e;
                    kept += 1;
                }
            }
            expansion[kept] = q;
            len = kept + 1;
        }
    }
    let top = expansion[..len]
        .iter()
        .rev()
        .find(|&&x| x != 0.0)
        .copied()
        .unwrap_or(0.0);
    top.partial_cmp(&0.0).unwrap_or(Ordering::Equal)
}

/// The edge function `E(a, b, p)` in plain floating point (for interpolation, not coverage).
pub fn edge(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
}

/// The exact winding of a screen triangle: `Greater` is clockwise on the screen (a back face),
/// `Less` counter-clockwise (a front face), `Equal` degenerate (draws nothing).
pub fn winding(tri: &[[f64; 2]; 3]) -> Ordering {
    orient(tri[0], tri[1], tri[2])
}

/// Top-left rule for the directed edge `a -> b` of a triangle taken clockwise on screen
/// (interior where `E > 0`): a top edge is horizontal and goes right (the rest of the triangle
/// is below it); a left edge goes up the screen (the interior is to its right).
fn top_left(a: [f64; 2], b: [f64; 2]) -> bool {
    (a[1] == b[1] && b[0] > a[0]) || b[1] < a[1]
}

/// Whether the screen triangle covers point `p` (a pixel centre): `p` is strictly inside, or
/// on a top or left edge. Either winding; a degenerate triangle covers nothing. Two triangles
/// sharing an edge never both cover, and never both miss, a point on it.
pub fn covers(tri: &[[f64; 2]; 3], p: [f64; 2]) -> bool {
    let [v0, v1, v2] = match winding(tri) {
        Ordering::Equal => return false,
        Ordering::Greater => *tri,
        Ordering::Less => [tri[0], tri[2], tri[1]],
    };
    [(v0, v1), (v1, v2), (v2, v0)]
        .iter()
        .all(|&(a, b)| match orient(a, b, p) {
            Ordering::Greater => true,
            Ordering::Equal => top_left(a, b),
            Ordering::Less => false,
        })
}

/// Screen-space barycentric coordinates of `p` on `tri` (in `tri`'s vertex order), in floating
/// point: `b_k = E(opposite edge, p) / E(v0, v1, v2)`. A degenerate triangle gives
/// `(1/3, 1/3, 1/3)`.
pub fn barycentric(tri: &[[f64; 2]; 3], p: [f64; 2]) -> [f64; 3] {
    let area = edge(tri[0], tri[1], tri[2]);
    if area == 0.0 {
        return [1.0 / 3.0; 3];
    }
    [
        edge(tri[1], tri[2], p) / area,
        edge(tri[2], tri[0], p) / area,
        edge(tri[0], tri[1], p) / area,
    ]
}

/// The centre of pixel `(x, y)`.
pub fn pixel_centre(x: u32, y: u32) -> [f64; 2] {
    [f64::from(x) + 0.5, f64::from(y) + 0.5]
}

/// Calls `f(x, y)` for every pixel of a `width` x `height` image whose centre `tri` covers,
/// row by row, left to right.
pub fn for_each_covered(tri: &[[f64; 2]; 3], width: u32, height: u32, mut f: impl FnMut(u32, u32)) {
    if winding(tri) == Ordering::Equal {
        return;
    }
    // A pixel range one pixel wider than the bounding box each side; `covers` decides exactly.
    let range = |axis: usize, size: u32| -> Option<(u32, u32)> {
        let lo = tri.iter().map(|v| v[axis]).fold(f64::INFINITY, f64::min);
        let hi = tri
            .iter()
            .map(|v| v[axis])
            .fold(f64::NEG_INFINITY, f64::max);
        let lo = (lo.floor() - 1.0).max(0.0);
        let hi = (hi.ceil() + 1.0).min(f64::from(size) - 1.0);
        // `as` saturates; both ends are within 0..size here when lo <= hi.
        (lo <= hi).then_some((lo as u32, hi as u32))
    };
    let (Some((x0, x1)), Some((y0, y1))) = (range(0, width), range(1, height)) else {
        return;
    };
    for y in y0..=y1 {
        for x in x0..=x1 {
            if covers(tri, pixel_centre(x, y)) {
                f(x, y);
            }
        }
    }
}
