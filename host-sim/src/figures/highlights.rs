//! Figures 1.8 and 1.10 (the faceted sphere's highlight under Gouraud and Phong shading) and
//! 1.11 (the rotating 3-sided cylinder model).

use super::sheet::{grid, plot, stack, Cell, Curve, Image, Row, INK};
use super::{light, material, shoot, solid, stage};
use crate::scene::{primitives, Scene, Shading};

/// The sphere of figures 1.8 and 1.10: 16 segments x 8 rings (22.5 degrees a step), so one
/// vertex of the equator faces the eye (the thesis' `P2`) and its four edge neighbours lie
/// 22.5 degrees away.
const SPHERE: (u32, u32) = (16, 8);
/// Its material: a dark diffuse part and a strong, broad specular part, so the edge
/// neighbours of the brightest vertex get half its highlight (`cos(45 deg)^2`) and the
/// shape of its spread along the edges shows.
const SPHERE_CP: f64 = 0.1;
/// `W`, `n`.
const SPHERE_FINISH: (f64, u32) = (0.7, 2);
/// Panel size of figures 1.8 and 1.10 (odd, so the middle row lies on the equator).
const SPHERE_PX: u32 = 181;
/// World units spanned by a sphere panel.
const SPHERE_VIEW: f64 = 2.3;
/// Light at the observer's point of view.
const AT_EYE: [f64; 3] = [0.0, 0.0, 1.0];
/// 45 degrees to the right of the line of sight.
const RIGHT_45: [f64; 3] = [1.0, 0.0, 1.0];

fn sphere_scene(shading: Shading, towards_light: [f64; 3], gamma: f64) -> Scene {
    let mut s = stage(SPHERE_PX, SPHERE_PX, SPHERE_VIEW, 0.0, shading);
    s.lights = vec![light(towards_light)];
    s.ambient = 0.05;
    s.gamma = gamma;
    s.objects.push(solid(
        primitives::sphere(SPHERE.0, SPHERE.1),
        material(SPHERE_CP, SPHERE_FINISH),
        [0.0; 3],
    ));
    s
}

/// Figure 1.8: the highlight of the faceted sphere, Gouraud (top) and Phong (bottom), light at
/// the eye (left) and 45 degrees to the right (right).
pub fn fig_1_8() -> Result<Image, String> {
    let mut rows = Vec::new();
    for (model, name) in [
        (Shading::Gouraud, "Gouraud shading"),
        (Shading::Phong, "Phong (improved) shading"),
    ] {
        let cells = [
            (AT_EYE, "light at the eye"),
            (RIGHT_45, "light 45 deg to the right"),
        ]
        .iter()
        .map(|&(l, caption)| {
            Ok(Cell::new(
                shoot(&sphere_scene(model, l, 2.2))?.image,
                caption,
            ))
        })
        .collect::<Result<Vec<_>, String>>()?;
        rows.push(Row::new(name, cells));
    }
    let (w, n) = SPHERE_FINISH;
    let title = format!(
        "Figure 1.8: highlights on a {}x{} sphere (Cp {SPHERE_CP}, W {w}, n {n})",
        SPHERE.0, SPHERE.1
    );
    Ok(grid(&title, &rows))
}

/// Figure 1.10: the equator's cross-section (normals at the vertices, dots sized by the
/// highlight each vertex sends to the eye), then the Gouraud and Phong pictures with the
/// intensity along the equator's scan line plotted under each, polygon edges dotted.
pub fn fig_1_10() -> Result<Image, String> {
    let row = (SPHERE_PX - 1) / 2;
    let s = SPHERE_PX as f64 / SPHERE_VIEW;
    let half = SPHERE_PX as f64 / 2.0;
    // Columns where the front half of the equator's edges cross the scan line.
    let marks: Vec<f64> = equator_angles()
        .filter(|t| t.sin() < 0.0)
        .map(|t| half + t.cos() * s)
        .collect();
    let mut cells = vec![Cell::new(
        cross_section(),
        "(a) the equator from above:\nnormals, dots ~ highlight",
    )];
    for (model, caption) in [
        (Shading::Gouraud, "(b) Gouraud"),
        (Shading::Phong, "(c) Phong"),
    ] {
        let shot = shoot(&sphere_scene(model, AT_EYE, 2.2))?;
        // The plot reads a linear (gamma 1.0) rendering: intensity, not display code.
        let linear = shoot(&sphere_scene(model, AT_EYE, 1.0))?;
        let curve = Curve {
            values: linear.scan_line(row),
            color: [255, 210, 90],
        };
        let chart = plot(SPHERE_PX, 80, &[curve], &marks);
        cells.push(Cell::new(
            stack(&[&shot.with_row_ticks(row, [255, 210, 90]), &chart], 3),
            caption,
        ));
    }
    let title =
        "Figure 1.10: light at the eye; intensity along the equator (gamma 1.0), edges dotted";
    Ok(grid(title, &[Row::new("", cells)]))
}

/// The equator's vertex angles: `(cos t, 0, -sin t)` for `t = 2 pi k / segments`.
fn equator_angles() -> impl Iterator<Item = f64> {
    (0..SPHERE.0).map(|k| k as f64 * std::f64::consts::TAU / SPHERE.0 as f64)
}

/// The thesis' figure 1.10 drawn from the sphere's data: the equator polygon seen from above
/// (the eye below it), its vertex normals, and at each vertex a dot whose radius is the
/// specular intensity `(R.V)^n` it sends to the eye with the light at the eye.
fn cross_section() -> Image {
    let mut img = Image::new(SPHERE_PX, SPHERE_PX, [0, 0, 0]);
    let (cx, cy, r) = (SPHERE_PX as f64 / 2.0, 78.0, 62.0);
    // Top view: x to the right, +z (toward the eye) down the page.
    let at = |t: f64, k: f64| (cx + k * t.cos(), cy - k * t.sin());
    for i in 0..360 {
        if i % 4 == 0 {
            let (x, y) = at((i as f64).to_radians(), r);
            img.set(x as i32, y as i32, [80, 80, 80]);
        }
    }
    let corners: Vec<f64> = equator_angles().collect();
    for (i, &t) in corners.iter().enumerate() {
        let u = corners[(i + 1) % corners.len()];
        let (a, b) = (at(t, r), at(u, r));
        img.line(
            (a.0 as i32, a.1 as i32),
            (b.0 as i32, b.1 as i32),
            [200, 200, 200],
        );
    }
    let eye = (cx, SPHERE_PX as f64 - 14.0);
    for y in ((cy + r) as i32 + 20..eye.1 as i32 - 4).step_by(3) {
        img.set(cx as i32, y, [120, 120, 120]);
    }
    img.text_centred(eye.0 as i32, eye.1 as i32 - 2, "E", INK);
    let n = SPHERE_FINISH.1 as i32;
    for &t in &corners {
        let (a, b) = (at(t, r), at(t, r + 16.0));
        img.line(
            (a.0 as i32, a.1 as i32),
            (b.0 as i32, b.1 as i32),
            [110, 160, 255],
        );
        // Light at the eye: R.V = cos(2 theta) with theta the normal's angle from the view.
        let cos_theta = -t.sin();
        let rv = 2.0 * cos_theta * cos_theta - 1.0;
        if cos_theta > 0.0 && rv > 0.0 {
            img.disc(a.0, a.1, 1.0 + 7.0 * rv.powi(n), [255, 210, 90]);
        }
    }
    img
}

/// Frames of figure 1.11.
const FRAMES: u32 = 8;
/// Degrees the model turns between frames (the model repeats every 120 degrees).
const FRAME_STEP: f64 = 15.0;

/// Figure 1.11: a 3-sided cylinder model (smooth vertex normals, polished metal, light at the
/// eye) turning about its axis, a frame every 15 degrees, Gouraud above and Phong below.
pub fn fig_1_11() -> Result<Image, String> {
    let mut rows = Vec::new();
    for (model, name) in [
        (Shading::Gouraud, "Gouraud shading"),
        (Shading::Phong, "Phong (improved) shading"),
    ] {
        let mut cells = Vec::new();
        for f in 0..FRAMES {
            let turn = f as f64 * FRAME_STEP;
            let mut s = stage(80, 104, 2.6, 15.0, model);
            s.lights = vec![light(s.camera.eye)];
            s.ambient = 0.05;
            s.objects.push(solid(
                primitives::cylinder(3, true),
                material(0.6, super::POLISHED_METAL),
                [0.0, turn, 0.0],
            ));
            cells.push(Cell::new(shoot(&s)?.image, format!("{turn} deg")));
        }
        rows.push(Row::new(name, cells));
    }
    Ok(grid(
        "Figure 1.11: rotation of a 3-sided cylinder model, light at the eye",
        &rows,
    ))
}
