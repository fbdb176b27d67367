//! The scene file loader: JSON text to a validated [`Scene`], following
//! `docs/scene-format.md` to the letter (and `docs/scene-loader.md` where it is silent).

use std::path::{Path, PathBuf};

use super::error::LoadError;
use super::jval::{self, JVal};
use super::model::*;
use super::obj;
use super::primitives::{BoardCells, Primitive};

/// Reads, parses and validates the scene file at `path`. Relative paths inside it are taken
/// from its folder; `Scene::source` is `Some(path)`.
pub fn load_scene(path: &Path) -> Result<Scene, LoadError> {
    let name = path.display().to_string();
    let bytes = std::fs::read(path)
        .map_err(|e| LoadError::new(&name, "(file)", format!("cannot read the file: {e}")))?;
    let text = String::from_utf8(bytes)
        .map_err(|e| LoadError::new(&name, "(file)", format!("not UTF-8 text: {e}")))?;
    let base = path.parent().unwrap_or(Path::new(""));
    let mut scene = parse_scene(&text, base, &name)?;
    scene.source = Some(path.to_path_buf());
    Ok(scene)
}

/// Parses and validates scene text. `base_dir` is the folder relative paths (OBJ files) are
/// taken from; `file_name` names the scene in messages. `Scene::source` is `None`.
pub fn parse_scene(text: &str, base_dir: &Path, file_name: &str) -> Result<Scene, LoadError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let root = jval::parse(text).map_err(|f| {
        let field = if f.path.is_empty() {
            TOP.to_string()
        } else {
            f.path
        };
        let (line, column) = (f.error.line(), f.error.column());
        let message = if f.duplicate {
            format!("duplicate key (line {line} column {column}); each key may appear only once")
        } else {
            format!(
                "invalid JSON at line {line} column {column}: {}",
                strip_position(&f.error)
            )
        };
        LoadError::new(file_name, field, message)
    })?;
    let cx = Cx {
        file: file_name,
        base_dir,
    };
    cx.scene(&root)
}

/// serde_json's message without its trailing " at line L column C" (we say it separately).
fn strip_position(e: &serde_json::Error) -> String {
    let s = e.to_string();
    match s.rfind(" at line ") {
        Some(i) => s[..i].to_string(),
        None => s,
    }
}

/// The name of the top-level object in messages.
const TOP: &str = "(top level)";

/// Loading context: the scene's name for messages and its folder.
struct Cx<'a> {
    file: &'a str,
    base_dir: &'a Path,
}

type R<T> = Result<T, LoadError>;

/// The fields of one JSON object, checked against the keys it may have.
struct Fields<'v> {
    path: String,
    fields: &'v [(String, JVal)],
}

impl<'v> Fields<'v> {
    fn get(&self, key: &str) -> Option<&'v JVal> {
        self.fields.iter().find(|(k, _)| k == key).map(|(_, v)| v)
    }
    fn at(&self, key: &str) -> String {
        if self.path == TOP {
            key.to_string()
        } else {
            jval::join(&self.path, key)
        }
    }
}

impl Cx<'_> {
    fn err(&self, field: impl Into<String>, message: impl Into<String>) -> LoadError {
        LoadError::new(self.file, field, message)
    }

    fn type_err(&self, path: &str, expected: &str, v: &JVal) -> LoadError {
        self.err(path, format!("expected {expected}, found {}", describe(v)))
    }

    /// `v` as an object whose keys are all in `allowed`.
    fn object<'v>(&self, v: &'v JVal, path: &str, allowed: &[&str]) -> R<Fields<'v>> {
        let JVal::Obj(fields) = v else {
            return Err(self.type_err(path, "an object", v));
        };
        let f = Fields {
            path: path.to_string(),
            fields,
        };
        for (k, _) in fields.iter() {
            if !allowed.contains(&k.as_str()) {
                return Err(self.err(
                    f.at(k),
                    format!("unknown field (expected one of: {})", allowed.join(", ")),
                ));
            }
        }
        Ok(f)
    }

    fn number(&self, v: &JVal, path: &str) -> R<f64> {
        match v {
            JVal::Int(i) => Ok(*i as f64),
            JVal::Float(x) if x.is_finite() => Ok(*x),
            JVal::Float(_) => Err(self.err(path, "must be a finite number")),
            _ => Err(self.type_err(path, "a number", v)),
        }
    }

    /// An integer; a number with a zero fraction such as `4.0` is accepted.
    fn integer(&self, v: &JVal, path: &str) -> R<i128> {
        match v {
            JVal::Int(i) => Ok(*i),
            JVal::Float(x) if x.is_finite() && x.fract() == 0.0 => Ok(*x as i128),
            JVal::Float(x) if x.is_finite() => {
                Err(self.err(path, format!("must be an integer; got {}", num(*x))))
            }
            JVal::Float(_) => Err(self.err(path, "must be a finite integer")),
            _ => Err(self.type_err(path, "an integer", v)),
        }
    }

    fn int_in(&self, v: &JVal, path: &str, lo: i128, hi: i128) -> R<i128> {
        let i = self.integer(v, path)?;
        if (lo..=hi).contains(&i) {
            Ok(i)
        } else {
            let shown = match v {
                JVal::Float(x) => num(*x),
                _ => i.to_string(),
            };
            Err(self.err(
                path,
                format!("must be an integer in {lo}..={hi}; got {shown}"),
            ))
        }
    }

    fn boolean(&self, v: &JVal, path: &str) -> R<bool> {
        match v {
            JVal::Bool(b) => Ok(*b),
            _ => Err(self.type_err(path, "true or false", v)),
        }
    }

    fn string<'v>(&self, v: &'v JVal, path: &str) -> R<&'v str> {
        match v {
            JVal::Str(s) => Ok(s),
            _ => Err(self.type_err(path, "a string", v)),
        }
    }

    fn choice<T: Copy>(&self, v: &JVal, path: &str, options: &[(&str, T)]) -> R<T> {
        let names: Vec<String> = options.iter().map(|(n, _)| format!("\"{n}\"")).collect();
        let expected = format!("one of {}", names.join(", "));
        let JVal::Str(s) = v else {
            return Err(self.type_err(path, &expected, v));
        };
        options
            .iter()
            .find(|(n, _)| n == s)
            .map(|(_, t)| *t)
            .ok_or_else(|| self.err(path, format!("expected {expected}, found \"{}\"", short(s))))
    }

    fn array<'v>(&self, v: &'v JVal, path: &str, what: &str) -> R<&'v [JVal]> {
        match v {
            JVal::Arr(a) => Ok(a),
            _ => Err(self.type_err(path, what, v)),
        }
    }

    /// An array of exactly `N` numbers.
    fn numbers<const N: usize>(&self, v: &JVal, path: &str) -> R<[f64; N]> {
        let what = format!("an array of {N} numbers");
        let a = self.array(v, path, &what)?;
        if a.len() != N {
            return Err(self.err(path, format!("expected {what}, found {} elements", a.len())));
        }
        let mut out = [0.0; N];
        for (i, x) in a.iter().enumerate() {
            out[i] = self.number(x, &format!("{path}[{i}]"))?;
        }
        Ok(out)
    }

    /// A direction: 3 numbers whose squared length is a positive, finite, normal f64 (so it
    /// can be normalised without overflow or underflow).
    fn direction(&self, v: &JVal, path: &str) -> R<[f64; 3]> {
        let d = self.numbers::<3>(v, path)?;
        self.check_direction(d, path, "")?;
        Ok(d)
    }

    fn check_direction(&self, d: [f64; 3], path: &str, what: &str) -> R<()> {
        let l2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        if d == [0.0; 3] {
            Err(self.err(path, format!("{what}zero-length direction")))
        } else if !(l2.is_finite() && l2 >= f64::MIN_POSITIVE) {
            Err(self.err(
                path,
                format!("{what}length too small or too large to normalise"),
            ))
        } else {
            Ok(())
        }
    }

    fn scene(&self, root: &JVal) -> R<Scene> {
        let f = self.object(
            root,
            TOP,
            &[
                "size",
                "pixel_format",
                "background",
                "shading",
                "camera",
                "lights",
                "ambient",
                "gamma",
                "objects",
            ],
        )?;

        let size = f
            .get("size")
            .ok_or_else(|| self.err("size", "required field is missing"))?;
        let sz = self.array(size, "size", "an array [width, height]")?;
        if sz.len() != 2 {
            return Err(self.err(
                "size",
                format!(
                    "expected an array [width, height], found {} elements",
                    sz.len()
                ),
            ));
        }
        let width = self.int_in(&sz[0], "size[0]", 1, 4096)? as u32;
        let height = self.int_in(&sz[1], "size[1]", 1, 4096)? as u32;

        let pixel_format = match f.get("pixel_format") {
            None => PixelFormat::Rgb888,
            Some(v) => self.choice(
                v,
                "pixel_format",
                &[
                    ("rgb888", PixelFormat::Rgb888),
                    ("rgb565", PixelFormat::Rgb565),
                    ("gray8", PixelFormat::Gray8),
                ],
            )?,
        };

        let background = match f.get("background") {
            None => [0, 0, 0],
            Some(v) => {
                let a = self.array(v, "background", "an array [r, g, b]")?;
                if a.len() != 3 {
                    return Err(self.err(
                        "background",
                        format!("expected an array [r, g, b], found {} elements", a.len()),
                    ));
                }
                let mut bg = [0u8; 3];
                for (i, x) in a.iter().enumerate() {
                    bg[i] = self.int_in(x, &format!("background[{i}]"), 0, 255)? as u8;
                }
                bg
            }
        };

        let shading = match f.get("shading") {
            None => Shading::Phong,
            Some(v) => self.choice(
                v,
                "shading",
                &[
                    ("faceted", Shading::Faceted),
                    ("warnock", Shading::Warnock),
                    ("gouraud", Shading::Gouraud),
                    ("phong", Shading::Phong),
                ],
            )?,
        };

        let camera = match f.get("camera") {
            None => return Err(self.err("camera", "required field is missing")),
            Some(v) => self.camera(v)?,
        };

        let lights = match f.get("lights") {
            None => vec![Light {
                direction: [0.0, 0.0, 1.0],
                intensity: 1.0,
            }],
            Some(v) => {
                let a = self.array(v, "lights", "an array of lights")?;
                let mut out = Vec::with_capacity(a.len());
                for (i, l) in a.iter().enumerate() {
                    out.push(self.light(l, &format!("lights[{i}]"))?);
                }
                out
            }
        };

        let ambient = match f.get("ambient") {
            None => 0.1,
            Some(v) => {
                let x = self.number(v, "ambient")?;
                if x < 0.0 {
                    return Err(self.err("ambient", format!("must be >= 0; got {}", num(x))));
                }
                x
            }
        };

        let gamma = match f.get("gamma") {
            None => 2.2,
            Some(v) => {
                let x = self.number(v, "gamma")?;
                if x <= 0.0 {
                    return Err(self.err("gamma", format!("must be > 0; got {}", num(x))));
                }
                x
            }
        };

        let objects = match f.get("objects") {
            None => return Err(self.err("objects", "required field is missing")),
            Some(v) => {
                let a = self.array(v, "objects", "an array of objects")?;
                let mut out = Vec::with_capacity(a.len());
                for (i, o) in a.iter().enumerate() {
                    out.push(self.object_entry(o, &format!("objects[{i}]"))?);
                }
                out
            }
        };

        Ok(Scene {
            source: None,
            width,
            height,
            pixel_format,
            background,
            shading,
            camera,
            lights,
            ambient,
            gamma,
            objects,
        })
    }

    fn camera(&self, v: &JVal) -> R<Camera> {
        const ALL: &[&str] = &[
            "eye",
            "target",
            "up",
            "projection",
            "view_height",
            "fov_y_deg",
            "near",
        ];
        // Read the projection first: it decides which other keys are allowed.
        let JVal::Obj(fields) = v else {
            return Err(self.type_err("camera", "an object", v));
        };
        let projection_kind = match fields.iter().find(|(k, _)| k == "projection") {
            None => "orthographic",
            Some((_, p)) => self.choice(
                p,
                "camera.projection",
                &[
                    ("orthographic", "orthographic"),
                    ("perspective", "perspective"),
                ],
            )?,
        };
        let allowed: &[&str] = if projection_kind == "orthographic" {
            &["eye", "target", "up", "projection", "view_height"]
        } else {
            &["eye", "target", "up", "projection", "fov_y_deg", "near"]
        };
        for (k, _) in fields.iter() {
            if !allowed.contains(&k.as_str()) {
                let msg = if ALL.contains(&k.as_str()) {
                    format!("not allowed with the {projection_kind} projection")
                } else {
                    format!("unknown field (expected one of: {})", allowed.join(", "))
                };
                return Err(self.err(format!("camera.{k}"), msg));
            }
        }
        let f = Fields {
            path: "camera".to_string(),
            fields,
        };
        let req = |key: &str| {
            f.get(key).ok_or_else(|| {
                let extra = match key {
                    "view_height" => " (required for the orthographic projection)",
                    "fov_y_deg" | "near" => " (required for the perspective projection)",
                    _ => "",
                };
                self.err(f.at(key), format!("required field is missing{extra}"))
            })
        };
        let eye = self.numbers::<3>(req("eye")?, "camera.eye")?;
        let target = self.numbers::<3>(req("target")?, "camera.target")?;
        let up = self.numbers::<3>(req("up")?, "camera.up")?;
        let view = [target[0] - eye[0], target[1] - eye[1], target[2] - eye[2]];
        if view == [0.0; 3] {
            return Err(self.err(
                "camera.target",
                "equals camera.eye: the view direction is zero",
            ));
        }
        self.check_direction(view, "camera.target", "target - eye: ")?;
        self.check_direction(up, "camera.up", "")?;
        let c = cross(unit(view), unit(up));
        if (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt() < 1e-9 {
            return Err(self.err(
                "camera.up",
                "is parallel to the view direction (target - eye), so it cannot fix the roll",
            ));
        }
        let projection = if projection_kind == "orthographic" {
            let h = self.number(req("view_height")?, "camera.view_height")?;
            if h <= 0.0 {
                return Err(self.err("camera.view_height", format!("must be > 0; got {}", num(h))));
            }
            Projection::Orthographic { view_height: h }
        } else {
            let fov = self.number(req("fov_y_deg")?, "camera.fov_y_deg")?;
            if !(fov > 0.0 && fov < 180.0) {
                return Err(self.err(
                    "camera.fov_y_deg",
                    format!("must be in (0, 180) degrees, exclusive; got {}", num(fov)),
                ));
            }
            let near = self.number(req("near")?, "camera.near")?;
            if near <= 0.0 {
                return Err(self.err("camera.near", format!("must be > 0; got {}", num(near))));
            }
            Projection::Perspective {
                fov_y_deg: fov,
                near,
            }
        };
        Ok(Camera {
            eye,
            target,
            up,
            projection,
        })
    }

    fn light(&self, v: &JVal, path: &str) -> R<Light> {
        let f = self.object(v, path, &["direction", "intensity"])?;
        let direction = match f.get("direction") {
            None => return Err(self.err(f.at("direction"), "required field is missing")),
            Some(d) => self.direction(d, &f.at("direction"))?,
        };
        let intensity = match f.get("intensity") {
            None => 1.0,
            Some(i) => {
                let x = self.number(i, &f.at("intensity"))?;
                if x < 0.0 {
                    return Err(
                        self.err(f.at("intensity"), format!("must be >= 0; got {}", num(x)))
                    );
                }
                x
            }
        };
        Ok(Light {
            direction,
            intensity,
        })
    }

    fn object_entry(&self, v: &JVal, path: &str) -> R<Object> {
        let f = self.object(
            v,
            path,
            &["mesh", "normals", "transform", "material", "two_sided"],
        )?;
        let mesh_path = f.at("mesh");
        let (mesh, face_lines, obj_file) = match f.get("mesh") {
            None => return Err(self.err(mesh_path, "required field is missing")),
            Some(m) => self.mesh(m, &mesh_path)?,
        };
        let normals = match f.get("normals") {
            None => NormalMethod::Average,
            Some(n) => self.choice(
                n,
                &f.at("normals"),
                &[
                    ("file", NormalMethod::File),
                    ("average", NormalMethod::Average),
                    ("area", NormalMethod::Area),
                    ("edges", NormalMethod::Edges),
                ],
            )?,
        };
        if normals == NormalMethod::File {
            for (i, face) in mesh.faces.iter().enumerate() {
                if face.iter().any(|c| c.n.is_none()) {
                    let place = match (&obj_file, face_lines.get(i)) {
                        (Some(name), Some(line)) => format!("{name} line {line}"),
                        _ => format!("face {}", i + 1),
                    };
                    return Err(self.err(
                        f.at("normals"),
                        format!(
                            "\"file\" needs a normal at every face corner, but {place} has none \
                             (write its corners as v//vn or v/vt/vn, or choose \"average\", \
                             \"area\" or \"edges\")"
                        ),
                    ));
                }
            }
        }
        let transform = match f.get("transform") {
            None => Transform::default(),
            Some(t) => self.transform(t, &f.at("transform"))?,
        };
        let material = match f.get("material") {
            None => Material {
                color: [0.8; 3],
                specular: 0.0,
                exponent: 1,
                reflectance: Reflectance::Constant,
            },
            Some(m) => self.material(m, &f.at("material"))?,
        };
        let two_sided = match f.get("two_sided") {
            None => false,
            Some(b) => self.boolean(b, &f.at("two_sided"))?,
        };
        Ok(Object {
            mesh,
            normals,
            transform,
            material,
            two_sided,
        })
    }

    /// The mesh, the line of each face (OBJ only) and the OBJ file's name.
    fn mesh(&self, v: &JVal, path: &str) -> R<(Mesh, Vec<usize>, Option<String>)> {
        let JVal::Obj(fields) = v else {
            return Err(self.type_err(path, "an object {\"obj\": ...} or {\"primitive\": ...}", v));
        };
        let has = |k: &str| fields.iter().any(|(key, _)| key == k);
        match (has("obj"), has("primitive")) {
            (true, true) => Err(self.err(path, "give either \"obj\" or \"primitive\", not both")),
            (false, false) => Err(self.err(
                path,
                "needs \"obj\": \"file.obj\" or \"primitive\": NAME (one of: ".to_string()
                    + &Primitive::NAMES.join(", ")
                    + ")",
            )),
            (true, false) => {
                let f = self.object(v, path, &["obj"])?;
                let obj_path = f.at("obj");
                let rel = self.string(f.get("obj").expect("checked"), &obj_path)?;
                if rel.is_empty() {
                    return Err(self.err(obj_path, "empty file name"));
                }
                let full: PathBuf = self.base_dir.join(rel);
                let shown = full.display().to_string();
                let bytes = std::fs::read(&full).map_err(|e| {
                    self.err(&obj_path, format!("cannot read OBJ file {shown}: {e}"))
                })?;
                let text = String::from_utf8(bytes).map_err(|e| {
                    self.err(
                        &obj_path,
                        format!("OBJ file {shown} is not UTF-8 text: {e}"),
                    )
                })?;
                let m = obj::parse_obj_with_lines(&text, &shown).map_err(|mut e| {
                    e.message = format!("{} (OBJ file of {} {obj_path})", e.message, self.file);
                    e
                })?;
                if m.mesh.faces.is_empty() {
                    return Err(self.err(obj_path, format!("OBJ file {shown} has no faces")));
                }
                Ok((m.mesh, m.face_lines, Some(shown)))
            }
            (false, true) => {
                let (_, name_v) = fields
                    .iter()
                    .find(|(k, _)| k == "primitive")
                    .expect("checked");
                let name_path = jval::join(path, "primitive");
                let name = self.string(name_v, &name_path)?;
                let mut prim = Primitive::default_for(name).ok_or_else(|| {
                    self.err(
                        &name_path,
                        format!(
                            "unknown primitive \"{}\" (expected one of: {})",
                            short(name),
                            Primitive::NAMES.join(", ")
                        ),
                    )
                })?;
                let mut allowed = vec!["primitive"];
                allowed.extend_from_slice(prim.param_names());
                let f = self.object(v, path, &allowed)?;
                self.primitive_params(&mut prim, &f)?;
                let mesh = prim.build().map_err(|e| {
                    if e.param.is_empty() {
                        self.err(path, e.message)
                    } else {
                        self.err(f.at(&e.param), e.message)
                    }
                })?;
                Ok((mesh, Vec::new(), None))
            }
        }
    }

    /// Overrides the defaults of `prim` with the parameters given (types checked here, ranges
    /// by `Primitive::validate`).
    fn primitive_params(&self, prim: &mut Primitive, f: &Fields<'_>) -> R<()> {
        // Small integer parameters: anything outside u32 is out of range anyway.
        let ranges = prim.clone();
        let int = |key: &str, slot: &mut u32| -> R<()> {
            if let Some(v) = f.get(key) {
                let (lo, hi) = ranges.int_range(key).unwrap_or((0, u32::MAX));
                *slot = self.int_in(v, &f.at(key), lo.into(), hi.into())? as u32;
            }
            Ok(())
        };
        let flag = |key: &str, slot: &mut bool| -> R<()> {
            if let Some(v) = f.get(key) {
                *slot = self.boolean(v, &f.at(key))?;
            }
            Ok(())
        };
        let num = |key: &str, slot: &mut f64| -> R<()> {
            if let Some(v) = f.get(key) {
                *slot = self.number(v, &f.at(key))?;
            }
            Ok(())
        };
        match prim {
            Primitive::Sphere { segments, rings } => {
                int("segments", segments)?;
                int("rings", rings)?;
            }
            Primitive::Icosphere { subdivisions } => int("subdivisions", subdivisions)?,
            Primitive::Cylinder { sides, caps }
            | Primitive::Cone { sides, caps }
            | Primitive::Prism { sides, caps } => {
                int("sides", sides)?;
                flag("caps", caps)?;
            }
            Primitive::Torus {
                major_radius,
                minor_radius,
                segments,
                rings,
            } => {
                num("major_radius", major_radius)?;
                num("minor_radius", minor_radius)?;
                int("segments", segments)?;
                int("rings", rings)?;
            }
            Primitive::Revolution { profile, segments } => {
                if let Some(v) = f.get("profile") {
                    let p = f.at("profile");
                    let a = self.array(v, &p, "an array of [r, y] points")?;
                    let mut out = Vec::with_capacity(a.len());
                    for (i, pt) in a.iter().enumerate() {
                        out.push(self.numbers::<2>(pt, &format!("{p}[{i}]"))?);
                    }
                    *profile = out;
                }
                int("segments", segments)?;
            }
            Primitive::Board {
                squares,
                size,
                cells,
            } => {
                int("squares", squares)?;
                num("size", size)?;
                if let Some(v) = f.get("cells") {
                    *cells = self.choice(
                        v,
                        &f.at("cells"),
                        &[
                            ("all", BoardCells::All),
                            ("dark", BoardCells::Dark),
                            ("light", BoardCells::Light),
                        ],
                    )?;
                }
            }
            Primitive::Molecule {
                atoms,
                segments,
                rings,
            } => {
                if let Some(v) = f.get("atoms") {
                    let p = f.at("atoms");
                    let a = self.array(v, &p, "an array of [x, y, z, r] atoms")?;
                    let mut out = Vec::with_capacity(a.len());
                    for (i, at) in a.iter().enumerate() {
                        out.push(self.numbers::<4>(at, &format!("{p}[{i}]"))?);
                    }
                    *atoms = out;
                }
                int("segments", segments)?;
                int("rings", rings)?;
            }
        }
        Ok(())
    }

    fn transform(&self, v: &JVal, path: &str) -> R<Transform> {
        let f = self.object(v, path, &["scale", "rotate_deg", "translate"])?;
        let mut t = Transform::default();
        if let Some(s) = f.get("scale") {
            let p = f.at("scale");
            t.scale = match s {
                JVal::Arr(_) => self.numbers::<3>(s, &p)?,
                JVal::Int(_) | JVal::Float(_) => [self.number(s, &p)?; 3],
                _ => return Err(self.type_err(&p, "a number or an array of 3 numbers", s)),
            };
            for (i, x) in t.scale.iter().enumerate() {
                let which = if matches!(s, JVal::Arr(_)) {
                    format!("{p}[{i}]")
                } else {
                    p.clone()
                };
                if *x == 0.0 {
                    return Err(self.err(which, "zero scale (the object would be flat)"));
                }
                if !(1.0 / x).is_finite() {
                    return Err(
                        self.err(which, format!("scale {} is too small to invert", num(*x)))
                    );
                }
            }
        }
        if let Some(r) = f.get("rotate_deg") {
            t.rotate_deg = self.numbers::<3>(r, &f.at("rotate_deg"))?;
        }
        if let Some(tr) = f.get("translate") {
            t.translate = self.numbers::<3>(tr, &f.at("translate"))?;
        }
        Ok(t)
    }

    fn material(&self, v: &JVal, path: &str) -> R<Material> {
        let f = self.object(v, path, &["color", "specular", "exponent", "reflectance"])?;
        let mut m = Material {
            color: [0.8; 3],
            specular: 0.0,
            exponent: 1,
            reflectance: Reflectance::Constant,
        };
        if let Some(c) = f.get("color") {
            let p = f.at("color");
            let (color, single) = match c {
                JVal::Arr(_) => (self.numbers::<3>(c, &p)?, false),
                JVal::Int(_) | JVal::Float(_) => ([self.number(c, &p)?; 3], true),
                _ => return Err(self.type_err(&p, "a number or an array [r, g, b]", c)),
            };
            for (i, x) in color.iter().enumerate() {
                if !(0.0..=1.0).contains(x) {
                    let which = if single {
                        p.clone()
                    } else {
                        format!("{p}[{i}]")
                    };
                    return Err(self.err(which, format!("must be in 0..=1; got {}", num(*x))));
                }
            }
            m.color = color;
        }
        if let Some(s) = f.get("specular") {
            let p = f.at("specular");
            let x = self.number(s, &p)?;
            if !(0.0..=1.0).contains(&x) {
                return Err(self.err(p, format!("must be in 0..=1; got {}", num(x))));
            }
            m.specular = x;
        }
        if let Some(e) = f.get("exponent") {
            m.exponent = self.int_in(e, &f.at("exponent"), 1, 1024)? as u32;
        }
        if let Some(r) = f.get("reflectance") {
            m.reflectance = self.choice(
                r,
                &f.at("reflectance"),
                &[
                    ("constant", Reflectance::Constant),
                    ("fresnel", Reflectance::Fresnel),
                ],
            )?;
        }
        Ok(m)
    }
}

/// A value's kind for messages, with short strings quoted.
fn describe(v: &JVal) -> String {
    match v {
        JVal::Str(s) => format!("the string \"{}\"", short(s)),
        JVal::Int(i) => format!("the number {i}"),
        JVal::Float(x) => format!("the number {}", num(*x)),
        JVal::Bool(b) => format!("{b}"),
        other => other.kind().to_string(),
    }
}

fn short(s: &str) -> String {
    if s.chars().count() <= 40 {
        s.to_string()
    } else {
        s.chars().take(40).collect::<String>() + "..."
    }
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Unit vector by scaling first (no overflow or underflow for any finite non-zero input).
fn unit(v: [f64; 3]) -> [f64; 3] {
    let m = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let s = [v[0] / m, v[1] / m, v[2] / m];
    let l = (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]).sqrt();
    [s[0] / l, s[1] / l, s[2] / l]
}

/// A number for messages: plain when moderate, in exponent form when huge or tiny.
pub(crate) fn num(x: f64) -> String {
    let a = x.abs();
    if a != 0.0 && !(1e-5..1e15).contains(&a) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}
