//! Figures 4.7 (the 12-sided cone) and 4.12 (the molecule), each under several shading
//! models with the same model and lighting.

use super::sheet::{grid, Cell, Image, Row};
use super::{light, shoot_each, solid, stage, POLISHED_METAL};
use crate::scene::{primitives, Material, PixelFormat, Reflectance, Shading};

/// Figure 4.7: a 12-sided cone, faceted, Gouraud and improved (Phong) shading.
pub fn fig_4_7() -> Result<Image, String> {
    let mut s = stage(170, 170, 2.9, 20.0, Shading::Phong);
    s.lights = vec![light([-1.0, 0.6, 0.8])];
    let (specular, exponent) = POLISHED_METAL;
    let metal = Material {
        color: [0.55; 3],
        specular,
        exponent,
        reflectance: Reflectance::Constant,
    };
    s.objects
        .push(solid(primitives::cone(12, true), metal, [0.0, 8.0, 0.0]));
    let models = [Shading::Faceted, Shading::Gouraud, Shading::Phong];
    let names = [
        "(a) faceted shading",
        "(b) Gouraud shading",
        "(c) improved shading",
    ];
    let cells = shoot_each(&s, &models)?
        .into_iter()
        .zip(names)
        .map(|(img, n)| Cell::new(img, n))
        .collect();
    let title = "Figure 4.7: a 12-sided cone rendered by different shading techniques (W 0.7, n 6)";
    Ok(grid(title, &[Row::new("", cells)]))
}

/// Figure 4.12: a molecule (a centre atom and four smaller ones, 12 x 6 spheres) under the
/// faceted, Warnock, Gouraud and Phong models, light from the upper right.
pub fn fig_4_12() -> Result<Image, String> {
    let mut s = stage(160, 160, 2.3, 0.0, Shading::Phong);
    s.pixel_format = PixelFormat::Rgb888;
    s.lights = vec![light([1.0, 1.0, 1.0])];
    let atoms = primitives::default_atoms();
    let shine = |color| Material {
        color,
        specular: 0.5,
        exponent: 10,
        reflectance: Reflectance::Constant,
    };
    let turn = [12.0, -18.0, 0.0];
    s.objects.push(solid(
        primitives::molecule(&atoms[..1], 12, 6),
        shine([0.85, 0.3, 0.2]),
        turn,
    ));
    s.objects.push(solid(
        primitives::molecule(&atoms[1..], 12, 6),
        shine([0.75, 0.78, 0.85]),
        turn,
    ));
    let models = [
        Shading::Faceted,
        Shading::Warnock,
        Shading::Gouraud,
        Shading::Phong,
    ];
    let names = [
        "faceted",
        "Warnock (light at eye)",
        "Gouraud",
        "Phong (improved)",
    ];
    let cells = shoot_each(&s, &models)?
        .into_iter()
        .zip(names)
        .map(|(img, n)| Cell::new(img, n))
        .collect();
    Ok(grid(
        "Figure 4.12: molecule with different shading techniques (W 0.5, n 10)",
        &[Row::new("", cells)],
    ))
}
