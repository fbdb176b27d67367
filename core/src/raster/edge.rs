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

use crate::math::mul_31_32;
use core::num::NonZeroU32;

/// An edge being walked down the screen, in 32-bit words (one register each on Cortex-M0):
/// within the screen limit the denominator is below 2^32, and the crossing stays within the
/// edge's own extent (below 2^16 px) plus one step.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Edge {
    /// `ceil(N / D)` for the current line: the first pixel right of (or on) the edge.
    pub x: i32,
    /// `x * D - N`, in [0, D).
    rem: u32,
    /// Per line: `x += qs`, `rem += rs`, then one correction if `rem` reached `D`; tested
    /// before the add, as `rem >= D - rs` (`carry_at`), so the sum never leaves the word.
    qs: i32,
    rs: u32,
    carry_at: u32,
}

/// `(ceil(n / d), ceil(n / d) d - n)` for `d > 0`, by one division of the operands' own
/// size: an edge's operands almost always fit 32 bits (see [`Edge::new`]), and on Cortex-M0,
/// which has no divider, a 32-bit library division is several times shorter than a 64-bit
/// one. The remainder comes from the division, not from a product.
fn ceil_div(n: i64, d: i64) -> (i64, i64) {
    debug_assert!(d > 0);
    if let (Ok(n), Some(d)) = (
        i32::try_from(n),
        u32::try_from(d).ok().and_then(NonZeroU32::new),
    ) {
        let (q, r) = ceil_div32(n, d);
        return (q as i64, r as i64);
    }
    let (q, r) = (n.div_euclid(d), n.rem_euclid(d));
    // r in [0, d): the ceiling is one more unless the division is exact, and then
    // q d - n = d - r.
    if r == 0 {
        (q, 0)
    } else {
        (q + 1, d - r)
    }
}

/// [`ceil_div`] for 32-bit operands, by an unsigned division of the magnitude by a divisor
/// known to be non-zero: no signed-division fix-ups, no division-by-zero or overflow test
/// (the `i32` Euclidean division with them was about 45 instructions on Cortex-M4F). For
/// `n >= 0` the ceiling is the quotient, plus one with the remainder's complement when the
/// division is not exact; for `n < 0` it is `-floor(|n| / d)`, and `|n| mod d` the remainder.
#[inline]
fn ceil_div32(n: i32, d: NonZeroU32) -> (i32, u32) {
    let m = n.unsigned_abs();
    let (q, r) = (m / d, m % d);
    if n < 0 {
        // |n| / d is at most 2^31 (for d = 1): as an `i32` that is `i32::MIN`, which the
        // wrapping negation keeps, the exact value.
        ((q as i32).wrapping_neg(), r)
    } else if r == 0 {
        (q as i32, 0)
    } else {
        (q as i32 + 1, d.get() - r)
    }
}

impl Edge {
    /// The edge from `a` to `b` (`a.1 < b.1`), positioned at scan line `line`.
    pub fn new(a: (i64, i64), b: (i64, i64), line: i64) -> Edge {
        // Within the screen limit every coordinate difference is below 2^24 (1/256 px), so
        // `den` < 2^32, and `yc - a.1` below 2^25.
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let den = 256 * dy;
        let yc = line * 256 + 128;
        // N = (xA - 128) dy + (Yc - yA) dx, split as 256 ui dy + n2, with ui the whole pixels
        // of xA - 128 and uf its fraction: ceil(N / D) = ui + ceil(n2 / D), with the same
        // remainder. The edges start on the line just below a vertex (|Yc - yA| <= 256
        // except on a band's first line), so n2 is below 2^8 (|dx| + |dy|): 32 bits for any
        // edge shorter than 2^14 px. Both products are below 2^50: exact in an `i64`.
        let u = a.0 - 128;
        let (ui, uf) = (u >> 8, u & 0xFF);
        let n2 = mul_31_32(uf, dy) + mul_31_32(yc - a.1, dx);
        let (q, rem) = ceil_div(n2, den);
        // One line down adds 256 dx to N: ceil(256 dx / 256 dy) = ceil(dx / dy), and the
        // remainder scales by 256.
        let (qs, r) = ceil_div(dx, dy);
        // den < 2^32, both remainders below it; |qs| <= |dx| < 2^24; x is within the edge's
        // x extent (the line is within its y extent).
        Edge {
            x: (ui + q) as i32,
            rem: rem as u32,
            qs: qs as i32,
            rs: (256 * r) as u32,
            carry_at: (den - 256 * r) as u32,
        }
    }

    /// Moves to the next scan line.
    #[inline]
    pub fn step(&mut self) {
        // rem' = x' D - N' = rem + rs with x' = x + qs; brought back into [0, D) by one
        // subtraction of D (and x' one less) when rem + rs >= D.
        if self.rem >= self.carry_at {
            self.rem -= self.carry_at;
            self.x += self.qs - 1;
        } else {
            self.rem += self.rs;
            self.x += self.qs;
        }
    }
}

/// `ceil((v - 128) / 256)`: the first pixel whose centre is at or past `v` (1/256 px).
#[inline]
pub(crate) fn first_centre_at_or_after(v: i64) -> i64 {
    (v - 128 + 255).div_euclid(256)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The division of either size is the exact ceiling and its remainder, at the ends of
    /// the 32-bit ranges (where the short path's casts and negation could go wrong) and on
    /// random operands.
    #[test]
    fn ceil_div_is_the_ceiling() {
        let check = |n: i64, d: i64| {
            let (q, r) = ceil_div(n, d);
            let (n1, d1) = (n as i128, d as i128);
            let want = n1.div_euclid(d1) + (n1.rem_euclid(d1) != 0) as i128;
            assert_eq!((q as i128, r as i128), (want, want * d1 - n1), "{n} / {d}");
        };
        let ns = [
            i32::MIN as i64,
            i32::MIN as i64 + 1,
            -1,
            0,
            1,
            i32::MAX as i64,
        ];
        let ds = [1, 2, 3, 255, 256, i32::MAX as i64, 1 << 31, u32::MAX as i64];
        for &n in ns.iter().chain(&[i32::MIN as i64 - 1, i32::MAX as i64 + 1]) {
            for &d in ds.iter().chain(&[u32::MAX as i64 + 1]) {
                check(n, d);
            }
        }
        let mut x = 0x2545_f491_4f6c_dd1d_u64;
        for _ in 0..200_000 {
            let (a, b) = (
                crate::math::xorshift64(&mut x),
                crate::math::xorshift64(&mut x),
            );
            let n = (a as i64) >> (a % 64);
            let d = ((b >> 1) >> (b % 63)).max(1) as i64;
            check(n, d);
        }
    }

    /// The split numerator and the two-size division give exactly the 128-bit quotient and
    /// remainder of the edge equation, on edges of every size up to the screen limit and on
    /// every line from the top vertex down (a band's first line included).
    #[test]
    fn edge_start_is_the_exact_ceiling() {
        let mut x = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = |lim: i64| {
            let x = crate::math::xorshift64(&mut x);
            let bits = (x >> 58) as u32 % 24 + 1;
            ((x >> 8) as i64 % (1 << bits)).clamp(-lim, lim)
        };
        let lim = 1i64 << 23;
        for _ in 0..200_000 {
            let a = (next(lim), next(lim));
            let b = (next(lim), next(lim));
            if a.1 >= b.1 {
                continue;
            }
            let first = first_centre_at_or_after(a.1);
            let line = first + next(64).abs();
            let e = Edge::new(a, b, line);
            let (dx, dy) = ((b.0 - a.0) as i128, (b.1 - a.1) as i128);
            let den = 256 * dy;
            let n = (a.0 as i128 - 128) * dy + (line as i128 * 256 + 128 - a.1 as i128) * dx;
            let want = n.div_euclid(den) + (n.rem_euclid(den) != 0) as i128;
            assert_eq!(e.x as i128, want, "{a:?} {b:?} line {line}");
            assert_eq!(e.rem as i128, want * den - n, "{a:?} {b:?} line {line}");
            let qs = (256 * dx).div_euclid(den) + ((256 * dx).rem_euclid(den) != 0) as i128;
            assert_eq!((e.qs as i128, e.rs as i128), (qs, qs * den - 256 * dx));
            // And down the edge (a few lines past its end too: the walk's last step), each
            // line's crossing is the ceiling on that line.
            let mut e = e;
            for k in 1..6i128 {
                e.step();
                let n = n + k * 256 * dx;
                let want = n.div_euclid(den) + (n.rem_euclid(den) != 0) as i128;
                assert_eq!(e.x as i128, want, "{a:?} {b:?} line {line} + {k}");
                assert_eq!(
                    e.rem as i128,
                    want * den - n,
                    "{a:?} {b:?} line {line} + {k}"
                );
            }
        }
    }
}
