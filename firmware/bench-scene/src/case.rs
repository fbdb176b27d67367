//! The benchmark cases and the one function that renders, times and checksums any of them.

use crate::float;
use crate::scene::{settings, Scene, COMP5, COMP6, COMP8, LIGHT};
use core::fmt;
#[cfg(feature = "frame240")]
use phong::Bands;
#[cfg(feature = "gray8")]
use phong::Gray8;
#[cfg(feature = "rgb565")]
use phong::Rgb565Be;
#[cfg(feature = "rgb888")]
use phong::Rgb888;
use phong::{
    Canvas, Compensations, DepthBuffer, DiffuseTable, Exact, Fast, Frame, Framebuffer, Material,
    Object, PixelFormat, Shading, SpanTarget, Stats, Tier, ViewVertex, Workspace,
};

/// Reads a free-running timer (the firmware's SysTick, in ticks) or nothing (the host).
pub trait Clock {
    /// The current time, monotonic.
    fn now(&mut self) -> u64;
}

/// The host's clock: always 0 (only the checksums matter there).
pub struct NoClock;

impl Clock for NoClock {
    fn now(&mut self) -> u64 {
        0
    }
}

/// Shading model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Model {
    /// [`Shading::Faceted`].
    Faceted,
    /// [`Shading::Warnock`].
    Warnock,
    /// [`Shading::Gouraud`].
    Gouraud,
    /// [`Shading::Phong`].
    Phong,
}

/// Accuracy tier: the core's two, or the firmware's own `f32` Phong.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TierSel {
    /// [`phong::Fast`].
    Fast,
    /// [`phong::Exact`].
    Exact,
    /// [`crate::float`]: the same formula in `f32`, over the core's spans.
    F32,
}

/// Pixel format (Rgb565 is the big-endian one SPI panels take).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// [`phong::Rgb565Be`].
    Rgb565,
    /// [`phong::Rgb888`].
    Rgb888,
    /// [`phong::Gray8`].
    Gray8,
}

/// Every model, tier and format, in log order.
pub const MODELS: [Model; 4] = [Model::Faceted, Model::Warnock, Model::Gouraud, Model::Phong];
/// The core's tiers.
pub const TIERS: [TierSel; 2] = [TierSel::Fast, TierSel::Exact];
/// The formats built in (cargo features `rgb565`, `rgb888`, `gray8`: a Cortex-M0 image with
/// all of them does not fit its 256 KB of flash).
pub const FORMATS: &[Format] = &[
    #[cfg(feature = "rgb565")]
    Format::Rgb565,
    #[cfg(feature = "rgb888")]
    Format::Rgb888,
    #[cfg(feature = "gray8")]
    Format::Gray8,
];

impl Model {
    /// Log name.
    pub fn name(self) -> &'static str {
        match self {
            Model::Faceted => "faceted",
            Model::Warnock => "warnock",
            Model::Gouraud => "gouraud",
            Model::Phong => "phong",
        }
    }
    fn shading(self) -> Shading {
        match self {
            Model::Faceted => Shading::Faceted,
            Model::Warnock => Shading::Warnock,
            Model::Gouraud => Shading::Gouraud,
            Model::Phong => Shading::Phong,
        }
    }
}

impl TierSel {
    /// Log name.
    pub fn name(self) -> &'static str {
        match self {
            TierSel::Fast => "fast",
            TierSel::Exact => "exact",
            TierSel::F32 => "f32",
        }
    }
}

impl Format {
    /// Log name.
    pub fn name(self) -> &'static str {
        match self {
            Format::Rgb565 => "rgb565",
            Format::Rgb888 => "rgb888",
            Format::Gray8 => "gray8",
        }
    }
}

/// How a case's picture is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Drawing {
    /// One `Canvas` draw per repeat into a framebuffer of the whole picture (or, for the 48 x
    /// 48 frames on the micro:bit, the harness' own bands of repeated whole draws: see
    /// [`run`]).
    Whole,
    /// The core's frame loop, [`phong::Bands`], in bands of `rows` lines: a band-sized
    /// colour buffer and depth buffer, each finished band folded into the checksum.
    Bands {
        /// Band height, lines.
        rows: u16,
        /// Where each band's vertices come from.
        vertices: BandVertices,
    },
    /// As [`Drawing::Whole`], with a [`phong::Scratch`] (`Canvas::with_scratch`): the
    /// recent vertices and the clipper's polygons in the caller's RAM (a `static` on the
    /// boards), not on the draw's stack. The 48 x 48 frames (`sphere`, `cone`, and `clip`
    /// and `near`, which clip) are drawn both ways, and the host checks that the pictures
    /// are the same.
    Scratch,
}

/// Where a banded draw's vertices come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BandVertices {
    /// No RAM: every band transforms the three corners of every triangle again.
    Corners,
    /// A vertex cache (48 bytes a vertex): transformed once, in the first band.
    Cache,
    /// The core's row index ([`phong::Bands::with_row_index`]: a byte a vertex in these
    /// 240-line frames, a bit a triangle): each vertex's screen line once a frame, then each band transforms the
    /// corners of the triangles it draws only.
    RowIndex,
}

impl BandVertices {
    /// Log name.
    pub fn name(self) -> &'static str {
        match self {
            BandVertices::Corners => "corners",
            BandVertices::Cache => "cache",
            BandVertices::RowIndex => "index",
        }
    }
}

/// One render.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Case {
    /// What is drawn.
    pub scene: Scene,
    /// Shading model.
    pub model: Model,
    /// Tier.
    pub tier: TierSel,
    /// Pixel format.
    pub format: Format,
    /// Draws inside the timed region (the span benchmark repeats to gain resolution).
    pub repeats: u32,
    /// Whole or in bands.
    pub drawing: Drawing,
}

impl fmt::Display for Case {
    /// `scene=.. model=.. tier=.. format=.. r=..` (and `bands=.. vertices=..` for a banded
    /// draw): the key the host matches on.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "scene={} model={} tier={} format={} r={}",
            self.scene.name(),
            self.model.name(),
            self.tier.name(),
            self.format.name(),
            self.repeats
        )?;
        match self.drawing {
            Drawing::Whole => Ok(()),
            Drawing::Scratch => write!(f, " scratch=on"),
            Drawing::Bands { rows, vertices } => {
                write!(f, " bands={rows} vertices={}", vertices.name())
            }
        }
    }
}

/// Draws per timed region in the span benchmark.
pub const PATCH_REPEATS: u32 = 8;

/// The span benchmark's four frames: stretch 1 and 2, 6 and 3 lines.
pub const PATCHES: [Scene; 4] = [
    Scene::Patch {
        stretch: 1,
        lines: 6,
    },
    Scene::Patch {
        stretch: 2,
        lines: 6,
    },
    Scene::Patch {
        stretch: 1,
        lines: 3,
    },
    Scene::Patch {
        stretch: 2,
        lines: 3,
    },
];

/// Every case, in the order the firmware runs and logs them.
pub fn cases() -> impl Iterator<Item = Case> {
    let grid = |scene: Scene, repeats: u32| {
        MODELS.into_iter().flat_map(move |model| {
            TIERS.into_iter().flat_map(move |tier| {
                FORMATS.iter().map(move |&format| Case {
                    scene,
                    model,
                    tier,
                    format,
                    repeats,
                    drawing: Drawing::Whole,
                })
            })
        })
    };
    let frames = [Scene::Sphere, Scene::Cone, Scene::Clip, Scene::Near]
        .into_iter()
        .flat_map(move |s| grid(s, 1));
    // The same frames again, with a scratch.
    let scratch = [Scene::Sphere, Scene::Cone, Scene::Clip, Scene::Near]
        .into_iter()
        .flat_map(move |s| {
            grid(s, 1).map(|c| Case {
                drawing: Drawing::Scratch,
                ..c
            })
        });
    let patches = PATCHES
        .into_iter()
        .flat_map(move |s| grid(s, PATCH_REPEATS));
    let floats = PATCHES[..2].iter().copied().flat_map(|scene| {
        FORMATS.iter().map(move |&format| Case {
            scene,
            model: Model::Phong,
            tier: TierSel::F32,
            format,
            repeats: PATCH_REPEATS,
            drawing: Drawing::Whole,
        })
    });
    // Set-up costs do not depend on the format: measured with the first one built in.
    let setup = [Scene::Offscreen, Scene::Tiny]
        .into_iter()
        .flat_map(|scene| {
            MODELS.into_iter().flat_map(move |model| {
                TIERS.into_iter().map(move |tier| Case {
                    scene,
                    model,
                    tier,
                    format: FORMATS[0],
                    repeats: 1,
                    drawing: Drawing::Whole,
                })
            })
        });
    frames
        .chain(scratch)
        .chain(patches)
        .chain(floats)
        .chain(setup)
}

/// The 240 x 240 full frames with a depth buffer, in the order their image runs and logs
/// them: sphere240 and torus240, each Phong fast, Phong exact and Gouraud fast, Rgb565.
/// They need [`crate::FULL_FRAME_BYTES`] of framebuffer and [`crate::FULL_DEPTH_LEN`] depth
/// values, so they run in an image of their own on the 4 MB MPS2 machines, not in
/// [`cases`].
#[cfg(feature = "frame240")]
pub fn frame240_cases() -> impl Iterator<Item = Case> {
    const SHADERS: [(Model, TierSel); 3] = [
        (Model::Phong, TierSel::Fast),
        (Model::Phong, TierSel::Exact),
        (Model::Gouraud, TierSel::Fast),
    ];
    [Scene::Sphere240, Scene::Torus240]
        .into_iter()
        .flat_map(|scene| {
            SHADERS.into_iter().map(move |(model, tier)| Case {
                scene,
                model,
                tier,
                format: Format::Rgb565,
                repeats: 1,
                drawing: Drawing::Whole,
            })
        })
}

/// The set-up cases of the `frame240` image, run after [`frame240_cases`]: Phong fast,
/// Rgb565, depth buffer on, with the vertex cache, drawing nothing: the sphere's 114 and the
/// torus' 1 152 positions with no triangles (per vertex of the cache), and the torus off the
/// frame (per culled triangle). They draw no pixel, so `host-check` compares their counters
/// (vertices, triangles, culled) with the host's, not their (blank) pictures.
#[cfg(feature = "frame240")]
pub fn frame240_setup_cases() -> impl Iterator<Item = Case> {
    [
        Scene::Sphere240Vertices,
        Scene::Torus240Vertices,
        Scene::Offscreen240,
    ]
    .into_iter()
    .map(|scene| Case {
        scene,
        model: Model::Phong,
        tier: TierSel::Fast,
        format: Format::Rgb565,
        repeats: 1,
        drawing: Drawing::Whole,
    })
}

/// The 240 x 240 frames of [`frame240_cases`] with Phong fast (sphere240, torus240; Rgb565,
/// depth on) drawn by [`phong::Bands`] in bands of `rows` lines, with the vertices from
/// `vertices`: [`BandVertices::RowIndex`] and [`BandVertices::Corners`] in the micro:bit's
/// `bands` image (16 KB of RAM, [`crate::BAND_ROWS`] lines), [`BandVertices::Cache`] in the
/// `frame240` images (that height and the RP2040 example's, [`crate::RP2040_BAND_ROWS`]).
/// Their checksums must be those of the whole frames.
#[cfg(feature = "frame240")]
pub fn band_cases(rows: u16, vertices: BandVertices) -> impl Iterator<Item = Case> {
    [Scene::Sphere240, Scene::Torus240]
        .into_iter()
        .map(move |scene| Case {
            scene,
            model: Model::Phong,
            tier: TierSel::Fast,
            format: Format::Rgb565,
            repeats: 1,
            drawing: Drawing::Bands { rows, vertices },
        })
}

/// [`band_cases`] of `sphere240` alone, with the row index, in bands of
/// [`crate::SPHERE_BAND_ROWS`] lines: the micro:bit's `bands-sphere` image.
#[cfg(feature = "frame240")]
pub fn sphere_band_cases() -> impl Iterator<Item = Case> {
    band_cases(crate::SPHERE_BAND_ROWS, BandVertices::RowIndex)
        .filter(|c| c.scene == Scene::Sphere240)
}

/// What a case measured.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Outcome {
    /// Clock ticks of the timed region (0 on the host).
    pub ticks: u64,
    /// The core's counters, summed over the repeats (for `f32`: pixels and spans only).
    pub stats: Stats,
    /// FNV-1a of the framebuffer bytes after the last draw.
    pub checksum: u32,
}

impl fmt::Display for Outcome {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = &self.stats;
        write!(
            f,
            "ticks={} px={} spans={} verts={} tris={} drawn={} clipped={} solid={} plain={} back={} off={} band_out={} sum={:08x}",
            self.ticks,
            s.pixels,
            s.spans,
            s.vertices,
            s.triangles,
            s.drawn,
            s.clipped,
            s.solid,
            s.plain,
            s.culled_back,
            s.culled_offscreen,
            s.outside_band,
            self.checksum
        )
    }
}

/// The compensation tables for `F`.
pub fn codes_for<F: PixelFormat>() -> Compensations<'static> {
    if F::MAX_CODES[1] == 63 {
        Compensations::rgb565(&COMP5, &COMP6)
    } else {
        Compensations::uniform(&COMP8)
    }
}

/// Renders `case` into `buf` (at least [`crate::FRAME_BYTES`]) with `material` (from
/// [`crate::scene::material_for`] of the case's scene), timing `Frame::new`, `Canvas::new`
/// and the draws with `clock`. Scenes with a depth buffer
/// ([`crate::scene::SceneDef::depth`]) are drawn whole: `buf` must hold the whole picture and
/// `depth` at least one value per pixel; the depth buffer's clear is timed too (after
/// `Frame::new`, before `Canvas::new`). Other scenes leave `depth` alone (it may be empty).
/// A banded case ([`Drawing::Bands`], drawn by `render_bands`) needs `buf` and `depth` for
/// one band only, `vertices` for the mesh with [`BandVertices::Cache`] and `index` with
/// [`BandVertices::RowIndex`]; the others leave `index` alone (it may be empty). A
/// [`Drawing::Scratch`] case draws with `scratch` (the others leave it alone; it may be
/// `None` in an image that has no such case).
#[inline(never)]
#[allow(clippy::too_many_arguments)]
pub fn run(
    case: &Case,
    material: &Material,
    buf: &mut [u8],
    depth: &mut [u16],
    vertices: &mut [ViewVertex],
    index: &mut [u16],
    diffuse: Option<&mut DiffuseTable<phong::Rgb565Be>>,
    scratch: Option<&mut phong::Scratch>,
    clock: &mut impl Clock,
) -> Outcome {
    #[cfg(feature = "frame240")]
    if let Drawing::Bands {
        rows,
        vertices: from,
    } = case.drawing
    {
        let from = match from {
            BandVertices::Corners => VertexMemory::Corners,
            BandVertices::Cache => VertexMemory::Cache(vertices),
            BandVertices::RowIndex => VertexMemory::RowIndex(index),
        };
        // The core's band loop in Phong fast, Rgb565 only (the figure): one more
        // copy of the back ends (for `Framebuffer` targets) is all it adds to an image.
        return match (case.format, case.tier) {
            (Format::Rgb565, TierSel::Fast) => render_bands::<Rgb565Be, Fast>(
                case, rows, material, buf, depth, from, diffuse, clock,
            ),
            _ => panic!("banded cases are Rgb565 fast only: {case}"),
        };
    }
    #[cfg(not(feature = "frame240"))]
    let _ = index;
    match (case.format, case.tier) {
        #[cfg(feature = "rgb565")]
        (Format::Rgb565, TierSel::Fast) => render::<Rgb565Be, Fast>(
            case, material, buf, depth, vertices, diffuse, scratch, clock,
        ),
        #[cfg(feature = "rgb565")]
        (Format::Rgb565, TierSel::Exact) => render::<Rgb565Be, Exact>(
            case, material, buf, depth, vertices, diffuse, scratch, clock,
        ),
        #[cfg(feature = "rgb565")]
        (Format::Rgb565, TierSel::F32) => float::render::<Rgb565Be>(case, material, buf, clock),
        #[cfg(feature = "rgb888")]
        (Format::Rgb888, TierSel::Fast) => {
            render::<Rgb888, Fast>(case, material, buf, depth, vertices, None, scratch, clock)
        }
        #[cfg(feature = "rgb888")]
        (Format::Rgb888, TierSel::Exact) => {
            render::<Rgb888, Exact>(case, material, buf, depth, vertices, None, scratch, clock)
        }
        #[cfg(feature = "rgb888")]
        (Format::Rgb888, TierSel::F32) => float::render::<Rgb888>(case, material, buf, clock),
        #[cfg(feature = "gray8")]
        (Format::Gray8, TierSel::Fast) => {
            render::<Gray8, Fast>(case, material, buf, depth, vertices, None, scratch, clock)
        }
        #[cfg(feature = "gray8")]
        (Format::Gray8, TierSel::Exact) => {
            render::<Gray8, Exact>(case, material, buf, depth, vertices, None, scratch, clock)
        }
        #[cfg(feature = "gray8")]
        (Format::Gray8, TierSel::F32) => float::render::<Gray8>(case, material, buf, clock),
        #[allow(unreachable_patterns)]
        _ => panic!("format not built in: {}", case.format.name()),
    }
}

/// [`render_in`] in the case's workspace: the case's scratch for a [`Drawing::Scratch`]
/// case, else the stack (a canvas's workspace is in its type, [`phong::Workspace`]: one
/// instance of `render_in` each; the images with the 240 x 240 frames have no scratch case
/// and build only the one on the stack).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn render<F: PixelFormat, Ti: Tier>(
    case: &Case,
    material: &Material,
    buf: &mut [u8],
    depth: &mut [u16],
    vertices: &mut [ViewVertex],
    diffuse: Option<&mut DiffuseTable<F>>,
    scratch: Option<&mut phong::Scratch>,
    clock: &mut impl Clock,
) -> Outcome {
    let with = scratch.filter(|_| case.drawing == Drawing::Scratch);
    assert!(
        with.is_some() || case.drawing != Drawing::Scratch,
        "no scratch in this image"
    );
    match with {
        #[cfg(not(all(feature = "frame240", target_os = "none")))]
        Some(s) => render_in::<F, Ti, _>(case, material, buf, depth, vertices, diffuse, s, clock),
        _ => render_in::<F, Ti, _>(
            case,
            material,
            buf,
            depth,
            vertices,
            diffuse,
            phong::OnStack,
            clock,
        ),
    }
}

/// Where a case's canvas works: on the stack ([`phong::OnStack`]) or in the case's scratch.
trait Work {
    type In<'a>: Workspace<'a>
    where
        Self: 'a;
    /// What the case's draws build.
    type Loops: phong::Variants;
    fn variants(model: Shading) -> Self::Loops;
    /// `canvas`, working here.
    fn equip<'a, F: PixelFormat, T: SpanTarget<F>>(
        &'a mut self,
        canvas: Canvas<'a, F, T>,
    ) -> Canvas<'a, F, T, Self::In<'a>>;
}

impl Work for phong::OnStack {
    type In<'a> = phong::OnStack;
    /// Every loop, as a run-time [`Shading`] builds.
    type Loops = Shading;
    fn variants(model: Shading) -> Shading {
        model
    }
    #[inline(always)]
    fn equip<'a, F: PixelFormat, T: SpanTarget<F>>(
        &'a mut self,
        canvas: Canvas<'a, F, T>,
    ) -> Canvas<'a, F, T> {
        canvas
    }
}

impl Work for &mut phong::Scratch {
    type In<'a>
        = phong::InScratch<'a>
    where
        Self: 'a;
    /// Every loop for one light (the scenes have one), as a board short of stack, which
    /// gives its draws a scratch, would build: a perspective draw's shaders then hold one
    /// light's steppers, not `MAX_LIGHTS`'.
    type Loops = OneLight;
    fn variants(model: Shading) -> OneLight {
        OneLight(model)
    }
    #[inline(always)]
    fn equip<'a, F: PixelFormat, T: SpanTarget<F>>(
        &'a mut self,
        canvas: Canvas<'a, F, T>,
    ) -> Canvas<'a, F, T, phong::InScratch<'a>> {
        canvas.with_scratch(self)
    }
}

/// The one place that calls the core's drawing API (`Frame::new`, `DepthBuffer`,
/// `Canvas::new`, `Canvas::draw`) for every timed case; the `f32` bench's span recording
/// (`float.rs`) and `time_frame_setup` are the others.
#[inline(never)]
#[allow(clippy::too_many_arguments)]
fn render_in<F: PixelFormat, Ti: Tier, S: Work>(
    case: &Case,
    material: &Material,
    buf: &mut [u8],
    depth: &mut [u16],
    vertices: &mut [ViewVertex],
    mut diffuse: Option<&mut DiffuseTable<F>>,
    mut work: S,
    clock: &mut impl Clock,
) -> Outcome {
    let def = case.scene.def();
    let lights = [LIGHT];
    let settings = settings(case.scene, &def, &lights);
    let object = Object {
        mesh: def.mesh,
        transform: def.transform,
        material,
        two_sided: false,
    };
    let (w, h) = (def.width, def.height);
    // Lines of the picture the buffer holds: all of them (the span benchmark's patches), or a
    // band (the 48 x 48 frames on the micro:bit, where the draw call's stack leaves no room
    // for a whole frame).
    let band = ((buf.len() / (w as usize * F::BYTES)) as u16).min(h);
    assert!(band > 0, "framebuffer too small");
    // A depth buffer is the whole frame's: such a scene is drawn in one band.
    let with_depth = def.depth;
    assert!(
        !with_depth || band == h,
        "framebuffer too small for a depth-buffered scene"
    );
    let mut hash = Fnv::new();
    let mut out = Outcome::default();
    let mut draw = |y0: u16, rows: u16, buf: &mut [u8], hash: Option<&mut Fnv>| -> (u64, Stats) {
        let mut fb = Framebuffer::<F>::new(buf, w, rows).expect("framebuffer too small");
        fb.clear(F::background([0, 0, 0]));
        let target = Band {
            fb,
            y0,
            rows,
            size: (w, h),
        };
        // Without feature `frame240` no scene has a depth buffer: a constant `None` leaves the
        // images of the small cases as they were (the optimiser drops the depth paths).
        #[cfg(feature = "frame240")]
        let mut zbuf = if with_depth {
            Some(DepthBuffer::new(&mut *depth, w, h).expect("depth buffer too small"))
        } else {
            None
        };
        #[cfg(not(feature = "frame240"))]
        let mut zbuf: Option<DepthBuffer<'_>> = {
            let _ = &depth;
            None
        };
        let t0 = clock.now();
        let frame = Frame::new(&settings).expect("frame set-up");
        if let Some(z) = zbuf.as_mut() {
            z.clear();
        }
        // The per-unit scenes (48 x 48 frames, patches, set-up cases) measure each model's
        // full loops, so the loop choice is off there; the 240 x 240 frames (the ones with a
        // depth buffer) draw as a user's would, with it on.
        // The full frames (the ones with a depth buffer) draw with a vertex cache, as a board
        // with RAM to spare would, and with the plain loop's colour table where the image has
        // one (the `frame240` image); the micro:bit cases have no room for either.
        let cache =
            (with_depth && vertices.len() >= object.mesh.positions.len()).then_some(&mut *vertices);
        let table = diffuse.as_deref_mut().filter(|_| with_depth);
        let mut canvas = work.equip(equip(
            Canvas::new(target, codes_for::<F>(), zbuf)
                .expect("canvas")
                .loop_choice(with_depth),
            cache,
            table,
        ));
        // Every loop (for one light, with a scratch: see `Work::variants`).
        let variants = S::variants(case.model.shading());
        for _ in 0..case.repeats {
            canvas.draw::<Ti>(&frame, &object, variants).expect("draw");
        }
        let t1 = clock.now();
        if let Some(hash) = hash {
            hash.add(canvas.target.fb.as_bytes());
        }
        (t1 - t0, canvas.stats)
    };
    // Every band's draw does the whole picture's set-up (transform, triangles, spans) and
    // shades its own lines only: with T_e the draw of an empty band, the picture costs
    // sum(T_band) - (bands - 1) T_e, exactly.
    let mut y0 = 0;
    let mut bands = 0;
    while y0 < h {
        let rows = band.min(h - y0);
        let (t, stats) = draw(y0, rows, buf, Some(&mut hash));
        out.ticks += t;
        out.stats = stats;
        bands += 1;
        y0 += rows;
    }
    if bands > 1 {
        let (empty, _) = draw(h, 0, buf, None);
        out.ticks -= (bands - 1) * empty;
    }
    out.checksum = hash.0;
    out
}

/// `canvas` with the vertex cache and the colour table, where given. The table is made in
/// the timed draw: forgotten first, so that no frame finds it made. (One builder chain: each
/// `let canvas = ...` of its own was a copy of the canvas in the caller's frame, under the
/// draw.)
#[inline(always)]
fn equip<'a, F: PixelFormat, T: SpanTarget<F>>(
    canvas: Canvas<'a, F, T>,
    cache: Option<&'a mut [ViewVertex]>,
    table: Option<&'a mut DiffuseTable<F>>,
) -> Canvas<'a, F, T> {
    let canvas = match cache {
        Some(c) => canvas.with_vertex_cache(c),
        None => canvas,
    };
    match table {
        Some(t) => {
            t.forget();
            canvas.with_diffuse_table(t)
        }
        None => canvas,
    }
}

/// Every loop (as a run-time [`Shading`] builds) but those for other than one light
/// (`Built::many_lights`).
#[derive(Clone, Copy)]
struct OneLight(Shading);

impl phong::Variants for OneLight {
    const BUILT: phong::Built = phong::Built {
        many_lights: false,
        ..phong::Built::ALL
    };
    fn shading(self) -> Shading {
        self.0
    }
}

/// A banded draw's vertex memory.
#[cfg(feature = "frame240")]
enum VertexMemory<'m> {
    Corners,
    Cache(&'m mut [ViewVertex]),
    RowIndex(&'m mut [u16]),
}

/// Draws `case` with the core's frame loop, [`phong::Bands`], in bands of `rows` lines:
/// `buf` and `depth` hold one band, `from` the vertex cache or the row index (of the mesh's
/// size) if any. Each finished band is folded into the checksum in order, so it is the
/// whole frame's FNV-1a.
///
/// Timed, like a whole frame ([`render`]): `Frame::new`, then `Bands::draw`, which per band
/// clears the band's colour and depth buffers, sets up a `Canvas` for the band and draws
/// the object into it (with the cache: the vertices transformed into it in the first band;
/// with the row index: each vertex's line in the first band, the drawn triangles' corners
/// in every band; with neither: every triangle's corners in every band). Not timed: the
/// checksum, inside the band handler between two clock reads (the reads are timed, a few
/// dozen instructions a band). Unlike a whole frame, the colour clear is timed (the core's
/// loop does it: 57 600 pixel stores a frame).
#[cfg(feature = "frame240")]
#[inline(never)]
fn render_bands<F: PixelFormat, Ti: Tier>(
    case: &Case,
    rows: u16,
    material: &Material,
    buf: &mut [u8],
    depth: &mut [u16],
    from: VertexMemory<'_>,
    diffuse: Option<&mut DiffuseTable<F>>,
    clock: &mut impl Clock,
) -> Outcome {
    let def = case.scene.def();
    let lights = [LIGHT];
    let settings = settings(case.scene, &def, &lights);
    let objects = [Object {
        mesh: def.mesh,
        transform: def.transform,
        material,
        two_sided: false,
    }];
    let band_bytes = Framebuffer::<F>::bytes(def.width, rows);
    let band_depth = def.width as usize * rows as usize;
    let mut bands = Bands::<F>::new(codes_for::<F>(), rows, &mut buf[..band_bytes])
        .with_background(F::background([0, 0, 0]));
    if def.depth {
        bands = bands.with_depth(&mut depth[..band_depth]);
    }
    if let Some(t) = diffuse {
        t.forget();
        bands = bands.with_diffuse_table(t);
    }
    bands = match from {
        VertexMemory::Corners => bands,
        VertexMemory::Cache(c) => bands.with_vertex_cache(c),
        VertexMemory::RowIndex(ix) => {
            let mesh = &def.mesh;
            let len = Bands::<F>::row_index_len_for(
                def.height,
                mesh.positions.len(),
                mesh.triangles.len(),
            );
            bands.with_row_index(&mut ix[..len])
        }
    };
    let mut hash = Fnv::new();
    let mut untimed = 0u64;
    let t0 = clock.now();
    let frame = Frame::new(&settings).expect("frame set-up");
    let stats = bands
        .draw::<Ti, ()>(&frame, &objects, case.model.shading(), |band| {
            let t = clock.now();
            hash.add(band.pixels);
            untimed += clock.now() - t;
            Ok(())
        })
        .expect("banded draw");
    let t1 = clock.now();
    Outcome {
        ticks: t1 - t0 - untimed,
        stats,
        checksum: hash.0,
    }
}

/// FNV-1a, fed in pieces.
struct Fnv(u32);

impl Fnv {
    fn new() -> Fnv {
        Fnv(0x811c_9dc5)
    }
    fn add(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 ^= b as u32;
            self.0 = self.0.wrapping_mul(0x0100_0193);
        }
    }
}

/// Lines `y0 .. y0 + rows` of a `size` picture, in a framebuffer of that many lines; spans
/// of other lines are not shaded (the shading closure is called from one place only, so it
/// inlines into the span loop as with the core's own `Framebuffer`, and a band that holds
/// the whole picture costs one compare per span more).
struct Band<'a, F: PixelFormat> {
    fb: Framebuffer<'a, F>,
    y0: u16,
    rows: u16,
    size: (u16, u16),
}

impl<F: PixelFormat> SpanTarget<F> for Band<'_, F> {
    type Error = core::convert::Infallible;

    fn size(&self) -> (u16, u16) {
        self.size
    }

    #[inline]
    fn fill_span<S: FnMut() -> F::Raw>(
        &mut self,
        x: u16,
        y: u16,
        len: u16,
        shade: S,
    ) -> Result<(), Self::Error> {
        if y >= self.y0 && y - self.y0 < self.rows {
            self.fb.fill_span(x, y - self.y0, len, shade)?;
        }
        Ok(())
    }
}

/// Times `Frame::new` alone, `n` times.
pub fn time_frame_setup(n: u32, clock: &mut impl Clock) -> u64 {
    let def = Scene::Sphere.def();
    let lights = [LIGHT];
    let settings = settings(Scene::Sphere, &def, &lights);
    let t0 = clock.now();
    for _ in 0..n {
        let f = Frame::new(core::hint::black_box(&settings)).expect("frame set-up");
        core::hint::black_box(&f);
    }
    clock.now() - t0
}

/// Times `Material::new` (it builds the fast tier's power table), `n` times.
pub fn time_material(n: u32, clock: &mut impl Clock) -> u64 {
    let t0 = clock.now();
    for _ in 0..n {
        let m = crate::scene::material_n(core::hint::black_box(8));
        core::hint::black_box(&m);
    }
    clock.now() - t0
}
