//! The error budgets (`phong_sim::budgets`), asserted for every built-in scene, every shading
//! model, every pixel format and both tiers, against the f64 reference shading on the core's
//! own snapped geometry and coverage (so only the arithmetic differs).

use phong_sim::budgets::{self, EXACT_MIN_EXACT_FRACTION};
use phong_sim::check::{compare, Report};
use phong_sim::convert::CoreScene;
use phong_sim::core_render::{render, TierChoice};
use phong_sim::scene::{
    primitives, Material, NormalMethod, PixelFormat, Reflectance, Scene, Shading,
};
use phong_sim::{builtin, reference};

const FORMATS: [PixelFormat; 3] = [PixelFormat::Rgb888, PixelFormat::Rgb565, PixelFormat::Gray8];
const TIERS: [TierChoice; 2] = [TierChoice::Exact, TierChoice::Fast];

fn measure(s: &Scene, tier: TierChoice) -> Report {
    let core = CoreScene::new(s).expect("built-in scenes convert");
    let img = render(s, &core, tier).expect("built-in scenes render");
    assert_eq!(img.out_of_bounds, 0);
    compare(&img, &reference::render_on(s, &img.coverage))
}

fn worst_exponent(s: &Scene) -> u32 {
    s.objects
        .iter()
        .filter(|o| o.material.specular > 0.0)
        .map(|o| o.material.exponent)
        .max()
        .unwrap_or(1)
}

#[test]
fn every_scene_model_format_and_tier_is_within_budget() {
    let mut failures = Vec::new();
    for (name, base) in builtin::scenes() {
        for shading in builtin::MODELS {
            for format in FORMATS {
                for tier in TIERS {
                    let mut s = base.clone();
                    s.shading = shading;
                    s.pixel_format = format;
                    let r = measure(&s, tier);
                    let max = r.max_error.iter().copied().max().unwrap_or(0);
                    let label = format!("{name} {shading:?} {format:?} {tier:?}");
                    if let Some(b) = budgets::max_error(shading, tier, worst_exponent(&s)) {
                        if max > b {
                            failures.push(format!("{label}: max {max} > {b}"));
                        }
                    }
                    if tier == TierChoice::Exact {
                        let exact = r.exact_fraction.iter().copied().fold(1.0, f64::min);
                        if exact < EXACT_MIN_EXACT_FRACTION {
                            failures.push(format!(
                                "{label}: exact fraction {exact:.5} < {EXACT_MIN_EXACT_FRACTION}"
                            ));
                        }
                    }
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "budgets broken:\n{}",
        failures.join("\n")
    );
}

/// A sphere whose highlight is large on screen, at one exponent.
fn highlight_sphere(exponent: u32, format: PixelFormat) -> Scene {
    let mut s = builtin::one_object(
        128,
        primitives::sphere(24, 12),
        NormalMethod::Average,
        Material {
            color: [0.7, 0.5, 0.3],
            specular: 1.0,
            exponent,
            reflectance: Reflectance::Constant,
        },
        Shading::Phong,
    );
    s.pixel_format = format;
    s.lights[0].direction = [0.3, 0.4, 1.0];
    s
}

#[test]
fn exact_tier_holds_one_lsb_for_every_exponent_up_to_256() {
    for format in [PixelFormat::Rgb888, PixelFormat::Rgb565] {
        for e in [
            1, 2, 3, 4, 5, 6, 8, 12, 16, 24, 32, 48, 64, 96, 128, 192, 256,
        ] {
            let r = measure(&highlight_sphere(e, format), TierChoice::Exact);
            let max = r.max_error.iter().copied().max().unwrap();
            assert!(max <= budgets::EXACT_MAX_LSB, "{format:?} e={e}: max {max}");
            let exact = r.exact_fraction.iter().copied().fold(1.0, f64::min);
            assert!(
                exact >= EXACT_MIN_EXACT_FRACTION,
                "{format:?} e={e}: exact {exact}"
            );
        }
    }
}

#[test]
fn fast_tier_holds_its_stated_budget_per_exponent() {
    for e in [1, 2, 4, 6, 8, 16, 32, 64, 128, 256, 512, 1024] {
        let r = measure(&highlight_sphere(e, PixelFormat::Rgb888), TierChoice::Fast);
        let max = r.max_error.iter().copied().max().unwrap();
        let budget = budgets::max_error(Shading::Phong, TierChoice::Fast, e).unwrap();
        assert!(max <= budget, "fast e={e}: max {max} > {budget}");
    }
}
