//! Figures 4.16, 4.18 and 4.20: cones, cylinders and spheres of low and high specular
//! reflection, rendered with the improved (Phong) shading under two light orientations.

use super::sheet::{grid, Cell, Image, Row};
use super::{light, material, shoot, solid, stage, FLAT_WHITE, POLISHED_METAL};
use crate::scene::{primitives, Mesh, Shading};

/// Two light orientations (toward the light) and their captions.
type Lights = [([f64; 3], &'static str); 2];
/// From the upper left in front, and from the right, near grazing.
const RAISED: Lights = [
    ([-1.0, 0.5, 1.0], "light upper left"),
    ([1.0, 0.3, 0.35], "light from the right"),
];
/// Level with the cylinders' axis-normal plane: a vertical side mirrors a raised light
/// downward, away from an eye above it, so a cylinder's highlight needs a level light.
const LEVEL: Lights = [
    ([-1.0, 0.0, 1.0], "light left"),
    ([1.0, 0.0, 0.35], "light from the right"),
];
/// `Cp` of every object: mid gray, so the highlight stands out of the diffuse shade.
const CP: f64 = 0.5;
/// A finish: `(W, n)` and its name.
type Finish = ((f64, u32), &'static str);
/// Low specular reflection.
const LOW: Finish = (FLAT_WHITE, "low specular reflection (W 0.2, n 2)");
/// High specular reflection.
const HIGH: Finish = (POLISHED_METAL, "high specular reflection (W 0.7, n 6)");

/// A 2 x 2 figure: a row per finish (in `order`), a column per light orientation.
/// `view` world units high, looking down by `elevation` degrees.
fn finishes(
    title: &str,
    mesh: &Mesh,
    order: [Finish; 2],
    lights: Lights,
    (view, elevation): (f64, f64),
) -> Result<Image, String> {
    let mut rows = Vec::new();
    for (k, (finish, name)) in order.iter().enumerate() {
        let mut cells = Vec::new();
        for (dir, lname) in lights {
            let mut s = stage(150, 150, view, elevation, Shading::Phong);
            s.lights = vec![light(dir)];
            s.ambient = 0.03;
            s.objects
                .push(solid(mesh.clone(), material(CP, *finish), [0.0; 3]));
            cells.push(Cell::new(shoot(&s)?.image, lname));
        }
        rows.push(Row::new(
            format!("({}) {name}", (b'a' + k as u8) as char),
            cells,
        ));
    }
    Ok(grid(title, &rows))
}

/// Figure 4.16: cones (64 sides), (a) high then (b) low specular reflection.
pub fn fig_4_16() -> Result<Image, String> {
    let title = "Figure 4.16: cones rendered with improved shading";
    finishes(
        title,
        &primitives::cone(64, true),
        [HIGH, LOW],
        RAISED,
        (2.9, 20.0),
    )
}

/// Figure 4.18: cylinders (64 sides), (a) low then (b) high specular reflection.
pub fn fig_4_18() -> Result<Image, String> {
    let title = "Figure 4.18: cylinders rendered with improved shading";
    finishes(
        title,
        &primitives::cylinder(64, true),
        [LOW, HIGH],
        LEVEL,
        (2.8, 10.0),
    )
}

/// Figure 4.20: spheres (48 x 24), (a) low then (b) high specular reflection.
pub fn fig_4_20() -> Result<Image, String> {
    let title = "Figure 4.20: spheres rendered with improved shading";
    finishes(
        title,
        &primitives::sphere(48, 24),
        [LOW, HIGH],
        RAISED,
        (2.3, 0.0),
    )
}
