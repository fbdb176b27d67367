//! Figures 1.7 and 2.4 (cylinders approximated by polygons: shading discontinuities and Mach
//! bands) and A2.1 (rendered cylinders with their intensity curves).

use super::sheet::{grid, plot, stack, Cell, Curve, Image, Row};
use super::{light, material, shoot, solid, stage, FLAT_WHITE, POLISHED_METAL};
use crate::scene::{primitives, Scene, Shading};

/// Panel size of figures 1.7 and 2.4.
const PANEL: (u32, u32) = (130, 160);
/// World units spanned by a panel's height.
const VIEW: f64 = 3.0;
/// The camera looks down on the cylinders by this much.
const ELEVATION: f64 = 20.0;
/// The cylinders are turned about their axis so that no face is square to the eye.
const TURN: f64 = 10.0;
/// Light from the upper left, in front.
const UPPER_LEFT: [f64; 3] = [-1.0, 0.7, 1.0];
/// Height of the intensity plots.
const PLOT_HEIGHT: u32 = 70;

fn cylinder_scene(sides: u32, shading: Shading) -> Scene {
    let mut s = stage(PANEL.0, PANEL.1, VIEW, ELEVATION, shading);
    s.lights = vec![light(UPPER_LEFT)];
    s.objects.push(solid(
        primitives::cylinder(sides, true),
        material(0.7, FLAT_WHITE),
        [0.0, TURN, 0.0],
    ));
    s
}

/// Columns where the side edges of a cylinder of `sides` turned by `turn_deg` about Y meet
/// the picture's scan lines (front half only): vertex `(cos t, 0, -sin t)` turned by `a` is
/// at `x = cos(t + a)`, facing the eye where `sin(t + a) < 0`.
fn edge_columns(scene: &Scene, sides: u32, turn_deg: f64, view: f64) -> Vec<f64> {
    let s = scene.height as f64 / view;
    (0..sides)
        .map(|k| k as f64 * std::f64::consts::TAU / sides as f64 + turn_deg.to_radians())
        .filter(|t| t.sin() < 0.0)
        .map(|t| scene.width as f64 / 2.0 + t.cos() * s)
        .collect()
}

/// The middle scan line of `scene`'s picture, plotted under it.
fn with_plot(scene: &Scene, marks: &[f64]) -> Result<Image, String> {
    let shot = shoot(scene)?;
    let row = scene.height / 2;
    let chart = plot(
        scene.width,
        PLOT_HEIGHT,
        &[Curve {
            values: shot.scan_line(row),
            color: [255, 210, 90],
        }],
        marks,
    );
    Ok(stack(
        &[&shot.with_row_ticks(row, [255, 210, 90]), &chart],
        3,
    ))
}

/// Figure 1.7: cylinders of 3, 4, 8 and 12 sides, faceted (top) and Gouraud (bottom).
pub fn fig_1_7() -> Result<Image, String> {
    let mut rows = Vec::new();
    for (model, name) in [
        (Shading::Faceted, "faceted"),
        (Shading::Gouraud, "Gouraud (smooth) shading"),
    ] {
        let cells = [3u32, 4, 8, 12]
            .iter()
            .map(|&n| {
                Ok(Cell::new(
                    shoot(&cylinder_scene(n, model))?.image,
                    format!("{n}-sided model"),
                ))
            })
            .collect::<Result<Vec<_>, String>>()?;
        rows.push(Row::new(name, cells));
    }
    Ok(grid(
        "Figure 1.7: different cylinder models (flat white paint, W 0.2, n 2)",
        &rows,
    ))
}

/// Figure 2.4: Gouraud-shaded cylinders of 8, 16, 32 and 64 sides, each with the display code
/// along its middle scan line (edges dotted): the slope breaks at every edge, less and less.
pub fn fig_2_4() -> Result<Image, String> {
    let cells = [8u32, 16, 32, 64]
        .iter()
        .map(|&n| {
            let s = cylinder_scene(n, Shading::Gouraud);
            Ok(Cell::new(
                with_plot(&s, &edge_columns(&s, n, TURN, VIEW))?,
                format!("{n}-sided model"),
            ))
        })
        .collect::<Result<Vec<_>, String>>()?;
    let title = "Figure 2.4: Mach band effect decreases with the number of facets (Gouraud)";
    Ok(grid(
        title,
        &[Row::new(
            "display code along the middle scan line, polygon edges dotted",
            cells,
        )],
    ))
}

/// Figure A2.1: smooth (64-sided, Phong) cylinders of the two finishes under two lights,
/// each with its display code along the middle scan line.
pub fn fig_a2_1() -> Result<Image, String> {
    let lights = [
        ([-1.0, 0.4, 1.0], "light left"),
        ([0.3, 0.4, 1.0], "light in front"),
    ];
    let finishes = [(FLAT_WHITE, "flat white"), (POLISHED_METAL, "metal")];
    let mut cells = Vec::new();
    for (finish, fname) in finishes {
        for (dir, lname) in lights {
            let mut s = stage(120, 150, 2.8, 10.0, Shading::Phong);
            s.lights = vec![light(dir)];
            s.ambient = 0.03;
            s.objects.push(solid(
                primitives::cylinder(64, true),
                material(0.5, finish),
                [0.0; 3],
            ));
            let tag = (b'a' + cells.len() as u8) as char;
            cells.push(Cell::new(
                with_plot(&s, &[])?,
                format!("({tag}) {fname},\n{lname}"),
            ));
        }
    }
    let title = "Figure A2.1: rendered cylinders and their intensity curves";
    Ok(grid(
        title,
        &[Row::new(
            "display code (0..255) along the middle scan line",
            cells,
        )],
    ))
}
