//! `phong-sim bake`: an OBJ model as Rust source for flash.
//!
//! The output holds `pub static` arrays of the core's own formats (positions Q8.24, unit
//! normals Q2.30, `u16` triangles) and one `pub static MESH: phong::Mesh<'static>`, every
//! path fully qualified, so `include!` of it compiles in any `no_std` crate that depends on
//! `phong`. The numbers come from [`crate::convert::mesh`], the conversion `phong-sim render`
//! uses for a scene naming the same OBJ with the same `normals`: the board draws the
//! simulator's picture bit for bit (`tests/bake.rs` checks it). The text is a function of the
//! file's bytes, its name as given and the options alone, so a re-bake is byte-identical.
#![allow(
    clippy::float_arithmetic,
    reason = "the host scales the f64 model before converting it"
)]

use crate::convert::{self, ConvertError, CoreMesh};
use crate::scene::{self, LoadError, NormalMethod, ObjMesh};
use phong::{ObjCoord, Point, Unit, UnitVec};
use std::fmt;
use std::path::Path;

/// How to bake: the `--normals` and `--scale` options.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Vertex normals: the OBJ's own `vn` (`File`) or computed as a scene's `normals` would
    /// be (`Average`, `Area`, `Edges`).
    pub normals: NormalMethod,
    /// Every coordinate is multiplied by this (finite, > 0) before it is converted.
    pub scale: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            normals: NormalMethod::Average,
            scale: 1.0,
        }
    }
}

impl Options {
    /// The options as they are written on the command line (and in the file's header).
    pub fn args(&self) -> String {
        format!(
            "--normals {} --scale {}",
            method_name(self.normals),
            self.scale
        )
    }
}

/// The command-line name of a normal method (as in a scene's `normals`).
pub fn method_name(m: NormalMethod) -> &'static str {
    match m {
        NormalMethod::File => "file",
        NormalMethod::Average => "average",
        NormalMethod::Area => "area",
        NormalMethod::Edges => "edges",
    }
}

/// Why a model cannot be baked. Displays as `FILE: ...`, like the loader's errors.
#[derive(Clone, Debug, PartialEq)]
pub enum BakeError {
    /// The OBJ file cannot be read or parsed (the loader's own message: file, line, why).
    Load(LoadError),
    /// `--scale` is zero, negative or not finite.
    Scale {
        /// The model file.
        file: String,
        /// The value given.
        scale: f64,
    },
    /// The model has no triangles.
    Empty {
        /// The model file.
        file: String,
    },
    /// A coordinate times `--scale` does not fit the core's object space, Q8.24.
    OutOfRange {
        /// The model file.
        file: String,
        /// The vertex, 1-based as OBJ faces name it.
        vertex: usize,
        /// `x`, `y` or `z`.
        axis: char,
        /// The coordinate in the file.
        value: f64,
        /// The scale it was multiplied by.
        scale: f64,
        /// The largest coordinate magnitude of the model, for the advice.
        largest: f64,
    },
    /// `--normals file` and a face corner without a normal.
    NoNormal {
        /// The model file.
        file: String,
        /// The line of the face.
        line: usize,
    },
    /// The conversion refused the mesh (more than [`scene::MAX_VERTICES`] vertices, or
    /// normals the core's `vertex_normals` cannot sum).
    Convert {
        /// The model file.
        file: String,
        /// The conversion's error.
        error: ConvertError,
    },
}

impl fmt::Display for BakeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BakeError::Load(e) => write!(f, "{e}"),
            BakeError::Scale { file, scale } => write!(
                f,
                "{file}: --scale {}: must be a finite number above 0",
                short(*scale)
            ),
            BakeError::Empty { file } => write!(f, "{file}: the model has no faces (no `f` lines)"),
            BakeError::OutOfRange {
                file,
                vertex,
                axis,
                value,
                scale,
                largest,
            } => write!(
                f,
                "{file}: vertex {vertex}: {axis} = {} times --scale {} is {}, outside the core's \
                 object space (phong::ObjCoord, Q8.24: -128 <= x < 128); the largest coordinate \
                 is {}, so --scale must be below {}",
                short(*value),
                short(*scale),
                short(value * scale),
                short(*largest),
                short(128.0 / largest)
            ),
            BakeError::NoNormal { file, line } => write!(
                f,
                "{file}: line {line}: --normals file needs a normal at every face corner, but \
                 this face has none (write its corners as v//vn or v/vt/vn, or choose --normals \
                 average, area or edges)"
            ),
            BakeError::Convert { file, error } => write!(f, "{file}: {}", error.message),
        }
    }
}

impl std::error::Error for BakeError {}

/// `x` to 6 significant digits for messages, in exponent form outside [1e-4, 1e9).
fn short(x: f64) -> String {
    if !x.is_finite() || x == 0.0 {
        return format!("{x}");
    }
    if !(1e-4..1e9).contains(&x.abs()) {
        return format!("{:e}", format!("{x:.5e}").parse::<f64>().unwrap_or(x));
    }
    let digits = (5 - x.abs().log10().floor() as i32).max(0) as usize;
    let s = format!("{x:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

impl From<LoadError> for BakeError {
    fn from(e: LoadError) -> Self {
        BakeError::Load(e)
    }
}

/// A baked model: the mesh in the core's formats and the Rust source that holds it.
#[derive(Clone, Debug, PartialEq)]
pub struct Baked {
    /// The mesh, as the source's `POSITIONS`, `NORMALS` and `TRIANGLES` hold it.
    pub mesh: CoreMesh,
    /// The Rust source to write.
    pub source: String,
}

/// Reads and bakes the OBJ file `model`; `output` is only named in the header. What
/// `phong-sim bake MODEL -o OUTPUT` does before it writes [`Baked::source`].
pub fn bake_file(model: &Path, output: &Path, opts: &Options) -> Result<Baked, BakeError> {
    let obj = scene::load_obj_with_lines(model)?;
    bake_obj(
        &obj,
        &model.display().to_string(),
        &output.display().to_string(),
        opts,
    )
}

/// Bakes OBJ text; `model` and `output` are the names written in messages and the header.
pub fn bake_text(
    text: &str,
    model: &str,
    output: &str,
    opts: &Options,
) -> Result<Baked, BakeError> {
    let obj = scene::parse_obj_with_lines(text, model)?;
    bake_obj(&obj, model, output, opts)
}

/// Bakes a parsed OBJ; `model` and `output` are the names written in messages and the header.
pub fn bake_obj(
    obj: &ObjMesh,
    model: &str,
    output: &str,
    opts: &Options,
) -> Result<Baked, BakeError> {
    let mesh = bake_mesh(obj, model, opts)?;
    let source = rust_source(&mesh, model, output, opts);
    Ok(Baked { mesh, source })
}

/// The model in the core's formats: every `v` (used by a face or not) multiplied by
/// `opts.scale` in f64 and checked against Q8.24, then converted by [`convert::mesh`] with no
/// power-of-two shift (a scene would shift a mesh reaching 127 or more; a baked one is
/// refused past the format's range instead).
pub fn bake_mesh(obj: &ObjMesh, model: &str, opts: &Options) -> Result<CoreMesh, BakeError> {
    let file = || model.to_string();
    if !(opts.scale.is_finite() && opts.scale > 0.0) {
        return Err(BakeError::Scale {
            file: file(),
            scale: opts.scale,
        });
    }
    let m = &obj.mesh;
    if m.triangle_count() == 0 {
        return Err(BakeError::Empty { file: file() });
    }
    if opts.normals == NormalMethod::File {
        let bare = m.faces.iter().position(|f| f.iter().any(|c| c.n.is_none()));
        if let Some(i) = bare {
            return Err(BakeError::NoNormal {
                file: file(),
                line: obj.face_lines.get(i).copied().unwrap_or(0),
            });
        }
    }
    let largest = m
        .positions
        .iter()
        .flatten()
        .fold(0.0f64, |a, c| a.max(c.abs()));
    let mut scaled = m.clone();
    for (i, p) in scaled.positions.iter_mut().enumerate() {
        for (c, axis) in p.iter_mut().zip(['x', 'y', 'z']) {
            let value = *c;
            *c *= opts.scale;
            if ObjCoord::checked_from_num(*c).is_none() {
                return Err(BakeError::OutOfRange {
                    file: file(),
                    vertex: i + 1,
                    axis,
                    value,
                    scale: opts.scale,
                    largest,
                });
            }
        }
    }
    convert::mesh(&scaled, opts.normals, 0, "mesh").map_err(|error| BakeError::Convert {
        file: file(),
        error,
    })
}

/// Bytes of a `&[T]` on a 32-bit target (pointer and length): `MESH` holds three.
const SLICE_BYTES_32: usize = 8;

/// The Rust source of a baked mesh, with its header.
pub fn rust_source(mesh: &CoreMesh, model: &str, output: &str, opts: &Options) -> String {
    let (n, t) = (mesh.positions.len(), mesh.triangles.len());
    let sizes = [
        ("POSITIONS", n * std::mem::size_of::<Point>()),
        ("NORMALS", n * std::mem::size_of::<UnitVec>()),
        ("TRIANGLES", t * std::mem::size_of::<[u16; 3]>()),
        ("MESH", 3 * SLICE_BYTES_32),
    ];
    let total: usize = sizes.iter().map(|s| s.1).sum();
    let mut s = String::new();
    let mut line = |text: &str| {
        s.push_str(text);
        s.push('\n');
    };
    line(&format!("// Generated by `phong-sim bake` from {model}"));
    line(&format!(
        "// with {}. Do not edit by hand: regenerate it from the repository root with",
        opts.args()
    ));
    line("//");
    line(&format!(
        "//     cargo run -p phong-sim -- bake {model} {} -o {output}",
        opts.args()
    ));
    line("//");
    line(&format!("// {n} vertices, {t} triangles."));
    line("// Bounds in object space after --scale (phong::ObjCoord, Q8.24):");
    for (k, axis) in ["x", "y", "z"].iter().enumerate() {
        let lo = mesh
            .positions
            .iter()
            .map(|p| p[k])
            .min()
            .unwrap_or(ObjCoord::ZERO);
        let hi = mesh
            .positions
            .iter()
            .map(|p| p[k])
            .max()
            .unwrap_or(ObjCoord::ZERO);
        line(&format!(
            "//     {axis}: {:>10.6} ..= {:>10.6}",
            lo.to_num::<f64>(),
            hi.to_num::<f64>()
        ));
    }
    line("// Flash, in bytes (MESH: three slices on a 32-bit target):");
    for (name, bytes) in sizes {
        line(&format!("//     {name:<9} {bytes:>7}"));
    }
    line(&format!("//     {:<9} {total:>7}", "total"));
    line("//");
    line("// Use: `include!` this file in a crate that depends on `phong` (every path is fully");
    line("// qualified, nothing to import) and draw `MESH` in a `phong::Object`.");
    line("");
    line(&format!(
        "/// Vertex positions in object space ({n}), as raw Q8.24 bits."
    ));
    line(&format!("pub static POSITIONS: [phong::Point; {n}] = ["));
    for p in &mesh.positions {
        line(&format!("    {},", triple(p.map(obj_coord))));
    }
    line("];");
    line("");
    line(&format!(
        "/// Unit vertex normals (`--normals {}`), one per position, as raw Q2.30 bits.",
        method_name(opts.normals)
    ));
    line(&format!("pub static NORMALS: [phong::UnitVec; {n}] = ["));
    for v in &mesh.normals {
        line(&format!("    {},", triple(v.map(unit))));
    }
    line("];");
    line("");
    line(
        "/// Triangles: indices into `POSITIONS` and `NORMALS`, counter-clockwise from the front.",
    );
    line(&format!("pub static TRIANGLES: [[u16; 3]; {t}] = ["));
    for row in mesh.triangles.chunks(8) {
        let row: Vec<String> = row
            .iter()
            .map(|[a, b, c]| format!("[{a}, {b}, {c}]"))
            .collect();
        line(&format!("    {},", row.join(", ")));
    }
    line("];");
    line("");
    line(&format!("/// The model {model} as a `phong::Mesh`."));
    line("pub static MESH: phong::Mesh<'static> = phong::Mesh {");
    line("    positions: &POSITIONS,");
    line("    normals: &NORMALS,");
    line("    triangles: &TRIANGLES,");
    line("};");
    s
}

fn obj_coord(c: ObjCoord) -> String {
    format!("phong::ObjCoord::from_bits({})", c.to_bits())
}

fn unit(c: Unit) -> String {
    format!("phong::Unit::from_bits({})", c.to_bits())
}

fn triple([a, b, c]: [String; 3]) -> String {
    format!("[{a}, {b}, {c}]")
}
