//! `phong-sim bake` on the command line: what it writes, and that a bad input exits non-zero
//! with the message and writes nothing. The baker itself is tested in the root `tests/bake.rs`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const MODEL: &str = "tests/data/models/torus-knot.obj";

fn sim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_phong-sim"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .unwrap()
}

/// A fresh temporary folder for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("phong-bake-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

#[test]
fn bake_writes_the_library_bakers_source() {
    let dir = scratch("ok");
    let out = dir.join("knot.rs");
    let o = sim(&[
        "bake",
        MODEL,
        "--normals",
        "area",
        "--scale",
        "0.5",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(
        text(&o.stdout).contains("1536 vertices, 3072 triangles"),
        "{}",
        text(&o.stdout)
    );
    let written = std::fs::read_to_string(&out).unwrap();
    let opts = phong_sim::bake::Options {
        normals: phong_sim::scene::NormalMethod::Area,
        scale: 0.5,
    };
    let model = Path::new(env!("CARGO_MANIFEST_DIR")).join(MODEL);
    let expected = phong_sim::bake::bake_file(&model, &out, &opts).unwrap();
    assert_eq!(
        written,
        expected.source.replace(&model.display().to_string(), MODEL)
    );
    assert!(written.contains("--normals area --scale 0.5"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_input_exits_non_zero_and_writes_nothing() {
    let dir = scratch("bad");
    let out = dir.join("never.rs");
    let o = out.to_str().unwrap();
    for (args, message) in [
        (
            vec!["bake", MODEL, "--scale", "100", "-o", o],
            "vertex 1: x = 1.62",
        ),
        (
            vec!["bake", "tests/data/models/none.obj", "-o", o],
            "cannot read the file",
        ),
        (
            vec!["bake", "tests/data/bad/empty.obj", "-o", o],
            "no faces",
        ),
        (
            vec!["bake", MODEL, "--scale", "0", "-o", o],
            "must be a finite number above 0",
        ),
        (
            vec!["bake", MODEL, "--scale", "-2", "-o", o],
            "--scale -2: must be a finite number above 0",
        ),
        (
            vec!["bake", MODEL, "--scale", "big", "-o", o],
            "invalid value 'big'",
        ),
        (
            vec!["bake", MODEL, "--normals", "vn", "-o", o],
            "invalid value 'vn'",
        ),
        (vec!["bake", MODEL], "--output"),
    ] {
        let r = sim(&args);
        assert!(!r.status.success(), "{args:?} succeeded");
        let err = text(&r.stderr);
        assert!(err.contains(message), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
