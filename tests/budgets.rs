//! The error budgets (`phong_sim::budgets`), asserted for every built-in scene, every shading
//! model, every pixel format and both tiers, against the f64 reference shading on the core's
//! own snapped geometry and coverage (so only the arithmetic differs), and for Phong on a
//! highlight sphere at each exponent. `phong-sim budgets` prints the same measurements.

use phong_sim::budgets::{
    self, highlight_sphere, measure, EXACT_MAX_LSB, EXACT_MIN_EXACT_FRACTION,
};
use phong_sim::builtin;
use phong_sim::core_render::TierChoice;
use phong_sim::scene::{PixelFormat, Scene, Shading};

#[test]
fn every_scene_model_format_and_tier_is_within_budget() {
    let scenes: Vec<(String, Scene)> = builtin::scenes()
        .into_iter()
        .map(|(n, s)| (n.to_string(), s))
        .collect();
    let rows = budgets::matrix(&scenes).unwrap();
    assert_eq!(rows.len(), scenes.len() * 4 * 3 * 2);
    let failures: Vec<String> = rows
        .iter()
        .filter(|r| !r.passes())
        .map(|r| {
            format!(
                "{} {:?} {:?} {:?}: max {} exact {:.5}",
                r.scene,
                r.shading,
                r.format,
                r.tier,
                r.max(),
                r.exact()
            )
        })
        .collect();
    assert!(
        failures.is_empty(),
        "budgets broken:\n{}",
        failures.join("\n")
    );
}

#[test]
fn exact_tier_holds_one_lsb_for_every_exponent_up_to_256() {
    for format in [PixelFormat::Rgb888, PixelFormat::Rgb565] {
        for e in budgets::EXPONENTS
            .iter()
            .copied()
            .filter(|&e| e <= budgets::EXACT_EXPONENT_LIMIT)
        {
            let r = measure("highlight", &highlight_sphere(e, format), TierChoice::Exact).unwrap();
            assert!(
                r.max() <= EXACT_MAX_LSB,
                "{format:?} e={e}: max {}",
                r.max()
            );
            assert!(
                r.exact() >= EXACT_MIN_EXACT_FRACTION,
                "{format:?} e={e}: exact {}",
                r.exact()
            );
        }
    }
}

#[test]
fn fast_tier_holds_its_stated_budget_per_exponent() {
    for e in budgets::EXPONENTS {
        let r = measure(
            "highlight",
            &highlight_sphere(e, PixelFormat::Rgb888),
            TierChoice::Fast,
        )
        .unwrap();
        let budget = budgets::max_error(Shading::Phong, TierChoice::Fast, e).unwrap();
        assert!(r.max() <= budget, "fast e={e}: max {} > {budget}", r.max());
    }
}

/// End to end (the reference's own geometry): coverage differs only on silhouettes, at a
/// bounded rate per pixel of silhouette, and away from silhouettes the error is the
/// arithmetic budget at the 99.9th percentile.
#[test]
fn end_to_end_coverage_and_interior_error() {
    for (name, base) in builtin::scenes() {
        for shading in builtin::MODELS {
            let mut s = base.clone();
            s.shading = shading;
            let e = budgets::end_to_end(name, &s, TierChoice::Exact).unwrap();
            assert_eq!(
                e.off_silhouette, 0,
                "{name} {shading:?}: a mismatch away from the silhouette"
            );
            let rate = e.mismatches as f64 / e.silhouette.max(1) as f64;
            assert!(
                rate <= budgets::END_TO_END_MISMATCH_PER_SILHOUETTE_PX,
                "{name} {shading:?}: {} mismatches on {} silhouette px",
                e.mismatches,
                e.silhouette
            );
            let p999 = e.interior.p999_error.iter().copied().max().unwrap();
            assert!(
                p999 <= EXACT_MAX_LSB,
                "{name} {shading:?}: interior p99.9 {p999}"
            );
        }
    }
}
