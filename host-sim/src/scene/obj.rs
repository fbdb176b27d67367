//! Wavefront OBJ meshes: `v`, `vn` and `f` (every index form, negative indices, polygons of
//! 3 or more corners). See `docs/scene-loader.md` for what is ignored and what is an error.

use std::path::Path;

use super::error::LoadError;
use super::model::{Corner, Mesh};

/// Most vertex positions (and, separately, most normals) a mesh may have: the core indexes
/// them with `u16`.
pub const MAX_VERTICES: usize = 65535;

/// Statements that are read and ignored (they carry nothing the renderers use).
const IGNORED: &[&str] = &[
    "vt",
    "vp",
    "o",
    "g",
    "s",
    "mg",
    "usemtl",
    "mtllib",
    "l",
    "p",
    "maplib",
    "usemap",
    "bevel",
    "c_interp",
    "d_interp",
    "lod",
    "shadow_obj",
    "trace_obj",
];

/// Free-form geometry statements, which this loader refuses rather than drawing nothing.
const FREE_FORM: &[&str] = &[
    "cstype", "deg", "bmat", "step", "curv", "curv2", "surf", "parm", "trim", "hole", "scrv", "sp",
    "end", "con", "ctech", "stech",
];

/// A mesh read from an OBJ file, with the line of each face (1-based) for later messages.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjMesh {
    /// The mesh.
    pub mesh: Mesh,
    /// `face_lines[i]` is the line of the file where `mesh.faces[i]` starts.
    pub face_lines: Vec<usize>,
}

/// Parses OBJ text. `file_name` is only used in messages.
pub fn parse_obj(text: &str, file_name: &str) -> Result<Mesh, LoadError> {
    parse_obj_with_lines(text, file_name).map(|m| m.mesh)
}

/// Reads and parses an OBJ file.
pub fn load_obj(path: &Path) -> Result<Mesh, LoadError> {
    load_obj_with_lines(path).map(|m| m.mesh)
}

/// Reads and parses an OBJ file, keeping the line of each face.
pub fn load_obj_with_lines(path: &Path) -> Result<ObjMesh, LoadError> {
    let name = path.display().to_string();
    let bytes = std::fs::read(path)
        .map_err(|e| LoadError::new(&name, "(file)", format!("cannot read the file: {e}")))?;
    let text = String::from_utf8(bytes)
        .map_err(|e| LoadError::new(&name, "(file)", format!("not UTF-8 text: {e}")))?;
    parse_obj_with_lines(&text, &name)
}

/// One corner as written, with 0-based indices (negative ones already resolved) that are
/// checked against the final counts at the end: positive indices may name elements defined
/// further down the file.
struct RawCorner {
    v: u64,
    vt: Option<u64>,
    vn: Option<u64>,
}

/// Parses OBJ text, keeping the line of each face.
pub fn parse_obj_with_lines(text: &str, file_name: &str) -> Result<ObjMesh, LoadError> {
    let err = |line: usize, msg: String| LoadError::new(file_name, format!("line {line}"), msg);
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);

    let mut mesh = Mesh::default();
    let mut n_texcoords: u64 = 0;
    let mut raw_faces: Vec<(usize, Vec<RawCorner>)> = Vec::new();

    let mut lines = text.split('\n').enumerate().peekable();
    while let Some((i, first)) = lines.next() {
        let line_no = i + 1;
        // A backslash at the end (before any comment) continues the statement on the next
        // line; the statement is reported at its first line.
        let mut logical = String::new();
        let mut cur = first;
        loop {
            let raw = cur.strip_suffix('\r').unwrap_or(cur);
            let body = raw.split('#').next().unwrap_or("");
            match body.trim_end().strip_suffix('\\') {
                Some(head) => {
                    logical.push_str(head);
                    logical.push(' ');
                    match lines.next() {
                        Some((_, next)) => cur = next,
                        None => break,
                    }
                }
                None => {
                    logical.push_str(body);
                    break;
                }
            }
        }

        let mut tokens = logical.split_whitespace();
        let Some(keyword) = tokens.next() else {
            continue;
        };
        let args: Vec<&str> = tokens.collect();
        match keyword {
            "v" => {
                if !matches!(args.len(), 3 | 4 | 6) {
                    return Err(err(
                        line_no,
                        format!(
                            "`v` needs 3 numbers (x y z), optionally followed by w or by r g b; \
                             found {}",
                            args.len()
                        ),
                    ));
                }
                let mut p = [0.0; 3];
                for (k, a) in args.iter().enumerate() {
                    let x = number(a).map_err(|m| err(line_no, m))?;
                    if k < 3 {
                        p[k] = x;
                    }
                }
                if mesh.positions.len() >= MAX_VERTICES {
                    return Err(err(
                        line_no,
                        format!(
                            "too many vertices: a mesh may have at most {MAX_VERTICES} (the core \
                             indexes vertices with u16)"
                        ),
                    ));
                }
                mesh.positions.push(p);
            }
            "vn" => {
                if args.len() != 3 {
                    return Err(err(
                        line_no,
                        format!("`vn` needs 3 numbers (x y z); found {}", args.len()),
                    ));
                }
                let mut n = [0.0; 3];
                for (k, a) in args.iter().enumerate() {
                    n[k] = number(a).map_err(|m| err(line_no, m))?;
                }
                if mesh.normals.len() >= MAX_VERTICES {
                    return Err(err(
                        line_no,
                        format!(
                            "too many normals: a mesh may have at most {MAX_VERTICES} (the core \
                             indexes them with u16)"
                        ),
                    ));
                }
                mesh.normals.push(n);
            }
            "vt" => {
                n_texcoords += 1;
            }
            "f" | "fo" => {
                if args.len() < 3 {
                    return Err(err(
                        line_no,
                        format!("a face needs at least 3 corners; found {}", args.len()),
                    ));
                }
                let counts = Counts {
                    v: mesh.positions.len() as u64,
                    vt: n_texcoords,
                    vn: mesh.normals.len() as u64,
                };
                let mut corners = Vec::with_capacity(args.len());
                for a in &args {
                    corners.push(corner(a, counts).map_err(|m| err(line_no, m))?);
                }
                let with_n = corners.iter().filter(|c| c.vn.is_some()).count();
                if with_n != 0 && with_n != corners.len() {
                    return Err(err(
                        line_no,
                        "the face mixes corners with and without normals (`v//vn` and `v`)"
                            .to_string(),
                    ));
                }
                let with_t = corners.iter().filter(|c| c.vt.is_some()).count();
                if with_t != 0 && with_t != corners.len() {
                    return Err(err(
                        line_no,
                        "the face mixes corners with and without texture coordinates".to_string(),
                    ));
                }
                raw_faces.push((line_no, corners));
            }
            k if IGNORED.contains(&k) => {}
            k if FREE_FORM.contains(&k) => {
                return Err(err(
                    line_no,
                    format!("free-form geometry (`{k}`) is not supported; export polygons"),
                ));
            }
            k => {
                return Err(err(line_no, format!("unknown statement `{}`", shorten(k))));
            }
        }
    }

    // Resolve and range-check the indices now that every element is known.
    let n_pos = mesh.positions.len() as u64;
    let n_nrm = mesh.normals.len() as u64;
    let mut face_lines = Vec::with_capacity(raw_faces.len());
    for (line_no, corners) in raw_faces {
        let mut face = Vec::with_capacity(corners.len());
        for c in corners {
            let v = c.v;
            if v >= n_pos {
                return Err(err(
                    line_no,
                    format!(
                        "the face names vertex {} but the file has {} vertices",
                        v + 1,
                        n_pos
                    ),
                ));
            }
            if let Some(t) = c.vt {
                if t >= n_texcoords {
                    return Err(err(
                        line_no,
                        format!(
                            "the face names texture coordinate {} but the file has {}",
                            t + 1,
                            n_texcoords
                        ),
                    ));
                }
            }
            let n = match c.vn {
                Some(n) => {
                    if n >= n_nrm {
                        return Err(err(
                            line_no,
                            format!(
                                "the face names normal {} but the file has {} normals",
                                n + 1,
                                n_nrm
                            ),
                        ));
                    }
                    Some(n as u32)
                }
                None => None,
            };
            face.push(Corner { v: v as u32, n });
        }
        mesh.faces.push(face);
        face_lines.push(line_no);
    }
    Ok(ObjMesh { mesh, face_lines })
}

/// Element counts so far (for negative indices).
#[derive(Clone, Copy)]
struct Counts {
    v: u64,
    vt: u64,
    vn: u64,
}

/// Parses one face corner: `v`, `v/vt`, `v//vn` or `v/vt/vn`.
fn corner(token: &str, counts: Counts) -> Result<RawCorner, String> {
    let parts: Vec<&str> = token.split('/').collect();
    let bad = || {
        format!(
            "bad face corner `{}`: expected v, v/vt, v//vn or v/vt/vn with integer indices",
            shorten(token)
        )
    };
    let (v, vt, vn) = match parts.as_slice() {
        [v] => (*v, None, None),
        [v, t] => (*v, Some(*t), None),
        [v, t, n] => (*v, if t.is_empty() { None } else { Some(*t) }, Some(*n)),
        _ => return Err(bad()),
    };
    if v.is_empty() || vt == Some("") || vn == Some("") {
        return Err(bad());
    }
    let v = index(v, counts.v, "vertex", token)?;
    let vt = vt
        .map(|t| index(t, counts.vt, "texture coordinate", token))
        .transpose()?;
    let vn = vn
        .map(|n| index(n, counts.vn, "normal", token))
        .transpose()?;
    Ok(RawCorner { v, vt, vn })
}

/// Parses an OBJ index (1-based, or negative: relative to the elements defined so far).
fn index(s: &str, so_far: u64, what: &str, token: &str) -> Result<u64, String> {
    let i: i64 = s.parse().map_err(|_| {
        format!(
            "bad {what} index `{}` in face corner `{}`",
            shorten(s),
            shorten(token)
        )
    })?;
    if i == 0 {
        return Err(format!(
            "{what} index 0 in face corner `{}` (OBJ indices start at 1; negative ones count \
             back from the last defined)",
            shorten(token)
        ));
    }
    if i > 0 {
        Ok(i as u64 - 1)
    } else {
        let back = i.unsigned_abs();
        if back > so_far {
            return Err(format!(
                "relative {what} index {i} reaches before the first {what} ({so_far} defined so far)"
            ));
        }
        Ok(so_far - back)
    }
}

/// Parses a finite number.
fn number(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        Ok(_) => Err(format!("number `{}` is not finite", shorten(s))),
        Err(_) => Err(format!("bad number `{}`", shorten(s))),
    }
}

/// A token cut to a readable length for messages.
fn shorten(s: &str) -> String {
    const MAX: usize = 40;
    if s.chars().count() <= MAX {
        s.to_string()
    } else {
        let mut t: String = s.chars().take(MAX).collect();
        t.push_str("...");
        t
    }
}
