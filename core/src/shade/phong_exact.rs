//! Phong shading, exact tier: 64-bit products where the error analysis needs them, so the
//! result is within 1 LSB of f64 at 8 bits for every exponent up to 256.
//!
//! Per span, from the plane equations of the interpolated normal `N` (and for perspective
//! the view-space position `P`), the scalars the shading needs are set up as steppers:
//! `N.L` per light and `N.V` are linear along the span; `N.N` (and for perspective `N.P`,
//! `P.P`) are exactly quadratic, stepped by forward differences. Per pixel: one even shift
//! and the reciprocal-square-root table give `1/|N|`, which scales `N.L` and `N.V` (deferred
//! normalisation: the unit normal is never formed), then `R.V = 2 (N.L)(N.V) - L.V`.

use super::lighting::{no_highlight, EyeTerms, HighlightLimit, Lighting, Spec};
use super::{encode, Compensations, Drawn, Shader, Source};
use crate::math::{map3, mul_31_64, normalise_shift};
use crate::pixels::PixelFormat;
use crate::raster::plane::{Move, Plane, Walk, G};
use crate::raster::span::{dot_differences, Linear, Quadratic, SquareSteps};
use crate::rom::rsqrt::rsqrt;
use crate::vertex::ViewPos;

/// Largest per-pixel step a span of two or more pixels can need: a unit-vector component
/// changes by at most 2 across the triangle. Steps are clamped to it (with `G` extra bits).
pub(crate) const NORMAL_STEP_LIMIT: i64 = 1 << (32 + G);
/// The same for view-space positions once a triangle's have been scaled below
/// [`POSITION_LIMIT`] (see [`position_scale`]): at most twice it per pixel.
pub(crate) const POSITION_STEP_LIMIT: i64 = 1 << (32 + G);
/// Perspective Phong works on a triangle's view-space positions scaled by one power of two
/// so that every component is below 2^30. The view vector is `-P / |P|`, which no uniform
/// scale changes, and `N.P` (`|N| < 2^31`) and `P.P` then stay below 3 * 2^61 in an `i64`.
/// (Unscaled, a triangle 2^14 units from the eye made `P.P` saturate at 2^63 while `N.P`
/// did not, so `|N.V|` came out far above 1 and `2 (N.L)(N.V)` overflowed: issue 11.)
pub(crate) const POSITION_LIMIT: i64 = 1 << 30;

/// The right shift that brings every component of `pos` below [`POSITION_LIMIT`]; 0 for
/// every triangle within 16 384 units of the eye, so ordinary scenes are unchanged.
pub(crate) fn position_scale(pos: [&ViewPos; 3]) -> u32 {
    let big = pos
        .iter()
        .copied()
        .flatten()
        .map(|c| c.unsigned_abs())
        .max()
        .unwrap_or(0);
    (64u32 - big.leading_zeros()).saturating_sub(30)
}

/// What only a perspective camera's loop steps: the view-space position's planes and the
/// products with it (an orthographic draw's shader holds none of it: 184 bytes of its stack
/// on Cortex-M0 with one light).
#[derive(Clone, Copy)]
pub(crate) struct PerspSteps<const N: usize> {
    p_planes: [Walk; 3],
    /// The normal's per-pixel steps (for `N.P`) and the position planes', the same for each
    /// span of the triangle.
    dn: [i64; 3],
    dp: [i64; 3],
    /// `N.P` (Q.46), `P.P` (Q.32), `L.P` per light (Q.46), each `s` or `2 s` bits fewer for
    /// a triangle scaled by [`position_scale`] `s`; the per-pixel normalisation by `|P|`
    /// cancels the scale. (Wrapping steppers; see `PhongExact::nn` for their bounds.)
    np: Quadratic<i64>,
    pp: Quadratic<i64>,
    lp: [Linear<i64>; N],
}

impl<const N: usize> PerspSteps<N> {
    /// All zeros (a `const`: a [`crate::Scratch`] holds one, and a `static` scratch is in
    /// `.bss`). Nothing reads the steppers before a piece's set-up writes them.
    pub(crate) const EMPTY: Self = PerspSteps {
        p_planes: [Walk::ZERO; 3],
        dn: [0; 3],
        dp: [0; 3],
        np: Quadratic { v: 0, d1: 0, d2: 0 },
        pp: Quadratic { v: 0, d1: 0, d2: 0 },
        lp: [Linear { v: 0, d: 0 }; N],
    };
}

/// The orthographic camera's steppers: `N.V = Nz` (Q.60) and its per-pixel step, the same
/// for each span of the triangle (a perspective shader works `N.V` out from `N.P` and `P.P`).
#[derive(Clone, Copy)]
pub(crate) struct Ortho {
    nv: Linear<i64>,
    nv_step: i64,
}

impl Ortho {
    /// Zeros, as [`PerspSteps::EMPTY`]: nothing reads them before a piece's set-up.
    pub(crate) const EMPTY: Ortho = Ortho {
        nv: Linear { v: 0, d: 0 },
        nv_step: 0,
    };
}

/// Where a [`PhongExact`] keeps its camera's steppers: the orthographic camera's [`Ortho`],
/// or a perspective one's [`PerspSteps`], its own (in the shader, on the stack under the
/// whole draw: 208 bytes with one light) or the caller's, in a [`crate::Scratch`] (`&mut
/// PerspSteps<1>`: a one-light perspective draw given a scratch, whose shader is then
/// smaller than an orthographic one). A type, so that each shader holds only its camera's.
pub(crate) trait Camera<const N: usize> {
    /// The camera is perspective.
    const PERSP: bool;
    fn steps(&self) -> Option<&PerspSteps<N>>;
    fn steps_mut(&mut self) -> Option<&mut PerspSteps<N>>;
    fn ortho(&self) -> Option<&Ortho>;
    fn ortho_mut(&mut self) -> Option<&mut Ortho>;
}

impl<const N: usize> Camera<N> for Ortho {
    const PERSP: bool = false;
    #[inline(always)]
    fn steps(&self) -> Option<&PerspSteps<N>> {
        None
    }
    #[inline(always)]
    fn steps_mut(&mut self) -> Option<&mut PerspSteps<N>> {
        None
    }
    #[inline(always)]
    fn ortho(&self) -> Option<&Ortho> {
        Some(self)
    }
    #[inline(always)]
    fn ortho_mut(&mut self) -> Option<&mut Ortho> {
        Some(self)
    }
}

/// The two perspective cameras' [`Camera`]: the steppers of their own and the scratch's.
macro_rules! persp_camera {
    ($t:ty) => {
        impl<const N: usize> Camera<N> for $t {
            const PERSP: bool = true;
            #[inline(always)]
            fn steps(&self) -> Option<&PerspSteps<N>> {
                Some(self)
            }
            #[inline(always)]
            fn steps_mut(&mut self) -> Option<&mut PerspSteps<N>> {
                Some(self)
            }
            #[inline(always)]
            fn ortho(&self) -> Option<&Ortho> {
                None
            }
            #[inline(always)]
            fn ortho_mut(&mut self) -> Option<&mut Ortho> {
                None
            }
        }
    };
}
persp_camera!(PerspSteps<N>);
persp_camera!(&mut PerspSteps<N>);

/// `C`: the camera's steppers ([`Camera`]: none for orthographic, the eye at infinity, so
/// that an orthographic shader holds no perspective state; the shader's own or the
/// caller's for perspective).
/// `N`: room for the lights' steppers, 1 (one light: its loops unroll) or
/// [`MAX_LIGHTS`](crate::MAX_LIGHTS), as in [`super::phong_fast::PhongFast`].
pub(crate) struct PhongExact<'a, F: PixelFormat, C: Camera<N>, const S: u8, const N: usize> {
    pub(crate) lighting: Lighting<N>,
    codes: Compensations<'a>,
    n_planes: [Walk; 3],
    /// The triangle's per-pixel steps, the same for each of its spans: of `N.N` here, of
    /// `N.L` per light (and of `N.V` in the orthographic camera's [`Ortho`]).
    nn_steps: SquareSteps,
    nl_step: [i64; N],
    /// The steppers wrap ([`crate::raster::span::Accum`]). At a covered pixel `|N| <= 1`,
    /// so `N.N`, `N.L`, `N.V` in Q.60 are at most about 2^60, and with every position
    /// component below [`POSITION_LIMIT`], `|N.P|` and `P.P` below 3 * 2^61: all inside `i64`.
    nn: Quadratic<i64>,
    nl: [Linear<i64>; N],
    /// The camera's steppers (orthographic: `N.V`; perspective: `N.P`, `P.P`, `L.P`).
    persp: C,
    /// What proves a piece free of the one light's highlight ([`no_highlight`]), with the
    /// exact loop's own cut-off; `None` for perspective (the view vector changes per pixel),
    /// several lights, or no specular term.
    highlight: Option<HighlightLimit>,
    /// Per light, the `R.V` (Q1.15) at and below which its specular term is exactly 0
    /// ([`Lighting::exact_cut`]): the pixel's power is not worked out there.
    cut: [u32; N],
    /// The current piece runs the plain loop ([`Shader::plain`]).
    plain: bool,
    _f: core::marker::PhantomData<F>,
}

impl<'a, F: PixelFormat, C: Camera<N>, const S: u8, const N: usize> PhongExact<'a, F, C, S, N> {
    /// The camera is perspective.
    const PERSP: bool = C::PERSP;

    /// The lights the loops run over: a constant 1 for `N = 1`, so they unroll.
    #[inline(always)]
    fn lights(&self) -> usize {
        if N == 1 {
            1
        } else {
            self.lighting.n.min(N)
        }
    }

    /// With the camera's steppers `persp` (their contents are not read).
    pub fn new(lighting: Lighting<N>, codes: Compensations<'a>, persp: C) -> Self {
        // Each light's cut-off (16 `pow_unit` calls a light, once a draw).
        let cuts: [u32; N] = core::array::from_fn(|k| {
            if S != Spec::None as u8 && k < lighting.n {
                lighting.exact_cut(k)
            } else {
                0
            }
        });
        let highlight = (!Self::PERSP && S != Spec::None as u8 && lighting.n == 1)
            .then(|| HighlightLimit::new(&lighting.dir[0], lighting.lv[0], cuts[0]))
            .flatten();
        PhongExact {
            cut: cuts,
            highlight,
            plain: false,
            lighting,
            codes,
            n_planes: [Walk::default(); 3],
            nn_steps: SquareSteps::default(),
            nl_step: [0; N],
            nn: Quadratic::default(),
            nl: [Linear::default(); N],
            persp,
            _f: core::marker::PhantomData,
        }
    }
}

/// `a . l` for a Q(f) vector and a Q2.30 direction, and the same for its step (G extra bits).
#[inline(always)]
fn dot_linear(v: &[i64; 3], d: &[i64; 3], l: &[i32; 3]) -> Linear<i64> {
    // |l_i| <= 2^30: the 31 x 64-bit product, inline.
    let dot = |x: &[i64; 3]| -> i128 { (0..3).map(|i| mul_31_64(l[i] as i64, x[i])).sum() };
    let sat = |x: i128| x.clamp(i64::MIN as i128, i64::MAX as i128) as i64;
    Linear::new(sat(dot(v)), sat(dot(d) >> G))
}

impl<F: PixelFormat, C: Camera<N>, const S: u8, const N: usize> Shader<F>
    for PhongExact<'_, F, C, S, N>
{
    type Run = ();

    // The vertex normals are read from the piece at set-up ([`Drawn::normals`]).
    fn source(&mut self, _src: &Source<'_>) {}

    fn choose_plain(&mut self, d: &Drawn<'_>) -> bool {
        self.plain = self
            .highlight
            .as_ref()
            .is_some_and(|lim| no_highlight(lim, d.normals));
        self.plain
    }

    fn plain(&self) -> bool {
        // A constant `false` where there is no plain loop.
        !Self::PERSP && S != Spec::None as u8 && self.plain
    }

    #[inline]
    fn next_plain(&mut self, _: &mut ()) -> F::Raw {
        self.shade::<false>()
    }

    fn solid(&self, d: &Drawn<'_>) -> Option<F::Raw> {
        let (l, normals) = (&self.lighting, *d.normals);
        // What `next` gives where every `N.L <= 0`: the ambient sum alone.
        super::lighting::unlit(&l.dir[..l.n], &normals)
            .then(|| encode::<F>(&self.codes, &l.ambient))
    }

    fn setup(&mut self, d: &Drawn<'_>) {
        self.plain = false;
        let shift = if Self::PERSP {
            position_scale(d.pos)
        } else {
            0
        };
        let anchor = d.basis.anchor();
        let dn: [i64; 3] = core::array::from_fn(|c| {
            let n = d.corners(map3(*d.normals, |n| n[c] as i64));
            let pn = Plane::new(&d.basis, n);
            self.n_planes[c].start(&pn, anchor);
            if let Some(ps) = self.persp.steps_mut() {
                let p = core::array::from_fn(|j| d.pos[j][c] >> shift);
                let pp = Plane::new(&d.basis, p);
                ps.p_planes[c].start(&pp, anchor);
                ps.dp[c] = pp.step_x(POSITION_STEP_LIMIT);
            }
            pn.step_x(NORMAL_STEP_LIMIT)
        });
        if let Some(ps) = self.persp.steps_mut() {
            ps.dn = dn;
        }
        self.nn_steps = SquareSteps::new(dn);
        for k in 0..self.lights() {
            self.nl_step[k] = dot_linear(&[0; 3], &dn, &self.lighting.dir[k]).d;
        }
        if let Some(o) = self.persp.ortho_mut() {
            o.nv_step = (((dn[2] as i128) << 30) >> G) as i64;
        }
    }

    #[inline]
    fn go(&mut self, m: Move) {
        Walk::go3(&mut self.n_planes, m);
        if let Some(ps) = self.persp.steps_mut() {
            Walk::go3(&mut ps.p_planes, m);
        }
    }

    // Out of line: inlined into the back end's `emit`, its temporaries (the start's squares
    // and products) took 104 bytes of the frame under the pixel loop, the deepest path of an
    // exact draw. The call is once a run.
    #[inline(never)]
    fn begin(&mut self, run: i32, n: u32) {
        // (The clamp never binds at a covered pixel, where a component is an interpolation of
        // unit vertex normals' and so within about 2^30: it only keeps the value an `i32`.)
        let n32 = map3([0, 1, 2], |i| self.n_planes[i].at_i32(run));
        let n0 = map3(n32, |c| c as i64);
        self.nn = self.nn_steps.at(&n32, n);
        let lights = self.lights();
        for k in 0..lights {
            let v = crate::math::dot_unit(&n32, &self.lighting.dir[k]);
            self.nl[k] = Linear::new(v, self.nl_step[k]);
        }
        if let Some(ps) = self.persp.steps_mut() {
            let lim = POSITION_LIMIT;
            let p0: [i64; 3] = map3([0, 1, 2], |i| ps.p_planes[i].at(run, -lim, lim));
            let (dn, dp) = (ps.dn, ps.dp);
            ps.np = dot_differences(&n0, &dn, &p0, &dp, 0);
            ps.pp = dot_differences(&p0, &dp, &p0, &dp, 0);
            for k in 0..lights {
                ps.lp[k] = dot_linear(&p0, &dp, &self.lighting.dir[k]);
            }
        } else if let Some(o) = self.persp.ortho_mut() {
            o.nv = Linear::new(n0[2] << 30, o.nv_step);
        }
    }

    #[inline]
    fn next(&mut self, _: &mut ()) -> F::Raw {
        self.shade::<true>()
    }
}

impl<F: PixelFormat, C: Camera<N>, const S: u8, const N: usize> PhongExact<'_, F, C, S, N> {
    /// The shade (Q8.24 sums, one a channel) for `N.N = m 2^(2 half)` (`normalise_shift`'s
    /// split), with the specular term or (`SPEC` false: the plain loop) without it: `half` is
    /// a constant where inlined in [`Self::shade`]'s common path, so its shifts are constant
    /// shifts.
    #[inline(always)]
    fn lit<const SPEC: bool>(&self, m: u32, half: i32) -> [u64; 3] {
        let lights = self.lights();
        let l = &self.lighting;
        let mut s = l.ambient;
        let r = rsqrt(m) as i64;
        // x / |N| in Q2.30 = ((x >> (15 + half)) * r) >> 30 for x in Q.60 (see math.rs).
        let sh = (half + 15) as u32;
        // (|x >> sh| is about |x| / |N| * 2^15.5, within 2^31 but where a stepped value
        // ran past a needle's end: `mul_small` is exact either way.)
        let unit = |x: i64| crate::math::mul_small(crate::math::shr64(x, sh), r) >> 30;
        let persp = self.persp.steps();
        let (nv, pinv) = if let Some(ps) = persp {
            let pp = ps.pp.v.max(1) as u64;
            let (mp, hp) = normalise_shift(pp);
            let rp = rsqrt(mp) as i128;
            let cv = -((ps.np.v as i128 * r as i128 * rp) >> (60 + half + hp));
            // |N.V| <= 1 (Cauchy-Schwarz); beyond it only by rounding, or where `N.N` or
            // `P.P` was stepped past a needle's end. Clamped here, so `2 ci nv` in
            // `add_light` is below 2^61.
            let one = crate::fixed_point::UNIT_ONE as i128;
            (cv.clamp(-one, one) as i64, (rp, hp))
        } else {
            // |N.V| <= 1 but where `N.N` and `Nz` were stepped past a needle's end.
            // (Saturated to an `i32` first, the same value as [-1, 1] lies inside it, so
            // that the clamp is on one word.)
            let one = crate::fixed_point::UNIT_ONE;
            let v = self.persp.ortho().map_or(0, |o| o.nv.v);
            let nv = crate::math::sat_i32(unit(v)).clamp(-one, one);
            (nv as i64, (0, 0))
        };
        for k in 0..lights {
            let lv = if let Some(ps) = persp {
                // |L.V| <= 1 likewise.
                let one = crate::fixed_point::UNIT_ONE as i128;
                (-((ps.lp[k].v as i128 * pinv.0) >> (45 + pinv.1))).clamp(-one, one) as i64
            } else {
                l.lv[k] as i64
            };
            // Decide N.L > 0 on the stepped value (Q.60), before rounding: the specular
            // term does not vanish at the terminator when the light is behind the eye.
            let ci = if self.nl[k].v > 0 {
                unit(self.nl[k].v).max(1)
            } else {
                0
            };
            if SPEC {
                let cut = (self.cut[k] as i64) << 15;
                l.add_light::<S>(F::CHANNELS, &mut s, k, ci, EyeTerms { nv, lv, cut });
            } else {
                let eye = EyeTerms { nv, lv, cut: 0 };
                l.add_light::<{ Spec::None as u8 }>(F::CHANNELS, &mut s, k, ci, eye);
            }
        }
        s
    }

    /// [`Self::lit`] for a positive `N.N` outside [2^59, 2^61), its split worked out here:
    /// out of line, for the rare pixels. (One copy for the full and the plain loop, with
    /// `SPEC` at run time, was both larger and slower: 828 instructions a pixel against 820
    /// on Cortex-M0.)
    #[inline(never)]
    fn lit_slow<const SPEC: bool>(&self, nn: u64) -> [u64; 3] {
        let (m, half) = normalise_shift(nn);
        self.lit::<SPEC>(m, half)
    }

    /// The current pixel (with the specular term, or, `SPEC` false, without it: the plain
    /// loop), then one pixel right.
    #[inline(always)]
    fn shade<const SPEC: bool>(&mut self) -> F::Raw {
        let lights = self.lights();
        let nn = self.nn.v;
        // |N| in [0.707, 1.41): `N.N` in Q.60 is in [2^59, 2^61), where `normalise_shift`'s
        // shift is a constant (its first case), and so is every shift below. The rest (normals
        // interpolated across more than 90 degrees) are lit out of line: inlined, their
        // bit count and variable 64-bit shifts were the pixel loop's registers.
        let s = if ((1 << 59)..(1 << 61)).contains(&nn) {
            self.lit::<SPEC>((nn >> 30) as u32, 15)
        } else if nn > 0 {
            self.lit_slow::<SPEC>(nn as u64)
        } else {
            self.lighting.ambient
        };
        self.nn.step();
        for k in 0..lights {
            self.nl[k].step();
        }
        if let Some(ps) = self.persp.steps_mut() {
            ps.np.step();
            ps.pp.step();
            for k in 0..lights {
                ps.lp[k].step();
            }
        } else if SPEC {
            // (The eye cosine only feeds the specular term: the plain loop leaves it, as a
            // run starts every stepper afresh in `begin`.)
            if let Some(o) = self.persp.ortho_mut() {
                o.nv.step();
            }
        }
        encode::<F>(&self.codes, &s)
    }
}
