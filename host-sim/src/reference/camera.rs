//! Stage 1: the camera. The view basis (world to view space) and the contract's projections.
//!
//! View space is right-handed: `x` to the right of the image, `y` up, and the camera looks
//! down `-z`, so a point in front of the camera has `z < 0` and a nearer point has a larger
//! `z`.
#![allow(clippy::float_arithmetic, reason = "the reference is f64 by design")]

use super::math::{cross, dot, normalize, sub};
use crate::scene::{Projection, Scene};

/// How view space lands on the screen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ScreenMap {
    /// `(width / 2 + x * scale, height / 2 - y * scale)` with `scale = height / view_height`.
    Orthographic {
        /// Pixels per world unit.
        scale: f64,
    },
    /// `(width / 2 + focal * x / -z, height / 2 - focal * y / -z)` with
    /// `focal = (height / 2) / tan(fov_y / 2)`; geometry with `z > -near` is clipped.
    Perspective {
        /// `f` of the contract, in pixels.
        focal: f64,
        /// The near plane distance.
        near: f64,
    },
}

/// The camera of a scene, ready to transform points.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// The eye point (world).
    pub eye: [f64; 3],
    /// View `x` axis in world space: `normalize(up x back)`.
    pub right: [f64; 3],
    /// View `y` axis in world space: `back x right`.
    pub up: [f64; 3],
    /// View `z` axis in world space: `normalize(eye - target)`, the direction toward the eye.
    pub back: [f64; 3],
    /// The projection.
    pub map: ScreenMap,
    /// Image width in pixels.
    pub width: f64,
    /// Image height in pixels.
    pub height: f64,
}

impl View {
    /// The view of `scene`'s camera.
    pub fn new(scene: &Scene) -> View {
        let cam = &scene.camera;
        let back = normalize(sub(cam.eye, cam.target));
        let right = normalize(cross(cam.up, back));
        let up = cross(back, right);
        let height = f64::from(scene.height);
        let map = match cam.projection {
            Projection::Orthographic { view_height } => ScreenMap::Orthographic {
                scale: height / view_height,
            },
            Projection::Perspective { fov_y_deg, near } => ScreenMap::Perspective {
                focal: (height / 2.0) / (fov_y_deg.to_radians() / 2.0).tan(),
                near,
            },
        };
        View {
            eye: cam.eye,
            right,
            up,
            back,
            map,
            width: f64::from(scene.width),
            height,
        }
    }

    /// A world-space point in view space.
    pub fn to_view(&self, p: [f64; 3]) -> [f64; 3] {
        let d = sub(p, self.eye);
        [dot(d, self.right), dot(d, self.up), dot(d, self.back)]
    }

    /// The near plane distance, for perspective views (orthographic views do not clip).
    pub fn near(&self) -> Option<f64> {
        match self.map {
            ScreenMap::Orthographic { .. } => None,
            ScreenMap::Perspective { near, .. } => Some(near),
        }
    }

    /// Whether the view is a perspective one.
    pub fn is_perspective(&self) -> bool {
        matches!(self.map, ScreenMap::Perspective { .. })
    }

    /// Screen position (pixels, y down) of a view-space point. Perspective points must have
    /// `z < 0` (clipping guarantees `z <= -near`).
    pub fn project(&self, p: [f64; 3]) -> [f64; 2] {
        let (cx, cy) = (self.width / 2.0, self.height / 2.0);
        match self.map {
            ScreenMap::Orthographic { scale } => [cx + p[0] * scale, cy - p[1] * scale],
            ScreenMap::Perspective { focal, .. } => {
                let w = -p[2];
                [cx + focal * p[0] / w, cy - focal * p[1] / w]
            }
        }
    }

    /// The depth-test key of a view-space point; larger is nearer. Orthographic: `z`.
    /// Perspective: `-1/z` (the contract's `1/z`, negated so that larger is nearer; negation
    /// is exact, so ties stay ties).
    pub fn depth_key(&self, p: [f64; 3]) -> f64 {
        match self.map {
            ScreenMap::Orthographic { .. } => p[2],
            ScreenMap::Perspective { .. } => -1.0 / p[2],
        }
    }

    /// `V`, the unit direction from a world-space surface point toward the viewer.
    /// Orthographic: the constant `back`. Perspective: `normalize(eye - p)`, which is the
    /// contract's `normalize(-P)` for the view-space `P` expressed in world space; a point at
    /// the eye itself (zero length) takes `back`.
    pub fn toward_eye(&self, p: [f64; 3]) -> [f64; 3] {
        match self.map {
            ScreenMap::Orthographic { .. } => self.back,
            ScreenMap::Perspective { .. } => {
                let v = normalize(sub(self.eye, p));
                if v == [0.0; 3] {
                    self.back
                } else {
                    v
                }
            }
        }
    }
}
