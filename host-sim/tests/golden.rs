//! Golden images: small scenes drawn by the fixed-point core (exact tier), compared exactly
//! (dimensions, colour type and every pixel byte) with the PNGs in `tests/golden/`.
//!
//! To regenerate them after a deliberate change of the core's output (then look at every
//! changed picture before committing it):
//!
//! ```text
//! PHONG_BLESS=1 cargo test -p phong-sim --test golden
//! ```
//!
//! which writes the PNGs instead of comparing. A mismatch leaves the picture the core drew
//! in the system's temporary folder (`phong-golden-NAME.png`) for a look side by side.

use phong_sim::builtin::{self, metal};
use phong_sim::convert::CoreScene;
use phong_sim::core_render::{self, TierChoice};
use phong_sim::png_out;
use phong_sim::scene::primitives::{self, BoardCells};
use phong_sim::scene::{
    Light, Material, NormalMethod, Object, PixelFormat, Projection, Reflectance, Scene, Shading,
    Transform,
};
use std::path::{Path, PathBuf};

/// Side of every golden image.
const SIZE: u32 = 48;

fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

fn blessing() -> bool {
    std::env::var("PHONG_BLESS").is_ok_and(|v| !v.is_empty() && v != "0")
}

fn small(mut s: Scene) -> Scene {
    s.width = SIZE;
    s.height = SIZE;
    s
}

/// The demo sphere (16 x 8) under `model`.
fn demo(model: Shading) -> Scene {
    small(builtin::demo(model))
}

/// A chequered board (two objects), two-sided, tipped so the camera sees its underside.
fn two_sided_board() -> Scene {
    let plate = |cells, gray: f64| Object {
        mesh: primitives::board(4, 2.0, cells),
        normals: NormalMethod::Average,
        transform: Transform {
            rotate_deg: [-60.0, 25.0, 0.0],
            ..Transform::default()
        },
        material: Material {
            color: [gray; 3],
            specular: 0.3,
            exponent: 8,
            reflectance: Reflectance::Constant,
        },
        two_sided: true,
    };
    let mut s = demo(Shading::Phong);
    s.objects = vec![
        plate(BoardCells::Dark, 0.15),
        plate(BoardCells::Light, 0.85),
    ];
    s.lights = vec![Light {
        direction: [0.3, -1.0, 0.6],
        intensity: 1.0,
    }];
    s
}

/// A 12-sided cone seen through a perspective camera, Gouraud.
fn perspective_cone() -> Scene {
    let mut s = builtin::one_object(
        SIZE,
        primitives::cone(12, true),
        NormalMethod::File,
        metal([0.6, 0.6, 0.9]),
        Shading::Gouraud,
    );
    s.objects[0].transform.rotate_deg = [-20.0, 15.0, 0.0];
    s.camera.eye = [0.0, 0.5, 5.0];
    s.camera.projection = Projection::Perspective {
        fov_y_deg: 32.0,
        near: 1.0,
    };
    s
}

/// An 8-sided cylinder in gray8, Phong.
fn gray8_cylinder() -> Scene {
    let mut s = builtin::one_object(
        SIZE,
        primitives::cylinder(8, true),
        NormalMethod::Average,
        metal([0.8, 0.7, 0.6]),
        Shading::Phong,
    );
    s.objects[0].transform = Transform {
        scale: [0.8; 3],
        rotate_deg: [25.0, 0.0, 10.0],
        ..Transform::default()
    };
    s.pixel_format = PixelFormat::Gray8;
    s
}

/// A Fresnel icosphere under two lights in rgb565, Phong.
fn rgb565_icosphere() -> Scene {
    let mut s = builtin::icosphere_fresnel(SIZE);
    s.pixel_format = PixelFormat::Rgb565;
    s.background = [20, 40, 60];
    s
}

/// Every golden scene: the file stem in `tests/golden/` and the scene.
fn scenes() -> Vec<(&'static str, Scene)> {
    vec![
        ("demo-faceted", demo(Shading::Faceted)),
        ("demo-warnock", demo(Shading::Warnock)),
        ("demo-gouraud", demo(Shading::Gouraud)),
        ("demo-phong", demo(Shading::Phong)),
        ("board-two-sided", two_sided_board()),
        ("cone-perspective", perspective_cone()),
        ("cylinder-gray8", gray8_cylinder()),
        ("icosphere-rgb565", rgb565_icosphere()),
    ]
}

/// The PNG `phong-sim render` would write for `scene`.
fn draw(scene: &Scene) -> Vec<u8> {
    let core = CoreScene::new(scene).expect("scene converts");
    let img = core_render::render(scene, &core, TierChoice::Exact).expect("core draws");
    assert_eq!(img.out_of_bounds, 0, "the core wrote outside the image");
    png_out::encode(img.width, img.height, img.format, &img.codes)
}

/// (width, height, colour type, pixel bytes) of a PNG.
fn decode(bytes: &[u8]) -> (u32, u32, png::ColorType, Vec<u8>) {
    let mut reader = png::Decoder::new(bytes).read_info().expect("PNG header");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("PNG data");
    buf.truncate(info.buffer_size());
    (info.width, info.height, info.color_type, buf)
}

/// `None` if `actual` matches the golden file `name`, else what differs.
fn compare(name: &str, actual: &[u8]) -> Option<String> {
    let path = golden_dir().join(format!("{name}.png"));
    let Ok(expected) = std::fs::read(&path) else {
        return Some(format!(
            "{}: missing (PHONG_BLESS=1 cargo test -p phong-sim --test golden)",
            path.display()
        ));
    };
    let (ew, eh, ec, ep) = decode(&expected);
    let (aw, ah, ac, ap) = decode(actual);
    if (ew, eh, ec) != (aw, ah, ac) {
        return Some(format!("{name}: {aw}x{ah} {ac:?}, golden {ew}x{eh} {ec:?}"));
    }
    if ep == ap {
        return None;
    }
    let channels = ep.len() / (ew * eh) as usize;
    let differ: Vec<usize> = (0..ep.len() / channels)
        .filter(|&i| ep[i * channels..(i + 1) * channels] != ap[i * channels..(i + 1) * channels])
        .collect();
    let first = differ[0];
    let (x, y) = (first as u32 % ew, first as u32 / ew);
    let keep = std::env::temp_dir().join(format!("phong-golden-{name}.png"));
    std::fs::write(&keep, actual).ok();
    Some(format!(
        "{name}: {} of {} pixels differ, first at ({x}, {y}): {:?}, golden {:?}; drawn: {}",
        differ.len(),
        ew * eh,
        &ap[first * channels..(first + 1) * channels],
        &ep[first * channels..(first + 1) * channels],
        keep.display()
    ))
}

#[test]
fn golden_images() {
    let mut failures = Vec::new();
    for (name, scene) in scenes() {
        let png = draw(&scene);
        if blessing() {
            std::fs::create_dir_all(golden_dir()).unwrap();
            png_out::write(&golden_dir().join(format!("{name}.png")), &png).unwrap();
        } else if let Some(f) = compare(name, &png) {
            failures.push(f);
        }
    }
    assert!(
        failures.is_empty(),
        "golden images differ:\n{}",
        failures.join("\n")
    );
}

#[test]
fn every_golden_file_has_a_scene() {
    let names: Vec<String> = scenes().iter().map(|(n, _)| format!("{n}.png")).collect();
    // A missing folder is `golden_images`' failure to report.
    let Ok(files) = std::fs::read_dir(golden_dir()) else {
        return;
    };
    for entry in files {
        let file = entry.unwrap().file_name().to_string_lossy().into_owned();
        assert!(
            names.contains(&file),
            "tests/golden/{file} belongs to no scene (delete it)"
        );
    }
}

#[test]
fn drawing_is_deterministic() {
    for (name, scene) in scenes() {
        assert_eq!(draw(&scene), draw(&scene), "{name}");
    }
}
