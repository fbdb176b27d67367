//! The thesis' figures, regenerated (being written).

use std::path::{Path, PathBuf};

/// Every figure `phong-sim figure` knows.
pub const NAMES: [&str; 0] = [];

/// Renders figure `name` into `dir`, returning the files written.
pub fn render(name: &str, _dir: &Path) -> Result<Vec<PathBuf>, String> {
    Err(format!("unknown figure {name:?} (try `phong-sim figure list`)"))
}
