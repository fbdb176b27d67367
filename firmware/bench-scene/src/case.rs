//! The benchmark cases and the one function that renders, times and checksums any of them.

use crate::scene::{settings, Scene, COMP5, COMP6, COMP8, LIGHT};
use crate::{float, fnv1a};
use core::fmt;
use phong::{
    Canvas, Compensations, Exact, Fast, Frame, Framebuffer, Gray8, Material, Object, PixelFormat,
    Rgb565Be, Rgb888, Shading, Stats, Tier,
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
/// The formats.
pub const FORMATS: [Format; 3] = [Format::Rgb565, Format::Rgb888, Format::Gray8];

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
}

impl fmt::Display for Case {
    /// `scene=.. model=.. tier=.. format=.. r=..`: the key the host matches on.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "scene={} model={} tier={} format={} r={}",
            self.scene.name(),
            self.model.name(),
            self.tier.name(),
            self.format.name(),
            self.repeats
        )
    }
}

/// Draws per timed region in the span benchmark.
pub const PATCH_REPEATS: u32 = 4;

/// The span benchmark's four frames: stretch 1 and 2, 24 and 12 lines.
pub const PATCHES: [Scene; 4] = [
    Scene::Patch { stretch: 1, lines: 24 },
    Scene::Patch { stretch: 2, lines: 24 },
    Scene::Patch { stretch: 1, lines: 12 },
    Scene::Patch { stretch: 2, lines: 12 },
];

/// Every case, in the order the firmware runs and logs them.
pub fn cases() -> impl Iterator<Item = Case> {
    let grid = |scene: Scene, repeats: u32| {
        MODELS.into_iter().flat_map(move |model| {
            TIERS.into_iter().flat_map(move |tier| {
                FORMATS.into_iter().map(move |format| Case { scene, model, tier, format, repeats })
            })
        })
    };
    let frames = [Scene::Sphere, Scene::Cone].into_iter().flat_map(move |s| grid(s, 1));
    let patches = PATCHES.into_iter().flat_map(move |s| grid(s, PATCH_REPEATS));
    let floats = PATCHES[..2].iter().copied().flat_map(|scene| {
        FORMATS.into_iter().map(move |format| Case {
            scene,
            model: Model::Phong,
            tier: TierSel::F32,
            format,
            repeats: PATCH_REPEATS,
        })
    });
    let setup = [Scene::Offscreen, Scene::Tiny].into_iter().flat_map(|scene| {
        MODELS.into_iter().flat_map(move |model| {
            TIERS.into_iter().map(move |tier| Case { scene, model, tier, format: Format::Rgb565, repeats: 1 })
        })
    });
    frames.chain(patches).chain(floats).chain(setup)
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
            "ticks={} px={} spans={} tris={} drawn={} back={} off={} sum={:08x}",
            self.ticks, s.pixels, s.spans, s.triangles, s.drawn, s.culled_back, s.culled_offscreen, self.checksum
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
/// [`crate::scene::material`]), timing `Frame::new` + `Canvas::new` + the draws with `clock`.
pub fn run(case: &Case, material: &Material, buf: &mut [u8], clock: &mut impl Clock) -> Outcome {
    match (case.format, case.tier) {
        (Format::Rgb565, TierSel::Fast) => render::<Rgb565Be, Fast>(case, material, buf, clock),
        (Format::Rgb565, TierSel::Exact) => render::<Rgb565Be, Exact>(case, material, buf, clock),
        (Format::Rgb565, TierSel::F32) => float::render::<Rgb565Be>(case, material, buf, clock),
        (Format::Rgb888, TierSel::Fast) => render::<Rgb888, Fast>(case, material, buf, clock),
        (Format::Rgb888, TierSel::Exact) => render::<Rgb888, Exact>(case, material, buf, clock),
        (Format::Rgb888, TierSel::F32) => float::render::<Rgb888>(case, material, buf, clock),
        (Format::Gray8, TierSel::Fast) => render::<Gray8, Fast>(case, material, buf, clock),
        (Format::Gray8, TierSel::Exact) => render::<Gray8, Exact>(case, material, buf, clock),
        (Format::Gray8, TierSel::F32) => float::render::<Gray8>(case, material, buf, clock),
    }
}

fn render<F: PixelFormat, Ti: Tier>(case: &Case, material: &Material, buf: &mut [u8], clock: &mut impl Clock) -> Outcome {
    let def = case.scene.def();
    let lights = [LIGHT];
    let settings = settings(&def, &lights);
    let object = Object { mesh: def.mesh, transform: def.transform, material, two_sided: false };
    let mut fb = Framebuffer::<F>::new(buf, def.width, def.height).expect("framebuffer too small");
    fb.clear(F::background([0, 0, 0]));

    let t0 = clock.now();
    let frame = Frame::new(&settings).expect("frame set-up");
    let mut canvas = Canvas::new(fb, codes_for::<F>(), None).expect("canvas");
    for _ in 0..case.repeats {
        canvas.draw::<Ti>(&frame, &object, case.model.shading()).expect("draw");
    }
    let t1 = clock.now();

    Outcome { ticks: t1 - t0, stats: canvas.stats, checksum: fnv1a(canvas.target.as_bytes()) }
}

/// Times `Frame::new` alone, `n` times.
pub fn time_frame_setup(n: u32, clock: &mut impl Clock) -> u64 {
    let def = Scene::Sphere.def();
    let lights = [LIGHT];
    let settings = settings(&def, &lights);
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
