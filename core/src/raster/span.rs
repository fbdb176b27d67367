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
    let dot = |x: &[i64; 3], y: &[i64; 3]| -> i128 {
        crate::math::mul_wide(x[0], y[0])
            + crate::math::mul_wide(x[1], y[1])
            + crate::math::mul_wide(x[2], y[2])
    };
    let round = |v: i128, s: u32| -> i64 {
        let r = if s == 0 {
            v
        } else {
            (v + (1i128 << (s - 1))) >> s
        };
        r.clamp(i64::MIN as i128, i64::MAX as i128) as i64
    };
    let q0 = round(dot(a0, b0), shift);
    // Cross terms carry G extra bits, the square term 2G.
    let cross = ((dot(a0, db) + dot(da, b0)) << G) + dot(da, db);
    let d1 = round(cross, shift + 2 * G);
    let d2 = round(2 * dot(da, db), shift + 2 * G);
    Quadratic::new(q0, d1, d2)
}

/// The forward differences of `|a(k)|^2` for `a(k) = a0 + k da` ([`dot_differences`] of a
/// vector with itself), split by what changes when: `da` is a triangle's per-pixel step, the
/// same on every span, so its square and the second difference are worked out once per
/// triangle, and a span's start costs three squares and three `a0 . da` products in 64 bits.
/// The results are exactly [`dot_differences`]'s.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct SquareSteps {
    da: [i64; 3],
    /// `floor(da . da / 2^G) + 2^(G - 1)`: the first difference's square term and its
    /// rounding, brought to the cross term's scale once per triangle (see [`Self::at`]).
    dd_round: i128,
    d2: i64,
}

impl SquareSteps {
    /// For the step `da` (raw bits with `G` extra fraction bits, each within
    /// `+-2^(32 + G)`: the shaders' `NORMAL_STEP_LIMIT`).
    pub fn new(da: [i64; 3]) -> SquareSteps {
        use super::plane::G;
        debug_assert!(da.iter().all(|d| d.unsigned_abs() <= 1 << (32 + G)));
        let dd: i128 = da.iter().map(|&d| crate::math::mul_wide(d, d)).sum();
        SquareSteps {
            da,
            dd_round: (dd >> G) + (1 << (G - 1)),
            d2: round_clamp(2 * dd, 2 * G),
        }
    }

    /// The stepper from `a0` (components within `+-2^31`) for a run of `n` pixels: for one
    /// pixel, which is never stepped, only its value (the first difference's three 31 x
    /// 64-bit products are two thirds of the cost, and a dense mesh has many one-pixel runs).
    #[inline]
    pub fn at(&self, a0: &[i64; 3], n: u32) -> Quadratic<i64> {
        use super::plane::G;
        // Each square is at most 2^62 (|c| <= 2^31): the sum of three fits a `u64`.
        let q0: u64 = a0
            .iter()
            .map(|&c| {
                let m = c.unsigned_abs().min(1 << 31) as u32;
                crate::math::mul_u32(m, m)
            })
            .sum();
        let q0 = q0.min(i64::MAX as u64) as i64;
        if n < 2 {
            return Quadratic::new(q0, 0, 0);
        }
        // (Splitting `da` at 2^30 so that both halves' sums fit an `i64` was tried: the same
        // six 32 x 32-bit products, and 15 instructions a span slower on Cortex-M0.)
        let ad: i128 = (0..3)
            .map(|i| crate::math::mul_31_64(a0[i], self.da[i]))
            .sum();
        // dot_differences' d1 is round((2 ad 2^G + dd) / 2^(2G)). With dd = 2^G H + L,
        // 0 <= L < 2^G, the numerator plus the rounding half is 2^G (2 ad + H + 2^(G - 1)) + L,
        // and L cannot carry into the quotient: d1 = floor((2 ad + dd_round) / 2^G). One
        // shift of the 128-bit sum instead of a shift, an add and a shift.
        let d1 = ((2 * ad + self.dd_round) >> G).clamp(i64::MIN as i128, i64::MAX as i128);
        Quadratic::new(q0, d1 as i64, self.d2)
    }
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
            let got = SquareSteps::new(da).at(&a0, 2);
            let got = (got.v, got.d1, got.d2);
            assert_eq!(got, (want.v, want.d1, want.d2), "{a0:?} {da:?}");
            assert_eq!(SquareSteps::new(da).at(&a0, 1).v, want.v, "{a0:?} {da:?}");
        };
        let lim = 1i64 << (32 + G);
        for _ in 0..200_000 {
            let a0 = [next(32), next(32), next(32)];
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
            check([s << 31, -(s << 31), s << 31], [lim, s * lim, -lim]);
        }
    }
}
