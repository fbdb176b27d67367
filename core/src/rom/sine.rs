//! Sine and cosine of a binary [`Angle`], for rotations and camera set-up.
//!
//! # Method
//!
//! [`SIN`]: a quarter wave, `sin(j pi/128)` for j in 0..=64 in Q1.30 (65 `u32`, 260 bytes).
//! The angle is folded into the first quadrant (exactly, with integer symmetry), the nearest
//! node `x0` is taken, and the offset `d` (at most pi/256 = 0.0123 rad) is corrected by the
//! Taylor series to the fourth order, with `cos x0` read from the same table:
//!
//! `sin(x0 + d) = S0 + d (C0 - d (S0/2 + d (C0 - d S0/4)/6))`, dropping `d^5/120 < 2^-36`.
//!
//! Linear interpolation of a 256-entry table (1 KB) would err by 4.7e-6 (2^-17.7); the
//! second-order correction of that table still leaves `d^3/6 = 2^-24.6`. A quarter of the
//! entries and the terms up to `d^4` leave only the roundings of the table and the result:
//! 0.99 LSB measured (stopping at `d^3` gave 1.87: the dropped `S0 d^4/24` is 1 LSB).
//!
//! Cost: 6 mull (two by constants); these are set-up functions, not per pixel.
//!
//! Exact by construction: `sin(0) = 0`, `sin(QUARTER) = 1.0`, `sin(-a) = -sin(a)`,
//! `cos(-a) = cos(a)`, `cos(a) = sin(a + QUARTER)`, `sin(a + HALF) = -sin(a)`.

use crate::fixed_point::{Angle, Unit};

use super::exact::{sin_q62, PI_Q62};

/// Segments of the quarter wave.
const SEGS: usize = 64;

/// `sin(j pi/128)` for j in 0..=64 in Q1.30, rounded (from a 2^-60 integer Taylor series);
/// `SIN[64] = 2^30` exactly. 260 bytes.
pub static SIN: [u32; SEGS + 1] = {
    let mut t = [0u32; SEGS + 1];
    let mut j = 0;
    while j <= SEGS {
        let x = PI_Q62 * j as u128 / (2 * SEGS as u128);
        t[j] = ((sin_q62(x) + (1 << 31)) >> 32) as u32;
        j += 1;
    }
    assert!(t[0] == 0 && t[SEGS] == 1 << 30);
    t
};

/// Bytes of this module's static tables.
pub const ROM_BYTES: usize = core::mem::size_of::<[u32; SEGS + 1]>();

/// Worst absolute error of [`sin`] and [`cos`] in Q2.30 LSB (2^-30): measured 0.986 over the
/// dense sweep of the unit test, so 2^-30 (the target was 2^-24).
pub const SIN_MAX_ERR: f64 = 1.0;

/// `pi/2^31` radians per angle unit, times 2^(37 + 24): the offset in radians in Q.37 is
/// `(u * K) >> 24`. `round(pi 2^30)` < 2^32.
const K: i64 = ((PI_Q62 + (1 << 31)) >> 32) as i64;
/// The same divided by 6, for the cubic term.
const K6: i64 = ((PI_Q62 / 6 + (1 << 31)) >> 32) as i64;

/// Rounds `a * b / 2^37`; callers show the product fits an i64.
#[inline(always)]
const fn mul37(a: i64, b: i64) -> i64 {
    (a * b + (1 << 36)) >> 37
}

/// sin of a binary angle as raw Q2.30 bits, in [-2^30, 2^30].
const fn sin_bits(a: u32) -> i32 {
    let quadrant = a >> 30;
    let mut p = a & ((1 << 30) - 1);
    if quadrant & 1 == 1 {
        p = (1 << 30) - p; // sin(pi - x) = sin(x): p in [0, 2^30]
    }
    // Nearest node (segments of 2^24 angle units) and the offset from it, |u| <= 2^23.
    let j = ((p + (1 << 23)) >> 24) as usize; // 0..=64
    let u = p as i64 - ((j as i64) << 24);
    let s0 = SIN[j] as i64;
    let c0 = SIN[SEGS - j] as i64;
    // |u| * K < 2^23 * 2^31.7: fits. |d| <= pi/256 < 2^-6.3, so d < 2^30.7 in Q.37.
    let d = (u * K + (1 << 23)) >> 24;
    let d6 = (u * K6 + (1 << 23)) >> 24;
    // Horner; every factor is below 2^31 and every d below 2^30.7: products below 2^62.
    let inner = (s0 >> 1) + mul37(d6, c0 - (mul37(d, s0) >> 2));
    let mid = c0 - mul37(d, inner);
    let mut v = s0 + mul37(d, mid);
    // The series may overshoot 1.0 by a rounding next to the top; the bottom is exact.
    if v > 1 << 30 {
        v = 1 << 30;
    }
    if v < 0 {
        v = 0;
    }
    if quadrant >= 2 {
        -(v as i32)
    } else {
        v as i32
    }
}

/// `sin(a)`, exact at the multiples of a quarter turn, error at most [`SIN_MAX_ERR`] LSB.
pub const fn sin(a: Angle) -> Unit {
    Unit::from_bits(sin_bits(a.0))
}

/// `cos(a) = sin(a + QUARTER)`, error at most [`SIN_MAX_ERR`] LSB.
pub const fn cos(a: Angle) -> Unit {
    Unit::from_bits(sin_bits(a.0.wrapping_add(1 << 30)))
}

#[cfg(test)]
mod tests {
    #![allow(clippy::float_arithmetic, reason = "f64 is the reference")]
    use super::*;

    const TURN: f64 = 4294967296.0;
    const Q30: f64 = 1073741824.0;

    fn err(a: u32) -> f64 {
        let x = a as f64 / TURN * core::f64::consts::TAU;
        let s = (sin(Angle(a)).to_bits() as f64 - x.sin() * Q30).abs();
        let c = (cos(Angle(a)).to_bits() as f64 - x.cos() * Q30).abs();
        s.max(c)
    }

    #[test]
    fn dense_sweep_of_the_turn() {
        // 2^24 angles over the whole turn (every 256th, offset so they fall between nodes),
        // and every angle around each node and each segment midpoint of the first quadrant.
        let mut worst = 0.0f64;
        for i in 0..1u32 << 24 {
            worst = worst.max(err((i << 8) | (i.wrapping_mul(0x9E37) & 0xFF)));
        }
        for j in 0..=64u32 {
            for k in 0..64u32 {
                for base in [j << 24, (j << 24) + (1 << 23)] {
                    worst = worst.max(err(base.wrapping_add(k)));
                    worst = worst.max(err(base.wrapping_sub(k)));
                }
            }
        }
        assert!(worst <= SIN_MAX_ERR, "{worst}");
        assert!(worst > SIN_MAX_ERR - 0.2, "bound is tight: {worst}");
    }

    #[test]
    fn monotone_over_the_first_quadrant() {
        // At a stride of 2^10 units the true sine rises by at least 0.35 LSB near the top
        // (where it is flattest) and by far more elsewhere; it may stay equal but never fall
        // by more than the roundings (1 LSB) at that stride, and it never falls at 2^14.
        let mut prev = 0;
        for i in 0..=1u32 << 20 {
            let s = sin_bits(i << 10);
            assert!(s + 1 >= prev, "at {i}");
            prev = s;
        }
        let mut prev = 0;
        for i in 0..=1u32 << 16 {
            let s = sin_bits(i << 14);
            assert!(s >= prev, "at {i}");
            prev = s;
        }
    }

    #[test]
    fn exact_points_and_symmetry() {
        assert_eq!(sin(Angle::ZERO).to_bits(), 0);
        assert_eq!(sin(Angle::QUARTER).to_bits(), 1 << 30);
        assert_eq!(cos(Angle::ZERO).to_bits(), 1 << 30);
        assert_eq!(sin(Angle(1 << 31)).to_bits(), 0);
        assert_eq!(sin(Angle(3 << 30)).to_bits(), -(1 << 30));
        assert_eq!(cos(Angle::QUARTER).to_bits(), 0);
        let mut a: u32 = 12345;
        for _ in 0..100_000 {
            let neg = Angle(a.wrapping_neg());
            assert_eq!(sin(neg), -sin(Angle(a)));
            assert_eq!(cos(neg), cos(Angle(a)));
            assert_eq!(sin(Angle(a.wrapping_add(1 << 31))), -sin(Angle(a)));
            a = a.wrapping_mul(0x2C9277B5).wrapping_add(0xAC564B05);
        }
    }
}
