//! The scene as the contract (`docs/scene-format.md`) describes it, in f64, after loading and
//! validation. Both renderers start from this: the fixed-point core through `crate::convert`,
//! the f64 reference directly.

use std::path::PathBuf;

/// A validated scene file.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The file it came from (for messages); `None` for built-in scenes.
    pub source: Option<PathBuf>,
    /// Image width in pixels, 1..=4096.
    pub width: u32,
    /// Image height in pixels, 1..=4096.
    pub height: u32,
    /// Output pixel format.
    pub pixel_format: PixelFormat,
    /// Background display codes 0..=255 (gray8 uses `background[0]`).
    pub background: [u8; 3],
    /// Shading model.
    pub shading: Shading,
    /// The camera.
    pub camera: Camera,
    /// Directional lights (may be empty).
    pub lights: Vec<Light>,
    /// Phong's `d`, >= 0.
    pub ambient: f64,
    /// Display gamma, > 0.
    pub gamma: f64,
    /// Objects in file order (draw order).
    pub objects: Vec<Object>,
}

/// Pixel formats of the contract.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PixelFormat {
    /// 8 bits per channel.
    Rgb888,
    /// 5/6/5 bits.
    Rgb565,
    /// One 8-bit luminance channel.
    Gray8,
}

/// Shading models of the contract.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Shading {
    /// One shade per triangle, at its centroid, with its own normal.
    Faceted,
    /// Light at the eye, faceted normals, depth cue.
    Warnock,
    /// Shade per vertex, interpolated.
    Gouraud,
    /// Normal interpolated and renormalised per pixel.
    Phong,
}

/// Camera projection.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Projection {
    /// Eye at infinity; `view_height` world units span the image height (> 0).
    Orthographic {
        /// World units spanned by the image height.
        view_height: f64,
    },
    /// Pinhole camera.
    Perspective {
        /// Vertical field of view in degrees, in (0, 180).
        fov_y_deg: f64,
        /// Near plane distance, > 0.
        near: f64,
    },
}

/// The camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Eye point (world).
    pub eye: [f64; 3],
    /// Target point (world), distinct from `eye`.
    pub target: [f64; 3],
    /// Up vector (world), not parallel to `target - eye`.
    pub up: [f64; 3],
    /// Projection.
    pub projection: Projection,
}

/// A directional light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    /// From the surface toward the light, non-zero length (not normalised here).
    pub direction: [f64; 3],
    /// Intensity >= 0.
    pub intensity: f64,
}

/// Vertex normal methods of the contract.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum NormalMethod {
    /// The mesh's own normals (OBJ `vn`, or a primitive's analytic normals).
    File,
    /// Mean of the unit normals of the faces around the vertex.
    Average,
    /// Sum of unnormalised face vector areas (area-weighted).
    Area,
    /// Sum of `(next - v) x (prev - v)` at each polygon corner (thesis eq. 4.3).
    Edges,
}

/// An object's transform: scale, then rotate about X, then Y, then Z, then translate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// Per-axis scale, each non-zero.
    pub scale: [f64; 3],
    /// Rotation in degrees about X, Y, Z (applied in that order).
    pub rotate_deg: [f64; 3],
    /// Translation.
    pub translate: [f64; 3],
}

impl Default for Transform {
    fn default() -> Self {
        Transform {
            scale: [1.0; 3],
            rotate_deg: [0.0; 3],
            translate: [0.0; 3],
        }
    }
}

/// Reflection curve `W(i)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Reflectance {
    /// `W(i) = specular`.
    Constant,
    /// `W(i) = specular + (1 - specular)(1 - cos i)^5`.
    Fresnel,
}

/// A material.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// `Cp` per channel, each in 0..=1.
    pub color: [f64; 3],
    /// `W`, 0..=1.
    pub specular: f64,
    /// `n`, 1..=1024.
    pub exponent: u32,
    /// The reflection curve.
    pub reflectance: Reflectance,
}

/// One corner of a polygon: a position index and, for meshes with their own normals, a
/// normal index into [`Mesh::normals`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Corner {
    /// Index into [`Mesh::positions`].
    pub v: u32,
    /// Index into [`Mesh::normals`], if the mesh has its own normals.
    pub n: Option<u32>,
}

/// A polygon mesh in object space, as in the file (polygons not yet fanned).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions.
    pub positions: Vec<[f64; 3]>,
    /// The mesh's own normals (OBJ `vn`, primitives' analytic normals); may be empty.
    pub normals: Vec<[f64; 3]>,
    /// Polygons of 3 or more corners, counter-clockwise seen from the front.
    pub faces: Vec<Vec<Corner>>,
}

/// An object of the scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    /// Its mesh.
    pub mesh: Mesh,
    /// How its vertex normals are made.
    pub normals: NormalMethod,
    /// Object to world.
    pub transform: Transform,
    /// Its material.
    pub material: Material,
    /// Draw back faces too.
    pub two_sided: bool,
}
