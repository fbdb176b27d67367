//! A draw built for fewer loops ([`phong::Variants`]) draws what it builds bit for bit as the
//! draw with every loop ([`phong::Shading`]), and refuses the rest: every built-in scene,
//! every model, both tiers, every pixel format, whole frames and bands. (Each refusal's
//! reason, through the public API: `tests/errors.rs`.)

mod common;

use phong::Stats;
use phong_sim::builtin;
use phong_sim::core_render::{render_plain, Drawing, TierChoice, VariantChoice};
use phong_sim::scene::{Projection, Reflectance, Scene, Shading};

/// What [`phong_sim::core_render::Lean`] refuses in a Phong `scene`, as `phong::Unbuilt`'s
/// name, or `None` when it draws it: orthographic, one light, every material with a constant
/// specular term and `W > 0` (the frame's needs first, then each object's in order). No
/// built-in scene reaches past the guard band, so none needs the clipper Lean leaves out.
fn lean_refuses(scene: &Scene) -> Option<&'static str> {
    if !matches!(scene.camera.projection, Projection::Orthographic { .. }) {
        return Some("Perspective");
    }
    if scene.lights.len() != 1 {
        return Some("LightCount");
    }
    scene
        .objects
        .iter()
        .find_map(|o| match o.material.reflectance {
            Reflectance::Fresnel => Some("Fresnel"),
            Reflectance::Constant if o.material.specular == 0.0 => Some("NoSpecular"),
            Reflectance::Constant => None,
        })
}

#[test]
fn narrower_builds_draw_the_same_pictures() {
    let (mut lean, mut refused, mut compared) = (0, 0, 0);
    let (mut one_light, mut persp_one_light) = (0, 0);
    let perspective = |s: &Scene| matches!(s.camera.projection, Projection::Perspective { .. });
    for (name, scene, core) in common::every_model_and_format(builtin::scenes()) {
        let (model, format) = (scene.shading, scene.pixel_format);
        for tier in [TierChoice::Exact, TierChoice::Fast] {
            for bands in [None, Some(7)] {
                let how = |variants| Drawing {
                    depth: true,
                    cache: bands.is_none(),
                    index: bands.is_some(),
                    bands,
                    two_buffers: false,
                    loop_choice: true,
                    diffuse: bands.is_none(),
                    scratch: false,
                    variants,
                };
                let label = format!("{name} {model:?} {format:?} {tier:?} bands {bands:?}");
                let all = render_plain(&scene, &core, tier, how(VariantChoice::Runtime)).unwrap();
                let only = render_plain(&scene, &core, tier, how(VariantChoice::Only));
                assert!(only.as_ref().ok() == Some(&all), "{label}: phong::only");
                // The loops for one light: the same picture (a perspective frame's shaders
                // are then other instances), or the refusal of another light count.
                let one = render_plain(&scene, &core, tier, how(VariantChoice::OneLight));
                if scene.lights.len() == 1 {
                    assert!(one.as_ref().ok() == Some(&all), "{label}: one light");
                    one_light += 1;
                    persp_one_light += usize::from(perspective(&scene));
                } else {
                    let want = match bands {
                        None => "NotBuilt(LightCount)",
                        Some(_) => "Draw(NotBuilt(LightCount))",
                    };
                    assert_eq!(one.err().map(|e| e.0).as_deref(), Some(want), "{label}");
                }
                compared += 1;
                // (Lean draws Phong whatever the scene says.)
                if model != Shading::Phong {
                    continue;
                }
                let narrow = render_plain(&scene, &core, tier, how(VariantChoice::Lean));
                match lean_refuses(&scene) {
                    None => {
                        // (Lean has no plain loop without a diffuse table, and the banded
                        // draws have none: their plain pieces run the full loop.)
                        let plainless =
                            |(p, s): &(Vec<[u8; 3]>, Stats)| (p.clone(), Stats { plain: 0, ..*s });
                        let narrow = narrow.expect("lean draws");
                        assert!(plainless(&narrow) == plainless(&all), "{label}: lean");
                        // (Rgb565's shades always fit the table; 8-bit ones often do not.)
                        let rgb565 = format!("{format:?}") == "Rgb565";
                        if bands.is_none() && rgb565 {
                            assert!(narrow == all, "{label}: lean, with a table");
                        }
                        lean += 1;
                    }
                    Some(why) => {
                        let want = match bands {
                            None => format!("NotBuilt({why})"),
                            Some(_) => format!("Draw(NotBuilt({why}))"),
                        };
                        let e = narrow.err().map(|e| e.0);
                        assert_eq!(e.as_deref(), Some(&*want), "{label}");
                        refused += 1;
                    }
                }
            }
        }
    }
    // The lean build both drew and refused: neither branch above is empty.
    // (36 and 24 with the built-in scenes of this commit.)
    assert!(
        lean >= 24 && refused >= 12,
        "{lean} drawn, {refused} refused"
    );
    assert_eq!(compared, 240);
    // Perspective scenes with one light among them (the shaders that change with the
    // build's light count).
    assert!(
        persp_one_light > 0 && one_light > persp_one_light,
        "{one_light} with one light, {persp_one_light} of them perspective"
    );
}
