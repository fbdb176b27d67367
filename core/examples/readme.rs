//! The README's example, compiled and run by `cargo test` (`tests/readme.rs` checks that the
//! README shows this file as it is): an octahedron in flash, drawn with Phong shading in
//! bands of 24 lines, each band handed on as a panel driver would take it.

use embedded_graphics::prelude::*;
use phong::prelude::*;

/// The mesh in flash: positions in Q8.24, unit normals in Q2.30, counter-clockwise triangles.
const ONE: i32 = 1 << 24;
static POSITIONS: [phong::Point; 6] = [
    [ObjCoord::from_bits(ONE), ObjCoord::ZERO, ObjCoord::ZERO],
    [ObjCoord::from_bits(-ONE), ObjCoord::ZERO, ObjCoord::ZERO],
    [ObjCoord::ZERO, ObjCoord::from_bits(ONE), ObjCoord::ZERO],
    [ObjCoord::ZERO, ObjCoord::from_bits(-ONE), ObjCoord::ZERO],
    [ObjCoord::ZERO, ObjCoord::ZERO, ObjCoord::from_bits(ONE)],
    [ObjCoord::ZERO, ObjCoord::ZERO, ObjCoord::from_bits(-ONE)],
];
const U: i32 = 1 << 30;
static NORMALS: [UnitVec; 6] = [
    [Unit::from_bits(U), Unit::ZERO, Unit::ZERO],
    [Unit::from_bits(-U), Unit::ZERO, Unit::ZERO],
    [Unit::ZERO, Unit::from_bits(U), Unit::ZERO],
    [Unit::ZERO, Unit::from_bits(-U), Unit::ZERO],
    [Unit::ZERO, Unit::ZERO, Unit::from_bits(U)],
    [Unit::ZERO, Unit::ZERO, Unit::from_bits(-U)],
];
static TRIANGLES: [[u16; 3]; 8] = [
    [0, 2, 4],
    [2, 1, 4],
    [1, 3, 4],
    [3, 0, 4],
    [2, 0, 5],
    [1, 2, 5],
    [3, 1, 5],
    [0, 3, 5],
];
static MESH: Mesh<'static> = Mesh {
    positions: &POSITIONS,
    normals: &NORMALS,
    triangles: &TRIANGLES,
};
// The compensation (gamma) tables and the material, built at compile time.
static C5: Compensation = Compensation::new(Gamma::lit("2.2"), 31);
static C6: Compensation = Compensation::new(Gamma::lit("2.2"), 63);
static MATERIAL: Material = Material::polished_metal();

const W: u16 = 240;
const H: u16 = 240;
const ROWS: u16 = 24;

/// Draws one frame; `pub` so that `tests/readme.rs` can run it.
pub fn main() -> Result<(), Box<dyn core::error::Error>> {
    let lights = [Light::new([
        Coord::from_num(-1),
        Coord::ONE,
        Coord::from_num(2),
    ])];
    let frame = Frame::new(&FrameSettings {
        width: W,
        height: H,
        camera: Camera {
            eye: [Coord::ZERO, Coord::ZERO, Coord::from_num(10)],
            target: [Coord::ZERO; 3],
            up: [Coord::ZERO, Coord::ONE, Coord::ZERO],
            projection: Projection::Orthographic {
                view_height: Coord::from_num(3),
            },
        },
        lights: &lights,
        ambient: Ratio::lit("0.1"),
        depth_range: [Coord::from_num(8), Coord::from_num(12)],
    })?;
    let turn = phong::Transform {
        rotate: [
            phong::Angle::from_degrees(-20),
            phong::Angle::from_degrees(30),
            phong::Angle::ZERO,
        ],
        ..phong::Transform::IDENTITY
    };
    let objects = [Object {
        mesh: MESH,
        transform: turn,
        material: &MATERIAL,
        two_sided: false,
    }];

    // One band of colour (11.5 KB) and depth (11.5 KB) instead of a whole frame of each.
    let mut pixels = [0u8; Framebuffer::<Rgb565Be>::bytes(W, ROWS)];
    let mut depth = [0u16; W as usize * ROWS as usize];
    let mut bands = Bands::<Rgb565Be>::new(Compensations::rgb565(&C5, &C6), ROWS, &mut pixels)
        .with_depth(&mut depth);
    let mut lit = 0;
    let stats = bands.draw::<Fast, core::convert::Infallible>(
        &frame,
        &objects,
        // Phong's loops alone in flash (`Shading::Phong` would link every model's).
        phong::only::Phong,
        |band| {
            // A board sends `band.pixels` (big-endian Rgb565) to the panel's lines
            // `band.first_row..band.first_row + band.rows` here, e.g. mipidsi's `set_pixels`.
            lit += band.pixels.chunks(2).filter(|p| p != &[0, 0]).count();
            Ok(())
        },
    )?;
    // embedded-graphics' own types stay usable next to phong's.
    let centre = Point::new(W as i32 / 2, H as i32 / 2);
    println!(
        "{lit} pixels lit around {centre:?}; {} shaded, {} bands",
        stats.pixels,
        H / ROWS
    );
    assert!(lit > 10_000);
    Ok(())
}
