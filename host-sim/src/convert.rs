//! The scene in the core's fixed-point formats: what the simulator hands to `phong`, and
//! what a firmware would hold in flash.
//!
//! Every conversion from f64 is checked: a value the core's formats cannot hold is an error
//! that names the field, never a silent wrap or clamp.
#![allow(
    clippy::float_arithmetic,
    reason = "the host converts the f64 scene into fixed point"
)]

use crate::scene::{self, Corner, NormalMethod, Projection, Scene};
use phong::{Angle, Coord, Gamma, Point, Ratio, UnitVec};

use std::collections::HashMap;

/// One object, owned, in the core's formats.
#[derive(Clone, Debug)]
pub struct CoreObject {
    /// Vertex positions.
    pub positions: Vec<Point>,
    /// Vertex normals (one per position).
    pub normals: Vec<UnitVec>,
    /// Triangles, in `Mesh::triangles()` order.
    pub triangles: Vec<[u16; 3]>,
    /// Object to world.
    pub transform: phong::Transform,
    /// Material (with its power table built).
    pub material: phong::Material,
    /// Draw back faces.
    pub two_sided: bool,
}

impl CoreObject {
    /// The core's view of this object, borrowing its slices.
    pub fn as_object(&self) -> phong::Object<'_> {
        phong::Object {
            mesh: phong::Mesh {
                positions: &self.positions,
                normals: &self.normals,
                triangles: &self.triangles,
            },
            transform: self.transform,
            material: &self.material,
            two_sided: self.two_sided,
        }
    }
}

/// The whole scene in the core's formats.
#[derive(Clone, Debug)]
pub struct CoreScene {
    /// Image width.
    pub width: u16,
    /// Image height.
    pub height: u16,
    /// Camera.
    pub camera: phong::Camera,
    /// Lights.
    pub lights: Vec<phong::Light>,
    /// Ambient `d`.
    pub ambient: Ratio,
    /// Gamma.
    pub gamma: Gamma,
    /// `[near, far]` distances along the view axis of the scene's bounding box.
    pub depth_range: [Coord; 2],
    /// Objects.
    pub objects: Vec<CoreObject>,
}

/// A value the core cannot represent.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ConvertError {
    /// The field, as a JSON path.
    pub field: String,
    /// Why.
    pub message: String,
}

impl std::fmt::Display for ConvertError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.field, self.message)
    }
}

fn err(field: impl Into<String>, message: impl Into<String>) -> ConvertError {
    ConvertError {
        field: field.into(),
        message: message.into(),
    }
}

/// f64 to Q16.16, rounding to nearest; out of range is an error.
pub fn coord(v: f64, field: &str) -> Result<Coord, ConvertError> {
    if !v.is_finite() || v.abs() >= 32767.5 {
        return Err(err(
            field,
            format!("{v} is outside the core's coordinate range (|x| < 32767.5)"),
        ));
    }
    Ok(Coord::from_num(v))
}

fn coord3(v: [f64; 3], field: &str) -> Result<[Coord; 3], ConvertError> {
    Ok([
        coord(v[0], field)?,
        coord(v[1], field)?,
        coord(v[2], field)?,
    ])
}

/// f64 to Q8.24 ratio, rounding to nearest.
pub fn ratio(v: f64, field: &str) -> Result<Ratio, ConvertError> {
    if !v.is_finite() || !(0.0..255.999).contains(&v) {
        return Err(err(
            field,
            format!("{v} is outside the core's ratio range 0..256"),
        ));
    }
    Ok(Ratio::from_num(v))
}

/// Degrees to a binary angle, rounded to the nearest 2^-32 turn.
pub fn angle(deg: f64) -> Angle {
    let turns = (deg / 360.0).rem_euclid(1.0);
    Angle(((turns * 4_294_967_296.0).round() as u64 & 0xFFFF_FFFF) as u32)
}

/// A unit vector in Q2.30 from any non-zero f64 direction.
pub fn unit(v: [f64; 3]) -> UnitVec {
    let n = scene::normalize_or_zero(v);
    n.map(phong::Unit::from_num)
}

/// The distances along the view axis of the corners of the scene's world-space bounding box:
/// the same range the reference's Warnock depth cue uses (one definition for both).
pub fn depth_range(s: &Scene) -> [f64; 2] {
    let view = crate::reference::camera::View::new(s);
    let cue = crate::reference::shade::DepthCue::new(s, &view);
    if cue.far - cue.near < 1e-9 {
        // The core's cue is 1 for an empty range too; any positive span keeps depth defined.
        [cue.near, cue.near + 1.0]
    } else {
        [cue.near, cue.far]
    }
}

impl CoreScene {
    /// Converts a validated scene.
    pub fn new(s: &Scene) -> Result<CoreScene, ConvertError> {
        if s.lights.len() > phong::MAX_LIGHTS {
            return Err(err(
                "lights",
                format!("the core takes at most {} lights", phong::MAX_LIGHTS),
            ));
        }
        let projection = match s.camera.projection {
            Projection::Orthographic { view_height } => {
                let vh = coord(view_height, "camera.view_height")?;
                if vh <= Coord::ZERO {
                    return Err(err("camera.view_height", "too small for the core's Q16.16"));
                }
                phong::Projection::Orthographic { view_height: vh }
            }
            Projection::Perspective { fov_y_deg, near } => {
                let n = coord(near, "camera.near")?;
                if n <= Coord::ZERO {
                    return Err(err("camera.near", "too small for the core's Q16.16"));
                }
                phong::Projection::Perspective {
                    fov_y: angle(fov_y_deg),
                    near: n,
                }
            }
        };
        let camera = phong::Camera {
            eye: coord3(s.camera.eye, "camera.eye")?,
            target: coord3(s.camera.target, "camera.target")?,
            up: unit(s.camera.up).map(|c| Coord::from_num(c.to_num::<f64>())),
            projection,
        };
        let lights = s
            .lights
            .iter()
            .enumerate()
            .map(|(i, l)| {
                let d = scene::normalize_or_zero(l.direction);
                Ok(phong::Light {
                    direction: [
                        Coord::from_num(d[0]),
                        Coord::from_num(d[1]),
                        Coord::from_num(d[2]),
                    ],
                    intensity: ratio(l.intensity, &format!("lights[{i}].intensity"))?,
                })
            })
            .collect::<Result<Vec<_>, ConvertError>>()?;
        if !(s.gamma > 0.0 && s.gamma < 65535.0) || Gamma::from_num(s.gamma) == Gamma::ZERO {
            return Err(err("gamma", "outside the core's gamma range"));
        }
        let [dn, df] = depth_range(s);
        let objects = s
            .objects
            .iter()
            .enumerate()
            .map(|(i, o)| convert_object(o, &format!("objects[{i}]")))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(CoreScene {
            width: s.width as u16,
            height: s.height as u16,
            camera,
            lights,
            ambient: ratio(s.ambient, "ambient")?,
            gamma: Gamma::from_num(s.gamma),
            depth_range: [coord(dn, "(scene bounds)")?, coord(df, "(scene bounds)")?],
            objects,
        })
    }

    /// The core's frame settings.
    pub fn settings(&self) -> phong::FrameSettings<'_> {
        phong::FrameSettings {
            width: self.width,
            height: self.height,
            camera: self.camera,
            lights: &self.lights,
            ambient: self.ambient,
            depth_range: self.depth_range,
        }
    }
}

/// The power of two a mesh is divided by to fit the core's object space (|x| < 128), and
/// its transform's scale multiplied by: exact in binary.
fn mesh_shift(mesh: &scene::Mesh) -> i32 {
    let big = mesh
        .positions
        .iter()
        .flat_map(|p| p.iter())
        .fold(0.0f64, |m, c| m.max(c.abs()));
    let mut k = 0;
    while big / f64::powi(2.0, k) >= 127.0 && k < 60 {
        k += 1;
    }
    k
}

/// A mesh in the core's formats, owned: what a [`phong::Mesh`] borrows, and what
/// `phong-sim bake` writes out for flash.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CoreMesh {
    /// Vertex positions.
    pub positions: Vec<Point>,
    /// Vertex normals (one per position).
    pub normals: Vec<UnitVec>,
    /// Triangles, in [`scene::Mesh::triangles`] order.
    pub triangles: Vec<[u16; 3]>,
}

impl CoreMesh {
    /// The core's view of this mesh, borrowing its slices.
    pub fn as_mesh(&self) -> phong::Mesh<'_> {
        phong::Mesh {
            positions: &self.positions,
            normals: &self.normals,
            triangles: &self.triangles,
        }
    }
}

/// Converts `m` to the core's formats, its positions divided by `2^shift` (rounded to the
/// nearest Q8.24), with vertex normals by `method`: `File` takes the mesh's own normals
/// (Q2.30, one core vertex per distinct position/normal pair), the others are computed by
/// [`phong::vertex_normals`] from the converted positions and the unfanned polygons.
///
/// The one conversion of a mesh: `phong-sim render` (through [`CoreScene::new`]) and
/// `phong-sim bake` both call it, so a baked mesh draws what the scene draws. `field` names
/// the mesh in messages. A position the core cannot hold, a corner with no normal under
/// `File`, an index out of range or more than [`scene::MAX_VERTICES`] vertices is an error.
pub fn mesh(
    m: &scene::Mesh,
    method: NormalMethod,
    shift: i32,
    field: &str,
) -> Result<CoreMesh, ConvertError> {
    let tris = m.triangles();
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    let mut triangles = Vec::with_capacity(tris.len());
    let unit_scale = f64::powi(2.0, shift);
    let too_many = || {
        err(
            field,
            format!(
                "more than {} vertices (the core indexes them with u16)",
                scene::MAX_VERTICES
            ),
        )
    };
    let pos = |v: u32| -> Result<Point, ConvertError> {
        let p = m.positions.get(v as usize).ok_or_else(|| {
            err(
                field,
                format!("a face names missing vertex {}", v as u64 + 1),
            )
        })?;
        if p.iter().any(|c| !c.is_finite()) {
            return Err(err(
                format!("{field}: vertex {}", v as u64 + 1),
                "not finite",
            ));
        }
        let mut out = [phong::ObjCoord::ZERO; 3];
        for (o, (&c, axis)) in out.iter_mut().zip(p.iter().zip(["x", "y", "z"])) {
            *o = phong::ObjCoord::checked_from_num(c / unit_scale).ok_or_else(|| {
                err(
                    format!("{field}: vertex {}", v as u64 + 1),
                    format!("{axis} = {c} is outside the core's object space (Q8.24: -128..128)"),
                )
            })?;
        }
        Ok(out)
    };
    if method == NormalMethod::File {
        // One core vertex per distinct (position, normal) pair.
        let mut index: HashMap<(u32, u32), u16> = HashMap::new();
        for t in &tris {
            let mut out = [0u16; 3];
            for (k, c) in t.iter().enumerate() {
                let n = c.n.ok_or_else(|| err(field, "a corner has no normal"))?;
                out[k] = match index.get(&(c.v, n)) {
                    Some(&id) => id,
                    None => {
                        if positions.len() >= scene::MAX_VERTICES {
                            return Err(too_many());
                        }
                        let id = positions.len() as u16;
                        let normal = m.normals.get(n as usize).ok_or_else(|| {
                            err(
                                field,
                                format!("a face names missing normal {}", n as u64 + 1),
                            )
                        })?;
                        positions.push(pos(c.v)?);
                        normals.push(unit(*normal));
                        index.insert((c.v, n), id);
                        id
                    }
                };
            }
            triangles.push(out);
        }
    } else {
        if m.positions.len() > scene::MAX_VERTICES {
            return Err(too_many());
        }
        for v in 0..m.positions.len() {
            positions.push(pos(v as u32)?);
        }
        let polys: Vec<Vec<u16>> = m
            .faces
            .iter()
            .map(|f| f.iter().map(|c: &Corner| c.v as u16).collect())
            .collect();
        let method = match method {
            NormalMethod::Average => phong::NormalMethod::Average,
            NormalMethod::Area => phong::NormalMethod::Area,
            _ => phong::NormalMethod::Edges,
        };
        let mut scratch = vec![[0i64; 3]; positions.len()];
        normals = vec![[phong::Unit::ZERO; 3]; positions.len()];
        phong::vertex_normals(
            &positions,
            polys.iter().map(|p| p.as_slice()),
            method,
            &mut scratch,
            &mut normals,
        )
        .map_err(|e| err(field, format!("{e:?}")))?;
        for t in &tris {
            triangles.push(t.map(|c| c.v as u16));
        }
    }
    Ok(CoreMesh {
        positions,
        normals,
        triangles,
    })
}

fn convert_object(o: &scene::Object, field: &str) -> Result<CoreObject, ConvertError> {
    let shift = mesh_shift(&o.mesh);
    let unit_scale = f64::powi(2.0, shift);
    let CoreMesh {
        positions,
        normals,
        triangles,
    } = mesh(&o.mesh, o.normals, shift, &format!("{field}.mesh"))?;
    let tf = &o.transform;
    let scale = coord3(
        tf.scale.map(|s| s * unit_scale),
        &format!("{field}.transform.scale"),
    )?;
    if scale.contains(&Coord::ZERO) {
        return Err(err(
            format!("{field}.transform.scale"),
            "rounds to zero in the core's Q16.16",
        ));
    }
    let m = &o.material;
    let color = [
        ratio(m.color[0], &format!("{field}.material.color"))?,
        ratio(m.color[1], &format!("{field}.material.color"))?,
        ratio(m.color[2], &format!("{field}.material.color"))?,
    ];
    let reflectance = match m.reflectance {
        scene::Reflectance::Constant => phong::Reflectance::Constant,
        scene::Reflectance::Fresnel => phong::Reflectance::Fresnel,
    };
    Ok(CoreObject {
        positions,
        normals,
        triangles,
        transform: phong::Transform {
            scale,
            rotate: tf.rotate_deg.map(angle),
            translate: coord3(tf.translate, &format!("{field}.transform.translate"))?,
        },
        material: phong::Material::new(
            color,
            ratio(m.specular, &format!("{field}.material.specular"))?,
            m.exponent as u16,
            reflectance,
        ),
        two_sided: o.two_sided,
    })
}
