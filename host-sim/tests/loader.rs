//! Scene and OBJ loader tests: a table of broken files (tests/data/bad/), defaults, OBJ index
//! forms, fanning, the normal methods, the primitives, and no panic on mangled input.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use phong_sim::scene::primitives::{self, BoardCells, Primitive};
use phong_sim::scene::*;

fn bad_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/bad")
}

/// A scratch folder for this test run.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("phong-sim-loader-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

// ---------------------------------------------------------------------------------------------
// Broken files

/// (file in tests/data/bad, field, substring of the message).
const BAD_SCENES: &[(&str, &str, &str)] = &[
    ("unknown_top.json", "sise", "unknown field"),
    ("unknown_camera.json", "camera.roll", "unknown field"),
    (
        "ortho_with_near.json",
        "camera.near",
        "not allowed with the orthographic projection",
    ),
    (
        "perspective_with_view_height.json",
        "camera.view_height",
        "not allowed with the perspective",
    ),
    ("unknown_light.json", "lights[0].color", "unknown field"),
    ("unknown_object.json", "objects[0].colour", "unknown field"),
    (
        "unknown_material.json",
        "objects[0].material.shininess",
        "unknown field",
    ),
    (
        "unknown_transform.json",
        "objects[0].transform.rotate",
        "unknown field",
    ),
    (
        "unknown_mesh_param.json",
        "objects[0].mesh.radius",
        "unknown field",
    ),
    (
        "unknown_primitive.json",
        "objects[0].mesh.primitive",
        "unknown primitive \"teapot\"",
    ),
    ("mesh_both.json", "objects[0].mesh", "not both"),
    ("mesh_neither.json", "objects[0].mesh", "needs \"obj\""),
    ("wrong_type_size.json", "size", "found the string \"32x24\""),
    ("wrong_type_shading.json", "shading", "found the number 3"),
    (
        "wrong_type_two_sided.json",
        "objects[0].two_sided",
        "expected true or false",
    ),
    ("wrong_type_null.json", "ambient", "found null"),
    ("wrong_type_lights.json", "lights", "expected an array"),
    (
        "wrong_type_camera_eye.json",
        "camera.eye",
        "found 2 elements",
    ),
    (
        "wrong_type_segments.json",
        "objects[0].mesh.segments",
        "expected an integer",
    ),
    ("size_zero.json", "size[0]", "1..=4096; got 0"),
    ("size_big.json", "size[1]", "1..=4096; got 5000"),
    (
        "size_fraction.json",
        "size[0]",
        "must be an integer; got 32.5",
    ),
    ("size_three.json", "size", "found 3 elements"),
    ("background_range.json", "background[1]", "0..=255; got 256"),
    (
        "background_float.json",
        "background[1]",
        "must be an integer",
    ),
    (
        "pixel_format_bad.json",
        "pixel_format",
        "\"rgb888\", \"rgb565\", \"gray8\"",
    ),
    (
        "color_range.json",
        "objects[0].material.color[1]",
        "0..=1; got 1.5",
    ),
    (
        "color_gray_range.json",
        "objects[0].material.color",
        "0..=1; got -0.1",
    ),
    (
        "color_length.json",
        "objects[0].material.color",
        "found 2 elements",
    ),
    (
        "specular_range.json",
        "objects[0].material.specular",
        "0..=1; got 1.01",
    ),
    (
        "exponent_fraction.json",
        "objects[0].material.exponent",
        "must be an integer; got 4.5",
    ),
    (
        "exponent_zero.json",
        "objects[0].material.exponent",
        "1..=1024; got 0",
    ),
    (
        "exponent_big.json",
        "objects[0].material.exponent",
        "1..=1024; got 1025",
    ),
    (
        "reflectance_bad.json",
        "objects[0].material.reflectance",
        "found \"schlick\"",
    ),
    ("ambient_negative.json", "ambient", ">= 0; got -0.1"),
    ("gamma_zero.json", "gamma", "> 0; got 0"),
    (
        "intensity_negative.json",
        "lights[1].intensity",
        ">= 0; got -1",
    ),
    (
        "huge_number.json",
        "objects[0].material.specular",
        "out of range",
    ),
    (
        "huge_translate.json",
        "objects[0].transform.translate[1]",
        "out of range",
    ),
    ("zero_light.json", "lights[0].direction", "zero-length"),
    (
        "tiny_light.json",
        "lights[0].direction",
        "too small or too large",
    ),
    ("light_no_direction.json", "lights[0].direction", "required"),
    ("eye_is_target.json", "camera.target", "equals camera.eye"),
    ("up_parallel.json", "camera.up", "parallel"),
    ("up_zero.json", "camera.up", "zero-length"),
    (
        "zero_scale.json",
        "objects[0].transform.scale",
        "zero scale",
    ),
    (
        "zero_scale_axis.json",
        "objects[0].transform.scale[1]",
        "zero scale",
    ),
    ("view_height_zero.json", "camera.view_height", "> 0; got 0"),
    ("view_height_missing.json", "camera.view_height", "required"),
    ("fov_180.json", "camera.fov_y_deg", "(0, 180)"),
    ("near_zero.json", "camera.near", "> 0; got 0"),
    (
        "near_missing.json",
        "camera.near",
        "required for the perspective",
    ),
    (
        "projection_bad.json",
        "camera.projection",
        "\"orthographic\", \"perspective\"",
    ),
    ("missing_size.json", "size", "required"),
    ("missing_camera.json", "camera", "required"),
    ("missing_objects.json", "objects", "required"),
    ("missing_mesh.json", "objects[0].mesh", "required"),
    (
        "missing_obj.json",
        "objects[0].mesh.obj",
        "no_such_file.obj",
    ),
    (
        "file_normals_missing.json",
        "objects[0].normals",
        "no_normals.obj line 6 has none",
    ),
    ("normals_bad.json", "objects[0].normals", "found \"smooth\""),
    ("empty_obj.json", "objects[0].mesh.obj", "has no faces"),
    ("duplicate_top.json", "gamma", "duplicate key"),
    ("duplicate_camera.json", "camera.up", "duplicate key"),
    (
        "duplicate_material.json",
        "objects[0].material.exponent",
        "duplicate key",
    ),
    (
        "duplicate_light.json",
        "lights[1].direction",
        "duplicate key",
    ),
    (
        "duplicate_mesh_param.json",
        "objects[0].mesh.rings",
        "duplicate key",
    ),
    (
        "syntax_trailing_comma.json",
        "objects[0].material",
        "invalid JSON at line 5",
    ),
    (
        "syntax_trailing_garbage.json",
        "(top level)",
        "trailing characters",
    ),
    (
        "top_array.json",
        "(top level)",
        "expected an object, found an array",
    ),
    ("empty.json", "(top level)", "EOF"),
    (
        "segments_range.json",
        "objects[0].mesh.segments",
        "3..=256; got 2",
    ),
    (
        "subdivisions_range.json",
        "objects[0].mesh.subdivisions",
        "0..=6; got 7",
    ),
    ("torus_too_many.json", "objects[0].mesh", "65536 vertices"),
    (
        "torus_fat.json",
        "objects[0].mesh.minor_radius",
        "less than major_radius",
    ),
    (
        "profile_negative.json",
        "objects[0].mesh.profile[2][0]",
        ">= 0; got -1",
    ),
    (
        "profile_short.json",
        "objects[0].mesh.profile",
        "at least 2",
    ),
    (
        "board_cells_bad.json",
        "objects[0].mesh.cells",
        "found \"white\"",
    ),
    (
        "molecule_radius.json",
        "objects[0].mesh.atoms[1][3]",
        "> 0; got 0",
    ),
    ("molecule_too_many.json", "objects[0].mesh", "at most 65535"),
    (
        "caps_type.json",
        "objects[0].mesh.caps",
        "expected true or false",
    ),
];

/// Errors inside an OBJ file referenced by a scene: (scene, obj file, line, message).
const BAD_SCENE_OBJS: &[(&str, &str, &str, &str)] = &[
    (
        "face_missing_vertex.json",
        "face_missing_vertex.obj",
        "line 6",
        "vertex 4",
    ),
    (
        "bad_obj_line.json",
        "bad_number.obj",
        "line 3",
        "bad number `1.x`",
    ),
];

/// (OBJ file, line, message).
const BAD_OBJS: &[(&str, &str, &str)] = &[
    (
        "face_missing_vertex.obj",
        "line 6",
        "names vertex 4 but the file has 3",
    ),
    ("bad_number.obj", "line 3", "bad number `1.x`"),
    ("index_zero.obj", "line 4", "index 0"),
    ("index_range.obj", "line 5", "vertex 30"),
    ("normal_range.obj", "line 5", "normal 2 but the file has 1"),
    ("relative_too_far.obj", "line 4", "relative vertex index -4"),
    ("two_corners.obj", "line 3", "at least 3 corners"),
    (
        "mixed_normals.obj",
        "line 5",
        "mixes corners with and without normals",
    ),
    ("bad_corner.obj", "line 4", "bad face corner `1/1/1/1`"),
    ("bad_index.obj", "line 4", "bad vertex index `three`"),
    ("nan.obj", "line 2", "not finite"),
    ("inf.obj", "line 2", "not finite"),
    ("v_two_numbers.obj", "line 1", "needs 3 numbers"),
    ("vn_four_numbers.obj", "line 1", "needs 3 numbers"),
    ("unknown_statement.obj", "line 4", "unknown statement `tri`"),
    ("free_form.obj", "line 1", "free-form"),
];

#[test]
fn bad_scenes_name_file_and_field() {
    let mut failures = Vec::new();
    for &(file, field, msg) in BAD_SCENES {
        let path = bad_dir().join(file);
        match load_scene(&path) {
            Ok(_) => failures.push(format!("{file}: loaded without error")),
            Err(e) => {
                let text = e.to_string();
                let ok = e.file.ends_with(file)
                    && e.field == field
                    && e.message.contains(msg)
                    && text.contains(&format!("{file}: {field}: "));
                if !ok {
                    failures.push(format!(
                        "{file}: want field `{field}` with `{msg}`, got: {text}"
                    ));
                }
            }
        }
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

#[test]
fn bad_objs_in_scenes_name_obj_file_line_and_scene() {
    for &(scene, obj, line, msg) in BAD_SCENE_OBJS {
        let e = load_scene(&bad_dir().join(scene)).unwrap_err();
        let text = e.to_string();
        assert!(e.file.ends_with(obj), "{text}");
        assert_eq!(e.field, line, "{text}");
        assert!(e.message.contains(msg), "{text}");
        assert!(
            e.message.contains(scene) && e.message.contains("objects[0].mesh.obj"),
            "{text}"
        );
    }
}

#[test]
fn bad_objs_name_file_and_line() {
    let mut failures = Vec::new();
    for &(file, line, msg) in BAD_OBJS {
        match load_obj(&bad_dir().join(file)) {
            Ok(_) => failures.push(format!("{file}: loaded without error")),
            Err(e) => {
                let text = e.to_string();
                if !(e.file.ends_with(file) && e.field == line && e.message.contains(msg)) {
                    failures.push(format!("{file}: want `{line}` with `{msg}`, got: {text}"));
                }
            }
        }
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

#[test]
fn every_bad_file_is_in_a_table() {
    let mut listed: Vec<&str> = BAD_SCENES.iter().map(|t| t.0).collect();
    listed.extend(BAD_OBJS.iter().map(|t| t.0));
    listed.extend(BAD_SCENE_OBJS.iter().map(|t| t.0));
    listed.push("no_normals.obj"); // a good OBJ used by file_normals_missing.json
    listed.push("empty.obj"); // used by empty_obj.json
    for entry in std::fs::read_dir(bad_dir()).unwrap() {
        let name = entry.unwrap().file_name().into_string().unwrap();
        assert!(listed.contains(&name.as_str()), "{name} is not tested");
    }
}

#[test]
fn too_many_vertices_in_obj() {
    let mut text = String::new();
    for i in 0..65536 {
        text.push_str(&format!("v {i} 0 0\n"));
    }
    text.push_str("f 1 2 3\n");
    let e = parse_obj(&text, "big.obj").unwrap_err();
    assert_eq!(e.field, "line 65536", "{e}");
    assert!(e.message.contains("at most 65535"), "{e}");
    // 65535 is fine.
    let ok: String = text.lines().skip(1).map(|l| format!("{l}\n")).collect();
    assert_eq!(parse_obj(&ok, "ok.obj").unwrap().positions.len(), 65535);
}

#[test]
fn missing_scene_file() {
    let e = load_scene(&bad_dir().join("does_not_exist.json")).unwrap_err();
    assert!(e.file.ends_with("does_not_exist.json"));
    assert!(e.message.contains("cannot read"), "{e}");
}

// ---------------------------------------------------------------------------------------------
// Good scenes

const MINIMAL: &str = r#"{
  "size": [320, 240],
  "camera": { "eye": [0, 0, 10], "target": [0, 0, 0], "up": [0, 1, 0], "view_height": 2.4 },
  "objects": [ { "mesh": { "primitive": "icosphere", "subdivisions": 1 } } ]
}"#;

fn parse(text: &str) -> Result<Scene, LoadError> {
    parse_scene(text, Path::new("."), "test.json")
}

#[test]
fn defaults_are_filled() {
    let s = parse(MINIMAL).unwrap();
    assert_eq!(s.source, None);
    assert_eq!((s.width, s.height), (320, 240));
    assert_eq!(s.pixel_format, PixelFormat::Rgb888);
    assert_eq!(s.background, [0, 0, 0]);
    assert_eq!(s.shading, Shading::Phong);
    assert_eq!(
        s.camera.projection,
        Projection::Orthographic { view_height: 2.4 }
    );
    assert_eq!(
        s.lights,
        vec![Light {
            direction: [0.0, 0.0, 1.0],
            intensity: 1.0
        }]
    );
    assert_eq!(s.ambient, 0.1);
    assert_eq!(s.gamma, 2.2);
    assert_eq!(s.objects.len(), 1);
    let o = &s.objects[0];
    assert_eq!(o.normals, NormalMethod::Average);
    assert_eq!(o.transform, Transform::default());
    assert_eq!(
        o.material,
        Material {
            color: [0.8; 3],
            specular: 0.0,
            exponent: 1,
            reflectance: Reflectance::Constant
        }
    );
    assert!(!o.two_sided);
    assert_eq!(o.mesh, primitives::icosphere(1));
}

#[test]
fn contract_example_loads() {
    let text = r#"{
  "size": [320, 240],
  "pixel_format": "rgb565",
  "background": [0, 0, 0],
  "shading": "phong",
  "camera": {
    "eye": [0, 0, 10], "target": [0, 0, 0], "up": [0, 1, 0],
    "projection": "orthographic", "view_height": 2.4
  },
  "lights": [ { "direction": [-1, 1, 1], "intensity": 1.0 } ],
  "ambient": 0.15,
  "gamma": 2.2,
  "objects": [
    {
      "mesh": { "primitive": "sphere", "segments": 16, "rings": 8 },
      "normals": "average",
      "transform": { "scale": 1.0, "rotate_deg": [0, 30, 0], "translate": [0, 0, 0] },
      "material": { "color": [0.8, 0.8, 0.8], "specular": 0.6, "exponent": 4,
                    "reflectance": "constant" },
      "two_sided": false
    }
  ]
}"#;
    let s = parse(text).unwrap();
    assert_eq!(s.pixel_format, PixelFormat::Rgb565);
    assert_eq!(s.ambient, 0.15);
    assert_eq!(
        s.lights,
        vec![Light {
            direction: [-1.0, 1.0, 1.0],
            intensity: 1.0
        }]
    );
    let o = &s.objects[0];
    assert_eq!(o.transform.rotate_deg, [0.0, 30.0, 0.0]);
    assert_eq!(o.material.specular, 0.6);
    assert_eq!(o.material.exponent, 4);
    assert_eq!(o.mesh, primitives::sphere(16, 8));
}

#[test]
fn accepted_variants() {
    let s = parse(
        r#"{
  "size": [320.0, 2.4e2], "pixel_format": "gray8", "background": [255, 0, 7],
  "shading": "warnock", "lights": [], "ambient": 0, "gamma": 1,
  "camera": { "eye": [1, 2, 3], "target": [0, 0, 0], "up": [0, 0, 1],
              "projection": "perspective", "fov_y_deg": 179.5, "near": 0.01 },
  "objects": [
    { "mesh": { "primitive": "prism", "sides": 4.0 }, "normals": "edges",
      "transform": { "scale": [1, -2, 3] },
      "material": { "color": [0, 1, 0.5], "specular": 1, "exponent": 1024.0,
                    "reflectance": "fresnel" },
      "two_sided": true }
  ]
}"#,
    )
    .unwrap();
    assert_eq!((s.width, s.height), (320, 240));
    assert_eq!(s.background, [255, 0, 7]);
    assert_eq!(s.shading, Shading::Warnock);
    assert!(s.lights.is_empty());
    assert_eq!(
        s.camera.projection,
        Projection::Perspective {
            fov_y_deg: 179.5,
            near: 0.01
        }
    );
    let o = &s.objects[0];
    assert_eq!(o.normals, NormalMethod::Edges);
    assert_eq!(o.transform.scale, [1.0, -2.0, 3.0]);
    assert_eq!(o.material.exponent, 1024);
    assert_eq!(o.material.reflectance, Reflectance::Fresnel);
    assert!(o.two_sided);
    assert_eq!(o.mesh, primitives::prism(4, true));
    // A single number scale, a gray colour, a light with default intensity.
    let s = parse(&MINIMAL.replace(
        r#""objects": [ { "mesh""#,
        r#""lights": [ { "direction": [0, 5, 0] } ],
  "objects": [ { "transform": { "scale": 2.5 }, "material": { "color": 0.25 }, "mesh""#,
    ))
    .unwrap();
    assert_eq!(
        s.lights,
        vec![Light {
            direction: [0.0, 5.0, 0.0],
            intensity: 1.0
        }]
    );
    assert_eq!(s.objects[0].transform.scale, [2.5; 3]);
    assert_eq!(s.objects[0].material.color, [0.25; 3]);
    // A UTF-8 byte order mark is skipped.
    assert!(parse(&format!("\u{feff}{MINIMAL}")).is_ok());
    // No objects at all is a valid (empty) picture.
    assert!(parse(&MINIMAL.replace(
        r#"[ { "mesh": { "primitive": "icosphere", "subdivisions": 1 } } ]"#,
        "[]"
    ))
    .unwrap()
    .objects
    .is_empty());
}

#[test]
fn obj_paths_are_relative_to_the_scene_folder() {
    let dir = scratch("relative");
    std::fs::create_dir_all(dir.join("models")).unwrap();
    std::fs::write(
        dir.join("models/tri.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n",
    )
    .unwrap();
    let scene_text = MINIMAL
        .replace(
            r#"{ "primitive": "icosphere", "subdivisions": 1 }"#,
            r#"{ "obj": "models/tri.obj" }"#,
        )
        .replace(r#""mesh""#, r#""normals": "file", "mesh""#);
    let scene_path = dir.join("scene.json");
    std::fs::write(&scene_path, &scene_text).unwrap();
    let s = load_scene(&scene_path).unwrap();
    assert_eq!(s.source.as_deref(), Some(scene_path.as_path()));
    assert_eq!(s.objects[0].mesh.faces.len(), 1);
    assert_eq!(s.objects[0].normals, NormalMethod::File);
    // parse_scene with the folder as base gives the same scene (except the source).
    let p = parse_scene(&scene_text, &dir, "scene.json").unwrap();
    assert_eq!(p.objects, s.objects);
    // From another folder the OBJ is not found, and the message says where it looked.
    let e = parse_scene(&scene_text, Path::new("/nonexistent"), "scene.json").unwrap_err();
    assert_eq!(e.field, "objects[0].mesh.obj");
    assert!(e.message.contains("/nonexistent/models/tri.obj"), "{e}");
}

// ---------------------------------------------------------------------------------------------
// OBJ

#[test]
fn obj_index_forms() {
    let text = "\
# every corner form
mtllib x.mtl
o thing
g group
s 1
usemtl red
v 0 0 0
v 1 0 0 1.0
v 1 1 0
v 0 1 0 0.5 0.5 0.5
vt 0 0
vt 1 0
vt 1 1
vn 0 0 1
vn 0 0 -1
f 1 2 3
f 1/1 2/2 3/3
f 1//2 3//1 4//2
f 1/1/1 2/2/1 3/3/2 4/1/1
l 1 2
";
    let m = parse_obj(text, "forms.obj").unwrap();
    assert_eq!(m.positions.len(), 4);
    assert_eq!(m.positions[1], [1.0, 0.0, 0.0]);
    assert_eq!(m.positions[3], [0.0, 1.0, 0.0]);
    assert_eq!(m.normals, vec![[0.0, 0.0, 1.0], [0.0, 0.0, -1.0]]);
    let c = |v: u32, n: Option<u32>| Corner { v, n };
    assert_eq!(m.faces[0], vec![c(0, None), c(1, None), c(2, None)]);
    assert_eq!(m.faces[1], vec![c(0, None), c(1, None), c(2, None)]);
    assert_eq!(
        m.faces[2],
        vec![c(0, Some(1)), c(2, Some(0)), c(3, Some(1))]
    );
    assert_eq!(
        m.faces[3],
        vec![c(0, Some(0)), c(1, Some(0)), c(2, Some(1)), c(3, Some(0))]
    );
}

#[test]
fn obj_negative_and_forward_indices_continuations_crlf() {
    let text = "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nvn 0 0 1\r\nf -3//-1 -2//-1 -1//-1\r\n\
                v 1 1 0\r\nf -3 -1 \\\r\n  -2 # continued\r\nf 1 2 6\r\nv 2 2 0\r\nv 3 3 3\r\n";
    let m = parse_obj(text, "neg.obj").unwrap();
    let c = |v: u32, n: Option<u32>| Corner { v, n };
    assert_eq!(
        m.faces[0],
        vec![c(0, Some(0)), c(1, Some(0)), c(2, Some(0))]
    );
    // -3 -1 -2 after 4 vertices: 2, 4, 3 (1-based).
    assert_eq!(m.faces[1], vec![c(1, None), c(3, None), c(2, None)]);
    // A forward reference to a vertex defined later in the file.
    assert_eq!(m.faces[2], vec![c(0, None), c(1, None), c(5, None)]);
    assert_eq!(m.positions.len(), 6);
}

#[test]
fn fanning_order() {
    let m = parse_obj(
        "v 0 0 0\nv 1 0 0\nv 2 1 0\nv 1 2 0\nv 0 1 0\nv 5 5 5\nf 1 2 3 4 5\nf 6 1 2\nf 2 3 4 5\n",
        "fan.obj",
    )
    .unwrap();
    let ids: Vec<[u32; 3]> = m
        .triangles()
        .iter()
        .map(|t| [t[0].v, t[1].v, t[2].v])
        .collect();
    assert_eq!(
        ids,
        vec![
            [0, 1, 2],
            [0, 2, 3],
            [0, 3, 4],
            [5, 0, 1],
            [1, 2, 3],
            [1, 3, 4]
        ]
    );
    assert_eq!(m.triangle_count(), 6);
    assert_eq!(m.corner_normals(NormalMethod::Average).unwrap().len(), 6);
}

// ---------------------------------------------------------------------------------------------
// Normal methods

const CUBE: &str = "\
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
vn 0 0 -1
vn 0 0 1
vn -1 0 0
vn 1 0 0
vn 0 -1 0
vn 0 1 0
f 1//1 4//1 3//1 2//1
f 5//2 6//2 7//2 8//2
f 1//3 5//3 8//3 4//3
f 2//4 3//4 7//4 6//4
f 1//5 2//5 6//5 5//5
f 4//6 8//6 7//6 3//6
";

fn close(a: [f64; 3], b: [f64; 3]) -> bool {
    (0..3).all(|i| (a[i] - b[i]).abs() < 1e-12)
}

/// The normal the method gives at position index `v` (from any triangle corner naming it).
fn normal_at(m: &Mesh, method: NormalMethod, v: u32) -> [f64; 3] {
    let tris = m.triangles();
    let ns = m.corner_normals(method).unwrap();
    for (t, n) in tris.iter().zip(&ns) {
        for k in 0..3 {
            if t[k].v == v {
                return n[k];
            }
        }
    }
    panic!("vertex {v} not used");
}

#[test]
fn normal_methods_on_a_cube() {
    let m = parse_obj(CUBE, "cube.obj").unwrap();
    // Closed and outward: the polygon normals sum to zero and point away from the centre.
    check_closed_outward(&m, Some([0.5; 3]), "cube");
    // Vertex 7 (index 6) is the (1, 1, 1) corner.
    assert!(close(
        normal_at(&m, NormalMethod::Average, 6),
        [1.0, 1.0, 1.0]
    ));
    // Each unit face: fan cross products sum to 2 * area = 2.
    assert!(close(normal_at(&m, NormalMethod::Area, 6), [2.0, 2.0, 2.0]));
    // Each right-angled corner: |(next - v) x (prev - v)| = 1.
    assert!(close(
        normal_at(&m, NormalMethod::Edges, 6),
        [1.0, 1.0, 1.0]
    ));
    assert!(close(
        normal_at(&m, NormalMethod::Average, 0),
        [-1.0, -1.0, -1.0]
    ));
    // File normals are per corner: the (1,1,1) corner has 3 different ones.
    let tris = m.triangles();
    let ns = m.corner_normals(NormalMethod::File).unwrap();
    let mut seen = Vec::new();
    for (t, n) in tris.iter().zip(&ns) {
        for k in 0..3 {
            if t[k].v == 6 && !seen.contains(&n[k]) {
                seen.push(n[k]);
            }
        }
    }
    seen.sort_by(|a, b| a.partial_cmp(b).unwrap());
    assert_eq!(
        seen,
        vec![[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]]
    );
}

/// A square pyramid: a quad base (facing -Y) and four triangles.
const PYRAMID: &str = "\
v -1 0 -1
v 1 0 -1
v 1 0 1
v -1 0 1
v 0 1 0
f 1 2 3 4
f 4 3 5
f 3 2 5
f 2 1 5
f 1 4 5
";

#[test]
fn normal_methods_on_mixed_quads_and_triangles() {
    let m = parse_obj(PYRAMID, "pyramid.obj").unwrap();
    check_closed_outward(&m, Some([0.0, 0.25, 0.0]), "pyramid");
    // At base vertex 3 (1, 0, 1): the base (cross sum (0, -8, 0)), the front face (0, 2, 2) and
    // the right face (2, 2, 0).
    let h = 1.0 / 2f64.sqrt();
    assert!(close(
        normal_at(&m, NormalMethod::Average, 2),
        [h, -1.0 + 2.0 * h, h]
    ));
    assert!(close(
        normal_at(&m, NormalMethod::Area, 2),
        [2.0, -4.0, 2.0]
    ));
    // Edges: base corner (0, -4, 0), front (0, 2, 2), right (2, 2, 0).
    assert!(close(
        normal_at(&m, NormalMethod::Edges, 2),
        [2.0, 0.0, 2.0]
    ));
    // Apex: four faces (+-2, 2, 0), (0, 2, +-2).
    assert!(close(normal_at(&m, NormalMethod::Area, 4), [0.0, 8.0, 0.0]));
    assert!(close(
        normal_at(&m, NormalMethod::Average, 4),
        [0.0, 4.0 * h, 0.0]
    ));
    // At the apex each triangle's corner gives (next - v) x (prev - v) = its cross product.
    assert!(close(
        normal_at(&m, NormalMethod::Edges, 4),
        [0.0, 8.0, 0.0]
    ));
    // No `vn`: the file method is an error, not a panic.
    assert!(m.corner_normals(NormalMethod::File).is_err());
    // Every corner of every triangle of one vertex gets the same computed normal.
    let tris = m.triangles();
    let ns = m.corner_normals(NormalMethod::Area).unwrap();
    let mut by_v: HashMap<u32, [f64; 3]> = HashMap::new();
    for (t, n) in tris.iter().zip(&ns) {
        for k in 0..3 {
            let e = by_v.entry(t[k].v).or_insert(n[k]);
            assert_eq!(*e, n[k]);
        }
    }
}

#[test]
fn zero_area_polygons_contribute_zero() {
    // A degenerate triangle (three collinear points) next to a good one.
    let m = parse_obj(
        "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\n",
        "deg.obj",
    )
    .unwrap();
    assert!(close(
        normal_at(&m, NormalMethod::Average, 0),
        [0.0, 0.0, 1.0]
    ));
    assert!(close(
        normal_at(&m, NormalMethod::Average, 2),
        [0.0, 0.0, 0.0]
    ));
    assert!(close(
        normal_at(&m, NormalMethod::Edges, 2),
        [0.0, 0.0, 0.0]
    ));
    assert_eq!(
        face_normal([0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
        [0.0, 0.0, 1.0]
    );
}

#[test]
fn corner_normals_never_panic_on_bad_indices() {
    let m = Mesh {
        positions: vec![[0.0; 3]; 2],
        normals: vec![],
        faces: vec![vec![
            Corner { v: 0, n: Some(3) },
            Corner { v: 1, n: None },
            Corner { v: 9, n: None },
        ]],
    };
    for method in [
        NormalMethod::File,
        NormalMethod::Average,
        NormalMethod::Area,
        NormalMethod::Edges,
    ] {
        assert!(m.corner_normals(method).is_err());
    }
}

// ---------------------------------------------------------------------------------------------
// Primitives

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn len(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

/// Polygon normal (fan cross-product sum).
fn poly_normal(m: &Mesh, f: &[Corner]) -> [f64; 3] {
    m.polygon_normal(f).unwrap()
}

fn centroid(m: &Mesh, f: &[Corner]) -> [f64; 3] {
    let mut c = [0.0; 3];
    for k in f {
        let p = m.positions[k.v as usize];
        c = [c[0] + p[0], c[1] + p[1], c[2] + p[2]];
    }
    let n = f.len() as f64;
    [c[0] / n, c[1] / n, c[2] / n]
}

/// Closed (every directed edge matched by its reverse, the vector areas summing to ~0) and,
/// when `centre` is given, every face pointing away from it.
fn check_closed_outward(m: &Mesh, centre: Option<[f64; 3]>, what: &str) {
    let mut edges: HashMap<(u32, u32), i32> = HashMap::new();
    let mut sum = [0.0; 3];
    let mut total = 0.0;
    for f in &m.faces {
        let k = f.len();
        for i in 0..k {
            let (a, b) = (f[i].v, f[(i + 1) % k].v);
            if a != b {
                *edges.entry((a, b)).or_default() += 1;
            }
        }
        let n = poly_normal(m, f);
        sum = [sum[0] + n[0], sum[1] + n[1], sum[2] + n[2]];
        total += len(n);
        if let Some(c) = centre {
            if len(n) > 1e-12 {
                assert!(
                    dot(n, sub(centroid(m, f), c)) > 0.0,
                    "{what}: a face points inward"
                );
            }
        }
    }
    for (&(a, b), &count) in &edges {
        assert_eq!(count, 1, "{what}: edge {a}->{b} used {count} times");
        assert_eq!(
            edges.get(&(b, a)),
            Some(&1),
            "{what}: edge {a}->{b} has no reverse"
        );
    }
    assert!(
        len(sum) < 1e-9 * total.max(1.0),
        "{what}: vector areas sum to {sum:?}"
    );
}

/// Every corner has a unit analytic normal agreeing with its face's orientation.
fn check_analytic_normals(m: &Mesh, what: &str) {
    assert!(m.positions.len() <= MAX_VERTICES && m.normals.len() <= MAX_VERTICES);
    for n in &m.normals {
        assert!(
            (len(*n) - 1.0).abs() < 1e-12,
            "{what}: normal {n:?} not unit"
        );
    }
    for f in &m.faces {
        assert!(f.len() >= 3);
        let pn = poly_normal(m, f);
        let mut mean = [0.0; 3];
        for c in f {
            let n = m.normals[c.n.expect("analytic normal") as usize];
            mean = [mean[0] + n[0], mean[1] + n[1], mean[2] + n[2]];
        }
        if len(pn) > 1e-12 {
            assert!(dot(pn, mean) > 0.0, "{what}: face and its normals disagree");
        }
    }
    assert!(m.corner_normals(NormalMethod::File).is_ok());
}

#[test]
fn primitives_closed_outward_with_analytic_normals() {
    let o = Some([0.0; 3]);
    let cases: Vec<(&str, Mesh, bool, Option<[f64; 3]>)> = vec![
        ("sphere", primitives::sphere(16, 8), true, o),
        ("sphere 3x2", primitives::sphere(3, 2), true, o),
        ("icosphere 0", primitives::icosphere(0), true, o),
        ("icosphere 3", primitives::icosphere(3), true, o),
        ("cylinder", primitives::cylinder(16, true), true, o),
        ("cylinder open", primitives::cylinder(5, false), false, o),
        ("cone", primitives::cone(16, true), true, o),
        ("cone open", primitives::cone(7, false), false, o),
        ("prism", primitives::prism(3, true), true, o),
        ("prism 6", primitives::prism(6, true), true, o),
        ("torus", primitives::torus(1.0, 0.4, 24, 12), true, None),
        (
            "revolution",
            primitives::revolution(primitives::GOBLET, 24),
            true,
            None,
        ),
        (
            "revolution sphere",
            primitives::revolution(&[[0.0, -1.0], [1.0, 0.0], [0.0, 1.0]], 8),
            true,
            o,
        ),
        (
            "board",
            primitives::board(8, 2.0, BoardCells::All),
            false,
            None,
        ),
        (
            "molecule",
            primitives::molecule(&primitives::default_atoms(), 16, 8),
            true,
            None,
        ),
    ];
    for (what, m, closed, centre) in &cases {
        check_analytic_normals(m, what);
        if *closed {
            check_closed_outward(m, *centre, what);
        } else if let Some(c) = centre {
            for f in &m.faces {
                assert!(
                    dot(poly_normal(m, f), sub(centroid(m, f), *c)) > 0.0,
                    "{what}: inward"
                );
            }
        }
        for method in [
            NormalMethod::Average,
            NormalMethod::Area,
            NormalMethod::Edges,
        ] {
            assert_eq!(m.corner_normals(method).unwrap().len(), m.triangle_count());
        }
    }
    // Sphere and icosphere: the analytic normal is the position.
    for m in [primitives::sphere(12, 6), primitives::icosphere(2)] {
        for f in &m.faces {
            for c in f {
                let (p, n) = (m.positions[c.v as usize], m.normals[c.n.unwrap() as usize]);
                assert!(len(sub(p, n)) < 1e-12);
            }
        }
    }
    // Torus: faces point away from the tube's centre line.
    let t = primitives::torus(1.0, 0.4, 24, 12);
    for f in &t.faces {
        let c = centroid(&t, f);
        let r = (c[0] * c[0] + c[2] * c[2]).sqrt();
        let tube = [c[0] / r, 0.0, c[2] / r];
        assert!(dot(poly_normal(&t, f), sub(c, tube)) > 0.0);
    }
    // Molecule: each face points away from its own atom's centre.
    let atoms = primitives::default_atoms();
    let m = primitives::molecule(&atoms, 16, 8);
    let per = m.positions.len() / atoms.len();
    for f in &m.faces {
        let a = atoms[f[0].v as usize / per];
        assert!(dot(poly_normal(&m, f), sub(centroid(&m, f), [a[0], a[1], a[2]])) > 0.0);
    }
    // Board: every face faces +Y; dark and light partition "all".
    let all = primitives::board(8, 2.0, BoardCells::All);
    let dark = primitives::board(8, 2.0, BoardCells::Dark);
    let light = primitives::board(8, 2.0, BoardCells::Light);
    assert_eq!(all.faces.len(), 64);
    assert_eq!(dark.faces.len() + light.faces.len(), 64);
    for f in &all.faces {
        let n = poly_normal(&all, f);
        assert!(n[1] > 0.0 && n[0] == 0.0 && n[2] == 0.0);
    }
    let c0 = centroid(&dark, &dark.faces[0]);
    assert!(
        c0[0] < -0.8 && c0[2] < -0.8,
        "the -x -z corner square is dark"
    );
}

#[test]
fn primitive_vertex_counts_and_sides() {
    assert_eq!(primitives::sphere(16, 8).positions.len(), 16 * 7 + 2);
    assert_eq!(primitives::icosphere(0).positions.len(), 12);
    assert_eq!(primitives::icosphere(6).positions.len(), 40962);
    assert_eq!(primitives::sphere(256, 256).positions.len(), 256 * 255 + 2);
    let cyl = primitives::cylinder(16, true);
    assert_eq!(cyl.faces.iter().filter(|f| f.len() == 4).count(), 16);
    let prism = primitives::prism(3, true);
    assert_eq!(prism.faces.len(), 5);
    assert!(Primitive::Torus {
        major_radius: 1.0,
        minor_radius: 0.4,
        segments: 256,
        rings: 255
    }
    .build()
    .is_ok());
    let e = Primitive::Torus {
        major_radius: 1.0,
        minor_radius: 0.4,
        segments: 256,
        rings: 256,
    }
    .build()
    .unwrap_err();
    assert!(e.message.contains("65536"));
    for name in Primitive::NAMES {
        let p = Primitive::default_for(name).unwrap();
        let m = p.build().unwrap();
        check_analytic_normals(&m, name);
        // Every default loads through JSON too.
        let s =
            parse(&MINIMAL.replace(r#""icosphere", "subdivisions": 1"#, &format!("\"{name}\"")))
                .unwrap();
        assert_eq!(s.objects[0].mesh, m);
    }
}

#[test]
fn primitive_params_through_json() {
    let scene = |mesh: &str| {
        parse(&MINIMAL.replace(r#"{ "primitive": "icosphere", "subdivisions": 1 }"#, mesh))
    };
    let s =
        scene(r#"{ "primitive": "board", "squares": 4, "size": 3, "cells": "light" }"#).unwrap();
    assert_eq!(
        s.objects[0].mesh,
        primitives::board(4, 3.0, BoardCells::Light)
    );
    let s = scene(r#"{ "primitive": "revolution", "profile": [[0, 0], [1, 0], [1, 1], [0, 1]], "segments": 6 }"#)
        .unwrap();
    let m = &s.objects[0].mesh;
    check_closed_outward(m, Some([0.0, 0.5, 0.0]), "json revolution");
    let s =
        scene(r#"{ "primitive": "molecule", "atoms": [[0, 0, 0, 1]], "segments": 5, "rings": 3 }"#)
            .unwrap();
    assert_eq!(s.objects[0].mesh, primitives::sphere(5, 3));
    let e = scene(r#"{ "primitive": "sphere", "segments": -1 }"#).unwrap_err();
    assert_eq!(e.field, "objects[0].mesh.segments");
    assert!(e.message.contains("3..=256; got -1"), "{e}");
    let e = scene(r#"{ "primitive": "sphere", "segments": 1e10 }"#).unwrap_err();
    assert_eq!(e.field, "objects[0].mesh.segments");
    assert!(e.message.contains("3..=256; got 10000000000"), "{e}");
    let e = scene(r#"{ "primitive": "torus", "major_radius": 1.5e308, "minor_radius": 1e308 }"#)
        .unwrap_err();
    assert_eq!(e.field, "objects[0].mesh");
    assert!(e.message.contains("overflow"), "{e}");
    let e = scene(r#"{ "primitive": "revolution", "profile": [[0, 0], [0, 1]] }"#).unwrap_err();
    assert_eq!(e.field, "objects[0].mesh.profile[1]");
    let e = scene(r#"{ "primitive": "revolution", "profile": [[1, 0], [1, 0]] }"#).unwrap_err();
    assert_eq!(e.field, "objects[0].mesh.profile[1]");
}

// ---------------------------------------------------------------------------------------------
// No panic on mangled input

#[test]
fn mangled_scenes_never_panic() {
    let dir = scratch("mangled");
    std::fs::write(dir.join("m.obj"), CUBE).unwrap();
    let good = r#"{
  "size": [32, 24], "pixel_format": "rgb565", "background": [1, 2, 3], "shading": "gouraud",
  "camera": { "eye": [0, 0, 10], "target": [0, 0, 0], "up": [0, 1, 0],
              "projection": "perspective", "fov_y_deg": 40, "near": 0.5 },
  "lights": [ { "direction": [-1, 1, 1], "intensity": 0.5 }, { "direction": [1, 0, 0] } ],
  "ambient": 0.2, "gamma": 1.8,
  "objects": [
    { "mesh": { "obj": "m.obj" }, "normals": "file",
      "transform": { "scale": [1, 2, 3], "rotate_deg": [10, 20, 30], "translate": [0, 1, 0] },
      "material": { "color": [0.1, 0.2, 0.3], "specular": 0.5, "exponent": 8,
                    "reflectance": "fresnel" }, "two_sided": true },
    { "mesh": { "primitive": "revolution", "profile": [[0, 0], [1, 0.5], [0, 1]], "segments": 5 } },
    { "mesh": { "primitive": "molecule", "atoms": [[0, 0, 0, 1], [1, 1, 1, 0.5]], "segments": 4, "rings": 3 } },
    { "mesh": { "primitive": "torus", "segments": 5, "rings": 4 }, "normals": "edges" }
  ]
}"#;
    assert!(parse_scene(good, &dir, "good.json").is_ok());
    let mut n_ok = 0;
    // Every truncation.
    for cut in 0..good.len() {
        if good.is_char_boundary(cut) && parse_scene(&good[..cut], &dir, "t.json").is_ok() {
            n_ok += 1;
        }
    }
    assert_eq!(n_ok, 0, "a truncated scene loaded");
    // Deterministic mutations: replace, delete or duplicate bytes with JSON-ish material.
    let pieces = [
        "0", "-", "1e999", "\"", ",", "{", "}", "[", "]", ":", "null", "-1", "0.5", "x", "",
        "1e-320", "65536",
    ];
    let bytes = good.as_bytes();
    let mut seed: u64 = 0x2545_f491_4f6c_dd1d;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        seed
    };
    for _ in 0..4000 {
        let mut text = bytes.to_vec();
        for _ in 0..(1 + next() % 3) {
            let at = (next() % text.len() as u64) as usize;
            let piece = pieces[(next() % pieces.len() as u64) as usize].as_bytes();
            let cut = (next() % 4) as usize;
            let end = (at + cut).min(text.len());
            text.splice(at..end, piece.iter().copied());
        }
        let text = String::from_utf8_lossy(&text);
        let _ = parse_scene(&text, &dir, "mutated.json");
    }
}

#[test]
fn mangled_objs_never_panic() {
    let pieces = [
        "/",
        "//",
        "-",
        "0",
        "-9",
        "nan",
        "\n",
        " ",
        "f",
        "v",
        "vn",
        "\\",
        "#",
        "99999999999999999999",
        "",
    ];
    let bytes = PYRAMID.as_bytes();
    let mut seed: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        seed
    };
    for cut in 0..bytes.len() {
        if let Ok(m) = parse_obj(&PYRAMID[..cut], "cut.obj") {
            for method in [
                NormalMethod::Average,
                NormalMethod::Area,
                NormalMethod::Edges,
                NormalMethod::File,
            ] {
                let _ = m.corner_normals(method);
            }
        }
    }
    for _ in 0..4000 {
        let mut text = bytes.to_vec();
        for _ in 0..(1 + next() % 3) {
            let at = (next() % text.len() as u64) as usize;
            let piece = pieces[(next() % pieces.len() as u64) as usize].as_bytes();
            let end = (at + (next() % 3) as usize).min(text.len());
            text.splice(at..end, piece.iter().copied());
        }
        let text = String::from_utf8_lossy(&text);
        if let Ok(m) = parse_obj(&text, "mutated.obj") {
            for method in [
                NormalMethod::Average,
                NormalMethod::Area,
                NormalMethod::Edges,
                NormalMethod::File,
            ] {
                let _ = m.corner_normals(method);
            }
        }
    }
}
