//! The draw's working memory in the caller's RAM ([`phong::Scratch`]: the recent vertices
//! and the clipper's polygons) changes no picture and no counter: scenes whose triangles
//! reach past the guard band or a perspective camera's near plane, one- and two-sided, and
//! two that clip nothing, every model, both tiers, every pixel format, with and without
//! depth and a vertex cache, whole frames and bands. (What it changes is where that memory
//! lives, and so the stack of a draw: `firmware/bench.sh`.)

mod common;

use phong_sim::builtin;
use phong_sim::core_render::{render_plain, Drawing, TierChoice, VariantChoice};
use phong_sim::scene::{primitives, NormalMethod, Projection, Scene, Shading};

/// The scenes that clip: the sphere and the 12-sided cone cut by a perspective camera's
/// near plane (seen from inside when two-sided), and the sphere scaled so far past the
/// orthographic frame that its triangles reach past the guard band.
fn clipping_scenes() -> Vec<(String, Scene)> {
    let mut v = Vec::new();
    let small = |mut s: Scene| {
        s.width = 64;
        s.height = 48;
        s
    };
    for two_sided in [false, true] {
        // The eye 10 units out, the near plane 9.4 from it: the front cap (nearest at 9) is
        // cut off.
        let mut near = small(builtin::demo(Shading::Phong));
        near.camera.projection = Projection::Perspective {
            fov_y_deg: 14.0,
            near: 9.4,
        };
        near.objects[0].two_sided = two_sided;
        v.push((format!("near-sphere two_sided={two_sided}"), near.clone()));
        near.objects[0].mesh = primitives::cone(12, true);
        near.objects[0].normals = NormalMethod::Average;
        v.push((format!("near-cone two_sided={two_sided}"), near));
        // A sphere of radius 3000 whose front touches the origin: the frame (2.4 units
        // high) sees a little of its front triangles, which reach far past the guard band.
        let mut guard = small(builtin::demo(Shading::Phong));
        guard.objects[0].transform.scale = [3000.0; 3];
        guard.objects[0].transform.translate = [0.3, -0.2, -3000.0];
        guard.objects[0].two_sided = two_sided;
        v.push((format!("guard-band two_sided={two_sided}"), guard));
    }
    v
}

/// Scenes that clip nothing: the demo sphere and the 12-sided cone, in the frame.
fn unclipped_scenes() -> Vec<(String, Scene)> {
    let mut sphere = builtin::demo(Shading::Phong);
    sphere.width = 64;
    sphere.height = 48;
    let mut cone = sphere.clone();
    cone.objects[0].mesh = primitives::cone(12, true);
    cone.objects[0].normals = NormalMethod::Average;
    vec![("sphere".into(), sphere), ("cone".into(), cone)]
}

#[test]
fn a_scratch_changes_no_picture_and_no_counter() {
    let mut compared = 0;
    let unclipped: Vec<String> = unclipped_scenes().into_iter().map(|(n, _)| n).collect();
    let scenes = clipping_scenes().into_iter().chain(unclipped_scenes());
    for (name, scene, core) in common::every_model_and_format(scenes.collect()) {
        let (model, format) = (scene.shading, scene.pixel_format);
        let clips = !unclipped.contains(&name);
        for tier in [TierChoice::Exact, TierChoice::Fast] {
            // A whole frame with and without a vertex cache (without one, the recent
            // vertices are in the scratch), and bands (without a cache).
            for (depth, cache, bands) in [
                (true, true, None),
                (false, false, None),
                (true, false, Some(7)),
                (false, false, Some(16)),
            ] {
                let how = |scratch, variants| Drawing {
                    depth,
                    cache,
                    index: false,
                    bands,
                    two_buffers: false,
                    loop_choice: true,
                    diffuse: false,
                    scratch,
                    variants,
                };
                let label = format!(
                    "{name} {model:?} {format:?} {tier:?} depth {depth} cache {cache} {bands:?}"
                );
                let runtime = VariantChoice::Runtime;
                let (want, ws) = render_plain(&scene, &core, tier, how(false, runtime)).unwrap();
                let (got, gs) = render_plain(&scene, &core, tier, how(true, runtime)).unwrap();
                // The scene does what it is here for: triangles clipped or not, pieces drawn.
                assert!(
                    (ws.clipped > 0) == clips && ws.pixels > 0,
                    "{label}: {ws:?}"
                );
                assert_eq!(gs, ws, "{label}: counters");
                let first = got.iter().zip(&want).position(|(a, b)| a != b);
                assert!(got == want, "{label}: first differing pixel {first:?}");
                // The same with the loops for one light (the scenes have one): a
                // perspective draw's shaders then hold one light's steppers.
                let one = VariantChoice::OneLight;
                let (got, gs) = render_plain(&scene, &core, tier, how(true, one)).unwrap();
                assert_eq!(gs, ws, "{label}: counters, one light");
                assert!(got == want, "{label}: one light");
                compared += 1;
            }
        }
    }
    // Eight scenes, four models, three formats, two tiers, four ways.
    assert_eq!(compared, 8 * 4 * 3 * 2 * 4);
}
