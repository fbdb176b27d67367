//! Per-frame constants (thesis chapter V): everything that does not change across a frame is
//! worked out once here, so the per-pixel loops see only what changes per pixel.
//!
//! All shading happens in view space: x right, y up, z toward the eye (the camera looks down
//! -z). The lights are rotated into it once; for the orthographic camera `V = (0, 0, 1)`.

use crate::fixed_point::{Coord, Ratio, UNIT_ONE};
use crate::math::{cross, mat_vec, normalize, raw, Mat3, Raw3};
use crate::rom::sine::{cos, sin};
use crate::scene::{Camera, Light, Projection};
use heapless::Vec;

/// The most lights a frame takes (each costs its own dot product per pixel).
pub const MAX_LIGHTS: usize = 4;

/// What a frame is drawn with: the input of [`Frame::new`].
///
/// A plain struct (72 bytes on a 32-bit target, 80 on a 64-bit host; the lights are
/// borrowed), needed only while [`Frame::new`] runs.
///
/// ```
/// use phong::prelude::*;
/// let lights = [Light::new([Coord::from_num(-1), Coord::ONE, Coord::from_num(2)])];
/// let settings = FrameSettings {
///     width: 240,
///     height: 240,
///     camera: Camera {
///         eye: [Coord::ZERO, Coord::ZERO, Coord::from_num(10)],
///         target: [Coord::ZERO; 3],
///         up: [Coord::ZERO, Coord::ONE, Coord::ZERO],
///         projection: Projection::Orthographic { view_height: Coord::from_num(3) },
///     },
///     lights: &lights,
///     ambient: Ratio::lit("0.1"),
///     depth_range: [Coord::from_num(8), Coord::from_num(12)],
/// };
/// let frame = Frame::new(&settings)?;
/// assert_eq!(frame.size(), (240, 240));
/// # Ok::<(), SetupError>(())
/// ```
#[derive(Clone, Copy, Debug)]
pub struct FrameSettings<'a> {
    /// Image width in pixels, 1..=4096.
    pub width: u16,
    /// Image height in pixels, 1..=4096.
    pub height: u16,
    /// The camera.
    pub camera: Camera,
    /// Directional lights, at most [`MAX_LIGHTS`] (may be empty).
    pub lights: &'a [Light],
    /// Phong's `d`, the environmental diffuse ratio.
    pub ambient: Ratio,
    /// Distances along the view axis `[near, far]` of the scene: they scale the orthographic
    /// depth buffer and the Warnock depth cue (see [`crate::Shading::Warnock`]). The host
    /// simulator takes the range of the corners of the scene's bounding box. `far < near` is
    /// refused ([`SetupError::ReversedDepthRange`]); `far == near` (a flat scene seen edge
    /// on) is taken as `[near, near + 2^-16]`.
    pub depth_range: [Coord; 2],
}

/// Why a frame could not be set up ([`Frame::new`]); implements `core::error::Error`, so `?`
/// takes it into `Box<dyn core::error::Error>`.
///
/// ```
/// use phong::prelude::*;
/// # let lights = [Light::default(); 5];
/// # let mut settings = FrameSettings {
/// #     width: 240,
/// #     height: 240,
/// #     camera: Camera {
/// #         eye: [Coord::ZERO, Coord::ZERO, Coord::from_num(10)],
/// #         target: [Coord::ZERO; 3],
/// #         up: [Coord::ZERO, Coord::ONE, Coord::ZERO],
/// #         projection: Projection::Orthographic { view_height: Coord::from_num(3) },
/// #     },
/// #     lights: &lights,
/// #     ambient: Ratio::lit("0.1"),
/// #     depth_range: [Coord::from_num(8), Coord::from_num(12)],
/// # };
/// // `settings` with five lights, one more than `MAX_LIGHTS`:
/// assert_eq!(Frame::new(&settings).unwrap_err(), SetupError::TooManyLights);
/// settings.width = 0;
/// assert_eq!(Frame::new(&settings).unwrap_err(), SetupError::BadSize);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SetupError {
    /// Width or height outside 1..=4096.
    BadSize,
    /// More than [`MAX_LIGHTS`] lights.
    TooManyLights,
    /// The light at this index has a zero direction.
    ZeroLightDirection(usize),
    /// `eye == target`, or `up` is parallel to the view direction.
    DegenerateCamera,
    /// Orthographic `view_height` is not positive, or too small for the fixed-point projection
    /// (more than 2^28 pixels per unit).
    BadViewHeight,
    /// Perspective field of view outside (0, 180) degrees, or so narrow that the focal length
    /// passes 2^28 pixels.
    BadFieldOfView,
    /// Perspective near distance is not positive.
    BadNear,
    /// `depth_range` has `far < near`.
    ReversedDepthRange,
}

/// A light as the per-pixel loops use it.
#[derive(Clone, Copy, Debug)]
pub(crate) struct FrameLight {
    /// Unit direction toward the light, view space, Q2.30.
    pub dir: Raw3,
    /// Intensity, Q8.24.
    pub intensity: u32,
}

/// The projection's per-frame constants.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Proj {
    /// Screen offset from the centre in 1/256 px = `view * k >> 40` (view in Q.16).
    Ortho { k: i64 },
    /// Screen offset = `view * f / (-z) >> 24` (f in Q.32 px), near in Q.16.
    Persp { f: i64, near: i64 },
}

/// The per-frame constants (thesis chapter V): the view basis, the lights in view space, the
/// projection and the depth scale, worked out once by [`Frame::new`] and read by every draw of
/// the frame.
///
/// 200 bytes on a 32-bit target (208 on a 64-bit host), whatever the number of lights (room
/// for [`MAX_LIGHTS`]). [`Frame::new`] costs 8 695 instructions on Cortex-M0 and 3 140 on
/// Cortex-M4F (`firmware/bench.sh`, `frame ... per call`, one light): normalising the camera
/// basis and each light, one 128-bit division for the projection and the depth range's
/// multiplier, once a frame. See
/// [`FrameSettings`] for an example.
///
/// ```
/// # use phong::Frame;
/// let bytes = if cfg!(target_pointer_width = "64") { 208 } else { 200 };
/// assert_eq!(core::mem::size_of::<Frame>(), bytes);
/// ```
#[derive(Clone, Debug)]
pub struct Frame {
    pub(crate) width: i32,
    pub(crate) height: i32,
    /// World to view rotation, rows right / up / back, Q2.30.
    pub(crate) view: Mat3,
    /// Eye position, Q.16.
    pub(crate) eye: [i64; 3],
    pub(crate) proj: Proj,
    pub(crate) lights: Vec<FrameLight, MAX_LIGHTS>,
    /// Q8.24.
    pub(crate) ambient: u32,
    /// Sum of the light intensities, saturated (Warnock's single light at the eye), Q8.24.
    pub(crate) light_sum: u32,
    /// Depth range along the view axis, Q.16, `far > near`.
    pub(crate) depth_near: i64,
    pub(crate) depth_far: i64,
    /// The orthographic depth's division by `depth_far - depth_near` as a product (see
    /// [`crate::vertex::depth_multiplier`]), when the range is below 2^30 (16 384 units);
    /// a multiplier of 0 (never a real one) when not.
    pub(crate) depth_recip: (u64, u32),
}

fn coord3(p: &[Coord; 3]) -> [i64; 3] {
    [
        p[0].to_bits() as i64,
        p[1].to_bits() as i64,
        p[2].to_bits() as i64,
    ]
}

fn is_zero(v: &Raw3) -> bool {
    v.iter().all(|&c| c == 0)
}

impl Frame {
    /// Works out the frame's constants once.
    pub fn new(s: &FrameSettings<'_>) -> Result<Frame, SetupError> {
        if !(1..=4096).contains(&s.width) || !(1..=4096).contains(&s.height) {
            return Err(SetupError::BadSize);
        }
        if s.lights.len() > MAX_LIGHTS {
            return Err(SetupError::TooManyLights);
        }
        let cam = &s.camera;
        let eye = coord3(&cam.eye);
        let target = coord3(&cam.target);
        let back = core::array::from_fn(|i| (eye[i] - target[i]) as i128);
        let w = raw(&normalize(back));
        let up = coord3(&cam.up).map(|c| c as i128);
        if is_zero(&w) {
            return Err(SetupError::DegenerateCamera);
        }
        let up64 = up.map(|c| c as i64);
        let w64 = w.map(|c| c as i64);
        let u = raw(&normalize(cross(up64, w64)));
        if is_zero(&u) {
            return Err(SetupError::DegenerateCamera);
        }
        let v = raw(&normalize(cross(w64, u.map(|c| c as i64))));
        let view: Mat3 = [u, v, w];

        let height = s.height as i64;
        let proj = match cam.projection {
            Projection::Orthographic { view_height } => {
                let vh = view_height.to_bits() as i64;
                if vh <= 0 {
                    return Err(SetupError::BadViewHeight);
                }
                // k = (H / view_height) px per unit in Q.32.
                let k = ((height as i128) << 48) / vh as i128;
                if k > 1 << 60 {
                    return Err(SetupError::BadViewHeight);
                }
                Proj::Ortho { k: k as i64 }
            }
            Projection::Perspective { fov_y, near } => {
                let half = crate::fixed_point::Angle(fov_y.0 / 2);
                // fov in (0, 180) degrees: the half angle is in (0, 90) degrees.
                if fov_y.0 == 0 || fov_y.0 >= 1 << 31 {
                    return Err(SetupError::BadFieldOfView);
                }
                let (sn, cs) = (sin(half).to_bits() as i128, cos(half).to_bits() as i128);
                if sn <= 0 {
                    return Err(SetupError::BadFieldOfView);
                }
                // f = (H / 2) / tan(half) in Q.32.
                let f = ((height as i128) << 31) * cs / sn;
                if f > 1 << 60 {
                    return Err(SetupError::BadFieldOfView);
                }
                let near = near.to_bits() as i64;
                if near <= 0 {
                    return Err(SetupError::BadNear);
                }
                Proj::Persp { f: f as i64, near }
            }
        };

        let mut lights = Vec::new();
        let mut light_sum: u32 = 0;
        for (i, l) in s.lights.iter().enumerate() {
            let d = coord3(&l.direction).map(|c| c as i128);
            let world = raw(&normalize(d));
            if is_zero(&world) {
                return Err(SetupError::ZeroLightDirection(i));
            }
            let intensity = l.intensity.to_bits();
            light_sum = light_sum.saturating_add(intensity);
            // Capacity was checked above.
            let _ = lights.push(FrameLight {
                dir: mat_vec(&view, &world),
                intensity,
            });
        }
        let [dn, df] = s.depth_range.map(|c| c.to_bits() as i64);
        if df < dn {
            return Err(SetupError::ReversedDepthRange);
        }
        let depth_far = df.max(dn + 1);
        let depth_near = dn;
        Ok(Frame {
            width: s.width as i32,
            height: s.height as i32,
            view,
            eye,
            proj,
            lights,
            ambient: s.ambient.to_bits(),
            light_sum,
            depth_near,
            depth_far,
            depth_recip: crate::vertex::depth_multiplier(depth_far - depth_near).unwrap_or((0, 0)),
        })
    }

    /// The image size.
    pub fn size(&self) -> (u16, u16) {
        (self.width as u16, self.height as u16)
    }

    /// True for a perspective camera (the view vector varies per pixel).
    pub(crate) fn is_perspective(&self) -> bool {
        matches!(self.proj, Proj::Persp { .. })
    }
}

/// `V` toward the eye for the orthographic camera, view space.
pub(crate) const V_ORTHO: Raw3 = [0, 0, UNIT_ONE];
