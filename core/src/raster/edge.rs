//! Edge walking: the exact first covered pixel of every scan line, with integer steps.
//!
//! For an edge from `A` to `B` (going down, `yA < yB`, in 1/256 px) and the scan line whose
//! pixel centres lie at `Yc`, the edge crosses at `X = xA + (Yc - yA)(xB - xA)/(yB - yA)`.
//! A centre `i + 1/2` is right of a left edge (covered, ties included: the top-left rule)
//! when `256 i + 128 >= X`, and left of a right edge (covered, ties excluded) when
//! `256 i + 128 < X`; both give the same boundary, `ceil((X - 128) / 256)`. The edge keeps
//! that ceiling as an integer quotient and remainder of one exact rational (Bresenham), so
//! two triangles sharing an edge compute the same boundary on every line: no cracks, no
//! double writes.

use crate::math::mul_wide;

/// An edge being walked down the screen.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Edge {
    /// `ceil(N / D)` for the current line: the first pixel right of (or on) the edge.
    pub x: i64,
    /// `x * D - N`, in [0, D).
    rem: i64,
    /// The denominator `256 (yB - yA)`.
    den: i64,
    /// Per line: `x += qs`, `rem += rs`, then one correction.
    qs: i64,
    rs: i64,
}

/// `(ceil(n / d), ceil(n / d) d - n)` for `d > 0`. Within the guard band `|n| < 2^50` and
/// `d < 2^34` (coordinates below 2^24 in 1/256 px), so one 64-bit division does it: a
/// 128-bit one is a long library call on Cortex-M, and this runs three times per triangle.
fn ceil_div(n: i128, d: i128) -> (i64, i64) {
    const LIMIT: u128 = 1 << 62;
    if n.unsigned_abs() < LIMIT && d.unsigned_abs() < LIMIT {
        // |q d| <= |n| + d < 2^63: nothing below overflows.
        let (n, d) = (n as i64, d as i64);
        let (q, r) = (n.div_euclid(d), n.rem_euclid(d));
        let q = q + (r != 0) as i64;
        return (q, q * d - n);
    }
    let q = n.div_euclid(d) + if n.rem_euclid(d) != 0 { 1 } else { 0 };
    (q as i64, (q * d - n) as i64)
}

impl Edge {
    /// The edge from `a` to `b` (`a.1 < b.1`), positioned at scan line `line`.
    pub fn new(a: (i64, i64), b: (i64, i64), line: i64) -> Edge {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let den = 256 * dy as i128;
        let yc = line * 256 + 128;
        let n = mul_wide(a.0 - 128, dy) + mul_wide(yc - a.1, dx);
        let (x, rem) = ceil_div(n, den);
        // One line down adds 256 dx to N.
        let (qs, rs) = ceil_div(256 * dx as i128, den);
        Edge {
            x,
            rem,
            den: den as i64,
            qs,
            rs,
        }
    }

    /// Moves to the next scan line.
    #[inline]
    pub fn step(&mut self) {
        // rem' = x' D - N' = rem + rs with x' = x + qs; bring it back into [0, D).
        self.x += self.qs;
        self.rem += self.rs;
        if self.rem >= self.den {
            self.rem -= self.den;
            self.x -= 1;
        }
    }
}

/// `ceil((v - 128) / 256)`: the first pixel whose centre is at or past `v` (1/256 px).
#[inline]
pub(crate) fn first_centre_at_or_after(v: i64) -> i64 {
    (v - 128 + 255).div_euclid(256)
}
