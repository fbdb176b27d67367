//! Plane equations: an attribute that is linear in screen space over a triangle.
//!
//! The gradients carry [`G`] extra fraction bits, so a span's start value is the plane's
//! exact value at its first pixel centre (rounded once) and a 4096-pixel span stepped with
//! them drifts by less than 2^-12 of the attribute's LSB.

use crate::math::mul_wide;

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
    pub x: [i64; 3],
    pub y: [i64; 3],
    /// Twice the signed area, in (1/256 px)^2; non-zero for a basis that planes are made on.
    pub area2: i64,
    /// `2^recip_shift / |area2|` in [2^62, 2^63]: one division per triangle, so each plane
    /// costs two multiplies instead of two 128-bit divisions (which dominated the set-up).
    recip: i128,
    recip_shift: u32,
}

/// Twice the signed area of a screen triangle, in (1/256 px)^2: below 2^51 in magnitude for
/// coordinates within the guard band (differences below 2^25).
#[inline]
pub(crate) fn area2(x: [i64; 3], y: [i64; 3]) -> i64 {
    (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0])
}

impl Basis {
    pub fn new(x: [i64; 3], y: [i64; 3]) -> Basis {
        let area2 = area2(x, y);
        // |area2| < 2^51 (coordinates within the guard band), so the shift is at most 114.
        let a = area2.unsigned_abs().max(1) as u128;
        let recip_shift = 62 + (128 - a.leading_zeros());
        let recip = ((1u128 << recip_shift) / a) as i128;
        Basis {
            x,
            y,
            area2,
            recip,
            recip_shift,
        }
    }

    /// `num * 2^(8 + G) / area2`, rounded toward minus infinity; `|num| < 2^60`, so the
    /// product with the reciprocal (at most 2^63) stays inside an i128. Relative error
    /// below 2^-61.
    #[inline]
    fn per_pixel(&self, num: i128) -> i128 {
        let q = (num * self.recip) >> (self.recip_shift - 8 - G);
        if self.area2 < 0 {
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
        let (dx1, dx2) = (b.x[1] - b.x[0], b.x[2] - b.x[0]);
        let (dy1, dy2) = (b.y[1] - b.y[0], b.y[2] - b.y[0]);
        let gx = b.per_pixel(mul_wide(da1, dy2) - mul_wide(da2, dy1));
        let gy = b.per_pixel(mul_wide(da2, dx1) - mul_wide(da1, dx2));
        Plane {
            a0: a[0],
            x0: b.x[0],
            y0: b.y[0],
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
        self.gx.clamp(-(limit as i128), limit as i128) as i64
    }

    /// The value at `(X, Y)` with `G` extra fraction bits: below 2^91 * 2^25 + 2^(33 + G).
    #[inline]
    pub fn at_fine(&self, x: i64, y: i64) -> i128 {
        let (dx, dy) = (x - self.x0, y - self.y0);
        // Gradients of ordinary triangles fit 64 bits: a 64 x 64 -> 128 product is one
        // widening multiply, where a full 128-bit one is a library call. Needles take the
        // long path.
        let t = match (i64::try_from(self.gx), i64::try_from(self.gy)) {
            (Ok(gx), Ok(gy)) => mul_wide(gx, dx) + mul_wide(gy, dy),
            _ => self.gx * dx as i128 + self.gy * dy as i128,
        };
        ((self.a0 as i128) << G) + (t >> 8)
    }

    /// The value at `(X, Y)`, rounded to the attribute's own bits and clamped to `[lo, hi]`.
    #[inline]
    pub fn at(&self, x: i64, y: i64, lo: i64, hi: i64) -> i64 {
        let v = (self.at_fine(x, y) + (1 << (G - 1))) >> G;
        v.clamp(lo as i128, hi as i128) as i64
    }
}
