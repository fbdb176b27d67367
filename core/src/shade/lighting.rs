//! The draw's lighting constants, and the shading equation at one point in exact integer
//! arithmetic (used per triangle by faceted and Warnock, per vertex by Gouraud, and as the
//! exact tier's per-pixel back end).

use super::LUMA;
use crate::fixed_point::UNIT_ONE;
use crate::frame::{Frame, MAX_LIGHTS, V_ORTHO};
use crate::math::{dot30, Raw3};
use crate::pixels::PixelFormat;
use crate::rom::pow::pow_unit;
use crate::rom::reflect::fresnel5;
use crate::scene::{Material, Reflectance};

/// Which specular term a draw needs, decided once.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Spec {
    /// `W = 0` with a constant curve: no specular work at all.
    None,
    /// `W(i) = W`.
    Constant,
    /// `W(i) = W + (1 - W)(1 - cos i)^5`.
    Fresnel,
}

/// Per-draw constants: one object's material under the frame's lights.
#[derive(Clone, Debug)]
pub(crate) struct Lighting {
    pub n: usize,
    /// Unit directions toward the lights, view space, Q2.30.
    pub dir: [Raw3; MAX_LIGHTS],
    /// `I Cp_c`, Q8.24 (gray: channel 0 is the luminance of `Cp`).
    pub di: [[u64; 3]; MAX_LIGHTS],
    /// `I W` and `I (1 - W)`, Q8.24.
    pub wi: [u64; MAX_LIGHTS],
    pub wi1: [u64; MAX_LIGHTS],
    /// `L.V` for the orthographic camera, Q2.30.
    pub lv: [i32; MAX_LIGHTS],
    /// `Cp_c d`, Q8.24.
    pub ambient: [u64; 3],
    pub exponent: u32,
    pub spec: Spec,
    /// Warnock: the one light sits at the eye (`L = V`).
    pub at_eye: bool,
}

impl Lighting {
    /// The constants for `material` in `frame`; `at_eye` makes Warnock's single light.
    pub fn new<F: PixelFormat>(frame: &Frame, material: &Material, at_eye: bool) -> Lighting {
        let mut cp = material.color.map(|c| c.to_bits() as u64);
        if F::CHANNELS == 1 {
            cp[0] = (0..3).map(|c| LUMA[c] * cp[c]).sum::<u64>() >> 24;
        }
        let w = material.specular.to_bits() as u64;
        let one = 1u64 << 24;
        let mut l = Lighting {
            n: 0,
            dir: [[0; 3]; MAX_LIGHTS],
            di: [[0; 3]; MAX_LIGHTS],
            wi: [0; MAX_LIGHTS],
            wi1: [0; MAX_LIGHTS],
            lv: [0; MAX_LIGHTS],
            ambient: cp.map(|c| (c * frame.ambient as u64) >> 24),
            exponent: material.exponent as u32,
            spec: match material.reflectance {
                Reflectance::Constant if w == 0 => Spec::None,
                Reflectance::Constant => Spec::Constant,
                Reflectance::Fresnel => Spec::Fresnel,
            },
            at_eye,
        };
        let mut add = |dir: Raw3, intensity: u64| {
            let k = l.n;
            l.dir[k] = dir;
            l.di[k] = cp.map(|c| (c * intensity) >> 24);
            l.wi[k] = (w * intensity) >> 24;
            l.wi1[k] = ((one - w) * intensity) >> 24;
            // A rotated unit vector: its z can pass 1 by a rounding.
            l.lv[k] = dot30(&dir, &V_ORTHO).clamp(-UNIT_ONE, UNIT_ONE);
            l.n += 1;
        };
        if at_eye {
            add(V_ORTHO, frame.light_sum as u64);
        } else {
            for fl in frame.lights.iter() {
                add(fl.dir, fl.intensity as u64);
            }
        }
        l
    }

    /// `W(i) I` for light `k` at `cos i = ci` (Q2.30), Q8.24, for specular kind `S`
    /// ([`Spec`] as `u8`: chosen at compile time so the pixel loop does not branch on it).
    #[inline(always)]
    pub fn w_of<const S: u8>(&self, k: usize, ci: i64) -> u64 {
        if S == Spec::Fresnel as u8 {
            self.wi[k] + (crate::math::mul_u64_small(self.wi1[k], fresnel5(ci as u32)) >> 30)
        } else if S == Spec::Constant as u8 {
            self.wi[k]
        } else {
            0
        }
    }

    /// `S` per channel (Q8.24, unclamped) for a unit normal `n` and unit view vector `v`.
    pub fn point(&self, ch: usize, n: &Raw3, v: &Raw3) -> [u64; 3] {
        match self.spec {
            Spec::None => self.point_with::<{ Spec::None as u8 }>(ch, n, v),
            Spec::Constant => self.point_with::<{ Spec::Constant as u8 }>(ch, n, v),
            Spec::Fresnel => self.point_with::<{ Spec::Fresnel as u8 }>(ch, n, v),
        }
    }

    fn point_with<const S: u8>(&self, ch: usize, n: &Raw3, v: &Raw3) -> [u64; 3] {
        let mut s = self.ambient;
        // Dot products of unit vectors: at most 1 but for the last bit of each rounding.
        let one = UNIT_ONE as i64;
        let unit_dot = |a: &Raw3, b: &Raw3| (dot30(a, b) as i64).clamp(-one, one);
        let nv = unit_dot(n, v);
        for k in 0..self.n {
            let (ci, lv) = if self.at_eye {
                (nv, one)
            } else {
                (unit_dot(n, &self.dir[k]), unit_dot(&self.dir[k], v))
            };
            self.add_light::<S>(ch, &mut s, k, ci, nv, lv);
        }
        s
    }

    /// Adds light `k`'s diffuse and specular terms to the first `ch` channels of `s`, for
    /// `cos i = ci`, `N.V = nv`, `L.V = lv` (all Q2.30, `N` unit).
    ///
    /// Bounds: `ci` is clamped to (0, 1], and callers pass `|nv|, |lv| <= 1` (each caller
    /// clamps where it forms them), so `2 ci nv` is below 2^61 and `R.V` below 3 * 2^30.
    /// `di`, `wi` are below 2^32 (Q8.24 products of a ratio <= 1 and an intensity < 256), so
    /// each product with a Q2.30 value <= 1 is below 2^62.
    #[inline(always)]
    pub fn add_light<const S: u8>(
        &self,
        ch: usize,
        s: &mut [u64; 3],
        k: usize,
        ci: i64,
        nv: i64,
        lv: i64,
    ) {
        if ci <= 0 {
            return;
        }
        let ci = ci.min(UNIT_ONE as i64);
        for (sc, di) in s.iter_mut().zip(self.di[k]).take(ch) {
            *sc += crate::math::mul_u64_small(di, ci as u32) >> 30;
        }
        if S == Spec::None as u8 {
            return;
        }
        debug_assert!(nv.abs() <= UNIT_ONE as i64 && lv.abs() <= UNIT_ONE as i64);
        // 2 ci <= 2^31 and |nv| <= 2^30: the 32-bit-piece product is exact.
        let rv = (crate::math::mul_31_32(2 * ci, nv) >> 30) - lv;
        if rv <= 0 {
            return;
        }
        let p = pow_unit(rv.min(UNIT_ONE as i64) as u32, self.exponent) as u64;
        let t = crate::math::mul_u64_small(self.w_of::<S>(k, ci), p as u32) >> 30;
        for sc in s.iter_mut().take(ch) {
            *sc += t;
        }
    }
}
