//! Running the fixed-point core on a scene, as a board would, with the trace the `check`
//! command needs.

use crate::convert::CoreScene;
use crate::reference::{CoreCoverage, DrawnTriangle};
use crate::scene::{PixelFormat, Scene, Shading};
use phong::trace::{Trace, TriangleTrace};
use phong::{
    Bands, Canvas, Compensation, Compensations, DepthBuffer, DrawError, Exact, Fast, Frame,
    Framebuffer, SpanTarget, Stats, Tier, Workspace,
};

/// Which accuracy tier to render with.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum TierChoice {
    /// [`phong::Exact`].
    #[default]
    Exact,
    /// [`phong::Fast`].
    Fast,
}

/// A picture drawn by the core.
#[derive(Clone, Debug)]
pub struct CoreImage {
    /// Width.
    pub width: u32,
    /// Height.
    pub height: u32,
    /// Pixel format.
    pub format: PixelFormat,
    /// Display codes in the format's own units (gray8: the code in all three).
    pub codes: Vec<[u8; 3]>,
    /// The triangles drawn and which one wrote each pixel.
    pub coverage: CoreCoverage,
    /// The core's counters.
    pub stats: Stats,
    /// Spans the core asked to write outside the image (must be 0; they are dropped).
    pub out_of_bounds: u32,
}

/// A target that checks every span against its size before passing it on.
struct Checked<T> {
    inner: T,
    out_of_bounds: u32,
}

impl<F: phong::PixelFormat, T: SpanTarget<F>> SpanTarget<F> for Checked<T> {
    type Error = T::Error;
    fn size(&self) -> (u16, u16) {
        self.inner.size()
    }
    fn fill_span<S: FnMut() -> F::Raw>(
        &mut self,
        x: u16,
        y: u16,
        len: u16,
        shade: S,
    ) -> Result<(), Self::Error> {
        let (w, h) = self.inner.size();
        if y >= h || x as u32 + len as u32 > w as u32 {
            self.out_of_bounds += 1;
            return Ok(());
        }
        self.inner.fill_span(x, y, len, shade)
    }
}

/// Records the trace into a [`CoreCoverage`].
struct Recorder {
    object: usize,
    width: usize,
    coverage: CoreCoverage,
}

impl Trace for Recorder {
    fn triangle(&mut self, tri: &TriangleTrace) {
        self.coverage.triangles.push(DrawnTriangle {
            object: self.object,
            trace: *tri,
        });
    }
    fn pixel(&mut self, x: u16, y: u16) {
        let id = self.coverage.triangles.len() as u32 - 1;
        self.coverage.owner[y as usize * self.width + x as usize] = id;
    }
}

/// An error from the core's set-up or draw calls, named for the user.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CoreError(pub String);

impl std::fmt::Display for CoreError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

/// Renders `scene` with the core, with `shading` (the scene's unless overridden) and `tier`.
pub fn render(scene: &Scene, core: &CoreScene, tier: TierChoice) -> Result<CoreImage, CoreError> {
    match (scene.pixel_format, tier) {
        (PixelFormat::Rgb888, TierChoice::Exact) => render_as::<phong::Rgb888, Exact>(scene, core),
        (PixelFormat::Rgb888, TierChoice::Fast) => render_as::<phong::Rgb888, Fast>(scene, core),
        (PixelFormat::Rgb565, TierChoice::Exact) => {
            render_as::<phong::Rgb565Be, Exact>(scene, core)
        }
        (PixelFormat::Rgb565, TierChoice::Fast) => render_as::<phong::Rgb565Be, Fast>(scene, core),
        (PixelFormat::Gray8, TierChoice::Exact) => render_as::<phong::Gray8, Exact>(scene, core),
        (PixelFormat::Gray8, TierChoice::Fast) => render_as::<phong::Gray8, Fast>(scene, core),
    }
}

/// The core's shading model for the contract's.
pub fn shading(s: Shading) -> phong::Shading {
    match s {
        Shading::Faceted => phong::Shading::Faceted,
        Shading::Warnock => phong::Shading::Warnock,
        Shading::Gouraud => phong::Shading::Gouraud,
        Shading::Phong => phong::Shading::Phong,
    }
}

/// The compensation tables of `F` at `gamma`, owned.
struct Codes {
    c5: Compensation,
    c6: Compensation,
    c8: Compensation,
}

impl Codes {
    fn new(gamma: phong::Gamma) -> Self {
        Codes {
            c5: Compensation::new(gamma, 31),
            c6: Compensation::new(gamma, 63),
            c8: Compensation::new(gamma, 255),
        }
    }
    fn of<F: phong::PixelFormat>(&self) -> Compensations<'_> {
        if F::MAX_CODES[1] == 63 {
            Compensations::rgb565(&self.c5, &self.c6)
        } else {
            Compensations::uniform(&self.c8)
        }
    }
}

/// How [`render_plain`] draws: the whole frame at once, or in bands.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Drawing {
    /// With a depth buffer.
    pub depth: bool,
    /// With a vertex cache.
    pub cache: bool,
    /// With bands and no vertex cache, with a row index ([`phong::Bands::with_row_index`]).
    pub index: bool,
    /// `None`: the whole frame in one buffer ([`phong::Canvas`]); `Some(rows)`: bands of
    /// `rows` lines ([`phong::Bands`]).
    pub bands: Option<u16>,
    /// With bands, two band buffers alternating.
    pub two_buffers: bool,
    /// With the core's per-piece loop choice ([`phong::Canvas::loop_choice`]; on in a plain
    /// draw).
    pub loop_choice: bool,
    /// With a table of the plain loop's colours ([`phong::Canvas::with_diffuse_table`]).
    pub diffuse: bool,
    /// With the clipper's working memory in RAM ([`phong::Canvas::with_scratch`]).
    pub scratch: bool,
    /// What the draw call builds ([`phong::Variants`]; every loop in a plain draw).
    pub variants: VariantChoice,
}

/// The draw's [`phong::Variants`] argument in [`render_plain`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum VariantChoice {
    /// [`phong::Shading`]: every loop, the model chosen at run time (what the simulator
    /// draws with).
    #[default]
    Runtime,
    /// [`phong::only`]: the scene's model alone, for any camera, light count and material.
    Only,
    /// [`Lean`]: Phong alone, orthographic, one light, a constant specular term, no clipper.
    Lean,
    /// [`OneLight`]: every loop for frames with one light (the perspective shaders then hold
    /// one light's steppers).
    OneLight,
}

/// Every loop but those for other than one light ([`phong::Built::many_lights`] off): a
/// frame with more lights is refused ([`phong::Unbuilt::LightCount`]).
#[derive(Clone, Copy, Debug)]
pub struct OneLight(pub phong::Shading);

impl phong::Variants for OneLight {
    const BUILT: phong::Built = phong::Built {
        many_lights: false,
        ..phong::Built::ALL
    };
    fn shading(self) -> phong::Shading {
        self.0
    }
}

/// The narrowest build of the core's draw: Phong, orthographic frames, one light, materials
/// with a constant specular term and `W > 0`, and no clipper (the RP2040 example's). A scene
/// that needs more is refused ([`phong::DrawError::NotBuilt`]; a triangle past the guard band
/// at that triangle, [`phong::Unbuilt::Clipping`]).
#[derive(Clone, Copy, Debug)]
pub struct Lean;

impl phong::Variants for Lean {
    const BUILT: phong::Built = phong::Built {
        perspective: false,
        many_lights: false,
        fresnel: false,
        no_specular: false,
        clipping: false,
        // Every draw has a diffuse table (Rgb565): no plain loop without one.
        plain_without_table: false,
        ..phong::Built::phong()
    };
    fn shading(self) -> phong::Shading {
        phong::Shading::Phong
    }
}

/// Whether [`render`] (and so `phong-sim render`, `check`, `budgets`, `stress`) draws with the
/// core's per-piece loop choice ([`phong::Canvas::loop_choice`]): on unless the command line
/// turned it off (`--loop-choice off`), for running the same measurements both ways.
static LOOP_CHOICE: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(true);

/// Sets [`render`]'s loop choice for the rest of the process (the CLI's `--loop-choice`).
pub fn set_loop_choice(on: bool) {
    LOOP_CHOICE.store(on, std::sync::atomic::Ordering::Relaxed);
}

/// [`render`]'s loop choice.
pub fn loop_choice() -> bool {
    LOOP_CHOICE.load(std::sync::atomic::Ordering::Relaxed)
}

/// The picture (display codes, row-major) and counters of `scene` drawn by the core as
/// `how` says, without the coverage trace: what a board does.
pub fn render_plain(
    scene: &Scene,
    core: &CoreScene,
    tier: TierChoice,
    how: Drawing,
) -> Result<(Vec<[u8; 3]>, Stats), CoreError> {
    match (scene.pixel_format, tier) {
        (PixelFormat::Rgb888, TierChoice::Exact) => plain::<phong::Rgb888, Exact>(scene, core, how),
        (PixelFormat::Rgb888, TierChoice::Fast) => plain::<phong::Rgb888, Fast>(scene, core, how),
        (PixelFormat::Rgb565, TierChoice::Exact) => {
            plain::<phong::Rgb565Be, Exact>(scene, core, how)
        }
        (PixelFormat::Rgb565, TierChoice::Fast) => plain::<phong::Rgb565Be, Fast>(scene, core, how),
        (PixelFormat::Gray8, TierChoice::Exact) => plain::<phong::Gray8, Exact>(scene, core, how),
        (PixelFormat::Gray8, TierChoice::Fast) => plain::<phong::Gray8, Fast>(scene, core, how),
    }
}

fn plain<F: phong::PixelFormat, Ti: Tier>(
    scene: &Scene,
    core: &CoreScene,
    how: Drawing,
) -> Result<(Vec<[u8; 3]>, Stats), CoreError> {
    use phong::only;
    let model = shading(scene.shading);
    match (how.variants, model) {
        (VariantChoice::Runtime, _) => plain_with::<F, Ti, _>(scene, core, how, model),
        (VariantChoice::Lean, _) => plain_with::<F, Ti, _>(scene, core, how, Lean),
        (VariantChoice::OneLight, _) => plain_with::<F, Ti, _>(scene, core, how, OneLight(model)),
        (VariantChoice::Only, phong::Shading::Faceted) => {
            plain_with::<F, Ti, _>(scene, core, how, only::Faceted)
        }
        (VariantChoice::Only, phong::Shading::Warnock) => {
            plain_with::<F, Ti, _>(scene, core, how, only::Warnock)
        }
        (VariantChoice::Only, phong::Shading::Gouraud) => {
            plain_with::<F, Ti, _>(scene, core, how, only::Gouraud)
        }
        (VariantChoice::Only, phong::Shading::Phong) => {
            plain_with::<F, Ti, _>(scene, core, how, only::Phong)
        }
    }
}

fn plain_with<F: phong::PixelFormat, Ti: Tier, V: phong::Variants>(
    scene: &Scene,
    core: &CoreScene,
    how: Drawing,
    model: V,
) -> Result<(Vec<[u8; 3]>, Stats), CoreError> {
    let (w, h) = (core.width, core.height);
    let frame =
        Frame::new(&core.settings()).map_err(|e| CoreError(format!("camera or lights: {e:?}")))?;
    let tables = Codes::new(core.gamma);
    let codes = tables.of::<F>();
    let objects: Vec<phong::Object<'_>> = core.objects.iter().map(|o| o.as_object()).collect();
    let all: usize = objects.iter().map(|o| o.mesh.positions.len()).sum();
    let err = |e: &dyn std::fmt::Debug| CoreError(format!("{e:?}"));
    let background = F::background(scene.background);
    let rows = how.bands.unwrap_or(h);
    let mut bytes = vec![0u8; Framebuffer::<F>::bytes(w, rows)];
    let mut second = vec![0u8; if how.two_buffers { bytes.len() } else { 0 }];
    let mut zbuf = vec![0u16; w as usize * rows as usize];
    let mut vertices = vec![phong::ViewVertex::EMPTY; if how.cache { all } else { 0 }];
    let index_len: usize = objects
        .iter()
        .map(|o| Bands::<F>::row_index_len_for(h, o.mesh.positions.len(), o.mesh.triangles.len()))
        .sum();
    let mut index = vec![0u16; if how.index { index_len } else { 0 }];
    let mut table = phong::DiffuseTable::<F>::new();
    let mut scratch = phong::Scratch::EMPTY;
    let mut out = Vec::with_capacity(w as usize * h as usize);
    let unpack = |out: &mut Vec<[u8; 3]>, b: &[u8]| {
        out.extend(b.chunks_exact(F::BYTES).map(|p| F::unpack(F::load(p))));
    };
    let Some(_) = how.bands else {
        let mut fb = Framebuffer::<F>::new(&mut bytes, w, h).map_err(|e| err(&e))?;
        fb.clear(background);
        let depth = if how.depth {
            Some(DepthBuffer::new(&mut zbuf, w, h).map_err(|e| err(&e))?)
        } else {
            None
        };
        let mut canvas = Canvas::new(fb, codes, depth)
            .map_err(|e| err(&e))?
            .loop_choice(how.loop_choice);
        if how.cache {
            canvas = canvas.with_vertex_cache(&mut vertices);
        }
        if how.diffuse {
            canvas = canvas.with_diffuse_table(&mut table);
        }
        // (A scratch is in the canvas's type: `draw_whole` is made for both.)
        let (out_bytes, stats) = if how.scratch {
            draw_whole::<F, Ti, _, _>(canvas.with_scratch(&mut scratch), &frame, &objects, model)
        } else {
            draw_whole::<F, Ti, _, _>(canvas, &frame, &objects, model)
        }
        .map_err(|e| err(&e))?;
        unpack(&mut out, &out_bytes);
        return Ok((out, stats));
    };
    let mut bands = Bands::<F>::new(codes, rows, &mut bytes)
        .with_background(background)
        .loop_choice(how.loop_choice);
    if how.two_buffers {
        bands = bands.with_second_buffer(&mut second);
    }
    if how.depth {
        bands = bands.with_depth(&mut zbuf);
    }
    if how.cache {
        bands = bands.with_vertex_cache(&mut vertices);
    }
    if how.index {
        bands = bands.with_row_index(&mut index);
    }
    if how.diffuse {
        bands = bands.with_diffuse_table(&mut table);
    }
    let mut send = |band: phong::Band<'_>| {
        if band.first_row as usize * w as usize != out.len() {
            return Err(CoreError(format!("band {} out of order", band.index)));
        }
        unpack(&mut out, band.pixels);
        Ok(())
    };
    let stats = if how.scratch {
        draw_bands::<F, Ti, _, _>(
            bands.with_scratch(&mut scratch),
            &frame,
            &objects,
            model,
            &mut send,
        )
    } else {
        draw_bands::<F, Ti, _, _>(bands, &frame, &objects, model, &mut send)
    }
    .map_err(|e| err(&e))?;
    Ok((out, stats))
}

/// Draws `objects` on `canvas`: its pixels and counters.
fn draw_whole<'a, F: phong::PixelFormat, Ti: Tier, W: Workspace<'a>, V: phong::Variants>(
    mut canvas: Canvas<'a, F, Framebuffer<'a, F>, W>,
    frame: &Frame,
    objects: &[phong::Object<'_>],
    model: V,
) -> Result<(Vec<u8>, Stats), DrawError> {
    for o in objects {
        canvas.draw::<Ti>(frame, o, model)?;
    }
    Ok((canvas.target.as_bytes().to_vec(), canvas.stats))
}

/// Draws `objects` in `bands`, each band handed to `send`.
fn draw_bands<'a, F: phong::PixelFormat, Ti: Tier, W: Workspace<'a>, V: phong::Variants>(
    mut bands: Bands<'a, F, W>,
    frame: &Frame,
    objects: &[phong::Object<'_>],
    model: V,
    send: impl FnMut(phong::Band<'_>) -> Result<(), CoreError>,
) -> Result<Stats, phong::BandsError<CoreError>> {
    bands.draw::<Ti, CoreError>(frame, objects, model, send)
}

fn render_as<F: phong::PixelFormat, Ti: Tier>(
    scene: &Scene,
    core: &CoreScene,
) -> Result<CoreImage, CoreError> {
    let (w, h) = (core.width, core.height);
    let frame =
        Frame::new(&core.settings()).map_err(|e| CoreError(format!("camera or lights: {e:?}")))?;
    let tables = Codes::new(core.gamma);
    let codes = tables.of::<F>();
    let mut bytes = vec![0u8; Framebuffer::<F>::bytes(w, h)];
    let mut zbuf = vec![0u16; w as usize * h as usize];
    let mut fb =
        Framebuffer::<F>::new(&mut bytes, w, h).map_err(|e| CoreError(format!("{e:?}")))?;
    fb.clear(F::background(scene.background));
    let depth =
        DepthBuffer::new(&mut zbuf, w, h).map_err(|e| CoreError(format!("depth buffer: {e}")))?;
    let canvas = Canvas::new(
        Checked {
            inner: fb,
            out_of_bounds: 0,
        },
        codes,
        Some(depth),
    )
    .map_err(|e| CoreError(format!("{e:?}")))?;
    // A vertex cache sized for the largest object, as firmware with RAM to spare would use.
    let largest = core
        .objects
        .iter()
        .map(|o| o.as_object().mesh.positions.len());
    let mut vertices = vec![phong::ViewVertex::EMPTY; largest.max().unwrap_or(0)];
    // And the plain loop's colour table, as such firmware would (the pictures are the same).
    let mut table = phong::DiffuseTable::<F>::new();
    // And the clipper's scratch (the pictures are the same; `render_plain` draws without).
    let mut scratch = phong::Scratch::EMPTY;
    let mut canvas = canvas
        .with_vertex_cache(&mut vertices)
        .with_diffuse_table(&mut table)
        .with_scratch(&mut scratch)
        .loop_choice(loop_choice());
    let n = w as usize * h as usize;
    let mut rec = Recorder {
        object: 0,
        width: w as usize,
        coverage: CoreCoverage {
            triangles: Vec::new(),
            owner: vec![u32::MAX; n],
        },
    };
    for (i, o) in core.objects.iter().enumerate() {
        rec.object = i;
        let object = o.as_object();
        canvas
            .draw_traced::<Ti, _>(&frame, &object, shading(scene.shading), &mut rec)
            .map_err(|e| CoreError(format!("objects[{i}]: {e:?}")))?;
    }
    let stats = canvas.stats;
    let out_of_bounds = canvas.target.out_of_bounds;
    let fb = canvas.target.inner;
    let mut codes_out = Vec::with_capacity(n);
    for y in 0..h {
        for x in 0..w {
            let raw = fb.pixel(x, y).unwrap_or_default();
            codes_out.push(F::unpack(raw));
        }
    }
    Ok(CoreImage {
        width: w as u32,
        height: h as u32,
        format: scene.pixel_format,
        codes: codes_out,
        coverage: rec.coverage,
        stats,
        out_of_bounds,
    })
}
