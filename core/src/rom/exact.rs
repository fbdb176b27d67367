//! High-precision integer maths that builds the tables: log2, exp2, pi and sine to about
//! 2^-57, with integers only.
//!
//! The ROM tables are computed from these at compile time (`static X: [..] = build();`), so no
//! float reaches the firmware and no number is pasted. [`crate::rom::gamma::Compensation::new`]
//! also calls [`log2_int`] and [`exp2_frac`] at set-up time: they use shifts and adds with one
//! or two 64x64->128 products per call, so set-up does not need a float unit either.
//!
//! Method (shift-and-add, the "pseudo-division" of Briggs and Meggitt): `log2 x` for x in
//! [1, 2) multiplies x by factors `1 + 2^-i` (one shift and one add each) until it is within
//! `2^-32` of 2, and sums the factors' logs from [`LOG1P`]; `exp2 f` does the reverse. The
//! factors' own logs come from the series of ln(1 + u) in Q0.124 and a long division by ln 2.

/// How many factors `1 + 2^-i` the shift-and-add loops use: the remainder below `2^-32` is
/// finished with one product (its square, below `2^-64`, is dropped).
pub(crate) const STEPS: usize = 32;

/// `floor(a * 2^bits / b)` for `a < 2 b`, `b < 2^126`, `bits <= 125`: long division, one
/// bit a step.
const fn div_frac(a: u128, b: u128, bits: u32) -> u128 {
    let mut q = a / b;
    let mut r = a % b;
    let mut i = 0;
    while i < bits {
        // r < b < 2^126, so r << 1 < 2^127.
        r <<= 1;
        q <<= 1;
        if r >= b {
            r -= b;
            q |= 1;
        }
        i += 1;
    }
    q
}

/// ln(1 + 2^-i) in Q0.124 (i >= 1) by the alternating series; `ln2` is the case `i = 1` of
/// the series of `-ln(1 - 1/2)` instead (all terms positive).
const fn ln1p_pow2(i: u32) -> u128 {
    let mut sum: u128 = 0;
    let mut k: u32 = 1;
    // Term k is 2^(124 - i k) / k; stop when it underflows.
    while i * k <= 124 {
        let t = (1u128 << (124 - i * k)) / k as u128;
        if k & 1 == 1 {
            sum += t;
        } else {
            sum -= t;
        }
        k += 1;
    }
    sum
}

/// ln 2 in Q0.124: the sum of 2^-k / k.
const LN2_Q124: u128 = {
    let mut sum: u128 = 0;
    let mut k: u32 = 1;
    while k <= 124 {
        sum += (1u128 << (124 - k)) / k as u128;
        k += 1;
    }
    sum
};

/// ln 2 in Q0.64, rounded.
pub(crate) const LN2_Q64: u64 = ((LN2_Q124 + (1 << 59)) >> 60) as u64;

/// 1 / ln 2 = log2(e) in Q1.63, truncated (1.4427, so it fits a u64).
pub(crate) const LOG2E_Q63: u64 = div_frac(1 << 124, LN2_Q124, 63) as u64;

/// `LOG1P[i - 1] = log2(1 + 2^-i)` in Q0.64, rounded, for i in 1..=[`STEPS`].
///
/// 256 bytes; only [`crate::rom::gamma::Compensation::new`] reads it at run time.
pub(crate) static LOG1P: [u64; STEPS] = {
    let mut t = [0u64; STEPS];
    let mut i = 0;
    while i < STEPS {
        // ln(1 + u) / ln 2 < 1: 65 fraction bits, then round to 64.
        let q = div_frac(ln1p_pow2(i as u32 + 1), LN2_Q124, 65);
        t[i] = ((q + 1) >> 1) as u64;
        i += 1;
    }
    t
};

/// Bytes of this module's static tables.
pub(crate) const ROM_BYTES: usize = core::mem::size_of::<[u64; STEPS]>();

/// log2(n) for n >= 1, in Q.64 (signed, `log2(n) * 2^64`); `i128::MIN` for 0.
///
/// Error below 2^-57 (32 truncations of 2^-63 relative each, times 1/ln 2, plus the rounding
/// of [`LOG1P`]). Two integers with the same leading bits (`n` and `2n`) get results that
/// differ by exactly `2^64`: the compensation table relies on it for exact ties.
pub(crate) const fn log2_int(n: u64) -> i128 {
    if n == 0 {
        return i128::MIN; // log2(0) = -infinity; no caller passes 0
    }
    let e = 63 - n.leading_zeros();
    // x in [1, 2) as Q1.63, so x < 2^64.
    let mut x = n << (63 - e);
    let mut acc: u128 = 0;
    let mut i = 1;
    while i <= STEPS {
        // Multiply by 1 + 2^-i while the product stays below 2.0 (= 2^64: overflow).
        while let Some(y) = x.checked_add(x >> i) {
            x = y;
            acc += LOG1P[i - 1] as u128;
        }
        i += 1;
    }
    // Now x = 2 (1 - d) with d < 2^-32: log2(1 - d) = -d / ln 2 - O(2^-64).
    let d = (1u128 << 64) - x as u128; // Q0.64, below 2^33
    let corr = (d * LOG2E_Q63 as u128) >> 63; // d < 2^33 and LOG2E < 2^64: below 2^97
    (((e + 1) as i128) << 64) - acc as i128 - corr as i128
}

/// 2^f for f = `f / 2^64` in [0, 1), in Q1.63 (so in [2^63, 2^64)).
///
/// Relative error below 2^-58. `exp2_frac(0)` is exactly `2^63`.
pub(crate) const fn exp2_frac(f: u64) -> u64 {
    let mut x: u64 = 1 << 63;
    let mut r = f;
    let mut i = 1;
    while i <= STEPS {
        // Greedy: each factor is used at most once, since LOG1P[i-2] < 2 LOG1P[i-1]; the true
        // product stays below 2^f < 2, and truncation only lowers it, so x never overflows.
        while r >= LOG1P[i - 1] {
            r -= LOG1P[i - 1];
            x += x >> i;
        }
        i += 1;
    }
    // r < log2(1 + 2^-32): 2^r = 1 + r ln 2 + O(2^-64).
    let t = (r as u128 * LN2_Q64 as u128) >> 64; // r < 2^33: product below 2^97
    x + ((x as u128 * t) >> 64) as u64
}

/// pi in Q2.62, truncated, by Machin's formula `pi = 16 atan(1/5) - 4 atan(1/239)`.
pub(crate) const PI_Q62: u128 = {
    const fn atan_inv(m: u128) -> u128 {
        // Q0.124 series: sum of (-1)^k / ((2k + 1) m^(2k + 1)).
        let mut p = (1u128 << 124) / m;
        let mut sum: u128 = 0;
        let mut k: u128 = 0;
        while p > 0 {
            let t = p / (2 * k + 1);
            if k & 1 == 0 {
                sum += t;
            } else {
                sum -= t;
            }
            p /= m * m;
            k += 1;
        }
        sum
    }
    // 16 atan(1/5) < 3.2 * 2^124 < 2^126: no overflow.
    (16 * atan_inv(5) - 4 * atan_inv(239)) >> 62
};

/// sin(x) for x in [0, pi/2] (Q2.62), in Q2.62, by its Taylor series (error about 2^-60).
pub(crate) const fn sin_q62(x: u128) -> u128 {
    // x < 1.58 * 2^62, so x * x < 2^125.
    let x2 = (x * x) >> 62;
    let mut term = x;
    let mut sum: i128 = 0;
    let mut k: u128 = 0;
    while term > 0 {
        if k & 1 == 0 {
            sum += term as i128;
        } else {
            sum -= term as i128;
        }
        // term < 2^63 and x2 < 2^63.4: product below 2^127.
        term = ((term * x2) >> 62) / ((2 * k + 2) * (2 * k + 3));
        k += 1;
    }
    sum as u128
}

#[cfg(test)]
mod tests {
    #![allow(clippy::float_arithmetic, reason = "f64 is the reference")]
    use super::*;

    const Q64: f64 = 18446744073709551616.0;

    #[test]
    fn constants_match_f64() {
        assert!((LN2_Q64 as f64 / Q64 - core::f64::consts::LN_2).abs() < 1e-16);
        assert!((LOG2E_Q63 as f64 / (Q64 / 2.0) - core::f64::consts::LOG2_E).abs() < 1e-15);
        assert!((PI_Q62 as f64 / (Q64 / 4.0) - core::f64::consts::PI).abs() < 1e-15);
        for (i, &t) in LOG1P.iter().enumerate() {
            let want = (-(i as f64 + 1.0)).exp2().ln_1p() / core::f64::consts::LN_2;
            // Half an LSB of Q0.64 plus the f64 reference's own few ulp.
            let err = (t as f64 / Q64 - want).abs();
            assert!(err < 0.5 / Q64 + 4e-16 * want, "i = {i}: {err}");
        }
    }

    #[test]
    fn log2_int_is_exact_to_2_57() {
        // Every n below 2^16, then a sparse sweep up to 2^40: against f64 (which itself is
        // good to about 2^-52 relative, so the check is at that level).
        let mut n: u64 = 1;
        while n < 1 << 40 {
            let got = log2_int(n) as f64 / Q64;
            let want = (n as f64).log2();
            assert!((got - want).abs() <= 2e-15 * want.abs().max(1.0), "n = {n}");
            n = if n < 1 << 16 {
                n + 1
            } else {
                n + (n >> 12) + 1
            };
        }
        // Same leading bits: exactly 1.0 apart.
        for n in [1u64, 3, 255, 63, 31, 12345] {
            assert_eq!(log2_int(2 * n) - log2_int(n), 1i128 << 64);
        }
    }

    #[test]
    fn exp2_frac_is_exact_to_2_58() {
        assert_eq!(exp2_frac(0), 1 << 63);
        let mut prev = 0;
        for i in 0..1u64 << 16 {
            // Every 2^-16 step, with scrambled low bits.
            let f = (i << 48) | (i.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 16);
            let got = exp2_frac(f);
            assert!(got >= prev, "monotone");
            prev = got;
            let want = (f as f64 / Q64).exp2();
            assert!(
                (got as f64 / (Q64 / 2.0) / want - 1.0).abs() < 1e-15,
                "f = {f}"
            );
        }
    }

    #[test]
    fn sine_series() {
        for i in 0..=1000u32 {
            let x = core::f64::consts::FRAC_PI_2 * i as f64 / 1000.0;
            let xq = (x * (Q64 / 4.0)) as u128;
            let got = sin_q62(xq) as f64 / (Q64 / 4.0);
            assert!((got - (xq as f64 / (Q64 / 4.0)).sin()).abs() < 1e-15);
        }
    }
}
