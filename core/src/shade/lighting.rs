//! The draw's lighting constants, and the shading equation at one point in exact integer
//! arithmetic (used per triangle by faceted and Warnock, per vertex by Gouraud, and as the
//! exact tier's per-pixel back end).

use super::LUMA;
use crate::fixed_point::UNIT_ONE;
use crate::frame::{Frame, V_ORTHO};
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
    let below = |n: &Raw3| {
        dir.iter().all(|l| {
            // Each product within +-2^30: an `i32`; their sum in an `i64`.
            let term = |i: usize| ((n[i] >> 16) * (l[i] >> 16)) as i64;
            term(0) + term(1) + term(2) <= BELOW
        })
    };
    // (The three corners written out: see `crate::math::map3`.)
    below(&normals[0]) && below(&normals[1]) && below(&normals[2])
}

/// How far below the cut-off where the specular term is exactly 0 (the fast tier's power
/// table's, or the exact tier's [`Lighting::exact_cut`]; Q1.15 LSB: `2^-7`) the proven bound
/// on `R.V` stays in [`no_highlight`]: the fast loop's own `R.V` is off the exact one by at
/// most about 30 Q1.15 LSB (its table-only `1 / |N|`, within 2^-13.9, enters twice; the
/// truncations of `cos i`, `cos v`, their product and `L.V`; the stepped normal's drift), the
/// exact loop's by far less.
pub(crate) const PLAIN_MARGIN: i32 = 1 << 8;

/// A unit vector (Q2.30) in Q.14, floored, where it is one: every component within +-1 and
/// the squared length within 2^-10 of 1 (a floored unit vector's is within 2^-12.2). `None`
/// for anything else (a zero normal): [`no_highlight`]'s error bound holds for unit vectors.
pub(crate) fn unit_q14(v: &Raw3) -> Option<[i32; 3]> {
    let q = v.map(|c| c >> 16);
    // A normalised component can be a rounding past -1.0, which the floor takes to
    // -(2^14 + 1) (`phong-sim stress-api`, seed 277217).
    if q.iter().any(|c| c.unsigned_abs() > (1 << 14) + 1) {
        return None;
    }
    // Each square at most 2^28 + 2^15 + 1: the sum fits an `i32`.
    let len2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2];
    ((len2 - (1 << 28)).unsigned_abs() <= 1 << 18).then_some(q)
}

/// One light's part of [`no_highlight`]: its direction in Q.14 ([`unit_q14`]) and
/// `c = floor(L.V 2^14) + floor(T 2^14)` for the bound `T` to prove on `R.V`, Q.14, `|c| <=
/// 2^15`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct HighlightLimit {
    pub l: [i32; 3],
    pub c: i32,
}

impl HighlightLimit {
    /// For the unit light direction `dir` (Q2.30), `L.V` (Q2.30, clamped to +-1) and the
    /// loop's cut-off `cut` (Q1.15; the fast tier's `PowTable::cut`, below which its table
    /// gives 0, or the exact tier's [`Lighting::exact_cut`], at and below which its term
    /// rounds to 0): the bound `T = (cut - PLAIN_MARGIN) 2^-15`. `None` when `dir` is not a
    /// unit vector.
    pub fn new(dir: &Raw3, lv: i32, cut: u32) -> Option<HighlightLimit> {
        let l = unit_q14(dir)?;
        let t = (cut.min(1 << 15) as i32 - PLAIN_MARGIN) >> 1;
        Some(HighlightLimit {
            l,
            c: (lv.clamp(-UNIT_ONE, UNIT_ONE) >> 16) + t,
        })
    }
}

/// True when `R.V < T` (the light's [`HighlightLimit`] bound) at every normal interpolated
/// between the unit vertex normals `normals` (Q2.30), with the
/// orthographic view vector `V = (0, 0, 1)`: the Phong loop's specular term is then exactly 0
/// at every pixel of the triangle, and the loop without it gives the same pixels
/// ([`crate::Canvas::loop_choice`]).
///
/// Why it holds. For `N = sum w_i n_i` (the interpolated normal, `w_i >= 0`, not all 0),
/// `R.V - T = B(N, N) / |N|^2` with the bilinear form `B(x, y) = (x.L)(y.V) + (y.L)(x.V) -
/// (L.V + T)(x.y)`, so `B(N, N) = sum_ij w_i w_j B(n_i, n_j)`: if all six `B(n_i, n_j)` are
/// negative, so is `B(N, N)` for every convex combination, whatever the weights. Each is
/// worked out from Q.14 truncations in 32-bit products, off the exact value by below
/// `20 * 2^-14` for unit vectors (two products of cosines within `4.5 * 2^-14` and `2^-14`,
/// and `|c| <= 2` times a cosine within `4.5 * 2^-14`); the test asks for `-2^-9`
/// (`32 * 2^-14`). The vertex normals must also be within 60 degrees of each other
/// (`n_i.n_j >= 1/2`), so that `|N| >= 0.8` and the loop's own rounding of `N` (absolute,
/// about 2^-17) stays a small relative error. Sufficient, not exact; 39 `muls`, about 200
/// instructions on Cortex-M0.
pub(crate) fn no_highlight(lim: &HighlightLimit, normals: &[Raw3; 3]) -> bool {
    const BELOW: i32 = -(1 << 19);
    // The vertex stage normalises the normals, but the bounds below are for unit vectors:
    // each is checked, and anything else (a zero normal) refused. Its squared length first,
    // in a `u32` (each Q.14 component of any `i32` is within +-2^15, so each square is at
    // most 2^30 and the sum below 2^32): within 2^-10 of 1 (a floored unit vector's is
    // within about 2^-12; a normalised component can be a rounding past -1.0, which the
    // floor takes to -(2^14 + 1): `phong-sim stress-api`, seed 277217). With unit lengths
    // every dot product below is within 2^28 and a bit (Cauchy-Schwarz): an `i32`.
    let q = |v: &Raw3| [v[0] >> 16, v[1] >> 16, v[2] >> 16];
    let (n0, n1, n2) = (q(&normals[0]), q(&normals[1]), q(&normals[2]));
    let len2 = |v: &[i32; 3]| (v[0] * v[0]) as u32 + (v[1] * v[1]) as u32 + (v[2] * v[2]) as u32;
    let (l0, l1, l2) = (len2(&n0), len2(&n1), len2(&n2));
    let unit = |l: u32| l.abs_diff(1 << 28) <= 1 << 18;
    if !(unit(l0) && unit(l1) && unit(l2)) {
        return false;
    }
    // Dot products of the Q.14 unit vectors, floored to Q.14 (the squared lengths too).
    let dot = |a: &[i32; 3], b: &[i32; 3]| (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) >> 14;
    let (g00, g11, g22) = ((l0 >> 14) as i32, (l1 >> 14) as i32, (l2 >> 14) as i32);
    let (a0, a1, a2) = (dot(&n0, &lim.l), dot(&n1, &lim.l), dot(&n2, &lim.l));
    let (b0, b1, b2) = (n0[2], n1[2], n2[2]);
    let c = lim.c;
    // Q.28: two products within 2^28 (and a bit) and `|c| <= 2^15` times a cosine: within
    // about 2^30. The vertices first: a piece near the highlight fails there.
    let b_ii = |a: i32, b: i32, g: i32| 2 * a * b - c * g <= BELOW;
    if !(b_ii(a0, b0, g00) && b_ii(a1, b1, g11) && b_ii(a2, b2, g22)) {
        return false;
    }
    let b_ij = |ai: i32, bj: i32, aj: i32, bi: i32, g: i32| {
        g >= 1 << 13 && ai * bj + aj * bi - c * g <= BELOW
    };
    b_ij(a0, b1, a1, b0, dot(&n0, &n1))
        && b_ij(a0, b2, a2, b0, dot(&n0, &n2))
        && b_ij(a1, b2, a2, b1, dot(&n1, &n2))
}

/// Per-draw constants: one object's material under the frame's lights, with room for `N`
/// of them: 1 where the frame has one light (or the model is Warnock's, whose one light is
/// at the eye), else [`MAX_LIGHTS`](crate::MAX_LIGHTS). A shader that keeps its lighting holds it under the
/// whole draw: sized for four lights it is 264 bytes on Cortex-M0, for one 96.
#[derive(Clone, Debug)]
pub(crate) struct Lighting<const N: usize> {
    pub n: usize,
    /// Unit directions toward the lights, view space, Q2.30.
    pub dir: [Raw3; N],
    /// `I Cp_c`, Q8.24 (gray: channel 0 is the luminance of `Cp`).
    pub di: [[u64; 3]; N],
    /// `I W` and `I (1 - W)`, Q8.24.
    pub wi: [u64; N],
    pub wi1: [u64; N],
    /// `L.V` for the orthographic camera, Q2.30.
    pub lv: [i32; N],
    /// `Cp_c d`, Q8.24.
    pub ambient: [u64; 3],
    pub exponent: u32,
    pub spec: Spec,
    /// Warnock: the one light sits at the eye (`L = V`).
    pub at_eye: bool,
}

/// How many lights [`Lighting::new`] makes: Warnock's one at the eye, else the frame's.
pub(crate) fn light_count(frame: &Frame, at_eye: bool) -> usize {
    if at_eye {
        1
    } else {
        frame.lights.len()
    }
}

/// The specular kind [`Lighting::new`] makes for `material`.
pub(crate) fn spec_of(material: &Material) -> Spec {
    match material.reflectance {
        Reflectance::Constant if material.specular.to_bits() == 0 => Spec::None,
        Reflectance::Constant => Spec::Constant,
        Reflectance::Fresnel => Spec::Fresnel,
    }
}

/// What a light's specular term needs of the eye at a pixel ([`Lighting::add_light`]), Q2.30:
/// `N.V`, `L.V` (each within +-1), and the `R.V` at and below which the term is exactly 0
/// (non-negative: [`Lighting::exact_cut`]'s, or 0 where none was worked out).
#[derive(Clone, Copy)]
pub(crate) struct EyeTerms {
    pub nv: i64,
    pub lv: i64,
    pub cut: i64,
}

impl<const N: usize> Lighting<N> {
    /// For the exact tier's plain loop: the largest `c` (Q1.15) such that light `k`'s
    /// specular term rounds to exactly 0 wherever `R.V <= c` (what [`HighlightLimit::new`]
    /// takes as its cut-off). `add_light` adds `(w p) >> 30` with `w = W(i) I <= wmax` and `p
    /// = pow_unit(R.V)`, which is monotone: 0 while `wmax p < 2^30`. A binary search over the
    /// 2^15 + 1 values, 16 `pow_unit` calls, once a draw.
    pub fn exact_cut(&self, k: usize) -> u32 {
        let wmax = match self.spec {
            Spec::Fresnel => self.wi[k] + self.wi1[k],
            _ => self.wi[k],
        };
        // wmax < 2^32 (Q8.24 of ratios <= 1 times an intensity below 256), p <= 2^30.
        let zero = |c: u32| wmax * (pow_unit(c << 15, self.exponent) as u64) < 1 << 30;
        // Invariant: zero(lo) (pow_unit(0) = 0), and !zero(hi) unless hi is the top.
        let (mut lo, mut hi) = (0u32, 1u32 << 15);
        if zero(hi) {
            return hi;
        }
        while hi - lo > 1 {
            let mid = (lo + hi) / 2;
            if zero(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    }

    /// The constants for `material` in `frame`; `at_eye` makes Warnock's single light. The
    /// first `N` lights: the draw makes a `Lighting<1>` only for a frame with one.
    pub fn new<F: PixelFormat>(frame: &Frame, material: &Material, at_eye: bool) -> Self {
        let mut cp = material.color.map(|c| c.to_bits() as u64);
        if F::CHANNELS == 1 {
            cp[0] = (0..3).map(|c| LUMA[c] * cp[c]).sum::<u64>() >> 24;
        }
        let w = material.specular.to_bits() as u64;
        let one = 1u64 << 24;
        let mut l = Lighting {
            n: 0,
            dir: [[0; 3]; N],
            di: [[0; 3]; N],
            wi: [0; N],
            wi1: [0; N],
            lv: [0; N],
            ambient: cp.map(|c| (c * frame.ambient as u64) >> 24),
            exponent: material.exponent as u32,
            spec: spec_of(material),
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
            // (A frame holds at most `MAX_LIGHTS`; a `Lighting<1>` takes the first.)
            for fl in frame.lights.iter().take(N) {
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
        // (A constant, which the closure does not capture: called out of line, a captured
        // bound was an argument, and `clamp`'s check of its bounds a panic path with its
        // formatting, 108 bytes of stack under a Gouraud or faceted draw.)
        const ONE: i64 = UNIT_ONE as i64;
        let unit_dot = |a: &Raw3, b: &Raw3| (dot30(a, b) as i64).clamp(-ONE, ONE);
        let nv = unit_dot(n, v);
        for k in 0..self.n {
            let (ci, lv) = if self.at_eye {
                (nv, ONE)
            } else {
                (unit_dot(n, &self.dir[k]), unit_dot(&self.dir[k], v))
            };
            self.add_light::<S>(ch, &mut s, k, ci, EyeTerms { nv, lv, cut: 0 });
        }
        s
    }

    /// Adds light `k`'s diffuse and specular terms to the first `ch` channels of `s`, for
    /// `cos i = ci` and the eye's terms `eye` (all Q2.30, `N` unit).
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
        eye: EyeTerms,
    ) {
        let EyeTerms { nv, lv, cut } = eye;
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
        // At and below `cut` (Q2.30, non-negative: [`Self::exact_cut`]'s, or 0) the term is
        // exactly 0, and adding 0 changes no sum: `pow_unit` is skipped there.
        if rv <= cut {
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

    /// `no_highlight` is sufficient: where it says yes, `R.V` stays below the limit's bound
    /// `T` (by the margin its error analysis leaves) at every normal interpolated between the
    /// vertex normals, checked in f64 on a barycentric grid of each triangle (vertices, edges
    /// and inside). Seeded triangles of unit normals, from tiny to 60 degrees across, around
    /// the highlight and far from it, lights anywhere; and where it says no, some are within
    /// a few 1/100 of the bound (the test is not needlessly weak).
    #[test]
    #[allow(clippy::float_arithmetic, reason = "f64 is the reference")]
    fn no_highlight_implies_the_bound() {
        let mut x = 0x2545_f491_4f6c_dd1d_u64;
        let mut uniform = || (crate::math::xorshift64(&mut x) >> 11) as f64 / (1u64 << 53) as f64;
        let q30 = |v: [f64; 3]| -> Raw3 {
            let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            v.map(|c| (c / n * (1u64 << 30) as f64).round() as i32)
        };
        let back = |v: &Raw3| v.map(|c| c as f64 / (1u64 << 30) as f64);
        let (mut taken, mut near, mut close_no) = (0, 0, 0);
        for k in 0..20_000 {
            let mut dir = || {
                let z: f64 = 2.0 * uniform() - 1.0;
                let a = 2.0 * core::f64::consts::PI * uniform();
                let r = (1.0 - z * z).sqrt();
                [r * a.cos(), r * a.sin(), z]
            };
            let l = q30(dir());
            // The centre near the light's highlight direction for half the cases.
            let lf = back(&l);
            let h = [lf[0], lf[1], lf[2] + 1.0];
            let c = if k % 2 == 0 { h } else { dir() };
            let spread = [0.001, 0.05, 0.2, 0.5][k % 4];
            let normals: [Raw3; 3] = core::array::from_fn(|_| {
                let d = dir();
                q30(core::array::from_fn(|i| c[i] / 2.0 + spread * d[i]))
            });
            let cut = [2u32, 256, 9_700, 21_850, 32_000][k % 5];
            let lv = l[2];
            let Some(lim) = HighlightLimit::new(&l, lv, cut) else {
                panic!("a unit light is taken: {l:?}");
            };
            let t = (cut as f64 - PLAIN_MARGIN as f64) / 32768.0;
            // The exact R.V over the triangle's interpolated normals.
            let nf = normals.map(|n| back(&n));
            let mut worst = f64::MIN;
            let steps = 24;
            for i in 0..=steps {
                for j in 0..=steps - i {
                    let w = [i as f64, j as f64, (steps - i - j) as f64];
                    let n: [f64; 3] =
                        core::array::from_fn(|c| (0..3).map(|v| w[v] * nf[v][c]).sum());
                    let len2: f64 = n.iter().map(|c| c * c).sum();
                    let nl: f64 = (0..3).map(|c| n[c] * lf[c]).sum();
                    let rv = 2.0 * nl * n[2] / len2 - lf[2];
                    worst = worst.max(rv);
                }
            }
            if no_highlight(&lim, &normals) {
                taken += 1;
                assert!(worst < t, "{normals:?} {l:?} cut {cut}: R.V {worst} vs {t}");
                if worst > t - 0.02 {
                    near += 1;
                }
            } else if worst < t - 0.05 && spread < 0.1 {
                close_no += 1;
            }
        }
        // Many taken, some of them within 1/50 of the bound; small triangles well below it
        // are taken (few refused).
        assert!(
            taken > 3_000 && near > 30 && close_no < 20,
            "{taken} {near} {close_no}"
        );
        // A zero normal, or normals more than 60 degrees apart, are never taken.
        let lim = HighlightLimit::new(&[0, 0, 1 << 30], 1 << 30, 32_000).unwrap();
        let down = [0, -(1 << 30), 0];
        assert!(!no_highlight(&lim, &[[0; 3], down, down]));
        let side = [1 << 30, 0, 0];
        assert!(no_highlight(&lim, &[down, down, down]));
        assert!(!no_highlight(&lim, &[down, down, side]));
        assert!(HighlightLimit::new(&[0, 0, 0], 0, 32_000).is_none());
        // A component a rounding past -1.0 (what the vertex stage can give) is a unit vector;
        // one plainly past it, or a vector of length 0.71, is not, and is never taken.
        let past = [0, -(1 << 30) - 3, 0];
        assert!(unit_q14(&past).is_some());
        assert!(no_highlight(&lim, &[past, down, down]));
        assert!(unit_q14(&[0, -(1 << 30) - (1 << 17), 0]).is_none());
        let long = [0, -(1 << 30) + (1 << 29), -(1 << 30) + (1 << 29)];
        assert!(unit_q14(&long).is_none());
        assert!(!no_highlight(&lim, &[long, down, down]));
        assert!(!no_highlight(&lim, &[[i32::MIN; 3], down, down]));
    }

    /// One light along the view axis with the specular `spec`, weight `w` (Q8.24, its
    /// Fresnel complement `1 - w`), `exponent`, diffuse weights `di` and `L.V = lv`: the cut-off
    /// tests' lighting.
    fn one_light(spec: Spec, w: u64, exponent: u32, di: u64, lv: i32) -> Lighting<1> {
        Lighting::<1> {
            n: 1,
            dir: [[0, 0, UNIT_ONE]],
            di: [[di; 3]],
            wi: [w],
            wi1: [(1 << 24) - w],
            lv: [lv],
            ambient: [0; 3],
            exponent,
            spec,
            at_eye: false,
        }
    }

    /// `exact_cut` is the last Q1.15 `R.V` whose specular term rounds to 0 in `add_light`:
    /// at it the term is 0 and one LSB above it is not (unless it is the top), for every
    /// specular kind, weights from tiny to full and exponents 1 to 1024.
    #[test]
    fn exact_cut_is_where_the_term_starts() {
        let one = 1u64 << 24;
        for spec in [Spec::Constant, Spec::Fresnel] {
            for w in [1, 1 << 8, one / 3, one / 2, one] {
                for exponent in [1, 2, 3, 8, 24, 100, 1024] {
                    let l = one_light(spec, w, exponent, one, UNIT_ONE);
                    let cut = l.exact_cut(0);
                    // The term add_light adds at R.V = c (Q1.15), with the largest weight.
                    // The largest weight `w_of` gives (Fresnel at grazing light: W + (1 - W)).
                    let wmax = if spec == Spec::Fresnel {
                        l.w_of::<{ Spec::Fresnel as u8 }>(0, 0)
                    } else {
                        w
                    };
                    assert_eq!(wmax, if spec == Spec::Fresnel { one } else { w });
                    let term = |c: u32| (wmax * pow_unit(c << 15, exponent) as u64) >> 30;
                    assert_eq!(term(cut), 0, "{spec:?} w {w} n {exponent}: cut {cut}");
                    assert!(
                        cut == 1 << 15 || term(cut + 1) > 0,
                        "{spec:?} w {w} n {exponent}: cut {cut}"
                    );
                }
            }
        }
    }

    /// `add_light` with the exact cut-off gives the sums it gives without one (which works
    /// out the power at every `R.V > 0`): for every specular kind, weights from tiny to
    /// full, exponents 1 to 1024, and seeded cosines whose `R.V` falls below, at and just
    /// past the cut-off.
    #[test]
    fn the_cut_off_changes_no_sum() {
        let one = 1u64 << 24;
        let mut x = 0x243f_6a88_85a3_08d3_u64;
        for spec in [Spec::Constant, Spec::Fresnel] {
            for w in [1, 1 << 8, one / 3, one / 2, one] {
                for exponent in [1, 2, 3, 8, 24, 100, 1024] {
                    let l = one_light(spec, w, exponent, one / 2, 0);
                    let cut = (l.exact_cut(0) as i64) << 15;
                    let add = |ci: i64, nv: i64, lv: i64, cut: i64| {
                        let mut s = [7u64; 3];
                        let eye = EyeTerms { nv, lv, cut };
                        match spec {
                            Spec::Fresnel => {
                                l.add_light::<{ Spec::Fresnel as u8 }>(3, &mut s, 0, ci, eye)
                            }
                            _ => l.add_light::<{ Spec::Constant as u8 }>(3, &mut s, 0, ci, eye),
                        }
                        s
                    };
                    for _ in 0..2000 {
                        let r = crate::math::xorshift64(&mut x);
                        // cos i in (0, 1] and N.V in [-1, 1) (Q2.30), and L.V chosen so that
                        // R.V = 2 ci nv - L.V lands near the cut-off.
                        let ci = ((r >> 34) as i64).max(1);
                        let nv = (r as i64 & ((1 << 31) - 1)) - (1 << 30);
                        let two_ci_nv = crate::math::mul_31_32(2 * ci, nv) >> 30;
                        // Within two Q1.15 steps of it (the cut-off is one), either side.
                        let off = ((r >> 8) % (1 << 17)) as i64 - (1 << 16);
                        let lv = (two_ci_nv - cut - off).clamp(-(UNIT_ONE as i64), UNIT_ONE as i64);
                        assert_eq!(
                            add(ci, nv, lv, cut),
                            add(ci, nv, lv, 0),
                            "{spec:?} w {w} n {exponent}: ci {ci} nv {nv} lv {lv} cut {cut}"
                        );
                    }
                }
            }
        }
    }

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
