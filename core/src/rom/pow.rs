//! The specular power `x^n` (Phong's `cos^n s`), n in 1..=1024.
//!
//! Two tiers, chosen once per material:
//!
//! 1. [`pow_unit`] (the 32-bit path): `x^n = 2^(-n * (-log2 x))` with one shared ROM for every
//!    exponent: [`LOG2`] (512 segments) and [`EXP2`] (128 segments), both `u32` nodes with
//!    linear interpolation, 2568 bytes. 2 mul + 2 mull per call whatever `n` is; repeated
//!    squaring is exact too but costs `log2 n + popcount n - 1` mull (up to 14 for n <= 256,
//!    19 for n = 1023) and a data-dependent loop.
//! 2. [`PowTable`] (the 16-bit path): a per-material table of 129 `u16` built by `pow_unit`,
//!    over the only part of [0, 1] where `x^n` shows (`x^256` lives in [0.96, 1]); 272 bytes
//!    of RAM (or flash, if built in a `static`), 2 mul per call, every product below 2^31.
//!
//! # Accuracy (measured, against f64 with x exact in the input format, in 8-bit LSB)
//!
//! | n | [`pow_unit`] | [`PowTable::eval`] |
//! |---|---|---|
//! | 1..=16 | [`POW_MAX_ERR_8BIT_N16`] | [`POW_TABLE_MAX_ERR_8BIT`] (all n) |
//! | 17..=256 | [`POW_MAX_ERR_8BIT_N256`] | |
//! | 257..=1024 | [`POW_MAX_ERR_8BIT_N1024`] | |
//!
//! `pow_unit`'s error is `n ln 2` times the absolute error of its log2 (`2^-23.5` at the top
//! of the octave, where `x^n` is large) plus the exp2 table's `2^-19` relative: it grows
//! linearly with `n` beyond about 32. numerics.md's 512/64-entry design (chord nodes, 24-bit
//! entries) reaches 0.012 at n = 256; minimax nodes of 31 bits and 128 exp2 segments reach a
//! third of that. Within the
//! pipeline, the input's own resolution takes over: a rounding of `x` by `eps` moves `x^n` by
//! `n eps`, so beyond n = 256 an `x` rounded to Q1.15 (`eps = 2^-16`) costs 1 LSB or more by
//! itself, whatever the table; Q2.30 inputs keep that at `2^-21` even for n = 1024.

use super::exact::{exp2_frac, log2_int};

/// Segments of [`LOG2`] over [1, 2).
const LOG_SEGS: usize = 512;
/// Index bits of [`EXP2`]: 128 segments over [0, 1).
const EXP_BITS: u32 = 7;
const EXP_SEGS: usize = 1 << EXP_BITS;

/// `log2(1 + j/512)` for j in 0..=512, Q1.31, each node raised by half the chord deviation of
/// the segments beside it (log2 is concave: the chord lies below). Interpolation error below
/// `2^-21.5` absolute (at 1) and `2^-23.5` near 2 (where `x` is near 1). 2052 bytes.
pub static LOG2: [u32; LOG_SEGS + 1] = build_log2();

/// `2^(-i/128)` for i in 0..=128, Q1.31, each node lowered by half the chord deviation
/// (`2^-f` is convex; its relative curvature is constant, so the offset is a fixed fraction):
/// relative error below `2^-19`. `EXP2[0] = 2 * EXP2[128]` exactly, so the result is
/// monotone across whole powers of two. 516 bytes (64 segments would save 256 bytes and add
/// 0.0014 8-bit LSB to every exponent's error).
pub static EXP2: [u32; EXP_SEGS + 1] = build_exp2();

/// Bytes of this module's static tables.
pub const ROM_BYTES: usize =
    core::mem::size_of::<[u32; LOG_SEGS + 1]>() + core::mem::size_of::<[u32; EXP_SEGS + 1]>();

/// Worst error of [`pow_unit`] for n in 1..=16, in 8-bit LSB (`1/255`).
pub const POW_MAX_ERR_8BIT_N16: f64 = 0.0007;
/// Worst error of [`pow_unit`] for n in 17..=256, in 8-bit LSB.
pub const POW_MAX_ERR_8BIT_N256: f64 = 0.0045;
/// Worst error of [`pow_unit`] for n in 257..=1024, in 8-bit LSB.
pub const POW_MAX_ERR_8BIT_N1024: f64 = 0.0165;
/// Worst error of [`pow_unit`] for any n, in its own Q2.30 LSB (`POW_MAX_ERR_8BIT_N1024 *
/// 2^30 / 255`, about 2^-14 absolute).
pub const POW_MAX_ERR: f64 = 69_500.0;
/// Worst error of [`PowTable::eval`] for any n in 1..=1024, in 8-bit LSB.
pub const POW_TABLE_MAX_ERR_8BIT: f64 = 0.095;
/// The same in its own Q1.15 LSB (measured 12.17, at n = 668).
pub const POW_TABLE_MAX_ERR: f64 = 12.2;

const fn build_log2() -> [u32; LOG_SEGS + 1] {
    // log2((512 + j) / 512) in Q.64, and at the midpoints (1024 + 2j + 1) / 1024.
    const fn at(j: usize) -> i128 {
        log2_int(512 + j as u64) - (9 << 64)
    }
    let mut dev = [0i128; LOG_SEGS];
    let mut j = 0;
    while j < LOG_SEGS {
        let mid = log2_int(1024 + 2 * j as u64 + 1) - (10 << 64);
        dev[j] = mid - (at(j) + at(j + 1)) / 2;
        j += 1;
    }
    let mut t = [0u32; LOG_SEGS + 1];
    let mut j = 0;
    while j <= LOG_SEGS {
        let off = if j == 0 {
            dev[0] / 2
        } else if j == LOG_SEGS {
            dev[LOG_SEGS - 1] / 2
        } else {
            (dev[j - 1] + dev[j]) / 4
        };
        t[j] = ((at(j) + off + (1 << 32)) >> 33) as u32;
        j += 1;
    }
    // The octave step in `neg_log2` stays monotone only if the top node's offset is the
    // smaller one (it is: the curvature is 4 times smaller at 2 than at 1).
    assert!(t[LOG_SEGS] - (1 << 31) <= t[0]);
    t
}

const fn build_exp2() -> [u32; EXP_SEGS + 1] {
    // 2^(-i/128) in Q1.63 as 2^((128 - i)/128) / 2.
    const fn at(i: usize) -> u128 {
        if i == 0 {
            1 << 63
        } else {
            (exp2_frac(((EXP_SEGS - i) as u64) << (64 - EXP_BITS)) >> 1) as u128
        }
    }
    let mid = (exp2_frac(((2 * EXP_SEGS - 1) as u64) << (63 - EXP_BITS)) >> 1) as u128;
    let dev = (at(0) + at(1)) / 2 - mid; // about 2^-17.1 of 2^63: dev < 2^47
    let mut t = [0u32; EXP_SEGS + 1];
    let mut i = 0;
    while i <= EXP_SEGS {
        // at(i) * dev < 2^63 * 2^47: fits u128.
        let v = at(i) - at(i) * dev / (2 * mid);
        t[i] = ((v + (1 << 31)) >> 32) as u32;
        i += 1;
    }
    t[0] = 2 * t[EXP_SEGS];
    t
}

/// `-log2(x)` for x in Q2.30, 1 <= x < 2^30, in Q5.27 (so up to 30.0).
#[inline(always)]
const fn neg_log2(x: u32) -> u32 {
    // (Not the library's `__clzsi2` on ARMv6-M, whose frame was the deepest of an exact
    // draw by 8 bytes; the halving count is 3.6 instructions a highlight pixel more.)
    // (On ARMv6-M, whose count is the halving loop, the top octave, R.V of 1/2 and more,
    // where a highlight's powers are largest, without it: x is below 2^30 here. Elsewhere
    // `clz` is one instruction, and the test only added to it.)
    let lz = if crate::math::THUMB1 && x >= 1 << 29 {
        2
    } else {
        crate::math::leading_zeros32(x)
    }; // 2..=31
    let m = x << (lz - 1); // [2^30, 2^31): the mantissa in Q1.30
                           // j < 512 since m < 2^31; the mask drops the bounds check.
    let j = ((m >> 21) - 512) as usize & (LOG_SEGS - 1);
    let f = m & ((1 << 21) - 1);
    let a = LOG2[j];
    let b = LOG2[j + 1];
    // (b - a) < 2^23 and f < 2^21: the product is below 2^44 (a mull).
    // v is log2(m) in Q1.31, below 2^31 + 2^11.
    let v = a + ((crate::math::mul_24_21(b - a, f) + (1 << 20)) >> 21) as u32;
    // log2 x = log2(m) - (lz - 1); the top node's offset may make the difference dip below
    // zero by 2^-22 just under x = 1: saturate.
    ((lz - 1) << 27).saturating_sub((v + 8) >> 4)
}

/// `2^-z` for z in Q.27 (any size), in Q2.30, rounded.
#[inline(always)]
const fn exp2_neg(z: u64) -> u32 {
    let k = z >> 27;
    if k > 31 {
        return 0; // below 2^-32: under half an LSB
    }
    let f = z as u32 & ((1 << 27) - 1);
    let i = (f >> (27 - EXP_BITS)) as usize; // < 128
    let r = f & ((1 << (27 - EXP_BITS)) - 1);
    let a = EXP2[i];
    let b = EXP2[i + 1];
    // (a - b) < 2^24 and r < 2^20: below 2^44 (a mull).
    let y =
        a - ((crate::math::mul_24_21(a - b, r) + (1 << (26 - EXP_BITS))) >> (27 - EXP_BITS)) as u32;
    round_half(y, k as u32)
}

/// `y / 2^(k + 1)` rounded half up (`(y + 2^k) >> (k + 1)`) for `y <= 2^31`, `k <= 31`, in
/// 32-bit words: with `q = y >> k`, the sum is `(q + 1) 2^k` plus a remainder below `2^k`,
/// so its shift is `(q + 1) >> 1` (`q + 1 <= 2^31 + 1`): the identity of
/// [`crate::math::round_shift`], whose `i64` words this unsigned one does not need. (In a
/// `u64`, a variable shift is a library call on ARMv6-M, under the exact tier's pixel loop.)
#[inline(always)]
const fn round_half(y: u32, k: u32) -> u32 {
    ((y >> k) + 1) >> 1
}

/// `x^n` for x in Q2.30 [0, 2^30] (values above 2^30 are taken as 1.0), n clamped to
/// 1..=1024; the result is Q2.30 in [0, 2^30].
///
/// Error: [`POW_MAX_ERR_8BIT_N16`], [`POW_MAX_ERR_8BIT_N256`], [`POW_MAX_ERR_8BIT_N1024`]
/// (8-bit LSB) by range of `n`. Monotone non-decreasing in `x`. Cost: 2 mul + 2 mull, any `n`.
pub const fn pow_unit(x: u32, n: u32) -> u32 {
    let n = if n < 1 {
        1
    } else if n > 1024 {
        1024
    } else {
        n
    };
    if x >= 1 << 30 {
        return 1 << 30;
    }
    if x == 0 {
        return 0;
    }
    let l = neg_log2(x);
    // n * l in two halves so both products fit 32 bits: (l >> 16) * n < 2^16 * 2^10.
    let z = ((((l >> 16) * n) as u64) << 16) + ((l & 0xFFFF) * n) as u64;
    let y = exp2_neg(z);
    if y > 1 << 30 {
        1 << 30
    } else {
        y
    }
}

/// Segments of a [`PowTable`].
const SEGS: usize = 128;

/// The table covers [x_lo, 1] with `x_lo^n = 2^-CUT`; below it `x^n` is returned as 0.
const CUT: u32 = 14;

/// `x^n` for one exponent, for the 16-bit path: 129 `u16` nodes (Q1.15) over [x_lo, 1] with
/// `x_lo = 2^(-14/n)`, linear interpolation, every product below 2^31.
///
/// The index is one product and a per-exponent shift: `pos = ((x - x_lo) * scale + off) >>
/// shift` puts x = 1 exactly on the last node, with `scale` in [2^15, 2^16) for precision.
/// The nodes are placed where that mapping puts them (computed by [`pow_unit`] in Q2.30) and
/// lowered by half the local chord deviation (`x^n` is convex). Below x_lo the result is 0
/// (an error below `2^-14`, 0.016 8-bit LSB).
///
/// Size 272 bytes (`size_of`). Worst error over every n in 1..=1024 and every input:
/// [`POW_TABLE_MAX_ERR_8BIT`] (8-bit LSB); worst per range of exponents, measured over every
/// input: n = 1: 0.008, 2..=16: 0.051 (at 16), 17..=64: 0.079, 65..=256: 0.089,
/// 257..=1024: 0.095 (in the variable `t = n (1 - x)` the curve is `e^-t` for every large n,
/// so the error levels off instead of growing with n).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PowTable {
    off: u32,
    table: [u16; SEGS + 1],
    x_lo: u16,
    scale: u16,
    n: u16,
    shift: u8,
}

impl PowTable {
    /// Builds the table for exponent `n` (clamped to 1..=1024): 385 calls of [`pow_unit`],
    /// integers only, so it can run at compile time (`static T: PowTable = PowTable::new(8);`)
    /// or when the material is set up.
    pub const fn new(n: u32) -> PowTable {
        let n = if n < 1 {
            1
        } else if n > 1024 {
            1024
        } else {
            n
        };
        // x_lo = 2^(-CUT/n) rounded down to Q1.15, 2..32459 (so x_lo^n <= 2^-CUT, up to
        // pow's error); dq is the domain's width in Q1.15 LSB, 309..=32766.
        let x_lo = exp2_neg(((CUT as u64) << 27) / n as u64) >> 15;
        let dq = (1 << 15) - x_lo;
        // The largest shift that keeps scale in 16 bits: 1 (n = 1024) to 7 (n = 1).
        let mut shift = 0;
        while shift < 8 && (1u32 << (23 + shift + 1)) / dq <= 0xFFFF {
            shift += 1;
        }
        let scale = (1u32 << (23 + shift)) / dq;
        let off = (1u32 << (23 + shift)) - dq * scale; // < dq, so x = 1 maps to node 128

        // Node j sits at pos = j * 2^16, i.e. x = x_lo + (j 2^(16 + shift) - off) / scale.
        // In Q2.30: j 2^(16 + shift) <= 2^31, times 2^15 is below 2^46.
        const fn at(x_lo: u32, scale: u32, off: u32, shift: u32, half_steps: i64) -> u32 {
            let num = (half_steps << (15 + shift)) - off as i64;
            let x = ((x_lo as i64) << 15) + ((num << 15) + scale as i64 / 2) / scale as i64;
            x as u32
        }
        let mut f = [0i64; SEGS + 1];
        let mut dev = [0i64; SEGS];
        let mut j = 0;
        while j <= SEGS {
            f[j] = pow_unit(at(x_lo, scale, off, shift, 2 * j as i64), n) as i64;
            if j > 0 {
                let mid = pow_unit(at(x_lo, scale, off, shift, 2 * j as i64 - 1), n) as i64;
                dev[j - 1] = (f[j - 1] + f[j]) / 2 - mid;
            }
            j += 1;
        }
        let mut table = [0u16; SEGS + 1];
        let mut j = 0;
        while j <= SEGS {
            let off = if j == 0 {
                dev[0] / 2
            } else if j == SEGS {
                dev[SEGS - 1] / 2
            } else {
                (dev[j - 1] + dev[j]) / 4
            };
            let mut v = (f[j] - off + (1 << 14)) >> 15;
            if v < 0 {
                v = 0;
            }
            if v > 1 << 15 {
                v = 1 << 15;
            }
            // Guard: keep the nodes non-decreasing (the differences in `eval` are unsigned).
            if j > 0 && v < table[j - 1] as i64 {
                v = table[j - 1] as i64;
            }
            table[j] = v as u16;
            j += 1;
        }
        PowTable {
            off,
            table,
            x_lo: x_lo as u16,
            scale: scale as u16,
            n: n as u16,
            shift: shift as u8,
        }
    }

    /// The exponent the table was built for.
    pub const fn exponent(&self) -> u32 {
        self.n as u32
    }

    /// The cut-off `x_lo` (Q1.15): [`PowTable::eval`] gives exactly 0 below it.
    pub const fn cut(&self) -> u32 {
        self.x_lo as u32
    }

    /// `x^n` for x in Q1.15 [0, 2^15] (values above 2^15 are taken as 1.0), in Q1.15
    /// [0, 2^15]. Error at most [`POW_TABLE_MAX_ERR_8BIT`] 8-bit LSB; monotone. 2 mul.
    #[inline]
    pub const fn eval(&self, x: u32) -> u32 {
        if x >= 1 << 15 {
            return 1 << 15;
        }
        let x_lo = self.x_lo as u32;
        if x < x_lo {
            return 0;
        }
        // t < dq and t * scale + off < 2^(23 + shift) <= 2^31: fits 32 bits.
        let pos = ((x - x_lo) * self.scale as u32 + self.off) >> self.shift; // < 2^23
        let i = (pos >> 16) as usize & (SEGS - 1); // < 128 by construction; drops the check
        let f = pos & 0xFFFF;
        let a = self.table[i] as u32;
        let b = self.table[i + 1] as u32;
        // b - a <= 2^15 and f < 2^16: below 2^31.
        a + (((b - a) * f + (1 << 15)) >> 16)
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::float_arithmetic, reason = "f64 is the reference")]
    use super::*;

    const Q30: f64 = 1073741824.0;

    /// `cut` is where `eval` stops being 0, for every exponent: 0 at every input below it
    /// (what the fast loop's plain variant relies on), and the cut itself within the table.
    #[test]
    fn eval_is_zero_below_the_cut() {
        for n in 1..=1024 {
            let t = PowTable::new(n);
            let cut = t.cut();
            assert!((2..1 << 15).contains(&cut), "n = {n}: {cut}");
            assert!((0..cut).all(|x| t.eval(x) == 0), "n = {n}");
        }
    }

    /// Worst error of `pow_unit` in 8-bit LSB over a sweep for exponent n, asserting
    /// monotonicity along it: 4097 points uniform in [0, 1], then 8192 points on the curve
    /// where it shows, x = 1 - t/n for t in [0, 16].
    fn sweep(n: u32) -> f64 {
        let mut worst = 0.0f64;
        let mut check = |xs: &mut dyn Iterator<Item = u32>| {
            let mut prev = 0;
            for x in xs {
                let got = pow_unit(x, n);
                assert!(got >= prev, "monotone: n = {n}, x = {x:#x}");
                prev = got;
                let want = (x as f64 / Q30).powf(n as f64);
                worst = worst.max((got as f64 / Q30 - want).abs() * 255.0);
            }
        };
        check(&mut (0..=4096u32).map(|i| i << 18));
        let lo = (1u32 << 30) - ((16u64 << 30) / n as u64).min(1 << 30) as u32;
        let step = (((1u32 << 30) - lo) / 8192).max(1);
        check(&mut (0..=8192u32).map(|i| (lo + i * step).min(1 << 30)));
        worst
    }

    #[test]
    fn pow_unit_every_exponent() {
        let mut worst = [0.0f64; 3];
        for n in 1..=1024 {
            let e = sweep(n);
            let r = if n <= 16 {
                0
            } else if n <= 256 {
                1
            } else {
                2
            };
            worst[r] = worst[r].max(e);
        }
        assert!(worst[0] <= POW_MAX_ERR_8BIT_N16, "{worst:?}");
        assert!(worst[1] <= POW_MAX_ERR_8BIT_N256, "{worst:?}");
        assert!(worst[2] <= POW_MAX_ERR_8BIT_N1024, "{worst:?}");
        assert!(worst[2] * Q30 / 255.0 <= POW_MAX_ERR);
    }

    #[test]
    fn pow_unit_dense_for_a_few_exponents() {
        // 2^22 points per exponent over the top octave, where log2's error shows most.
        for n in [1u32, 2, 5, 64, 256, 1024] {
            let bound = if n <= 16 {
                POW_MAX_ERR_8BIT_N16
            } else if n <= 256 {
                POW_MAX_ERR_8BIT_N256
            } else {
                POW_MAX_ERR_8BIT_N1024
            };
            let mut prev = 0;
            for i in 0..1u32 << 22 {
                let x = (1 << 29) + (i << 7) + (i % 127);
                let got = pow_unit(x, n);
                assert!(got >= prev);
                prev = got;
                let want = (x as f64 / Q30).powf(n as f64);
                assert!(
                    (got as f64 / Q30 - want).abs() * 255.0 <= bound,
                    "n {n} x {x:#x}"
                );
            }
        }
    }

    #[test]
    fn pow_unit_edges() {
        assert_eq!(pow_unit(0, 5), 0);
        assert_eq!(pow_unit(1 << 30, 5), 1 << 30);
        assert_eq!(pow_unit(u32::MAX, 1024), 1 << 30);
        assert_eq!(pow_unit(1 << 29, 0), pow_unit(1 << 29, 1));
        assert_eq!(pow_unit(1 << 29, 5000), pow_unit(1 << 29, 1024));
        let near = |a: u32, b: u32| a.abs_diff(b) < 1 << 13; // 2^-17: 0.002 8-bit LSB
        assert!(near(pow_unit(1 << 29, 1), 1 << 29));
        assert!(near(pow_unit(1 << 29, 2), 1 << 28));
        assert!(near(pow_unit(3 << 28, 3), 27 << 24));
        assert_eq!(pow_unit(1, 2), 0);
    }

    #[test]
    fn pow_table_every_exponent_every_input() {
        let mut worst = 0.0f64;
        for n in 1..=1024u32 {
            let t = PowTable::new(n);
            assert_eq!(t.exponent(), n);
            let mut prev = 0;
            for x in 0..=1u32 << 15 {
                let got = t.eval(x);
                assert!(got >= prev && got <= 1 << 15, "n {n} x {x}");
                prev = got;
                let want = (x as f64 / 32768.0).powf(n as f64);
                worst = worst.max((got as f64 / 32768.0 - want).abs() * 255.0);
            }
            assert_eq!(t.eval(u32::MAX), 1 << 15);
        }
        assert!(worst <= POW_TABLE_MAX_ERR_8BIT, "{worst}");
        assert!(worst * 32768.0 / 255.0 <= POW_TABLE_MAX_ERR);
        assert_eq!(core::mem::size_of::<PowTable>(), 272);
    }

    #[test]
    fn pow_table_is_const() {
        static T: PowTable = PowTable::new(8);
        assert_eq!(T, PowTable::new(8));
        assert_eq!(T.eval(1 << 14), 1 << 7); // 2^-8 exactly, up to rounding
    }

    /// `round_half` is the 64-bit rounding it replaces, for every shift and the values at
    /// and around each multiple of its divisor's half, up to 2^31.
    #[test]
    fn round_half_is_the_wide_rounding() {
        for k in 0..=31u32 {
            let d = 1u64 << k;
            for m in [0u64, 1, 2, 3, 5, 1 << 10, (1 << 31) >> k] {
                for e in [-1i64, 0, 1] {
                    let y = (m * d) as i64 + e;
                    if !(0..=1 << 31).contains(&y) {
                        continue;
                    }
                    let want = ((y as u64 + d) >> (k + 1)) as u32;
                    assert_eq!(round_half(y as u32, k), want, "{y} {k}");
                }
            }
        }
    }
}
