//! The per-piece loop choice ([`phong::Canvas::loop_choice`]) changes no pixel: every built-in
//! scene under every model, tier, pixel format, with and without depth, drawn with the choice
//! on (with and without the plain loop's colour table, [`phong::DiffuseTable`]) and off; and triangles whose vertex normals sit on either side of the unlit margin, on
//! spans as long as a frame allows, where the rounding the margin covers is largest.

mod common;

use common::Strict;
use phong::*;
use phong_sim::builtin::{self, MODELS};
use phong_sim::core_render::{render_plain, Drawing, TierChoice, VariantChoice};

#[test]
fn the_choice_changes_no_pixel_of_any_builtin_scene() {
    let mut failures = Vec::new();
    let mut solid = [0u32; 4];
    let mut plain = [0u32; 4];
    use phong_sim::scene::Shading as Model;
    for (name, scene, core) in common::every_model_and_format(builtin::scenes()) {
        let (model, format) = (scene.shading, scene.pixel_format);
        let m = MODELS.iter().position(|&x| x == model).unwrap();
        for tier in [TierChoice::Exact, TierChoice::Fast] {
            for depth in [true, false] {
                let how = |loop_choice, diffuse| Drawing {
                    depth,
                    cache: true,
                    index: false,
                    bands: None,
                    two_buffers: false,
                    loop_choice,
                    diffuse,
                    scratch: false,
                    variants: VariantChoice::Runtime,
                };
                let (on, son) = render_plain(&scene, &core, tier, how(true, false)).unwrap();
                let (off, soff) = render_plain(&scene, &core, tier, how(false, false)).unwrap();
                // The plain loop with its colours from a table: the same again.
                let (tab, stab) = render_plain(&scene, &core, tier, how(true, true)).unwrap();
                let label = format!("{name} {model:?} {format:?} {tier:?} depth {depth}");
                for (got, what) in [(&on, "on"), (&tab, "on, with a diffuse table")] {
                    if *got != off {
                        let first = got.iter().zip(&off).position(|(a, b)| a != b);
                        failures.push(format!("{label} {what}: first differing pixel {first:?}"));
                    }
                }
                if stab != son {
                    failures.push(format!(
                        "{label}: counters {son:?} vs {stab:?} with a table"
                    ));
                }
                let unchosen = Stats {
                    solid: 0,
                    plain: 0,
                    ..son
                };
                if unchosen != soff || soff.solid != 0 || soff.plain != 0 {
                    failures.push(format!("{label}: counters {son:?} vs {soff:?}"));
                }
                solid[m] += son.solid;
                plain[m] += son.plain;
                if son.plain > 0 && model != Model::Phong {
                    failures.push(format!("{label}: a plain loop outside Phong"));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // The matrix exercises the choice in both smooth models (and faceted and Warnock, which
    // shade one colour a piece anyway, never take it).
    let at = |model| MODELS.iter().position(|&m| m == model).unwrap();
    assert!(solid[at(Model::Phong)] > 100, "{solid:?}");
    // And the plain loop (fast Phong only) in many pieces.
    println!("solid {solid:?}, plain {plain:?}");
    assert!(plain[at(Model::Phong)] > 200, "{plain:?}");
    assert!(solid[at(Model::Gouraud)] > 100, "{solid:?}");
    assert_eq!(solid[at(Model::Faceted)] + solid[at(Model::Warnock)], 0);
}

/// One triangle across a `w x 8` frame (spans of up to `w` pixels), under one light along +z,
/// its vertex normals at `N.L = t` and azimuths 120 degrees apart: the picture (pixels
/// written and their hash, in drawing order) and counters with the loop choice on, and with
/// it off.
fn threshold_case(t: f64, w: u16, shading: Shading, fast: bool) -> [((u32, u64), Stats); 2] {
    let s = (1.0 - t * t).sqrt();
    let normals = core::array::from_fn(|k| {
        let a = (k as f64 * 120.0 + 10.0).to_radians();
        [s * a.cos(), s * a.sin(), t]
    });
    let material = Material::new(
        [Ratio::lit("0.8"); 3],
        Ratio::lit("0.5"),
        8,
        Reflectance::Constant,
    );
    one_triangle(normals, &material, w, shading, fast)
}

/// One triangle across a `w x 8` frame (spans of up to `w` pixels) with the vertex normals
/// `normals` and the material `material`, under one light along +z (orthographic, so `L =
/// V`): the picture and counters with the loop choice on, and with it off.
fn one_triangle(
    normals: [[f64; 3]; 3],
    material: &Material,
    w: u16,
    shading: Shading,
    fast: bool,
) -> [((u32, u64), Stats); 2] {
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
    let normals: Vec<UnitVec> = normals.iter().map(|n| n.map(Unit::from_num)).collect();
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
    let object = Object {
        mesh: Mesh {
            positions: &positions,
            normals: &normals,
            triangles: &triangles,
        },
        transform: Transform::IDENTITY,
        material,
        two_sided: false,
    };
    let c5 = Compensation::new(Gamma::lit("2.2"), 31);
    let c6 = Compensation::new(Gamma::lit("2.2"), 63);
    let draw = |choose: bool, table: Option<&mut DiffuseTable<Rgb565Le>>| {
        let mut canvas = Canvas::new(Strict::new(w, h), Compensations::rgb565(&c5, &c6), None)
            .unwrap()
            .loop_choice(choose);
        if let Some(t) = table {
            canvas = canvas.with_diffuse_table(t);
        }
        if fast {
            canvas.draw::<Fast>(&frame, &object, shading).unwrap();
        } else {
            canvas.draw::<Exact>(&frame, &object, shading).unwrap();
        }
        ((canvas.target.written, canvas.target.sum), canvas.stats)
    };
    let on = draw(true, None);
    // The plain loop with its colours from a table gives the same pixels, at the margins too.
    let mut table = DiffuseTable::new();
    let (picture, stats) = draw(true, Some(&mut table));
    assert_eq!(picture, on.0, "with a diffuse table");
    assert_eq!(stats, on.1);
    // (Made by a fast Phong draw that has a plain piece: Rgb565 always fits.)
    let tabled = fast && shading == Shading::Phong && stats.plain > 0;
    assert!(!tabled || table.made(), "{stats:?}");
    [on, draw(false, None)]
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

/// The plain loop (Phong without its specular term) is taken where the highlight provably
/// adds nothing and the picture is the same: triangles whose largest `R.V` (worked out in f64
/// over the triangle) sits on either side of the proof's bound `T = cut - 2^-7`, flat and
/// curved, for both specular kinds and three exponents, on spans of 64 and 4 096 pixels, in
/// both tiers. The fast tier's cut is its power table's (`PowTable::cut`, exact); the exact
/// tier's is where `W I x^n` drops below 2^-24 (its Q8.24 sum's LSB), here worked out in f64,
/// so its side of the test keeps 0.01 clear of it. Below `T` (by `2^-8` in the fast tier) it
/// must be taken; at or above `T`, never.
#[test]
fn triangles_at_the_highlight_bound() {
    let unit = |v: [f64; 3]| {
        let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        v.map(|c| c / l)
    };
    // With L = V = +z, R.V = 2 z^2 - 1 for a unit normal of z component z.
    let max_rv = |n: &[[f64; 3]; 3]| {
        let mut worst = f64::MIN;
        let steps = 32;
        for i in 0..=steps {
            for j in 0..=steps - i {
                let w = [i as f64, j as f64, (steps - i - j) as f64];
                let v = unit(core::array::from_fn(|c| {
                    (0..3).map(|k| w[k] * n[k][c]).sum()
                }));
                worst = worst.max(2.0 * v[2] * v[2] - 1.0);
            }
        }
        worst
    };
    let mut counts = [[0u32; 2]; 2];
    for (exponent, reflectance) in [
        (8, Reflectance::Constant),
        (24, Reflectance::Fresnel),
        (3, Reflectance::Constant),
    ] {
        let material = Material::new(
            [Ratio::lit("0.8"); 3],
            Ratio::lit("0.5"),
            exponent,
            reflectance,
        );
        for fast in [true, false] {
            let (cut, slack) = if fast {
                let cut = phong::rom::pow::PowTable::new(exponent as u32).cut() as f64 / 32768.0;
                (cut, 2f64.powi(-8))
            } else {
                // The largest specular weight: W, or W + (1 - W) for Fresnel; the light is 1.
                let w = if reflectance == Reflectance::Fresnel {
                    1.0
                } else {
                    0.5
                };
                ((2f64.powi(-24) / w).powf(1.0 / exponent as f64), 0.01)
            };
            let t = cut - 256.0 / 32768.0;
            for d in [-0.03, -0.012, -0.0045, -0.003, 0.0, 0.001, 0.012, 0.03] {
                // The z component where R.V = T + d (none past the pole).
                let rv = (t + d).min(0.999);
                let z = ((1.0 + rv) / 2.0).sqrt();
                let tilted = |z: f64, a: f64| {
                    let s = (1.0 - z * z).sqrt();
                    [s * a.to_radians().cos(), s * a.to_radians().sin(), z]
                };
                for spread in [0.0, 0.02, 0.08] {
                    // One vertex at z, the others tilted away from the light (smaller z), a
                    // little to either side: the largest R.V is at or near the first vertex.
                    let normals = [
                        tilted(z, 0.0),
                        tilted(z - spread, -10.0 * spread),
                        tilted(z - spread / 2.0, 10.0 * spread),
                    ];
                    let worst = max_rv(&normals);
                    for w in [64u16, 4096] {
                        let [(on, son), (off, soff)] =
                            one_triangle(normals, &material, w, Shading::Phong, fast);
                        let label = format!(
                            "n {exponent} {reflectance:?}, fast {fast}, R.V up to T {:+e}, spread {spread}, width {w}",
                            worst - t
                        );
                        assert!(son.pixels > 0, "{label}: nothing drawn");
                        assert_eq!(on, off, "{label}: pictures differ");
                        assert_eq!(soff.plain, 0, "{label}");
                        if worst < t - slack {
                            assert_eq!(son.plain, 1, "{label}: not taken");
                            counts[fast as usize][0] += 1;
                        } else if worst >= t + if fast { 0.0 } else { slack } {
                            assert_eq!(son.plain, 0, "{label}: taken");
                            counts[fast as usize][1] += 1;
                        }
                    }
                }
            }
        }
    }
    // Both outcomes in both tiers, many times.
    assert!(counts.iter().flatten().all(|&n| n >= 20), "{counts:?}");
}
