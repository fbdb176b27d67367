//! Every renderer the benchmarks compare, behind one interface: draw a frame (timed), or
//! draw a picture with its coverage (for the error figures, untimed).
//!
//! The core is run as a board runs it: [`phong::Canvas`] over a [`phong::Framebuffer`], no
//! depth buffer (one convex object), the compensation tables built once; a frame is
//! `Frame::new` plus one `draw` per object, without clearing. The alternatives draw the same
//! [`Scene`] into a same-size picture.

use crate::euc_phong::EucRenderer;
use crate::f32_phong::{
    Counts, Encode, Maths, MicroMaths, PowfGamma, Renderer32, Scene32, StdMaths, TableGamma,
};
use phong::trace::{Trace, TriangleTrace};
use phong::{Canvas, Compensation, Compensations, Exact, Fast, Frame, Framebuffer, Tier};
use phong_sim::convert::CoreScene;
use phong_sim::core_render::{shading as core_shading, CoreImage, TierChoice};
use phong_sim::reference::{self, CoreCoverage};
use phong_sim::scene::{PixelFormat, Scene, Shading};

/// micromath or std maths for the f32 variants.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MathsChoice {
    /// std's `sqrt` and `powf`.
    Std,
    /// micromath's `invsqrt` and `powf`.
    Micromath,
}

/// How the f32 variants encode gamma.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum GammaChoice {
    /// `powf(c, 1/gamma)` through the variant's maths.
    Powf,
    /// The core's exact compensation table.
    Table,
}

/// One renderer configuration.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Variant {
    /// The fixed-point core.
    Core {
        /// Shading model.
        shading: Shading,
        /// Accuracy tier (only Phong has two).
        tier: TierChoice,
        /// Pixel format.
        format: PixelFormat,
    },
    /// [`crate::f32_phong`], rgb888.
    F32 {
        /// Square root and power.
        maths: MathsChoice,
        /// Gamma.
        gamma: GammaChoice,
    },
    /// [`crate::euc_phong`], rgb888.
    Euc,
    /// `phong_sim::reference::render`, f64, rgb888.
    Reference,
}

const FORMATS: [PixelFormat; 3] = [PixelFormat::Rgb565, PixelFormat::Rgb888, PixelFormat::Gray8];

/// Every variant, core first (per format: faceted, Warnock, Gouraud, Phong exact, Phong fast).
pub fn all() -> Vec<Variant> {
    let mut v = Vec::new();
    for format in FORMATS {
        for shading in [Shading::Faceted, Shading::Warnock, Shading::Gouraud] {
            v.push(Variant::Core {
                shading,
                tier: TierChoice::Exact,
                format,
            });
        }
        for tier in [TierChoice::Exact, TierChoice::Fast] {
            v.push(Variant::Core {
                shading: Shading::Phong,
                tier,
                format,
            });
        }
    }
    for maths in [MathsChoice::Std, MathsChoice::Micromath] {
        for gamma in [GammaChoice::Powf, GammaChoice::Table] {
            v.push(Variant::F32 { maths, gamma });
        }
    }
    v.push(Variant::Euc);
    v.push(Variant::Reference);
    v
}

fn format_name(f: PixelFormat) -> &'static str {
    match f {
        PixelFormat::Rgb565 => "rgb565",
        PixelFormat::Rgb888 => "rgb888",
        PixelFormat::Gray8 => "gray8",
    }
}

impl Variant {
    /// The core's exact Phong in `format`.
    pub const fn exact(format: PixelFormat) -> Variant {
        Variant::Core {
            shading: Shading::Phong,
            tier: TierChoice::Exact,
            format,
        }
    }
    /// The core's fast Phong in `format`.
    pub const fn fast(format: PixelFormat) -> Variant {
        Variant::Core {
            shading: Shading::Phong,
            tier: TierChoice::Fast,
            format,
        }
    }
    /// The core's Gouraud in `format`.
    pub const fn gouraud(format: PixelFormat) -> Variant {
        Variant::Core {
            shading: Shading::Gouraud,
            tier: TierChoice::Exact,
            format,
        }
    }

    /// The shading model it draws.
    pub fn shading(&self) -> Shading {
        match self {
            Variant::Core { shading, .. } => *shading,
            _ => Shading::Phong,
        }
    }

    /// The pixel format it writes.
    pub fn format(&self) -> PixelFormat {
        match self {
            Variant::Core { format, .. } => *format,
            _ => PixelFormat::Rgb888,
        }
    }

    /// A name for tables and benchmark ids (no spaces: criterion ids use it as a path).
    pub fn name(&self) -> String {
        match self {
            Variant::Core {
                shading: Shading::Phong,
                tier,
                format,
            } => {
                let t = if *tier == TierChoice::Exact {
                    "exact"
                } else {
                    "fast"
                };
                format!("core-phong-{t}-{}", format_name(*format))
            }
            Variant::Core {
                shading, format, ..
            } => {
                format!(
                    "core-{}-{}",
                    phong_sim::builtin::model_name(*shading),
                    format_name(*format)
                )
            }
            Variant::F32 { maths, gamma } => {
                let m = if *maths == MathsChoice::Std {
                    "std"
                } else {
                    "micromath"
                };
                let g = if *gamma == GammaChoice::Powf {
                    "powf"
                } else {
                    "table"
                };
                format!("f32-{m}-gamma-{g}")
            }
            Variant::Euc => "euc-0.5-f32-std".into(),
            Variant::Reference => "f64-reference".into(),
        }
    }

    /// A short label for the plot.
    pub fn label(&self) -> String {
        match self {
            Variant::Core {
                shading: Shading::Phong,
                tier: TierChoice::Exact,
                ..
            } => "core exact".into(),
            Variant::Core {
                shading: Shading::Phong,
                tier: TierChoice::Fast,
                ..
            } => "core fast".into(),
            Variant::Core { shading, .. } => {
                format!("core {}", phong_sim::builtin::model_name(*shading))
            }
            Variant::F32 { maths, gamma } => {
                let m = if *maths == MathsChoice::Std {
                    "f32 std"
                } else {
                    "f32 micromath"
                };
                if *gamma == GammaChoice::Table {
                    format!("{m}+table")
                } else {
                    m.into()
                }
            }
            Variant::Euc => "euc".into(),
            Variant::Reference => "f64 ref".into(),
        }
    }

    /// `base` as this variant draws it (its shading model and pixel format).
    pub fn scene(&self, base: &Scene) -> Scene {
        let mut s = base.clone();
        s.shading = self.shading();
        s.pixel_format = self.format();
        s
    }

    /// A runner of this variant on `base`, or why it cannot draw it.
    pub fn prepare(&self, base: &Scene) -> Result<Box<dyn Runner>, String> {
        let scene = self.scene(base);
        let boxed = |r: Box<dyn Runner>| Ok(r);
        match *self {
            Variant::Core { tier, format, .. } => {
                let core = CoreScene::new(&scene).map_err(|e| e.to_string())?;
                match (format, tier) {
                    (PixelFormat::Rgb565, TierChoice::Exact) => {
                        boxed(CoreRunner::<phong::Rgb565Be, Exact>::new(scene, core))
                    }
                    (PixelFormat::Rgb565, TierChoice::Fast) => {
                        boxed(CoreRunner::<phong::Rgb565Be, Fast>::new(scene, core))
                    }
                    (PixelFormat::Rgb888, TierChoice::Exact) => {
                        boxed(CoreRunner::<phong::Rgb888, Exact>::new(scene, core))
                    }
                    (PixelFormat::Rgb888, TierChoice::Fast) => {
                        boxed(CoreRunner::<phong::Rgb888, Fast>::new(scene, core))
                    }
                    (PixelFormat::Gray8, TierChoice::Exact) => {
                        boxed(CoreRunner::<phong::Gray8, Exact>::new(scene, core))
                    }
                    (PixelFormat::Gray8, TierChoice::Fast) => {
                        boxed(CoreRunner::<phong::Gray8, Fast>::new(scene, core))
                    }
                }
            }
            Variant::F32 { maths, gamma } => {
                let s32 = Scene32::new(&scene)?;
                let g = s32.gamma;
                match (maths, gamma) {
                    (MathsChoice::Std, GammaChoice::Powf) => {
                        boxed(Box::new(Renderer32::<StdMaths, _>::new(
                            s32,
                            PowfGamma::<StdMaths>::new(g),
                        )))
                    }
                    (MathsChoice::Std, GammaChoice::Table) => {
                        boxed(Box::new(Renderer32::<StdMaths, _>::new(
                            s32,
                            TableGamma::new(g),
                        )))
                    }
                    (MathsChoice::Micromath, GammaChoice::Powf) => {
                        boxed(Box::new(Renderer32::<MicroMaths, _>::new(
                            s32,
                            PowfGamma::<MicroMaths>::new(g),
                        )))
                    }
                    (MathsChoice::Micromath, GammaChoice::Table) => {
                        boxed(Box::new(Renderer32::<MicroMaths, _>::new(
                            s32,
                            TableGamma::new(g),
                        )))
                    }
                }
            }
            Variant::Euc => {
                let s32 = Scene32::new(&scene)?;
                // euc reports no triangle count: take the f32 renderer's (same geometry).
                let front = Renderer32::<StdMaths, _>::new(s32.clone(), TableGamma::new(s32.gamma))
                    .render()
                    .triangles;
                boxed(Box::new(EucRenderer::new(s32, front)?))
            }
            Variant::Reference => {
                let front = match Scene32::new(&scene) {
                    Ok(s32) => {
                        Renderer32::<StdMaths, _>::new(s32.clone(), TableGamma::new(s32.gamma))
                            .render()
                            .triangles
                    }
                    Err(_) => 0,
                };
                boxed(Box::new(ReferenceRunner { scene, front }))
            }
        }
    }
}

/// A prepared renderer.
pub trait Runner {
    /// Draws one frame; what a benchmark times.
    fn frame(&mut self) -> Counts;
    /// Draws a picture from a cleared target and returns it with its coverage.
    fn image(&mut self) -> CoreImage;
}

/// Marks the pixels the core writes (the picture pass only; timed frames trace nothing).
struct Covered {
    width: usize,
    owner: Vec<u32>,
}

impl Trace for Covered {
    fn triangle(&mut self, _: &TriangleTrace) {}
    fn pixel(&mut self, x: u16, y: u16) {
        self.owner[y as usize * self.width + x as usize] = 0;
    }
}

struct CoreRunner<F: phong::PixelFormat, Ti: Tier> {
    scene: Scene,
    core: CoreScene,
    c8: Box<Compensation>,
    c5: Box<Compensation>,
    c6: Box<Compensation>,
    bytes: Vec<u8>,
    /// The vertex cache, sized for the largest object (allocated once, outside the timing).
    vertices: Vec<phong::ViewVertex>,
    _f: core::marker::PhantomData<(F, Ti)>,
}

impl<F: phong::PixelFormat + 'static, Ti: Tier + 'static> CoreRunner<F, Ti> {
    fn new(scene: Scene, core: CoreScene) -> Box<Self> {
        let g = core.gamma;
        let bytes = vec![0; Framebuffer::<F>::bytes(core.width, core.height)];
        let largest = core
            .objects
            .iter()
            .map(|o| o.as_object().mesh.positions.len());
        let vertices = vec![phong::ViewVertex::EMPTY; largest.max().unwrap_or(0)];
        Box::new(CoreRunner {
            vertices,
            scene,
            c8: Box::new(Compensation::new(g, 255)),
            c5: Box::new(Compensation::new(g, 31)),
            c6: Box::new(Compensation::new(g, 63)),
            core,
            bytes,
            _f: core::marker::PhantomData,
        })
    }

    fn draw<Tr: Trace>(&mut self, trace: Option<&mut Tr>) -> (Counts, Vec<F::Raw>) {
        let (w, h) = (self.core.width, self.core.height);
        let frame = Frame::new(&self.core.settings()).expect("built-in scenes set up");
        let codes = if F::MAX_CODES[1] == 63 {
            Compensations::rgb565(&self.c5, &self.c6)
        } else {
            Compensations::uniform(&self.c8)
        };
        let fb = Framebuffer::<F>::new(&mut self.bytes, w, h).expect("sized at set-up");
        let mut canvas = Canvas::new(fb, codes, None)
            .expect("tables match the format")
            .with_vertex_cache(&mut self.vertices);
        let shading = core_shading(self.scene.shading);
        let mut trace = trace;
        for o in &self.core.objects {
            let object = o.as_object();
            let r = match trace.as_deref_mut() {
                Some(t) => canvas.draw_traced::<Ti, Tr>(&frame, &object, shading, t),
                None => canvas.draw::<Ti>(&frame, &object, shading),
            };
            r.expect("built-in scenes draw");
        }
        let counts = Counts {
            pixels: canvas.stats.pixels,
            triangles: canvas.stats.drawn,
        };
        let raws = if trace.is_some() {
            (0..h)
                .flat_map(|y| (0..w).map(move |x| (x, y)))
                .map(|(x, y)| canvas.target.pixel(x, y).unwrap_or_default())
                .collect()
        } else {
            Vec::new()
        };
        (counts, raws)
    }
}

impl<F: phong::PixelFormat + 'static, Ti: Tier + 'static> Runner for CoreRunner<F, Ti> {
    fn frame(&mut self) -> Counts {
        self.draw::<Covered>(None).0
    }

    fn image(&mut self) -> CoreImage {
        let (w, h) = (self.core.width as usize, self.core.height as usize);
        self.bytes.fill(0);
        let mut cov = Covered {
            width: w,
            owner: vec![u32::MAX; w * h],
        };
        let (counts, raws) = self.draw(Some(&mut cov));
        CoreImage {
            width: w as u32,
            height: h as u32,
            format: self.scene.pixel_format,
            codes: raws.into_iter().map(F::unpack).collect(),
            coverage: CoreCoverage {
                triangles: Vec::new(),
                owner: cov.owner,
            },
            stats: phong::Stats {
                pixels: counts.pixels,
                drawn: counts.triangles,
                ..Default::default()
            },
            out_of_bounds: 0,
        }
    }
}

/// An rgba8 picture (alpha 255 = covered) as a [`CoreImage`] for `phong_sim::check::compare`.
fn rgba_image(width: usize, height: usize, px: &[[u8; 4]], counts: Counts) -> CoreImage {
    CoreImage {
        width: width as u32,
        height: height as u32,
        format: PixelFormat::Rgb888,
        codes: px.iter().map(|p| [p[0], p[1], p[2]]).collect(),
        coverage: CoreCoverage {
            triangles: Vec::new(),
            owner: px
                .iter()
                .map(|p| if p[3] == 255 { 0 } else { u32::MAX })
                .collect(),
        },
        stats: phong::Stats {
            pixels: counts.pixels,
            drawn: counts.triangles,
            ..Default::default()
        },
        out_of_bounds: 0,
    }
}

impl<M: Maths, E: Encode> Runner for Renderer32<M, E> {
    fn frame(&mut self) -> Counts {
        self.render()
    }
    fn image(&mut self) -> CoreImage {
        self.image.fill([0; 4]);
        let counts = self.render();
        let (w, h) = (self.scene().width, self.scene().height);
        rgba_image(w, h, &self.image, counts)
    }
}

impl Runner for EucRenderer {
    fn frame(&mut self) -> Counts {
        self.render()
    }
    fn image(&mut self) -> CoreImage {
        use euc::Target;
        self.image.clear([0; 4]);
        let counts = self.render();
        let [w, h] = self.image.size();
        rgba_image(w, h, self.image.as_ref(), counts)
    }
}

struct ReferenceRunner {
    scene: Scene,
    front: u32,
}

impl Runner for ReferenceRunner {
    fn frame(&mut self) -> Counts {
        let img = reference::render(&self.scene);
        Counts {
            pixels: img.covered.iter().filter(|&&c| c).count() as u32,
            triangles: self.front,
        }
    }
    fn image(&mut self) -> CoreImage {
        let img = reference::render(&self.scene);
        let pixels = img.covered.iter().filter(|&&c| c).count() as u32;
        CoreImage {
            width: img.width,
            height: img.height,
            format: img.format,
            codes: img.codes,
            coverage: CoreCoverage {
                triangles: Vec::new(),
                owner: img
                    .covered
                    .iter()
                    .map(|&c| if c { 0 } else { u32::MAX })
                    .collect(),
            },
            stats: phong::Stats {
                pixels,
                drawn: self.front,
                ..Default::default()
            },
            out_of_bounds: 0,
        }
    }
}

/// The scenes the benchmarks run: the demo sphere (240 x 240, large spans), the 12-sided cone
/// (96 x 96, the budgets' scene), and a dense sphere whose triangles cover a few pixels each
/// (per-triangle cost).
pub fn scenes() -> Vec<(&'static str, Scene)> {
    use phong_sim::builtin;
    let mut v = vec![("demo-sphere-240", builtin::demo(Shading::Phong))];
    let cone = builtin::scenes()
        .into_iter()
        .find(|(n, _)| *n == "cone-12")
        .map(|(_, s)| s);
    v.push((
        "cone-12-96",
        cone.expect("the budgets' cone is a built-in scene"),
    ));
    let mut dense = builtin::demo(Shading::Phong);
    dense.width = 96;
    dense.height = 96;
    dense.objects[0].mesh = phong_sim::scene::primitives::sphere(64, 32);
    v.push(("dense-sphere-96", dense));
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::measure::errors;
    use phong_sim::check::compare;

    fn cone() -> Scene {
        scenes()
            .into_iter()
            .find(|(n, _)| n.starts_with("cone"))
            .map(|(_, s)| s)
            .expect("cone scene")
    }

    /// The benchmarks' own core draw (no depth buffer, no tracing when timed) makes the same
    /// picture as the simulator's traced, depth-tested one.
    #[test]
    fn core_runner_draws_what_the_simulator_draws() {
        let base = cone();
        for v in all()
            .into_iter()
            .filter(|v| matches!(v, Variant::Core { .. }))
        {
            let Variant::Core { tier, .. } = v else {
                unreachable!()
            };
            let s = v.scene(&base);
            let ours = v.prepare(&base).expect("prepares").image();
            let sim =
                phong_sim::core_render::render(&s, &CoreScene::new(&s).expect("converts"), tier)
                    .expect("renders");
            assert_eq!(ours.codes, sim.codes, "{}", v.name());
            let covered = |o: &[u32]| o.iter().map(|&i| i != u32::MAX).collect::<Vec<_>>();
            assert_eq!(
                covered(&ours.coverage.owner),
                covered(&sim.coverage.owner),
                "{}",
                v.name()
            );
        }
    }

    /// The f32 renderers with std maths draw the reference's picture, to 1 LSB, on nearly
    /// the same pixels (they differ on edges only).
    #[test]
    fn f32_std_and_euc_match_the_reference() {
        let base = cone();
        let reference = reference::render(&base);
        let covered = reference.covered.iter().filter(|&&c| c).count();
        let std = [
            Variant::F32 {
                maths: MathsChoice::Std,
                gamma: GammaChoice::Powf,
            },
            Variant::F32 {
                maths: MathsChoice::Std,
                gamma: GammaChoice::Table,
            },
            Variant::Euc,
        ];
        for v in std {
            let img = v.prepare(&base).expect("prepares").image();
            let e = errors(&img, &reference);
            assert!(e.max <= 1, "{}: worst {} LSB", v.name(), e.max);
            let mismatch = compare(&img, &reference).coverage_mismatch;
            assert!(
                mismatch * 50 < covered,
                "{}: {mismatch} of {covered} pixels differ in coverage",
                v.name()
            );
        }
    }
}
