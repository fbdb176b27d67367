//! The shading models. One is chosen per draw ([`Shading`]); the per-pixel loops of each are
//! monomorphised for the pixel format, the accuracy tier, the camera and the specular kind,
//! so they hold no mode branches.
//!
//! The shading equation of the contract (thesis eq. 4.5):
//! `S_c = Cp_c d + sum_l I_l (Cp_c max(0, N.L) + W(i) max(0, R.V)^n)`, specular only where
//! `N.L > 0`. The reflected vector is never formed or interpolated: with `N` unit,
//! `R.V = 2 (N.L)(N.V) - L.V`, which is Phong's light-frame construction of section IV.3
//! (`Rz = 2 Zn^2 - 1`, `Rx = 2 Zn Xn`, `Ry = 2 Zn Yn`, then one dot product with the eye
//! direction) written with `Zn = N.L` and `V` expressed in the light's frame.

mod constant;
mod diffuse_table;
mod gouraud;
mod lighting;
mod phong_exact;
mod phong_fast;

pub(crate) use constant::ConstantShader;
pub(crate) use diffuse_table::DiffuseKey;
pub use diffuse_table::DiffuseTable;
pub(crate) use gouraud::GouraudShader;
pub(crate) use lighting::{light_count, spec_of, Lighting, Spec};
pub(crate) use phong_exact::{Ortho, PerspSteps, PhongExact};
pub(crate) use phong_fast::PhongFast;

use crate::math::{map3, Raw3};
use crate::pixels::PixelFormat;
use crate::raster::plane::{Basis, Move};
use crate::rom::gamma::Compensation;
use crate::vertex::ViewPos;

/// The four shading models of the contract.
///
/// Chosen per draw ([`crate::Canvas::draw`], [`crate::Bands::draw`]); each model, tier and
/// format has its own span loop, so the choice costs nothing per pixel. What a pixel costs in
/// each loop, instructions a pixel (`firmware/bench.sh`, the `scope=span` lines: one light,
/// into a [`crate::Framebuffer`], depth off; fast tier; Phong exact in its own row):
///
/// | model | M0 rgb565 | M0 rgb888 | M0 gray8 | M4F rgb565 | M4F rgb888 | M4F gray8 |
/// |---|---|---|---|---|---|---|
/// | `Faceted` | 5.03 | 9.06 | 0.06 | 3.01 | 5.98 | 0.00 |
/// | `Warnock` | 5.03 | 9.06 | 0.09 | 3.01 | 6.00 | 0.00 |
/// | `Gouraud` | 73.45 | 97.27 | 31.40 | 53.79 | 76.19 | 22.61 |
/// | `Phong` (fast) | 193.00 | 220.88 | 153.26 | 138.56 | 160.98 | 112.97 |
/// | `Phong` (exact, one light) | 762.19 | 783.26 | 578.95 | 398.71 | 417.77 | 269.85 |
///
/// The faceted and Warnock loops only store one colour (gray8 is a byte fill); the exact
/// tier's faceted, Warnock and Gouraud loops measure within 0.06 instructions a pixel of the
/// fast tier's. Per span and
/// per drawn triangle (beyond transform and cull, without a vertex cache), Rgb565, fast:
///
/// | model | M0 per span | M0 per triangle | M4F per span | M4F per triangle |
/// |---|---|---|---|---|
/// | `Faceted` | 156 | 6555 | 133 | 2265 |
/// | `Warnock` | 156 | 7342 | 134 | 2601 |
/// | `Gouraud` | 384 | 7246 | 218 | 3229 |
/// | `Phong` | 625 | 6152 | 348 | 2689 |
///
/// ```
/// use phong::Shading;
/// assert_eq!(Shading::default(), Shading::Phong);
/// assert_eq!(core::mem::size_of::<Shading>(), 1);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Shading {
    /// One shade per triangle: its own normal, shaded at its centroid.
    Faceted,
    /// Warnock's model: the light at the eye, faceted normals, and a depth cue.
    ///
    /// `S_c = cue (Cp_c d + I (Cp_c max(0, N.V) + W(i) max(0, 2 (N.V)^2 - 1)^n))` with one
    /// light of intensity `I` = the sum of the frame's light intensities (0 without lights),
    /// `cos i = N.V`, and `cue = 1 - t / 2`, `t = clamp((dist - near) / (far - near), 0, 1)`,
    /// `dist` the centroid's distance along the view axis and `[near, far]` the frame's
    /// depth range: the nearest point of the scene at full intensity, the farthest at half.
    Warnock,
    /// Gouraud: the shade at each vertex, clamped, interpolated linearly in screen space.
    Gouraud,
    /// Phong: the vertex normals interpolated in screen space and renormalised per pixel.
    #[default]
    Phong,
}

/// The compensation tables for each channel of a pixel format (gray uses `r`).
///
/// Three references to [`Compensation`]s (12 bytes on a 32-bit target, 24 on a 64-bit host);
/// the tables themselves are 2052 bytes each, in flash as `static`s. Rgb565 needs two (5 and
/// 6 bits: 4104 bytes), Rgb888 and Gray8 one. Each channel of a pixel costs one lookup
/// ([`Compensation::code`]), inside the span loop figures of [`Shading`].
///
/// ```
/// use phong::prelude::*;
/// static C5: Compensation = Compensation::new(Gamma::lit("2.2"), 31);
/// static C6: Compensation = Compensation::new(Gamma::lit("2.2"), 63);
/// static C8: Compensation = Compensation::new(Gamma::lit("2.2"), 255);
/// let rgb565 = Compensations::rgb565(&C5, &C6);
/// assert!(rgb565.fits::<Rgb565Be>() && !rgb565.fits::<Rgb888>());
/// assert!(Compensations::uniform(&C8).fits::<Gray8>());
/// let pointers = if cfg!(target_pointer_width = "64") { 24 } else { 12 };
/// assert_eq!(core::mem::size_of::<Compensations<'_>>(), pointers);
/// ```
#[derive(Clone, Copy, Debug)]
pub struct Compensations<'a> {
    /// Red (or gray).
    pub r: &'a Compensation,
    /// Green.
    pub g: &'a Compensation,
    /// Blue.
    pub b: &'a Compensation,
}

impl<'a> Compensations<'a> {
    /// One table for every channel (rgb888, gray8).
    pub fn uniform(c: &'a Compensation) -> Self {
        Compensations { r: c, g: c, b: c }
    }
    /// Rgb565: 5-bit red and blue, 6-bit green.
    pub fn rgb565(c5: &'a Compensation, c6: &'a Compensation) -> Self {
        Compensations {
            r: c5,
            g: c6,
            b: c5,
        }
    }
    /// True when the tables' code depths are the format's.
    pub fn fits<F: PixelFormat>(&self) -> bool {
        let m = F::MAX_CODES;
        self.r.max_code() == m[0]
            && (F::CHANNELS == 1 || (self.g.max_code() == m[1] && self.b.max_code() == m[2]))
    }
}

/// A source triangle, in view space, before clipping.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Source<'v> {
    /// View-space positions, by reference (the vertex cache's or the recent vertices'): a
    /// copy took 72 bytes of the front end's frame.
    pub pos: [&'v ViewPos; 3],
    /// Unit vertex normals (negated for a back face drawn two-sided), Q2.30.
    pub normals: [Raw3; 3],
    /// The unit face normal (negated likewise), Q2.30.
    pub face: Raw3,
}

impl Source<'_> {
    /// The normals negated, for a back face drawn two-sided.
    pub fn turn(&mut self) {
        let neg = |v: Raw3| map3(v, |c| -c);
        self.normals = map3(self.normals, neg);
        self.face = neg(self.face);
    }
}

/// A drawn (clipped, snapped) piece of a source triangle.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Drawn<'p> {
    pub basis: Basis,
    /// Each vertex's weights on the source corners, Q2.30.
    /// (By reference, as `pos`: the unclipped piece's are [`IDENTITY`].)
    pub w: &'p [[i32; 3]; 3],
    /// How per-corner values are weighed at the piece's vertices: `None` for the whole
    /// source triangle (unclipped: `w` is [`IDENTITY`]), else [`weigh_corners`], set by the
    /// clipper, so that a draw without one does not link the weighing.
    pub weigh: Option<Weigh>,
    /// The piece's vertices in view space (by reference, as [`Source::pos`]).
    pub pos: [&'p ViewPos; 3],
    /// The source triangle's vertex normals ([`Source::normals`], turned for a back face),
    /// for the Phong shaders, which read them here at set-up instead of keeping a copy of
    /// their own from [`Shader::source`] (72 bytes of the draw's stack each).
    pub normals: &'p [Raw3; 3],
}

/// The weights of an unclipped triangle's corners on themselves.
pub(crate) const IDENTITY: [[i32; 3]; 3] = {
    let one = crate::fixed_point::UNIT_ONE;
    [[one, 0, 0], [0, one, 0], [0, 0, one]]
};

impl Drawn<'_> {
    /// Per-corner values `v` of the source triangle at the piece's vertices. For a whole
    /// triangle that is `v` itself, which [`weigh`] with the identity would also give,
    /// exactly, after nine 64-bit products.
    #[inline]
    pub fn corners(&self, v: [i64; 3]) -> [i64; 3] {
        match self.weigh {
            None => v,
            Some(weigh) => weigh(self.w, v),
        }
    }

    /// The piece is the whole source triangle.
    #[inline]
    pub fn whole(&self) -> bool {
        self.weigh.is_none()
    }
}

/// How a clipped piece weighs per-corner values ([`Drawn::weigh`]).
pub(crate) type Weigh = fn(&[[i32; 3]; 3], [i64; 3]) -> [i64; 3];

/// [`Drawn::corners`] of a clipped piece: `v` at each of its vertices, by their weights `w`.
pub(crate) fn weigh_corners(w: &[[i32; 3]; 3], v: [i64; 3]) -> [i64; 3] {
    crate::math::map3(*w, |w| weigh(&w, v))
}

/// What every shading model provides to the span loop.
pub(crate) trait Shader<F: PixelFormat> {
    /// Once per source triangle.
    fn source(&mut self, src: &Source<'_>);
    /// After [`Shader::source`], for the drawn piece `d` of the triangle: the one colour that
    /// every pixel of the piece provably
    /// gets from this shader's own loop, where the shader can prove it. The piece is then
    /// filled with it, and [`Shader::setup`], `go`, `begin` and `next` are not called for it
    /// ([`crate::Canvas::loop_choice`]). `None`: shade it.
    fn solid(&self, _d: &Drawn<'_>) -> Option<F::Raw> {
        None
    }
    /// Once per drawn piece: its planes, each as a [`Walk`](crate::raster::plane::Walk)
    /// from the basis' anchor pixel.
    fn setup(&mut self, d: &Drawn<'_>);
    /// The next span of the piece starts where the cursor moved: every plane follows.
    fn go(&mut self, m: Move);
    /// What the pixel loop changes from pixel to pixel: the steppers, or `()` for a shader
    /// that keeps them in its own fields. Held by the loop as a local value, it lives in
    /// registers and the stack slots of the loop's own frame: a shader's fields, where the
    /// loop calls out of line (the fast tier's `lit_slow`), were stored back every pixel.
    /// (The exact tier and Gouraud keep `()`: with steppers of their own here the exact loop
    /// measured 868 instructions a pixel on Cortex-M0 instead of 866, 428.6 instead of 423.7
    /// on M4F, and Gouraud's was unchanged.)
    type Run: Copy;
    /// A run of `n >= 1` pixels starts `k` pixels into the current span (after hidden ones):
    /// the steppers from the planes' exact values at its first pixel centre. (A one-pixel
    /// run is never stepped: its steps need not be worked out.)
    fn begin(&mut self, k: i32, n: u32) -> Self::Run;
    /// The current pixel, then one pixel right.
    fn next(&mut self, run: &mut Self::Run) -> F::Raw;
    /// After [`Shader::setup`], when pieces may take a cheaper loop
    /// ([`crate::Canvas::loop_choice`]): whether this piece provably gives the same pixels
    /// in the shader's plain loop ([`Shader::next_plain`]: the Phong loop without its specular
    /// term), which it then runs. `setup` turns it off again.
    fn choose_plain(&mut self, _d: &Drawn<'_>) -> bool {
        false
    }
    /// Whether the current piece runs the plain loop.
    fn plain(&self) -> bool {
        false
    }
    /// [`Shader::next`] in the plain loop: the same pixel, where [`Shader::choose_plain`]
    /// said so.
    fn next_plain(&mut self, run: &mut Self::Run) -> F::Raw {
        self.next(run)
    }
    /// Whether the plain loop can read its colours from a [`DiffuseTable`] (the fast Phong
    /// tier with one light and a specular term): a constant, so that the other shaders'
    /// back ends have no table loop.
    const TABLED: bool = false;
    /// What this draw's table is made from ([`DiffuseTable`]), where `TABLED`.
    fn diffuse_key(&self) -> Option<DiffuseKey> {
        None
    }
    /// Whether the plain loop without a table is built: where not
    /// ([`crate::Built::plain_without_table`]), a piece of a draw without a table runs the
    /// full loop.
    const PLAIN_UNTABLED: bool = true;
    /// [`Shader::next_plain`] with its colour from `table`, made for [`Shader::diffuse_key`].
    fn next_tabled(&mut self, run: &mut Self::Run, _table: &DiffuseTable<F>) -> F::Raw {
        self.next_plain(run)
    }
    /// [`Shader::next`] with the colour of each pixel without a specular term from `table`
    /// (made for [`Shader::diffuse_key`]); `None`: every pixel as `next`. Called only where
    /// `TABLED` (the back end's choice is on that constant), by shaders that implement it.
    /// (The default does not call `next`: the back end's loop that calls this is built for
    /// every shader, then left out where the constant is false, and a copy of the exact
    /// tier's shading in it, dead, changed how the compiler built the exact tier's live
    /// loop: 11 instructions a pixel more on Cortex-M0.)
    fn next_full(&mut self, _run: &mut Self::Run, _table: Option<&DiffuseTable<F>>) -> F::Raw {
        debug_assert!(Self::TABLED, "next_full of a shader without a table loop");
        F::ZERO
    }
    /// Whether the shader has narrow copies of its full loops ([`Shader::next_narrow`],
    /// [`Shader::next_full_narrow`]): a constant, so that the other back ends build none.
    const NARROW: bool = false;
    /// Whether no shade sum of this draw can reach 2^32, so that the narrow loops' plain
    /// adds give the saturating adds' pixels (where `NARROW`).
    fn narrow(&self) -> bool {
        false
    }
    /// [`Shader::next`] where [`Shader::narrow`]: the same pixel. (The defaults call nothing,
    /// as `next_full`'s: the back end calls them only where `NARROW`.)
    fn next_narrow(&mut self, _run: &mut Self::Run) -> F::Raw {
        debug_assert!(Self::NARROW, "next_narrow of a shader without narrow loops");
        F::ZERO
    }
    /// [`Shader::next_full`] where [`Shader::narrow`]: the same pixel.
    fn next_full_narrow(
        &mut self,
        _run: &mut Self::Run,
        _table: Option<&DiffuseTable<F>>,
    ) -> F::Raw {
        debug_assert!(
            Self::NARROW,
            "next_full_narrow of a shader without narrow loops"
        );
        F::ZERO
    }
}

/// Interpolates per-corner values with Q2.30 weights.
#[inline]
pub(crate) fn weigh(w: &[i32; 3], v: [i64; 3]) -> i64 {
    use crate::math::mul_wide;
    let s = mul_wide(w[0] as i64, v[0]) + mul_wide(w[1] as i64, v[1]) + mul_wide(w[2] as i64, v[2]);
    ((s + (1 << 29)) >> 30) as i64
}

/// Luminance weights in Q.24 (0.2126, 0.7152, 0.0722), summing to exactly 2^24 so the
/// specular term, which is the same in every channel, passes through unchanged.
pub(crate) const LUMA: [u64; 3] = [3_566_836, 11_999_065, 1_211_315];

/// Display codes of a shade `s` (Q8.24 per channel, unclamped): clamp, then the
/// compensation table of each channel.
#[inline(always)]
pub(crate) fn encode<F: PixelFormat>(codes: &Compensations<'_>, s: &[u64; 3]) -> F::Raw {
    // Written out per channel rather than as a loop over `get(c)`: at opt-level "s" the
    // Cortex-M0 build kept the loop and the run-time match (firmware/README.md).
    let code = |t: &Compensation, v: u64| t.code(v.min(u32::MAX as u64) as u32);
    if F::CHANNELS == 1 {
        F::pack([code(codes.r, s[0]), 0, 0])
    } else {
        F::pack([
            code(codes.r, s[0]),
            code(codes.g, s[1]),
            code(codes.b, s[2]),
        ])
    }
}

/// [`encode`] of a shade already in Q8.24 `u32`s, one per channel (gray: `r` only).
#[inline(always)]
pub(crate) fn encode32<F: PixelFormat>(
    codes: &Compensations<'_>,
    r: u32,
    g: u32,
    b: u32,
) -> F::Raw {
    if F::CHANNELS == 1 {
        F::pack([codes.r.code(r), 0, 0])
    } else {
        F::pack([codes.r.code(r), codes.g.code(g), codes.b.code(b)])
    }
}

/// The unit vector toward the eye from view-space point `p` (perspective), Q2.30.
pub(crate) fn toward_eye(p: &ViewPos) -> Raw3 {
    crate::math::raw(&crate::math::normalize(p.map(|c| -(c as i128))))
}

/// The specular kind of `material` as the `u8` the shaders' const parameter takes.
pub(crate) fn spec_kind(material: &crate::scene::Material) -> u8 {
    spec_of(material) as u8
}
