//! `phong-sim bake` (`phong_sim::bake`): the committed baked model is what the baker makes of
//! its OBJ today, it draws the same picture from flash as `phong-sim render` draws of a scene
//! naming that OBJ, its arrays are the render path's own for every normal method, and every
//! bad input is a clear error.
//!
//! After a change of the model, the baker or the core's conversion, regenerate the committed
//! file from the repository root with
//!
//! ```text
//! cargo run -p phong-sim -- bake host-sim/tests/data/models/torus-knot.obj --normals average --scale 1 -o firmware/models/torus_knot.rs
//! ```

use phong::{
    Canvas, Compensation, Compensations, DepthBuffer, Exact, Fast, Frame, Framebuffer, Object,
    PixelFormat as _, Rgb565Be, Tier,
};
use phong_sim::bake::{self, BakeError, Options};
use phong_sim::convert::CoreScene;
use phong_sim::core_render::{self, TierChoice};
use phong_sim::scene::{self, NormalMethod, PixelFormat, Scene, Shading};
use std::path::{Path, PathBuf};

/// The committed baked model, as a firmware crate includes it.
mod baked {
    include!("../firmware/models/torus_knot.rs");
}

/// The test model, as named on the baker's command line (from the repository root).
const MODEL: &str = "host-sim/tests/data/models/torus-knot.obj";
/// Its baked copy.
const BAKED: &str = "firmware/models/torus_knot.rs";
/// A scene that draws the model with the normals the committed copy was baked with.
const SCENE: &str = "host-sim/tests/data/models/torus-knot.json";

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn model_text() -> String {
    std::fs::read_to_string(root().join(MODEL)).unwrap()
}

fn regenerate() -> String {
    format!(
        "cargo run -p phong-sim -- bake {MODEL} {} -o {BAKED}",
        Options::default().args()
    )
}

#[test]
fn committed_bake_is_what_the_baker_makes_today() {
    let baked = bake::bake_text(&model_text(), MODEL, BAKED, &Options::default()).unwrap();
    let committed = std::fs::read_to_string(root().join(BAKED)).unwrap_or_default();
    assert!(
        baked.source == committed,
        "{BAKED} is not what `phong-sim bake` makes of {MODEL} now; regenerate it from the \
         repository root with\n    {}",
        regenerate()
    );
    assert_eq!(baked.mesh.positions, baked::POSITIONS);
    assert_eq!(baked.mesh.normals, baked::NORMALS);
    assert_eq!(baked.mesh.triangles, baked::TRIANGLES);
    // A few thousand triangles, as the firmware example wants.
    assert_eq!(
        (baked::POSITIONS.len(), baked::TRIANGLES.len()),
        (1536, 3072)
    );
}

#[test]
fn bake_is_deterministic_and_the_file_path_bakes_the_same() {
    let opts = Options::default();
    let a = bake::bake_text(&model_text(), MODEL, BAKED, &opts).unwrap();
    let b = bake::bake_text(&model_text(), MODEL, BAKED, &opts).unwrap();
    assert_eq!(a, b);
    // Through the file (the CLI's path): only the names in the header differ.
    let (model, out) = (root().join(MODEL), PathBuf::from("out.rs"));
    let c = bake::bake_file(&model, &out, &opts).unwrap();
    assert_eq!(c.mesh, a.mesh);
    let named = a
        .source
        .replace(MODEL, &model.display().to_string())
        .replace(BAKED, "out.rs");
    assert_eq!(c.source, named);
}

fn scene_with(normals: NormalMethod) -> Scene {
    let mut s = scene::load_scene(&root().join(SCENE)).unwrap();
    for o in &mut s.objects {
        o.normals = normals;
    }
    s
}

/// The baked arrays are the render path's own (`CoreScene::new` of a scene naming the OBJ),
/// for every normal method: the same numbers, so the same pictures.
#[test]
fn baked_arrays_equal_the_render_paths_for_every_normal_method() {
    let text = model_text();
    for normals in [
        NormalMethod::Average,
        NormalMethod::Area,
        NormalMethod::Edges,
        NormalMethod::File,
    ] {
        let opts = Options {
            normals,
            ..Options::default()
        };
        let baked = bake::bake_text(&text, MODEL, BAKED, &opts).unwrap().mesh;
        let core = CoreScene::new(&scene_with(normals)).unwrap();
        let o = &core.objects[0];
        assert_eq!(baked.positions, o.positions, "{normals:?}");
        assert_eq!(baked.normals, o.normals, "{normals:?}");
        assert_eq!(baked.triangles, o.triangles, "{normals:?}");
    }
}

/// `MESH` drawn straight from the include, as firmware would (rgb565 framebuffer, depth
/// buffer, no vertex cache), with the scene's camera, lights, transform and material.
fn draw_baked<Ti: Tier>(scene: &Scene, core: &CoreScene) -> Vec<[u8; 3]> {
    let (w, h) = (core.width, core.height);
    let frame = Frame::new(&core.settings()).unwrap();
    let c5 = Compensation::new(core.gamma, 31);
    let c6 = Compensation::new(core.gamma, 63);
    let mut bytes = vec![0u8; Framebuffer::<Rgb565Be>::bytes(w, h)];
    let mut fb = Framebuffer::<Rgb565Be>::new(&mut bytes, w, h).unwrap();
    fb.clear(Rgb565Be::background(scene.background));
    let mut zbuf = vec![0u16; w as usize * h as usize];
    let mut depth = DepthBuffer::new(&mut zbuf, w, h).unwrap();
    depth.clear();
    let mut canvas = Canvas::new(fb, Compensations::rgb565(&c5, &c6), Some(depth)).unwrap();
    let converted = &core.objects[0];
    let object = Object {
        mesh: baked::MESH,
        transform: converted.transform,
        material: &converted.material,
        two_sided: converted.two_sided,
    };
    canvas
        .draw::<Ti>(&frame, &object, core_render::shading(scene.shading))
        .unwrap();
    let fb = canvas.target;
    let mut codes = Vec::with_capacity(w as usize * h as usize);
    for y in 0..h {
        for x in 0..w {
            codes.push(Rgb565Be::unpack(fb.pixel(x, y).unwrap()));
        }
    }
    codes
}

#[test]
fn baked_mesh_draws_what_phong_sim_render_draws() {
    let base = scene_with(NormalMethod::Average);
    assert_eq!(base.pixel_format, PixelFormat::Rgb565);
    for shading in [
        Shading::Faceted,
        Shading::Warnock,
        Shading::Gouraud,
        Shading::Phong,
    ] {
        let mut s = base.clone();
        s.shading = shading;
        let core = CoreScene::new(&s).unwrap();
        for tier in [TierChoice::Exact, TierChoice::Fast] {
            let rendered = core_render::render(&s, &core, tier).unwrap();
            let drawn = match tier {
                TierChoice::Exact => draw_baked::<Exact>(&s, &core),
                TierChoice::Fast => draw_baked::<Fast>(&s, &core),
            };
            let background = drawn[0];
            let covered = drawn.iter().filter(|&&c| c != background).count();
            assert!(
                covered > 15_000,
                "{shading:?} {tier:?}: {covered} pixels drawn"
            );
            let differ = (0..drawn.len())
                .filter(|&i| drawn[i] != rendered.codes[i])
                .count();
            assert_eq!(
                differ, 0,
                "{shading:?} {tier:?}: {differ} pixels differ between the baked MESH and \
                 `phong-sim render {SCENE}`"
            );
        }
    }
}

fn tiny(text: &str, opts: &Options) -> Result<bake::Baked, BakeError> {
    bake::bake_text(text, "tiny.obj", "tiny.rs", opts)
}

fn scaled(scale: f64) -> Options {
    Options {
        scale,
        ..Options::default()
    }
}

#[test]
fn a_coordinate_outside_q8_24_after_scale_is_named() {
    // The knot reaches x = 1.62 at its first vertex (its largest coordinate): times 100 is 162.
    let e = bake::bake_text(&model_text(), MODEL, BAKED, &scaled(100.0)).unwrap_err();
    let BakeError::OutOfRange {
        vertex,
        axis,
        value,
        ..
    } = e
    else {
        panic!("{e:?}");
    };
    assert_eq!((vertex, axis, value), (1, 'x', 1.62));
    let msg = e.to_string();
    for part in [
        MODEL,
        "vertex 1",
        "x = 1.62",
        "is 162",
        "--scale 100",
        "-128 <= x < 128",
    ] {
        assert!(msg.contains(part), "{msg:?} lacks {part:?}");
    }
    // The advice is right: below 128 / 1.62 = 79.012 fits.
    assert!(msg.contains("--scale must be below 79.0123"), "{msg}");
    assert!(bake::bake_text(&model_text(), MODEL, BAKED, &scaled(79.0)).is_ok());

    let tri = |x: &str| format!("v {x} 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\n");
    // Q8.24 holds -128 ..= 128 - 2^-24; a value that rounds to 128 does not fit.
    assert!(tiny(&tri("-128"), &Options::default()).is_ok());
    assert!(tiny(&tri("127.99999"), &Options::default()).is_ok());
    for (x, scale) in [
        ("128", 1.0),
        ("-128.00001", 1.0),
        ("127.99999999", 1.0),
        ("64", 2.0),
    ] {
        let e = tiny(&tri(x), &scaled(scale)).unwrap_err();
        assert!(
            matches!(
                e,
                BakeError::OutOfRange {
                    vertex: 1,
                    axis: 'x',
                    ..
                }
            ),
            "{x} x {scale}: {e:?}"
        );
    }
    // The third vertex's z, with a scale that overflows f64 itself.
    let e = tiny("v 0 0 0\nv 0 0 0\nv 0 0 1e300\nf 1 2 3\n", &scaled(1e300)).unwrap_err();
    assert!(
        matches!(
            e,
            BakeError::OutOfRange {
                vertex: 3,
                axis: 'z',
                ..
            }
        ),
        "{e:?}"
    );
    assert!(
        e.to_string()
            .contains("tiny.obj: vertex 3: z = 1e300 times --scale 1e300 is inf"),
        "{e}"
    );
}

#[test]
fn a_scale_that_is_not_a_positive_number_is_refused() {
    for s in [0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let e = tiny("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", &scaled(s)).unwrap_err();
        assert!(matches!(e, BakeError::Scale { .. }), "{s}: {e:?}");
        assert!(
            e.to_string().contains("must be a finite number above 0"),
            "{e}"
        );
    }
}

#[test]
fn an_empty_model_is_refused() {
    for text in [
        "",
        "# nothing\n",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\n",
        "o empty\nvn 0 0 1\n",
    ] {
        let e = tiny(text, &Options::default()).unwrap_err();
        assert_eq!(
            e,
            BakeError::Empty {
                file: "tiny.obj".into()
            },
            "{text:?}"
        );
        assert_eq!(
            e.to_string(),
            "tiny.obj: the model has no faces (no `f` lines)"
        );
    }
}

#[test]
fn a_bad_file_is_refused_with_the_loaders_message() {
    let out = Path::new("out.rs");
    let opts = Options::default();
    let missing = root().join("host-sim/tests/data/models/no-such-model.obj");
    let e = bake::bake_file(&missing, out, &opts).unwrap_err();
    let BakeError::Load(ref l) = e else {
        panic!("{e:?}")
    };
    assert_eq!(l.field, "(file)");
    assert!(
        e.to_string()
            .contains("no-such-model.obj: (file): cannot read the file"),
        "{e}"
    );

    let bad = |name: &str| root().join("host-sim/tests/data/bad").join(name);
    for (name, field, message) in [
        ("bad_number.obj", "line 3", "bad number `1.x`"),
        ("bad_index.obj", "line 4", "bad vertex index `three`"),
        (
            "index_range.obj",
            "line 5",
            "names vertex 30 but the file has 3",
        ),
        ("free_form.obj", "line 1", "free-form geometry"),
        ("empty.obj", "", "no faces"),
    ] {
        let e = bake::bake_file(&bad(name), out, &opts).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains(name) && msg.contains(field), "{name}: {msg}");
        assert!(msg.contains(message), "{name}: {msg}");
    }
    let dir = std::env::temp_dir().join(format!("phong-bake-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let latin1 = dir.join("latin1.obj");
    std::fs::write(&latin1, b"# caf\xe9\nv 0 0 0\n").unwrap();
    let e = bake::bake_file(&latin1, out, &opts).unwrap_err();
    assert!(e.to_string().contains("not UTF-8 text"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn file_normals_need_a_normal_at_every_corner() {
    let opts = Options {
        normals: NormalMethod::File,
        ..Options::default()
    };
    let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n\nf 1 2 3\n";
    let e = tiny(text, &opts).unwrap_err();
    assert_eq!(
        e,
        BakeError::NoNormal {
            file: "tiny.obj".into(),
            line: 7
        }
    );
    assert!(e
        .to_string()
        .contains("tiny.obj: line 7: --normals file needs a normal"));
    // The computed methods do not need them.
    assert!(tiny(text, &Options::default()).is_ok());
}

#[test]
fn more_than_65535_vertices_is_refused() {
    // With `file` normals every distinct position/normal pair is a vertex: 300 positions and
    // 219 normals name up to 65 700 of them, each corner k a new pair (k % 300, k / 300).
    let model = |corners: usize| {
        let mut t = String::new();
        for i in 0..300 {
            t += &format!("v {} {} 0\n", i % 17, i / 17);
        }
        for i in 0..219 {
            t += &format!("vn {} 1 1\n", i);
        }
        for f in 0..corners / 3 {
            t += "f";
            for k in 3 * f..3 * f + 3 {
                t += &format!(" {}//{}", k % 300 + 1, k / 300 + 1);
            }
            t += "\n";
        }
        scene::parse_obj_with_lines(&t, "many.obj").unwrap()
    };
    let opts = Options {
        normals: NormalMethod::File,
        ..Options::default()
    };
    let at_limit = bake::bake_mesh(&model(65_535), "many.obj", &opts).unwrap();
    assert_eq!(at_limit.positions.len(), scene::MAX_VERTICES);
    let too_many = model(65_538);
    let e = bake::bake_mesh(&too_many, "many.obj", &opts).unwrap_err();
    assert!(matches!(e, BakeError::Convert { .. }), "{e:?}");
    assert!(
        e.to_string()
            .contains("many.obj: more than 65535 vertices (the core indexes them with u16)"),
        "{e}"
    );
    // The render path refuses the same mesh (it once wrapped the 65 537th index to 0).
    let mut scene = scene_with(NormalMethod::File);
    scene.objects[0].mesh = too_many.mesh;
    let e = CoreScene::new(&scene).unwrap_err();
    assert_eq!(e.field, "objects[0].mesh");
    assert!(e.message.contains("more than 65535 vertices"), "{e}");
}

/// A coordinate past what the render path's power-of-two shift reaches (2^60 x 127) is an
/// error of the shared conversion, not a panic or a wrapped position.
#[test]
fn a_scene_mesh_too_large_to_shift_is_an_error() {
    let mut scene = scene_with(NormalMethod::Average);
    scene.objects[0].mesh =
        scene::parse_obj("v 0 0 0\nv 1e300 0 0\nv 0 1 0\nf 1 2 3\n", "huge.obj").unwrap();
    let e = CoreScene::new(&scene).unwrap_err();
    assert_eq!(e.field, "objects[0].mesh: vertex 2");
    assert!(e.message.contains("outside the core's object space"), "{e}");
}
