//! Directional lights.

use crate::fixed_point::{Coord, Ratio};

/// A light at infinity (the thesis' assumption 1: parallel rays).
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
