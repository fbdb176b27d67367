//! Reciprocal `1/x` as a normalised mantissa and a shift: perspective division and triangle
//! set-up (`1/area`, `1/z`).
//!
//! # Method
//!
//! As the PlayStation's GTE divides: normalise x so its top bit is set (`d` in [1/2, 1)), look
//! up [`RECIP`], 257 `u8` giving `1/d` to 8 bits at the nearest of 257 nodes (so the rounded
//! index reaches 256: hence 257, not 256), then two Newton steps `y += y (1 - d y)`, each of
//! which squares the relative error: 2^-8, 2^-16, then 2^-31.15 (roundings included). The first
//! step runs on 23 bits of `d`, so its products fit 32 bits; the second needs the full `d`.
//!
//! # Cost
//!
//! [`recip`]: 1 count-leading-zeros, 1 byte load, 2 mul (32-bit) + 2 mull (32x32->64).
//!
//! - Cortex-M4/M7: `clz` and `umull`/`smull` are single instructions, so the whole is about
//!   20 instructions. The hardware `udiv` takes 2-12 cycles but yields only a 32/32 quotient:
//!   a normalised 32-bit mantissa of `1/x` needs `2^63 / x`, a 64/32 division that `udiv`
//!   cannot do in one step (`__aeabi_uldivmod` is a software loop, or two `udiv`s with
//!   corrections). For a 32/32 quotient `udiv` is the better choice.
//! - Cortex-M0/M0+: no `clz` (a short library routine), no 64-bit product (each mull is
//!   `__aeabi_lmul`, about 4 `muls` plus adds) and no divide: `__aeabi_uidiv` is a software
//!   shift-and-subtract loop of up to 32 steps (tens to over a hundred cycles), and the 64/32
//!   division a normalised mantissa needs is several times that. Here the table path wins
//!   clearly (estimates from the instruction sets, not timed on hardware).

/// The seed table: `RECIP[i]` is `512/(256 + i)`, the reciprocal of the node
/// `d = 1/2 + i/512`, in Q1.8 with the leading 1 dropped (`256 + RECIP[i]` is `1/d` in Q1.8),
/// rounded; `RECIP[0]` (`1/d = 2`) saturates to 255. Relative error of the seed at most
/// 2^-8 (2^-9 from the node distance, 2^-9 from the 8-bit rounding). 257 bytes of flash.
pub static RECIP: [u8; 257] = {
    let mut t = [0u8; 257];
    let mut i = 0;
    while i < 257 {
        // round(2^17 / (256 + i)) - 256, in 0..=256
        let r = ((1u32 << 18) / (256 + i as u32)).div_ceil(2) - 256;
        t[i] = if r > 255 { 255 } else { r as u8 };
        i += 1;
    }
    t
};

/// Bytes of this module's static tables.
pub const ROM_BYTES: usize = core::mem::size_of::<[u8; 257]>();

/// Worst relative error of [`recip`] as a power of two: `2^-31.15` measured over every
/// normalised mantissa (all 2^31 of them, once, 12 s; the unit test sweeps every 127th).
/// The target was 2^-28.
pub const RECIP_MAX_REL_ERR_LOG2: i32 = -31;

/// Worst error of [`recip`]'s mantissa in its own LSB (`2^-e`), over every x > 0: 1.259
/// measured (at d = 0x83C0_1C3C), from the second step's roundings and its `-eps^2`.
pub const RECIP_MAX_ERR: f64 = 1.26;

/// `1/x` for x > 0 as `(m, e)` with `1/x ~= m * 2^-e`, `m` in [2^31, 2^32) (Q0.32-style: the
/// top bit set) and `e` in 31..=63. Powers of two are exact (`m = 2^31`).
///
/// `recip(0)` saturates to `(u32::MAX, 0)`, about `2^32`: larger than `1/x` for any x >= 1
/// by at least `2^32`, and never a panic.
///
/// Relative error at most `2^`[`RECIP_MAX_REL_ERR_LOG2`]; the mantissa is within
/// [`RECIP_MAX_ERR`] LSB. Cost: 2 mul + 2 mull (see the module docs).
pub const fn recip(x: u32) -> (u32, u32) {
    if x == 0 {
        return (u32::MAX, 0);
    }
    let lz = crate::math::leading_zeros32(x);
    let d = x << lz; // [2^31, 2^32): d / 2^32 in [1/2, 1)
    if d == 1 << 31 {
        return (1 << 31, 62 - lz);
    }
    // Nearest node: (d - 2^31) / 2^23 rounded, in 0..=256.
    let i = ((d - (1 << 31)) + (1 << 22)) >> 23;
    let y0 = 256 + RECIP[i as usize] as u32; // Q1.8, 1/d to 2^-8 relative, < 2^9

    // Newton 1 in 32-bit products: d23 < 2^23 and y0 < 2^9, so d23 * y0 < 2^32 (Q1.31).
    let d23 = d >> 9;
    let p = d23 * y0;
    // 1 - d y0 in Q.31, |s| <= 2^31 * 2^-8 (plus the 2^-22 of d23).
    let s = (1u32 << 31).wrapping_sub(p) as i32;
    // y0 * (s >> 8) < 2^9 * 2^16; the sum is y1 in Q1.31, in [2^31, 2^32).
    let y1 = (y0 << 23).wrapping_add((y0 as i32 * (s >> 8)) as u32);

    // Newton 2 in u64: d * y1 < 2^64 is about 1.0 in Q1.63; |1 - d y1| < 2^-15.
    // (Both products as 32 x 32 -> 64 ones: inline on Cortex-M0, where a `u64` product is a
    // call to `__aeabi_lmul`.)
    let p2 = crate::math::mul_u32(d, y1);
    let s2 = (1u64 << 63).wrapping_sub(p2) as i64;
    // s2 >> 31 is Q.32 with magnitude below 2^17: the product is below 2^49.
    let y2 =
        y1 as i64 + ((crate::math::mul_31_32((s2 + (1 << 30)) >> 31, y1 as i64) + (1 << 31)) >> 32);
    let m = if y2 < 1 << 31 {
        1 << 31
    } else if y2 > u32::MAX as i64 {
        u32::MAX
    } else {
        y2 as u32
    };
    // 1/x = (1/d) 2^(lz - 32) = (m / 2^31) 2^(lz - 32).
    (m, 63 - lz)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::float_arithmetic, reason = "f64 is the reference")]
    use super::*;

    fn rel_err(x: u32) -> (f64, f64) {
        let (m, e) = recip(x);
        assert!(m >= 1 << 31 && (31..=63).contains(&e), "x = {x}");
        let got = m as f64 * (-(e as f64)).exp2();
        let want = 1.0 / x as f64;
        let lsb = (got - want).abs() * (e as f64).exp2();
        ((got / want - 1.0).abs(), lsb)
    }

    #[test]
    fn recip_dense_sweep() {
        // The result depends only on the normalised d: every 127th d in [2^31, 2^32) (17
        // million), both sides of every table node's rounding boundary, and every x < 2^16.
        let mut worst = 0.0f64;
        let mut worst_lsb = 0.0f64;
        let mut prev = u64::MAX;
        let mut d: u32 = 1 << 31;
        loop {
            let (r, l) = rel_err(d);
            worst = worst.max(r);
            worst_lsb = worst_lsb.max(l);
            // As a multiple of 2^-63; at this stride the true value drops by at least 63.
            let (m, e) = recip(d);
            let got = (m as u64) << (63 - e);
            assert!(got < prev, "monotone at stride, d = {d:#x}");
            prev = got;
            match d.checked_add(127) {
                Some(n) => d = n,
                None => break,
            }
        }
        for i in 0..256u32 {
            let edge = (1u32 << 31) + (i << 23) + (1 << 22);
            for k in 0..8 {
                for x in [edge + k, edge - 1 - k] {
                    let (r, l) = rel_err(x);
                    worst = worst.max(r);
                    worst_lsb = worst_lsb.max(l);
                }
            }
        }
        for x in 1..1u32 << 16 {
            let (r, l) = rel_err(x);
            worst = worst.max(r);
            worst_lsb = worst_lsb.max(l);
        }
        assert!(
            worst <= (RECIP_MAX_REL_ERR_LOG2 as f64).exp2(),
            "2^{}",
            worst.log2()
        );
        assert!(worst_lsb <= RECIP_MAX_ERR, "{worst_lsb}");
    }

    #[test]
    fn recip_edges() {
        assert_eq!(recip(0), (u32::MAX, 0));
        assert_eq!(recip(1), (1 << 31, 31));
        assert_eq!(recip(1 << 31), (1 << 31, 62));
        assert_eq!(recip(3 << 30).1, 63);
        let (m, e) = recip(u32::MAX);
        assert_eq!((m, e), (1 << 31, 63)); // 1/(2^32 - 1) = 2^-32 (1 + 2^-32): clamps to 2^31
        let (m, e) = recip(3);
        assert_eq!(e, 33);
        assert!(m.abs_diff(0xAAAA_AAAB) <= 1);
    }

    #[test]
    fn seed_table() {
        // Every seed within 2^-8 of 1/d over its rounding interval.
        for i in 0..=256u32 {
            let y0 = (256 + RECIP[i as usize] as u32) as f64 / 256.0;
            for d in [
                0.5 + (i as f64 - 0.5) / 512.0,
                0.5 + (i as f64 + 0.5) / 512.0,
            ] {
                if (0.5..1.0).contains(&d) {
                    assert!((y0 * d - 1.0).abs() <= 1.0 / 256.0, "i = {i}");
                }
            }
        }
    }
}
