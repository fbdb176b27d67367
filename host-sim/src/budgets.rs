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
/// The fast tier's Phong beyond exponent 16: `(highest exponent, worst error in 8-bit LSB)`,
/// from `phong-sim budgets` (the measured worst over the budget scenes, rounded up).
pub const FAST_BEYOND: [(u32, u32); 5] = [(32, 2), (64, 3), (128, 5), (256, 9), (1024, 40)];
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
    FAST_BEYOND.iter().find(|(e, _)| exponent <= *e).map(|&(_, m)| m)
}

/// The budget a stress case's picture must meet (the worst over its objects), if any.
pub fn stress_budget(scene: &Scene, tier: TierChoice) -> Option<u32> {
    scene
        .objects
        .iter()
        .map(|o| max_error(scene.shading, tier, if o.material.specular > 0.0 { o.material.exponent } else { 1 }))
        .try_fold(0, |acc, b| b.map(|b| acc.max(b)))
}
