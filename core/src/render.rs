//! The draw call: per-object constants, then per triangle transform, clip, cull, project,
//! set up, and scan into spans that are depth-tested, shaded and written.

use crate::depth::DepthBuffer;
use crate::frame::{Frame, Proj, MAX_LIGHTS};
use crate::math::{map3, min_max3, sat_i32, Raw3};
use crate::pixels::{PixelFormat, SpanTarget};
use crate::raster::clip::{clip, inside, ClipScratch, Corners, Polygon};
use crate::raster::plane::{area2, Basis, Cursor, Plane, Walk, G};
use crate::raster::{centre_line, scan, Rows, SpanSink};
use crate::scene::Object;
use crate::scratch::{FrontScratch, InScratch, OnStack, Scratch, Workspace};
use crate::shade::{
    light_count, Compensations, ConstantShader, DiffuseTable, Drawn, GouraudShader, Lighting,
    Ortho, PerspSteps, PhongExact, PhongFast, Shader, Shading, Source, IDENTITY,
};
use crate::stats::{GeometryCounts, SpanCounts, Stats};
use crate::trace::{NoTrace, Trace, TriangleTrace};
use crate::variants::{built, Unbuilt, Variants};
use crate::vertex::{
    clip_plane, clip_planes, project, project_ortho_wide, project_perspective, ObjectConsts,
    Perspective, RecentVertices, ViewPos, ViewVertex, OUT_CLIP, OUT_FRAME,
};

mod sealed {
    pub trait Sealed {}
}

/// An accuracy tier, chosen at compile time: [`Exact`] or [`Fast`]
/// (`canvas.draw::<Fast>(..)`). It changes only the Phong span loop: on Cortex-M0, Rgb565,
/// 762.22 instructions a pixel exact, 193.00 fast (`firmware/bench.sh`; every format in
/// [`Shading`]'s docs).
pub trait Tier: sealed::Sealed {
    /// True for the exact tier.
    const EXACT: bool;
}

/// Within 1 LSB of f64 at 8 bits for every exponent up to 256; 64-bit products.
/// Phong, Rgb565, one light: 762.19 instructions a pixel on Cortex-M0, 398.71 on Cortex-M4F
/// (`firmware/bench.sh`, span loop).
#[derive(Clone, Copy, Debug, Default)]
pub struct Exact;
/// Every per-pixel product fits 32 bits (orthographic Phong); within 1 LSB up to exponent 16.
/// A perspective Phong draw in this tier runs the exact tier's loop (counted in
/// [`Stats::fast_as_exact`]). Phong, Rgb565: 193.00 instructions a pixel on Cortex-M0, 138.56
/// on Cortex-M4F (`firmware/bench.sh`, span loop).
#[derive(Clone, Copy, Debug, Default)]
pub struct Fast;
impl sealed::Sealed for Exact {}
impl sealed::Sealed for Fast {}
impl Tier for Exact {
    const EXACT: bool = true;
}
impl Tier for Fast {
    const EXACT: bool = false;
}

/// Why a draw was refused (nothing is drawn), or the target's own error `E` (the draw
/// stopped at the span the target refused; the spans before it were written).
/// [`Framebuffer`](crate::Framebuffer)'s `E` is [`Infallible`](core::convert::Infallible).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DrawError<E = core::convert::Infallible> {
    /// This triangle names a vertex past the end of `positions`.
    IndexOutOfRange {
        /// The triangle's index.
        triangle: usize,
    },
    /// Gouraud and Phong need one normal per position.
    MissingNormals,
    /// The target is narrower than the frame, or shorter (unless drawing a band:
    /// [`Canvas::band`]), or the depth buffer is not the size of the target's part of the
    /// frame (the whole frame, or the band's `width x rows`).
    SizeMismatch,
    /// The compensation tables' code depths are not the pixel format's.
    CompensationMismatch,
    /// The vertex cache ([`Canvas::with_vertex_cache`]) has fewer entries than the mesh has
    /// positions (or, for [`crate::Bands`], than all the frame's meshes have together).
    VertexCacheTooSmall {
        /// Entries needed.
        needed: usize,
    },
    /// The band ([`Canvas::band`]) starts at or below the frame's last line.
    BandOutsideFrame,
    /// The draw needs a loop that its [`Variants`] argument did not build (the frame's
    /// camera or light count, the material, or the model).
    NotBuilt(Unbuilt),
    /// The target (a display's `DrawTarget`) returned this error; the draw stopped there.
    Target(E),
}

impl DrawError {
    /// The same refusal for a target whose error type is `E` (a refusal carries no target
    /// error).
    pub fn widen<E>(self) -> DrawError<E> {
        match self {
            DrawError::IndexOutOfRange { triangle } => DrawError::IndexOutOfRange { triangle },
            DrawError::MissingNormals => DrawError::MissingNormals,
            DrawError::SizeMismatch => DrawError::SizeMismatch,
            DrawError::CompensationMismatch => DrawError::CompensationMismatch,
            DrawError::VertexCacheTooSmall { needed } => DrawError::VertexCacheTooSmall { needed },
            DrawError::BandOutsideFrame => DrawError::BandOutsideFrame,
            DrawError::NotBuilt(u) => DrawError::NotBuilt(u),
            DrawError::Target(never) => match never {},
        }
    }
}

/// A target, its optional depth buffer and compensation tables, and the draw statistics.
///
/// Holds no pixels of its own (with a [`Framebuffer`](crate::Framebuffer): 112 bytes on
/// 32-bit Arm, 116 with a [`Scratch`], 160 on a 64-bit host: `size_of`, measured): the RAM is
/// the target's, plus 2 bytes a pixel of
/// depth buffer and 48 bytes a vertex of cache if given. A 240 x 240 Phong fast frame of a
/// sphere (33659 pixels, 112 triangles drawn, 28 of them in one colour, depth on, a vertex
/// cache and a [`DiffuseTable`](crate::DiffuseTable)) takes
/// 7275960 instructions on Cortex-M0, 5046960 on Cortex-M4F (`firmware/bench.sh`,
/// `sphere240`); the loops' own
/// figures are in [`Shading`]'s docs.
///
/// ```
/// use phong::prelude::*;
/// # fn main() -> Result<(), Box<dyn core::error::Error>> {
/// # static C5: Compensation = Compensation::new(Gamma::lit("2.2"), 31);
/// # static C6: Compensation = Compensation::new(Gamma::lit("2.2"), 63);
/// # static METAL: Material = Material::polished_metal();
/// # let (one, z) = (ObjCoord::ONE, ObjCoord::ZERO);
/// # let positions = [[z, one, z], [-one, -one, z], [one, -one, z]];
/// # let normals = [[Unit::ZERO, Unit::ZERO, Unit::ONE]; 3];
/// # let mesh = Mesh { positions: &positions, normals: &normals, triangles: &[[0, 1, 2]] };
/// # let object = Object { mesh, transform: phong::Transform::IDENTITY, material: &METAL, two_sided: false };
/// # let lights = [Light::default()];
/// # let frame = Frame::new(&FrameSettings {
/// #     width: 32,
/// #     height: 32,
/// #     camera: Camera {
/// #         eye: [Coord::ZERO, Coord::ZERO, Coord::from_num(10)],
/// #         target: [Coord::ZERO; 3],
/// #         up: [Coord::ZERO, Coord::ONE, Coord::ZERO],
/// #         projection: Projection::Orthographic { view_height: Coord::from_num(3) },
/// #     },
/// #     lights: &lights,
/// #     ambient: Ratio::lit("0.1"),
/// #     depth_range: [Coord::from_num(8), Coord::from_num(12)],
/// # })?;
/// let mut pixels = [0u8; Framebuffer::<Rgb565Be>::bytes(32, 32)];
/// let mut depth = [0u16; 32 * 32];
/// let target = Framebuffer::<Rgb565Be>::new(&mut pixels, 32, 32)?;
/// let depth = DepthBuffer::new(&mut depth, 32, 32)?;
/// let mut canvas = Canvas::new(target, Compensations::rgb565(&C5, &C6), Some(depth))?;
/// canvas.draw::<Fast>(&frame, &object, Shading::Phong)?;
/// assert!(canvas.stats.pixels > 0);
/// # Ok(())
/// # }
/// ```
pub struct Canvas<'a, F: PixelFormat, T: SpanTarget<F>, W: Workspace<'a> = OnStack> {
    /// Where pixels go.
    pub target: T,
    /// The depth buffer; `None` skips all depth work (fine for one convex object).
    pub depth: Option<DepthBuffer<'a>>,
    /// Counters of what was drawn and skipped.
    pub stats: Stats,
    codes: Compensations<'a>,
    vertices: Option<&'a mut [ViewVertex]>,
    /// Where the draws keep their working memory ([`Canvas::with_scratch`]).
    work: W,
    /// [`Canvas::with_diffuse_table`].
    diffuse: Option<&'a mut DiffuseTable<F>>,
    /// The frame line the target's first row shows, when drawing a band ([`Canvas::band`]).
    band: Option<u16>,
    /// The target's error from the last draw's back end, handed back by `draw_from`.
    failed: Option<T::Error>,
    /// [`Canvas::loop_choice`].
    choose: bool,
    _f: core::marker::PhantomData<F>,
}

/// Where a draw's vertices come from.
pub(crate) enum Vertices<'c> {
    /// Each triangle transforms its own corners (no RAM).
    Corners,
    /// Transform every mesh vertex once into the cache, then draw from it.
    Fill(&'c mut [ViewVertex]),
    /// The cache already holds this mesh under this frame (a later band of the same frame).
    Ready(&'c [ViewVertex]),
    /// Corners transformed per triangle, with what the mesh's band index says of this band
    /// ([`BandSkip`]).
    Rows(BandSkip<'c>),
}

/// What a band's front end reads of a mesh's row index ([`crate::Bands::with_row_index`]),
/// made ready by [`crate::bands::RowIndex::mark_band`] before the band draws: per triangle
/// one bit, set where the band passes over it (culled in an earlier band, or outside this
/// band's lines), and the persistent culled bits, set here as triangles are culled.
pub(crate) struct BandSkip<'c> {
    pub culled: &'c mut [u16],
    pub skip: &'c [u16],
}

impl BandSkip<'_> {
    fn skips(&self, t: usize) -> bool {
        self.skip
            .get(t / 16)
            .is_some_and(|w| w & (1 << (t % 16)) != 0)
    }

    /// Marks triangle `t` culled (back face, off screen, degenerate: none of which depends
    /// on the band) for the later bands.
    fn cull(&mut self, t: usize) {
        if let Some(w) = self.culled.get_mut(t / 16) {
            *w |= 1 << (t % 16);
        }
    }
}

impl<'a, F: PixelFormat, T: SpanTarget<F>> Canvas<'a, F, T> {
    /// A canvas; the compensation tables must match `F`'s code depths.
    pub fn new(
        target: T,
        codes: Compensations<'a>,
        depth: Option<DepthBuffer<'a>>,
    ) -> Result<Self, DrawError<T::Error>> {
        if !codes.fits::<F>() {
            return Err(DrawError::CompensationMismatch);
        }
        Ok(Canvas {
            target,
            depth,
            stats: Stats::default(),
            codes,
            vertices: None,
            work: OnStack,
            diffuse: None,
            band: None,
            failed: None,
            choose: true,
            _f: core::marker::PhantomData,
        })
    }
}

impl<'a, F: PixelFormat, T: SpanTarget<F>, W: Workspace<'a>> Canvas<'a, F, T, W> {
    /// Makes the target (and the depth buffer) one band of the frame: their first row is the
    /// frame's line `first_row`, and a draw writes only the frame lines they hold,
    /// `first_row..first_row + rows` (`rows` the target's height, cut at the frame's
    /// bottom; the depth buffer must be `frame width x rows`). Every pixel is computed exactly
    /// as in a whole-frame draw, so the bands of a frame put together are the whole-frame
    /// picture, bit for bit. Triangles outside the band are skipped before any set-up
    /// ([`Stats::outside_band`]). [`crate::Bands`] runs the whole loop (and keeps the
    /// vertex cache from band to band).
    ///
    /// Without it the target must hold the whole frame ([`DrawError::SizeMismatch`]
    /// otherwise), so a framebuffer that is too short is an error, never a silent band.
    pub fn band(mut self, first_row: u16) -> Self {
        self.band = Some(first_row);
        self
    }

    /// The frame lines a draw of `frame` writes, or why there are none.
    fn rows(&self, frame: &Frame) -> Result<Rows, DrawError> {
        let ((tw, th), (fw, fh)) = (self.target.size(), frame.size());
        let first = self.band.unwrap_or(0);
        if first >= fh {
            return Err(DrawError::BandOutsideFrame);
        }
        let whole = self.band.is_none();
        if tw < fw || th == 0 || (whole && th < fh) {
            return Err(DrawError::SizeMismatch);
        }
        let rows = Rows {
            first,
            end: fh.min(first.saturating_add(th)),
        };
        if self
            .depth
            .as_ref()
            .is_some_and(|d| d.size() != (fw, rows.end - first))
        {
            return Err(DrawError::SizeMismatch);
        }
        Ok(rows)
    }

    /// Gives the draws a vertex cache: each draw then transforms, normalises and projects
    /// each mesh vertex once, into `cache`, instead of each triangle's three corners (a
    /// closed mesh has about twice as many triangles as vertices, so this is about 6 times
    /// fewer vertex transforms). `cache` needs one entry per position of the largest mesh
    /// drawn ([`DrawError::VertexCacheTooSmall`] otherwise): 48 bytes a vertex. The pictures
    /// are the same with and without it.
    pub fn with_vertex_cache(mut self, cache: &'a mut [ViewVertex]) -> Self {
        self.vertices = Some(cache);
        self
    }

    /// Gives the draws working memory in the caller's RAM instead of on the stack (a
    /// [`Scratch`]: the recent vertices and the clipper's polygons): every draw then needs
    /// less stack, and a draw that clips about what one that does not needs. The pictures
    /// and [`Stats`] are the same with and without it.
    ///
    /// The canvas's type says where its draws work ([`Workspace`]: [`OnStack`] by default,
    /// [`InScratch`] from here), so that a draw links and reserves stack for one front end.
    /// A function that takes either kind of canvas names the workspace:
    ///
    /// ```
    /// use phong::{Canvas, DrawError, Fast, Frame, Object, Rgb565Be, Shading, SpanTarget, Workspace};
    ///
    /// fn draw_all<'a, T: SpanTarget<Rgb565Be>, W: Workspace<'a>>(
    ///     canvas: &mut Canvas<'a, Rgb565Be, T, W>,
    ///     frame: &Frame,
    ///     objects: &[Object<'_>],
    /// ) -> Result<(), DrawError<T::Error>> {
    ///     for o in objects {
    ///         canvas.draw::<Fast>(frame, o, Shading::Phong)?;
    ///     }
    ///     Ok(())
    /// }
    /// ```
    ///
    /// On a board the scratch is best a `static` (all zeros, so in `.bss`:
    /// [`Scratch::EMPTY`]), taken once, e.g. by `cortex_m::singleton!`.
    pub fn with_scratch(self, scratch: &'a mut Scratch) -> Canvas<'a, F, T, InScratch<'a>> {
        self.with_work(InScratch::new(scratch))
    }

    /// The canvas with its draws working in `work`.
    pub(crate) fn with_work<W2: Workspace<'a>>(self, work: W2) -> Canvas<'a, F, T, W2> {
        Canvas {
            target: self.target,
            depth: self.depth,
            stats: self.stats,
            codes: self.codes,
            vertices: self.vertices,
            work,
            diffuse: self.diffuse,
            band: self.band,
            failed: self.failed,
            choose: self.choose,
            _f: core::marker::PhantomData,
        }
    }

    /// Gives the draws a table of the plain loop's colours by diffuse cosine (see
    /// [`DiffuseTable`]): a piece of the fast Phong tier that runs the plain loop
    /// ([`Canvas::loop_choice`]) then reads each pixel's colour from it instead of working out
    /// and encoding three channels, and so does the full loop at each pixel whose specular
    /// term is 0. A draw makes the table for its material and light, or
    /// keeps it where the last draw made it for the same ones; one that steps through more
    /// colours than it holds ([`DiffuseTable::refused`]) draws with the ordinary plain loop.
    /// The pictures are the same with and without it. (One table serves one material and
    /// light at a time: draws that alternate between materials make it again each time, about
    /// 49 000 instructions on Cortex-M0 for the benchmark's material, so draw the objects of
    /// one material one after another.)
    pub fn with_diffuse_table(mut self, table: &'a mut DiffuseTable<F>) -> Self {
        self.diffuse = Some(table);
        self
    }

    /// Per drawn piece of a triangle, the cheapest loop that provably gives the same
    /// pixels as the model's own loop: on by default (`on = false`: every piece runs the full
    /// loop, for measuring). The pictures are the same either way, bit for bit (tested for
    /// every model, tier and format, `tests/loop_choice.rs`); [`Stats::solid`] and
    /// [`Stats::plain`] count the choices. Two choices exist.
    ///
    /// **One colour**: a piece that provably has one display code everywhere is filled with
    /// it (through [`SpanTarget::fill_solid`]: a `fill_solid` on a `DrawTarget`), with no
    /// shading set-up, no span set-up and no shading per pixel; the depth test still runs per
    /// pixel. Proven where
    ///
    /// - Phong (either tier): every light's `N.L` is at most `-2^-9` at each of the
    ///   triangle's three vertex normals (tested in 16-bit products; the proof needs
    ///   `-2^-10`). `N.L` at a pixel is the interpolation of those values, off by below
    ///   `2^-17` through the planes' and steppers' rounding at any span length a frame
    ///   allows, so the loop gives it no diffuse and no specular term: the ambient colour
    ///   (every pixel of a triangle facing away from every light);
    /// - Gouraud: the unclipped triangle's three clamped vertex shades are equal in every
    ///   channel (the planes are then exactly constant): a triangle lit by nothing but the
    ///   ambient term, or a flat one;
    /// - Faceted and Warnock already shade one colour a piece, with their own 6-instruction
    ///   loop.
    ///
    /// **The plain loop** (Phong, either tier, orthographic, one light, a material with a
    /// specular term): a piece whose specular term is provably exactly 0 at every pixel runs
    /// a copy of the pixel loop without it. The fast loop's power table gives exactly 0 below
    /// its cut-off (`PowTable::cut`); the exact loop's term rounds to 0 in its Q8.24 sum while
    /// `W I x^n < 2^-24`. The piece is taken when `R.V` stays `2^-7` below the cut-off at
    /// every normal interpolated between its vertex normals (the fast loop's own `R.V` is
    /// within about `2^-10` of the exact one): for `N = sum w_i n_i`, `R.V - T` has the sign
    /// of the quadratic form `sum w_i w_j B(n_i, n_j)`, with the bilinear form
    /// `B(x, y) = (x.L)(y.V) + (y.L)(x.V) - (L.V + T)(x.y)`, which is negative for every
    /// convex combination when its six terms are; they are tested in 32-bit products with a
    /// margin for their rounding, and the vertex normals must be within 60 degrees of each
    /// other. About 140 instructions a piece on Cortex-M0; on the 240 x 240 torus 810 of
    /// 1152 pieces take it in the fast tier, 608 in the exact one.
    pub fn loop_choice(mut self, on: bool) -> Self {
        self.choose = on;
        self
    }

    /// Draws `object` in tier `Ti` with the model `shading`: a [`Shading`], which builds
    /// every loop, or a [`Variants`] type that builds only those it names (such as
    /// [`only::Phong`](crate::only::Phong)).
    pub fn draw<Ti: Tier>(
        &mut self,
        frame: &Frame,
        object: &Object<'_>,
        shading: impl Variants,
    ) -> Result<(), DrawError<T::Error>> {
        self.draw_traced::<Ti, NoTrace>(frame, object, shading, &mut NoTrace)
    }

    /// [`Canvas::draw`], reporting each drawn triangle and written pixel to `trace`.
    pub fn draw_traced<Ti: Tier, Tr: Trace>(
        &mut self,
        frame: &Frame,
        object: &Object<'_>,
        shading: impl Variants,
        trace: &mut Tr,
    ) -> Result<(), DrawError<T::Error>> {
        check_draw(frame, object, shading).map_err(DrawError::widen)?;
        let n = object.mesh.positions.len();
        let mut cache = self.vertices.take();
        let vertices = match cache.as_deref_mut() {
            Some(c) if c.len() < n => Err(DrawError::VertexCacheTooSmall { needed: n }.widen()),
            Some(c) => Ok(Vertices::Fill(c)),
            None => Ok(Vertices::Corners),
        };
        let consts = ObjectConsts::new(frame, &object.transform);
        let drawn = vertices
            .and_then(|v| self.draw_from::<Ti, Tr, _>(frame, object, &consts, shading, trace, v));
        self.vertices = cache;
        drawn
    }

    /// The draw, with its vertices from `vertices` (the mesh and the variants already
    /// checked: [`check_draw`]).
    ///
    /// Every arm of the model's match that `V` does not build is cut at compile time (its
    /// guard is `V::BUILT`'s constant), so its loops are not linked. An input that reaches
    /// none of the arms built (which `check_draw` refuses first) is refused here too.
    pub(crate) fn draw_from<Ti: Tier, Tr: Trace, V: Variants>(
        &mut self,
        frame: &Frame,
        object: &Object<'_>,
        consts: &ObjectConsts,
        variants: V,
        trace: &mut Tr,
        vertices: Vertices<'_>,
    ) -> Result<(), DrawError<T::Error>> {
        // (Taken out of the canvas for the draw, as the vertex cache is by `draw_traced`.)
        let mut taken = self.work.take();
        let scratch = taken.as_deref_mut();
        // The front end's perspective projection is linked only when built, and the copy of
        // the front end that works in a scratch (see `front_end`) only for a canvas whose
        // type has one: both constants, so that one arm is linked.
        let drawn = match (V::BUILT.perspective, W::SCRATCH) {
            (true, true) => self.draw_as::<Ti, Tr, V, true, true>(
                frame, object, consts, variants, trace, vertices, scratch,
            ),
            (true, false) => self.draw_as::<Ti, Tr, V, true, false>(
                frame, object, consts, variants, trace, vertices, None,
            ),
            (false, true) => self.draw_as::<Ti, Tr, V, false, true>(
                frame, object, consts, variants, trace, vertices, scratch,
            ),
            (false, false) => self.draw_as::<Ti, Tr, V, false, false>(
                frame, object, consts, variants, trace, vertices, None,
            ),
        };
        self.work.put(taken);
        drawn
    }

    /// [`Self::draw_from`], its front end built for perspective frames or not (`PERSP`), and
    /// for working in a [`Scratch`] or not (`SCRATCH`: `scratch` is `Some` then, else
    /// `None`).
    #[allow(clippy::too_many_arguments)]
    fn draw_as<Ti: Tier, Tr: Trace, V: Variants, const PERSP: bool, const SCRATCH: bool>(
        &mut self,
        frame: &Frame,
        object: &Object<'_>,
        consts: &ObjectConsts,
        variants: V,
        trace: &mut Tr,
        vertices: Vertices<'_>,
        scratch: Option<&mut Scratch>,
    ) -> Result<(), DrawError<T::Error>> {
        let built = V::BUILT;
        let shading = variants.shading();
        let not_built = |u| Err(DrawError::NotBuilt(u));
        let rows = self.rows(frame).map_err(DrawError::widen)?;
        let smooth = matches!(shading, Shading::Gouraud | Shading::Phong);
        // The front end's optional parts, as pointers that are `None` where not built, so
        // that their code is not linked (see [`Parts`]).
        let parts = Parts {
            faces: (!smooth && (built.faceted || built.warnock))
                .then_some(ObjectConsts::face_normal as FaceNormal),
            clip: built.clipping.then_some(clip_and_project as Clipper),
            clip_in: built.clipping.then_some(clip_in_scratch as ScratchClipper),
        };
        let codes = self.codes;
        // The lighting constants are made in `run`, where the shader is built from them: made
        // here, they sat in this frame under the whole draw (264 bytes on Cortex-M0).
        let at_eye = shading == Shading::Warnock;
        let lights = light_count(frame, at_eye);
        let persp = PERSP && frame.is_perspective();
        if !PERSP && frame.is_perspective() {
            return not_built(Unbuilt::Perspective);
        }
        // The scratch's two parts: the front end's, and the one-light perspective Phong
        // shader's steppers (see `exact!` below).
        let (scratch, mut persp_steps) = match scratch {
            Some(s) => (Some(&mut s.front), Some(&mut s.persp)),
            None => (None, None),
        };
        let ctx: Ctx<Tr, PERSP, SCRATCH> = Ctx {
            frame,
            object,
            consts,
            parts,
            at_eye,
            rows,
            vertices,
            scratch,
            trace,
        };
        // What the shaders are built from, for constructors that capture nothing (capturing
        // closures, one per shader a draw builds, each took a stack slot of its own under
        // the draw).
        let with = ShaderInputs {
            frame,
            pow: &object.material.pow,
            codes,
            warnock: shading == Shading::Warnock,
        };
        let refused = match shading {
            Shading::Faceted | Shading::Warnock if built.faceted || built.warnock => {
                if !built.has(shading) {
                    return not_built(Unbuilt::Model(shading));
                }
                // One light (Warnock's always): the shader's lighting sized for one, 168
                // bytes less under the draw than for `MAX_LIGHTS` (as for Gouraud below).
                if lights == 1 {
                    self.run(ctx, &with, |l, w| {
                        ConstantShader::<F, 1>::new(w.frame, l, w.codes, w.warnock)
                    })
                } else if built.many_lights {
                    self.run(ctx, &with, |l, w| {
                        ConstantShader::<F, { MAX_LIGHTS }>::new(w.frame, l, w.codes, w.warnock)
                    })
                } else {
                    return not_built(Unbuilt::LightCount);
                }
            }
            Shading::Gouraud if built.gouraud => {
                if lights == 1 {
                    self.run(ctx, &with, |l, w| {
                        GouraudShader::<F, 1>::new(w.frame, l, w.codes)
                    })
                } else if built.many_lights {
                    self.run(ctx, &with, |l, w| {
                        GouraudShader::<F, { MAX_LIGHTS }>::new(w.frame, l, w.codes)
                    })
                } else {
                    return not_built(Unbuilt::LightCount);
                }
            }
            Shading::Phong if built.phong => {
                let s = crate::shade::spec_kind(object.material);
                if !Ti::EXACT && persp {
                    self.stats.fast_as_exact = self.stats.fast_as_exact.saturating_add(1);
                }
                if Ti::EXACT || persp {
                    // One light: the steppers' loops unroll (`N` = 1; the exact loop 479 ->
                    // 444 a pixel on Cortex-M4F), and the shader holds one light's
                    // steppers, not `MAX_LIGHTS`' (the perspective shader's frame is the
                    // deepest of a draw clipped to the near plane). Orthographic, always
                    // (this branch is the exact tier's there); perspective (the exact tier
                    // and the fast tier's fallback) only where the draw builds no other
                    // light count: with `Built::many_lights` on, both sets would be
                    // linked, about 15 KB of code each on Cortex-M0 (a second set for the
                    // fallback was 20 KB of an application's), so such a draw keeps the
                    // `MAX_LIGHTS` set for perspective.
                    let one = lights == 1 && (!persp || !built.many_lights);
                    // `$one`: the one-light shader's draw (its camera's steppers where they
                    // live), `$cn`: the camera for `MAX_LIGHTS` (see `PhongExact`'s `Camera`).
                    macro_rules! exact {
                        ($one:expr, $cn:ty, $s:literal) => {
                            if one {
                                $one
                            } else if built.many_lights {
                                self.run(ctx, &with, |l, w| {
                                    PhongExact::<F, $cn, $s, { MAX_LIGHTS }>::new(
                                        l,
                                        w.codes,
                                        <$cn>::EMPTY,
                                    )
                                })
                            } else {
                                return not_built(Unbuilt::LightCount);
                            }
                        };
                    }
                    // The one-light shader with steppers `$c` of its own.
                    macro_rules! own {
                        ($c:ty, $s:literal) => {
                            self.run(ctx, &with, |l, w| {
                                PhongExact::<F, $c, $s, 1>::new(l, w.codes, <$c>::EMPTY)
                            })
                        };
                    }
                    // The one-light perspective shader: with a scratch, its steppers are the
                    // scratch's, so that its frame, under the whole draw, is 208 bytes
                    // smaller (on Cortex-M0 the deepest draw with a scratch, clipped to the
                    // near plane, was this shader's). (`SCRATCH` a constant: a draw with a
                    // scratch links no one-light perspective shader with steppers of its
                    // own, 21 KB of the Cortex-M0 benchmark image. A `match`: through
                    // `Option::and_then`, the closure's copy of `ctx` was 72 bytes more
                    // under every draw with a scratch.)
                    macro_rules! persp_one {
                        ($s:literal) => {
                            if SCRATCH {
                                // (A scratch taken already draws nothing, as the front end.)
                                match persp_steps.take() {
                                    Some(steps) => self.run(ctx, &with, |l, w| {
                                        PhongExact::<F, &mut PerspSteps<1>, $s, 1>::new(
                                            l, w.codes, steps,
                                        )
                                    }),
                                    None => None,
                                }
                            } else {
                                own!(PerspSteps<1>, $s)
                            }
                        };
                    }
                    let (none, fresnel) = (built.no_specular, built.fresnel);
                    match (persp, s) {
                        (false, 0) if none => exact!(own!(Ortho, 0), Ortho, 0),
                        (false, 1) => exact!(own!(Ortho, 1), Ortho, 1),
                        (false, _) if fresnel => exact!(own!(Ortho, 2), Ortho, 2),
                        (true, 0) if none => exact!(persp_one!(0), PerspSteps<{ MAX_LIGHTS }>, 0),
                        (true, 1) => exact!(persp_one!(1), PerspSteps<{ MAX_LIGHTS }>, 1),
                        (true, _) if fresnel => {
                            exact!(persp_one!(2), PerspSteps<{ MAX_LIGHTS }>, 2)
                        }
                        (_, 0) => return not_built(Unbuilt::NoSpecular),
                        _ => return not_built(Unbuilt::Fresnel),
                    }
                } else {
                    let (none, fresnel, many) =
                        (built.no_specular, built.fresnel, built.many_lights);
                    match (s, lights == 1) {
                        (0, true) if none => self.run(ctx, &with, |l, w| {
                            PhongFast::<F, 0, 1>::new(&l, w.pow, w.codes, w.frame.size())
                        }),
                        (1, true) if !built.plain_without_table => self.run(ctx, &with, |l, w| {
                            PhongFast::<F, 1, 1, false>::new(&l, w.pow, w.codes, w.frame.size())
                        }),
                        (1, true) => self.run(ctx, &with, |l, w| {
                            PhongFast::<F, 1, 1>::new(&l, w.pow, w.codes, w.frame.size())
                        }),
                        (_, true) if fresnel && !built.plain_without_table => {
                            self.run(ctx, &with, |l, w| {
                                PhongFast::<F, 2, 1, false>::new(&l, w.pow, w.codes, w.frame.size())
                            })
                        }
                        (_, true) if fresnel => self.run(ctx, &with, |l, w| {
                            PhongFast::<F, 2, 1>::new(&l, w.pow, w.codes, w.frame.size())
                        }),
                        (0, false) if none && many => self.run(ctx, &with, |l, w| {
                            PhongFast::<F, 0, { MAX_LIGHTS }>::new(
                                &l,
                                w.pow,
                                w.codes,
                                w.frame.size(),
                            )
                        }),
                        (1, false) if many => self.run(ctx, &with, |l, w| {
                            PhongFast::<F, 1, { MAX_LIGHTS }>::new(
                                &l,
                                w.pow,
                                w.codes,
                                w.frame.size(),
                            )
                        }),
                        (_, false) if fresnel && many => self.run(ctx, &with, |l, w| {
                            PhongFast::<F, 2, { MAX_LIGHTS }>::new(
                                &l,
                                w.pow,
                                w.codes,
                                w.frame.size(),
                            )
                        }),
                        (_, false) if !many => return not_built(Unbuilt::LightCount),
                        (0, _) => return not_built(Unbuilt::NoSpecular),
                        _ => return not_built(Unbuilt::Fresnel),
                    }
                }
            }
            _ => return not_built(Unbuilt::Model(shading)),
        };
        match (self.failed.take(), refused) {
            (Some(e), _) => Err(DrawError::Target(e)),
            (None, Some(u)) => not_built(u),
            (None, None) => Ok(()),
        }
    }

    /// The monomorphised part of a draw: wraps `shader` with the target, the depth buffer
    /// and the trace into a [`BackEnd`], and hands it to the one non-generic front end.
    ///
    /// The shader comes as its constructor, so that it is built here, in this function's
    /// frame, and only once (a `PhongExact` is about 900 bytes), from the lighting constants
    /// made here too: they are dead once the shader holds what it needs, so their slot is
    /// this frame's for the rest of the draw (made by the caller, they took 344 bytes of the
    /// deepest stack of every draw on Cortex-M0).
    /// Out of line: inlined into the draw's match, every variant's back end took its own
    /// stack slot in the one frame. Returns the part the front end stopped for, if any
    /// ([`Unbuilt::Clipping`]).
    #[inline(never)]
    fn run<'w, Sh: Shader<F>, Tr: Trace, const PERSP: bool, const SCRATCH: bool, const N: usize>(
        &mut self,
        ctx: Ctx<'_, '_, Tr, PERSP, SCRATCH>,
        with: &ShaderInputs<'w>,
        shader: impl FnOnce(Lighting<N>, &ShaderInputs<'w>) -> Sh,
    ) -> Option<Unbuilt> {
        let Ctx {
            frame,
            object,
            consts,
            parts,
            at_eye,
            rows,
            vertices,
            scratch,
            trace,
        } = ctx;
        let mut shader = build_shader::<F, Sh, N>(frame, object.material, at_eye, with, shader);
        // The plain loop's colour table, where this shader's plain loop can read one.
        let diffuse = match self.diffuse.as_deref_mut() {
            Some(t) if Sh::TABLED && self.choose => shader
                .diffuse_key()
                .and_then(|k| t.prepare(&k, &self.codes)),
            _ => None,
        };
        let mut back = Fill {
            shader: &mut shader,
            target: &mut self.target,
            first_row: rows.first,
            depth: self.depth.as_mut(),
            depth_plane: Walk::default(),
            depth_step: 0,
            cursor: Cursor::default(),
            stats: SpanCounts::default(),
            failed: None,
            choose: self.choose,
            solid: None,
            diffuse,
            trace,
            _f: core::marker::PhantomData,
        };
        let persp: Perspective = if PERSP {
            Some(project_perspective)
        } else {
            None
        };
        // The front end adds its counts of geometry to the canvas's counters, the back end
        // spans and pixels to its own, added after: disjoint fields. (Returned by the front
        // end, its counters took two copies in this frame, 116 bytes on Cortex-M0.)
        let (b, total) = (&mut back, &mut self.stats);
        let refused = if SCRATCH {
            front_end_scratch(
                frame, object, consts, parts, persp, rows, vertices, scratch, b, total,
            )
        } else {
            front_end(
                frame, object, consts, parts, persp, rows, vertices, b, total,
            )
        };
        self.stats += back.stats;
        self.failed = back.failed;
        refused
    }
}

/// The draw's shader from its constructor and the lighting constants, made out of line: the
/// constants (264 bytes on Cortex-M0) and the constructor's temporaries live in this frame,
/// which has returned before the front end runs. (Made in [`Canvas::run`], they held their
/// slots in its frame under the whole draw.)
#[inline(never)]
fn build_shader<'w, F: PixelFormat, Sh, const N: usize>(
    frame: &Frame,
    material: &crate::Material,
    at_eye: bool,
    with: &ShaderInputs<'w>,
    make: impl FnOnce(Lighting<N>, &ShaderInputs<'w>) -> Sh,
) -> Sh {
    make(Lighting::new::<F>(frame, material, at_eye), with)
}

/// What a draw's shader is built from besides the lighting constants ([`build_shader`]).
struct ShaderInputs<'w> {
    frame: &'w Frame,
    /// The material's power table (the fast Phong shader's).
    pow: &'w crate::rom::pow::PowTable,
    codes: Compensations<'w>,
    /// The constant shader as Warnock's (the light at the eye).
    warnock: bool,
}

/// What the front end hands each triangle to: the draw's shader, span loop, depth test and
/// target, monomorphised per model, tier and format ([`Fill`]). Called per triangle and per
/// span, never per pixel, so a dynamic call costs nothing measurable and the front end
/// exists once in the binary instead of once per shader (issue 12: the 128-bit set-up was
/// copied into every variant).
trait BackEnd {
    /// Once per source triangle that survives culling.
    fn source(&mut self, src: &Source<'_>);
    /// Once per drawn piece: the shader's set-up, the depth plane, the trace.
    /// (`tt` assembles the triangle's trace record, called only by a trace that reads it.)
    /// (`depth`: the piece's vertices' depth codes, Q16.16.)
    fn setup(&mut self, d: &Drawn<'_>, depth: [u32; 3], tt: &dyn Fn() -> TriangleTrace);
    /// One span of the current piece.
    fn span(&mut self, y: i32, x0: i32, x1: i32);
    /// The target refused a span: the draw stops.
    fn failed(&self) -> bool;
}

/// The span sink of the edge walk: forwards to the back end.
struct ToBack<'b>(&'b mut dyn BackEnd);

impl SpanSink for ToBack<'_> {
    #[inline]
    fn span(&mut self, y: i32, x0: i32, x1: i32) {
        self.0.span(y, x0, x1)
    }
}

/// The geometry of a draw, the same code for every model, tier and format: vertices to view
/// space (once each with a cache), clipping, projection, culling, triangle set-up and the
/// edge walk. Adds its counters (vertices, triangles, culled, degenerate, clipped) to `stats`;
/// returns the part it stopped for, if any ([`Unbuilt::Clipping`]).
///
/// `persp`: its perspective projection, `None` where no perspective frame reaches it (the
/// draw's [`Variants`] did not build them, and the draw refused such a frame before it got
/// here: see [`Perspective`]).
///
/// `SCRATCH`: the copy for a draw with a [`Scratch`] (`scratch`, which the other copy
/// ignores): the recent vertices are there, not in this frame, and a triangle past a clip
/// plane is clipped there ([`clip_in_scratch`]) and its pieces drawn here, from this frame,
/// as an unclipped triangle is; without one, the clipper draws them under its own frames
/// ([`clip_triangle`]). Two copies, so that a draw without a scratch does not carry the
/// loop of pieces (56 bytes of this frame on Cortex-M0), and an application that gives
/// no canvas a scratch links only the other one.
#[allow(
    clippy::too_many_arguments,
    reason = "the draw's context, passed once a draw"
)]
fn front_end(
    frame: &Frame,
    object: &Object<'_>,
    consts: &ObjectConsts,
    parts: Parts,
    persp: Perspective,
    rows: Rows,
    vertices: Vertices<'_>,
    back: &mut dyn BackEnd,
    total: &mut Stats,
) -> Option<Unbuilt> {
    front_end_as::<false>(
        frame, object, consts, parts, persp, rows, vertices, None, back, total,
    )
}

/// [`front_end`] for a draw with a [`Scratch`] (`scratch`, always `Some`).
#[allow(
    clippy::too_many_arguments,
    reason = "the draw's context, passed once a draw"
)]
fn front_end_scratch(
    frame: &Frame,
    object: &Object<'_>,
    consts: &ObjectConsts,
    parts: Parts,
    persp: Perspective,
    rows: Rows,
    vertices: Vertices<'_>,
    scratch: Option<&mut FrontScratch>,
    back: &mut dyn BackEnd,
    total: &mut Stats,
) -> Option<Unbuilt> {
    front_end_as::<true>(
        frame, object, consts, parts, persp, rows, vertices, scratch, back, total,
    )
}

/// The body of [`front_end`] and [`front_end_scratch`], the copy for a draw with a scratch
/// or not (`SCRATCH`). (Inline in the two: the two are not generic, and so compiled as the
/// core's own functions; the generic function, instantiated in the application, was
/// inlined into `Canvas::run` there and took 760 bytes more of the RP2040 example's flash.)
#[allow(
    clippy::too_many_arguments,
    reason = "the draw's context, passed once a draw"
)]
#[inline(always)]
fn front_end_as<const SCRATCH: bool>(
    frame: &Frame,
    object: &Object<'_>,
    consts: &ObjectConsts,
    parts: Parts,
    persp: Perspective,
    rows: Rows,
    vertices: Vertices<'_>,
    scratch: Option<&mut FrontScratch>,
    back: &mut dyn BackEnd,
    total: &mut Stats,
) -> Option<Unbuilt> {
    // Without a cache: the vertices the last triangles transformed, in the scratch where
    // the draw has one (the copy built for one always has: `draw_from`), else here; and the
    // clipper's memory.
    let mut own = RecentVertices::EMPTY;
    let (recent, mut scratch) = match scratch {
        Some(s) if SCRATCH => {
            let FrontScratch { clip, recent } = s;
            *recent = RecentVertices::EMPTY;
            (recent, Some(clip))
        }
        _ if SCRATCH => return None,
        _ => (&mut own, None),
    };
    // This draw's counters, from 0 (so that none can overflow), added to the canvas's
    // (which saturate) where the draw ends.
    let mut stats = GeometryCounts::default();
    // The smooth models read vertex normals; the flat ones make face normals.
    let smooth = parts.faces.is_none();
    let mesh = &object.mesh;
    let (w, h) = (frame.width, frame.height);
    // With a cache, every vertex once (normals too); without, each corner when its
    // triangle needs it, and its normal only once the triangle survives culling.
    let mut index = None;
    let cache: Option<&[ViewVertex]> = match vertices {
        Vertices::Corners => None,
        Vertices::Ready(c) => Some(c),
        Vertices::Rows(skip) => {
            index = Some(skip);
            None
        }
        Vertices::Fill(c) => {
            let c = &mut c[..mesh.positions.len()];
            // (Each made in place, as the recent vertices' are.)
            for (i, v) in c.iter_mut().enumerate() {
                v.set(persp, frame, consts, &mesh.positions[i]);
                v.normal = if smooth {
                    consts.normal(&mesh.normals[i])
                } else {
                    [0; 3]
                };
            }
            stats.vertices += c.len() as u32;
            Some(c)
        }
    };
    let (band_first, band_end) = (rows.first as i32, rows.end as i32);
    let banded = rows.first != 0 || rows.end as i32 != h;
    // The band's test on the screen lines of three unclipped corners: inside the frame but
    // with no pixel centre on the band's lines, the lines `scan` walks being those from the
    // top corner's `centre_line` to the bottom one's (so a triangle that only grazes a band
    // between two centres is not set up there either). (Triangles off the frame are left
    // to be counted as such.) Callers test `banded` first, so a whole-frame draw never
    // pays for it.
    let outside_band = |y: [i32; 3]| {
        let (lo, hi) = min_max3(y);
        (centre_line(hi) <= band_first || centre_line(lo) >= band_end) && hi >= 0 && lo < h << 8
    };
    // Marks a triangle culled for the later bands (with a row index).
    macro_rules! culled {
        ($t:expr) => {
            if let Some(ix) = index.as_mut() {
                ix.cull($t);
            }
        };
    }
    // The triangles visited: all, unless a failure stops the loop. (`stats.triangles` counts
    // those the row index does not pass over, and the rest are counted where the loop ends:
    // in a band most triangles are passed over, and two counts each cost the micro:bit's
    // `torus240` bands 114 000 instructions a frame.)
    let mut visited = mesh.triangles.len();
    let passed_over = |s: &mut GeometryCounts, visited: usize| {
        s.outside_band += visited as u32 - s.triangles;
        s.triangles = visited as u32;
    };
    for (t, tri) in mesh.triangles.iter().enumerate() {
        // With a row index: passed over in this band (culled in an earlier one, or outside
        // this one's lines: `RowIndex::mark_band`), a bit, before any transform.
        if index.as_ref().is_some_and(|ix| ix.skips(t)) {
            continue;
        }
        stats.triangles += 1;
        if let (Some(c), true) = (cache, banded) {
            // With a cache the test reads it in place: a triangle outside the band costs no
            // copy, no polygon and no set-up.
            let v = map3(*tri, |i| &c[i as usize]);
            if (v[0].out() | v[1].out() | v[2].out()) & OUT_CLIP == 0
                && outside_band(map3(v, |v| v.y()))
            {
                stats.outside_band += 1;
                continue;
            }
        }
        // Read in place from the cache (a copy of three 56-byte vertices was 5 % of a culled
        // triangle's cost on Cortex-M0); without one, from the recent vertices, made there
        // where the triangles just before did not.
        // (`slots`: where the recent vertices hold the corners, without a cache.)
        let mut slots = [0u8; 3];
        let corner: [&ViewVertex; 3] = match cache {
            Some(c) => map3(*tri, |i| &c[i as usize]),
            None => {
                let made;
                (slots, made) = recent.corners(*tri, |i, v| {
                    // (Its normal is made once its triangle draws: `RecentVertices::normal`.)
                    v.set(persp, frame, consts, &mesh.positions[i])
                });
                stats.vertices += made;
                map3(slots, |s| recent.get(s))
            }
        };
        // Every corner projected (none outside a clip plane), and the off-frame bits they share.
        let [a, b, c] = corner;
        let unclipped = (a.out() | b.out() | c.out()) & OUT_CLIP == 0;
        let off_frame = a.out() & b.out() & c.out() & OUT_FRAME != 0;
        // Without a cache the corners had to be transformed first; the same test, before the
        // polygon is built.
        if banded && cache.is_none() && unclipped && outside_band(map3(corner, |v| v.y())) {
            stats.outside_band += 1;
            continue;
        }
        // Only a triangle reaching past the guard band (or the near plane) becomes a polygon.
        // Without a scratch the clipper draws it: its polygons and their corners (about
        // 750 bytes) are in the clipper's frames, not under this one's deepest calls. With
        // one, the polygon is made there and its pieces are drawn below (`fan`), from this
        // frame, as an unclipped triangle is.
        let mut fan = false;
        let back_facing = if !unclipped {
            let Some(clip) = parts.clip else {
                passed_over(&mut stats, t + 1);
                *total += stats;
                return Some(Unbuilt::Clipping);
            };
            let at = ClipAt {
                frame,
                object,
                consts,
                persp,
                faces: parts.faces,
                rows,
                smooth,
                cache,
            };
            // (The copy with a scratch always has one: `draw_from` gives it.)
            let (what, cut) = match scratch.as_deref_mut() {
                Some(s) if SCRATCH => match parts.clip_in {
                    Some(clip_in) => clip_in(&at, &corner, s),
                    None => (Clipped::Off, false),
                },
                _ if SCRATCH => (Clipped::Off, false),
                _ => clip_triangle(clip, &at, t, slots, recent, back),
            };
            // (Counted as clipped once its polygon has corners, culled or not.)
            stats.clipped += cut as u32;
            match what {
                Clipped::Off => stats.culled_offscreen += 1,
                Clipped::OutsideBand => stats.outside_band += 1,
                Clipped::Faced(Facing::Degenerate) => stats.degenerate += 1,
                Clipped::Faced(Facing::Culled) => stats.culled_back += 1,
                Clipped::Faced(Facing::Drawn { .. }) => {}
            }
            if matches!(
                what,
                Clipped::Off | Clipped::Faced(Facing::Degenerate | Facing::Culled)
            ) {
                culled!(t);
            }
            match what {
                Clipped::Faced(Facing::Drawn { back_facing }) if scratch.is_some() => {
                    fan = true;
                    back_facing
                }
                _ => {
                    if back.failed() {
                        visited = t + 1;
                        break;
                    }
                    continue;
                }
            }
        } else {
            // From the corners' outcodes, made once per vertex with a cache: all three left of
            // the frame, or right, above or below it (the same test as on their bounds, with
            // no minimum or maximum formed: about 25 instructions a triangle fewer on
            // Cortex-M4F). (Inside the frame and outside the band, it was sorted out above.)
            if off_frame {
                stats.culled_offscreen += 1;
                culled!(t);
                continue;
            }
            let area = area2(map3(corner, |v| v.x as i64), map3(corner, |v| v.y() as i64));
            match facing(area, object.two_sided) {
                Facing::Degenerate => {
                    stats.degenerate += 1;
                    culled!(t);
                    continue;
                }
                Facing::Culled => {
                    stats.culled_back += 1;
                    culled!(t);
                    continue;
                }
                Facing::Drawn { back_facing } => back_facing,
            }
        };
        // What makes the triangle's source corners ([`corner_source`]), here after the
        // culling tests.
        let held = Held {
            smooth,
            cache,
            slots,
            tri,
        };
        let (mut src, corner) = corner_source(&held, recent, consts, mesh, parts.faces);
        if back_facing {
            src.turn();
        }
        back.source(&src);
        let of = PieceOf {
            triangle: t as u32,
            corners: tri,
            back_facing,
            width: w,
            rows,
        };
        // The pieces: the source triangle itself, or (with a scratch) the clipped polygon's
        // fan from its first corner, each piece's corners copied into the scratch
        // ([`ClipScratch::next_piece`]). Both by reference, through one `Drawn` and one call
        // of `draw_piece`: locals of the fan's own made this frame 72-104 bytes deeper.
        let mut fan = scratch.as_deref_mut().filter(|_| fan);
        loop {
            let (corner, w, weigh, pos) = match fan.as_deref_mut() {
                Some(s) => {
                    if !s.next_piece() {
                        break;
                    }
                    let weigh: Option<crate::shade::Weigh> = Some(crate::shade::weigh_corners);
                    let corner = map3([0, 1, 2], |j| &s.piece[j]);
                    (corner, &s.w, weigh, map3(corner, |v| &v.pos))
                }
                // Its weights the identity (and its doubled area the triangle's, `area`, not
                // 0), its screen corners the vertices' own (read in place: a copy took 36
                // bytes of this frame).
                None => (corner, &IDENTITY, None, src.pos),
            };
            let d = Drawn {
                basis: Basis::new(map3(corner, |v| v.x), map3(corner, |v| v.y())),
                w,
                weigh,
                pos,
                normals: &src.normals,
            };
            draw_piece(back, &d, map3(corner, |v| v.depth), of);
            if fan.is_none() {
                break;
            }
        }
        if back.failed() {
            visited = t + 1;
            break;
        }
    }
    passed_over(&mut stats, visited);
    *total += stats;
    None
}

/// Where the front end's current triangle's corners are held, for [`corner_source`].
struct Held<'c> {
    /// The model reads vertex normals.
    smooth: bool,
    /// The vertex cache, if the draw has one; else the corners are the recent vertices'
    /// `slots`.
    cache: Option<&'c [ViewVertex]>,
    slots: [u8; 3],
    tri: &'c [u16; 3],
}

impl<'c> Held<'c> {
    /// The corners' vertices.
    fn vertices<'a>(&self, recent: &'a RecentVertices) -> [&'a ViewVertex; 3]
    where
        'c: 'a,
    {
        match self.cache {
            Some(c) => map3(*self.tri, |i| &c[i as usize]),
            None => map3(self.slots, |s| recent.get(s)),
        }
    }

    /// The corners' view-space positions.
    fn positions<'a>(&self, recent: &'a RecentVertices) -> [&'a ViewPos; 3]
    where
        'c: 'a,
    {
        map3(self.vertices(recent), |v| &v.pos)
    }
}

/// A triangle's source corners for the back end (not yet turned for a back face:
/// [`Source::turn`]): their view-space positions, the vertex normals for the smooth models
/// (the cache's, else the recent vertices', made there once), the face normal for the flat
/// ones; with the corners' vertices, whose screen positions the unclipped piece reads in
/// place. (The positions by reference: the normals are made first, in `recent`, which the
/// source then borrows. Out of line: inline, its temporaries were in the front end's frame,
/// under every call of a draw.)
#[inline(never)]
fn corner_source<'a>(
    held: &Held<'a>,
    recent: &'a mut RecentVertices,
    consts: &ObjectConsts,
    mesh: &crate::Mesh<'_>,
    faces: Option<FaceNormal>,
) -> (Source<'a>, [&'a ViewVertex; 3]) {
    let tri = held.tri;
    let normals = match (held.smooth, held.cache) {
        (false, _) => [[0; 3]; 3],
        (true, Some(c)) => map3(*tri, |i| c[i as usize].normal),
        (true, None) => map3([0, 1, 2], |c| {
            let i = tri[c] as usize;
            recent.normal(tri[c], || consts.normal(&mesh.normals[i]))
        }),
    };
    let recent: &'a RecentVertices = recent;
    let corner = held.vertices(recent);
    let pos = map3(corner, |v| &v.pos);
    let face = match faces {
        None => [0; 3],
        Some(face_normal) => face_normal(consts, tri.map(|i| &mesh.positions[i as usize])),
    };
    (Source { pos, normals, face }, corner)
}

/// How a triangle or clipped polygon faces, from its doubled signed screen `area`: front
/// faces are counter-clockwise seen from the front, so on screen (y down) their area is
/// negative; clockwise on screen (positive) faces away, and is culled unless the object is
/// `two_sided`. (From the area alone, no `Basis`: its reciprocal is a division, wasted on a
/// culled face.)
#[inline(always)]
fn facing(area: i64, two_sided: bool) -> Facing {
    let back_facing = area > 0;
    if area == 0 {
        Facing::Degenerate
    } else if back_facing && !two_sided {
        Facing::Culled
    } else {
        Facing::Drawn { back_facing }
    }
}

/// [`facing`]'s answer.
#[derive(Clone, Copy)]
enum Facing {
    /// No area: not drawn.
    Degenerate,
    /// A back face of a one-sided object.
    Culled,
    Drawn {
        back_facing: bool,
    },
}

/// Where a run's steppers come from ([`Shader::begin`]): made by [`Fill::emit`] and handed
/// over (ARMv6-M), or made by the pixel loop's function itself from the run's offset into
/// the span (elsewhere: no copy of the 40-byte fast run a run, which took 1.1 % from the
/// Cortex-M4F `sphere240` frame and 1.8 % from `torus240`, stage 108; on ARMv6-M `begin`
/// inlined into each loop function took the RP2040 example's draw code past its flash
/// must, measured in session 13).
enum RunStart<'r, R> {
    Made(&'r R),
    At(i32),
}

impl<R: Copy> RunStart<'_, R> {
    /// The run's steppers for a run of `n` pixels.
    #[inline(always)]
    fn take<F: PixelFormat, Sh: Shader<F, Run = R>>(self, shader: &mut Sh, n: u16) -> R {
        match self {
            RunStart::Made(r) => *r,
            RunStart::At(k) => shader.begin(k, n as u32),
        }
    }
}

/// One run of shaded pixels into the target: the pixel loop, with the shader's `next` (or,
/// `PLAIN`, its `next_plain`, for a piece that proved it gives the same pixels) forced
/// inline. The shader and the target come as arguments of a function of their own, not as
/// the back end's fields: only a call's reference arguments tell the compiler that the
/// target's stores cannot change the shader's state. (Read through the back end's borrowed
/// shader, the loop reloaded it after every store: 18 instructions a pixel more on
/// Cortex-M0; inlined into `emit`, the same.) The plain loop is a copy of its own, a second
/// instance of this function: as a second loop in the same function it changed the full
/// loop's registers (5 instructions a pixel more on Cortex-M4F). The steppers come as
/// `run` ([`Shader::Run`]), copied into a local here: the shader's fields are not written in
/// the loop, so nothing is stored back per pixel (the fast tier's fields were, twice, to the
/// stack and to the shader, around its out-of-line `lit_slow`: 7 instructions a pixel on
/// Cortex-M0, 6 on M4F). (Taken by value, the M4F span set-up was 3 instructions more and the
/// pixel 3 more; made by `begin` in here, the exact draw's stack grew 164 bytes.)
///
/// `NARROW`: the full loop's narrow copy ([`Shader::next_narrow`]), for a draw whose shade
/// sums cannot overflow ([`Shader::narrow`]).
#[inline(never)]
fn fill_run<
    F: PixelFormat,
    T: SpanTarget<F>,
    Sh: Shader<F>,
    const PLAIN: bool,
    const NARROW: bool,
>(
    target: &mut T,
    shader: &mut Sh,
    run: RunStart<'_, Sh::Run>,
    x: u16,
    row: u16,
    n: u16,
) -> Result<(), T::Error> {
    let mut run = run.take(shader, n);
    if PLAIN {
        target.fill_span(x, row, n, || shader.next_plain(&mut run))
    } else if NARROW {
        target.fill_span(x, row, n, || shader.next_narrow(&mut run))
    } else {
        target.fill_span(x, row, n, || shader.next(&mut run))
    }
}

/// [`fill_run`]'s plain loop with its colours from `table` ([`Shader::next_tabled`]): a
/// third instance, linked only for the shaders whose plain loop can read a table
/// ([`Shader::TABLED`]).
#[inline(never)]
fn fill_run_tabled<F: PixelFormat, T: SpanTarget<F>, Sh: Shader<F>>(
    target: &mut T,
    shader: &mut Sh,
    run: RunStart<'_, Sh::Run>,
    table: &DiffuseTable<F>,
    x: u16,
    row: u16,
    n: u16,
) -> Result<(), T::Error> {
    let mut run = run.take(shader, n);
    target.fill_span(x, row, n, || shader.next_tabled(&mut run, table))
}

/// [`fill_run`]'s full loop with the colours of the pixels without a specular term from
/// `table` ([`Shader::next_full`]): linked only for the shaders that can read a table
/// ([`Shader::TABLED`]), and then, where the draw builds no loop without a table
/// ([`Shader::PLAIN_UNTABLED`] false), in place of `fill_run`'s full loop (with `None`).
/// `NARROW` as [`fill_run`]'s ([`Shader::next_full_narrow`]).
#[inline(never)]
fn fill_run_full<F: PixelFormat, T: SpanTarget<F>, Sh: Shader<F>, const NARROW: bool>(
    target: &mut T,
    shader: &mut Sh,
    run: RunStart<'_, Sh::Run>,
    table: Option<&DiffuseTable<F>>,
    x: u16,
    row: u16,
    n: u16,
) -> Result<(), T::Error> {
    let mut run = run.take(shader, n);
    if NARROW {
        target.fill_span(x, row, n, || shader.next_full_narrow(&mut run, table))
    } else {
        target.fill_span(x, row, n, || shader.next_full(&mut run, table))
    }
}

/// What the pieces of one source triangle share: its trace record's fields and the scan's
/// bounds.
#[derive(Clone, Copy)]
struct PieceOf<'m> {
    triangle: u32,
    /// (By reference: a copy of the three `u16` was a `memcpy` call a triangle at opt-level
    /// "s".)
    corners: &'m [u16; 3],
    back_facing: bool,
    /// The frame's width.
    width: i32,
    rows: Rows,
}

/// One drawn piece `d`, its vertices' depth codes `depth`: the back end's set-up, then the
/// scan into spans. (Inline in both its callers, with the scan and the piece's `Basis::new`:
/// with the set-up's 72-byte basis and the corners' indices copied by `memcpy` calls, a
/// drawn triangle took about 190 instructions more on Cortex-M0.)
#[inline(always)]
fn draw_piece(back: &mut dyn BackEnd, d: &Drawn<'_>, depth: [u32; 3], of: PieceOf<'_>) {
    // (The piece's fields moved into the closure: borrowed, `of` took a slot of its own.)
    let (triangle, corners, back_facing) = (of.triangle, of.corners, of.back_facing);
    let tt = move || TriangleTrace {
        triangle,
        corners: *corners,
        screen: map3([0, 1, 2], |j| [d.basis.x[j], d.basis.y[j]]),
        weights: *d.w,
        back_facing,
    };
    back.setup(d, depth, &tt);
    scan(&d.basis, of.width, of.rows, &mut ToBack(back));
}

/// The pieces of a clipped polygon `p` (a fan from its first corner), each weighed on the
/// source corners ([`crate::shade::weigh_corners`]), its corners' screen positions in `s`
/// (called by the clipper only, and so linked only with it). (Inline in
/// [`project_and_draw`]: as a frame of its own under that one, a perspective draw that clips
/// took 16 bytes more.)
#[inline(always)]
fn draw_pieces(
    p: &Polygon,
    s: &Corners,
    of: PieceOf<'_>,
    normals: &[Raw3; 3],
    back: &mut dyn BackEnd,
) {
    for i in 1..p.n - 1 {
        let Some(k) = s.fan_piece(i) else {
            continue;
        };
        let d = Drawn {
            basis: Basis::new(map3(k, |j| s.sx[j]), map3(k, |j| s.sy[j])),
            w: &map3(k, |j| p.v[j].w),
            weigh: Some(crate::shade::weigh_corners),
            pos: map3(k, |j| &p.v[j].pos),
            normals,
        };
        draw_piece(back, &d, map3(k, |j| s.sd[j]), of);
    }
}

/// What the clipper made of a triangle that reached past a clip plane.
enum Clipped {
    /// Nothing of it is in the frame (or inside the clip planes).
    Off,
    /// It is in the frame, but has no pixel centre on the band's lines.
    OutsideBand,
    /// Its polygon's corners projected, how the polygon faced ([`facing`]: drawn or not).
    Faced(Facing),
}

/// The front end's clipper ([`Parts::clip`]), which draws the triangle of source corners
/// `src` (not yet turned for a back face) that reached past a clip plane: the polygon of its
/// part inside every clip plane, its corners projected, culled off the frame and outside the
/// band on their bounds, then on its orientation (`two_sided` as the object's), and its
/// pieces drawn; with whether a plane cut a polygon that has corners (else the triangle was
/// inside them after all). The polygon and its screen corners live in this frame, which is
/// on the stack only while a clipped triangle is drawn. Everything here is for clipped
/// triangles only, so a draw that does not build the clipper ([`Built::clipping`]) links
/// none of it.
#[inline(never)]
fn clip_and_project(
    frame: &Frame,
    persp: Perspective,
    source: Sources<'_, '_>,
    of: PieceOf<'_>,
    two_sided: bool,
    back: &mut dyn BackEnd,
) -> (Clipped, bool) {
    let mut p = Polygon::EMPTY;
    let cut = clip_all(frame, source.held.positions(source.recent), &mut p);
    if p.n < 3 {
        return (Clipped::Off, false);
    }
    (
        project_and_draw(frame, persp, source, of, two_sided, back, &p),
        cut,
    )
}

/// [`clip_and_project`] after the clip: the clipped polygon `p`'s corners projected, culled
/// and drawn. (A function of its own, so that the screen corners and the source triangle are
/// not on the stack under [`clip_all`]'s polygons and its intersections, the deepest path
/// of an orthographic draw that clips: 4 276 -> 4 044 bytes on Cortex-M0, `clip_ortho`.)
#[inline(never)]
fn project_and_draw(
    frame: &Frame,
    persp: Perspective,
    source: Sources<'_, '_>,
    mut of: PieceOf<'_>,
    two_sided: bool,
    back: &mut dyn BackEnd,
    p: &Polygon,
) -> Clipped {
    let mut s = Corners::EMPTY;
    let area = match project_polygon(frame, persp, of.rows, p, &mut s) {
        Ok(area) => area,
        Err(what) => return what,
    };
    let faced = facing(area, two_sided);
    if let Facing::Drawn { back_facing } = faced {
        let Sources {
            held,
            recent,
            consts,
            mesh,
            faces,
        } = source;
        let (mut src, _) = corner_source(held, recent, consts, mesh, faces);
        if back_facing {
            src.turn();
        }
        of.back_facing = back_facing;
        back.source(&src);
        draw_pieces(p, &s, of, &src.normals, back);
    }
    Clipped::Faced(faced)
}

/// [`clip_and_project`] after the clip: the polygon's corners projected into `s`, its bounds
/// tested ([`Clipped::Off`], [`Clipped::OutsideBand`]) and its doubled signed area. (A function of its own, so that its locals are not on the stack under
/// `clip_all`'s polygons, the deepest path of a draw that clips.)
#[inline(never)]
fn project_polygon(
    frame: &Frame,
    persp: Perspective,
    rows: Rows,
    p: &Polygon,
    s: &mut Corners,
) -> Result<i64, Clipped> {
    let n = p.n;
    for i in 0..n {
        // (`project` written out: through it, its frame sat under the projection's.)
        let q = match (frame.proj, persp) {
            (Proj::Ortho { k }, _) => project_ortho_wide(frame, &p.v[i].pos, k),
            (Proj::Persp { .. }, Some(project)) => project(frame, &p.v[i].pos),
            (Proj::Persp { .. }, None) => project(None, frame, &p.v[i].pos),
        };
        // Inside every clip plane: the same ranges as a cached vertex's words
        // (`ViewVertex::set`), so the narrowing loses nothing.
        (s.sx[i], s.sy[i], s.sd[i]) = (sat_i32(q.x), sat_i32(q.y), q.depth as u32);
    }
    let (sx, sy) = (&s.sx[..n], &s.sy[..n]);
    let (minx, maxx) = (sx.iter().min(), sx.iter().max());
    let (miny, maxy) = (sy.iter().min(), sy.iter().max());
    let (Some(&x0), Some(&x1), Some(&y0), Some(&y1)) = (minx, maxx, miny, maxy) else {
        // (No corners: n >= 3 here.)
        return Err(Clipped::Off);
    };
    let (w, h) = (frame.width as i64, frame.height as i64);
    let (x0, x1, y0, y1) = (x0 as i64, x1 as i64, y0 as i64, y1 as i64);
    if x1 < 0 || y1 < 0 || x0 >= w << 8 || y0 >= h << 8 {
        return Err(Clipped::Off);
    }
    if centre_line(sat_i32(y1)) <= rows.first as i32 || centre_line(sat_i32(y0)) >= rows.end as i32
    {
        return Err(Clipped::OutsideBand);
    }
    // Orientation of the whole polygon (its pieces share it). (Each piece's doubled area is
    // below 2^51, so the sum of at most `MAX_POLY - 2` fits an `i64`.)
    let area = (1..n - 1)
        .map(|i| {
            let k = [0, i, i + 1];
            area2(map3(k, |j| sx[j] as i64), map3(k, |j| sy[j] as i64))
        })
        .sum();
    Ok(area)
}

/// A triangle reaching past a clip plane, as the polygon of its part inside them all (and
/// whether any plane cut it). Out of line, with the planes worked out here, so that they and
/// the working polygons (about 1.2 KB) take stack only while a triangle is clipped, not
/// under every draw's deepest call (the triangle set-up). (Out of line from its one caller,
/// [`clip_and_project`], too: inlined there, the polygons' frame held under the projection's
/// calls made that path 200 bytes deeper than the set-up.)
#[inline(never)]
fn clip_all(frame: &Frame, pos: [&ViewPos; 3], p: &mut Polygon) -> bool {
    let mut spare = Polygon::EMPTY;
    cut_all(frame, pos, p, &mut spare)
}

/// The polygon `p` of triangle `pos`'s part inside every clip plane, cut between `p` and
/// `spare`; and whether any plane cut it ([`clip_all`], [`clip_in_scratch`]).
#[inline(always)]
fn cut_all(frame: &Frame, pos: [&ViewPos; 3], p: &mut Polygon, spare: &mut Polygon) -> bool {
    p.set_triangle(pos);
    // Each cut writes into the other polygon; the result is copied back only when it ended
    // in the spare one.
    let mut in_spare = false;
    let mut was_clipped = false;
    for i in 0..clip_planes(frame) {
        let pl = clip_plane(frame, i);
        let (from, to) = if in_spare {
            (&*spare, &mut *p)
        } else {
            (&*p, &mut *spare)
        };
        if !inside(from, &pl) {
            clip(from, &pl, to);
            in_spare = !in_spare;
            was_clipped = true;
            let n = if in_spare { spare.n } else { p.n };
            if n < 3 {
                break;
            }
        }
    }
    if in_spare {
        *p = *spare;
    }
    was_clipped
}

/// The clipper of a draw with a [`Scratch`] ([`Parts::clip_in`]): the polygon of the
/// triangle of screen corners `corner` inside every clip plane made in `s` (`s.poly`), its
/// corners projected (`s.corners`), culled off the frame and outside the band's lines
/// (`at.rows`) on their bounds, then on its orientation (two-sided as `at`'s object); with
/// whether a plane cut a polygon that has corners. The front end draws the pieces of a
/// polygon that faces the right way, in its own frame: nothing of this one is on the stack
/// under the back end's calls.
#[inline(never)]
fn clip_in_scratch(
    at: &ClipAt<'_>,
    corner: &[&ViewVertex; 3],
    s: &mut ClipScratch,
) -> (Clipped, bool) {
    let frame = at.frame;
    s.next = 0;
    let cut = cut_all(frame, map3(*corner, |v| &v.pos), &mut s.poly, &mut s.spare);
    if s.poly.n < 3 {
        return (Clipped::Off, false);
    }
    match project_polygon(frame, at.persp, at.rows, &s.poly, &mut s.corners) {
        Ok(area) => (Clipped::Faced(facing(area, at.object.two_sided)), cut),
        Err(what) => (what, cut),
    }
}

/// The clipper of a draw with a [`Scratch`] ([`clip_in_scratch`]), as [`Parts::clip_in`].
type ScratchClipper = fn(&ClipAt<'_>, &[&ViewVertex; 3], &mut ClipScratch) -> (Clipped, bool);

/// The clipper of a draw's front end ([`clip_and_project`]), as [`Parts::clip`].
type Clipper = fn(
    &Frame,
    Perspective,
    Sources<'_, '_>,
    PieceOf<'_>,
    bool,
    &mut dyn BackEnd,
) -> (Clipped, bool);

/// What the front end hands [`clip_triangle`] (the draw's, not the triangle's).
struct ClipAt<'a> {
    frame: &'a Frame,
    object: &'a Object<'a>,
    consts: &'a ObjectConsts,
    persp: Perspective,
    faces: Option<FaceNormal>,
    rows: Rows,
    smooth: bool,
    cache: Option<&'a [ViewVertex]>,
}

/// Triangle `t` (its corners the recent vertices' `slots`, or the cache's) through the
/// clipper `clip`. Out of line: the clipper's arguments built in the front end took about
/// 70 bytes of its frame, under every call of a draw.
#[inline(never)]
fn clip_triangle(
    clip: Clipper,
    at: &ClipAt<'_>,
    t: usize,
    slots: [u8; 3],
    recent: &mut RecentVertices,
    back: &mut dyn BackEnd,
) -> (Clipped, bool) {
    let mesh = &at.object.mesh;
    let tri = &mesh.triangles[t];
    let of = PieceOf {
        triangle: t as u32,
        corners: tri,
        back_facing: false,
        width: at.frame.width,
        rows: at.rows,
    };
    // What makes the clipped triangle's source corners ([`corner_source`]).
    let held = Held {
        smooth: at.smooth,
        cache: at.cache,
        slots,
        tri,
    };
    let source = Sources {
        held: &held,
        recent,
        consts: at.consts,
        mesh,
        faces: at.faces,
    };
    clip(at.frame, at.persp, source, of, at.object.two_sided, back)
}

/// What makes a clipped triangle's source corners ([`corner_source`]), for the clipper.
struct Sources<'s, 'c> {
    held: &'s Held<'c>,
    recent: &'s mut RecentVertices,
    consts: &'s ObjectConsts,
    mesh: &'s crate::Mesh<'c>,
    faces: Option<FaceNormal>,
}
/// A flat model's face normal ([`ObjectConsts::face_normal`]), as [`Parts::faces`].
type FaceNormal = fn(&ObjectConsts, [&crate::Point; 3]) -> Raw3;

/// The parts of the front end that a draw's [`Variants`] may leave out, as pointers that
/// are `None` where not built, so that an application whose draws all pass `None` does not
/// link them (as [`Perspective`]; the front end is not generic, see there). Each is called
/// once a triangle at most.
#[derive(Clone, Copy)]
struct Parts {
    /// The face normals of the flat models; `None` for the smooth ones (vertex normals), and
    /// where no flat model is built.
    faces: Option<FaceNormal>,
    /// The clipper of the triangles that need one, without a [`Scratch`]: its polygons
    /// on the stack, and the pieces drawn from under them ([`clip_and_project`], with
    /// [`draw_pieces`]); `None` where [`Built::clipping`] is off: a triangle that needs it
    /// then stops the draw ([`Unbuilt::Clipping`]).
    clip: Option<Clipper>,
    /// With a [`Scratch`]: the clipper that makes the polygon there and leaves its pieces to
    /// the front end ([`clip_in_scratch`]); `None` as `clip`. (A nullable pointer of its
    /// own: one `Option` of a pair of pointers was stored, for `None`, with the second one
    /// set, and that linked the clipper into draws that build none, 7 KB of flash.)
    clip_in: Option<ScratchClipper>,
}

/// (`PERSP`: the front end is built for perspective frames.)
struct Ctx<'f, 't, Tr, const PERSP: bool, const SCRATCH: bool> {
    frame: &'f Frame,
    object: &'f Object<'f>,
    /// The object's transforms in view space (`ObjectConsts::new`: made by the caller, so
    /// that a banded frame makes them once, not once a band).
    consts: &'f ObjectConsts,
    parts: Parts,
    /// Warnock's one light at the eye ([`Lighting::new`]).
    at_eye: bool,
    rows: Rows,
    vertices: Vertices<'f>,
    /// The front end's part of the caller's [`Scratch`], if it gave one.
    scratch: Option<&'t mut FrontScratch>,
    trace: &'t mut Tr,
}

/// [`check_mesh`], then what the draw needs against what `variants` built.
pub(crate) fn check_draw(
    frame: &Frame,
    object: &Object<'_>,
    variants: impl Variants,
) -> Result<(), DrawError> {
    let shading = variants.shading();
    check_mesh(object, shading)?;
    match built(&variants).missing(frame, object, shading) {
        Some(u) => Err(DrawError::NotBuilt(u)),
        None => Ok(()),
    }
}

/// The mesh checks of a draw: indices in range, normals where the model needs them.
pub(crate) fn check_mesh(object: &Object<'_>, shading: Shading) -> Result<(), DrawError> {
    let mesh = &object.mesh;
    let n = mesh.positions.len();
    // The three indices written out, not an iterator over them (see `map3`): this runs over
    // every triangle of every draw, and the nested iterators cost about 26 instructions a
    // triangle on Cortex-M4F, these 15.
    let bad = |[a, b, c]: [u16; 3]| (a.max(b).max(c) as usize) >= n;
    if let Some(t) = mesh.triangles.iter().position(|&t| bad(t)) {
        return Err(DrawError::IndexOutOfRange { triangle: t });
    }
    let smooth = matches!(shading, Shading::Gouraud | Shading::Phong);
    if smooth && mesh.normals.len() < n {
        return Err(DrawError::MissingNormals);
    }
    Ok(())
}

/// The back end of a draw: depth test, shading, writing (one per model, tier and format).
struct Fill<'x, 'a, F: PixelFormat, T: SpanTarget<F>, Sh, Tr> {
    /// Borrowed from [`Canvas::run`]'s frame, where it was built: held by value here, it was
    /// built there and then copied in (two copies of a 900-byte `PhongExact` on the stack).
    shader: &'x mut Sh,
    target: &'x mut T,
    /// The frame line of the target's (and the depth buffer's) first row. (A `u16`, as
    /// frame lines are: as an `i32` it took the back end past an 8-byte boundary, 8 bytes
    /// more of `Canvas::run`'s frame under the whole draw since stage 83's table pointer.)
    first_row: u16,
    depth: Option<&'x mut DepthBuffer<'a>>,
    /// The piece's depth plane (Q16.16 with `G` more fraction bits) at the cursor, and its
    /// step per pixel.
    depth_plane: Walk,
    depth_step: i64,
    /// The first pixel of the piece's last span: the shader's planes and the depth plane
    /// follow it there by adds.
    cursor: Cursor,
    /// Drawn pieces, spans, pixels, hidden pixels.
    stats: SpanCounts,
    /// The target's error, once it refused a span (no span is written after it).
    failed: Option<T::Error>,
    /// Whether pieces may take a cheaper loop that gives the same pixels
    /// ([`Canvas::loop_choice`]), and the current piece's one colour if it took one.
    choose: bool,
    solid: Option<F::Raw>,
    /// The plain loop's colour table ([`Canvas::with_diffuse_table`]), made for this draw's
    /// shader; `None` where there is none or the shader's plain loop cannot read one.
    diffuse: Option<&'x DiffuseTable<F>>,
    trace: &'x mut Tr,
    _f: core::marker::PhantomData<F>,
}

impl<F: PixelFormat, T: SpanTarget<F>, Sh: Shader<F>, Tr: Trace> BackEnd
    for Fill<'_, '_, F, T, Sh, Tr>
{
    fn failed(&self) -> bool {
        self.failed.is_some()
    }

    fn source(&mut self, src: &Source<'_>) {
        self.shader.source(src);
    }

    fn setup(&mut self, d: &Drawn<'_>, depth: [u32; 3], tt: &dyn Fn() -> TriangleTrace) {
        self.solid = if self.choose {
            self.shader.solid(d)
        } else {
            None
        };
        match self.solid {
            Some(_) => self.stats.solid += 1,
            None => {
                self.shader.setup(d);
                // (Without the untabled plain loop, a draw without a table has no plain loop.)
                let plain = Sh::PLAIN_UNTABLED || self.diffuse.is_some();
                if self.choose && plain && self.shader.choose_plain(d) {
                    self.stats.plain += 1;
                }
            }
        }
        if Tr::ENABLED {
            self.trace.triangle(&tt());
        }
        self.stats.drawn += 1;
        let anchor = d.basis.anchor();
        self.cursor = Cursor::new(anchor);
        if self.depth.is_some() {
            self.start_depth(&d.basis, depth, anchor);
        }
    }

    fn span(&mut self, y: i32, x0: i32, x1: i32) {
        SpanSink::span(self, y, x0, x1)
    }
}

impl<F: PixelFormat, T: SpanTarget<F>, Sh: Shader<F>, Tr: Trace> Fill<'_, '_, F, T, Sh, Tr> {
    /// The depth plane of the piece on `basis` through its vertices' `depth` codes, walked
    /// from `anchor`: only where the draw has a depth buffer, and out of line, after the
    /// shader's set-up, so that the plane is not on the stack under the shader's plane
    /// divisions (the deepest calls of a draw; made by the front end for every piece, it
    /// was 56 bytes of its frame, and a plane's work for a draw without depth).
    #[inline(never)]
    fn start_depth(&mut self, basis: &Basis, depth: [u32; 3], anchor: (i64, i64)) {
        let depth = Plane::new(basis, map3(depth, |c| c as i64));
        self.depth_plane.start(&depth, anchor);
        // Depth changes by at most its whole range (2^32 in Q16.16) a stepped pixel.
        self.depth_step = depth.step_x(1 << (32 + G));
    }

    /// One span's pixels (the loop itself is [`fill_run`]). Out of line on ARMv6-M: inlined
    /// into both paths of `span` it took the RP2040 example's draw code 24 528 -> 24 788
    /// bytes, past its must, and `sphere240` no faster (+0.1 %). (It was out of line
    /// everywhere while the pixel loop was inlined here: with `emit` in both paths of `span`,
    /// `next` was left a per-pixel call, about 40 instructions a pixel on Cortex-M0.)
    /// Elsewhere inline: the loops are functions of their own now, and a call a run less
    /// took the Cortex-M4F span set-up 362 -> 348 and its 240 x 240 frames 0.2-0.7 %.
    /// (`cfg_attr` on the target as [`crate::math::THUMB1`] tells it apart.)
    #[cfg_attr(all(target_arch = "arm", not(target_has_atomic = "32")), inline(never))]
    #[cfg_attr(
        not(all(target_arch = "arm", not(target_has_atomic = "32"))),
        inline(always)
    )]
    fn emit(&mut self, y: i32, x0: i32, x1: i32, span_start: i32) {
        if self.failed.is_some() {
            return;
        }
        // Counted before the pixel loop (taken back if the target refuses the span), so that
        // nothing but the loop's own state is live across it.
        let n = (x1 - x0) as u32;
        self.stats.spans += 1;
        self.stats.pixels += n;
        let made;
        // (Only for a shader whose run has steppers to copy, the fast tier's and, since stage
        // 116, Gouraud's: the exact tier's `begin` works on its own fields, and in the loop
        // function its perspective draw took 292 bytes more stack on Cortex-M4F.)
        let run = if crate::math::THUMB1 || core::mem::size_of::<Sh::Run>() == 0 {
            made = self.shader.begin(x0 - span_start, n);
            RunStart::Made(&made)
        } else {
            RunStart::At(x0 - span_start)
        };
        let row = (y - self.first_row as i32) as u16;
        // (For the shaders without a plain loop `plain` is a constant `false`.)
        let (target, shader) = (&mut *self.target, &mut *self.shader);
        let (x, n) = (x0 as u16, n as u16);
        let table = self.diffuse.filter(|_| Sh::TABLED);
        // (A constant `false` where the shader has no narrow loops.)
        let narrow = Sh::NARROW && shader.narrow();
        let written = match table {
            Some(table) if shader.plain() => fill_run_tabled(target, shader, run, table, x, row, n),
            _ if shader.plain() && Sh::PLAIN_UNTABLED => {
                fill_run::<F, T, Sh, true, false>(target, shader, run, x, row, n)
            }
            // The full loop: with the table where there is one; without one, the table's
            // loop only where there is no other (one loop in flash, not two).
            _ if table.is_some() || (Sh::TABLED && !Sh::PLAIN_UNTABLED) => {
                if narrow {
                    fill_run_full::<F, T, Sh, true>(target, shader, run, table, x, row, n)
                } else {
                    fill_run_full::<F, T, Sh, false>(target, shader, run, table, x, row, n)
                }
            }
            _ if narrow => fill_run::<F, T, Sh, false, true>(target, shader, run, x, row, n),
            _ => fill_run::<F, T, Sh, false, false>(target, shader, run, x, row, n),
        };
        self.written(written, y, x0, x1);
    }

    /// [`Fill::emit`] for a piece of one colour ([`Canvas::loop_choice`]): no shader.
    #[inline(never)]
    fn emit_solid(&mut self, raw: F::Raw, y: i32, x0: i32, x1: i32) {
        if self.failed.is_some() {
            return;
        }
        let n = (x1 - x0) as u32;
        self.stats.spans += 1;
        self.stats.pixels += n;
        let row = (y - self.first_row as i32) as u16;
        let written = self.target.fill_solid(x0 as u16, row, n as u16, raw);
        self.written(written, y, x0, x1);
    }

    /// After a run of `x0..x1` on line `y` was handed to the target: its error, or the trace.
    #[inline(always)]
    fn written(&mut self, written: Result<(), T::Error>, y: i32, x0: i32, x1: i32) {
        let n = (x1 - x0) as u32;
        if let Err(e) = written {
            // Not counted: the target refused the span (how much of it reached the display
            // is the target's to say).
            self.stats.spans -= 1;
            self.stats.pixels -= n;
            self.failed = Some(e);
            return;
        }
        for x in x0..x1 {
            self.trace.pixel(x as u16, y as u16);
        }
    }
}

impl<F: PixelFormat, T: SpanTarget<F>, Sh: Shader<F>, Tr: Trace> SpanSink
    for Fill<'_, '_, F, T, Sh, Tr>
{
    fn span(&mut self, y: i32, x0: i32, x1: i32) {
        // Every plane of the piece to the span's first pixel, by adds.
        let m = self.cursor.to(x0, y);
        if self.solid.is_none() {
            self.shader.go(m);
        }
        let mut depth = self.depth.take();
        // Depth first, a whole span at a time: each visible run is then shaded from its
        // own exact start, so hidden pixels cost a compare and no shading.
        let zrow = depth.as_deref_mut().map(|depth| {
            self.depth_plane.go(m);
            // Clamped to the code range [0, 65535 << (16 + G)], whose top has a zero low
            // word: a start whose high word is in [0, 65535 << (16 + G - 32)) is inside it, a
            // test of one word (the `i64` clamp was 14 instructions a span on Cortex-M0).
            const TOP: i64 = (u16::MAX as i64) << (16 + G);
            let fine = self.depth_plane.fine(0);
            let start = if (((fine >> 32) as i32) as u32) < (TOP >> 32) as u32 {
                fine
            } else {
                fine.clamp(0, TOP)
            };
            // The span's cells of its depth row, sliced once (no bounds check per pixel).
            let row = depth.row(y - self.first_row as i32);
            (start, &mut row[x0 as usize..x1 as usize])
        });
        // The depth test in the stepped value's high word `h = max(v >> 32, 0)`, in which
        // the depth code is `min(h >> (16 + G - 32), 65535)`: that code is below a cell's `c`
        // exactly when `h < c << (16 + G - 32)` (for `h` past the code range both sides are
        // false, as `c <= 65535`), and a pixel that passes stores `h >> (16 + G - 32)`,
        // then below 65536. One shift of the cell instead of a clamp of the value (its 64-bit
        // form was 20 instructions a pixel on Cortex-M0, the 32-bit one 7).
        const ZS: u32 = 16 + G - 32;
        let high = |v: i64| ((v >> 32) as i32).max(0) as u32;
        match zrow {
            None if x1 > x0 => self.emit_run(y, x0, x1, x0),
            None => {}
            Some((start, cells)) => {
                // A wrapping stepper (`raster::span::Accum`), a local: at a covered pixel
                // depth is within the frame's clip range, at most 2^(32 + G), far inside an
                // `i64`.
                // Over the cells by an iterator (a pointer and its end), a cell's position
                // worked out only where a run ends: with an index, its count and the row's
                // base the visible loop kept two of its values on the stack (17 instructions
                // a pixel on Cortex-M0).
                let (mut v, d) = (start, self.depth_step);
                let n = cells.len();
                let mut it = cells.iter_mut();
                'span: loop {
                    // Hidden cells, up to the first visible one (stored).
                    let run = loop {
                        let Some(c) = it.next() else {
                            break 'span;
                        };
                        let h = high(v);
                        v = v.wrapping_add(d);
                        if h < (*c as u32) << ZS {
                            *c = (h >> ZS) as u16;
                            break n - it.len() - 1;
                        }
                        self.stats.hidden += 1;
                    };
                    // Visible cells, up to the next hidden one (counted) or the span's end.
                    let end = loop {
                        let Some(c) = it.next() else {
                            break n;
                        };
                        let h = high(v);
                        v = v.wrapping_add(d);
                        if h >= (*c as u32) << ZS {
                            self.stats.hidden += 1;
                            break n - it.len() - 1;
                        }
                        *c = (h >> ZS) as u16;
                    };
                    self.emit_run(y, x0 + run as i32, x0 + end as i32, x0);
                }
            }
        }
        self.depth = depth;
    }
}

impl<F: PixelFormat, T: SpanTarget<F>, Sh: Shader<F>, Tr: Trace> Fill<'_, '_, F, T, Sh, Tr> {
    /// The pixels `x0..x1` of line `y` (after the depth test), in the piece's loop: the one
    /// call site of each `emit`, with or without depth.
    #[inline(always)]
    fn emit_run(&mut self, y: i32, x0: i32, x1: i32, span_start: i32) {
        match self.solid {
            None => self.emit(y, x0, x1, span_start),
            Some(raw) => self.emit_solid(raw, y, x0, x1),
        }
    }
}
