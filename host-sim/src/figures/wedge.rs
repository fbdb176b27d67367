//! Figures A1.2 and A1.3: step wedges and linear intensity plots, written through the
//! compensation table of gamma 2.2 (A1.2: the display's light output is linear in the
//! computed intensity, the thesis' own choice) and of gamma 1.0 (A1.3: no compensation, the
//! display code is linear in the intensity, which a gamma-2.2 display shows roughly linear in
//! subjective brightness).

use super::sheet::{grid, plot, stack, text_width, Cell, Curve, Image, Row, INK, PAPER};
use super::{light, material, shoot, solid, stage, POLISHED_METAL};
use crate::scene::{primitives, BoardCells, Corner, Mesh, PixelFormat, Scene, Shading};

/// Pixels per world unit of the wedge scenes.
const PX: f64 = 100.0;
/// Side of a square, world units (32 px).
const SQUARE: f64 = 0.32;
/// Gap between squares, world units (4 px).
const GAP: f64 = 0.04;
/// Squares of the linear wedge: intensity 0, 0.1, ..., 1.
const LINEAR_STEPS: usize = 11;
/// Squares of the thesis' wedge: intensity 2^-7 ... 1, halving from right to left.
const HALVING_STEPS: usize = 8;

/// A stage of `squares` wide (plus a gap all round) and one square high, lit head-on with no
/// ambient light, so a surface of `Cp` facing the eye has intensity `S = Cp` exactly.
fn wedge_stage(squares: usize, shading: Shading, gamma: f64) -> Scene {
    let units = squares as f64 * (SQUARE + GAP) + GAP;
    let height = SQUARE + 2.0 * GAP;
    let mut s = stage(
        (units * PX).round() as u32,
        (height * PX).round() as u32,
        height,
        0.0,
        shading,
    );
    s.background = PAPER;
    s.lights = vec![light([0.0, 0.0, 1.0])];
    s.ambient = 0.0;
    s.gamma = gamma;
    s
}

/// Centre of square `k` of `squares`, world x.
fn square_x(k: usize, squares: usize) -> f64 {
    (k as f64 - (squares as f64 - 1.0) / 2.0) * (SQUARE + GAP)
}

/// A step wedge: one square (a `board` of one cell turned to face the eye) per intensity,
/// each labelled with its intensity and the display code the core wrote at its centre.
fn step_wedge(levels: &[(f64, String)], gamma: f64) -> Result<Image, String> {
    let mut s = wedge_stage(levels.len(), Shading::Faceted, gamma);
    for (k, (level, _)) in levels.iter().enumerate() {
        let mut o = solid(
            primitives::board(1, SQUARE, BoardCells::All),
            material(*level, (0.0, 1)),
            [90.0, 0.0, 0.0],
        );
        o.transform.translate = [square_x(k, levels.len()), 0.0, 0.0];
        s.objects.push(o);
    }
    let shot = shoot(&s)?;
    let mut labels = Image::new(shot.image.width, 26, PAPER);
    let centre = |k| (s.width as f64 / 2.0 + square_x(k, levels.len()) * PX) as i32;
    for (k, (_, name)) in levels.iter().enumerate() {
        let code = shot.image.rgb[(s.height / 2 * s.width) as usize + centre(k) as usize][0];
        labels.text_centred(centre(k), 1, name, INK);
        labels.text_centred(centre(k), 13, &code.to_string(), [255, 210, 90]);
    }
    Ok(stack(&[&shot.image, &labels], 0))
}

/// The linear intensity plot: a Gouraud strip whose left corners' normals are square to the
/// light (`S = 0`) and right corners' point at it (`S = 1`), so `S` rises linearly across it;
/// its display codes along the middle are plotted below (the compensation curve itself).
fn ramp(gamma: f64) -> Result<Image, String> {
    let mut s = wedge_stage(LINEAR_STEPS, Shading::Gouraud, gamma);
    let (x, y) = (
        square_x(LINEAR_STEPS - 1, LINEAR_STEPS) + SQUARE / 2.0,
        SQUARE / 2.0,
    );
    let corner = |v: u32, n: u32| Corner { v, n: Some(n) };
    let mesh = Mesh {
        positions: vec![[-x, -y, 0.0], [x, -y, 0.0], [x, y, 0.0], [-x, y, 0.0]],
        normals: vec![[-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]],
        faces: vec![vec![corner(0, 0), corner(1, 1), corner(2, 1), corner(3, 0)]],
    };
    s.objects
        .push(solid(mesh, material(1.0, (0.0, 1)), [0.0; 3]));
    let shot = shoot(&s)?;
    let curve = Curve {
        values: shot.scan_line(s.height / 2),
        color: [255, 210, 90],
    };
    let chart = plot(s.width, 100, &[curve], &[]);
    let mut axis = Image::new(s.width, 12, PAPER);
    let left = (s.width as f64 / 2.0 - x * PX) as i32;
    let right = (s.width as f64 / 2.0 + x * PX) as i32;
    axis.text(left, 1, "I = 0", INK);
    axis.text(right - text_width("I = 1") as i32, 1, "I = 1", INK);
    axis.text_centred(s.width as i32 / 2, 1, "display code vs I", INK);
    Ok(stack(&[&shot.image, &chart, &axis], 2))
}

/// A polished metal sphere (Phong) under the same compensation.
fn sphere(gamma: f64) -> Result<Image, String> {
    let mut s = stage(130, 130, 2.3, 0.0, Shading::Phong);
    s.lights = vec![light([-1.0, 1.0, 1.0])];
    s.ambient = 0.05;
    s.gamma = gamma;
    s.pixel_format = PixelFormat::Gray8;
    s.objects.push(solid(
        primitives::sphere(32, 16),
        material(0.8, POLISHED_METAL),
        [0.0; 3],
    ));
    Ok(shoot(&s)?.image)
}

fn figure(title: &str, gamma: f64) -> Result<Image, String> {
    let linear: Vec<(f64, String)> = (0..LINEAR_STEPS)
        .map(|k| {
            (
                k as f64 / (LINEAR_STEPS - 1) as f64,
                format!("{:.1}", k as f64 / 10.0),
            )
        })
        .collect();
    let halving: Vec<(f64, String)> = (0..HALVING_STEPS)
        .map(|k| {
            let d = 1u32 << (HALVING_STEPS - 1 - k);
            (
                1.0 / d as f64,
                if d == 1 {
                    "1".to_string()
                } else {
                    format!("1/{d}")
                },
            )
        })
        .collect();
    let rows = [
        Row::new(
            "(a) step wedge: intensity I in equal steps; display code below",
            vec![Cell::new(step_wedge(&linear, gamma)?, "")],
        ),
        Row::new(
            "(a) the thesis' wedge: I halves from square to square, right to left",
            vec![Cell::new(step_wedge(&halving, gamma)?, "")],
        ),
        Row::new(
            "(b) linear intensity plot: I from 0 to 1 (a Gouraud strip)",
            vec![Cell::new(ramp(gamma)?, "")],
        ),
        Row::new(
            "with specular reflection: polished metal (W 0.7, n 6)",
            vec![Cell::new(sphere(gamma)?, "")],
        ),
    ];
    Ok(grid(title, &rows))
}

/// Figure A1.2 (linear density): compensated for a gamma-2.2 display, so the light it emits
/// is linear in the intensity `I` the shading computes (the thesis' own table).
pub fn fig_a1_2() -> Result<Image, String> {
    figure(
        "Figure A1.2 (linear density): gamma 2.2, light output linear in I",
        2.2,
    )
}

/// Figure A1.3 (linear subjective brightness): gamma 1.0, the code linear in `I`, no
/// compensation; on a gamma-2.2 display the light is about `I^2.2`, which looks roughly even
/// in brightness.
pub fn fig_a1_3() -> Result<Image, String> {
    figure(
        "Figure A1.3 (linear subjective brightness): gamma 1.0, code linear in I",
        1.0,
    )
}
