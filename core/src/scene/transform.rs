//! Object transforms: scale, then rotate about X, Y, Z in that order, then translate.

use crate::fixed_point::{Angle, Coord, UNIT_ONE};
use crate::math::{mat_mul, Mat3};
use crate::rom::sine::{cos, sin};

/// Object to world: `p_world = Rz * Ry * Rx * (scale * p) + translate`.
///
/// 36 bytes. Turned into matrices once per draw (six sine-table lookups and a few 3 x 3
/// matrix products), then applied to every vertex: that work is in the per-vertex figure of
/// [`crate::Mesh`].
///
/// ```
/// use phong::{Angle, Coord, Transform};
/// let placed = Transform {
///     scale: [Coord::lit("0.5"); 3],
///     rotate: [Angle::ZERO, Angle::from_degrees(45), Angle::ZERO],
///     translate: [Coord::ONE, Coord::ZERO, Coord::ZERO],
/// };
/// let turned = Transform { rotate: [Angle::QUARTER, Angle::ZERO, Angle::ZERO], ..Transform::IDENTITY };
/// assert_eq!(core::mem::size_of_val(&placed), 36);
/// # let _ = turned;
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// Per-axis scale (non-zero; negative mirrors).
    pub scale: [Coord; 3],
    /// Rotation about X, then Y, then Z.
    pub rotate: [Angle; 3],
    /// Translation.
    pub translate: [Coord; 3],
}

impl Transform {
    /// The identity.
    pub const IDENTITY: Transform = Transform {
        scale: [Coord::ONE; 3],
        rotate: [Angle::ZERO; 3],
        translate: [Coord::ZERO; 3],
    };

    /// The rotation `Rz * Ry * Rx` in Q2.30, from the sine table.
    pub(crate) fn rotation(&self) -> Mat3 {
        let [ax, ay, az] = self.rotate;
        let (sx, cx) = (sin(ax).to_bits(), cos(ax).to_bits());
        let (sy, cy) = (sin(ay).to_bits(), cos(ay).to_bits());
        let (sz, cz) = (sin(az).to_bits(), cos(az).to_bits());
        let one = UNIT_ONE;
        let rx = [[one, 0, 0], [0, cx, -sx], [0, sx, cx]];
        let ry = [[cy, 0, sy], [0, one, 0], [-sy, 0, cy]];
        let rz = [[cz, -sz, 0], [sz, cz, 0], [0, 0, one]];
        mat_mul(&rz, &mat_mul(&ry, &rx))
    }
}

impl Default for Transform {
    fn default() -> Self {
        Transform::IDENTITY
    }
}
