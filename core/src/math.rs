//! Small integer vector helpers shared by the per-frame and per-vertex stages.
//!
//! Nothing here runs per pixel. Products of two Q2.30 numbers are formed in `i64`; where a
//! sum of three such products could pass 2^63 the terms are bounded by construction (unit
//! vectors) or shifted first, as each function says.

use crate::fixed_point::{Unit, UnitVec};
use crate::rom::rsqrt::rsqrt;

/// Raw Q2.30 bits of a unit vector.
pub(crate) type Raw3 = [i32; 3];

/// `[f(a), f(b), f(c)]`, written out. At opt-level "s" (the boards' builds) `array::map`
/// over three elements is a loop through a stack copy: the per-triangle culling path spent
/// about 20 instructions on each such map on Cortex-M4F (more on M0), where the three calls
/// written out cost a few loads.
#[inline(always)]
pub(crate) fn map3<T, U>([a, b, c]: [T; 3], mut f: impl FnMut(T) -> U) -> [U; 3] {
    [f(a), f(b), f(c)]
}

/// The smallest and the largest of three, written out (see [`map3`]).
#[inline(always)]
pub(crate) fn min_max3<T: Ord + Copy>([a, b, c]: [T; 3]) -> (T, T) {
    (a.min(b).min(c), a.max(b).max(c))
}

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

/// `a . b` of two `i32` vectors, exact, whenever `|a| |b| < 2^63` in raw bits (Cauchy-Schwarz
/// then bounds every partial sum by it): two Q2.30 vectors of length at most 2 (every vector
/// the core builds; the result in Q4.60), or a row of a Q2.30 matrix with entries at most 1
/// and any `i32` vector (below 3 * 2^61).
#[inline]
pub(crate) fn dot60(a: &Raw3, b: &Raw3) -> i64 {
    mul_i32(a[0], b[0]) + mul_i32(a[1], b[1]) + mul_i32(a[2], b[2])
}

/// `a . b` of two Q2.30 vectors, rounded to Q2.30.
#[inline]
pub(crate) fn dot30(a: &Raw3, b: &Raw3) -> i32 {
    sat_i32(round_shift(dot60(a, b), 30))
}

/// `a * b`, the exact 64-bit product of two 32-bit operands.
///
/// ARMv6-M (Cortex-M0/M0+) has no 32 x 32 -> 64 multiply, and LLVM lowers this product to
/// `__aeabi_lmul`, a full 64 x 64 one: 37 instructions plus the call's moves, and in a
/// `torus240` frame on Cortex-M0 the set-up's products made that way were 20 % of all
/// instructions. Four 16 x 16 -> 32 `muls` inline take about 20. Targets with the
/// instruction (`umull` on Cortex-M3 and up, every host) get the plain product. ARMv6-M is
/// told apart as the ARM target without 32-bit atomics (no `ldrex`/`strex`; `cfg` has no
/// stable name for the architecture): ARMv8-M Baseline, which has them but no `umull`
/// either, gets the library call, which is as exact.
#[inline(always)]
pub(crate) const fn mul_u32(a: u32, b: u32) -> u64 {
    if THUMB1 {
        mul_u32_halves(a, b)
    } else {
        a as u64 * b as u64
    }
}

/// ARMv6-M: no 32 x 32 -> 64 multiply (see [`mul_u32`]).
pub(crate) const THUMB1: bool = cfg!(all(target_arch = "arm", not(target_has_atomic = "32")));

/// `x.leading_zeros()`. ARMv6-M has no `clz`: there the count is a call to the library's
/// `__clzsi2` (its generic loop, and twice for a 64-bit word), which took 73 instructions a
/// vertex on Cortex-M0 in `normalize64`; five halvings inline take about 20.
#[inline(always)]
pub(crate) const fn leading_zeros32(x: u32) -> u32 {
    if THUMB1 {
        leading_zeros_halving(x)
    } else {
        x.leading_zeros()
    }
}

/// [`leading_zeros32`] of a 64-bit word.
#[inline(always)]
pub(crate) const fn leading_zeros64(x: u64) -> u32 {
    if THUMB1 {
        leading_zeros64_halving(x)
    } else {
        x.leading_zeros()
    }
}

/// [`leading_zeros_halving`] of a 64-bit word: of its high word, or of its low one past 32.
#[inline(always)]
pub(crate) const fn leading_zeros64_halving(x: u64) -> u32 {
    let hi = (x >> 32) as u32;
    if hi != 0 {
        leading_zeros_halving(hi)
    } else {
        32 + leading_zeros_halving(x as u32)
    }
}

/// The leading zeros of `x` by halving the range of the top bit: what ARMv6-M runs (and the
/// test, on every target).
#[inline(always)]
pub(crate) const fn leading_zeros_halving(x: u32) -> u32 {
    let (mut v, mut n) = (x, 0);
    if v >> 16 == 0 {
        n += 16;
        v <<= 16;
    }
    if v >> 24 == 0 {
        n += 8;
        v <<= 8;
    }
    if v >> 28 == 0 {
        n += 4;
        v <<= 4;
    }
    if v >> 30 == 0 {
        n += 2;
        v <<= 2;
    }
    // The top two bits of v: 1x -> no more zeros, 01 -> one, 00 (only for x = 0, after 30) ->
    // two, so 32 in all.
    n + 2u32.saturating_sub(v >> 30)
}

/// [`mul_u32`] from 16-bit halves: what ARMv6-M runs (and the tests, on every target).
#[inline(always)]
const fn mul_u32_halves(a: u32, b: u32) -> u64 {
    let (a0, a1) = (a & 0xFFFF, a >> 16);
    let (b0, b1) = (b & 0xFFFF, b >> 16);
    // Each partial product is below 2^32; the middle two may carry out of their sum, and
    // the low word out of its.
    let (mid, carry) = (a0 * b1).overflowing_add(a1 * b0);
    let (lo, c) = (a0 * b0).overflowing_add(mid << 16);
    // The high word of a product below 2^64: no overflow.
    let hi = a1 * b1 + (mid >> 16) + ((carry as u32) << 16) + c as u32;
    ((hi as u64) << 32) | lo as u64
}

/// `a * b` of two `i32`, exact (see [`mul_u32`]).
#[inline(always)]
pub(crate) const fn mul_i32(a: i32, b: i32) -> i64 {
    if THUMB1 {
        mul_i32_halves(a, b)
    } else {
        a as i64 * b as i64
    }
}

/// [`mul_i32`] from signed 16-bit halves (ARMv6-M; tested everywhere): `a = 2^16 ah + al`
/// with `al` in `0..2^16` and `ah = a >> 16`, the same for `b`. The four partial products
/// fit 32-bit words as they are (`|ah bl|`, `|al bh|` below 2^31, `|ah bh|` at most 2^30,
/// `al bl` below 2^32 unsigned), so no magnitude is taken and no sign restored: the
/// magnitudes' product and its sign were about 30 instructions, 18 times a vertex.
#[inline(always)]
const fn mul_i32_halves(a: i32, b: i32) -> i64 {
    let (al, ah) = (a & 0xFFFF, a >> 16);
    let (bl, bh) = (b & 0xFFFF, b >> 16);
    let lo = (al as u32 * bl as u32) as i64;
    let mid = (ah * bl) as i64 + (al * bh) as i64;
    (((ah * bh) as i64) << 32) + (mid << 16) + lo
}

/// `a * b` for `a < 2^24` and `b < 2^21` (a product below 2^45), exact: on ARMv6-M three
/// 32-bit `muls` ([`mul_24_21_halves`]), not [`mul_u32`]'s four. (The power function's
/// interpolations: a table step below 2^24 times an offset below 2^21, twice an exact-tier
/// pixel with a highlight.)
#[inline(always)]
pub(crate) const fn mul_24_21(a: u32, b: u32) -> u64 {
    debug_assert!(a < 1 << 24 && b < 1 << 21);
    if THUMB1 {
        mul_24_21_halves(a, b)
    } else {
        a as u64 * b as u64
    }
}

/// [`mul_24_21`] from 16-bit halves (ARMv6-M; tested everywhere): `a = 2^16 ah + al`, `b =
/// 2^16 bh + bl`, so `a b = al bl + 2^16 (ah b + al bh)`, where `al bl < 2^32`, `ah b < 2^8
/// 2^21` and `al bh < 2^16 2^5`: the middle sum fits a `u32`.
#[inline(always)]
const fn mul_24_21_halves(a: u32, b: u32) -> u64 {
    let (al, ah) = (a & 0xFFFF, a >> 16);
    let (bl, bh) = (b & 0xFFFF, b >> 16);
    (al * bl) as u64 + (((ah * b + al * bh) as u64) << 16)
}

/// `a * b` for `|a| <= 2^15` (a short offset) and any `i32` `b`, exact: on ARMv6-M two
/// 32-bit `muls` ([`mul_short_halves`]), not the four of [`mul_i32`].
#[inline(always)]
pub(crate) const fn mul_short(a: i32, b: i32) -> i64 {
    if THUMB1 {
        mul_short_halves(a, b)
    } else {
        a as i64 * b as i64
    }
}

/// [`mul_short`] from `b`'s halves (ARMv6-M; tested everywhere): `|a (b >> 16)| <= 2^30`
/// and `|a (b & 0xFFFF)| < 2^31`, so both products fit 32 bits.
#[inline(always)]
const fn mul_short_halves(a: i32, b: i32) -> i64 {
    debug_assert!(a.unsigned_abs() <= 1 << 15);
    (((a * (b >> 16)) as i64) << 16) + (a * (b & 0xFFFF)) as i64
}

/// [`mul_short`] with an unsigned `b`.
#[inline(always)]
pub(crate) const fn mul_short_u(a: i32, b: u32) -> i64 {
    if THUMB1 {
        mul_short_u_halves(a, b)
    } else {
        a as i64 * b as i64
    }
}

/// [`mul_short_u`] from `b`'s halves: `a` times each 16-bit half is below 2^31.
#[inline(always)]
const fn mul_short_u_halves(a: i32, b: u32) -> i64 {
    debug_assert!(a.unsigned_abs() <= 1 << 15);
    (((a * (b >> 16) as i32) as i64) << 16) + (a * (b & 0xFFFF) as i32) as i64
}

/// `a * b` of an `i32` and a `u32`, exact (its magnitude below 2^63; see [`mul_u32`]).
#[inline(always)]
pub(crate) const fn mul_i32_u32(a: i32, b: u32) -> i64 {
    if THUMB1 {
        mul_i32_u32_halves(a, b)
    } else {
        a as i64 * b as i64
    }
}

/// [`mul_i32_u32`] from 16-bit halves (ARMv6-M; tested everywhere): `a = 2^16 ah + al` as in
/// [`mul_i32_halves`], `b = 2^16 bh + bl` unsigned. `ah bl` and `ah bh` are within `2^15 *
/// 2^16` (`i32`s), `al bl` and `al bh` below 2^32 (`u32`s).
#[inline(always)]
const fn mul_i32_u32_halves(a: i32, b: u32) -> i64 {
    let (al, ah) = ((a & 0xFFFF) as u32, a >> 16);
    let (bl, bh) = (b & 0xFFFF, b >> 16);
    let mid = (ah * bl as i32) as i64 + (al * bh) as i64;
    (((ah * bh as i32) as i64) << 32) + (mid << 16) + (al * bl) as i64
}

/// The magnitude `m` of a product `a * b`, with the product's sign.
#[inline(always)]
fn signed(m: u128, a: i64, b: i64) -> i128 {
    if (a ^ b) < 0 {
        -(m as i128)
    } else {
        m as i128
    }
}

/// [`signed`] for a product below 2^63 in magnitude: its `i64`.
#[inline(always)]
const fn signed64(m: u64, a: i64, b: i64) -> i64 {
    if (a ^ b) < 0 {
        -(m as i64)
    } else {
        m as i64
    }
}

/// `a * b` for `a < 2^32` and any `b`: two 32-bit products.
#[inline(always)]
pub(crate) fn mul_u32_u64(a: u32, b: u64) -> u128 {
    mul_u32(a, b as u32) as u128 + ((mul_u32(a, (b >> 32) as u32) as u128) << 32)
}

/// `a * b`, exact. Every set-up product goes through here or [`mul_i32`]: a 128-bit product
/// written as such is expanded by LLVM into a chain of 64 x 64 library products on
/// Cortex-M0. The tests are on magnitudes, not bit lengths: `leading_zeros` is itself a
/// library call on ARMv6-M (`__clzsi2`, 4.1 M of a 28.7 M-instruction `sphere240` frame
/// once).
#[inline]
pub(crate) fn mul_wide(a: i64, b: i64) -> i128 {
    if THUMB1 {
        mul_wide_pieces(a, b)
    } else {
        mul_wide_native(a, b)
    }
}

/// [`mul_wide`] from [`mul_u32`] products on the magnitudes: one when both are below 2^32,
/// two when one is, four otherwise (Cortex-M0: each an inline 16-bit split).
#[inline]
fn mul_wide_pieces(a: i64, b: i64) -> i128 {
    let (ua, ub) = (a.unsigned_abs(), b.unsigned_abs());
    let m = match (ua >> 32 == 0, ub >> 32 == 0) {
        (true, true) => mul_u32(ua as u32, ub as u32) as u128,
        (true, false) => mul_u32_u64(ua as u32, ub),
        (false, true) => mul_u32_u64(ub as u32, ua),
        (false, false) => mul_u64(ua, ub),
    };
    // Below 2^126: the magnitude fits an i128, and so does its negation.
    signed(m, a, b)
}

/// [`mul_wide`] where a 32 x 32 -> 64 multiply is one instruction: one 64-bit product when
/// one operand is below 2^31 and the other below 2^32 (the product is then below 2^63), two
/// ([`mul_31_64`]) when one is below 2^31, a 128-bit product otherwise.
#[inline]
fn mul_wide_native(a: i64, b: i64) -> i128 {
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

/// `a * b` for `|a| <= 2^31` and `|b| < 2^32`, exact (below 2^63): the span starts'
/// products, inline (on ARMv6-M from [`mul_u32`] on the magnitudes: an out-of-line
/// [`mul_wide`] there cost more than the library product it replaced).
#[inline(always)]
pub(crate) const fn mul_31_32(a: i64, b: i64) -> i64 {
    debug_assert!(a.unsigned_abs() <= 1 << 31 && b.unsigned_abs() < 1 << 32);
    if THUMB1 {
        mul_31_32_pieces(a, b)
    } else {
        a * b
    }
}

/// `v` saturated to an `i32`: `v.clamp(i32::MIN as i64, i32::MAX as i64) as i32`, with the
/// in-range case tested first on the word pair (the high word is the low word's sign). The
/// clamp as written compiles to two 64-bit comparisons and selects: in the Phong span start,
/// where five such clamps never bind, they were about 60 instructions a span on Cortex-M4F.
#[inline(always)]
pub(crate) fn sat_i32(v: i64) -> i32 {
    let lo = v as i32;
    if lo as i64 == v {
        lo
    } else if v < 0 {
        i32::MIN
    } else {
        i32::MAX
    }
}

/// `a . l` for `a` an `i32` vector (an attribute at a span's start) and `l` a unit vector in
/// Q2.30 (`|l| <= 2^30 + 2`), exact in an `i64`: by Cauchy-Schwarz every partial sum is at
/// most `|a| |l| <= sqrt(3) 2^31 (2^30 + 2) < 2^62`, so no 128-bit sum is needed (on
/// ARMv6-M three inline signed-halves products and 64-bit adds).
#[inline(always)]
pub(crate) fn dot_unit(a: &[i32; 3], l: &Raw3) -> i64 {
    mul_i32(a[0], l[0]) + mul_i32(a[1], l[1]) + mul_i32(a[2], l[2])
}

/// `a * b` for `|b| < 2^32` and a product below 2^63 (the caller's bound), exact: inline
/// 32-bit pieces on ARMv6-M when `|a| <= 2^31` (the exact tier's per-pixel operands nearly
/// always are), the library product otherwise.
#[inline(always)]
pub(crate) fn mul_small(a: i64, b: i64) -> i64 {
    if !THUMB1 {
        a * b
    } else if a.unsigned_abs() <= 1 << 31 {
        mul_31_32(a, b)
    } else {
        mul_i64_cold(a, b)
    }
}

/// `a * b`, the library's 64-bit product, out of line: the rare operands of [`mul_small`]
/// and [`mul_u64_small`] on ARMv6-M. (Written in place, the compiler computed the library
/// product beside the inline one and chose between them, so the exact tier's pixel loop
/// called `__aeabi_lmul` every pixel; it does not speculate a call to this.)
#[cold]
#[inline(never)]
fn mul_i64_cold(a: i64, b: i64) -> i64 {
    a * b
}

/// `a * b` for `b < 2^32` and a product below 2^64 (the caller's bound), exact: one inline
/// 32 x 32 -> 64 product on ARMv6-M when `a < 2^32`, the library product otherwise.
#[inline(always)]
pub(crate) const fn mul_u64_small(a: u64, b: u32) -> u64 {
    if !THUMB1 {
        a * b as u64
    } else if a < 1 << 32 {
        mul_u32(a as u32, b)
    } else {
        mul_u64_cold(a, b)
    }
}

/// [`mul_i64_cold`] for [`mul_u64_small`]'s unsigned words.
#[cold]
#[inline(never)]
const fn mul_u64_cold(a: u64, b: u32) -> u64 {
    a * b as u64
}

/// [`mul_31_32`] from one [`mul_u32`] on the magnitudes (ARMv6-M; tested everywhere).
#[inline(always)]
const fn mul_31_32_pieces(a: i64, b: i64) -> i64 {
    // |a b| < 2^63: the magnitude fits an i64, and so does its negation.
    signed64(
        mul_u32(a.unsigned_abs() as u32, b.unsigned_abs() as u32),
        a,
        b,
    )
}

/// `a * b` for `|a| <= 2^31` and any `b`, exact, as two 32 x 32 -> 64 products (`b` split in
/// 32-bit halves: `|a * hi| <= 2^62`, `|a * lo| < 2^63`) instead of a 128-bit one.
#[inline(always)]
pub(crate) fn mul_31_64(a: i64, b: i64) -> i128 {
    debug_assert!(a.unsigned_abs() <= 1 << 31);
    if THUMB1 {
        return mul_31_64_pieces(a, b);
    }
    let (hi, lo) = (b >> 32, (b as u64 & 0xFFFF_FFFF) as i64);
    (((a * hi) as i128) << 32) + (a * lo) as i128
}

/// `a * b` for `|a| <= 2^31` and a product below 2^63 in magnitude (the caller's bound),
/// exact: [`mul_31_64`] with an `i64` result, for the set-up's cross terms (a 34-bit
/// attribute difference times a 25-bit coordinate difference), inline.
#[inline(always)]
pub(crate) fn mul_31_63(a: i64, b: i64) -> i64 {
    debug_assert!(a.unsigned_abs() <= 1 << 31);
    debug_assert!(a as i128 * b as i128 == (a as i128 * b as i128) as i64 as i128);
    if THUMB1 {
        mul_31_63_pieces(a, b)
    } else {
        a * b
    }
}

/// `a * k` modulo 2^64 (a [`Walk`](crate::raster::plane::Walk)'s steps over `k` pixels):
/// `wrapping_mul`, which ARMv6-M runs as a call to `__aeabi_lmul`, written as its pieces
/// inline: one [`mul_u32`] and one 32-bit product.
#[inline(always)]
pub(crate) fn mul_lo(a: i64, k: u32) -> i64 {
    if THUMB1 {
        mul_lo_pieces(a, k)
    } else {
        a.wrapping_mul(k as i64)
    }
}

/// `a * b` modulo 2^64 (the span-start lattice's products, [`crate::raster::starts`]):
/// `wrapping_mul`, which ARMv6-M runs as a call to `__aeabi_lmul`, inline there as one
/// [`mul_u32`] of the low words and two 32-bit products for the cross terms' low words.
#[inline(always)]
pub(crate) fn mul_mod(a: i64, b: i64) -> i64 {
    if THUMB1 {
        mul_mod_out(a, b)
    } else {
        a.wrapping_mul(b)
    }
}

/// [`mul_mod`] from its pieces (ARMv6-M; tested everywhere): `a = 2^32 ah + al`, `b = 2^32
/// bh + bl`, and modulo 2^64 only `al bl` and the low words of `al bh + ah bl` count.
#[inline(always)]
fn mul_mod_pieces(a: i64, b: i64) -> i64 {
    let (al, ah) = (a as u32, (a >> 32) as u32);
    let (bl, bh) = (b as u32, (b >> 32) as u32);
    let cross = al.wrapping_mul(bh).wrapping_add(ah.wrapping_mul(bl));
    mul_u32(al, bl).wrapping_add((cross as u64) << 32) as i64
}

/// [`mul_mod`] by an `i32` (a slope, a cursor move, a lattice value): `b`'s high word is
/// its sign, so the cross term is `ah bl` less `al` where `b < 0`.
#[inline(always)]
pub(crate) fn mul_mod_i32(a: i64, b: i32) -> i64 {
    if THUMB1 {
        mul_mod_i32_out(a, b)
    } else {
        a.wrapping_mul(b as i64)
    }
}

/// [`mul_mod`]'s pieces out of line: its callers are per piece, not per pixel or span, and
/// inline at each of their twenty-odd sites the pieces were a kilobyte of flash.
#[inline(never)]
fn mul_mod_out(a: i64, b: i64) -> i64 {
    mul_mod_pieces(a, b)
}

/// [`mul_mod_i32`]'s pieces out of line (as [`mul_mod_out`]).
#[inline(never)]
fn mul_mod_i32_out(a: i64, b: i32) -> i64 {
    mul_mod_i32_pieces(a, b)
}

/// [`mul_mod_i32`] from its pieces (ARMv6-M; tested everywhere).
#[inline(always)]
fn mul_mod_i32_pieces(a: i64, b: i32) -> i64 {
    let (al, ah) = (a as u32, (a >> 32) as u32);
    let bl = b as u32;
    let mut cross = ah.wrapping_mul(bl);
    if b < 0 {
        cross = cross.wrapping_sub(al);
    }
    mul_u32(al, bl).wrapping_add((cross as u64) << 32) as i64
}

/// [`mul_lo`] from its pieces (ARMv6-M; tested everywhere): `a = 2^32 hi + lo`, and modulo
/// 2^64 only the low word of `hi * k` counts.
#[inline(always)]
fn mul_lo_pieces(a: i64, k: u32) -> i64 {
    let lo = mul_u32(a as u32, k);
    let hi = ((a >> 32) as u32).wrapping_mul(k);
    lo.wrapping_add((hi as u64) << 32) as i64
}

/// [`mul_31_63`] from two [`mul_u32`] on the magnitudes (ARMv6-M; tested everywhere): the
/// high piece's low word is all the product below 2^63 keeps of it. A short `a` (below
/// 2^16: a plane's coordinate difference in 1/256 px, for a triangle under 256 px across,
/// so nearly every one) takes two 16 x 16-bit products for the low word's, not four (in
/// `Plane::new`, sixteen such products a drawn triangle).
#[inline(always)]
fn mul_31_63_pieces(a: i64, b: i64) -> i64 {
    let (ua, ub) = (a.unsigned_abs() as u32, b.unsigned_abs());
    let hi = ua.wrapping_mul((ub >> 32) as u32);
    let lo = if ua >> 16 == 0 {
        // ua * (2^16 b1 + b0) for the low word's halves: each product below 2^32.
        let (b0, b1) = (ub as u32 & 0xFFFF, (ub as u32) >> 16);
        (ua * b0) as u64 + (((ua * b1) as u64) << 16)
    } else {
        mul_u32(ua, ub as u32)
    };
    signed64(lo.wrapping_add((hi as u64) << 32), a, b)
}

/// [`mul_31_64`] from two [`mul_u32`] on the magnitudes (ARMv6-M; tested everywhere).
#[inline(always)]
fn mul_31_64_pieces(a: i64, b: i64) -> i128 {
    signed(mul_u32_u64(a.unsigned_abs() as u32, b.unsigned_abs()), a, b)
}

/// `a * b` of two `u64`, the exact 128-bit product, from four 32-bit ones.
#[inline]
pub(crate) fn mul_u64(a: u64, b: u64) -> u128 {
    let (a0, a1) = (a as u32, (a >> 32) as u32);
    let (b0, b1) = (b as u32, (b >> 32) as u32);
    let mid = mul_u32(a0, b1) as u128 + mul_u32(a1, b0) as u128;
    ((mul_u32(a1, b1) as u128) << 64) + (mid << 32) + mul_u32(a0, b0) as u128
}

/// `x / 2^s`, rounded to nearest (halves up). `s` in 1..=62.
///
/// From `q = floor(x / 2^(s - 1))`: with `x = q 2^(s - 1) + r`, `0 <= r < 2^(s - 1)`,
/// `floor((x + 2^(s - 1)) / 2^s)` is `floor((q + 1) / 2)` (the `r / 2^s` left over is below a
/// half), that is `(q >> 1) + (q & 1)`, which cannot overflow. (The half `1 << (s - 1)` for
/// a variable `s` was a call to `__aeabi_llsl` on ARMv6-M, twice a vertex's normal.)
#[inline]
pub(crate) const fn round_shift(x: i64, s: u32) -> i64 {
    let q = shr64(x, s - 1);
    (q >> 1) + (q & 1)
}

/// `x >> s` (arithmetic) for `s` in 0..64. On ARMv6-M a 64-bit shift by a variable amount
/// is a call to `__aeabi_lasr`; there it is [`shr64_words`], 32-bit shifts inline.
#[inline(always)]
pub(crate) const fn shr64(x: i64, s: u32) -> i64 {
    if THUMB1 {
        shr64_words(x, s)
    } else {
        x >> s
    }
}

/// [`shr64`] from 32-bit words (ARMv6-M; tested everywhere).
#[inline(always)]
const fn shr64_words(x: i64, s: u32) -> i64 {
    let (hi, lo) = ((x >> 32) as i32, x as u32);
    if s >= 32 {
        (hi >> (s - 32)) as i64
    } else if s == 0 {
        x
    } else {
        (((hi >> s) as i64) << 32) | ((lo >> s) | ((hi as u32) << (32 - s))) as i64
    }
}

/// `x >> s` (logical) for `s` in 0..64 (as [`shr64`]: `__aeabi_llsr` on ARMv6-M).
#[inline(always)]
pub(crate) const fn shr64u(x: u64, s: u32) -> u64 {
    if THUMB1 {
        shr64u_words(x, s)
    } else {
        x >> s
    }
}

/// [`shr64u`] from 32-bit words (ARMv6-M; tested everywhere).
#[inline(always)]
const fn shr64u_words(x: u64, s: u32) -> u64 {
    let (hi, lo) = ((x >> 32) as u32, x as u32);
    if s >= 32 {
        (hi >> (s - 32)) as u64
    } else if s == 0 {
        x
    } else {
        (((hi >> s) as u64) << 32) | ((lo >> s) | (hi << (32 - s))) as u64
    }
}

/// `x << s` for `s` in 0..64, modulo 2^64 (as [`shr64`]: `__aeabi_llsl` on ARMv6-M).
#[inline(always)]
pub(crate) const fn shl64(x: u64, s: u32) -> u64 {
    if THUMB1 {
        shl64_words(x, s)
    } else {
        x << s
    }
}

/// [`shl64`] from 32-bit words (ARMv6-M; tested everywhere).
#[inline(always)]
const fn shl64_words(x: u64, s: u32) -> u64 {
    let (hi, lo) = ((x >> 32) as u32, x as u32);
    if s >= 32 {
        ((lo << (s - 32)) as u64) << 32
    } else if s == 0 {
        x
    } else {
        ((((hi << s) | (lo >> (32 - s))) as u64) << 32) | (lo << s) as u64
    }
}

/// Cross product of two integer vectors whose components are below 2^31 in magnitude.
/// Out of line: once a frame or a flat triangle, and its six 128-bit products are about
/// 750 bytes on Cortex-M0 wherever it is inlined.
#[inline(never)]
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
    if let (Ok(x), Ok(y), Ok(z)) = (
        i64::try_from(v[0]),
        i64::try_from(v[1]),
        i64::try_from(v[2]),
    ) {
        return normalize64([x, y, z]);
    }
    let big = v.iter().map(|c| c.unsigned_abs()).max().unwrap_or(0);
    let bits = 128 - big.leading_zeros() as i32; // bit length of the largest component
    let shift = bits - 31; // bring it into [2^30, 2^31): here bits > 64
    normalize_top(v.map(|c| (c >> shift) as i64))
}

/// [`normalize`] of a vector whose components fit an `i64` (every vertex normal): the same
/// shifts and products, without 128-bit words (on Cortex-M0 a `u128` bit length alone is
/// four library calls).
pub(crate) fn normalize64(v: [i64; 3]) -> UnitVec {
    let [a, b, c] = map3(v, |c| c.unsigned_abs());
    let big = a.max(b).max(c);
    // The common case, every vertex normal of a mesh whose normals are unit (or nearly):
    // through a Q2.30 rotation's rows the sums are Q.60, so the largest component (at least
    // 1 / sqrt(3) of the length) has bit length 60 or 61, and the shift below is 29 or 30.
    // Taken here as constants, the same shifts without counting bits or shifting words by a
    // variable amount (about 50 instructions a vertex on Cortex-M0).
    let c = if (1 << 59..1 << 60).contains(&big) {
        map3(v, |c| c >> 29)
    } else if (1 << 60..1 << 61).contains(&big) {
        map3(v, |c| c >> 30)
    } else if big == 0 {
        return [Unit::ZERO; 3];
    } else {
        let bits = 64 - leading_zeros64(big) as i32; // bit length of the largest component
        let shift = bits - 31; // bring it into [2^30, 2^31)
        map3(v, |c| {
            if shift >= 0 {
                shr64(c, shift as u32)
            } else {
                shl64(c as u64, (-shift) as u32) as i64
            }
        })
    };
    normalize_top(c)
}

/// The unit vector of `c`, whose largest component is in [2^30, 2^31). (Inline in its two
/// callers: a frame of its own was 72 bytes of the deepest stack of a draw without a vertex
/// cache, where vertex normals are made as their triangles draw.)
#[inline(always)]
fn normalize_top(c: [i64; 3]) -> UnitVec {
    // |x| < 2^31: each square fits an i64, their sum (< 3 * 2^62) a u64.
    let [x, y, z] = map3(c, |x| mul_i32(x as i32, x as i32) as u64);
    let nn = x + y + z;
    let (m, half) = normalise_shift(nn);
    let r = rsqrt(m) as i64;
    // c_i / sqrt(nn) = c_i * r * 2^-(15 + half) in Q2.30 (see `normalise_shift`).
    // The largest |c_i| is in [2^30, 2^31), so N.N is in [2^60, 3 * 2^62) and `half` is 15
    // (N.N below 2^61), 16 (below 2^63) or 17: the rounding's shift, 15 + half, taken as
    // one of three constants, so that on ARMv6-M it is a few instructions, not a 64-bit
    // shift by a variable amount (about 50 instructions a vertex).
    debug_assert!((15..=17).contains(&half));
    let p = map3(c, |c| mul_i32(c as i32, r as i32));
    // Clamped to [-2, 2) in Q2.30: the range of an `i32`.
    let scaled = |s: u32| unit(map3(p, |p| sat_i32(round_shift(p, s))));
    match half {
        15 => scaled(30),
        16 => scaled(31),
        _ => scaled(32),
    }
}

/// Splits `nn > 0` as `nn = m * 2^(2 * half)` with `m` raw Q2.30 bits in [1/2, 2), so, for
/// `r = rsqrt(m)` (raw Q2.30 bits), the Q2.30 bits of `x / sqrt(nn)` are `x * r * 2^-(15 + half)`.
#[inline]
pub(crate) fn normalise_shift(nn: u64) -> (u32, i32) {
    // The common case, a length within [0.707, 1.41) in Q.60 (bit length 60 or 61): the
    // even shift is 30, without counting bits (a library call on ARMv6-M).
    if (1 << 59..1 << 61).contains(&nn) {
        return ((nn >> 30) as u32, 15);
    }
    // Bit length 62 or 63 (the squared length of a vector brought into [2^30, 2^31) by
    // `normalize64`): the even shift is 32.
    if (1 << 61..1 << 63).contains(&nn) {
        return ((nn >> 32) as u32, 16);
    }
    let bits = 64 - nn.leading_zeros() as i32;
    // m must have bit length 30 or 31: shift by an even amount t with bits - t in {30, 31}.
    let mut t = bits - 31;
    if t & 1 != 0 {
        t += 1;
    }
    let m = if t >= 0 {
        shr64u(nn, t as u32)
    } else {
        shl64(nn, (-t) as u32)
    } as u32;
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

/// The tests' seeded source: one step of Marsaglia's xorshift64 (13, 7, 17) on `state`, and
/// the new state.
#[cfg(test)]
pub(crate) fn xorshift64(state: &mut u64) -> u64 {
    *state ^= *state << 13;
    *state ^= *state >> 7;
    *state ^= *state << 17;
    *state
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `round_shift` is the rounding of the exact quotient (halves up) for every shift, at
    /// and around the halves and at the extremes of an `i64` (where the sum with the half
    /// would overflow, the quotient does not).
    #[test]
    fn round_shift_is_the_rounded_quotient() {
        let mut x = 0x2545_f491_4f6c_dd1d_u64;
        for s in 1..=62u32 {
            let want = |v: i64| ((v as i128 + (1i128 << (s - 1))) >> s) as i64;
            let half = 1i64 << (s - 1);
            for v in [
                0,
                1,
                -1,
                half,
                half - 1,
                -half,
                -half - 1,
                3 * half,
                -3 * half,
            ] {
                assert_eq!(round_shift(v, s), want(v), "{v} >> {s}");
            }
            for v in [i64::MAX, i64::MIN, i64::MAX - half, i64::MIN + half] {
                assert_eq!(round_shift(v, s), want(v), "{v} >> {s}");
            }
            for _ in 0..2_000 {
                let v = xorshift64(&mut x) as i64 >> (xorshift64(&mut x) % 64);
                assert_eq!(round_shift(v, s), want(v), "{v} >> {s}");
            }
        }
    }

    /// The halving count is `leading_zeros` for 0, every power of two, every run of ones
    /// from the top and from the bottom, and seeded words of every bit length, and the
    /// 64-bit form likewise on both words.
    #[test]
    fn leading_zeros_by_halving() {
        let check = |w: u32| {
            assert_eq!(leading_zeros_halving(w), w.leading_zeros(), "{w:#x}");
            assert_eq!(leading_zeros32(w), w.leading_zeros(), "{w:#x}");
            for v in [
                w as u64,
                (w as u64) << 32,
                ((w as u64) << 32) | 1,
                (w as u64) << 7,
            ] {
                assert_eq!(leading_zeros64_halving(v), v.leading_zeros(), "{v:#x}");
                assert_eq!(leading_zeros64(v), v.leading_zeros(), "{v:#x}");
            }
        };
        check(0);
        check(u32::MAX);
        for b in 0..32 {
            for w in [1 << b, (1 << b) - 1, !((1u32 << b) - 1), (1 << b) | 1] {
                check(w);
            }
        }
        let mut x = 0x9e37_79b9_7f4a_7c15_u64;
        for _ in 0..100_000 {
            let w = xorshift64(&mut x);
            check((w as u32) >> (w >> 59));
        }
    }

    /// `normalise_shift`'s fast paths and word shifts give the plain formula's split, at
    /// every bit length (the top one included: a `u64` at or above 2^63).
    #[test]
    fn normalise_shift_is_the_plain_split() {
        let plain = |nn: u64| -> (u32, i32) {
            let bits = 64 - nn.leading_zeros() as i32;
            let t = (bits - 31 + 1) & !1;
            let m = if t >= 0 { nn >> t } else { nn << -t };
            (m as u32, t / 2)
        };
        let mut x = 0x7777_1234_fedc_ba98_u64;
        for bits in 1..=64u32 {
            for k in 0..2000 {
                let top = 1u64 << (bits - 1);
                let nn = match k {
                    0 => top,
                    1 => top | (top - 1),
                    _ => top | (xorshift64(&mut x) & (top - 1)),
                };
                assert_eq!(normalise_shift(nn), plain(nn), "{nn:#x}");
                let (m, _) = normalise_shift(nn);
                assert!((1 << 29..1 << 31).contains(&m), "{nn:#x}: {m:#x}");
            }
        }
    }

    /// The narrow product is the exact one at the edges of its domain and on seeded
    /// operands of every size within it.
    #[test]
    fn narrow_product_is_exact() {
        let (am, bm) = ((1u32 << 24) - 1, (1u32 << 21) - 1);
        for a in [0, 1, 0xFFFF, 0x1_0000, 0x1_FFFF, am - 1, am] {
            for b in [0, 1, 0xFFFF, 0x1_0000, 0x1_FFFF, bm - 1, bm] {
                assert_eq!(mul_24_21_halves(a, b), a as u64 * b as u64, "{a} * {b}");
                assert_eq!(mul_24_21(a, b), a as u64 * b as u64, "{a} * {b}");
            }
        }
        let mut x = 0x1f83_d9ab_fb41_bd6b_u64;
        for k in 0..200_000u32 {
            let r = xorshift64(&mut x);
            let (a, b) = (
                (r as u32 & am) >> (k % 24),
                ((r >> 32) as u32 & bm) >> (k / 24 % 21),
            );
            assert_eq!(mul_24_21_halves(a, b), a as u64 * b as u64, "{a} * {b}");
        }
    }

    /// The signed-halves product is the exact one, at every edge of the `i32` range and on
    /// seeded operands of every size.
    #[test]
    fn signed_halves_product_is_exact() {
        let edges = [
            0,
            1,
            -1,
            0xFFFF,
            0x1_0000,
            -0x1_0000,
            -0xFFFF,
            i32::MAX,
            i32::MIN,
            i32::MIN + 1,
        ];
        for &a in &edges {
            for &b in &edges {
                assert_eq!(mul_i32_halves(a, b), a as i64 * b as i64, "{a} * {b}");
            }
        }
        let mut x = 0x1357_9bdf_2468_ace0_u64;
        for k in 0..200_000 {
            let a = (xorshift64(&mut x) as i32) >> (k % 32);
            let b = (xorshift64(&mut x) as i32) >> ((k / 32) % 32);
            assert_eq!(mul_i32_halves(a, b), a as i64 * b as i64, "{a} * {b}");
        }
        // The signed-by-unsigned product, on the same edges (as `u32` for the second) and
        // seeded words.
        for &a in &edges {
            for b in edges
                .iter()
                .map(|&b| b as u32)
                .chain([u32::MAX, 0x8000_0000])
            {
                assert_eq!(mul_i32_u32_halves(a, b), a as i64 * b as i64, "{a} * {b}");
            }
        }
        for k in 0..200_000 {
            let a = (xorshift64(&mut x) as i32) >> (k % 32);
            let b = (xorshift64(&mut x) as u32) >> ((k / 32) % 32);
            assert_eq!(mul_i32_u32_halves(a, b), a as i64 * b as i64, "{a} * {b}");
        }
    }

    /// The word shifts are the native ones for every shift count, on seeded words.
    #[test]
    fn word_shifts_are_the_native_ones() {
        let mut x = 0x0123_4567_89ab_cdef_u64;
        for k in 0..20_000 {
            let w = match k % 4 {
                0 => xorshift64(&mut x),
                1 => xorshift64(&mut x) >> (k % 64),
                2 => (xorshift64(&mut x) as i64 >> (k % 64)) as u64,
                _ => [0, 1, u64::MAX, 1 << 63, i64::MAX as u64][k % 5],
            };
            for s in 0..64 {
                assert_eq!(shr64_words(w as i64, s), (w as i64) >> s, "{w:#x} >> {s}");
                assert_eq!(shl64_words(w, s), w << s, "{w:#x} << {s}");
                assert_eq!(shr64u_words(w, s), w >> s, "{w:#x} >>> {s}");
            }
        }
    }

    /// The products are exact for operands at every edge of their paths, and on random
    /// ones of every size.
    #[test]
    fn wide_products_are_exact() {
        let edges: [i64; 18] = [
            0,
            1,
            -1,
            (1 << 16) - 1,
            1 << 16,
            -(1 << 16) + 1,
            -(1 << 16),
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
        let check = |a: i64, b: i64| {
            assert_eq!(mul_wide(a, b), a as i128 * b as i128, "{a} * {b}");
            assert_eq!(mul_wide_pieces(a, b), a as i128 * b as i128, "{a} * {b}");
            assert_eq!(mul_wide_native(a, b), a as i128 * b as i128, "{a} * {b}");
            if a.unsigned_abs() <= 1 << 31 {
                assert_eq!(mul_31_64(a, b), a as i128 * b as i128, "{a} * {b}");
                assert_eq!(mul_31_64_pieces(a, b), a as i128 * b as i128, "{a} * {b}");
                let want = a as i128 * b as i128;
                if want.unsigned_abs() < 1 << 63 {
                    assert_eq!(mul_31_63(a, b) as i128, want, "{a} * {b}");
                    assert_eq!(mul_31_63_pieces(a, b) as i128, want, "{a} * {b}");
                }
                if b.unsigned_abs() < 1 << 32 {
                    let want = a as i128 * b as i128;
                    assert_eq!(mul_31_32(a, b) as i128, want, "{a} * {b}");
                    assert_eq!(mul_31_32_pieces(a, b) as i128, want, "{a} * {b}");
                }
            }
            assert_eq!(
                mul_u64(a as u64, b as u64),
                a as u64 as u128 * b as u64 as u128,
                "{a} * {b}"
            );
            assert_eq!(
                mul_lo(a, b as u32),
                a.wrapping_mul(b as u32 as i64),
                "{a} * {b}"
            );
            if b.unsigned_abs() < 1 << 32 && (a as i128 * b as i128).unsigned_abs() < 1 << 63 {
                assert_eq!(mul_small(a, b) as i128, a as i128 * b as i128, "{a} * {b}");
            }
            if (a as u64 as u128 * b as u32 as u128) < 1 << 64 {
                let want = a as u64 as u128 * b as u32 as u128;
                assert_eq!(mul_u64_small(a as u64, b as u32) as u128, want, "{a} * {b}");
            }
            assert_eq!(mul_lo_pieces(a, b as u32), a.wrapping_mul(b as u32 as i64));
            assert_eq!(mul_mod(a, b), a.wrapping_mul(b), "{a} * {b}");
            assert_eq!(mul_mod_pieces(a, b), a.wrapping_mul(b), "{a} * {b}");
            assert_eq!(mul_mod_i32(a, b as i32), a.wrapping_mul(b as i32 as i64));
            assert_eq!(
                mul_mod_i32_pieces(a, b as i32),
                a.wrapping_mul(b as i32 as i64)
            );
            let (a32, b32) = (a as i32, b as i32);
            assert_eq!(mul_i32(a32, b32), a32 as i64 * b32 as i64, "{a32} * {b32}");
            assert_eq!(
                mul_u32(a as u32, b as u32),
                a as u32 as u64 * b as u32 as u64,
                "{a} * {b}"
            );
        };
        for &a in &edges {
            for &b in &edges {
                check(a, b);
            }
        }
        let mut x = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || {
            let x = crate::math::xorshift64(&mut x);
            (x as i64) >> (x % 63)
        };
        for _ in 0..200_000 {
            let (a, b) = (next(), next());
            check(a, b);
        }
    }

    /// The Cortex-M0 product, run on the host: every partial-product carry.
    #[test]
    fn split_product_is_exact() {
        let edges = [
            0,
            1,
            0xFFFF,
            0x1_0000,
            0x8000_0000,
            0x7FFF_FFFF,
            0xFFFF_0001,
            u32::MAX,
        ];
        for a in edges {
            for b in edges {
                assert_eq!(mul_u32_halves(a, b), a as u64 * b as u64, "{a} * {b}");
            }
        }
        let mut x = 0x9e37_79b9_u32;
        for _ in 0..200_000 {
            x ^= x << 13;
            x ^= x >> 17;
            x ^= x << 5;
            let (a, b) = (x, x.rotate_left(11) ^ 0x5bd1_e995);
            assert_eq!(mul_u32_halves(a, b), a as u64 * b as u64, "{a} * {b}");
        }
    }

    /// `dot_unit` equals the 128-bit dot product at its bound's corners (every component at
    /// the ends of `i32` against unit vectors along an axis, a diagonal and rounded up) and on seeded
    /// vectors; the sum is where it would overflow if the bound were wrong.
    #[test]
    fn short_products_are_exact() {
        let mut x = 0x2545_f491_4f6c_dd1d_u64;
        let shorts = [
            -(1 << 15),
            -(1 << 15) + 1,
            -128,
            -1,
            0,
            1,
            127,
            128,
            (1 << 15) - 1,
            1 << 15,
        ];
        let words = [
            i32::MIN,
            i32::MIN + 1,
            -65536,
            -65535,
            -1,
            0,
            1,
            65535,
            65536,
            i32::MAX,
        ];
        let check = |a: i32, b: i32| {
            assert_eq!(mul_short_halves(a, b), a as i64 * b as i64, "{a} {b}");
            assert_eq!(
                mul_short_u_halves(a, b as u32),
                a as i64 * b as u32 as i64,
                "{a} {b}"
            );
        };
        for &a in &shorts {
            for &b in &words {
                check(a, b);
            }
        }
        for _ in 0..100_000 {
            let r = xorshift64(&mut x);
            let a = ((r >> 40) as i32 % (1 << 15)).clamp(-(1 << 15), 1 << 15);
            check(a, r as i32);
        }
    }

    #[test]
    fn sat_i32_is_the_clamp() {
        let clamp = |v: i64| v.clamp(i32::MIN as i64, i32::MAX as i64) as i32;
        let (lo, hi) = (i32::MIN as i64, i32::MAX as i64);
        for v in [
            i64::MIN,
            i64::MIN + 1,
            lo - 1,
            lo,
            lo + 1,
            -1,
            0,
            1,
            hi - 1,
            hi,
            hi + 1,
        ]
        .into_iter()
        .chain([
            i64::MAX - 1,
            i64::MAX,
            1 << 32,
            -(1 << 32),
            (1 << 32) - 1,
            1 - (1 << 32),
        ]) {
            assert_eq!(sat_i32(v), clamp(v), "{v}");
        }
        let mut x = 0x9e37_79b9_7f4a_7c15_u64;
        for _ in 0..100_000 {
            let r = xorshift64(&mut x);
            // Every magnitude: shifted right by 0 to 63 bits.
            let v = (r as i64) >> (r % 64);
            assert_eq!(sat_i32(v), clamp(v), "{v}");
        }
    }

    #[test]
    fn dot_unit_is_exact() {
        let one = 1i32 << 30;
        let d = 619_925_131; // 2^30 / sqrt(3), rounded up
        let units: [Raw3; 6] = [
            [one, 0, 0],
            [0, -one, 0],
            [d, d, d],
            [-d, d, -d],
            [one, 1, 1],
            [0, 0, 0],
        ];
        let reference =
            |a: &[i32; 3], l: &Raw3| -> i128 { (0..3).map(|i| a[i] as i128 * l[i] as i128).sum() };
        let (lo, hi) = (i32::MIN, i32::MAX);
        for sx in [lo, hi, 0, hi - 1] {
            for sy in [lo, hi, 1] {
                for sz in [lo, hi, -1] {
                    let a = [sx, sy, sz];
                    for l in &units {
                        assert_eq!(dot_unit(&a, l) as i128, reference(&a, l), "{a:?} . {l:?}");
                    }
                }
            }
        }
        let mut x = 0x2545_f491_4f6c_dd1d_u64;
        for _ in 0..100_000 {
            let x = crate::math::xorshift64(&mut x);
            let a = [0, 21, 42].map(|s| (x >> s) as i32);
            let l = units[(x % 5) as usize];
            assert_eq!(dot_unit(&a, &l) as i128, reference(&a, &l), "{a:?} . {l:?}");
        }
    }

    /// The 64-bit path of `normalize` and its 128-bit one agree: a vector scaled by 2^40
    /// (past an `i64`) is shifted back to the very same top bits (a small one's are shifted
    /// up by the 64-bit path), so its unit vector must be the same, for vectors of every size.
    #[test]
    fn normalize_paths_agree() {
        let mut x = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            let x = crate::math::xorshift64(&mut x);
            (x as i64) >> (x % 62)
        };
        for _ in 0..50_000 {
            let v = [next(), next(), next()];
            let wide = v.map(|c| (c as i128) << 40);
            assert_eq!(normalize(wide), normalize64(v), "{v:?}");
            assert_eq!(normalize(v.map(|c| c as i128)), normalize64(v), "{v:?}");
        }
        assert_eq!(normalize64([0; 3]), [Unit::ZERO; 3]);
    }

    /// `normalize64` with its shifts as the general case works them out (the bit length of
    /// the largest component, then `15 + half`), none taken as constants: what the common
    /// cases' constant shifts must equal.
    fn normalize64_general(v: [i64; 3]) -> UnitVec {
        let big = v.iter().map(|c| c.unsigned_abs()).max().unwrap_or(0);
        if big == 0 {
            return [Unit::ZERO; 3];
        }
        let shift = 64 - big.leading_zeros() as i32 - 31;
        let c = v.map(|c| if shift >= 0 { c >> shift } else { c << -shift });
        let nn: u64 = c.iter().map(|&c| (c * c) as u64).sum();
        let (m, half) = normalise_shift(nn);
        let r = crate::rom::rsqrt::rsqrt(m) as i64;
        let s = (15 + half) as u32;
        unit(c.map(|c| {
            let q = (c * r) >> (s - 1);
            sat_i32((q >> 1) + (q & 1))
        }))
    }

    /// The common cases of `normalize64` (the largest component of bit length 60 or 61, a
    /// unit normal through a rotation; `N.N` of the shifted vector split with `half` 15, 16
    /// or 17) are the general case's shifts: vectors around each boundary of those ranges, and
    /// random ones of every size.
    #[test]
    fn normalize64_common_cases_are_the_general_shifts() {
        let check = |v: [i64; 3]| assert_eq!(normalize64(v), normalize64_general(v), "{v:?}");
        let mut x = 0x51af_d7ed_558c_cd1b_u64;
        for _ in 0..40_000 {
            let r = crate::math::xorshift64(&mut x);
            let big_bits = 57 + (r % 6) as u32; // bit lengths 57..=62 around 60 and 61
            let top = (r >> 8) & ((1 << (big_bits - 1)) - 1);
            let big = ((1u64 << (big_bits - 1)) | top) as i64;
            let o = crate::math::xorshift64(&mut x);
            let (y, z) = (
                (o as i64) >> (64 - big_bits),
                ((o << 17) as i64) >> (64 - big_bits),
            );
            let sign = if r & 4 != 0 { -1 } else { 1 };
            check([sign * big, y, z]);
            let v = crate::math::xorshift64(&mut x);
            check([0, 21, 42].map(|s| ((v << s) as i64) >> (v % 63)));
        }
        for b in [59, 60, 61] {
            let e = 1i64 << b;
            for d in [-1, 0, 1] {
                check([e + d, 0, 0]);
                check([-(e + d), e / 2, -(e / 3)]);
                check([e + d, e + d, e + d]);
            }
        }
    }
}
