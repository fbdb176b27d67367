//! Reciprocal square root, `1/sqrt(m)` for m in [1/2, 2): the renormalisation of the
//! interpolated normal (`N / |N|`) at every pixel.
//!
//! # Table
//!
//! [`RSQRT`]: 128 segments, 64 over [1/2, 1) (width 1/128) and 64 over [1, 2) (width 1/64), so
//! the curvature of `m^-1/2` (8 times larger at 1/2 than at 2) costs about the same in every
//! segment. Each `u32` word packs the segment's start value `base` (Q1.18, 19 bits) and its
//! drop over the segment `delta` (13 bits, same LSB): one load gives both. The nodes are
//! shared (each segment ends where the next starts), so the interpolation is continuous and
//! monotone, and each node sits half the local chord deviation below the curve (the minimax
//! line instead of the chord: half the error). 512 bytes of flash, built at compile time from
//! an integer square root. The fast path reads the same segments cut again into 256 pairs
//! of one width (`RSQRT_FAST`, 2 048 bytes), which give the same results with no octave
//! logic in the pixel loop.
//!
//! Interpolation alone reaches 2^-16.4 relative (0.24 Q2.14 LSB). numerics.md's 32-entry
//! design reaches 2^-12.3 and 2^-24.0 after Newton; with 4 times the entries the full path is
//! limited by its own roundings (2^-29.4 measured), and the fast path needs no Newton step.
//!
//! # Cost (multiplies per call)
//!
//! | function | in / out | mul (32-bit) | mull (32x32->64) | measured worst |
//! |---|---|---|---|---|
//! | [`rsqrt`] | Q2.30 | 1 | 3 | [`RSQRT_MAX_ERR`] Q2.30 LSB (2^-29.4 relative) |
//! | [`rsqrt_fast`] | Q2.14 | 1 | 0 | [`RSQRT_FAST_MAX_ERR`] Q2.14 LSB |
//!
//! A mull is one instruction on Cortex-M3/M4/M7 and a library call (about 4 `muls`) on
//! Cortex-M0/M0+. A Newton step in 32-bit products (16-bit operands) for the fast path was
//! considered and dropped: it needs 3 more `muls`, and with 16-bit operands its own 2^-15
//! roundings would leave (by estimate, not built) about 0.6 LSB, against 0.74 without it;
//! 0.5 is the floor of any rounded result.

/// Segments over [1/2, 1) (and again over [1, 2)).
const HALF: usize = 64;

/// Bits of `delta` in a table word; `base` takes the 19 bits above.
const DELTA_BITS: u32 = 13;

/// 1/sqrt(p/q) in Q.40, floor (p, q small integers; q << 80 stays below 2^89).
const fn f40(p: u128, q: u128) -> u128 {
    ((q << 80) / p).isqrt()
}

/// The curve at node g = 0..=128 (nodes (64 + g)/128 for g <= 64, g/64 above) and at the
/// midpoint of segment g, in Q.40.
const fn node40(g: u128) -> u128 {
    if g <= HALF as u128 {
        f40(64 + g, 128)
    } else {
        f40(g, 64)
    }
}

const fn mid40(g: u128) -> u128 {
    if g < HALF as u128 {
        f40(128 + 2 * g + 1, 256)
    } else {
        f40(2 * g + 1, 128)
    }
}

/// The table, `base << 13 | delta` per segment; see the module docs.
const fn build() -> [u32; 2 * HALF] {
    // Chord deviation at each segment's midpoint (m^-1/2 is convex: the chord is above).
    let mut dev = [0u128; 2 * HALF];
    let mut g = 0;
    while g < 2 * HALF {
        let a = node40(g as u128);
        let b = node40(g as u128 + 1);
        dev[g] = (a + b) / 2 - mid40(g as u128);
        g += 1;
    }
    // Node values in Q1.18: the curve minus half the mean deviation of the two segments
    // that meet there (one segment at the ends).
    let mut node = [0u32; 2 * HALF + 1];
    let mut g = 0;
    while g <= 2 * HALF {
        let off = if g == 0 {
            dev[0] / 2
        } else if g == 2 * HALF {
            dev[2 * HALF - 1] / 2
        } else {
            (dev[g - 1] + dev[g]) / 4
        };
        node[g] = ((node40(g as u128) - off + (1 << 21)) >> 22) as u32;
        g += 1;
    }
    let mut t = [0u32; 2 * HALF];
    let mut i = 0;
    while i < 2 * HALF {
        let delta = node[i] - node[i + 1];
        assert!(node[i] < 1 << (32 - DELTA_BITS) && delta < 1 << DELTA_BITS);
        t[i] = (node[i] << DELTA_BITS) | delta;
        i += 1;
    }
    t
}

/// The packed table (see the module docs): 128 words, 512 bytes of flash.
pub static RSQRT: [u32; 2 * HALF] = build();

/// [`RSQRT`]'s segments cut again for [`rsqrt_fast_in`], so that its lookup takes no octave
/// and no variable shift: one entry per 2^7 of the Q2.14 input, at index `m >> 7` (64 to 255
/// over the domain; the first 64 are unused, so the index is masked, not bounds-checked),
/// each the pair `[b, d]` with the result `(b - d f) >> 12` for `f = m & 127`. It is the
/// segment formula's result, not an approximation of it (`fast_entries_are_the_segments`,
/// every input):
///
/// - lower octave (`m < 2^14`, segments `2^7` wide): `((base << 7) - delta f + 2^10) >> 11`
///   is the same quotient with both sides doubled, so `b = (base << 8) + 2^11`, `d = 2 delta`;
/// - upper octave (segments `2^8` wide, two entries each): the offset in the segment is
///   `128 (j & 1) + f`, so `b = (base << 8) + 2^11 - 128 delta (j & 1)`, `d = delta`.
///
/// 2 048 bytes of flash: on Cortex-M0 the octave's shifts and masks were about 10
/// instructions of every shaded pixel of the fast tier.
static RSQRT_FAST: [[u32; 2]; 4 * HALF] = build_fast();

const fn build_fast() -> [[u32; 2]; 4 * HALF] {
    let t = build();
    let mut f = [[0u32; 2]; 4 * HALF];
    let mut j = HALF;
    while j < 4 * HALF {
        let w = if j < 2 * HALF { t[j - HALF] } else { t[j >> 1] };
        let (base, delta) = (w >> DELTA_BITS, w & ((1 << DELTA_BITS) - 1));
        let (b, d) = if j < 2 * HALF {
            ((base << 8) + (1 << 11), 2 * delta)
        } else {
            (
                (base << 8) + (1 << 11) - 128 * delta * (j as u32 & 1),
                delta,
            )
        };
        // The difference b - d f stays a `u32` for every f in 0..128.
        assert!(b < 1 << 28 && d * 127 <= b);
        f[j] = [b, d];
        j += 1;
    }
    f
}

/// Bytes of this module's static tables.
pub const ROM_BYTES: usize =
    core::mem::size_of::<[u32; 2 * HALF]>() + core::mem::size_of::<[[u32; 2]; 4 * HALF]>();

/// Worst error of [`rsqrt`] in Q2.30 LSB over its whole domain: 1.338 LSB at m = 0x2000384d
/// in an exhaustive run over all 1.6e9 inputs (once, 6 s); relative error 2^-29.4. The
/// unit test sweeps every 61st input.
pub const RSQRT_MAX_ERR: f64 = 1.34;

/// Worst error of [`rsqrt_fast`] in Q2.14 LSB over its whole domain (every input: 0.738, at
/// m = 8385; 0.5 of the final rounding plus the table's 0.24).
pub const RSQRT_FAST_MAX_ERR: f64 = 0.74;

/// Looks up the segment of a clamped `m` (segments of 2^width_lo in the lower octave):
/// returns `(base, delta)` in Q1.18 and the segment's width in bits.
#[inline(always)]
const fn segment(m: u32, width_lo: u32, octave_bit: u32) -> (u32, u32, u32) {
    // Octave 0 ([1/2, 1)) has segments of 2^width_lo, octave 1 twice as wide; both octaves'
    // top bits then run over 64..128, so the index needs no table of octave offsets.
    let hi = m >> octave_bit; // 0 or 1 in the clamped domain
    let sh = width_lo + hi;
    let i = (m >> sh) + (hi << 6) - 64;
    // i < 128 by the clamp in the callers; the mask is a no-op that drops the bounds check.
    let w = RSQRT[(i & 127) as usize];
    (w >> DELTA_BITS, w & ((1 << DELTA_BITS) - 1), sh)
}

/// `1/sqrt(m)` with m in Q2.30, in Q2.30.
///
/// Domain [2^29, 2^31) (1/2 to 2, the result is in (0.707, 1.415]); inputs below 2^29 are
/// taken as 2^29 and inputs at or above 2^31 as 2^31 - 1 (saturating: never a panic). Error
/// at most [`RSQRT_MAX_ERR`] LSB. Cost: 1 mul + 3 mull.
///
/// Method: the table's interpolation (2^-16.4 relative), then one Newton step
/// `y += y (1 - m y^2) / 2` in u64 products, which squares the relative error.
// Inline: called once a pixel by the exact tier's loop (18 instructions a pixel of the call
// and its moves on Cortex-M0, 6 on M4F) and once a vertex; 1.4 KB more flash with every
// loop built.
#[inline(always)]
pub const fn rsqrt(m: u32) -> u32 {
    let m = if m < 1 << 29 {
        1 << 29
    } else if m >= 1 << 31 {
        (1 << 31) - 1
    } else {
        m
    };
    let (base, delta, sh) = segment(m, 23, 30);
    // Top 16 bits of the offset inside the segment; delta < 2^13, so delta * frac < 2^29.
    let frac = (m >> (sh - 16)) & 0xFFFF;
    // base << 12 is Q2.30 (< 1.42 * 2^30); delta * frac is in 2^-34 units.
    let y = ((base << 12) - ((delta * frac) >> 4)) as u64;
    // y < 1.42 * 2^30: y * y < 2^62. y^2 is about 1/m <= 2, so m * y2 < 2^31 * 2^31.01.
    // (The products as 32 x 32 -> 64 ones: inline on Cortex-M0, where a `u64` product is a
    // call to `__aeabi_lmul`. y2 is below 2.02 * 2^30, so it fits the word.)
    let y2 = (crate::math::mul_u32(y as u32, y as u32) + (1 << 29)) >> 30;
    let p = (crate::math::mul_u32(m, y2 as u32) + (1 << 29)) >> 30;
    // 1 - m y^2 in Q.30: |e| < 2^30 * 2 * 2^-16.4, so y * e < 2^31 * 2^15 fits an i64. Both
    // fit an `i32` (y < 1.42 * 2^30): the signed-halves product.
    let e = (1i64 << 30) - p as i64;
    let y1 = y as i64 + ((crate::math::mul_i32(e as i32, y as i32) + (1 << 30)) >> 31);
    y1 as u32
}

/// `1/sqrt(m)` with m in Q2.14, in Q2.14: every product fits 32 bits (one `muls` on
/// Cortex-M0).
///
/// Domain [2^13, 2^15) (1/2 to 2); inputs below are taken as 2^13, at or above as 2^15 - 1.
/// Error at most [`RSQRT_FAST_MAX_ERR`] LSB. Cost: 1 mul (14 x 7 bits), no Newton step.
// Per pixel: inline it (at opt-level "s" the M0 build called it out of line).
#[inline(always)]
pub const fn rsqrt_fast(m: u32) -> u32 {
    let m = if m < 1 << 13 {
        1 << 13
    } else if m >= 1 << 15 {
        (1 << 15) - 1
    } else {
        m
    };
    rsqrt_fast_in(m)
}

/// [`rsqrt_fast`] for `m` already in its domain [2^13, 2^15) (the fast tier's pixel loop,
/// whose `N.N` is brought there by construction): the same result, without the clamps.
#[inline(always)]
pub(crate) const fn rsqrt_fast_in(m: u32) -> u32 {
    debug_assert!(m >= 1 << 13 && m < 1 << 15);
    // The segment's entry in the re-cut table (`m >> 7` is in 64..256 here).
    let [b, d] = RSQRT_FAST[(m >> 7) as usize & (4 * HALF - 1)];
    // b < 2^28 and d * f <= b (checked as the table is built).
    (b - d * (m & 127)) >> 12
}

/// [`rsqrt_fast_in`] from [`RSQRT`]'s own segments (what [`RSQRT_FAST`] is cut from): the
/// reference its entries are tested against.
#[cfg(test)]
const fn rsqrt_fast_segments(m: u32) -> u32 {
    let (base, delta, sh) = segment(m, 7, 14);
    // Q1.18 scaled by 2^sh (sh <= 8): base << sh < 2^27, delta * frac < 2^13 * 2^8.
    let frac = m & ((1 << sh) - 1);
    ((base << sh) - delta * frac + (1 << (sh + 3))) >> (sh + 4)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::float_arithmetic, reason = "f64 is the reference")]
    use super::*;

    fn reference(m: u32, frac_bits: i32) -> f64 {
        let x = m as f64 / (frac_bits as f64).exp2();
        (frac_bits as f64).exp2() / x.sqrt()
    }

    #[test]
    fn rsqrt_dense_sweep() {
        // Every 61st input over [2^29, 2^31) (26 million), plus both sides of every segment
        // boundary; monotone at that stride (the curve drops at least 10 LSB per step, far
        // above the error). Adjacent inputs can step back by 1 LSB: Newton's roundings.
        let mut worst = 0.0f64;
        let mut worst_rel = 0.0f64;
        let mut check = |m: u32| {
            let got = rsqrt(m) as f64;
            let want = reference(m, 30);
            let err = (got - want).abs();
            worst = worst.max(err);
            worst_rel = worst_rel.max(err / want);
            assert!(err <= RSQRT_MAX_ERR, "m = {m:#x}: {got} vs {want}");
        };
        let mut prev = u32::MAX;
        let mut m: u32 = 1 << 29;
        while m < 1 << 31 {
            check(m);
            let y = rsqrt(m);
            assert!(y < prev, "monotone at m = {m:#x}");
            prev = y;
            m += 61;
        }
        for i in 0..128u32 {
            let start = if i < 64 { (64 + i) << 23 } else { i << 24 };
            for d in 0..4 {
                check(start + d);
                if i > 0 {
                    check(start - 1 - d);
                }
            }
        }
        check((1 << 31) - 1);
        assert!(
            worst_rel < (-29.0f64).exp2(),
            "relative {}",
            worst_rel.log2()
        );
        assert!(worst > RSQRT_MAX_ERR - 0.3, "bound is tight: {worst}");
    }

    #[test]
    fn rsqrt_adjacent_inputs_step_back_at_most_one_lsb() {
        for start in [1u32 << 29, 3 << 29, (1 << 31) - (1 << 21)] {
            let mut prev = rsqrt(start);
            for m in start + 1..start + (1 << 21) {
                let y = rsqrt(m);
                assert!(y <= prev + 1, "m = {m:#x}");
                prev = y;
            }
        }
    }

    #[test]
    fn rsqrt_fast_every_input() {
        let mut worst = 0.0f64;
        let mut prev = u32::MAX;
        for m in 1u32 << 13..1 << 15 {
            let got = rsqrt_fast(m);
            let err = (got as f64 - reference(m, 14)).abs();
            worst = worst.max(err);
            assert!(err <= RSQRT_FAST_MAX_ERR, "m = {m}: {got}");
            assert!(got <= prev, "monotone at {m}");
            prev = got;
        }
        assert!(worst > RSQRT_FAST_MAX_ERR - 0.01, "bound is tight: {worst}");
    }

    /// The re-cut table gives the segment formula's result at every input of the domain.
    #[test]
    fn fast_entries_are_the_segments() {
        for m in 1u32 << 13..1 << 15 {
            assert_eq!(rsqrt_fast_in(m), rsqrt_fast_segments(m), "m = {m}");
        }
    }

    #[test]
    fn out_of_domain_saturates() {
        assert_eq!(rsqrt(0), rsqrt(1 << 29));
        assert_eq!(rsqrt(u32::MAX), rsqrt((1 << 31) - 1));
        assert_eq!(rsqrt_fast(0), rsqrt_fast(1 << 13));
        assert_eq!(rsqrt_fast(u32::MAX), rsqrt_fast((1 << 15) - 1));
        assert_eq!(rsqrt(1 << 30), 1 << 30);
        assert_eq!(rsqrt_fast(1 << 14), 1 << 14);
    }
}
