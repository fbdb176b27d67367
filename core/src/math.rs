//! Small integer vector helpers shared by the per-frame and per-vertex stages.
//!
//! Nothing here runs per pixel. Products of two Q2.30 numbers are formed in `i64`; where a
//! sum of three such products could pass 2^63 the terms are bounded by construction (unit
//! vectors) or shifted first, as each function says.

use crate::fixed_point::{Unit, UnitVec, UNIT_ONE};
use crate::rom::rsqrt::rsqrt;

/// Raw Q2.30 bits of a unit vector.
pub(crate) type Raw3 = [i32; 3];

/// Raw bits of a [`UnitVec`].
pub(crate) fn raw(v: &UnitVec) -> Raw3 {
    [v[0].to_bits(), v[1].to_bits(), v[2].to_bits()]
}

/// A [`UnitVec`] from raw Q2.30 bits.
pub(crate) fn unit(v: Raw3) -> UnitVec {
    [
        Unit::from_bits(v[0]),
        Unit::from_bits(v[1]),
        Unit::from_bits(v[2]),
    ]
}

/// `a . b` of two Q2.30 vectors, in Q4.60. Each product is below 2^62 and, for vectors of
/// length at most 2 (every vector the core builds), so is the sum (Cauchy-Schwarz).
#[inline]
pub(crate) fn dot60(a: &Raw3, b: &Raw3) -> i64 {
    (a[0] as i64 * b[0] as i64) + (a[1] as i64 * b[1] as i64) + (a[2] as i64 * b[2] as i64)
}

/// `a . b` of two Q2.30 vectors, rounded to Q2.30.
#[inline]
pub(crate) fn dot30(a: &Raw3, b: &Raw3) -> i32 {
    round_shift(dot60(a, b), 30).clamp(i32::MIN as i64, i32::MAX as i64) as i32
}

/// `a * b`, exact, in 64-bit products where the operands allow: one when one operand is
/// below 2^31 and the other below 2^32 (the product is then below 2^63), two
/// ([`mul_31_64`]) when one is below 2^31, a 128-bit product otherwise. Nearly every product
/// of the set-up takes one of the first two: a 64 x 64 -> 128 product is a library call on
/// Cortex-M (`__multi3`). The test is two compares per operand: an earlier version counted
/// bit lengths, and `leading_zeros` is itself a library call on ARMv6-M (`__clzsi2`, 4.1 M of
/// a 28.7 M-instruction `sphere240` frame). (`checked_mul` is no help either: LLVM widens it
/// to a 128-bit product on targets without a 64-bit multiply.)
#[inline]
pub(crate) fn mul_wide(a: i64, b: i64) -> i128 {
    let (ua, ub) = (a.unsigned_abs(), b.unsigned_abs());
    if ua < 1 << 31 {
        if ub < 1 << 32 {
            return (a * b) as i128;
        }
        return mul_31_64(a, b);
    }
    if ub < 1 << 31 {
        if ua < 1 << 32 {
            return (a * b) as i128;
        }
        return mul_31_64(b, a);
    }
    a as i128 * b as i128
}

/// `a * b` for `|a| <= 2^31` and any `b`, exact, as two 32 x 32 -> 64 products (`b` split in
/// 32-bit halves: `|a * hi| <= 2^62`, `|a * lo| < 2^63`) instead of a 128-bit one.
#[inline]
pub(crate) fn mul_31_64(a: i64, b: i64) -> i128 {
    debug_assert!(a.unsigned_abs() <= 1 << 31);
    let (hi, lo) = (b >> 32, (b as u64 & 0xFFFF_FFFF) as i64);
    (((a * hi) as i128) << 32) + (a * lo) as i128
}

/// `x / 2^s`, rounded to nearest (halves up). `s` in 1..=62.
#[inline]
pub(crate) const fn round_shift(x: i64, s: u32) -> i64 {
    (x + (1 << (s - 1))) >> s
}

/// Cross product of two integer vectors whose components are below 2^31 in magnitude.
pub(crate) fn cross(a: [i64; 3], b: [i64; 3]) -> [i128; 3] {
    let m = |x: i64, y: i64| x as i128 * y as i128;
    [
        m(a[1], b[2]) - m(a[2], b[1]),
        m(a[2], b[0]) - m(a[0], b[2]),
        m(a[0], b[1]) - m(a[1], b[0]),
    ]
}

/// The direction of any integer vector as a unit vector in Q2.30; the zero vector stays zero.
///
/// The vector is first shifted (all components alike, so the direction is kept) until its
/// largest component lies in [2^30, 2^31); then `N.N` < 3 * 2^62 fits a `u64`, is brought by
/// an even shift into the reciprocal-square-root table's domain [1/2, 2), and one product per
/// component scales it. Relative error: the table's bound plus 2^-30 rounding.
pub fn normalize(v: [i128; 3]) -> UnitVec {
    let big = v.iter().map(|c| c.unsigned_abs()).max().unwrap_or(0);
    if big == 0 {
        return [Unit::ZERO; 3];
    }
    let bits = 128 - big.leading_zeros() as i32; // bit length of the largest component
    let shift = bits - 31; // bring it into [2^30, 2^31)
    let c: [i64; 3] = core::array::from_fn(|i| {
        if shift >= 0 {
            (v[i] >> shift) as i64
        } else {
            (v[i] << (-shift)) as i64
        }
    });
    // |x| < 2^31: each square fits an i64, their sum (< 3 * 2^62) a u64.
    let nn: u64 = c.iter().map(|&x| (x * x) as u64).sum();
    let (m, half) = normalise_shift(nn);
    let r = rsqrt(m) as i64;
    // c_i / sqrt(nn) = c_i * r * 2^-(15 + half) in Q2.30 (see `normalise_shift`).
    let s = (15 + half) as u32;
    unit(core::array::from_fn(|i| {
        round_shift(c[i] * r, s).clamp(-(2 * UNIT_ONE as i64), 2 * UNIT_ONE as i64 - 1) as i32
    }))
}

/// Splits `nn > 0` as `nn = m * 2^(2 * half)` with `m` raw Q2.30 bits in [1/2, 2), so, for
/// `r = rsqrt(m)` (raw Q2.30 bits), the Q2.30 bits of `x / sqrt(nn)` are `x * r * 2^-(15 + half)`.
#[inline]
pub(crate) fn normalise_shift(nn: u64) -> (u32, i32) {
    let bits = 64 - nn.leading_zeros() as i32;
    // m must have bit length 30 or 31: shift by an even amount t with bits - t in {30, 31}.
    let mut t = bits - 31;
    if t & 1 != 0 {
        t += 1;
    }
    let m = if t >= 0 { nn >> t } else { nn << (-t) } as u32;
    (m, t / 2)
}

/// A 3x3 matrix of Q2.30 entries, row-major.
pub(crate) type Mat3 = [[i32; 3]; 3];

/// `a * b` of two Q2.30 matrices whose rows and columns have length at most 1 (rotations).
pub(crate) fn mat_mul(a: &Mat3, b: &Mat3) -> Mat3 {
    core::array::from_fn(|i| {
        core::array::from_fn(|j| {
            let col = [b[0][j], b[1][j], b[2][j]];
            dot30(&a[i], &col)
        })
    })
}

/// `m * v` for a Q2.30 matrix of unit rows and a Q2.30 vector of length at most 2.
pub(crate) fn mat_vec(m: &Mat3, v: &Raw3) -> Raw3 {
    core::array::from_fn(|i| dot30(&m[i], v))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `mul_wide` and `mul_31_64` are exact for operands at every edge of their paths.
    #[test]
    fn wide_products_are_exact() {
        let edges: [i64; 14] = [
            0,
            1,
            -1,
            (1 << 31) - 1,
            1 << 31,
            -(1 << 31),
            (1 << 32) - 1,
            1 << 32,
            -(1 << 32),
            (1 << 47) + 12345,
            -(1 << 56) - 7,
            i64::MAX,
            i64::MIN,
            i64::MIN + 1,
        ];
        for &a in &edges {
            for &b in &edges {
                assert_eq!(mul_wide(a, b), a as i128 * b as i128, "{a} * {b}");
                if a.unsigned_abs() <= 1 << 31 {
                    assert_eq!(mul_31_64(a, b), a as i128 * b as i128, "{a} * {b}");
                }
            }
        }
    }
}
