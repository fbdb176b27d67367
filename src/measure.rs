//! Timing and error figures, every variant of a scene in the same run.
//!
//! Timing interleaves the variants: each round times one batch of every variant in turn, so
//! a change of clock speed during the run moves all of them alike and the ratios hold. A
//! variant's figure is its fastest batch: on a shared machine interference (another process
//! on the sibling hyperthread, evicted caches) only ever slows a batch, and the median of
//! 11 rounds still moved single entries by 20-50% between runs under a load of 6 on 2
//! cores. Time is the thread's CPU time (`CLOCK_THREAD_CPUTIME_ID`), not wall time, which
//! also counts the time other processes hold the core (2x off for some figures in a loaded
//! run).
//!
//! Errors compare each variant's picture with the f64 reference
//! (`phong_sim::reference::render`, its own geometry and coverage) over the pixels covered in
//! both, with `phong_sim::check::compare`.

use crate::f32_phong::Counts;
use crate::variants::{Runner, Variant};
use cpu_time::ThreadTime;
use phong_sim::check::compare;
use phong_sim::convert::CoreScene;
use phong_sim::core_render::{self, CoreImage};
use phong_sim::reference::{self, RefImage};
use phong_sim::scene::{PixelFormat, Scene, Shading};
use std::collections::HashMap;
use std::hint::black_box;
use std::time::Duration;

/// Error figures of one picture, worst channel, in the pixel format's own LSB.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Errors {
    /// Worst absolute error.
    pub max: u32,
    /// 99.9th percentile of the absolute error.
    pub p999: u32,
    /// Mean absolute error.
    pub mean: f64,
    /// Fraction of pixels whose code is the reference's.
    pub exact: f64,
    /// Pixels compared (covered in both pictures).
    pub compared: usize,
}

/// [`Errors`] of `img` against `reference`.
pub fn errors(img: &CoreImage, reference: &RefImage) -> Errors {
    let r = compare(img, reference);
    Errors {
        max: r.max_error.iter().copied().max().unwrap_or(0),
        p999: r.p999_error.iter().copied().max().unwrap_or(0),
        mean: r.mean_error.iter().copied().fold(0.0, f64::max),
        exact: r.exact_fraction.iter().copied().fold(1.0, f64::min),
        compared: r.compared,
    }
}

/// One variant's figures on one scene.
#[derive(Clone, Debug)]
pub struct Entry {
    /// The variant.
    pub variant: Variant,
    /// What one frame drew.
    pub counts: Counts,
    /// Time of one frame (the fastest batch's mean), ns.
    pub ns_frame: f64,
    /// Against the f64 reference of the same model and format.
    pub err: Errors,
    /// Against the f64 reference's Phong picture in the same format (for the other models:
    /// what choosing a cheaper model costs).
    pub vs_phong: Errors,
    /// The core only: against f64 shading on the core's own snapped geometry and coverage
    /// (`reference::render_on`, what the error budgets assert), so only the shading
    /// arithmetic differs.
    pub snapped: Option<Errors>,
}

impl Entry {
    /// Frame time per shaded pixel, ns.
    pub fn ns_pixel(&self) -> f64 {
        self.ns_frame / self.counts.pixels.max(1) as f64
    }
    /// Frame time per drawn triangle, ns.
    pub fn ns_triangle(&self) -> f64 {
        self.ns_frame / self.counts.triangles.max(1) as f64
    }
}

/// Every variant's figures on one scene.
#[derive(Clone, Debug)]
pub struct SceneResult {
    /// Scene name.
    pub name: String,
    /// Image size.
    pub size: (u32, u32),
    /// Per variant, in the order asked.
    pub entries: Vec<Entry>,
}

impl SceneResult {
    /// The entry of `v`, if it was measured.
    pub fn get(&self, v: Variant) -> Option<&Entry> {
        self.entries.iter().find(|e| e.variant == v)
    }
}

/// Fastest ns per frame of each runner over `rounds` rounds of one batch each, interleaved,
/// each batch about `budget / rounds` long (so about `budget` per runner in all).
pub fn time(runners: &mut [Box<dyn Runner>], budget: Duration, rounds: usize) -> Vec<f64> {
    let rounds = rounds.max(1);
    let per_batch = budget.as_secs_f64() / rounds as f64;
    // Warm up (caches, lazily built tables) and size the batches.
    let iters: Vec<u32> = runners
        .iter_mut()
        .map(|r| {
            black_box(r.frame());
            let t = ThreadTime::now();
            black_box(r.frame());
            let one = t.elapsed().as_secs_f64().max(1e-9);
            (per_batch / one).clamp(1.0, 1e6) as u32
        })
        .collect();
    let mut samples = vec![Vec::with_capacity(rounds); runners.len()];
    for _ in 0..rounds {
        for (i, r) in runners.iter_mut().enumerate() {
            let t = ThreadTime::now();
            for _ in 0..iters[i] {
                black_box(r.frame());
            }
            samples[i].push(t.elapsed().as_secs_f64() * 1e9 / iters[i] as f64);
        }
    }
    samples
        .into_iter()
        .map(|s| s.into_iter().fold(f64::INFINITY, f64::min))
        .collect()
}

/// Times and checks `variants` on `scene` (variants that cannot draw it are left out, with
/// the reason on stderr). `budget` is the timing time per variant.
pub fn measure_scene(
    name: &str,
    scene: &Scene,
    variants: &[Variant],
    budget: Duration,
    rounds: usize,
) -> SceneResult {
    let mut kept = Vec::new();
    let mut runners = Vec::new();
    for v in variants {
        match v.prepare(scene) {
            Ok(r) => {
                kept.push(*v);
                runners.push(r);
            }
            Err(e) => eprintln!("{name}: {} left out: {e}", v.name()),
        }
    }
    let mut refs: HashMap<(Shading, PixelFormat), RefImage> = HashMap::new();
    let mut reference_of = |shading: Shading, format: PixelFormat| -> RefImage {
        refs.entry((shading, format))
            .or_insert_with(|| {
                let mut s = scene.clone();
                s.shading = shading;
                s.pixel_format = format;
                reference::render(&s)
            })
            .clone()
    };
    let mut figures = Vec::new();
    for (v, r) in kept.iter().zip(runners.iter_mut()) {
        let img = r.image();
        let err = errors(&img, &reference_of(v.shading(), v.format()));
        let vs_phong = errors(&img, &reference_of(Shading::Phong, v.format()));
        let snapped = match *v {
            Variant::Core { tier, .. } => {
                let s = v.scene(scene);
                let sim = CoreScene::new(&s)
                    .map_err(|e| e.to_string())
                    .and_then(|c| core_render::render(&s, &c, tier).map_err(|e| e.to_string()));
                sim.ok()
                    .map(|img| errors(&img, &reference::render_on(&s, &img.coverage)))
            }
            _ => None,
        };
        figures.push((r.frame(), err, vs_phong, snapped));
    }
    let ns = time(&mut runners, budget, rounds);
    let entries = kept
        .into_iter()
        .zip(figures)
        .zip(ns)
        .map(
            |((variant, (counts, err, vs_phong, snapped)), ns_frame)| Entry {
                variant,
                counts,
                ns_frame,
                err,
                vs_phong,
                snapped,
            },
        )
        .collect();
    SceneResult {
        name: name.into(),
        size: (scene.width, scene.height),
        entries,
    }
}
