//! The error budgets, in one place: the worst difference from the f64 reference the core is
//! allowed, in the pixel format's own LSB (8, 6 or 5 bits), for the shading-arithmetic
//! comparison (`phong-sim check`'s default: f64 shading on the core's own snapped geometry
//! and coverage). The README lists the measured figures beside them; `tests/budgets.rs`
//! asserts them for every built-in scene, figure, model and pixel format.
//!
//! Where the LSB go (see the README's error budget section): input quantisation (vertex
//! normals in Q2.30, light and view vectors in Q2.30, positions in Q16.16), the tables
//! (reciprocal square root about 2^-24 relative, the power ROM about 2^-20 absolute,
//! the compensation table exact), and rounding at the last step to a display code, which
//! alone costs 1 LSB wherever the true value lies within the accumulated error of a code
//! boundary.

use crate::core_render::TierChoice;
use crate::scene::{Scene, Shading};

/// Worst error of every model in the exact tier, for every exponent up to 256.
pub const EXACT_MAX_LSB: u32 = 1;
/// Least fraction of pixels whose code equals the reference's, exact tier, at 8 bits and at
/// rgb565.
pub const EXACT_MIN_EXACT_FRACTION: f64 = 0.999;
/// Worst error of the fast tier's Phong for exponents up to 16 (and of its other models,
/// which share the exact tier's arithmetic).
pub const FAST_MAX_LSB: u32 = 1;
/// Highest exponent the fast tier's 1 LSB budget covers.
pub const FAST_EXPONENT_LIMIT: u32 = 16;
/// The fast tier's Phong beyond exponent 16: `(up to exponent, worst error in 8-bit LSB)`,
/// as measured by `phong-sim budgets` on the highlight sphere (rgb888, the worst format):
/// 1 LSB holds to 96; past it the Q1.15 argument of the power table limits it (x^n moves by
/// about n 2^-16 per step of x). At 1024 the highlight sphere measures 5 and the stress
/// cases 12 (case 117499: gray8, light at the eye, W = 1, a highlight's peak).
pub const FAST_BEYOND: [(u32, u32); 5] = [(96, 1), (192, 2), (384, 3), (512, 4), (1024, 12)];
/// Highest exponent the exact tier's budget covers (the input's own resolution limits it
/// beyond: see the README).
pub const EXACT_EXPONENT_LIMIT: u32 = 256;

/// The worst-error budget for `shading` in `tier` at `exponent`, or `None` where no budget is
/// stated (exact tier beyond 256).
pub fn max_error(shading: Shading, tier: TierChoice, exponent: u32) -> Option<u32> {
    let smooth_fast = tier == TierChoice::Fast && shading == Shading::Phong;
    if !smooth_fast {
        return (exponent <= EXACT_EXPONENT_LIMIT).then_some(EXACT_MAX_LSB);
    }
    if exponent <= FAST_EXPONENT_LIMIT {
        return Some(FAST_MAX_LSB);
    }
    FAST_BEYOND
        .iter()
        .find(|(e, _)| exponent <= *e)
        .map(|&(_, m)| m)
}

/// The budget a stress case's picture must meet (the worst over its objects), if any.
pub fn stress_budget(scene: &Scene, tier: TierChoice) -> Option<u32> {
    scene
        .objects
        .iter()
        .map(|o| max_error(scene.shading, tier, specular_exponent(o)))
        .try_fold(0, |acc, b| b.map(|b| acc.max(b)))
}

/// One measured comparison of the budget matrix.
#[derive(Clone, Debug)]
pub struct Row {
    /// Scene name.
    pub scene: String,
    /// Shading model.
    pub shading: Shading,
    /// Pixel format.
    pub format: crate::scene::PixelFormat,
    /// Tier.
    pub tier: TierChoice,
    /// Highest specular exponent in the scene.
    pub exponent: u32,
    /// The comparison.
    pub report: crate::check::Report,
    /// The worst-error budget that applies, if any.
    pub budget: Option<u32>,
}

impl Row {
    /// Worst error over channels.
    pub fn max(&self) -> u32 {
        self.report.max_error.iter().copied().max().unwrap_or(0)
    }
    /// Smallest exact fraction over channels.
    pub fn exact(&self) -> f64 {
        self.report
            .exact_fraction
            .iter()
            .copied()
            .fold(1.0, f64::min)
    }
    /// Whether the row meets its budgets (the exact fraction applies to the exact tier).
    pub fn passes(&self) -> bool {
        self.budget.is_none_or(|b| self.max() <= b)
            && (self.tier != TierChoice::Exact || self.exact() >= EXACT_MIN_EXACT_FRACTION)
    }
}

/// Pixel formats of the contract.
pub const FORMATS: [crate::scene::PixelFormat; 3] = [
    crate::scene::PixelFormat::Rgb888,
    crate::scene::PixelFormat::Rgb565,
    crate::scene::PixelFormat::Gray8,
];

/// The exponent that matters for an object's error: its own where it has a specular term
/// (`W > 0`, or the Fresnel curve, which is non-zero even at `W = 0`), else 1.
pub fn specular_exponent(o: &crate::scene::Object) -> u32 {
    let m = &o.material;
    if m.specular > 0.0 || m.reflectance == crate::scene::Reflectance::Fresnel {
        m.exponent
    } else {
        1
    }
}

fn worst_exponent(s: &Scene) -> u32 {
    s.objects.iter().map(specular_exponent).max().unwrap_or(1)
}

/// Measures one scene in the shading-arithmetic comparison.
pub fn measure(name: &str, s: &Scene, tier: TierChoice) -> Result<Row, String> {
    let core = crate::convert::CoreScene::new(s).map_err(|e| format!("{name}: {e}"))?;
    let img = crate::core_render::render(s, &core, tier).map_err(|e| format!("{name}: {e}"))?;
    if img.out_of_bounds != 0 {
        return Err(format!(
            "{name}: {} spans outside the target",
            img.out_of_bounds
        ));
    }
    let report = crate::check::compare(&img, &crate::reference::render_on(s, &img.coverage));
    let exponent = worst_exponent(s);
    Ok(Row {
        scene: name.to_string(),
        shading: s.shading,
        format: s.pixel_format,
        tier,
        exponent,
        report,
        budget: max_error(s.shading, tier, exponent),
    })
}

/// The whole matrix: every named scene (`scenes`) under every model, pixel format and tier.
pub fn matrix(scenes: &[(String, Scene)]) -> Result<Vec<Row>, String> {
    let mut rows = Vec::new();
    for (name, base) in scenes {
        for shading in crate::builtin::MODELS {
            for format in FORMATS {
                for tier in [TierChoice::Exact, TierChoice::Fast] {
                    let mut s = base.clone();
                    s.shading = shading;
                    s.pixel_format = format;
                    rows.push(measure(name, &s, tier)?);
                }
            }
        }
    }
    Ok(rows)
}

/// A sphere whose highlight covers much of the screen, at one exponent: the scene of the
/// per-exponent budgets.
pub fn highlight_sphere(exponent: u32, format: crate::scene::PixelFormat) -> Scene {
    use crate::scene::{primitives, Material, NormalMethod, Reflectance};
    let mut s = crate::builtin::one_object(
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

/// Exponents the per-exponent budgets are measured at.
pub const EXPONENTS: [u32; 20] = [
    1, 2, 3, 4, 5, 6, 8, 12, 16, 24, 32, 48, 64, 96, 128, 192, 256, 384, 512, 1024,
];

/// Most coverage mismatches per pixel of silhouette length, end to end: a pixel centre
/// disagrees only when it lies within the core's 1/256-pixel snapping of an edge, so the
/// expected rate is of the order of 2^-8 per pixel of edge.
pub const END_TO_END_MISMATCH_PER_SILHOUETTE_PX: f64 = 0.02;

/// An end-to-end comparison: the reference's own f64 geometry and coverage.
#[derive(Clone, Debug)]
pub struct EndToEnd {
    /// Pixels covered in one picture only.
    pub mismatches: usize,
    /// Pixels covered in both but by different triangles (a pixel centre within the
    /// snapping of an internal edge, or a depth tie between surfaces).
    pub owner_mismatches: usize,
    /// Of those, pixels that are not on either picture's silhouette (must be 0).
    pub off_silhouette: usize,
    /// Silhouette length in pixels: covered pixels with an uncovered 4-neighbour (reference).
    pub silhouette: usize,
    /// Over every pixel covered in both.
    pub report: crate::check::Report,
    /// Over pixels whose 3x3 neighbourhood is covered in both by the same triangles: the
    /// shading arithmetic, with geometry snapped differently.
    pub interior: crate::check::Report,
}

fn silhouette(covered: &[bool], w: usize, h: usize, i: usize) -> bool {
    let (x, y) = (i % w, i / w);
    covered[i]
        && [(0i64, 1i64), (0, -1), (1, 0), (-1, 0)]
            .iter()
            .any(|&(dx, dy)| {
                let (xx, yy) = (x as i64 + dx, y as i64 + dy);
                xx < 0
                    || yy < 0
                    || xx >= w as i64
                    || yy >= h as i64
                    || !covered[yy as usize * w + xx as usize]
            })
}

/// Compares the core with the reference end to end.
pub fn end_to_end(name: &str, s: &Scene, tier: TierChoice) -> Result<EndToEnd, String> {
    let core = crate::convert::CoreScene::new(s).map_err(|e| format!("{name}: {e}"))?;
    let img = crate::core_render::render(s, &core, tier).map_err(|e| format!("{name}: {e}"))?;
    let r = crate::reference::render(s);
    let report = crate::check::compare(&img, &r);
    let (w, h) = (img.width as usize, img.height as usize);
    let cc: Vec<bool> = img.coverage.owner.iter().map(|&o| o != u32::MAX).collect();
    let mut mismatches = 0;
    let mut off_silhouette = 0;
    for i in 0..w * h {
        if cc[i] != r.covered[i] {
            mismatches += 1;
            // The pixel is covered in one picture: it must be on that picture's silhouette.
            let on = if cc[i] {
                silhouette(&cc, w, h, i)
            } else {
                silhouette(&r.covered, w, h, i)
            };
            off_silhouette += (!on) as usize;
        }
    }
    let silhouette = (0..w * h)
        .filter(|&i| silhouette(&r.covered, w, h, i))
        .count();
    // Which source triangle covers each pixel, in both pictures.
    let rc = crate::reference::reference_coverage(s);
    let id = |cov: &crate::reference::CoreCoverage, i: usize| {
        let o = cov.owner[i];
        (o != u32::MAX).then(|| {
            let t = &cov.triangles[o as usize];
            (t.object, t.trace.triangle)
        })
    };
    let same: Vec<bool> = (0..w * h)
        .map(|i| id(&img.coverage, i).is_some() && id(&img.coverage, i) == id(&rc, i))
        .collect();
    let owner_mismatches = (0..w * h)
        .filter(|&i| cc[i] && r.covered[i] && !same[i])
        .count();
    let keep = |i: usize| {
        let (x, y) = ((i % w) as i64, (i / w) as i64);
        (-1..=1).all(|dy| {
            (-1..=1).all(|dx| {
                let (xx, yy) = (x + dx, y + dy);
                xx >= 0
                    && yy >= 0
                    && xx < w as i64
                    && yy < h as i64
                    && same[yy as usize * w + xx as usize]
            })
        })
    };
    let interior = crate::check::compare_on(&img, &r, &keep);
    Ok(EndToEnd {
        mismatches,
        owner_mismatches,
        off_silhouette,
        silhouette,
        report,
        interior,
    })
}
