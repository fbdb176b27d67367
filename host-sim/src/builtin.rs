//! Built-in scenes: the demo (the thesis' comparison of shading models on one object) and
//! the small scenes the tests and budgets use.

use crate::scene::{
    primitives, Camera, Light, Material, Mesh, NormalMethod, Object, PixelFormat, Projection,
    Reflectance, Scene, Shading, Transform,
};

/// A scene with one object and the contract's defaults elsewhere.
pub fn one_object(
    size: u32,
    mesh: Mesh,
    normals: NormalMethod,
    material: Material,
    shading: Shading,
) -> Scene {
    Scene {
        source: None,
        width: size,
        height: size,
        pixel_format: PixelFormat::Rgb888,
        background: [0, 0, 0],
        shading,
        camera: Camera {
            eye: [0.0, 0.0, 10.0],
            target: [0.0, 0.0, 0.0],
            up: [0.0, 1.0, 0.0],
            projection: Projection::Orthographic { view_height: 2.4 },
        },
        lights: vec![Light {
            direction: [-1.0, 1.0, 1.0],
            intensity: 1.0,
        }],
        ambient: 0.15,
        gamma: 2.2,
        objects: vec![Object {
            mesh,
            normals,
            transform: Transform::default(),
            material,
            two_sided: false,
        }],
    }
}

/// The thesis' polished metal: `W` 0.7, `n` 6.
pub fn metal(color: [f64; 3]) -> Material {
    Material {
        color,
        specular: 0.7,
        exponent: 6,
        reflectance: Reflectance::Constant,
    }
}

/// The demo: a faceted sphere of 16 x 8 (as the thesis' figure 1.8) under one shading model.
pub fn demo(shading: Shading) -> Scene {
    let mut s = one_object(
        240,
        primitives::sphere(16, 8),
        NormalMethod::Average,
        Material {
            color: [0.85, 0.35, 0.2],
            specular: 0.6,
            exponent: 12,
            reflectance: Reflectance::Constant,
        },
        shading,
    );
    s.objects[0].transform.rotate_deg = [20.0, 30.0, 0.0];
    s
}

/// The four models of the contract, in the thesis' order.
pub const MODELS: [Shading; 4] = [
    Shading::Faceted,
    Shading::Warnock,
    Shading::Gouraud,
    Shading::Phong,
];

/// The scene's name of a shading model.
pub fn model_name(s: Shading) -> &'static str {
    match s {
        Shading::Faceted => "faceted",
        Shading::Warnock => "warnock",
        Shading::Gouraud => "gouraud",
        Shading::Phong => "phong",
    }
}

/// A Fresnel icosphere (W 0.9, n 64, area-weighted normals) under two lights, Phong.
pub fn icosphere_fresnel(size: u32) -> Scene {
    let mut s = one_object(
        size,
        primitives::icosphere(2),
        NormalMethod::Area,
        Material {
            color: [0.3, 0.7, 0.4],
            specular: 0.9,
            exponent: 64,
            reflectance: Reflectance::Fresnel,
        },
        Shading::Phong,
    );
    s.lights.push(Light {
        direction: [1.0, 0.2, 0.5],
        intensity: 0.6,
    });
    s
}

/// Small named scenes every check runs over (the error budgets iterate these, with every
/// model and pixel format).
pub fn scenes() -> Vec<(&'static str, Scene)> {
    let mut v = Vec::new();
    v.push(("demo-sphere", demo(Shading::Phong)));
    let mut cone = one_object(
        96,
        primitives::cone(12, true),
        NormalMethod::Average,
        metal([0.6, 0.6, 0.9]),
        Shading::Phong,
    );
    cone.objects[0].transform.rotate_deg = [-25.0, 15.0, 0.0];
    v.push(("cone-12", cone));
    let mut cyl = one_object(
        96,
        primitives::cylinder(8, true),
        NormalMethod::Average,
        metal([0.8, 0.8, 0.8]),
        Shading::Phong,
    );
    cyl.objects[0].transform.rotate_deg = [25.0, 0.0, 10.0];
    v.push(("cylinder-8", cyl));
    v.push(("icosphere-fresnel-2lights", icosphere_fresnel(96)));
    let mut torus = one_object(
        96,
        primitives::torus(0.8, 0.35, 24, 12),
        NormalMethod::Edges,
        metal([0.9, 0.7, 0.3]),
        Shading::Phong,
    );
    torus.objects[0].transform.rotate_deg = [60.0, 0.0, 20.0];
    torus.camera.projection = Projection::Perspective {
        fov_y_deg: 30.0,
        near: 1.0,
    };
    torus.camera.eye = [0.0, 0.0, 5.0];
    v.push(("torus-perspective", torus));
    v
}
