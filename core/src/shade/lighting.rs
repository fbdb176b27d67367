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

/// The proof's margin: `N.L` at most `-2^-10` (Q.60) at every vertex normal of a triangle,
/// for every light, proves that the Phong loops give no light term at any of its pixels
/// ([`unlit`]).
const UNLIT_BELOW: i64 = -(1 << 50);

/// True when every light of `dir` provably misses every pixel of a triangle with the vertex
/// normals `normals` (Q2.30), so that the Phong loops shade all of it with the ambient term
/// alone ([`crate::Canvas::loop_choice`]).
///
/// Why the margin [`UNLIT_BELOW`] is enough: at a covered pixel each loop's `N.L` is the plane
/// value of each normal component at the pixel centre rounded to Q.30 (within 1 LSB of the
/// exact interpolation of the vertex values, which for a pixel inside the triangle is a
/// convex combination of them), one rounding of the dot product, and in the fast tier a step
/// rounded down by below 1 Q.30 LSB a pixel over at most 4 096 pixels: in all below 2^13
/// Q.30 LSB, `2^-17`, against the margin's `2^-10`.
///
/// The test itself is sufficient, not exact, and cheap: 16 x 16-bit products (one `muls`
/// each on Cortex-M0). With `n = 2^16 nh + nl`, `l = 2^16 lh + ll` (`0 <= nl, ll < 2^16`,
/// `|nh|, |lh| <= 2^15` for any `i32`), `n.l - 2^32 sum(nh lh)` is below
/// `3 (2 * 2^15 * 2^16 * 2^16 + 2^32) < 2^50`, so `sum(nh lh) <= -2^19` proves
/// `n.l <= -2^50`: it takes every triangle whose vertices all have `N.L <= -2^-9`.
pub(crate) fn unlit(dir: &[Raw3], normals: &[Raw3; 3]) -> bool {
    const BELOW: i64 = (UNLIT_BELOW >> 32) - (1 << 18);
    normals.iter().all(|n| {
        dir.iter().all(|l| {
            // Each product within +-2^30: an `i32`; their sum in an `i64`.
            let term = |i: usize| ((n[i] >> 16) * (l[i] >> 16)) as i64;
            term(0) + term(1) + term(2) <= BELOW
        })
    })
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

#[cfg(test)]
mod tests {
    use super::*;

    /// `unlit`'s 16-bit test is sufficient for any `i32` vectors (not only unit ones): where
    /// it says unlit, the exact `n.l` is at most the margin. Seeded vectors of every
    /// magnitude, and unit-like ones with `n.l` near the test's threshold.
    #[test]
    fn unlit_implies_the_margin() {
        let mut x = 0x9e37_79b9_7f4a_7c15_u64;
        let exact = |n: &Raw3, l: &Raw3| -> i64 { (0..3).map(|i| n[i] as i64 * l[i] as i64).sum() };
        let (mut taken, mut near) = (0, 0);
        for k in 0..400_000 {
            let mut word = || crate::math::xorshift64(&mut x);
            let v = |w: u64, bits: u32| -> Raw3 {
                core::array::from_fn(|i| ((w >> (21 * i)) as i32) >> (32 - bits))
            };
            let (n, l) = if k % 2 == 0 {
                // Any magnitudes: 1 to 32 bits.
                let b = (word() % 32) as u32 + 1;
                (v(word(), b), v(word(), 32))
            } else {
                // Unit-like: components of Q2.30 vectors, n along -l plus a perturbation that
                // puts n.l around -2^-9.
                let l = v(word(), 31).map(|c| c >> 1);
                let t = v(word(), 22);
                (core::array::from_fn(|i| t[i] - (l[i] >> 9)), l)
            };
            if unlit(&[l], &[n; 3]) {
                taken += 1;
                assert!(
                    exact(&n, &l) <= UNLIT_BELOW,
                    "{n:?} {l:?}: {}",
                    exact(&n, &l)
                );
                if exact(&n, &l) > 2 * UNLIT_BELOW {
                    near += 1;
                }
            }
        }
        // Both kinds of case reach the test's yes, some within a factor 2 of the margin.
        assert!(taken > 10_000 && near > 50, "{taken} {near}");
        // No light: vacuously unlit; a zero normal has N.L = 0.
        assert!(unlit(&[], &[[0; 3]; 3]));
        assert!(!unlit(&[[0, 0, 1 << 30]], &[[0; 3]; 3]));
    }
}
