//! The span interpolator: one stepper, generic over what it carries.
//!
//! A span starts from the exact plane-equation value at its first pixel centre (see
//! [`super::plane`]); [`Linear`] then adds a constant per pixel, and [`Quadratic`] carries a
//! second-order forward difference, for quantities such as `N.N` that are exactly quadratic
//! along a scan line (two adds a pixel instead of three squares).

/// Something a stepper can carry: fixed-point bits, stepped by wrapping adds.
///
/// Wrapping, not saturating, on purpose (one add per word on Cortex-M, no overflow test):
/// - every value a shader reads is a value at a covered pixel: the plane through the
///   triangle's corner values there, plus the steps' drift (the start is exact, each
///   difference rounded by at most 1/2 LSB, over at most 4 096 pixels: below 2^12 LSB for a
///   [`Linear`], 2^23 for a [`Quadratic`]); each shader's values there are bounded far inside
///   the type (stated where the stepper is made), so no read value is ever a wrapped one, and
///   a saturating add would give the same bits;
/// - the one step taken past a span's last pixel may wrap, and is never read: the next span
///   starts from its own exact value.
pub(crate) trait Accum: Copy {
    fn step_add(self, other: Self) -> Self;
}
impl Accum for i32 {
    #[inline(always)]
    fn step_add(self, o: i32) -> i32 {
        self.wrapping_add(o)
    }
}
impl Accum for i64 {
    #[inline(always)]
    fn step_add(self, o: i64) -> i64 {
        self.wrapping_add(o)
    }
}

/// `v, v + d, v + 2d, ...`
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Linear<T> {
    pub v: T,
    pub d: T,
}

impl<T: Accum> Linear<T> {
    /// Starts at `v`, steps by `d`.
    #[inline(always)]
    pub fn new(v: T, d: T) -> Self {
        Linear { v, d }
    }
    /// Moves one pixel right.
    #[inline(always)]
    pub fn step(&mut self) {
        self.v = self.v.step_add(self.d);
    }
}

/// A quadratic `q(k)` by forward differences: `q`, `d1 = q(k+1) - q(k)`, `d2` constant.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Quadratic<T> {
    pub v: T,
    pub d1: T,
    pub d2: T,
}

impl<T: Accum> Quadratic<T> {
    /// `q(0) = v`, `q(1) - q(0) = d1`, second difference `d2`.
    #[inline(always)]
    pub fn new(v: T, d1: T, d2: T) -> Self {
        Quadratic { v, d1, d2 }
    }
    /// Moves one pixel right.
    #[inline(always)]
    pub fn step(&mut self) {
        self.v = self.v.step_add(self.d1);
        self.d1 = self.d1.step_add(self.d2);
    }
}

/// The forward differences of `a(k) . b(k)` where `a(k) = a0 + k da` and `b(k) = b0 + k db`
/// are linear 3-vectors: `q(0) = a0.b0`, `d1 = a0.db + da.b0 + da.db`, `d2 = 2 da.db`.
///
/// `a0`, `b0` are raw bits with `fa`, `fb` fraction bits, `da`, `db` the same with `G` more;
/// the result has `fa + fb - shift` fraction bits. Products are formed in `i128`, once per span.
pub(crate) fn dot_differences(
    a0: &[i64; 3],
    da: &[i64; 3],
    b0: &[i64; 3],
    db: &[i64; 3],
    shift: u32,
) -> Quadratic<i64> {
    use super::plane::G;
    // (Each dot product a call of its own, `dot3`: inline, their twelve 128-bit products
    // took this frame to 304 bytes on Cortex-M0, the deepest of a draw clipped to a
    // perspective camera's near plane, under the exact tier's span start.)
    let round = |v: i128, s: u32| -> i64 {
        let r = if s == 0 {
            v
        } else {
            (v + (1i128 << (s - 1))) >> s
        };
        r.clamp(i64::MIN as i128, i64::MAX as i128) as i64
    };
    let q0 = round(dot3(a0, b0), shift);
    // Cross terms carry G extra bits, the square term 2G.
    let dd = dot3(da, db);
    let cross = ((dot3(a0, db) + dot3(da, b0)) << G) + dd;
    let d1 = round(cross, shift + 2 * G);
    let d2 = round(2 * dd, shift + 2 * G);
    Quadratic::new(q0, d1, d2)
}

/// `x . y` in 128 bits, exact (each product below 2^126 in magnitude for the operands
/// [`dot_differences`] is given).
#[inline(never)]
fn dot3(x: &[i64; 3], y: &[i64; 3]) -> i128 {
    crate::math::mul_wide(x[0], y[0])
        + crate::math::mul_wide(x[1], y[1])
        + crate::math::mul_wide(x[2], y[2])
}

/// The forward differences of `|a(k)|^2` for `a(k) = a0 + k da` ([`dot_differences`] of a
/// vector with itself), split by what changes when: `da` is a triangle's per-pixel step, the
/// same on every span, so its square and the second difference are worked out once per
/// triangle, and a span's start costs three squares and three `a0 . da` products, all in
/// 32 x 32 -> 64-bit pieces and 64-bit words. The results are exactly [`dot_differences`]'s.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct SquareSteps {
    /// `da` in 32-bit words: `da_i = 2^32 hi_i + lo_i`, `lo_i` in `0..2^32` (`|hi_i| <=
    /// 2^G`, by the step's bound).
    hi: [i32; 3],
    lo: [u32; 3],
    /// `R = floor(da . da / 2^G) + 2^(G - 1)` (the first difference's square term and its
    /// rounding, brought to the cross term's scale once per triangle; see [`Self::at`]) in
    /// words: `R = 2^32 r_hi + r_lo`, `r_lo` in `0..2^32` (`R < 2^(2 (32 + G) + 2 - G)`, so
    /// `r_hi < 2^(G + 34)`).
    r_hi: i64,
    r_lo: u32,
    d2: i64,
}

impl SquareSteps {
    /// For the step `da` (raw bits with `G` extra fraction bits, each within
    /// `+-2^(32 + G)`: the shaders' `NORMAL_STEP_LIMIT`).
    pub fn new(da: [i64; 3]) -> SquareSteps {
        use super::plane::G;
        debug_assert!(da.iter().all(|d| d.unsigned_abs() <= 1 << (32 + G)));
        let dd: i128 = da.iter().map(|&d| crate::math::mul_wide(d, d)).sum();
        let r = (dd >> G) + (1 << (G - 1));
        SquareSteps {
            hi: da.map(|d| (d >> 32) as i32),
            lo: da.map(|d| d as u32),
            r_hi: (r >> 32) as i64,
            r_lo: r as u32,
            d2: round_clamp(2 * dd, 2 * G),
        }
    }

    /// The stepper from `a0` for a run of `n` pixels: for one pixel, which is never
    /// stepped, only its value (the first difference's products are two thirds of the cost,
    /// and a dense mesh has many one-pixel runs).
    #[inline]
    pub fn at(&self, a0: &[i32; 3], n: u32) -> Quadratic<i64> {
        use super::plane::G;
        use crate::math::{mul_i32, mul_i32_u32};
        // Each square is at most 2^62 (|c| <= 2^31): the sum of three fits a `u64`.
        let [q0, q1, q2] = crate::math::map3(*a0, |c| mul_i32(c, c) as u64);
        let q0 = q0 + q1 + q2;
        let q0 = q0.min(i64::MAX as u64) as i64;
        if n < 2 {
            return Quadratic::new(q0, 0, 0);
        }
        // a0 . da = 2^32 t + u, in words: each a_i hi_i is within 2^(31 + G), each a_i lo_i
        // within 2^63 (its high word, an `i32`, goes to t; its low word, unsigned, to u).
        // (Written out per component: a loop at opt-level "s", through the stack.)
        let term = |i: usize| {
            let p = mul_i32_u32(a0[i], self.lo[i]);
            (mul_i32(a0[i], self.hi[i]) + (p >> 32), p as u32 as u64)
        };
        let ((t0, u0), (t1, u1), (t2, u2)) = (term(0), term(1), term(2));
        let (t, u) = (t0 + t1 + t2, u0 + u1 + u2);
        // dot_differences' d1 is round((2 ad 2^G + dd) / 2^(2G)). With dd = 2^G H + L,
        // 0 <= L < 2^G, the numerator plus the rounding half is 2^G (2 ad + H + 2^(G - 1)) + L,
        // and L cannot carry into the quotient: d1 = floor((2 ad + R) / 2^G). In words,
        // 2 ad + R = 2^32 x + y with x = 2 t + r_hi (below 2^(G + 36)) and y = 2 u + r_lo (in
        // 0..7 * 2^32), and as 2^32 is a multiple of 2^G, d1 = 2^(32 - G) x + floor(y / 2^G).
        let x = 2 * t + self.r_hi;
        let y = ((2 * u + self.r_lo as u64) >> G) as i64;
        const WIDE: u32 = 32 - G;
        let d1 = if x.unsigned_abs() < 1 << (62 - WIDE) {
            (x << WIDE) + y
        } else {
            wide_first_difference(x, y, WIDE)
        };
        Quadratic::new(q0, d1, self.d2)
    }
}

/// [`SquareSteps::at`]'s first difference `2^wide x + y` where it is beyond any covered
/// pixel's (|N| <= 1): clamped exactly, as [`dot_differences`] does. Out of line and cold:
/// inlined, its 128-bit words were register pressure on every span's start.
#[cold]
#[inline(never)]
fn wide_first_difference(x: i64, y: i64, wide: u32) -> i64 {
    (((x as i128) << wide) + y as i128).clamp(i64::MIN as i128, i64::MAX as i128) as i64
}

/// `v / 2^s` rounded to nearest (halves up), clamped to `i64`: [`dot_differences`]'s rounding.
#[inline]
fn round_clamp(v: i128, s: u32) -> i64 {
    let r = if s == 0 {
        v
    } else {
        (v + (1i128 << (s - 1))) >> s
    };
    r.clamp(i64::MIN as i128, i64::MAX as i128) as i64
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `SquareSteps` gives exactly `dot_differences(a0, da, a0, da, 0)`: the span start the
    /// Phong shaders take from it must not differ from the general formula by a bit, for
    /// starts anywhere in `+-2^31` and steps up to the shaders' limit (2^(32 + G)).
    #[test]
    fn square_steps_are_dot_differences() {
        use super::super::plane::G;
        let mut x = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = |bits: u32| {
            let x = crate::math::xorshift64(&mut x);
            let b = (x >> 58) as u32 % bits + 1;
            ((x >> 3) as i64 % (1 << b)).clamp(-(1 << (bits - 1)), 1 << (bits - 1))
        };
        // The stepper against the general formula, for a run of two pixels (value and both
        // differences) and of one (the value alone: its steps are never read).
        let check = |a0: [i64; 3], da: [i64; 3]| {
            let want = dot_differences(&a0, &da, &a0, &da, 0);
            let a32 = a0.map(|c| c as i32);
            let got = SquareSteps::new(da).at(&a32, 2);
            let got = (got.v, got.d1, got.d2);
            assert_eq!(got, (want.v, want.d1, want.d2), "{a0:?} {da:?}");
            assert_eq!(SquareSteps::new(da).at(&a32, 1).v, want.v, "{a0:?} {da:?}");
        };
        let lim = 1i64 << (32 + G);
        for _ in 0..200_000 {
            let a0 =
                [next(32), next(32), next(32)].map(|c| c.clamp(i32::MIN as i64, i32::MAX as i64));
            let da = [next(33 + G), next(33 + G), next(33 + G)].map(|d| d.clamp(-lim, lim));
            check(a0, da);
        }
        // Rounding ties, where an off-by-one in the rounding shows: 2^23 in two components
        // makes da . da = 2^47, half of d1's LSB, and a0 moves the tie by whole LSB.
        let h = 1i64 << 23;
        for j in -8..=8 {
            for da in [
                [h, h, 0],
                [h, -h, 0],
                [0, h, -h],
                [h + 1, h, 0],
                [h, h - 1, 0],
            ] {
                check([j, -j, 3 * j], da);
            }
        }
        // The extremes: every component at its bound.
        for s in [-1i64, 1] {
            let (lo, hi) = (i32::MIN as i64, i32::MAX as i64);
            check(
                [lo, hi, lo].map(|c| (s * c).clamp(lo, hi)),
                [lim, s * lim, -lim],
            );
            check([hi, hi, hi], [s * lim, s * lim, s * lim]);
            check([lo, lo, lo], [s * lim, s * lim, s * lim]);
            // Around the first difference's 64-bit range (|x| = 2^54 in `at`'s words), where
            // `at` leaves its fast path.
            for e in [52, 53, 54, 55] {
                for d in [-1i64, 0, 1] {
                    let da = (1i64 << e) + d;
                    check([hi, hi, hi], [s * da, s * da, s * da]);
                    check([hi, lo, hi], [s * da, -s * da, 0]);
                    check([hi, 0, 0], [s * da, 0, 0]);
                    check([hi / 3, hi / 5, -hi / 7], [s * da, s * da / 3, -s * da]);
                }
            }
        }
    }
}
