//! Plane equations: an attribute that is linear in screen space over a triangle.
//!
//! The gradients carry [`G`] extra fraction bits, so a span's start value is the plane's
//! exact value at its first pixel centre (rounded once) and a 4096-pixel span stepped with
//! them drifts by less than 2^-12 of the attribute's LSB.

use crate::math::{map3, mul_31_63, mul_31_64, mul_short, mul_short_u};

/// Extra fraction bits of a gradient: a 4096-pixel span stepped with them drifts by under
/// 2^-(G - 13) of the attribute's LSB.
pub(crate) const G: u32 = 24;

/// `a(X, Y) = a0 + gx (X - x0) + gy (Y - y0)`, `X`, `Y` in 1/256 px.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Plane {
    a0: i64,
    x0: i64,
    y0: i64,
    /// Change per pixel, with `G` extra fraction bits. Held in 128 bits so no triangle, not
    /// even a needle one sub-pixel wide, saturates them; steppers take [`Plane::step_x`].
    gx: i128,
    gy: i128,
}

/// The drawn triangle's screen geometry, shared by all its planes.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Basis {
    /// The vertices in 1/256 px, inside the guard band (below 2^24 in magnitude), so in
    /// `i32` words: as `i64`s they were 24 bytes more of every drawn piece's stack.
    pub x: [i32; 3],
    pub y: [i32; 3],
    /// Twice the signed area, in (1/256 px)^2; non-zero for a basis that planes are made on.
    pub area2: i64,
    /// `2^recip_shift / |area2|` in [2^62, 2^63]: one division per triangle, so each plane
    /// costs two multiplies instead of two 128-bit divisions (which dominated the set-up).
    recip: u64,
    recip_shift: u32,
}

/// Twice the signed area of a screen triangle, in (1/256 px)^2: below 2^51 in magnitude for
/// coordinates within the guard band (differences below 2^25).
#[inline]
pub(crate) fn area2(x: [i64; 3], y: [i64; 3]) -> i64 {
    // The differences fit an `i32` (below 2^25): two 32 x 32 -> 64-bit products, inline
    // pieces on ARMv6-M, where an `i64` product is a call to `__aeabi_lmul`.
    let d = |a: i64, b: i64| -> i32 {
        debug_assert!((a - b).unsigned_abs() < 1 << 25);
        (a - b) as i32
    };
    crate::math::mul_i32(d(x[1], x[0]), d(y[2], y[0]))
        - crate::math::mul_i32(d(x[2], x[0]), d(y[1], y[0]))
}

/// `(floor(2^(62 + L) / a), L)` for `0 < a < 2^62` of bit length `L`: the quotient is in
/// `[2^62, 2^63]`.
///
/// Below 2^32 (nearly every triangle) by [`reciprocal32`]; above, by binary long division,
/// one quotient bit per step, in 64-bit words: the remainder stays below `a`, so its double
/// fits. Both are exactly the `u128` division they replace, which Cortex-M0 ran as an
/// inlined 128-bit loop of about 6 000 instructions per triangle (a quarter of a drawn
/// triangle's set-up).
pub(crate) fn reciprocal(a: u64) -> (u64, u32) {
    debug_assert!(a > 0 && a < 1 << 62);
    let bits = 64 - crate::math::leading_zeros64(a);
    if let Ok(a) = u32::try_from(a) {
        return (reciprocal32(a, bits), bits);
    }
    // The numerator's top bits, 2^L, give the first quotient digit: 1, or 2 for a power of
    // two (2^L / a is in (1, 2]).
    let mut q = if a << 1 == 1 << bits { 2 } else { 1 };
    let mut r = (1u64 << bits) - q * a;
    // Then 62 more bits, each from the doubled remainder.
    for _ in 0..62 {
        r <<= 1;
        q <<= 1;
        if r >= a {
            r -= a;
            q |= 1;
        }
    }
    (q, bits)
}

/// [`reciprocal`]'s quotient for `a < 2^32` (of bit length `bits`): every triangle of up to
/// 32 768 px^2, so nearly every one on a small screen. With `an = a 2^(32 - bits)` in
/// [2^31, 2^32) the quotient is `floor(2^94 / an)`: the ROM reciprocal's mantissa `y0`
/// (`2^63 / an` within 1.26), one Newton step in 32 x 32-bit products, then the exact
/// remainder, which moves the quotient by the few units the estimate is off. (The long
/// division of [`reciprocal`], in 32-bit words, cost 1 000 instructions a triangle on
/// Cortex-M0.)
fn reciprocal32(a: u32, bits: u32) -> u64 {
    use crate::math::{mul_31_32, mul_u32, mul_u32_u64};
    if a & (a - 1) == 0 {
        // 2^(62 + L) / 2^(L - 1).
        return 1 << 63;
    }
    let an = a << (32 - bits);
    let (y0, _) = crate::rom::recip::recip(an);
    // |2^63 / an - y0| <= 1.26, so e0 = 2^63 - y0 an is below 1.26 * 2^32 in magnitude.
    let e0 = (1u64 << 63).wrapping_sub(mul_u32(y0, an)) as i64;
    // 2^94 / an = 2^31 y0 + e0 2^31 / an, and 2^31 / an is y0 / 2^32 within 1.26 / 2^32:
    // the step is off by a few units (the truncations and e0 * 1.26 / 2^32).
    let step = mul_31_32(e0 >> 2, y0 as i64) >> 30;
    let mut q = ((y0 as u64) << 31).wrapping_add(step as u64);
    // The remainder 2^94 - q an is within a few an of 0: exact in an i64.
    let mut r = ((1u128 << 94).wrapping_sub(mul_u32_u64(an, q))) as i64;
    let an = an as i64;
    while r < 0 {
        q -= 1;
        r += an;
    }
    while r >= an {
        q += 1;
        r -= an;
    }
    q
}

/// `m >> s` for `m < 2^123` (a numerator's magnitude times a reciprocal) and `s` in 31..=81
/// ([`Basis::per_pixel`]'s shifts): for `s` in 32..64 (every triangle of 2^-7 to 2^17 px^2)
/// from the top three words, each by one 32-bit shift; others by the 128-bit shift.
#[inline(always)]
fn shr_words(m: u128, s: u32) -> u128 {
    let t = s.wrapping_sub(32);
    if t >= 32 {
        return shr_wide(m, s);
    }
    let [w1, w2, w3] = [(m >> 32) as u32, (m >> 64) as u32, (m >> 96) as u32];
    // `x << (32 - t)` as `(x << 1) << (31 - t)`, which is 0, not an overflow, for t = 0.
    let up = |x: u32| (x << 1) << (31 - t);
    let lo = (w1 >> t) | up(w2);
    let mid = (w2 >> t) | up(w3);
    let hi = w3 >> t;
    ((hi as u128) << 64) | ((mid as u128) << 32) | lo as u128
}

/// [`shr_words`] for the other shifts (a triangle below 2^-7 px^2 or past 2^17), out of
/// line: LLVM makes a variable 128-bit shift through a 32-byte copy on the stack, which
/// inlined deepened every draw's stack by 104 bytes on Cortex-M0.
#[cold]
#[inline(never)]
fn shr_wide(m: u128, s: u32) -> u128 {
    m >> s
}

impl Basis {
    /// (Inline: with the clipped polygons' pieces as a second caller it was called out of
    /// line, its 72-byte result then copied into the piece by `memcpy`.)
    #[inline(always)]
    pub fn new(x: [i32; 3], y: [i32; 3]) -> Basis {
        let area2 = area2(map3(x, |c| c as i64), map3(y, |c| c as i64));
        // |area2| < 2^51 (coordinates within the guard band), so the shift is at most 113.
        let a = area2.unsigned_abs().max(1);
        let (recip, bits) = reciprocal(a);
        let recip_shift = 62 + bits;
        Basis {
            x,
            y,
            area2,
            recip,
            recip_shift,
        }
    }

    /// The pixel whose square holds the first vertex: where a triangle's [`Cursor`] and
    /// [`Walk`]s start (inside the guard band, so `Plane::at_fine` is defined there).
    pub fn anchor(&self) -> (i64, i64) {
        (self.x[0] as i64 >> 8, self.y[0] as i64 >> 8)
    }

    /// `num * 2^(8 + G) / |area2|` as `floor(num recip / 2^s)`, with the area's sign;
    /// `|num| < 2^60`, so the product with the reciprocal (at most 2^63) stays inside an
    /// i128. Relative error below 2^-61.
    #[inline(always)]
    fn per_pixel(&self, num: i64) -> i128 {
        // On magnitudes (|num| < 2^60, recip <= 2^63: one 64 x 64 -> 128 product): for a
        // negative numerator floor(-m / 2^s) is -ceil(m / 2^s), so the result is the
        // magnitude's quotient rounded down (num >= 0) or up (num < 0), negative where `num`
        // and the area differ in sign. The quotient is by whole words and one 32-bit shift a
        // word ([`shr_words`]): the signed 128-bit shift and its two 128-bit negations were
        // a fifth of `Plane::new` on Cortex-M0.
        let m = crate::math::mul_u64(num.unsigned_abs(), self.recip);
        let s = self.recip_shift - 8 - G;
        // ceil(m / 2^s) = floor((m - 1) / 2^s) + 1 for m >= 1 (m = 0 rounds to 0 either way).
        let q = if num < 0 && m != 0 {
            shr_words(m - 1, s) + 1
        } else {
            shr_words(m, s)
        } as i128;
        if (num < 0) != (self.area2 < 0) {
            -q
        } else {
            q
        }
    }
}

impl Plane {
    /// The plane through the attribute values `a` at the basis' vertices.
    ///
    /// Values are raw fixed-point bits below 2^33 in magnitude and coordinate differences
    /// below 2^25 (the guard band), so each cross term is below 2^60 (see
    /// [`Basis::per_pixel`]) and a gradient below 2^60 * 2^32.
    pub fn new(b: &Basis, a: [i64; 3]) -> Plane {
        let (da1, da2) = (a[1] - a[0], a[2] - a[0]);
        let [x0, x1, x2] = map3(b.x, |c| c as i64);
        let [y0, y1, y2] = map3(b.y, |c| c as i64);
        let (dx1, dx2) = (x1 - x0, x2 - x0);
        let (dy1, dy2) = (y1 - y0, y2 - y0);
        // Each cross term below 2^34 * 2^25, their difference below 2^60: exact in an `i64`.
        let gx = b.per_pixel(mul_31_63(dy2, da1) - mul_31_63(dy1, da2));
        let gy = b.per_pixel(mul_31_63(dx1, da2) - mul_31_63(dx2, da1));
        Plane {
            a0: a[0],
            x0,
            y0,
            gx,
            gy,
        }
    }

    /// The step per pixel to the right, with `G` extra fraction bits, clamped to `limit`.
    ///
    /// Within a span of two or more pixels the attribute changes by at most its range per
    /// pixel, so a `limit` of that range changes nothing that is stepped; a needle triangle
    /// whose true gradient is larger has one-pixel spans, which are never stepped.
    #[inline]
    pub fn step_x(&self, limit: i64) -> i64 {
        // The clamp in 64 bits where the gradient fits them (nearly always); one that does
        // not is beyond any `i64` limit. (An `i128` clamp is four-word compares on Cortex-M.)
        match i64::try_from(self.gx) {
            Ok(g) => g.clamp(-limit, limit),
            Err(_) if self.gx < 0 => -limit,
            Err(_) => limit,
        }
    }

    /// The gradients rounded to the attribute's own bits (to nearest, halves up), modulo
    /// 2^64: the span-start lattice's steps ([`super::starts`]). Exact for any gradient, a
    /// needle's too: the reduction modulo 2^64 is of the rounded value.
    pub fn rounded(&self) -> (i64, i64) {
        let round = |g: i128| -> i64 {
            // In 64 bits where the gradient fits them (nearly always: a 128-bit shift is four
            // words' on Cortex-M).
            match i64::try_from(g) {
                Ok(g) if g.unsigned_abs() < 1 << 62 => (g + (1 << (G - 1))) >> G,
                _ => ((g + (1 << (G - 1))) >> G) as i64,
            }
        };
        (round(self.gx), round(self.gy))
    }

    /// [`Self::at_fine`] at the centre of pixel `(x, y)`, modulo 2^64 (what a [`Walk`] starts
    /// from), where it needs no 128-bit word, else `None`. At the anchor, the
    /// centre of the pixel that holds the first corner, the offsets are within [-127, 128];
    /// then, for gradients that fit an `i64`, the value modulo 2^64 needs none: with `g =
    /// 2^32 h + l` (`l` unsigned) per axis, `dx gx + dy gy = 2^32 A + B` for `A = dx hx + dy
    /// hy` and `B = dx lx + dy ly` (each below 2^58), and as 2^32 is a multiple of 256, the
    /// `>> 8` of the sum is `2^24 A + (B >> 8)` exactly. (Needles and any other pixel take
    /// `at_fine`.)
    #[inline(always)]
    pub fn fine_short(&self, (x, y): (i64, i64)) -> Option<i64> {
        let (px, py) = (x * 256 + 128, y * 256 + 128);
        let (gx, gy) = (self.gx as i64, self.gy as i64);
        let (dx, dy) = (px - self.x0, py - self.y0);
        let near = |d: i64| (-127..=128).contains(&d);
        let fits = i64::try_from(self.gx).is_ok() && i64::try_from(self.gy).is_ok();
        if near(dx) && near(dy) && fits {
            let (dx, dy) = (dx as i32, dy as i32);
            let a = mul_short(dx, (gx >> 32) as i32) + mul_short(dy, (gy >> 32) as i32);
            let b = mul_short_u(dx, gx as u32) + mul_short_u(dy, gy as u32);
            Some((self.a0 << G).wrapping_add(a << 24).wrapping_add(b >> 8))
        } else {
            None
        }
    }

    /// [`Self::fine_short`] out of line, a leaf: the span-start lattice's on ARMv6-M, whose
    /// caller then calls `at_fine` itself where it gives `None`, so that the two frames are
    /// not stacked (inline there it was 240 bytes more flash; as one out-of-line function
    /// with the long path, shared with the walks, 96 bytes more of a draw's deepest stack,
    /// and a call a plane for every model).
    #[inline(never)]
    pub fn fine_short_out(&self, xy: (i64, i64)) -> Option<i64> {
        self.fine_short(xy)
    }

    /// The value at `(X, Y)` with `G` extra fraction bits: below 2^91 * 2^25 + 2^(33 + G).
    /// (Out of line on ARMv6-M, as [`crate::math::THUMB1`] tells it apart: per piece, from
    /// the span-start lattice and a walk's needle path; inline in both, its 128-bit products
    /// were twice 600 bytes of flash there. Elsewhere inline: a call a component cost the
    /// Cortex-M4F `torus240` frame 0.7 %.)
    #[cfg_attr(all(target_arch = "arm", not(target_has_atomic = "32")), inline(never))]
    #[cfg_attr(not(all(target_arch = "arm", not(target_has_atomic = "32"))), inline)]
    pub fn at_fine(&self, x: i64, y: i64) -> i128 {
        let (dx, dy) = (x - self.x0, y - self.y0);
        // Gradients of ordinary triangles fit 64 bits, and the offsets are below 2^25 (the
        // guard band): two 31 x 64-bit products each, inline, where a full 128-bit one is a
        // library call. Needles take the long path.
        let t = match (i64::try_from(self.gx), i64::try_from(self.gy)) {
            (Ok(gx), Ok(gy)) => mul_31_64(dx, gx) + mul_31_64(dy, gy),
            _ => self.gx * dx as i128 + self.gy * dy as i128,
        };
        ((self.a0 as i128) << G) + (t >> 8)
    }

    /// The value at `(X, Y)`, rounded to the attribute's own bits and clamped to `[lo, hi]`
    /// (what [`Walk::at`] computes by adds; kept for its test).
    #[cfg(test)]
    pub fn at(&self, x: i64, y: i64, lo: i64, hi: i64) -> i64 {
        let v = (self.at_fine(x, y) + (1 << (G - 1))) >> G;
        v.clamp(lo as i128, hi as i128) as i64
    }
}

/// Where a triangle's spans start: the pixel of the last span start, and the horizontal
/// step between the last two, so that each plane reaches the next start by adds (issue 12,
/// item 4: a span's set-up was three or four plane evaluations with 64 x 64 -> 128-bit
/// products, the largest cost of a dense mesh's frame).
///
/// Every plane of the triangle starts at the same anchor pixel and follows the same moves,
/// so the cursor decides once per span what each plane adds.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Cursor {
    /// Pixel coordinates, inside the guard band (below 2^17 in magnitude), so their
    /// differences fit 32-bit words: the per-span test is one word's compares, not two.
    x: i32,
    y: i32,
    /// The `dx` that each [`Walk`]'s `row` increment is for.
    slope: i32,
}

/// How the cursor moved to a span's first pixel.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Move {
    /// One line down and `slope + e` pixels across, `e` in `-1..=1`: the next line of the
    /// same edge, whose integer step alternates between two neighbours (Bresenham), or is
    /// held at the screen's left edge.
    Row(i8),
    /// One line down, with a new slope `dx` (the left edge changed at the middle vertex).
    Slope(i32),
    /// Anything else (the first span of a triangle, a band's first line).
    Jump(i32, i32),
}

impl Cursor {
    /// At the pixel `(x, y)` ([`Basis::anchor`]), with no slope yet.
    pub fn new((x, y): (i64, i64)) -> Cursor {
        debug_assert!(x.unsigned_abs() < 1 << 17 && y.unsigned_abs() < 1 << 17);
        Cursor {
            x: x as i32,
            y: y as i32,
            slope: 0,
        }
    }

    /// Moves to the pixel `(x, y)`.
    #[inline]
    pub fn to(&mut self, x: i32, y: i32) -> Move {
        let (dx, dy) = (x - self.x, y - self.y);
        (self.x, self.y) = (x, y);
        if dy != 1 {
            return Move::Jump(dx, dy);
        }
        match dx - self.slope {
            -1 => Move::Row(-1),
            0 => Move::Row(0),
            1 => Move::Row(1),
            _ => {
                self.slope = dx;
                Move::Slope(dx)
            }
        }
    }
}

/// A plane's fine value ([`Plane::at_fine`]) at the [`Cursor`], carried by adds.
///
/// The arithmetic is modulo 2^64, on purpose, and exact: `at_fine` at pixel centres is
/// `C + gx X + gy Y` for one integer `C` (the centres' offsets are multiples of 256, which
/// the `>> 8` divides exactly), so the value after any moves is congruent to the true one.
/// At a span's first pixel, inside the triangle, the true value is within the corner values
/// (below 2^33 with `G` fraction bits: 2^57) plus the gradients' rounding (below 2^49), so
/// the congruent `i64` is the value itself. Points the cursor passes outside the triangle
/// (the anchor, empty lines) may wrap; nothing reads them.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Walk {
    v: i64,
    gx: i64,
    gy: i64,
    /// `gy + gx * slope`, modulo 2^64: the add of a [`Move::Row`].
    row: i64,
}

impl Walk {
    /// All zeros (a `const`, for the statics a [`crate::Scratch`] holds walks in).
    pub(crate) const ZERO: Walk = Walk {
        v: 0,
        gx: 0,
        gy: 0,
        row: 0,
    };

    /// The plane `p` at the anchor pixel `(x, y)`: one evaluation per triangle (the tests'
    /// form of [`Self::start`]).
    #[cfg(test)]
    pub fn new(p: &Plane, anchor: (i64, i64)) -> Walk {
        let mut w = Walk::default();
        w.start(p, anchor);
        w
    }

    /// [`Self::new`] in place: the shaders' set-up starts its walks where they are kept
    /// (returned, each walk took a 32-byte temporary in the set-up's frame, under the
    /// planes' divisions, the deepest calls of a draw).
    pub fn start(&mut self, p: &Plane, anchor: (i64, i64)) {
        // The truncating casts are reductions modulo 2^64 (see above).
        let (gx, gy) = (p.gx as i64, p.gy as i64);
        let v = match p.fine_short(anchor) {
            Some(v) => v,
            None => p.at_fine(anchor.0 * 256 + 128, anchor.1 * 256 + 128) as i64,
        };
        *self = Walk { v, gx, gy, row: gy };
    }

    /// Follows the cursor's move.
    #[inline(always)]
    pub fn go(&mut self, m: Move) {
        self.v = match m {
            Move::Row(e) => {
                let v = self.v.wrapping_add(self.row);
                match e {
                    -1 => v.wrapping_sub(self.gx),
                    1 => v.wrapping_add(self.gx),
                    _ => v,
                }
            }
            // (A move is a difference of cursor positions, in `i32`s (see `Cursor`): the
            // product with a sign-extended word is shorter than a full 64 x 64-bit one on
            // Cortex-M4F, 5 instructions a span. On ARMv6-M it is `__aeabi_lmul` either way;
            // as inline 32-bit pieces at these nine sites it was 40 a span more, and 1.1 KB.)
            Move::Slope(dx) => {
                self.row = self.gy.wrapping_add(self.gx.wrapping_mul(dx as i64));
                self.v.wrapping_add(self.row)
            }
            Move::Jump(dx, dy) => self
                .v
                .wrapping_add(self.gx.wrapping_mul(dx as i64))
                .wrapping_add(self.gy.wrapping_mul(dy as i64)),
        };
    }

    /// The fine value `k >= 0` pixels right of the cursor, on a span inside the triangle:
    /// `Plane::at_fine` there, exactly.
    #[inline(always)]
    pub fn fine(&self, k: i32) -> i64 {
        if k == 0 {
            self.v
        } else {
            self.v.wrapping_add(crate::math::mul_lo(self.gx, k as u32))
        }
    }

    /// Three walks (a normal's or a position's components) follow the same move, written
    /// out: at opt-level "s" a loop over the array went through the stack.
    #[inline(always)]
    pub fn go3(walks: &mut [Walk; 3], m: Move) {
        let [a, b, c] = walks;
        a.go(m);
        b.go(m);
        c.go(m);
    }

    /// [`Walk::at`] with the bounds of an `i32`, as one.
    #[inline(always)]
    pub fn at_i32(&self, k: i32) -> i32 {
        crate::math::sat_i32((self.fine(k) + (1 << (G - 1))) >> G)
    }

    /// [`Walk::fine`] rounded to the attribute's own bits and clamped to `[lo, hi]`:
    /// `Plane::at` there, exactly.
    #[inline(always)]
    pub fn at(&self, k: i32, lo: i64, hi: i64) -> i64 {
        // The fine value is below 2^58 in magnitude (see above): the rounding add cannot
        // overflow.
        ((self.fine(k) + (1 << (G - 1))) >> G).clamp(lo, hi)
    }
}

/// A test triangle's corners in 1/256 px (`None` for one of zero area), by `case`: on
/// screen, reaching 4 000 px off it, or anywhere in the guard band, and every fourth a needle
/// (its third corner a sub-pixel off the line through the others), from `r(lo, hi)`, a
/// seeded draw in `lo..hi`. (The walks' tests and the span-start lattice's.)
#[cfg(test)]
pub(crate) fn test_corners(
    case: u32,
    r: &mut dyn FnMut(i64, i64) -> i64,
) -> Option<([i64; 3], [i64; 3])> {
    let reach = match case % 3 {
        0 => 240 << 8,
        1 => 4000 << 8,
        _ => 1 << 23,
    };
    let (mut x, mut y) = ([0; 3], [0; 3]);
    for i in 0..3 {
        x[i] = r(-reach, reach);
        y[i] = r(-reach, reach);
    }
    if case % 4 == 3 {
        x[2] = x[0] + (x[1] - x[0]) / 2 + r(-2, 3);
        y[2] = y[0] + (y[1] - y[0]) / 2 + r(-2, 3);
    }
    (area2(x, y) != 0).then_some((x, y))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::raster::{scan, Rows, SpanSink};

    /// xorshift64*: a fixed-seed source for the triangles below.
    struct Rand(u64);
    impl Rand {
        fn next(&mut self) -> u64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
        }
        fn range(&mut self, lo: i64, hi: i64) -> i64 {
            lo + (self.next() % (hi - lo) as u64) as i64
        }
    }

    /// Walks one plane over a triangle's spans as the back end does, checking every span's
    /// first pixel and a few pixels into it against the plane equation.
    struct Check<'a> {
        plane: &'a Plane,
        cursor: Cursor,
        walk: Walk,
        spans: u32,
        /// The moves that take the walk's gradient down with a slope: jumps across lines
        /// made with one, and new slopes.
        jumps: u32,
        slopes: u32,
    }
    impl SpanSink for Check<'_> {
        fn span(&mut self, y: i32, x0: i32, x1: i32) {
            let slope = self.cursor.slope;
            let m = self.cursor.to(x0, y);
            match m {
                Move::Jump(..) if slope != 0 => self.jumps += 1,
                Move::Slope(..) => self.slopes += 1,
                _ => {}
            }
            self.walk.go(m);
            // Pixels of the span only: outside the triangle the walk may wrap.
            for k in [0, 1, (x1 - x0) / 2, x1 - x0 - 1]
                .into_iter()
                .filter(|&k| k < x1 - x0)
            {
                let (px, py) = ((x0 + k) as i64 * 256 + 128, y as i64 * 256 + 128);
                let want = self.plane.at_fine(px, py);
                assert_eq!(self.walk.fine(k) as i128, want, "span {y} {x0}..{x1} +{k}");
                let (lo, hi) = (-(1 << 31), 1 << 31);
                assert_eq!(self.walk.at(k, lo, hi), self.plane.at(px, py, lo, hi));
                let (lo, hi) = (i32::MIN as i64, i32::MAX as i64);
                let want = self.plane.at(px, py, lo, hi);
                assert_eq!(self.walk.at_i32(k) as i64, want, "span {y} {x0}..{x1} +{k}");
            }
            self.spans += 1;
        }
    }

    /// A walk starts at its anchor with exactly `at_fine` there modulo 2^64, on the short
    /// path (gradients within an `i64`) and the long one (needles), for corner values,
    /// gradients and positions anywhere in their ranges.
    #[test]
    fn walk_starts_at_the_plane() {
        let mut r = Rand(0x9e37_79b9_7f4a_7c15);
        for i in 0..200_000 {
            let g = |r: &mut Rand| -> i128 {
                let bits = r.next() % 96;
                let v = (r.next() as i128) << 32 | r.next() as i128;
                (v >> (127 - bits)) - if i % 2 == 0 { 0 } else { 1 << bits >> 1 }
            };
            let p = Plane {
                a0: r.range(-(1 << 33), 1 << 33),
                x0: r.range(-(1 << 24), 1 << 24),
                y0: r.range(-(1 << 24), 1 << 24),
                gx: g(&mut r),
                gy: g(&mut r),
            };
            let anchor = (p.x0 >> 8, p.y0 >> 8);
            let want = p.at_fine(anchor.0 * 256 + 128, anchor.1 * 256 + 128) as i64;
            assert_eq!(Walk::new(&p, anchor).v, want, "{p:?}");
        }
    }

    /// `per_pixel` is `floor(num recip / 2^s)` with the area's sign, by its definition (an
    /// `i128` Euclidean division), for areas of every bit length (so every shift) and
    /// numerators of either sign up to the bound.
    #[test]
    fn per_pixel_is_the_floor() {
        let mut r = Rand(0x2545_f491_4f6c_dd1d);
        let want = |b: &Basis, num: i64| -> i128 {
            let s = b.recip_shift - 8 - G;
            let q = (num as i128 * b.recip as i128).div_euclid(1 << s);
            if b.area2 < 0 {
                -q
            } else {
                q
            }
        };
        for i in 0..100_000 {
            // A right triangle of legs up to 2^25 (1/256 px) gives areas of every length.
            let (e1, e2) = (r.next() % 25, r.next() % 25);
            let (a, c) = (r.range(1, 2 << e1), r.range(1, 2 << e2));
            let (x, y) = if i % 2 == 0 {
                ([0, a, 0], [0, 0, c])
            } else {
                ([0, 0, a], [0, c, 0])
            };
            let b = Basis::new(map3(x, |c| c as i32), map3(y, |c| c as i32));
            let num = (r.next() as i64) >> (3 + r.next() % 61);
            for n in [num, -num, 1, -1, 0, (1 << 60) - 1, 1 - (1 << 60)] {
                assert_eq!(b.per_pixel(n), want(&b, n), "{x:?} {y:?} {n}");
            }
        }
    }

    /// `step_x` is the 128-bit clamp it replaces, for gradients either side of the `i64`
    /// range and of the limit.
    #[test]
    fn step_x_is_the_clamp() {
        let limit = 1i64 << (32 + G);
        let (lo, hi) = (i64::MIN as i128, i64::MAX as i128);
        let edges = [
            lo - 1,
            lo,
            lo + 1,
            -1,
            0,
            1,
            hi - 1,
            hi,
            hi + 1,
            i128::MIN,
            i128::MAX,
        ];
        let around = [
            -(limit as i128) - 1,
            -(limit as i128),
            limit as i128,
            limit as i128 + 1,
        ];
        for gx in edges.into_iter().chain(around) {
            let p = Plane {
                gx,
                ..Plane::default()
            };
            for l in [0, 1, limit, i64::MAX] {
                let want = gx.clamp(-(l as i128), l as i128) as i64;
                assert_eq!(p.step_x(l), want, "{gx} {l}");
            }
        }
    }

    /// The reciprocal equals the 128-bit division it replaces, at every bit length and at
    /// the edges of each (powers of two, one either side, all ones), and on random values.
    #[test]
    fn reciprocal_is_the_division() {
        let check = |a: u64| {
            let (q, bits) = reciprocal(a);
            assert_eq!(bits, 64 - a.leading_zeros(), "{a}");
            assert_eq!(q as u128, (1u128 << (62 + bits)) / a as u128, "{a}");
        };
        for b in 0..62 {
            let p = 1u64 << b;
            for a in [
                p,
                p + 1,
                p.saturating_sub(1).max(1),
                (p << 1) - 1,
                p | (p >> 1),
            ] {
                check(a);
            }
        }
        let mut r = Rand(7);
        for _ in 0..100_000 {
            let a = r.next() >> (2 + r.next() % 62);
            check(a.max(1));
        }
    }

    /// The walked values equal the plane equation's on every span of random triangles:
    /// ordinary ones, needles a sub-pixel wide (gradients past 2^63, so the walk wraps) and
    /// ones reaching far into the guard band, with corner values over the whole range.
    #[test]
    fn walk_equals_plane_equation() {
        let mut r = Rand(0x9e37_79b9_7f4a_7c15);
        let mut spans = 0;
        let mut wrapped = 0;
        let (mut jumps, mut slopes) = (0, 0);
        for case in 0..3000 {
            let (w, h) = (240, 240);
            let Some((x, y)) = test_corners(case, &mut |lo, hi| r.range(lo, hi)) else {
                continue;
            };
            let a = core::array::from_fn(|_| r.range(-(1 << 33) + 1, 1 << 33));
            let basis = Basis::new(map3(x, |c| c as i32), map3(y, |c| c as i32));
            let plane = Plane::new(&basis, a);
            wrapped +=
                (i64::try_from(plane.gx).is_err() || i64::try_from(plane.gy).is_err()) as u32;
            let mut check = Check {
                plane: &plane,
                cursor: Cursor::new(basis.anchor()),
                walk: Walk::new(&plane, basis.anchor()),
                spans: 0,
                jumps: 0,
                slopes: 0,
            };
            let first = r.range(0, 200) as u16;
            let rows = if case % 5 == 4 {
                Rows {
                    first,
                    end: first + 24,
                }
            } else {
                Rows { first: 0, end: h }
            };
            scan(&basis, w, rows, &mut check);
            spans += check.spans;
            (jumps, slopes) = (jumps + check.jumps, slopes + check.slopes);
        }
        // The cases reach what they are for: many spans, and gradients beyond 64 bits.
        assert!(spans > 100_000, "{spans} spans");
        assert!(wrapped > 50, "{wrapped} triangles with gradients past 2^63");
        // And the moves that read the gradient down with a slope (32 jumps and 366 new
        // slopes with this seed).
        assert!(
            jumps > 10 && slopes > 100,
            "{jumps} jumps with a slope, {slopes} new slopes"
        );
    }
}
