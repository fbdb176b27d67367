//! Phong shading, fast tier: every per-pixel product fits 32 bits (one `muls` on
//! Cortex-M0), for the orthographic camera (the thesis' eye at infinity; a perspective draw
//! in the fast tier uses the exact tier's loop, whose view vector needs 64-bit products).
//!
//! The steppers are the exact tier's (`N.N` by forward differences in 64-bit adds, which
//! cost no multiply); the per-pixel arithmetic works in Q1.15: the table-only reciprocal
//! square root, the material's own power table, intensities in Q.14. Within 1 LSB of f64 at
//! 8 bits for exponents up to 16; see the error budgets for beyond.

use super::lighting::{no_highlight, HighlightLimit, Lighting, Spec};
use super::{encode32, Compensations, DiffuseKey, DiffuseTable, Drawn, Shader, Source};
use crate::math::{map3, normalise_shift};
use crate::pixels::PixelFormat;
use crate::raster::plane::{Move, Plane};
use crate::raster::span::{Linear, Quadratic};
use crate::raster::starts::Starts;
use crate::rom::pow::PowTable;
use crate::rom::reflect::fresnel5_fast;
use crate::rom::rsqrt::rsqrt_fast_in;
use core::array::from_fn;

/// Q.14 intensities saturate below 4.0 so that a Q.14 constant times a Q.16 cosine (at most
/// 2^16) stays below 2^32.
const Q14_MAX: u32 = (1 << 16) - 1;
/// The scaled dot product before the `rsqrt_fast` product: below 1.42 * 2^16 for a
/// consistent `N`, clamped to 2^17 so the product with the reciprocal (below 23171) fits a
/// `u32`. (A clamp at 92000, for a signed product, cut `|N.L|` by up to 0.7 % near the top
/// of the table's octave: 14 codes in a highlight.)
const X_MAX: u32 = 1 << 17;
/// `|N.V|` in Q.16 is kept below 1.0 so that `(ci / 2) * cv` stays below 2^31.
const Q16_MAX: i32 = (1 << 16) - 1;

/// `N`: room for the lights, 1 (the common case: one light, whose loop unrolls) or
/// [`MAX_LIGHTS`](crate::MAX_LIGHTS) (up to that many). Sized by it, the one-light shader's per-light arrays
/// take no stack for lights it cannot have (144 bytes of the draw's deepest frame).
///
/// `U`: the plain loop without a [`DiffuseTable`] is built ([`crate::Built::plain_without_table`]).
///
/// `repr(C)`, in this order, because the pixel loops' code depends on where the fields lie,
/// and differently on each core: laid out by the compiler, the shader without its copy of
/// the vertex normals (read from the piece since stage 64) took the Cortex-M4F Rgb565 loop
/// from 194.9 to 199.8 instructions a pixel. Of fourteen orders measured (the Rgb565 span
/// loop on both cores, the best three in all three formats), this one is the fastest Rgb565
/// loop on both (237.3 on M0, 191.9 on M4F, with the steppers still among the fields). Since
/// stage 78 the steppers are the loop's own ([`FastRun`]); the compiler's order then costs
/// the M0 frames 1 % (`sphere240` 10.41 -> 10.50 M), so the order stays.
#[repr(C)]
pub(crate) struct PhongFast<'a, F: PixelFormat, const S: u8, const N: usize, const U: bool = true> {
    /// The piece's normal at the cursor, on its Q.30 lattice: the span starts' `N.N`, `N.L`
    /// and `N.V` by adds ([`Starts`]).
    starts: Starts<N>,
    codes: Compensations<'a>,
    pow: &'a PowTable,
    n: usize,
    dir: [[i32; 3]; N],
    di: [[u32; 3]; N],
    wi: [u32; N],
    wi1: [u32; N],
    lv: [i32; N],
    /// `Cp_c d` in Q.30 plus 32, the final rounding's half, saturated to `u32` (see `next`).
    ambient: [u32; 3],
    /// What proves a piece free of the one light's highlight ([`no_highlight`]); `None`
    /// where the draw has no specular term to skip, more than one light, or a light that is
    /// not a unit vector.
    highlight: Option<HighlightLimit>,
    /// The frame's width and height.
    size: (u16, u16),
    /// The current piece provably has no specular term at any pixel: it runs the loop
    /// without it ([`Shader::plain`]).
    plain: bool,
    /// No shade sum of this draw can reach 2^32 ([`Self::sums_fit`]): the narrow loops
    /// ([`Shader::narrow`]) add without saturating. (After `plain`, in its padding: the
    /// other fields keep their places, see `repr(C)` above.)
    narrow: bool,
    _f: core::marker::PhantomData<F>,
}

/// The fast loop's steppers ([`Shader::Run`]: a local of the pixel loop, not the shader's
/// fields), wrapping (see [`crate::raster::span::Accum`]). At a covered pixel `N` is a convex
/// combination of unit vertex normals, so `N.N` in Q.60 is at most about 2^60 and `N.L`,
/// `N.V` in Q.30 at most about 2^30: far inside their types.
#[derive(Clone, Copy)]
pub(crate) struct FastRun<const N: usize> {
    nn: Quadratic<i64>,
    nl: [Linear<i32>; N],
    nv: Linear<i32>,
}

/// The stepped cosines' numerators at one pixel, by value (so that the out-of-line
/// [`PhongFast::lit_slow`] does not take the loop's steppers by reference, which would keep
/// them in memory): `N.L` per light and `N.V`, Q.30.
#[derive(Clone, Copy)]
struct Cosines<const N: usize> {
    nl: [i32; N],
    nv: i32,
}

impl<const N: usize> FastRun<N> {
    #[inline(always)]
    fn cosines(&self) -> Cosines<N> {
        Cosines {
            nl: from_fn(|k| self.nl[k].v),
            nv: self.nv.v,
        }
    }
}

fn q14(x: u64) -> u32 {
    (x >> 10).min(Q14_MAX as u64) as u32
}

/// The diffuse cosine, Q.16 (at most 2^16), of the stepped `N.L > 0` (Q.30) for the
/// reciprocal length `r` (Q2.14) and the cosines' first shift `shift_in` (see
/// [`PhongFast::lit`]): `shift_in(nl)` is below about 1.42 * 2^16, clamped to 2^17 so that
/// the product with `r` (below 23171) fits a `u32`. One function for the shaded loops and the
/// diffuse table's ([`super::DiffuseTable`]), so that both take the same cosine.
#[inline(always)]
fn diffuse(r: u32, nl: i32, shift_in: impl Fn(i32) -> i32) -> u32 {
    diffuse_unclamped(r, nl, shift_in).min(1 << 16)
}

/// [`diffuse`] before its clamp to 2^16 (below 2^17.5): the table loop's, whose table takes
/// any cosine at or above 2^16 as 2^16 ([`DiffuseTable::colour`]), one compare for both.
#[inline(always)]
fn diffuse_unclamped(r: u32, nl: i32, shift_in: impl Fn(i32) -> i32) -> u32 {
    ((shift_in(nl) as u32).min(X_MAX) * r) >> 14
}

/// A normal whose `N.N` is outside [2^59, 2^61) (but positive): its reciprocal length and
/// the extra factor `2^up` for [`slow_shift`]. (Out of line: one copy for the shaded loops'
/// rare path and the diffuse table's.)
#[inline(never)]
fn slow_scale(nn: i64) -> (u32, i32) {
    let (m30, half) = normalise_shift(nn as u64);
    // m30 in [2^29, 2^31): m in [2^13, 2^15).
    let (m, up) = (m30 >> 16, 15 - half);
    (rsqrt_fast_in(m), up)
}

/// The cosines' first shift for [`slow_scale`]'s `up`.
#[inline(always)]
fn slow_shift(up: i32) -> impl Fn(i32) -> i32 {
    move |x: i32| -> i32 {
        if up <= 14 {
            x >> (14 - up)
        } else {
            // |x| < 2^(30 - up) here (|N| < 2^-up), so the shift cannot overflow.
            x << (up - 14).min(16)
        }
    }
}

impl<'a, F: PixelFormat, const S: u8, const N: usize, const U: bool> PhongFast<'a, F, S, N, U> {
    /// For a frame of `size` pixels (the span starts' reference pixel is in it:
    /// [`Starts::reset`]).
    pub fn new(
        l: &Lighting<N>,
        pow: &'a PowTable,
        codes: Compensations<'a>,
        size: (u16, u16),
    ) -> Self {
        let di = from_fn(|k| l.di[k].map(q14));
        let (wi, wi1) = (from_fn(|k| q14(l.wi[k])), from_fn(|k| q14(l.wi1[k])));
        // With the final rounding's half (32) added once here (see `next`).
        let ambient = l
            .ambient
            .map(|a| ((a << 6) + 32).min(u32::MAX as u64) as u32);
        PhongFast {
            // (Worked out only where the narrow loops are built: `Shader::NARROW`.)
            narrow: <Self as Shader<F>>::NARROW && Self::sums_fit(&ambient, &di, &wi, &wi1),
            size,
            codes,
            pow,
            n: l.n.min(N),
            dir: from_fn(|k| l.dir[k]),
            di,
            wi,
            wi1,
            lv: from_fn(|k| l.lv[k] >> 15),
            highlight: (S != Spec::None as u8 && N == 1 && l.n == 1)
                .then(|| HighlightLimit::new(&l.dir[0], l.lv[0], pow.cut()))
                .flatten(),
            plain: false,
            ambient,
            starts: Starts::default(),
            _f: core::marker::PhantomData,
        }
    }
}

impl<F: PixelFormat, const S: u8, const N: usize, const U: bool> PhongFast<'_, F, S, N, U> {
    /// Whether every shade sum of a draw with these constants stays below 2^32 at every
    /// pixel: the ambient term, then per light at most `di 2^16` (a Q.16 cosine is at most
    /// 2^16) and the specular term `2 w p`, at most `w 2^16` (the power is at most 2^15 in
    /// Q1.15; `w` is `wi`, or with Fresnel's term at most `wi + wi1`, clamped to Q14_MAX).
    /// Then a sum never saturates, and plain adds give the saturating adds' bits: the narrow
    /// loops' ([`Shader::narrow`]). With intensities up to 1.0 (`Cp I <= 1`, `W <= 1`,
    /// ambient `Cp d <= 1`) the bound is at most 3 * 2^30 + 32: every such draw fits.
    fn sums_fit(ambient: &[u32; 3], di: &[[u32; 3]; N], wi: &[u32; N], wi1: &[u32; N]) -> bool {
        (0..3).all(|c| {
            let lights: u64 = (0..N)
                .map(|k| {
                    let w = match S {
                        s if s == Spec::None as u8 => 0,
                        s if s == Spec::Fresnel as u8 => (wi[k] + wi1[k]).min(Q14_MAX),
                        _ => wi[k],
                    };
                    (di[k][c] as u64 + w as u64) << 16
                })
                .sum();
            ambient[c] as u64 + lights <= u32::MAX as u64
        })
    }

    /// A shade sum's add: saturating, or, `NARROW` (a draw whose sums fit, [`Self::sums_fit`]),
    /// plain, which is then the same sum (checked where debug assertions are on).
    #[inline(always)]
    fn add<const NARROW: bool>(a: u32, b: u32) -> u32 {
        if NARROW {
            debug_assert!(a.checked_add(b).is_some(), "a narrow draw's sum overflowed");
            a.wrapping_add(b)
        } else {
            a.saturating_add(b)
        }
    }

    /// How many lights the loops go over: a constant 1 for the one-light shader (so that its
    /// loops unroll and their state stays in locals), else the draw's count.
    #[inline(always)]
    fn lights(&self) -> usize {
        if N == 1 {
            1
        } else {
            self.n
        }
    }

    /// A normal whose `N.N` is outside [2^59, 2^61) (but positive): its table input by an even
    /// shift, and the extra factor 2^up folded into the cosines' first shift. `spec` as
    /// [`Self::lit`]'s, at run time: one copy for the full and the plain loop (as two, 360
    /// bytes more flash on Cortex-M0 for a path that few pixels take).
    #[inline(never)]
    fn lit_slow(&self, nn: i64, c: Cosines<N>, spec: bool) -> [u32; 3] {
        let (r, up) = slow_scale(nn);
        self.lit::<false>(r, c, spec, slow_shift(up))
    }

    /// [`diffuse`] for a normal outside the common range, as [`Self::lit_slow`] (the
    /// diffuse table's loop: [`Self::shade_tabled`]).
    #[inline(never)]
    fn diffuse_slow(nn: i64, nl: i32) -> u32 {
        let (r, up) = slow_scale(nn);
        diffuse(r, nl, slow_shift(up))
    }

    /// The shade in Q.30 (plus the rounding half, see `next`) for the reciprocal length `r`
    /// (Q2.14) and the cosines' first shift `shift_in`: x / |N| in Q.16 for x in Q.30 is
    /// `shift_in(x) * r >> 14` (below 2^16 * 2^14.5). `spec`: with the specular term (the
    /// plain loop, for pieces proven to have none, leaves it out; a constant where inlined).
    #[inline(always)]
    fn lit<const NARROW: bool>(
        &self,
        r: u32,
        c: Cosines<N>,
        spec: bool,
        shift_in: impl Fn(i32) -> i32,
    ) -> [u32; 3] {
        // The shade accumulates in Q.30 (no 64-bit products): a Q.14 constant times a Q.16
        // cosine is below 2^32, so no term is rounded before the final shift. (Accumulating
        // in Q.14 lost up to 4 codes near black at gamma 2.2.) The sums saturate at 2^32 - 1
        // in a `u32`: anything at or above 2^30 (1.0) encodes as the top code either way, so
        // the saturation changes no display code, and the accumulators stay in registers
        // (a `[u64; 3]` on the stack cost about 80 instructions a pixel on Cortex-M0). In a
        // narrow draw (`NARROW`, see `sums_fit`) no sum can reach 2^32, and plain adds give
        // the same sums.
        let [mut s0, mut s1, mut s2] = self.ambient;
        let lights = self.lights();
        // The cosine to the eye, clamped to +-Q16_MAX: |xs| is about |N.V| / |N| * 2^16 *
        // sqrt(m) < 1.42 * 2^16; on magnitudes clamped to 2^17 the product with r
        // (< 23171) is below 2^32 in a u32. (The clamp on the magnitude, before the sign.)
        let cv = {
            let xs = shift_in(c.nv);
            let mag = (((xs.unsigned_abs().min(X_MAX) * r) >> 14) as i32).min(Q16_MAX);
            if xs < 0 {
                -mag
            } else {
                mag
            }
        };
        for k in 0..lights {
            // The contract adds the specular term wherever N.L > 0, and with the light
            // behind the eye it does not vanish as N.L -> 0+: decide on the stepped Q.30
            // value, not on the Q.16 cosine, which rounds the terminator's last pixels to 0.
            if c.nl[k] <= 0 {
                continue;
            }
            let ci = diffuse(r, c.nl[k], &shift_in);
            // Q.14 (< 2^16) times Q.16 (<= 2^16): below 2^32.
            let di = self.di[k];
            s0 = Self::add::<NARROW>(s0, di[0] * ci);
            if F::CHANNELS == 3 {
                s1 = Self::add::<NARROW>(s1, di[1] * ci);
                s2 = Self::add::<NARROW>(s2, di[2] * ci);
            }
            if S == Spec::None as u8 || !spec {
                continue;
            }
            // R.V = 2 ci cv - L.V in Q1.15; (ci / 2) * cv is below 2^31.
            let rv = ((((ci >> 1) as i32) * cv) >> 15) - self.lv[k];
            // Below the power table's cut-off the term is exactly 0 (`PowTable::eval`), and
            // adding 0 changes no sum: skip it there, not only at `R.V <= 0`.
            if rv <= 0 || (rv as u32) < self.pow.cut() {
                continue;
            }
            // (The table takes anything at or above 1.0 as 1.0.)
            let p = self.pow.eval(rv as u32);
            // Q.14, at most Q14_MAX (`wi` is, by `q14`; the Fresnel sum is clamped).
            let w = if S == Spec::Fresnel as u8 {
                (self.wi[k] + ((self.wi1[k] * fresnel5_fast(ci >> 1)) >> 15)).min(Q14_MAX)
            } else {
                self.wi[k]
            };
            // Q.14 (< 2^16) times Q.15 (<= 2^15) is below 2^31; doubled into Q.30.
            let t = (w * p) << 1;
            s0 = Self::add::<NARROW>(s0, t);
            if F::CHANNELS == 3 {
                s1 = Self::add::<NARROW>(s1, t);
                s2 = Self::add::<NARROW>(s2, t);
            }
        }
        [s0, s1, s2]
    }

    /// The cosine to the eye, Q.16, clamped to +-Q16_MAX: |xs| is about |N.V| / |N| * 2^16 *
    /// sqrt(m) < 1.42 * 2^16; on magnitudes clamped to 2^17 the product with r (< 23171) is
    /// below 2^32 in a u32. (The clamp on the magnitude, before the sign.)
    ///
    /// This, [`Self::specular`] and the `add_*` sums are [`Self::lit`]'s arithmetic for the
    /// full loop's table path ([`Self::shade_full`]); `lit` keeps its own copy written out,
    /// on purpose: through these helpers its loops compiled worse (measured on stage 104's
    /// code: `sphere240` +0.8 % on Cortex-M4F, the M0 span loop +0.9 a pixel, and through
    /// the array helpers `lit_slow` 52 bytes longer, past the RP2040 example's flash must).
    /// The two must give the same bits: `tests/loop_choice.rs` draws every built-in scene in
    /// every model, format and tier with the table and without it, and compares.
    #[inline(always)]
    fn eye_cosine(r: u32, nv: i32, shift_in: impl Fn(i32) -> i32) -> i32 {
        let xs = shift_in(nv);
        let mag = (((xs.unsigned_abs().min(X_MAX) * r) >> 14) as i32).min(Q16_MAX);
        if xs < 0 {
            -mag
        } else {
            mag
        }
    }

    /// Light `k`'s specular term (Q.30) at a pixel of diffuse cosine `ci` (Q.16, `N.L > 0`)
    /// and eye cosine `cv`: `None` where it is exactly 0, or `spec` is false.
    #[inline(always)]
    fn specular(&self, k: usize, ci: u32, cv: i32, spec: bool) -> Option<u32> {
        if S == Spec::None as u8 || !spec {
            return None;
        }
        // R.V = 2 ci cv - L.V in Q1.15; (ci / 2) * cv is below 2^31.
        let rv = ((((ci >> 1) as i32) * cv) >> 15) - self.lv[k];
        // Below the power table's cut-off the term is exactly 0 (`PowTable::eval`), and
        // adding 0 changes no sum: skip it there, not only at `R.V <= 0`.
        if rv <= 0 || (rv as u32) < self.pow.cut() {
            return None;
        }
        // (The table takes anything at or above 1.0 as 1.0.)
        let p = self.pow.eval(rv as u32);
        // Q.14, at most Q14_MAX (`wi` is, by `q14`; the Fresnel sum is clamped).
        let w = if S == Spec::Fresnel as u8 {
            (self.wi[k] + ((self.wi1[k] * fresnel5_fast(ci >> 1)) >> 15)).min(Q14_MAX)
        } else {
            self.wi[k]
        };
        // Q.14 (< 2^16) times Q.15 (<= 2^15) is below 2^31; doubled into Q.30.
        Some((w * p) << 1)
    }

    /// The sums `s` with light `k`'s diffuse term for the cosine `ci`: Q.14 (< 2^16) times
    /// Q.16 (<= 2^16) is below 2^32.
    #[inline(always)]
    fn add_diffuse<const NARROW: bool>(
        &self,
        [s0, s1, s2]: [u32; 3],
        k: usize,
        ci: u32,
    ) -> [u32; 3] {
        let di = self.di[k];
        let add = Self::add::<NARROW>;
        if F::CHANNELS == 3 {
            [
                add(s0, di[0] * ci),
                add(s1, di[1] * ci),
                add(s2, di[2] * ci),
            ]
        } else {
            [add(s0, di[0] * ci), s1, s2]
        }
    }

    /// The sums `s` with a specular term `t` (the same in every channel).
    #[inline(always)]
    fn add_specular<const NARROW: bool>([s0, s1, s2]: [u32; 3], t: u32) -> [u32; 3] {
        let add = Self::add::<NARROW>;
        if F::CHANNELS == 3 {
            [add(s0, t), add(s1, t), add(s2, t)]
        } else {
            [add(s0, t), s1, s2]
        }
    }
}

impl<F: PixelFormat, const S: u8, const N: usize, const U: bool> Shader<F>
    for PhongFast<'_, F, S, N, U>
{
    type Run = FastRun<N>;

    // The vertex normals are read from the piece at set-up ([`Drawn::normals`]).
    fn source(&mut self, _src: &Source<'_>) {}

    // One light only: with more, the pieces free of every highlight are fewer, and each
    // plain loop is another copy of the pixel loop in flash.
    // (Out of line, as `solid`: inlined into the back end's set-up, their temporaries were
    // in its frame, under the planes' divisions, the deepest calls of a draw.)
    #[inline(never)]
    fn choose_plain(&mut self, d: &Drawn<'_>) -> bool {
        self.plain = N == 1
            && self
                .highlight
                .as_ref()
                .is_some_and(|lim| no_highlight(lim, d.normals));
        self.plain
    }

    #[inline(never)]
    fn solid(&self, d: &Drawn<'_>) -> Option<F::Raw> {
        let normals = *d.normals;
        // What `next` gives where every `N.L <= 0`: the ambient sum alone, through its final
        // shift.
        let [a0, a1, a2] = self.ambient.map(|s| s >> 6);
        super::lighting::unlit(&self.dir[..self.n], &normals)
            .then(|| encode32::<F>(&self.codes, a0, a1, a2))
    }

    fn setup(&mut self, d: &Drawn<'_>) {
        self.plain = false;
        let anchor = d.basis.anchor();
        let lights = self.lights();
        let r = self.starts.reset(anchor, self.size);
        // One plane at a time: each is on the stack only while its lattice is taken.
        for c in 0..3 {
            let n = d.corners(map3(*d.normals, |n| n[c] as i64));
            self.starts.component(c, &Plane::new(&d.basis, n), r);
        }
        self.starts.finish(&self.dir, lights);
    }

    #[inline]
    fn go(&mut self, m: Move) {
        let lights = self.lights();
        self.starts.go(m, &self.dir, lights);
    }

    #[inline]
    fn begin(&mut self, k: i32, _n: u32) -> FastRun<N> {
        let lights = self.lights();
        let (nn, nl, nv) = self.starts.at(k, &self.dir, lights);
        FastRun { nn, nl, nv }
    }

    // Always inline: each is called from one place per back end (`fill_run`'s pixel loops),
    // and a call per pixel costs more than the pixel's shading spills.
    #[inline(always)]
    fn next(&mut self, run: &mut FastRun<N>) -> F::Raw {
        self.shade::<true, false>(run)
    }

    fn plain(&self) -> bool {
        // A constant `false` where there is no plain loop (no specular term, or several
        // lights), so that `fill_run` has one loop there.
        S != Spec::None as u8 && N == 1 && self.plain
    }

    #[inline(always)]
    fn next_plain(&mut self, run: &mut FastRun<N>) -> F::Raw {
        self.shade::<false, false>(run)
    }

    const TABLED: bool = S != Spec::None as u8 && N == 1;
    const PLAIN_UNTABLED: bool = U;

    fn diffuse_key(&self) -> Option<DiffuseKey> {
        // Only where a piece can take the plain loop ([`Self::choose_plain`]).
        (Self::TABLED && self.highlight.is_some()).then(|| DiffuseKey {
            ambient: self.ambient,
            di: self.di[0],
        })
    }

    #[inline(always)]
    fn next_tabled(&mut self, run: &mut FastRun<N>, table: &DiffuseTable<F>) -> F::Raw {
        self.shade_tabled(run, table)
    }

    #[inline(always)]
    fn next_full(&mut self, run: &mut FastRun<N>, table: Option<&DiffuseTable<F>>) -> F::Raw {
        self.shade_full::<false>(run, table)
    }

    // Not on ARMv6-M: there a plain add saves two instructions a sum, but each narrow loop
    // is another copy of a full loop (about 1 KB), which the RP2040 example's flash must has
    // no room for (see `Built`). Elsewhere the copies are linked where a draw builds them.
    const NARROW: bool = !crate::math::THUMB1;

    fn narrow(&self) -> bool {
        self.narrow
    }

    #[inline(always)]
    fn next_narrow(&mut self, run: &mut FastRun<N>) -> F::Raw {
        self.shade::<true, true>(run)
    }

    #[inline(always)]
    fn next_full_narrow(
        &mut self,
        run: &mut FastRun<N>,
        table: Option<&DiffuseTable<F>>,
    ) -> F::Raw {
        self.shade_full::<true>(run, table)
    }
}

impl<F: PixelFormat, const S: u8, const N: usize, const U: bool> PhongFast<'_, F, S, N, U> {
    /// The plain loop's pixel with its colour from `table` (made for this shader's
    /// [`Shader::diffuse_key`]), then one pixel right: the diffuse cosine as [`Self::lit`]
    /// takes it (0 where the light is behind the normal, or the normal has no length: the
    /// ambient colour), then the table's colour for it, which is what `lit` and the encode
    /// give for it (see [`DiffuseTable`]).
    #[inline(always)]
    fn shade_tabled(&self, run: &mut FastRun<N>, table: &DiffuseTable<F>) -> F::Raw {
        let (nn, nl) = (run.nn.v, run.nl[0].v);
        let ci = if nl <= 0 {
            0
        } else if ((1 << 59)..(1 << 61)).contains(&nn) {
            diffuse_unclamped(rsqrt_fast_in((nn >> 46) as u32), nl, |x| x >> 14)
        } else if nn > 0 {
            Self::diffuse_slow(nn, nl)
        } else {
            0
        };
        run.nn.step();
        run.nl[0].step();
        table.colour(ci)
    }

    /// The full loop's pixel ([`Self::shade`] with the specular term), its colour from
    /// `table` wherever the specular term is 0: there the shade is the plain loop's, whose
    /// colour the table holds for every cosine ([`DiffuseTable`]), so the three channels'
    /// products, sums and encode are left out and the pixel is the same. (One light, as
    /// [`Shader::TABLED`]; `None`: a draw without a table, every pixel through the sums.)
    #[inline(always)]
    fn shade_full<const NARROW: bool>(
        &self,
        run: &mut FastRun<N>,
        table: Option<&DiffuseTable<F>>,
    ) -> F::Raw {
        if N != 1 {
            return self.shade::<true, NARROW>(run);
        }
        let nn = run.nn.v;
        let c = run.cosines();
        // As in `shade`: the common range's shift a constant, the rest out of line.
        let sums = if ((1 << 59)..(1 << 61)).contains(&nn) {
            let r = rsqrt_fast_in((nn >> 46) as u32);
            let shift_in = |x: i32| x >> 14;
            let cv = Self::eye_cosine(r, c.nv, shift_in);
            // Where N.L <= 0 the light adds nothing (as in `lit`): the ambient sums, which
            // are the sums at a cosine of 0, and so the table's colour there.
            let (ci, t) = if c.nl[0] > 0 {
                let ci = diffuse(r, c.nl[0], shift_in);
                (ci, self.specular(0, ci, cv, true))
            } else {
                (0, None)
            };
            match (table, t) {
                (Some(table), None) => Err(table.colour(ci)),
                (_, t) => {
                    let s = self.add_diffuse::<NARROW>(self.ambient, 0, ci);
                    Ok(t.map_or(s, |t| Self::add_specular::<NARROW>(s, t)))
                }
            }
        } else if nn > 0 {
            Ok(self.lit_slow(nn, c, true))
        } else {
            Ok(self.ambient)
        };
        run.nn.step();
        run.nl[0].step();
        run.nv.step();
        match sums {
            // As `shade`'s final shift and encode.
            Ok([s0, s1, s2]) => encode32::<F>(&self.codes, s0 >> 6, s1 >> 6, s2 >> 6),
            Err(raw) => raw,
        }
    }

    /// The current pixel (with the specular term, or, `SPEC` false, without it: the plain
    /// loop), then one pixel right.
    #[inline(always)]
    fn shade<const SPEC: bool, const NARROW: bool>(&self, run: &mut FastRun<N>) -> F::Raw {
        let nn = run.nn.v;
        let c = run.cosines();
        // |N| in [0.707, 1.41): N.N in Q.60 is in [2^59, 2^61), the table's domain after one
        // fixed shift (m in [2^13, 2^15), so no clamp is needed). Only normals interpolated
        // across more than 90 degrees leave it: their shift is worked out out of line, so the
        // common path's shift is a constant.
        let [s0, s1, s2] = if ((1 << 59)..(1 << 61)).contains(&nn) {
            let r = rsqrt_fast_in((nn >> 46) as u32);
            self.lit::<NARROW>(r, c, SPEC, |x| x >> 14)
        } else if nn > 0 {
            self.lit_slow(nn, c, SPEC)
        } else {
            self.ambient
        };
        // One light: a constant trip count, so the loop unrolls and its state stays in locals.
        let lights = self.lights();
        run.nn.step();
        for k in 0..lights {
            run.nl[k].step();
        }
        // The eye cosine only feeds the specular term: the plain loop leaves it (a run starts
        // every stepper afresh in `begin`).
        if SPEC {
            run.nv.step();
        }
        // Q.30 to Q.24, rounded: the sums started from the ambient term plus 32, so this is
        // (s + 32) >> 6 of the shade s. Where the sum saturated, s + 32 >= 2^32 - 1 and so
        // s >= 2^32 - 33: both ways at least 2^26 - 1, past 1.0 (2^24), the top code.
        let q24 = |s: u32| s >> 6;
        encode32::<F>(&self.codes, q24(s0), q24(s1), q24(s2))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixed_point::Gamma;
    use crate::{Compensation, Rgb565Be};

    const ONE: u64 = 1 << 24; // Q8.24
    const UNIT: i32 = 1 << 30; // Q2.30

    /// The tests' seeded source ([`crate::math::xorshift64`]): the same cases every run.
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> u64 {
            crate::math::xorshift64(&mut self.0)
        }
        fn below(&mut self, n: u64) -> u64 {
            self.next() % n
        }
    }

    fn lighting(spec: Spec, di: [u64; 3], w: u64, ambient: [u64; 3], lv: i32) -> Lighting<1> {
        lights::<1>(spec, 1, [di], [w], ambient, [lv])
    }

    /// `n` of `N` lights, each with its diffuse weights, specular weight and `L.V`, and an
    /// intensity of `1 / n`.
    fn lights<const N: usize>(
        spec: Spec,
        n: usize,
        di: [[u64; 3]; N],
        w: [u64; N],
        ambient: [u64; 3],
        lv: [i32; N],
    ) -> Lighting<N> {
        Lighting::<N> {
            n,
            dir: [[0, 0, UNIT]; N],
            di,
            wi: w,
            // Each light's full intensity `1 / n`: `I (1 - W)` is what `W` leaves of it.
            wi1: w.map(|w| (ONE / n as u64).saturating_sub(w)),
            lv,
            ambient,
            exponent: 8,
            spec,
            at_eye: false,
        }
    }

    /// For one specular kind `S` and room for `N` lights (1 to `N` of them lit): random
    /// draws' constants, from dim to past saturation (intensities up to 4.0, where a sum
    /// can pass 2^32), and at each a spread of pixels with the extremes of every input (the
    /// cosines at 1.0, `R.V` at 1.0, the largest reciprocal length). Where `sums_fit` says
    /// the draw is narrow, the narrow sums equal the saturating ones at every pixel (and
    /// `add`'s check that no plain add overflowed holds); returns how many draws were narrow
    /// and how many not.
    fn narrow_matches<const S: u8, const N: usize>(spec: Spec, seed: u64) -> (u32, u32) {
        let (c5, c6) = (
            Compensation::new(Gamma::from_bits(0x23333), 31),
            Compensation::new(Gamma::from_bits(0x23333), 63),
        );
        let codes = Compensations::rgb565(&c5, &c6);
        let pow = PowTable::new(8);
        let mut rng = Rng(seed);
        let (mut narrow, mut wide) = (0, 0);
        for _ in 0..400 {
            let n = 1 + rng.below(N as u64) as usize;
            // Up to 1.0, 2.0 or 4.0, divided among the lights.
            let mut level = || (rng.below(ONE + 1) << rng.below(3)) / n as u64;
            let di: [[u64; 3]; N] = from_fn(|_| [level(), level(), level()]);
            let (w, ambient) = (from_fn(|_| level()), [level(), level(), level()]);
            let lv = from_fn(|_| rng.below(2 * UNIT as u64 + 1) as i32 - UNIT);
            let l = lights::<N>(spec, n, di, w, ambient, lv);
            let sh = PhongFast::<Rgb565Be, S, N, true>::new(&l, &pow, codes, (240, 240));
            if !sh.narrow {
                wide += 1;
                continue;
            }
            narrow += 1;
            let extremes = [
                UNIT,
                UNIT - 1,
                UNIT / 2,
                1,
                0,
                -1,
                -UNIT,
                i32::MAX,
                i32::MIN,
            ];
            for i in 0..200 {
                let mut pick = || match i % 3 {
                    0 => extremes[rng.below(extremes.len() as u64) as usize],
                    _ => rng.next() as i32 >> rng.below(3),
                };
                let nl = from_fn(|_| pick());
                let nv = pick();
                // The reciprocal lengths the table gives (below 23171), and its extremes.
                let r = match i % 5 {
                    0 => 23170,
                    1 => 1 << 14,
                    _ => rng.below(23171) as u32,
                };
                let c = Cosines { nl, nv };
                let shift = |x: i32| x >> 14;
                assert_eq!(
                    sh.lit::<true>(r, c, true, shift),
                    sh.lit::<false>(r, c, true, shift),
                    "{l:?} r {r} nl {nl:?} nv {nv}"
                );
            }
        }
        (narrow, wide)
    }

    /// The narrow loops' sums are the saturating loops' wherever `sums_fit` allows them, for
    /// every specular kind; both kinds of draw occur among the cases.
    #[test]
    fn narrow_sums_are_the_saturating_sums() {
        for (i, (narrow, wide)) in [
            narrow_matches::<{ Spec::None as u8 }, 1>(Spec::None, 0x9e37_79b9_7f4a_7c15),
            narrow_matches::<{ Spec::Constant as u8 }, 1>(Spec::Constant, 0x2545_f491_4f6c_dd1d),
            narrow_matches::<{ Spec::Fresnel as u8 }, 1>(Spec::Fresnel, 0x1405_7b7e_f767_814f),
            narrow_matches::<{ Spec::None as u8 }, 4>(Spec::None, 0x5851_f42d_4c95_7f2d),
            narrow_matches::<{ Spec::Constant as u8 }, 4>(Spec::Constant, 0x1405_7b7e_f767_814e),
            narrow_matches::<{ Spec::Fresnel as u8 }, 4>(Spec::Fresnel, 0x9e37_79b9_7f4a_7c16),
        ]
        .into_iter()
        .enumerate()
        {
            assert!(
                narrow > 20 && wide > 20,
                "kind {i}: {narrow} narrow, {wide} not"
            );
        }
    }

    /// `sums_fit` at its edge: the largest bound that fits 2^32 is narrow, one unit more of
    /// any term is not; and a draw of intensities up to 1.0 (the benchmark's material and a
    /// white one with `W` 1) always is.
    #[test]
    fn sums_fit_at_its_edge() {
        type Sh<'a> = PhongFast<'a, Rgb565Be, { Spec::Constant as u8 }, 1, true>;
        let (di, w) = (40_000u32, 20_000u32);
        let a = (u32::MAX as u64 - ((di as u64 + w as u64) << 16)) as u32;
        assert!(Sh::sums_fit(&[a; 3], &[[di; 3]], &[w], &[0]));
        assert!(!Sh::sums_fit(&[a + 1, a, a], &[[di; 3]], &[w], &[0]));
        assert!(!Sh::sums_fit(&[a; 3], &[[di, di, di + 1]], &[w], &[0]));
        assert!(!Sh::sums_fit(&[a; 3], &[[di; 3]], &[w + 1], &[0]));
        // Fresnel's weight reaches `wi + wi1` (clamped to Q14_MAX).
        type Fr<'a> = PhongFast<'a, Rgb565Be, { Spec::Fresnel as u8 }, 1, true>;
        assert!(Fr::sums_fit(&[a; 3], &[[di; 3]], &[w / 2], &[w - w / 2]));
        assert!(!Fr::sums_fit(
            &[a; 3],
            &[[di; 3]],
            &[w / 2],
            &[w - w / 2 + 1]
        ));
        let (c5, c6) = (
            Compensation::new(Gamma::from_bits(0x23333), 31),
            Compensation::new(Gamma::from_bits(0x23333), 63),
        );
        let codes = Compensations::rgb565(&c5, &c6);
        let pow = PowTable::new(8);
        for (di, w, ambient) in [
            (
                [ONE * 8 / 10, ONE * 55 / 100, ONE * 3 / 10],
                ONE / 2,
                [ONE / 10; 3],
            ),
            ([ONE; 3], ONE, [ONE; 3]),
        ] {
            let l = lighting(Spec::Constant, di, w, ambient, UNIT);
            let sh = Sh::new(&l, &pow, codes, (240, 240));
            assert_eq!(sh.narrow, !crate::math::THUMB1, "{l:?}");
        }
    }
}
