//! The per-piece loop choice ([`phong::Canvas::loop_choice`]) changes no pixel: every built-in
//! scene under every model, tier, pixel format, with and without depth, drawn with the choice
//! on and off; and triangles whose vertex normals sit on either side of the unlit margin, on
//! spans as long as a frame allows, where the rounding the margin covers is largest.

mod common;

use common::Strict;
use phong::*;
use phong_sim::builtin::{self, MODELS};
use phong_sim::convert::CoreScene;
use phong_sim::core_render::{render_plain, Drawing, TierChoice};
use phong_sim::scene::PixelFormat as Format;

#[test]
fn the_choice_changes_no_pixel_of_any_builtin_scene() {
    let mut failures = Vec::new();
    let mut solid = [0u32; 4];
    for (name, base) in builtin::scenes() {
        for (m, model) in MODELS.into_iter().enumerate() {
            for format in [Format::Rgb888, Format::Rgb565, Format::Gray8] {
                let mut scene = base.clone();
                scene.shading = model;
                scene.pixel_format = format;
                let core = CoreScene::new(&scene).unwrap();
                for tier in [TierChoice::Exact, TierChoice::Fast] {
                    for depth in [true, false] {
                        let how = |loop_choice| Drawing {
                            depth,
                            cache: true,
                            index: false,
                            bands: None,
                            two_buffers: false,
                            loop_choice,
                        };
                        let (on, son) = render_plain(&scene, &core, tier, how(true)).unwrap();
                        let (off, soff) = render_plain(&scene, &core, tier, how(false)).unwrap();
                        let label = format!("{name} {model:?} {format:?} {tier:?} depth {depth}");
                        if on != off {
                            let first = on.iter().zip(&off).position(|(a, b)| a != b);
                            failures.push(format!("{label}: first differing pixel {first:?}"));
                        }
                        if (Stats { solid: 0, ..son }) != soff || soff.solid != 0 {
                            failures.push(format!("{label}: counters {son:?} vs {soff:?}"));
                        }
                        solid[m] += son.solid;
                    }
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // The matrix exercises the choice in both smooth models (and faceted and Warnock, which
    // shade one colour a piece anyway, never take it).
    let at = |model| MODELS.iter().position(|&m| m == model).unwrap();
    use phong_sim::scene::Shading as Model;
    assert!(solid[at(Model::Phong)] > 100, "{solid:?}");
    assert!(solid[at(Model::Gouraud)] > 100, "{solid:?}");
    assert_eq!(solid[at(Model::Faceted)] + solid[at(Model::Warnock)], 0);
}

/// One triangle across a `w x 8` frame (spans of up to `w` pixels), under one light along +z,
/// its vertex normals at `N.L = t` and azimuths 120 degrees apart: the picture (pixels
/// written and their hash, in drawing order) and counters with the loop choice on, and with
/// it off.
fn threshold_case(t: f64, w: u16, shading: Shading, fast: bool) -> [((u32, u64), Stats); 2] {
    let h = 8u16;
    // The view is 0.25 high and up to 128 wide (object coordinates stay within +-128): the
    // corners a little outside the frame's top and bottom, and its left and right ends.
    let view_height = 0.25;
    let half_width = view_height / 2.0 * w as f64 / h as f64;
    let positions: Vec<Point> = [(-1.0, -1.2), (1.0, -1.0), (0.0, 1.3)]
        .iter()
        .map(|&(x, y)| {
            [
                ObjCoord::from_num(x * half_width),
                ObjCoord::from_num(y * view_height / 2.0),
                ObjCoord::ZERO,
            ]
        })
        .collect();
    let s = (1.0 - t * t).sqrt();
    let normals: Vec<UnitVec> = (0..3)
        .map(|k| {
            let a = (k as f64 * 120.0 + 10.0).to_radians();
            [
                Unit::from_num(s * a.cos()),
                Unit::from_num(s * a.sin()),
                Unit::from_num(t),
            ]
        })
        .collect();
    let triangles = [[0u16, 1, 2]];
    let lights = [Light {
        direction: [Coord::ZERO, Coord::ZERO, Coord::ONE],
        intensity: Ratio::ONE,
    }];
    let frame = Frame::new(&FrameSettings {
        width: w,
        height: h,
        camera: Camera {
            eye: [Coord::ZERO, Coord::ZERO, Coord::from_num(2)],
            target: [Coord::ZERO; 3],
            up: [Coord::ZERO, Coord::ONE, Coord::ZERO],
            projection: Projection::Orthographic {
                view_height: Coord::from_num(view_height),
            },
        },
        lights: &lights,
        ambient: Ratio::lit("0.1"),
        depth_range: [Coord::ZERO, Coord::from_num(10)],
    })
    .unwrap();
    let material = Material::new(
        [Ratio::lit("0.8"); 3],
        Ratio::lit("0.5"),
        8,
        Reflectance::Constant,
    );
    let object = Object {
        mesh: Mesh {
            positions: &positions,
            normals: &normals,
            triangles: &triangles,
        },
        transform: Transform::IDENTITY,
        material: &material,
        two_sided: false,
    };
    let c5 = Compensation::new(Gamma::lit("2.2"), 31);
    let c6 = Compensation::new(Gamma::lit("2.2"), 63);
    let draw = |choose: bool| {
        let mut canvas = Canvas::new(Strict::new(w, h), Compensations::rgb565(&c5, &c6), None)
            .unwrap()
            .loop_choice(choose);
        if fast {
            canvas.draw::<Fast>(&frame, &object, shading).unwrap();
        } else {
            canvas.draw::<Exact>(&frame, &object, shading).unwrap();
        }
        ((canvas.target.written, canvas.target.sum), canvas.stats)
    };
    [draw(true), draw(false)]
}

#[test]
fn triangles_at_the_unlit_margin() {
    // The proof needs N.L <= -2^-10 at every vertex normal; the test (16-bit products, off
    // by below 2^-10.4, with unit vectors below 2^-11.4) takes N.L <= -2^-9.
    let m = 2f64.powi(-9);
    for w in [64u16, 4096] {
        for fast in [false, true] {
            for (t, solid) in [
                (-0.5, true),
                (-m * 1.2, true),
                (-m * 0.8, false),
                (-m / 2.0, false),
                (-m / 128.0, false),
                (0.0, false),
                (m, false),
            ] {
                let [(on, son), (off, soff)] = threshold_case(t, w, Shading::Phong, fast);
                let label = format!("N.L {t:e}, width {w}, fast {fast}");
                assert!(son.pixels > 0, "{label}: nothing drawn");
                assert_eq!(on, off, "{label}: pictures differ");
                assert_eq!(son.solid, solid as u32, "{label}");
                assert_eq!(soff.solid, 0, "{label}");
            }
        }
    }
    // Gouraud takes it wherever the three vertex shades are equal, lit or not: here every
    // corner has the same N.L and N.V, so the same shade.
    for (t, solid) in [(-0.5, true), (-m / 64.0, true), (m, true), (0.5, true)] {
        let [(on, son), (off, _)] = threshold_case(t, 256, Shading::Gouraud, true);
        assert_eq!(on, off, "Gouraud, N.L {t:e}");
        assert_eq!(son.solid, solid as u32, "Gouraud, N.L {t:e}");
    }
}
