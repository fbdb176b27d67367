//! Random cases straight through the core's public API: `Frame::new`, `Canvas::new` and
//! `Canvas::draw` with any value each type can hold, not only what a scene file can say.
//!
//! Each case must end in a clear error or a picture, never a panic (the suite and the long
//! runs build with overflow checks on), must write only inside its target, and must give the
//! same outcome when drawn twice, and when drawn with fewer loops built ([`check`]). The cases are built from a stream of random words
//! ([`Entropy`]): a seeded generator for the suite and `phong-sim stress-api`, the fuzzer's
//! bytes for `fuzz/fuzz_targets/api.rs`, so both explore the same space.
//!
//! Values are drawn from the edges of each format (`MIN`, `MAX`, `DELTA`, zero, one) about
//! half the time and from all of its bits or a "scene-like" range otherwise.

use crate::core_render::{Lean, OneLight, VariantChoice};
use crate::stress::Rng;
use phong::{
    Angle, Bands, Camera, Canvas, Compensation, Compensations, Coord, DepthBuffer, DrawError,
    Exact, Fast, Frame, FrameSettings, Framebuffer, Gamma, Gray8, Light, Material, Mesh, ObjCoord,
    Object, PixelFormat, Projection, Ratio, Reflectance, Rgb565Be, Rgb565Le, Rgb888, SetupError,
    Shading, SpanTarget, Stats, Transform, Unit, ViewVertex, Workspace,
};

/// A source of random words.
pub trait Entropy {
    /// The next 64 bits.
    fn bits(&mut self) -> u64;
    /// Uniform-ish in `0..n` (`n > 0`).
    fn below(&mut self, n: u64) -> u64 {
        self.bits() % n.max(1)
    }
    /// True with probability about `1 / n`.
    fn one_in(&mut self, n: u64) -> bool {
        self.below(n) == 0
    }
}

impl Entropy for Rng {
    fn bits(&mut self) -> u64 {
        self.next_u64()
    }
}

/// A fuzzer's input read as words, then zeros once it runs out.
pub struct Bytes<'a>(pub &'a [u8]);

impl Entropy for Bytes<'_> {
    fn bits(&mut self) -> u64 {
        let n = self.0.len().min(8);
        let mut w = [0u8; 8];
        w[..n].copy_from_slice(&self.0[..n]);
        self.0 = &self.0[n..];
        u64::from_le_bytes(w)
    }
}

/// The pixel format a case draws in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Rgb565, big-endian.
    Rgb565Be,
    /// Rgb565, little-endian.
    Rgb565Le,
    /// Rgb888.
    Rgb888,
    /// Gray8.
    Gray8,
}

/// One case: everything a draw takes, owned.
#[derive(Clone, Debug)]
pub struct Case {
    /// Frame size.
    pub size: (u16, u16),
    /// The camera.
    pub camera: Camera,
    /// Lights (0..=5: one past the limit now and then).
    pub lights: Vec<Light>,
    /// Ambient `d`.
    pub ambient: Ratio,
    /// Depth range.
    pub depth_range: [Coord; 2],
    /// The material's inputs to `Material::new`.
    pub material: ([Ratio; 3], Ratio, u16, Reflectance),
    /// Mesh positions.
    pub positions: Vec<[ObjCoord; 3]>,
    /// Mesh normals (sometimes fewer than positions).
    pub normals: Vec<[Unit; 3]>,
    /// Triangles (indices sometimes out of range).
    pub triangles: Vec<[u16; 3]>,
    /// Object to world.
    pub transform: Transform,
    /// Draw back faces.
    pub two_sided: bool,
    /// Shading model.
    pub shading: Shading,
    /// Exact (true) or fast tier.
    pub exact: bool,
    /// Pixel format.
    pub format: Format,
    /// Display gamma of the compensation tables, and whether they match the format.
    pub gamma: Gamma,
    /// False: tables of the wrong code depth (the canvas must refuse them).
    pub matching_tables: bool,
    /// Depth buffer: `None`, or its size (sometimes not the frame's).
    pub depth: Option<(u16, u16)>,
}

fn coord(e: &mut impl Entropy) -> Coord {
    match e.below(10) {
        0 => Coord::MIN,
        1 => Coord::MAX,
        2 => Coord::DELTA,
        3 => -Coord::DELTA,
        4 => Coord::ZERO,
        5 => Coord::from_bits(e.bits() as i32),
        // Scene-like: within +-8 units.
        _ => Coord::from_bits((e.bits() as i32) >> 12),
    }
}

fn coord3(e: &mut impl Entropy) -> [Coord; 3] {
    [coord(e), coord(e), coord(e)]
}

fn obj(e: &mut impl Entropy, tame: bool) -> ObjCoord {
    if tame {
        // Within +-1 unit: pictures that actually get drawn.
        return ObjCoord::from_bits((e.bits() as i32) >> 7);
    }
    match e.below(6) {
        0 => ObjCoord::MIN,
        1 => ObjCoord::MAX,
        2 => ObjCoord::DELTA,
        3 => ObjCoord::ZERO,
        _ => ObjCoord::from_bits(e.bits() as i32),
    }
}

fn unit(e: &mut impl Entropy) -> Unit {
    match e.below(8) {
        0 => Unit::MIN,
        1 => Unit::MAX,
        2 => Unit::ZERO,
        3 => Unit::ONE,
        4 => -Unit::ONE,
        5 => Unit::from_bits(e.bits() as i32),
        // Within +-1.
        _ => Unit::from_bits((e.bits() as i32) >> 1),
    }
}

fn ratio(e: &mut impl Entropy) -> Ratio {
    match e.below(6) {
        0 => Ratio::ZERO,
        1 => Ratio::ONE,
        2 => Ratio::MAX,
        3 => Ratio::from_bits(e.bits() as u32),
        // 0..=1.
        _ => Ratio::from_bits((e.bits() as u32) >> 7),
    }
}

fn angle(e: &mut impl Entropy) -> Angle {
    match e.below(4) {
        0 => Angle(0),
        1 => Angle::from_degrees(e.below(8) as i32 * 45),
        _ => Angle(e.bits() as u32),
    }
}

fn side(e: &mut impl Entropy) -> u16 {
    match e.below(40) {
        0 => 0,
        1 => 4097,
        2 => u16::MAX,
        3 => 1,
        _ => 1 + e.below(40) as u16,
    }
}

impl Case {
    /// A case from `e`.
    pub fn generate(e: &mut impl Entropy) -> Case {
        // Half the cases are scene-like (a camera looking at a unit-sized mesh, so pixels
        // get shaded); in the rest every setting may take any value.
        let tame = e.one_in(2);
        let mut size = (side(e), side(e));
        // A 4096-pixel line now and then, not a 4096 x 4096 frame (too slow to run often).
        if e.one_in(30) {
            size = if e.one_in(2) { (4096, 1) } else { (1, 4096) };
        }
        let projection = if e.one_in(2) {
            Projection::Orthographic {
                view_height: if tame || e.one_in(2) {
                    Coord::from_bits(1 << 16) * (1 + e.below(4) as i32)
                } else {
                    coord(e)
                },
            }
        } else {
            Projection::Perspective {
                fov_y: if tame || e.one_in(2) {
                    Angle::from_degrees(10 + e.below(150) as i32)
                } else {
                    angle(e)
                },
                near: if tame || e.one_in(2) {
                    Coord::from_bits(1 << (6 + e.below(12)))
                } else {
                    coord(e)
                },
            }
        };
        let camera = if tame || e.one_in(2) {
            // Looking at the origin from a few units away.
            Camera {
                eye: [
                    Coord::from_bits((e.bits() as i32) >> 15),
                    Coord::from_bits((e.bits() as i32) >> 15),
                    Coord::from_num(3),
                ],
                target: [Coord::ZERO; 3],
                up: [Coord::ZERO, Coord::ONE, Coord::ZERO],
                projection,
            }
        } else {
            Camera {
                eye: coord3(e),
                target: coord3(e),
                up: coord3(e),
                projection,
            }
        };
        let lights = (0..if e.one_in(16) { 5 } else { e.below(5) })
            .map(|_| Light {
                direction: coord3(e),
                intensity: ratio(e),
            })
            .collect();
        let material = (
            [ratio(e), ratio(e), ratio(e)],
            ratio(e),
            match e.below(4) {
                0 => e.bits() as u16,
                1 => [0, 1, 1024, 1025, u16::MAX][e.below(5) as usize],
                _ => 1 + e.below(64) as u16,
            },
            if e.one_in(2) {
                Reflectance::Fresnel
            } else {
                Reflectance::Constant
            },
        );
        let tame = tame || e.one_in(3);
        let n = if tame { 3 + e.below(8) } else { e.below(10) } as usize;
        let positions: Vec<[ObjCoord; 3]> = (0..n)
            .map(|_| [obj(e, tame), obj(e, tame), obj(e, tame)])
            .collect();
        let n_normals = match e.below(8) {
            0 => 0,
            1 => n.saturating_sub(1),
            _ => n,
        };
        let normals = (0..n_normals)
            .map(|_| [unit(e), unit(e), unit(e)])
            .collect();
        let index_range = n as u64 + e.one_in(10) as u64; // one past the end now and then
        let triangles = (0..if tame { 1 + e.below(12) } else { e.below(12) })
            .map(|_| {
                let mut t = [0u16; 3];
                for v in t.iter_mut() {
                    *v = e.below(index_range.max(1)) as u16;
                }
                if e.one_in(16) {
                    t[1] = t[0]; // a repeated index
                }
                t
            })
            .collect();
        let transform = if tame && e.one_in(2) {
            // Scale within +-2 (mirrors too), a small translation.
            let s = |e: &mut dyn FnMut() -> u64| Coord::from_bits((e() as i32) >> 14);
            let mut w = || e.bits();
            Transform {
                scale: [s(&mut w), s(&mut w), s(&mut w)],
                rotate: [Angle(w() as u32), Angle(w() as u32), Angle(w() as u32)],
                translate: [s(&mut w) / 4, s(&mut w) / 4, s(&mut w) / 4],
            }
        } else if e.one_in(3) {
            Transform {
                rotate: [angle(e), angle(e), angle(e)],
                ..Transform::IDENTITY
            }
        } else {
            Transform {
                scale: coord3(e),
                rotate: [angle(e), angle(e), angle(e)],
                translate: coord3(e),
            }
        };
        let format = [
            Format::Rgb565Be,
            Format::Rgb565Le,
            Format::Rgb888,
            Format::Gray8,
        ][e.below(4) as usize];
        let gamma = match e.below(8) {
            0 => Gamma::from_bits(e.bits() as u32),
            1 => Gamma::ZERO,
            _ => Gamma::from_num(2.2),
        };
        let depth = match e.below(3) {
            0 => None,
            // Another size now and then (small: a huge buffer would only cost time).
            1 if e.one_in(8) => Some((e.below(48) as u16, e.below(48) as u16)),
            _ => Some(size),
        };
        Case {
            size,
            camera,
            lights,
            ambient: ratio(e),
            depth_range: {
                let (a, b) = (coord(e), coord(e));
                // Reversed now and then (refused), in order otherwise.
                if e.one_in(16) {
                    [a, b]
                } else {
                    [a.min(b), a.max(b)]
                }
            },
            material,
            positions,
            normals,
            triangles,
            transform,
            two_sided: e.one_in(2),
            shading: [
                Shading::Faceted,
                Shading::Warnock,
                Shading::Gouraud,
                Shading::Phong,
            ][e.below(4) as usize],
            exact: e.one_in(2),
            format,
            gamma,
            matching_tables: !e.one_in(32),
            depth,
        }
    }
}

/// How a case ended.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// `Frame::new` refused the settings.
    Setup(SetupError),
    /// `DepthBuffer::new` refused the buffer.
    DepthBuffer,
    /// `Canvas::new` refused the tables.
    Canvas(DrawError),
    /// `Canvas::draw` refused the object.
    Draw(DrawError),
    /// A picture: a hash of every pixel written (position and value) and the draw's stats.
    Picture {
        /// FNV-1a over (x, y, codes) of each pixel in write order.
        hash: u64,
        /// The draw's counters.
        stats: Stats,
    },
}

/// The variant's name alone (`IndexOutOfRange`, not its triangle).
fn variant(e: &impl core::fmt::Debug) -> String {
    let s = format!("{e:?}");
    s.split([' ', '(']).next().unwrap_or_default().to_string()
}

impl Outcome {
    /// The outcome's kind, for a run's summary: `picture` (with or without one-colour or
    /// plain-loop pieces), `empty picture` or the error.
    pub fn label(&self) -> String {
        match self {
            // (Split by whether the loop choice filled a piece in one colour or shaded one in
            // the plain loop, so that a run shows how often `check` compared those with the
            // full loops.)
            Outcome::Picture { stats, .. } if stats.pixels > 0 && stats.plain > 0 => {
                if stats.solid > 0 {
                    "picture, with one-colour and plain-loop pieces".into()
                } else {
                    "picture, with plain-loop pieces".into()
                }
            }
            Outcome::Picture { stats, .. } if stats.pixels > 0 && stats.solid > 0 => {
                "picture, with one-colour pieces".into()
            }
            Outcome::Picture { stats, .. } if stats.pixels > 0 => "picture".into(),
            Outcome::Picture { .. } => "empty picture".into(),
            Outcome::Setup(e) => format!("Frame::new: {}", variant(e)),
            Outcome::DepthBuffer => "DepthBuffer::new: BufferTooSmall".into(),
            Outcome::Canvas(e) => format!("Canvas::new: {}", variant(e)),
            Outcome::Draw(e) => format!("draw: {}", variant(e)),
        }
    }
}

/// A target that panics on a write outside it and hashes what is written.
struct Strict<F> {
    w: u16,
    h: u16,
    hash: u64,
    _f: core::marker::PhantomData<F>,
}

impl<F: PixelFormat> SpanTarget<F> for Strict<F> {
    type Error = core::convert::Infallible;
    fn size(&self) -> (u16, u16) {
        (self.w, self.h)
    }
    fn fill_span<S: FnMut() -> F::Raw>(
        &mut self,
        x: u16,
        y: u16,
        len: u16,
        mut shade: S,
    ) -> Result<(), Self::Error> {
        assert!(
            y < self.h && x as u32 + len as u32 <= self.w as u32,
            "span at ({x}, {y}) of {len} px outside a {} x {} target",
            self.w,
            self.h
        );
        for i in 0..len {
            let c = F::unpack(shade());
            for b in [
                (x + i) as u8,
                ((x + i) >> 8) as u8,
                y as u8,
                (y >> 8) as u8,
                c[0],
                c[1],
                c[2],
            ] {
                self.hash = (self.hash ^ b as u64).wrapping_mul(0x100_0000_01b3);
            }
        }
        Ok(())
    }
}

/// The compensation tables of every code depth, for one gamma.
struct Tables {
    c5: Compensation,
    c6: Compensation,
    c8: Compensation,
}

impl Tables {
    fn new(gamma: Gamma) -> Tables {
        Tables {
            c5: Compensation::new(gamma, 31),
            c6: Compensation::new(gamma, 63),
            c8: Compensation::new(gamma, 255),
        }
    }
}

impl Case {
    /// The case's frame settings.
    fn settings(&self) -> FrameSettings<'_> {
        FrameSettings {
            width: self.size.0,
            height: self.size.1,
            camera: self.camera,
            lights: &self.lights,
            ambient: self.ambient,
            depth_range: self.depth_range,
        }
    }

    /// The case's material (its power table built here).
    fn material(&self) -> Material {
        let (color, specular, exponent, reflectance) = self.material;
        Material::new(color, specular, exponent, reflectance)
    }

    /// The case's object, with `material`.
    fn object<'a>(&'a self, material: &'a Material) -> Object<'a> {
        Object {
            mesh: Mesh {
                positions: &self.positions,
                normals: &self.normals,
                triangles: &self.triangles,
            },
            transform: self.transform,
            material,
            two_sided: self.two_sided,
        }
    }
}

fn draw<F: PixelFormat>(
    case: &Case,
    frame: &Frame,
    object: &Object<'_>,
    t: &Tables,
    cache: Option<usize>,
    choose: bool,
    variants: VariantChoice,
) -> Outcome {
    let fits = case.matching_tables;
    let codes = match (F::CHANNELS, F::MAX_CODES[0]) {
        (3, 31) if fits => Compensations::rgb565(&t.c5, &t.c6),
        (3, 31) => Compensations::uniform(&t.c8),
        _ if fits => Compensations::uniform(&t.c8),
        _ => Compensations::uniform(&t.c5),
    };
    let (w, h) = case.size;
    let mut zbuf;
    let depth = match case.depth {
        None => None,
        Some((dw, dh)) => {
            zbuf = vec![0u16; dw as usize * dh as usize];
            match DepthBuffer::new(&mut zbuf, dw, dh) {
                Ok(d) => Some(d),
                Err(_) => return Outcome::DepthBuffer,
            }
        }
    };
    let target = Strict::<F> {
        w,
        h,
        hash: 0xcbf2_9ce4_8422_2325,
        _f: core::marker::PhantomData,
    };
    let mut vertices = vec![ViewVertex::EMPTY; cache.unwrap_or(0)];
    // With a cache, the plain loop's colour table and a clip scratch too (`check` compares
    // the pictures with and without all three).
    let mut table = phong::DiffuseTable::<F>::new();
    let mut scratch = phong::Scratch::EMPTY;
    let canvas = match Canvas::new(target, codes, depth) {
        Ok(c) => c.loop_choice(choose),
        Err(err) => return Outcome::Canvas(err),
    };
    match cache {
        Some(_) => draw_case(
            canvas
                .with_vertex_cache(&mut vertices)
                .with_diffuse_table(&mut table)
                .with_scratch(&mut scratch),
            case,
            frame,
            object,
            variants,
        ),
        None => draw_case(canvas, case, frame, object, variants),
    }
}

/// Draws `case` on `canvas` with the loops `variants` names, and what came of it.
fn draw_case<'a, F: PixelFormat, W: Workspace<'a>>(
    mut canvas: Canvas<'a, F, Strict<F>, W>,
    case: &Case,
    frame: &Frame,
    object: &Object<'_>,
    variants: VariantChoice,
) -> Outcome {
    use VariantChoice::{Lean as Narrow, OneLight as One, Only, Runtime};
    let drawn = match (case.exact, variants) {
        (true, One) => canvas.draw::<Exact>(frame, object, OneLight(case.shading)),
        (false, One) => canvas.draw::<Fast>(frame, object, OneLight(case.shading)),
        (true, Runtime) => canvas.draw::<Exact>(frame, object, case.shading),
        (false, Runtime) => canvas.draw::<Fast>(frame, object, case.shading),
        (true, Only) => draw_only::<Exact, F, _, _>(&mut canvas, frame, object, case.shading),
        (false, Only) => draw_only::<Fast, F, _, _>(&mut canvas, frame, object, case.shading),
        (true, Narrow) => canvas.draw::<Exact>(frame, object, Lean),
        (false, Narrow) => canvas.draw::<Fast>(frame, object, Lean),
    };
    match drawn {
        Ok(()) => Outcome::Picture {
            hash: canvas.target.hash,
            stats: canvas.stats,
        },
        Err(err) => Outcome::Draw(err),
    }
}

/// `canvas.draw` with the model's loops alone ([`phong::only`]).
fn draw_only<'a, Ti: phong::Tier, F: PixelFormat, T: phong::SpanTarget<F>, W: Workspace<'a>>(
    canvas: &mut Canvas<'a, F, T, W>,
    frame: &Frame,
    object: &Object<'_>,
    shading: Shading,
) -> Result<(), DrawError<T::Error>> {
    use phong::only;
    match shading {
        Shading::Faceted => canvas.draw::<Ti>(frame, object, only::Faceted),
        Shading::Warnock => canvas.draw::<Ti>(frame, object, only::Warnock),
        Shading::Gouraud => canvas.draw::<Ti>(frame, object, only::Gouraud),
        Shading::Phong => canvas.draw::<Ti>(frame, object, only::Phong),
    }
}

/// How [`picture`] draws a case.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layout {
    /// The whole frame into one framebuffer.
    Whole,
    /// Bands of `rows` lines ([`phong::Bands`]); `memory` 0: no vertex memory, 1: a vertex
    /// cache and a clip scratch, 2: a row index.
    Bands {
        /// Band height.
        rows: u16,
        /// Vertex memory.
        memory: u8,
    },
}

fn picture_as<F: PixelFormat>(
    case: &Case,
    frame: &Frame,
    object: &Object<'_>,
    codes: Compensations<'_>,
    layout: Layout,
) -> Result<Vec<u8>, String> {
    let (w, h) = case.size;
    let depth = case.depth.is_some();
    let err = |e: &dyn core::fmt::Debug| format!("{e:?}");
    let shading = case.shading;
    let n = object.mesh.positions.len();
    match layout {
        Layout::Whole => {
            let mut px = vec![0u8; Framebuffer::<F>::bytes(w, h)];
            let mut z = vec![0u16; if depth { w as usize * h as usize } else { 0 }];
            let fb = Framebuffer::<F>::new(&mut px, w, h).map_err(|e| err(&e))?;
            let d = if depth {
                Some(DepthBuffer::new(&mut z, w, h).map_err(|e| err(&e))?)
            } else {
                None
            };
            let mut c = Canvas::new(fb, codes, d).map_err(|e| err(&e))?;
            let r = if case.exact {
                c.draw::<Exact>(frame, object, shading)
            } else {
                c.draw::<Fast>(frame, object, shading)
            };
            r.map_err(|e| err(&e))?;
            Ok(c.target.as_bytes().to_vec())
        }
        Layout::Bands { rows, memory } => {
            let mut px = vec![0u8; Framebuffer::<F>::bytes(w, rows)];
            let mut z = vec![0u16; w as usize * rows as usize];
            let mut v = vec![ViewVertex::EMPTY; n];
            let tris = object.mesh.triangles.len();
            let mut ix = vec![0u16; Bands::<F>::row_index_len(n, tris)];
            let mut scratch = phong::Scratch::EMPTY;
            let mut b = Bands::<F>::new(codes, rows, &mut px);
            if depth {
                b = b.with_depth(&mut z);
            }
            let objects = [*object];
            let mut out = Vec::new();
            let r = match memory {
                1 => draw_bands(
                    b.with_vertex_cache(&mut v).with_scratch(&mut scratch),
                    case,
                    frame,
                    &objects,
                    shading,
                    &mut out,
                ),
                2 => draw_bands(
                    b.with_row_index(&mut ix),
                    case,
                    frame,
                    &objects,
                    shading,
                    &mut out,
                ),
                _ => draw_bands(b, case, frame, &objects, shading, &mut out),
            };
            r.map_err(|e| err(&e))?;
            Ok(out)
        }
    }
}

/// Draws `objects` in `bands`, the bands' pixels appended to `out` in order.
fn draw_bands<'a, F: PixelFormat, W: Workspace<'a>>(
    mut bands: Bands<'a, F, W>,
    case: &Case,
    frame: &Frame,
    objects: &[Object<'_>],
    shading: Shading,
    out: &mut Vec<u8>,
) -> Result<Stats, phong::BandsError<()>> {
    let mut send = |band: phong::Band<'_>| {
        out.extend_from_slice(band.pixels);
        Ok::<(), ()>(())
    };
    if case.exact {
        bands.draw::<Exact, ()>(frame, objects, shading, &mut send)
    } else {
        bands.draw::<Fast, ()>(frame, objects, shading, &mut send)
    }
}

/// The picture of `case` in the format's bytes, drawn as `layout` says (a depth buffer of
/// the frame's size when the case has one), or the error.
pub fn picture(case: &Case, layout: Layout) -> Result<Vec<u8>, String> {
    let frame = Frame::new(&case.settings()).map_err(|e| format!("{e:?}"))?;
    let material = case.material();
    let object = case.object(&material);
    let t = Tables::new(case.gamma);
    let (c565, c8) = (
        Compensations::rgb565(&t.c5, &t.c6),
        Compensations::uniform(&t.c8),
    );
    match case.format {
        Format::Rgb565Be => picture_as::<Rgb565Be>(case, &frame, &object, c565, layout),
        Format::Rgb565Le => picture_as::<Rgb565Le>(case, &frame, &object, c565, layout),
        Format::Rgb888 => picture_as::<Rgb888>(case, &frame, &object, c8, layout),
        Format::Gray8 => picture_as::<Gray8>(case, &frame, &object, c8, layout),
    }
}

/// Draws `case` once, with a vertex cache of `cache` entries or none, with the per-piece
/// loop choice on ([`Canvas::loop_choice`]).
pub fn outcome(case: &Case, cache: Option<usize>) -> Outcome {
    outcome_with(case, cache, true, VariantChoice::Runtime)
}

/// [`outcome`] with the loop choice on or off, and with every loop built
/// ([`phong::Shading`]), only the model's ([`phong::only`]) or [`Lean`]'s.
pub fn outcome_with(
    case: &Case,
    cache: Option<usize>,
    choose: bool,
    variants: VariantChoice,
) -> Outcome {
    let frame = match Frame::new(&case.settings()) {
        Ok(f) => f,
        Err(err) => return Outcome::Setup(err),
    };
    let material = case.material();
    let object = case.object(&material);
    let tables = Tables::new(case.gamma);
    match case.format {
        Format::Rgb565Be => {
            draw::<Rgb565Be>(case, &frame, &object, &tables, cache, choose, variants)
        }
        Format::Rgb565Le => {
            draw::<Rgb565Le>(case, &frame, &object, &tables, cache, choose, variants)
        }
        Format::Rgb888 => draw::<Rgb888>(case, &frame, &object, &tables, cache, choose, variants),
        Format::Gray8 => draw::<Gray8>(case, &frame, &object, &tables, cache, choose, variants),
    }
}

/// `o` with its counters of plain pieces zeroed (a draw without the plain loop runs them in
/// the full loop: the same picture).
fn without_plain(o: &Outcome) -> Outcome {
    match o {
        Outcome::Picture { hash, stats } => Outcome::Picture {
            hash: *hash,
            stats: Stats { plain: 0, ..*stats },
        },
        o => o.clone(),
    }
}

/// What [`Lean`] does not build that a Phong `case` needs, predicted from its inputs (the
/// order `phong::Built::missing` tests them in), or `None`.
fn lean_refuses(case: &Case) -> Option<phong::Unbuilt> {
    use phong::Unbuilt;
    let (_, specular, _, reflectance) = case.material;
    if matches!(case.camera.projection, Projection::Perspective { .. }) {
        Some(Unbuilt::Perspective)
    } else if case.lights.len() != 1 {
        Some(Unbuilt::LightCount)
    } else if reflectance == Reflectance::Fresnel {
        Some(Unbuilt::Fresnel)
    } else if specular.to_bits() == 0 {
        Some(Unbuilt::NoSpecular)
    } else {
        None
    }
}

/// Draws `case` four times without a vertex cache, the second time with the loop choice
/// off, the third with the model's loops alone ([`phong::only`]), the fourth with the loops
/// for one light ([`OneLight`]); a Phong case a fifth time with [`Lean`]'s; once with a cache (and, when it has vertices, once with a cache one
/// entry short): the outcome, or why the draws disagreed.
pub fn check(case: &Case) -> Result<Outcome, String> {
    let a = outcome(case, None);
    let only = outcome_with(case, None, true, VariantChoice::Only);
    if only != a {
        return Err(format!(
            "the draw with the model's loops alone differs: {a:?} then {only:?}\n{case:?}"
        ));
    }
    // Where the inputs need a loop a narrower build does not have, it refuses the draw, but
    // only once nothing was refused before the variants are checked.
    let before = matches!(
        a,
        Outcome::Setup(_)
            | Outcome::DepthBuffer
            | Outcome::Canvas(_)
            | Outcome::Draw(DrawError::IndexOutOfRange { .. } | DrawError::MissingNormals)
    );
    // The loops for one light: the same outcome for one light (with a perspective camera
    // its shaders are other instances, of one light's steppers), else the refusal.
    let one = outcome_with(case, None, true, VariantChoice::OneLight);
    let want = match case.lights.len() {
        1 => a.clone(),
        _ if before => a.clone(),
        _ => Outcome::Draw(DrawError::NotBuilt(phong::Unbuilt::LightCount)),
    };
    if one != want {
        return Err(format!(
            "the draw with the loops for one light gave {one:?}, not {want:?}\n{case:?}"
        ));
    }
    if case.shading == Shading::Phong {
        // The same outcome, or the predicted refusal.
        let lean = outcome_with(case, None, true, VariantChoice::Lean);
        let want = match lean_refuses(case) {
            Some(why) if !before => Outcome::Draw(DrawError::NotBuilt(why)),
            _ => a.clone(),
        };
        // Lean builds no clipper, whose need depends on the geometry: the draw stops at the
        // first triangle that needs it. It may (and then must) do so only where the full
        // draw clipped a triangle or culled one off screen (the clipper's discards count
        // there), or failed in its target, which may come first or after.
        let clipped = |o: &Outcome| match o {
            Outcome::Picture { stats, .. } => stats.clipped > 0,
            _ => false,
        };
        let may_clip = match &want {
            Outcome::Picture { stats, .. } => stats.clipped + stats.culled_offscreen > 0,
            o => matches!(o, Outcome::Draw(DrawError::Target(_))),
        };
        let refused_clip = lean == Outcome::Draw(DrawError::NotBuilt(phong::Unbuilt::Clipping));
        let agrees = if refused_clip {
            may_clip
        } else {
            // (Lean has no plain loop without a diffuse table, and this draw has none: its
            // plain pieces run the full loop, the same pixels.)
            without_plain(&lean) == without_plain(&want) && !clipped(&want)
        };
        if !agrees {
            return Err(format!(
                "the draw with the lean build gave {lean:?}, not {want:?}\n{case:?}"
            ));
        }
    }
    let b = outcome_with(case, None, false, VariantChoice::Runtime);
    // The same picture and counters, but for the pieces the loop choice filled in one colour
    // or shaded in the plain loop.
    let unchosen = |o: &Outcome| match o {
        Outcome::Picture { hash, stats } => Outcome::Picture {
            hash: *hash,
            stats: Stats {
                solid: 0,
                plain: 0,
                ..*stats
            },
        },
        o => o.clone(),
    };
    if unchosen(&a) != b {
        return Err(format!(
            "the draws with the loop choice on and off differ: {a:?} then {b:?}\n{case:?}"
        ));
    }
    let n = case.positions.len();
    let cached = outcome(case, Some(n));
    let same = match (&a, &cached) {
        (
            Outcome::Picture {
                hash: h1,
                stats: s1,
            },
            Outcome::Picture {
                hash: h2,
                stats: s2,
            },
        ) => {
            // (The cached draw has the plain loop's table, too: the same counters.)
            h1 == h2 && Stats { vertices: 0, ..*s1 } == Stats { vertices: 0, ..*s2 }
        }
        (x, y) => x == y,
    };
    if !same {
        return Err(format!(
            "the vertex cache (with the diffuse table and the clip scratch) changed the draw: \
             {a:?} then {cached:?}\n{case:?}"
        ));
    }
    if n > 0 {
        if let Outcome::Picture { .. } = a {
            let short = outcome(case, Some(n - 1));
            if short != Outcome::Draw(DrawError::VertexCacheTooSmall { needed: n }) {
                return Err(format!("a short vertex cache gave {short:?}\n{case:?}"));
            }
        }
    }
    if let Outcome::Picture { .. } = a {
        if case.matching_tables {
            // The same picture drawn in bands, of a height and with vertex memory that vary
            // from case to case.
            let h = case.size.1;
            let k = case.positions.len() + 3 * case.triangles.len() + h as usize;
            let layout = Layout::Bands {
                rows: 1 + (k as u16 % h.max(1)),
                memory: (k % 3) as u8,
            };
            let whole = picture(case, Layout::Whole);
            let banded = picture(case, layout);
            if whole != banded {
                return Err(format!(
                    "bands ({layout:?}) changed the picture: {:?} vs {:?}\n{case:?}",
                    whole.as_ref().map(|p| p.len()),
                    banded.as_ref().map(|p| p.len())
                ));
            }
        }
    }
    if let Outcome::Picture { stats, .. } = &a {
        let area = case.size.0 as u64 * case.size.1 as u64;
        // Without a depth buffer each drawn triangle writes each pixel at most once.
        if stats.pixels as u64 > area * stats.drawn.max(1) as u64 {
            return Err(format!(
                "{} pixels written for {} drawn triangles\n{case:?}",
                stats.pixels, stats.drawn
            ));
        }
    }
    Ok(a)
}

/// Case `seed` of the seeded stream.
pub fn run(seed: u64) -> Result<Outcome, String> {
    check(&Case::generate(&mut Rng::new(seed)))
}
