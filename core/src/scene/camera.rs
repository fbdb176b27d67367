//! The camera.

use crate::fixed_point::{Angle, Coord, WorldPoint};

/// How view space maps to the screen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Projection {
    /// The eye at infinity, as in the thesis: `view_height` world units span the image height.
    Orthographic {
        /// World units spanned by the image height, > 0.
        view_height: Coord,
    },
    /// A pinhole camera: vertical field of view, and the near plane's distance (> 0).
    Perspective {
        /// Vertical field of view, in (0, 180) degrees.
        fov_y: Angle,
        /// Geometry nearer than this (along the view axis) is clipped.
        near: Coord,
    },
}

/// A camera looking from `eye` toward `target`, with `up` fixing the roll.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Eye point.
    pub eye: WorldPoint,
    /// Point looked at (distinct from `eye`).
    pub target: WorldPoint,
    /// Up vector (not parallel to `target - eye`).
    pub up: [Coord; 3],
    /// Projection.
    pub projection: Projection,
}
