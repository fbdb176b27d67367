//! The reflection curve `W(i)` of the `fresnel` reflectance:
//! `W(i) = W + (1 - W) (1 - cos i)^5` (the contract's Shading section).
//!
//! Phong read `W(i)` from a measured curve; the contract fixes Schlick's fifth power. A ROM
//! table indexed by `cos i` was weighed against three multiplies and lost: `(1 - c)^5` bends
//! most at c = 0 (`f'' = 20 (1 - c)^3`), so a linear table needs about 100 segments (200+
//! bytes) and still one multiply to reach 0.05/255, while three products are exact to 2 LSB
//! of Q2.30 (1e-6 of an 8-bit LSB) with no flash at all. So this module has no table:
//! [`ROM_BYTES`] is 0.
//!
//! | function | in / out | products | worst (own LSB) | worst (8-bit LSB) |
//! |---|---|---|---|---|
//! | [`fresnel5`] | Q2.30 | 3 mull | [`FRESNEL5_MAX_ERR`] | 6e-7 |
//! | [`fresnel5_fast`] | Q1.15 | 3 mul (16 x 16 bits) | [`FRESNEL5_FAST_MAX_ERR`] | 0.0086 |
//! | [`reflection`] | `c` Q2.30, `W` and result Ratio (Q8.24) | 4 mull | 0.5 + 2^-4 | 9e-6 |
//! | [`reflection_fast`] | Q1.15 | 4 mul | 2 | 0.016 |

/// Bytes of this module's static tables (none: see the module docs).
pub const ROM_BYTES: usize = 0;

/// Worst error of [`fresnel5`] in Q2.30 LSB (each of the three products rounds by half an
/// LSB; the first two errors are carried through the later products, which are at most 1).
pub const FRESNEL5_MAX_ERR: f64 = 2.0;

/// Worst error of [`fresnel5_fast`] in Q1.15 LSB (measured over every input: 1.096).
pub const FRESNEL5_FAST_MAX_ERR: f64 = 1.1;

/// Rounds `a * b / 2^s` for `a * b` known to fit a u64.
#[inline(always)]
const fn mul_shr(a: u64, b: u64, s: u32) -> u64 {
    (a * b + (1 << (s - 1))) >> s
}

/// `(1 - c)^5` for c = cos i in Q2.30 [0, 2^30] (above 2^30 is taken as 1.0, giving 0), in
/// Q2.30. Error at most [`FRESNEL5_MAX_ERR`] LSB; monotone non-increasing. 3 mull.
pub const fn fresnel5(c: u32) -> u32 {
    // u = 1 - c in [0, 2^30]. Every factor is at most 2^30: every product is at most 2^60.
    let u = (1u64 << 30).saturating_sub(c as u64);
    let u2 = mul_shr(u, u, 30);
    let u4 = mul_shr(u2, u2, 30);
    mul_shr(u4, u, 30) as u32
}

/// `(1 - c)^5` for c in Q1.15 [0, 2^15] (above is taken as 1.0), in Q1.15; every product
/// fits 32 bits (factors below 2^16). Error at most [`FRESNEL5_FAST_MAX_ERR`] LSB;
/// monotone. 3 mul.
// Per pixel: inline it (at opt-level "s" the M0 build called it out of line).
#[inline(always)]
pub const fn fresnel5_fast(c: u32) -> u32 {
    if c == 0 {
        return 1 << 15;
    }
    // u < 2^15 from here on. u^2 and u^4 keep 16 fraction bits (they stay below 2^16 since
    // u < 1): half the rounding of Q1.15 intermediates, 1.1 LSB worst instead of 1.74.
    let u = (1u32 << 15).saturating_sub(c);
    let u2 = (u * u + (1 << 13)) >> 14; // u^2 < 2^30
    let u4 = (u2 * u2 + (1 << 15)) >> 16; // u2 < 2^16: the square is below 2^32
    (u4 * u + (1 << 15)) >> 16 // below 2^16 * 2^15
}

/// `W(i) = W + (1 - W)(1 - c)^5` with `w` = W as Ratio bits (Q8.24, clamped to [0, 1] =
/// [0, 2^24]) and `c = cos i` in Q2.30; the result is Ratio bits in [w, 2^24]. 4 mull.
pub const fn reflection(w: u32, c: u32) -> u32 {
    let w = if w > 1 << 24 { 1 << 24 } else { w };
    // (2^24 - w) * f5 <= 2^24 * 2^30.
    w + mul_shr(((1 << 24) - w) as u64, fresnel5(c) as u64, 30) as u32
}

/// `W(i)` in Q1.15 for `w` and `c` in Q1.15 ([0, 2^15], clamped); the result is in
/// [w, 2^15]. Every product fits 32 bits. 4 mul.
pub const fn reflection_fast(w: u32, c: u32) -> u32 {
    let w = if w > 1 << 15 { 1 << 15 } else { w };
    // (2^15 - w) * f5 <= 2^30.
    w + ((((1 << 15) - w) * fresnel5_fast(c) + (1 << 14)) >> 15)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::float_arithmetic, reason = "f64 is the reference")]
    use super::*;

    #[test]
    fn fresnel5_dense_sweep() {
        // Every 61st input over [0, 2^30] (17.6 million) and the last 4096 (where the curve
        // is flattest and the roundings show most relative to it).
        let mut prev = u32::MAX;
        let mut worst = 0.0f64;
        let mut check = |c: u32, prev: &mut u32| {
            let got = fresnel5(c);
            assert!(got <= *prev, "monotone at {c:#x}");
            *prev = got;
            let want = (1.0 - c as f64 / 1073741824.0).powi(5) * 1073741824.0;
            let err = (got as f64 - want).abs();
            worst = worst.max(err);
            assert!(err <= FRESNEL5_MAX_ERR, "c = {c:#x}: {got} vs {want}");
        };
        let mut c = 0u32;
        while c <= 1 << 30 {
            check(c, &mut prev);
            c += 61;
        }
        let mut prev = u32::MAX;
        for c in 0..4096 {
            check(c, &mut prev);
        }
        assert_eq!(fresnel5(0), 1 << 30);
        assert_eq!(fresnel5(1 << 30), 0);
        assert_eq!(fresnel5(u32::MAX), 0);
        assert!(worst * 255.0 / 1073741824.0 < 0.05);
    }

    #[test]
    fn fresnel5_fast_every_input() {
        let mut prev = u32::MAX;
        let mut worst = 0.0f64;
        for c in 0..=1u32 << 15 {
            let got = fresnel5_fast(c);
            assert!(got <= prev);
            prev = got;
            let want = (1.0 - c as f64 / 32768.0).powi(5) * 32768.0;
            worst = worst.max((got as f64 - want).abs());
        }
        let tight = worst > FRESNEL5_FAST_MAX_ERR - 0.05;
        assert!(worst <= FRESNEL5_FAST_MAX_ERR && tight, "{worst}");
        assert_eq!(fresnel5_fast(0), 1 << 15);
        assert_eq!(fresnel5_fast(u32::MAX), 0);
    }

    #[test]
    fn reflection_curve() {
        for w in [0u32, 1 << 20, 5 << 21, 1 << 24, u32::MAX] {
            let wf = w.min(1 << 24) as f64 / 16777216.0;
            let mut c = 0u32;
            while c <= 1 << 30 {
                let cf = c as f64 / 1073741824.0;
                let want = wf + (1.0 - wf) * (1.0 - cf).powi(5);
                let got = reflection(w, c) as f64 / 16777216.0;
                let err = (got - want).abs() * 16777216.0;
                assert!(err <= 0.5 + 1.0 / 16.0, "{err}");
                let wq = w.min(1 << 24) >> 9;
                let got = reflection_fast(wq, c >> 15) as f64 / 32768.0;
                let want = wq as f64 / 32768.0
                    + (1.0 - wq as f64 / 32768.0) * (1.0 - (c >> 15) as f64 / 32768.0).powi(5);
                let err = (got - want).abs() * 32768.0;
                assert!(err <= 2.0, "{err}");
                c += 1 << 12;
            }
        }
    }
}
