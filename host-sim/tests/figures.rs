//! Every figure of the thesis that `phong-sim figure` knows renders without error and writes
//! PNGs that decode; an unknown name is an error that writes nothing.

use phong_sim::figures::{self, NAMES};
use std::path::{Path, PathBuf};

/// A fresh scratch folder for this test run.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("phong-sim-figures-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Decodes a PNG file: (width, height, pixel bytes).
fn decode(path: &Path) -> (u32, u32, Vec<u8>) {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut reader = png::Decoder::new(file)
        .read_info()
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader
        .next_frame(&mut buf)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

#[test]
fn every_figure_writes_non_empty_pngs() {
    let dir = scratch("all");
    for name in NAMES {
        let files = figures::render(name, &dir).unwrap_or_else(|e| panic!("figure {name}: {e}"));
        assert!(!files.is_empty(), "figure {name} wrote no file");
        for f in &files {
            assert!(
                f.starts_with(&dir),
                "figure {name} wrote {} outside the folder",
                f.display()
            );
            let (w, h, pixels) = decode(f);
            assert!(w > 0 && h > 0, "figure {name}: {} is empty", f.display());
            // Not one flat colour: something was drawn.
            assert!(
                pixels.iter().any(|&b| b != pixels[0]),
                "figure {name}: {} is blank",
                f.display()
            );
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn figures_are_deterministic() {
    let (a, b) = (scratch("det-a"), scratch("det-b"));
    for name in ["1.8", "a1.2"] {
        let fa = figures::render(name, &a).unwrap();
        let fb = figures::render(name, &b).unwrap();
        for (x, y) in fa.iter().zip(&fb) {
            assert_eq!(
                std::fs::read(x).unwrap(),
                std::fs::read(y).unwrap(),
                "figure {name}"
            );
        }
    }
    std::fs::remove_dir_all(&a).ok();
    std::fs::remove_dir_all(&b).ok();
}

#[test]
fn names_are_unique_lowercase_and_case_insensitive() {
    for (i, n) in NAMES.iter().enumerate() {
        assert_eq!(*n, n.to_ascii_lowercase());
        assert!(!NAMES[..i].contains(n), "{n} twice");
    }
    let dir = scratch("case");
    let files = figures::render("A1.3", &dir).unwrap();
    assert_eq!(files, vec![dir.join("figure-a1.3.png")]);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn unknown_figure_is_an_error_and_writes_nothing() {
    let dir = scratch("nope");
    let err = figures::render("nope", &dir).unwrap_err();
    assert!(err.contains("nope"), "{err}");
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
    std::fs::remove_dir_all(&dir).ok();
}
