//! The benchmark scenes: one object, one light, orthographic camera; no depth buffer (a
//! single convex object needs none) except in the 240 x 240 full frames (feature
//! `frame240`), which draw with the core's 16-bit `DepthBuffer` as an application would.

#[cfg(feature = "frame240")]
use crate::mesh::TORUS;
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
    /// The sphere scaled by 4 000 (its radius about 85 000 px) behind the 48 x 48 frame: every
    /// triangle that covers the frame reaches past the guard band and is clipped to it. The
    /// clipper's stack (the `clip_ortho` figure).
    Clip,
    /// The sphere seen by a perspective camera 5 units out (`fov_y` 25 degrees) with the near
    /// plane 4.1 from the eye, which cuts off its front cap (nearest at 4; one-sided, so the
    /// picture is a ring): the near plane's clipping, and the perspective loops (the
    /// `clip_near` figure).
    Near,
    /// The sphere in a 240 x 240 frame (radius 105 px), depth buffer on.
    #[cfg(feature = "frame240")]
    Sphere240,
    /// The 48 x 24 torus filling a 240 x 240 frame, `n` 24, depth buffer on.
    #[cfg(feature = "frame240")]
    Torus240,
    /// `Torus240` with no triangles (an empty triangle slice over its 1 152 positions): the
    /// vertex cache's transforms alone (set-up figure `vertex`).
    #[cfg(feature = "frame240")]
    Torus240Vertices,
    /// The sphere's 114 positions with no triangles, in `Torus240`'s frame, transform and
    /// material: the other end of the set-up figure `vertex`.
    #[cfg(feature = "frame240")]
    Sphere240Vertices,
    /// `Torus240` moved off the right of the frame (inside the guard band, as `Offscreen`
    /// moves the sphere): its vertex cache and 2 304 culled triangles (set-up figure
    /// `triangle_culled`).
    #[cfg(feature = "frame240")]
    Offscreen240,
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
    /// Near and far distance from the eye (the depth buffer's range).
    pub depth_range: [Coord; 2],
    /// Draw with a depth buffer of the frame's size, cleared before the frame.
    pub depth: bool,
}

const fn deg(d: i32) -> Angle {
    Angle::from_degrees(d)
}

const SPHERE_VIEW: Coord = Coord::lit("2.25");
const CONE_VIEW: Coord = Coord::lit("2.5");
const OFFSCREEN_X: Coord = Coord::lit("10");
const TINY_SCALE: Coord = Coord::lit("0.125");
const CLIP_SCALE: Coord = Coord::lit("4000");
/// Near and far of the 48 x 48 and patch scenes (the unit sphere touches both).
const DEPTH: [Coord; 2] = [Coord::lit("4"), Coord::lit("6")];
/// 240 / 105: the unit sphere's radius is 105 px in a 240-line frame.
#[cfg(feature = "frame240")]
const VIEW_240: Coord = Coord::lit("2.2857");
/// Near and far of the 240 x 240 scenes: room around the unit sphere.
#[cfg(feature = "frame240")]
const DEPTH_240: [Coord; 2] = [Coord::lit("3.5"), Coord::lit("6.5")];
/// The torus (extent +-1.355 x +-1.266 x +-0.981 after its rotation) at this scale spans
/// 236 x 220 of the 240 x 240 frame.
#[cfg(feature = "frame240")]
const TORUS_SCALE: Coord = Coord::lit("0.83");

/// The torus in the 240 x 240 frame.
#[cfg(feature = "frame240")]
const TORUS_TRANSFORM: Transform = Transform {
    scale: [TORUS_SCALE; 3],
    rotate: [deg(60), deg(20), Angle::ZERO],
    translate: [Coord::ZERO; 3],
};

const SPHERE_TRANSFORM: Transform = Transform {
    scale: [Coord::ONE; 3],
    rotate: [deg(-20), deg(30), Angle::ZERO],
    translate: [Coord::ZERO; 3],
};

impl Scene {
    /// The scene's frame and object.
    pub fn def(self) -> SceneDef {
        #[cfg(feature = "frame240")]
        let frame240 = |mesh, transform| SceneDef {
            width: 240,
            height: 240,
            view_height: VIEW_240,
            mesh,
            transform,
            depth_range: DEPTH_240,
            depth: true,
        };
        let sphere = |transform| SceneDef {
            width: 48,
            height: 48,
            view_height: SPHERE_VIEW,
            mesh: SPHERE.mesh(),
            transform,
            depth_range: DEPTH,
            depth: false,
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
            Scene::Clip => SceneDef {
                // The sphere's centre 4 000 units behind the frame's: the frame sees its front.
                depth_range: [Coord::lit("4"), Coord::lit("8010")],
                ..sphere(Transform {
                    scale: [CLIP_SCALE; 3],
                    translate: [Coord::ZERO, Coord::ZERO, Coord::lit("-4000")],
                    ..SPHERE_TRANSFORM
                })
            },
            Scene::Near => SceneDef {
                depth_range: [Coord::lit("4.1"), Coord::lit("6")],
                ..sphere(SPHERE_TRANSFORM)
            },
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
                depth_range: DEPTH,
                depth: false,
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
                depth_range: DEPTH,
                depth: false,
            },
            #[cfg(feature = "frame240")]
            Scene::Sphere240 => SceneDef {
                width: 240,
                height: 240,
                view_height: VIEW_240,
                mesh: SPHERE.mesh(),
                transform: SPHERE_TRANSFORM,
                depth_range: DEPTH_240,
                depth: true,
            },
            #[cfg(feature = "frame240")]
            Scene::Torus240 => frame240(TORUS.mesh(), TORUS_TRANSFORM),
            #[cfg(feature = "frame240")]
            Scene::Torus240Vertices => frame240(
                Mesh {
                    triangles: &[],
                    ..TORUS.mesh()
                },
                TORUS_TRANSFORM,
            ),
            #[cfg(feature = "frame240")]
            Scene::Sphere240Vertices => frame240(
                Mesh {
                    triangles: &[],
                    ..SPHERE.mesh()
                },
                TORUS_TRANSFORM,
            ),
            #[cfg(feature = "frame240")]
            Scene::Offscreen240 => frame240(
                TORUS.mesh(),
                Transform {
                    translate: [OFFSCREEN_X, Coord::ZERO, Coord::ZERO],
                    ..TORUS_TRANSFORM
                },
            ),
        }
    }

    /// The perspective camera's vertical field of view and near plane, for the scene that
    /// has one ([`Scene::Near`]; the others are orthographic, [`SceneDef::view_height`]).
    /// (Not a field of `SceneDef`: 12 bytes more of it were 8 more in every case's stack
    /// figure, which counts the harness's frames.)
    pub fn perspective(self) -> Option<(Angle, Coord)> {
        (self == Scene::Near).then_some((deg(25), Coord::lit("4.1")))
    }

    /// The material's exponent `n` in this scene.
    pub fn exponent(self) -> u16 {
        match self {
            #[cfg(feature = "frame240")]
            Scene::Torus240
            | Scene::Torus240Vertices
            | Scene::Sphere240Vertices
            | Scene::Offscreen240 => 24,
            _ => 8,
        }
    }

    /// Short name for the logs.
    pub fn name(self) -> &'static str {
        match self {
            Scene::Sphere => "sphere",
            Scene::Cone => "cone",
            Scene::Offscreen => "offscreen",
            Scene::Tiny => "tiny",
            Scene::Clip => "clip",
            Scene::Near => "near",
            #[cfg(feature = "frame240")]
            Scene::Sphere240 => "sphere240",
            #[cfg(feature = "frame240")]
            Scene::Torus240 => "torus240",
            #[cfg(feature = "frame240")]
            Scene::Torus240Vertices => "torus240-verts",
            #[cfg(feature = "frame240")]
            Scene::Sphere240Vertices => "sphere240-verts",
            #[cfg(feature = "frame240")]
            Scene::Offscreen240 => "offscreen240",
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

/// The material of `scene` (its exponent from [`Scene::exponent`]).
pub fn material_for(scene: Scene) -> Material {
    material_n(scene.exponent())
}

/// The same material with exponent `n` (a `const fn`, as `Material::new` is).
pub const fn material_n(n: u16) -> Material {
    Material::new(COLOR, SPECULAR, n, Reflectance::Constant)
}

/// The material of `scene` as a `static` in flash, power table and all, built at compile
/// time: what an application does with its materials (no stack, no set-up at run time).
pub fn material_static(scene: Scene) -> &'static Material {
    static N8: Material = material_n(8);
    static N24: Material = material_n(24);
    let m = if scene.exponent() == 24 { &N24 } else { &N8 };
    assert_eq!(
        m.exponent,
        scene.exponent(),
        "no static material for {}",
        scene.name()
    );
    m
}

/// The material's `Cp`.
pub const COLOR: [Ratio; 3] = [Ratio::lit("0.8"), Ratio::lit("0.55"), Ratio::lit("0.3")];
/// The material's `W`.
pub const SPECULAR: Ratio = Ratio::lit("0.5");

/// The camera of `scene` (its frame `def`): on +z, 5 units out, looking at the origin.
pub fn settings<'a>(scene: Scene, def: &SceneDef, lights: &'a [Light]) -> FrameSettings<'a> {
    const EYE_Z: Coord = Coord::lit("5");
    FrameSettings {
        width: def.width,
        height: def.height,
        camera: Camera {
            eye: [Coord::ZERO, Coord::ZERO, EYE_Z],
            target: [Coord::ZERO; 3],
            up: [Coord::ZERO, Coord::ONE, Coord::ZERO],
            projection: match scene.perspective() {
                None => Projection::Orthographic {
                    view_height: def.view_height,
                },
                Some((fov_y, near)) => Projection::Perspective { fov_y, near },
            },
        },
        lights,
        ambient: AMBIENT,
        depth_range: def.depth_range,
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
