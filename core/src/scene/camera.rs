//! The camera.

use crate::fixed_point::{Angle, Coord, WorldPoint};

/// How view space maps to the screen.
///
/// The choice matters most to Phong shading: with `Orthographic` the view vector is the same
/// for every pixel and the [`crate::Fast`] tier runs its 32-bit loop; with `Perspective` it
/// changes per pixel, and a fast-tier Phong draw runs the exact tier's loop instead
/// ([`crate::Stats::fast_as_exact`]): on Cortex-M0, Rgb565, about 860 instructions a pixel
/// instead of 219 (`firmware/bench.sh`, span loops of Phong exact and fast; those are
/// measured with the orthographic camera and one light). Gouraud, faceted and Warnock loops are the same
/// for both.
///
/// ```
/// use phong::{Angle, Coord, Projection};
/// let ortho = Projection::Orthographic { view_height: Coord::from_num(3) };
/// let persp = Projection::Perspective { fov_y: Angle::from_degrees(60), near: Coord::lit("0.1") };
/// # let _ = (ortho, persp);
/// ```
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
///
/// 48 bytes; its per-frame constants are worked out once by [`crate::Frame::new`] (see
/// [`crate::FrameSettings`] for an example).
///
/// ```
/// use phong::{Camera, Coord, Projection};
/// let camera = Camera {
///     eye: [Coord::ZERO, Coord::ZERO, Coord::from_num(10)],
///     target: [Coord::ZERO; 3],
///     up: [Coord::ZERO, Coord::ONE, Coord::ZERO],
///     projection: Projection::Orthographic { view_height: Coord::from_num(3) },
/// };
/// assert_eq!(core::mem::size_of_val(&camera), 48);
/// ```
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
