//! Directional lights.

use crate::fixed_point::{Coord, Ratio};

/// A light at infinity (the thesis' assumption 1: parallel rays).
///
/// 16 bytes. Rotated into view space once a frame ([`crate::Frame::new`]); each light adds
/// its own dot products and specular term, per vertex with Gouraud shading and per pixel with
/// Phong's. The per-pixel figures of `firmware/bench.sh` ([`crate::Shading`])
/// are for one light; more are not measured.
///
/// ```
/// use phong::{Coord, Light, Ratio};
/// let key = Light::new([Coord::from_num(-1), Coord::ONE, Coord::from_num(2)]);
/// let fill = Light { intensity: Ratio::lit("0.3"), ..Light::default() };
/// assert_eq!(key.intensity, Ratio::ONE);
/// # let _ = fill;
/// assert_eq!(core::mem::size_of::<Light>(), 16);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    /// World-space direction from the surface toward the light, any non-zero length.
    pub direction: [Coord; 3],
    /// Intensity `I` (1.0 is a full-strength light).
    pub intensity: Ratio,
}

impl Light {
    /// A light of intensity 1.0 shining along `-direction`.
    pub const fn new(direction: [Coord; 3]) -> Light {
        Light {
            direction,
            intensity: Ratio::ONE,
        }
    }
}

impl Default for Light {
    /// The contract's default: one light from `+z`, intensity 1.0.
    fn default() -> Self {
        Light::new([Coord::ZERO, Coord::ZERO, Coord::ONE])
    }
}
