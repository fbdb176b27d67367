//! Coverage: the top-left rule, shared edges and fans (ASCII patterns on embedded-graphics'
//! `MockDisplay`, which panics on overdraw and on writes outside it), clipped and off-screen
//! triangles, and a property test that meshes sharing edges cover every pixel once.

use embedded_graphics::mock_display::MockDisplay;
use embedded_graphics::pixelcolor::{BinaryColor, Rgb565};
use phong::*;
use proptest::prelude::*;

/// A frame where one world unit is one pixel: world `(x, y)` lands on pixel coordinates
/// `(w/2 + x, h/2 - y)`.
fn pixel_frame(w: u16, h: u16) -> Frame {
    let lights = [Light::default()];
    Frame::new(&FrameSettings {
        width: w,
        height: h,
        camera: Camera {
            eye: [Coord::ZERO, Coord::ZERO, Coord::from_num(10)],
            target: [Coord::ZERO; 3],
            up: [Coord::ZERO, Coord::ONE, Coord::ZERO],
            projection: Projection::Orthographic {
                view_height: Coord::from_num(h),
            },
        },
        lights: &lights,
        ambient: Ratio::lit("0.1"),
        depth_range: [Coord::from_num(5), Coord::from_num(15)],
    })
    .unwrap()
}

/// A point at pixel coordinates `(px, py)` (y down) of a `w` x `h` pixel frame.
fn at(w: u16, h: u16, px: f32, py: f32) -> Point {
    [
        ObjCoord::from_num(px - w as f32 / 2.0),
        ObjCoord::from_num(h as f32 / 2.0 - py),
        ObjCoord::ZERO,
    ]
}

/// The same point in a mesh drawn with `scale`: object-space coordinates divided by it.
fn at_scaled(w: u16, h: u16, px: f32, py: f32, scale: f32) -> Point {
    let (x, y) = (px - w as f32 / 2.0, h as f32 / 2.0 - py);
    [
        ObjCoord::from_num(x / scale),
        ObjCoord::from_num(y / scale),
        ObjCoord::ZERO,
    ]
}

fn draw_mock(w: u16, h: u16, pts: &[Point], tris: &[[u16; 3]]) -> (MockDisplay<Rgb565>, Stats) {
    draw_mock_scaled(w, h, pts, tris, 1.0)
}

fn draw_mock_scaled(
    w: u16,
    h: u16,
    pts: &[Point],
    tris: &[[u16; 3]],
    scale: f32,
) -> (MockDisplay<Rgb565>, Stats) {
    let frame = pixel_frame(w, h);
    let mut display = MockDisplay::<Rgb565>::new();
    let c5 = Compensation::new(Gamma::from_num(2.2), 31);
    let c6 = Compensation::new(Gamma::from_num(2.2), 63);
    let material = Material::default();
    let object = Object {
        mesh: Mesh {
            positions: pts,
            normals: &[],
            triangles: tris,
        },
        transform: Transform {
            scale: [Coord::from_num(scale); 3],
            ..Transform::IDENTITY
        },
        material: &material,
        two_sided: false,
    };
    let stats = {
        // The format follows from the display's colour (Rgb565).
        let target = DisplayTarget::new(&mut display);
        let mut canvas = Canvas::new(target, Compensations::rgb565(&c5, &c6), None).unwrap();
        canvas
            .draw::<Exact>(&frame, &object, Shading::Faceted)
            .unwrap();
        canvas.stats
    };
    (display, stats)
}

fn binary(d: &MockDisplay<Rgb565>) -> MockDisplay<BinaryColor> {
    d.map(|_| BinaryColor::On)
}

#[test]
fn square_of_two_triangles_on_pixel_corners() {
    // Corners on pixel boundaries: the centres 0.5..3.5 are strictly inside.
    let (w, h) = (8, 8);
    let p = [
        at(w, h, 1.0, 1.0),
        at(w, h, 5.0, 1.0),
        at(w, h, 5.0, 5.0),
        at(w, h, 1.0, 5.0),
    ];
    // Counter-clockwise seen from the front (y up in the world): front faces.
    let (d, stats) = draw_mock(w, h, &p, &[[0, 3, 2], [0, 2, 1]]);
    binary(&d).assert_pattern(&[
        "        ", //
        " ####   ", " ####   ", " ####   ", " ####   ",
    ]);
    assert_eq!(stats.drawn, 2);
}

#[test]
fn top_left_rule_on_pixel_centres() {
    // Corners on pixel centres: centres on the top and left edges are covered, on the
    // bottom and right edges not, so a 4 x 4 square covers exactly 4 x 4 pixels.
    let (w, h) = (8, 8);
    let p = [
        at(w, h, 1.5, 1.5),
        at(w, h, 5.5, 1.5),
        at(w, h, 5.5, 5.5),
        at(w, h, 1.5, 5.5),
    ];
    let (d, _) = draw_mock(w, h, &p, &[[0, 3, 2], [0, 2, 1]]);
    binary(&d).assert_pattern(&[
        "        ", //
        " ####   ", " ####   ", " ####   ", " ####   ",
    ]);
}

#[test]
fn fan_around_a_pixel_centre_covers_each_pixel_once() {
    // Eight triangles around a centre vertex at a pixel centre; MockDisplay panics on any
    // pixel written twice.
    let (w, h) = (12, 12);
    let c = (6.5f32, 6.5f32);
    let ring: Vec<(f32, f32)> = vec![
        (2.5, 2.5),
        (6.5, 1.5),
        (10.5, 2.5),
        (11.5, 6.5),
        (10.5, 10.5),
        (6.5, 11.5),
        (2.5, 10.5),
        (1.5, 6.5),
    ];
    let mut p = vec![at(w, h, c.0, c.1)];
    p.extend(ring.iter().map(|&(x, y)| at(w, h, x, y)));
    // Ring order runs clockwise on screen; the fan triangles (centre, next, this) are
    // counter-clockwise, front-facing.
    let tris: Vec<[u16; 3]> = (0..8)
        .map(|i| [0, 1 + ((i + 1) % 8) as u16, 1 + i as u16])
        .collect();
    let (d, stats) = draw_mock(w, h, &p, &tris);
    assert_eq!(
        stats.culled_back, 0,
        "fan triangles must all face the camera"
    );
    // The octagon's coverage by the contract's rule, worked out separately with exact
    // rationals (edge functions on the boundary, ties kept on top and left edges).
    binary(&d).assert_pattern(&[
        "            ",
        "            ",
        "  ########  ",
        "  ######### ",
        "  ######### ",
        "  ######### ",
        " ########## ",
        "  ######### ",
        "  ######### ",
        "  ######### ",
        "  ########  ",
    ]);
}

#[test]
fn clipped_and_off_screen_triangles() {
    let (w, h) = (6, 4);
    // Reaches far past the right and bottom edges: MockDisplay panics on a write outside.
    let s = 64.0;
    let p = [
        (2.0, 1.0),
        (2.0, 900.0),
        (4000.0, 1.0),
        (-50.0, -50.0),
        (-40.0, -50.0),
        (-45.0, -40.0),
    ]
    .map(|(x, y)| at_scaled(w, h, x, y, s));
    let (d, stats) = draw_mock_scaled(w, h, &p, &[[0, 1, 2], [3, 5, 4]], s);
    binary(&d).assert_pattern(&[
        "      ", //
        "  ####", "  ####", "  ####",
    ]);
    assert_eq!(stats.culled_offscreen, 1);
    assert_eq!(stats.drawn, 1);
}

#[test]
fn back_faces_are_culled() {
    let (w, h) = (6, 6);
    let p = [at(w, h, 1.0, 1.0), at(w, h, 5.0, 1.0), at(w, h, 1.0, 5.0)];
    // Clockwise seen from the camera: a back face.
    let (_, stats) = draw_mock(w, h, &p, &[[0, 1, 2]]);
    assert_eq!(stats.culled_back, 1);
    assert_eq!(stats.pixels, 0);
}

/// Counts writes per pixel.
struct Counter {
    w: u16,
    h: u16,
    hits: Vec<u8>,
}

impl SpanTarget<Gray8> for Counter {
    type Error = core::convert::Infallible;
    fn size(&self) -> (u16, u16) {
        (self.w, self.h)
    }
    fn fill_span<S: FnMut() -> u8>(
        &mut self,
        x: u16,
        y: u16,
        len: u16,
        mut shade: S,
    ) -> Result<(), Self::Error> {
        for i in 0..len {
            shade();
            self.hits[y as usize * self.w as usize + (x + i) as usize] += 1;
        }
        Ok(())
    }
}

/// `cases` cases from a fixed seed, unless `PROPTEST_RNG_SEED` names another.
fn fixed_seed(cases: u32) -> ProptestConfig {
    let seed = std::env::var("PROPTEST_RNG_SEED")
        .ok()
        .and_then(|s| s.parse().ok());
    ProptestConfig {
        rng_seed: proptest::test_runner::RngSeed::Fixed(seed.unwrap_or(0x9e37_79b9)),
        ..ProptestConfig::with_cases(cases)
    }
}

proptest! {
    // A fixed seed: the suite draws the same cases every run (PROPTEST_CASES and
    // PROPTEST_RNG_SEED override both for a longer or different run).
    #![proptest_config(fixed_seed(256))]

    /// A grid mesh with jittered interior vertices and a fixed rectangular border covers
    /// every pixel whose centre is inside the rectangle exactly once, and nothing else.
    #[test]
    fn grids_cover_their_silhouette_once(
        nx in 1usize..6, ny in 1usize..6,
        jitter in proptest::collection::vec((-0.3f32..0.3, -0.3f32..0.3), 49),
        x0 in 0.0f32..3.0, y0 in 0.0f32..3.0, cell in 1.5f32..7.0,
    ) {
        let (w, h) = (48u16, 48u16);
        let mut pts = Vec::new();
        for j in 0..=ny {
            for i in 0..=nx {
                let (mut x, mut y) = (x0 + i as f32 * cell, y0 + j as f32 * cell);
                if i > 0 && i < nx && j > 0 && j < ny {
                    let (jx, jy) = jitter[j * 7 + i];
                    x += jx * cell;
                    y += jy * cell;
                }
                // Snap to the core's sub-pixel grid so the expectation below is exact.
                let x = (x * 256.0).round() / 256.0;
                let y = (y * 256.0).round() / 256.0;
                pts.push(at(w, h, x, y));
            }
        }
        let id = |i: usize, j: usize| (j * (nx + 1) + i) as u16;
        let mut tris = Vec::new();
        for j in 0..ny {
            for i in 0..nx {
                // Counter-clockwise in the world (y up): front faces.
                tris.push([id(i, j), id(i, j + 1), id(i + 1, j + 1)]);
                tris.push([id(i, j), id(i + 1, j + 1), id(i + 1, j)]);
            }
        }
        // A jittered grid is a tiling only while every triangle keeps its orientation (a
        // folded grid overlaps itself and rightly covers some pixels twice).
        for t in &tris {
            let p: Vec<(f32, f32)> = t.iter().map(|&i| (pts[i as usize][0].to_num(), pts[i as usize][1].to_num())).collect();
            let area = (p[1].0 - p[0].0) * (p[2].1 - p[0].1) - (p[2].0 - p[0].0) * (p[1].1 - p[0].1);
            prop_assume!(area > 1e-3);
        }
        let frame = pixel_frame(w, h);
        let c = Compensation::new(Gamma::from_num(2.2), 255);
        let material = Material::default();
        let object = Object {
            mesh: Mesh { positions: &pts, normals: &[], triangles: &tris },
            transform: Transform::IDENTITY,
            material: &material,
            two_sided: false,
        };
        let counter = Counter { w, h, hits: vec![0; w as usize * h as usize] };
        let mut canvas = Canvas::new(counter, Compensations::uniform(&c), None).unwrap();
        canvas.draw::<Exact>(&frame, &object, Shading::Faceted).unwrap();
        let (rx0, ry0) = ((x0 * 256.0).round() / 256.0, (y0 * 256.0).round() / 256.0);
        let (rx1, ry1) = (((x0 + nx as f32 * cell) * 256.0).round() / 256.0, ((y0 + ny as f32 * cell) * 256.0).round() / 256.0);
        for y in 0..h as usize {
            for x in 0..w as usize {
                let (cx, cy) = (x as f32 + 0.5, y as f32 + 0.5);
                // Top-left rule on the rectangle: left and top edges in, right and bottom out.
                let inside = cx >= rx0 && cx < rx1 && cy >= ry0 && cy < ry1;
                let hits = canvas.target.hits[y * w as usize + x];
                prop_assert_eq!(hits, inside as u8, "pixel ({}, {})", x, y);
            }
        }
    }
}

/// A display that refuses every write after the first `ok` spans.
struct Flaky {
    ok: u32,
    spans: u32,
    pixels: u32,
}

impl embedded_graphics::geometry::OriginDimensions for Flaky {
    fn size(&self) -> embedded_graphics::geometry::Size {
        embedded_graphics::geometry::Size::new(16, 16)
    }
}

impl embedded_graphics::draw_target::DrawTarget for Flaky {
    type Color = Rgb565;
    type Error = &'static str;
    fn draw_iter<I>(&mut self, pixels: I) -> Result<(), Self::Error>
    where
        I: IntoIterator<Item = embedded_graphics::Pixel<Rgb565>>,
    {
        if self.spans == self.ok {
            return Err("bus fault");
        }
        self.spans += 1;
        self.pixels += pixels.into_iter().count() as u32;
        Ok(())
    }
}

#[test]
fn a_display_error_stops_the_draw_and_comes_back() {
    let (w, h) = (16, 16);
    let frame = pixel_frame(w, h);
    let p = [
        at(w, h, 1.0, 1.0),
        at(w, h, 15.0, 1.0),
        at(w, h, 15.0, 15.0),
        at(w, h, 1.0, 15.0),
    ];
    let c5 = Compensation::new(Gamma::from_num(2.2), 31);
    let c6 = Compensation::new(Gamma::from_num(2.2), 63);
    let material = Material::default();
    let object = Object {
        mesh: Mesh {
            positions: &p,
            normals: &[],
            triangles: &[[0, 3, 2], [0, 2, 1]],
        },
        transform: Transform::IDENTITY,
        material: &material,
        two_sided: false,
    };
    let mut display = Flaky {
        ok: 5,
        spans: 0,
        pixels: 0,
    };
    let mut canvas = Canvas::new(
        DisplayTarget::new(&mut display),
        Compensations::rgb565(&c5, &c6),
        None,
    )
    .unwrap();
    let r = canvas.draw::<Exact>(&frame, &object, Shading::Faceted);
    assert_eq!(r, Err(DrawError::Target("bus fault")));
    // Only what the display took is counted; nothing was sent after the refusal.
    let stats = canvas.stats;
    assert_eq!(stats.spans, 5);
    assert_eq!(display.spans, 5);
    assert_eq!(stats.pixels, display.pixels);
    assert_eq!(
        DrawError::Target("bus fault").to_string(),
        "the display refused a span: bus fault"
    );
}
