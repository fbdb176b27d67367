//! The thesis' figures, regenerated with the fixed-point core (exact tier).
//!
//! Each figure is one PNG, `figure-NAME.png` (`NAME` as in [`NAMES`]): panels drawn by
//! [`crate::core_render`] from scenes built here with the contract's conventions
//! (orthographic camera looking down -z, lights at infinity whose `direction` points toward
//! the light, counter-clockwise front faces), laid side by side with captions; the plots and
//! diagrams are drawn into the same RGB8 sheet. `docs/figures.md` says what each shows and
//! how it compares with the thesis' figure.
//!
//! The families, one file each:
//! - `cylinders`: 1.7, 2.4 (polygonal cylinders and Mach bands), A2.1 (intensity curves).
//! - `highlights`: 1.8, 1.10 (the faceted sphere's highlight), 1.11 (the rotating prism).
//! - `models`: 4.7 (the 12-sided cone), 4.12 (the molecule), each under several models.
//! - `finishes`: 4.16, 4.18, 4.20 (cones, cylinders, spheres of low and high specular
//!   reflection).
//! - `wedge`: A1.2, A1.3 (step wedges with and without compensation).

mod cylinders;
mod finishes;
mod highlights;
mod models;
mod sheet;
mod wedge;

use crate::convert::CoreScene;
use crate::core_render::{self, TierChoice};
use crate::png_out;
use crate::scene::{
    Camera, Light, Material, Mesh, NormalMethod, Object, PixelFormat, Projection, Reflectance,
    Scene, Shading, Transform,
};
use sheet::{Image, Shot};
use std::path::{Path, PathBuf};

/// Every figure `phong-sim figure` knows, in the thesis' order.
pub const NAMES: [&str; 13] = [
    "1.7", "1.8", "1.10", "1.11", "2.4", "4.7", "4.12", "4.16", "4.18", "4.20", "a1.2", "a1.3",
    "a2.1",
];

/// Renders figure `name` (case-insensitive, as in [`NAMES`]) into `dir` as
/// `figure-NAME.png`, returning the files written.
pub fn render(name: &str, dir: &Path) -> Result<Vec<PathBuf>, String> {
    let key = name.to_ascii_lowercase();
    let sheet = match key.as_str() {
        "1.7" => cylinders::fig_1_7()?,
        "1.8" => highlights::fig_1_8()?,
        "1.10" => highlights::fig_1_10()?,
        "1.11" => highlights::fig_1_11()?,
        "2.4" => cylinders::fig_2_4()?,
        "4.7" => models::fig_4_7()?,
        "4.12" => models::fig_4_12()?,
        "4.16" => finishes::fig_4_16()?,
        "4.18" => finishes::fig_4_18()?,
        "4.20" => finishes::fig_4_20()?,
        "a1.2" => wedge::fig_a1_2()?,
        "a1.3" => wedge::fig_a1_3()?,
        "a2.1" => cylinders::fig_a2_1()?,
        _ => {
            return Err(format!(
                "unknown figure {name:?} (try `phong-sim figure list`)"
            ))
        }
    };
    let path = dir.join(format!("figure-{key}.png"));
    png_out::write(&path, &sheet.encode()).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(vec![path])
}

/// The thesis' flat white paint (Appendix II: "for a diffuse material, W(i) was about .2 and
/// the power n was equal to 2").
const FLAT_WHITE: (f64, u32) = (0.2, 2);
/// The thesis' polished metal (Appendix II: "W(i) ranged from .6 to .8 and n was raised to 5
/// or 6").
const POLISHED_METAL: (f64, u32) = (0.7, 6);

/// An empty gray8 stage `width` x `height`: orthographic camera 10 units from the origin on
/// the +z side, raised by `elevation_deg` and looking at the origin, `view_height` world units
/// high; no lights, ambient 0.1, gamma 2.2.
fn stage(width: u32, height: u32, view_height: f64, elevation_deg: f64, shading: Shading) -> Scene {
    let e = elevation_deg.to_radians();
    Scene {
        source: None,
        width,
        height,
        pixel_format: PixelFormat::Gray8,
        background: [0; 3],
        shading,
        camera: Camera {
            eye: [0.0, 10.0 * e.sin(), 10.0 * e.cos()],
            target: [0.0; 3],
            up: [0.0, 1.0, 0.0],
            projection: Projection::Orthographic { view_height },
        },
        lights: Vec::new(),
        ambient: 0.1,
        gamma: 2.2,
        objects: Vec::new(),
    }
}

/// A light of intensity 1 at infinity toward `direction`.
fn light(direction: [f64; 3]) -> Light {
    Light {
        direction,
        intensity: 1.0,
    }
}

/// A gray material `Cp = gray` with the finish `(W, n)`, constant reflection curve.
fn material(gray: f64, (specular, exponent): (f64, u32)) -> Material {
    Material {
        color: [gray; 3],
        specular,
        exponent,
        reflectance: Reflectance::Constant,
    }
}

/// An object with the mesh's own (analytic) normals, rotated by `rotate_deg`.
fn solid(mesh: Mesh, material: Material, rotate_deg: [f64; 3]) -> Object {
    Object {
        mesh,
        normals: NormalMethod::File,
        transform: Transform {
            rotate_deg,
            ..Transform::default()
        },
        material,
        two_sided: false,
    }
}

/// `scene` drawn by the core, exact tier.
fn shoot(scene: &Scene) -> Result<Shot, String> {
    let core = CoreScene::new(scene).map_err(|e| e.to_string())?;
    let img = core_render::render(scene, &core, TierChoice::Exact).map_err(|e| e.to_string())?;
    if img.out_of_bounds != 0 {
        return Err(format!(
            "the core wrote {} spans outside the image",
            img.out_of_bounds
        ));
    }
    Ok(Shot::from_core(&img))
}

/// `scene` under each shading model of `models`.
fn shoot_each(scene: &Scene, models: &[Shading]) -> Result<Vec<Image>, String> {
    models
        .iter()
        .map(|&m| {
            shoot(&Scene {
                shading: m,
                ..scene.clone()
            })
            .map(|s| s.image)
        })
        .collect()
}
