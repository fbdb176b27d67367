//! The benchmark scenes: one object, one light, orthographic camera, no depth buffer (a
//! single convex object needs none).

use crate::mesh::{CONE, PATCH_1, PATCH_2, SPHERE};
use phong::{
    Angle, Camera, Compensation, Coord, FrameSettings, Gamma, Light, Material, Mesh, Projection,
    Ratio, Reflectance, Transform,
};

/// What is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scene {
    /// The 16 x 8 sphere filling a 48 x 48 frame: the whole-frame benchmark.
    Sphere,
    /// Phong's 12-sided cone in a 48 x 48 frame.
    Cone,
    /// The span benchmark: the two-triangle patch at `stretch` 1 or 2 (44 or 88 px wide),
    /// in a 96 x `lines` frame, one world unit per pixel.
    Patch {
        /// Width factor, 1 or 2.
        stretch: u8,
        /// Visible lines, 24 or 12.
        lines: u8,
    },
    /// The sphere moved off the right of the frame (inside the guard band): transform and
    /// cull only.
    Offscreen,
    /// The sphere at 1/8 scale (radius 2.7 px): triangle set-up with hardly any pixel.
    Tiny,
}

/// A scene's frame and object.
pub struct SceneDef {
    /// Frame width, px.
    pub width: u16,
    /// Frame height, px.
    pub height: u16,
    /// Orthographic view height, world units.
    pub view_height: Coord,
    /// The mesh.
    pub mesh: Mesh<'static>,
    /// Object to world.
    pub transform: Transform,
}

const fn deg(d: i32) -> Angle {
    Angle::from_degrees(d)
}

const SPHERE_VIEW: Coord = Coord::lit("2.25");
const CONE_VIEW: Coord = Coord::lit("2.5");
const OFFSCREEN_X: Coord = Coord::lit("10");
const TINY_SCALE: Coord = Coord::lit("0.125");

const SPHERE_TRANSFORM: Transform = Transform {
    scale: [Coord::ONE; 3],
    rotate: [deg(-20), deg(30), Angle::ZERO],
    translate: [Coord::ZERO; 3],
};

impl Scene {
    /// The scene's frame and object.
    pub fn def(self) -> SceneDef {
        let sphere = |transform| SceneDef {
            width: 48,
            height: 48,
            view_height: SPHERE_VIEW,
            mesh: SPHERE.mesh(),
            transform,
        };
        match self {
            Scene::Sphere => sphere(SPHERE_TRANSFORM),
            Scene::Offscreen => sphere(Transform {
                translate: [OFFSCREEN_X, Coord::ZERO, Coord::ZERO],
                ..SPHERE_TRANSFORM
            }),
            Scene::Tiny => sphere(Transform {
                scale: [TINY_SCALE; 3],
                ..SPHERE_TRANSFORM
            }),
            Scene::Cone => SceneDef {
                width: 48,
                height: 48,
                view_height: CONE_VIEW,
                mesh: CONE.mesh(),
                transform: Transform {
                    scale: [Coord::ONE; 3],
                    rotate: [deg(-25), deg(15), Angle::ZERO],
                    translate: [Coord::ZERO; 3],
                },
            },
            Scene::Patch { stretch, lines } => SceneDef {
                width: 96,
                height: lines as u16,
                view_height: Coord::from_bits((lines as i32) << 16),
                mesh: if stretch == 1 {
                    PATCH_1.mesh()
                } else {
                    PATCH_2.mesh()
                },
                transform: Transform::IDENTITY,
            },
        }
    }

    /// Short name for the logs.
    pub fn name(self) -> &'static str {
        match self {
            Scene::Sphere => "sphere",
            Scene::Cone => "cone",
            Scene::Offscreen => "offscreen",
            Scene::Tiny => "tiny",
            Scene::Patch {
                stretch: 1,
                lines: 6,
            } => "patch-w1-h6",
            Scene::Patch {
                stretch: 2,
                lines: 6,
            } => "patch-w2-h6",
            Scene::Patch {
                stretch: 1,
                lines: 3,
            } => "patch-w1-h3",
            Scene::Patch {
                stretch: 2,
                lines: 3,
            } => "patch-w2-h3",
            Scene::Patch { .. } => "patch-other",
        }
    }
}

/// The one light: from the upper left, in front.
pub const LIGHT: Light = Light {
    direction: [Coord::lit("-1"), Coord::lit("1.5"), Coord::lit("2")],
    intensity: Ratio::ONE,
};

/// Phong's `d`.
pub const AMBIENT: Ratio = Ratio::lit("0.1");

/// The material: an orange (`Cp` 0.8, 0.55, 0.3), `W` 0.5, `n` 8 (within the fast tier's
/// 1-LSB range of exponents).
pub fn material() -> Material {
    material_n(8)
}

/// The same material with exponent `n`.
pub fn material_n(n: u16) -> Material {
    Material::new(COLOR, SPECULAR, n, Reflectance::Constant)
}

/// The material's `Cp`.
pub const COLOR: [Ratio; 3] = [Ratio::lit("0.8"), Ratio::lit("0.55"), Ratio::lit("0.3")];
/// The material's `W`.
pub const SPECULAR: Ratio = Ratio::lit("0.5");

/// The camera: on +z, 5 units out, looking at the origin.
pub fn settings<'a>(def: &SceneDef, lights: &'a [Light]) -> FrameSettings<'a> {
    const EYE_Z: Coord = Coord::lit("5");
    const DEPTH: [Coord; 2] = [Coord::lit("4"), Coord::lit("6")];
    FrameSettings {
        width: def.width,
        height: def.height,
        camera: Camera {
            eye: [Coord::ZERO, Coord::ZERO, EYE_Z],
            target: [Coord::ZERO; 3],
            up: [Coord::ZERO, Coord::ONE, Coord::ZERO],
            projection: Projection::Orthographic {
                view_height: def.view_height,
            },
        },
        lights,
        ambient: AMBIENT,
        depth_range: DEPTH,
    }
}

/// Display gamma of the compensation tables.
pub const GAMMA: Gamma = Gamma::lit("2.2");
/// Compensation table, 5-bit codes (Rgb565 red, blue), built at compile time into flash.
pub static COMP5: Compensation = Compensation::new(GAMMA, 31);
/// 6-bit codes (Rgb565 green).
pub static COMP6: Compensation = Compensation::new(GAMMA, 63);
/// 8-bit codes (Rgb888, Gray8).
pub static COMP8: Compensation = Compensation::new(GAMMA, 255);
