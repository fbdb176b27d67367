//! Built-in meshes (`{"primitive": NAME, ...}` in a scene). Every mesh is counter-clockwise
//! seen from outside and carries analytic normals (every corner has a normal index), so
//! `"normals": "file"` works for all of them. `docs/primitives.md` documents each one.
//!
//! The free functions ([`sphere`], [`cylinder`], ...) panic on parameters out of range; the
//! checked route is [`Primitive::build`].

use std::collections::HashMap;
use std::f64::consts::{PI, TAU};
use std::fmt;

use super::json::num;
use super::model::{Corner, Mesh};
use super::obj::MAX_VERTICES;

/// Which squares of a [`board`] to make.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BoardCells {
    /// Every square (a plain plate).
    All,
    /// Squares `(i, j)` with `i + j` even (the one at `-x, -z` is dark).
    Dark,
    /// Squares with `i + j` odd.
    Light,
}

/// A primitive and its parameters (see `docs/primitives.md`).
#[derive(Clone, Debug, PartialEq)]
pub enum Primitive {
    /// Latitude-longitude unit sphere.
    Sphere {
        /// Divisions around Y, 3..=256 (default 16).
        segments: u32,
        /// Divisions from pole to pole, 2..=256 (default 8).
        rings: u32,
    },
    /// Subdivided icosahedron, unit radius.
    Icosphere {
        /// Times each triangle is split in 4, 0..=6 (default 2).
        subdivisions: u32,
    },
    /// Radius 1, Y from -1 to 1.
    Cylinder {
        /// 3..=256 (default 16).
        sides: u32,
        /// Close both ends (default true).
        caps: bool,
    },
    /// Base radius 1 at y = -1, apex at y = 1.
    Cone {
        /// 3..=256 (default 16).
        sides: u32,
        /// Close the base (default true).
        caps: bool,
    },
    /// Regular prism, circumradius 1, Y from -1 to 1, flat normals.
    Prism {
        /// 3..=256 (default 3).
        sides: u32,
        /// Close both ends (default true).
        caps: bool,
    },
    /// Ring torus about Y.
    Torus {
        /// Distance from the axis to the tube's centre, > 0 (default 1.0).
        major_radius: f64,
        /// Tube radius, 0 < minor < major (default 0.4).
        minor_radius: f64,
        /// Divisions around Y, 3..=256 (default 24).
        segments: u32,
        /// Divisions around the tube, 3..=256 (default 12).
        rings: u32,
    },
    /// Surface of revolution about Y.
    Revolution {
        /// `[r, y]` points, r >= 0; the outside is on the right when walking along it with r
        /// to the right and y up (so bottom-to-top on the outside). Default: a goblet.
        profile: Vec<[f64; 2]>,
        /// Divisions around Y, 3..=256 (default 24).
        segments: u32,
    },
    /// Chequered board in the XZ plane facing +Y.
    Board {
        /// Squares per side, 1..=128 (default 8).
        squares: u32,
        /// Side length, > 0 (default 2.0), centred on the origin.
        size: f64,
        /// Which squares (default all).
        cells: BoardCells,
    },
    /// Cluster of latitude-longitude spheres.
    Molecule {
        /// `[x, y, z, r]` per atom, r > 0 (default: a methane-like cluster).
        atoms: Vec<[f64; 4]>,
        /// Per sphere, 3..=256 (default 16).
        segments: u32,
        /// Per sphere, 2..=256 (default 8).
        rings: u32,
    },
}

/// A parameter of a primitive out of range.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PrimitiveError {
    /// The parameter, e.g. `segments` or `atoms[2][3]` (empty when it is about the whole mesh).
    pub param: String,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for PrimitiveError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.param.is_empty() {
            f.write_str(&self.message)
        } else {
            write!(f, "{}: {}", self.param, self.message)
        }
    }
}

impl std::error::Error for PrimitiveError {}

fn perr(param: impl Into<String>, message: impl Into<String>) -> PrimitiveError {
    PrimitiveError {
        param: param.into(),
        message: message.into(),
    }
}

/// The default profile of `revolution`: a goblet (foot, stem, bowl with a wall), 2 units tall,
/// bottom-to-top on the outside then down the inside of the bowl to the axis.
pub const GOBLET: &[[f64; 2]] = &[
    [0.0, -1.0],
    [0.45, -1.0],
    [0.47, -0.97],
    [0.45, -0.94],
    [0.12, -0.88],
    [0.07, -0.8],
    [0.06, -0.2],
    [0.1, -0.1],
    [0.3, 0.0],
    [0.45, 0.2],
    [0.52, 0.45],
    [0.55, 0.7],
    [0.56, 1.0],
    [0.53, 1.0],
    [0.52, 0.7],
    [0.49, 0.45],
    [0.42, 0.22],
    [0.28, 0.06],
    [0.0, 0.02],
];

/// The default atoms of `molecule`: a methane-like cluster (a big centre atom and four small
/// ones at the corners of a tetrahedron).
pub fn default_atoms() -> Vec<[f64; 4]> {
    let t = 0.75 / 3f64.sqrt();
    vec![
        [0.0, 0.0, 0.0, 0.5],
        [t, t, t, 0.3],
        [t, -t, -t, 0.3],
        [-t, t, -t, 0.3],
        [-t, -t, t, 0.3],
    ]
}

impl Primitive {
    /// The names accepted by `"primitive"`.
    pub const NAMES: &'static [&'static str] = &[
        "sphere",
        "icosphere",
        "cylinder",
        "cone",
        "prism",
        "torus",
        "revolution",
        "board",
        "molecule",
    ];

    /// The primitive `name` with every parameter at its default.
    pub fn default_for(name: &str) -> Option<Primitive> {
        Some(match name {
            "sphere" => Primitive::Sphere {
                segments: 16,
                rings: 8,
            },
            "icosphere" => Primitive::Icosphere { subdivisions: 2 },
            "cylinder" => Primitive::Cylinder {
                sides: 16,
                caps: true,
            },
            "cone" => Primitive::Cone {
                sides: 16,
                caps: true,
            },
            "prism" => Primitive::Prism {
                sides: 3,
                caps: true,
            },
            "torus" => Primitive::Torus {
                major_radius: 1.0,
                minor_radius: 0.4,
                segments: 24,
                rings: 12,
            },
            "revolution" => Primitive::Revolution {
                profile: GOBLET.to_vec(),
                segments: 24,
            },
            "board" => Primitive::Board {
                squares: 8,
                size: 2.0,
                cells: BoardCells::All,
            },
            "molecule" => Primitive::Molecule {
                atoms: default_atoms(),
                segments: 16,
                rings: 8,
            },
            _ => return None,
        })
    }

    /// The parameter names the primitive accepts (besides `"primitive"`).
    pub fn param_names(&self) -> &'static [&'static str] {
        match self {
            Primitive::Sphere { .. } => &["segments", "rings"],
            Primitive::Icosphere { .. } => &["subdivisions"],
            Primitive::Cylinder { .. } | Primitive::Cone { .. } | Primitive::Prism { .. } => {
                &["sides", "caps"]
            }
            Primitive::Torus { .. } => &["major_radius", "minor_radius", "segments", "rings"],
            Primitive::Revolution { .. } => &["profile", "segments"],
            Primitive::Board { .. } => &["squares", "size", "cells"],
            Primitive::Molecule { .. } => &["atoms", "segments", "rings"],
        }
    }

    /// The range of the integer parameter `param` of this primitive, if it has one.
    pub fn int_range(&self, param: &str) -> Option<(u32, u32)> {
        match (self, param) {
            (Primitive::Sphere { .. } | Primitive::Molecule { .. }, "segments") => Some((3, 256)),
            (Primitive::Sphere { .. } | Primitive::Molecule { .. }, "rings") => Some((2, 256)),
            (Primitive::Icosphere { .. }, "subdivisions") => Some((0, 6)),
            (
                Primitive::Cylinder { .. } | Primitive::Cone { .. } | Primitive::Prism { .. },
                "sides",
            ) => Some((3, 256)),
            (Primitive::Torus { .. }, "segments" | "rings") => Some((3, 256)),
            (Primitive::Revolution { .. }, "segments") => Some((3, 256)),
            (Primitive::Board { .. }, "squares") => Some((1, 128)),
            _ => None,
        }
    }

    /// Checks an integer parameter against [`Primitive::int_range`].
    fn check_int(&self, param: &str, v: u32) -> Result<(), PrimitiveError> {
        let (lo, hi) = self.int_range(param).unwrap_or((0, u32::MAX));
        range(param, v, lo, hi)
    }

    /// Checks every parameter's range (and the vertex budget of [`MAX_VERTICES`]).
    pub fn validate(&self) -> Result<(), PrimitiveError> {
        match self {
            Primitive::Sphere { segments, rings } => {
                self.check_int("segments", *segments)?;
                self.check_int("rings", *rings)
            }
            Primitive::Icosphere { subdivisions } => self.check_int("subdivisions", *subdivisions),
            Primitive::Cylinder { sides, .. }
            | Primitive::Cone { sides, .. }
            | Primitive::Prism { sides, .. } => self.check_int("sides", *sides),
            Primitive::Torus {
                major_radius,
                minor_radius,
                segments,
                rings,
            } => {
                positive("major_radius", *major_radius)?;
                positive("minor_radius", *minor_radius)?;
                if minor_radius >= major_radius {
                    return Err(perr(
                        "minor_radius",
                        format!(
                            "must be less than major_radius ({}) for a ring torus; got {}",
                            num(*major_radius),
                            num(*minor_radius)
                        ),
                    ));
                }
                self.check_int("segments", *segments)?;
                self.check_int("rings", *rings)?;
                budget(*segments as usize * *rings as usize)
            }
            Primitive::Revolution { profile, segments } => {
                self.check_int("segments", *segments)?;
                if profile.len() < 2 {
                    return Err(perr(
                        "profile",
                        format!("needs at least 2 [r, y] points; got {}", profile.len()),
                    ));
                }
                for (k, p) in profile.iter().enumerate() {
                    if !p[0].is_finite() || !p[1].is_finite() {
                        return Err(perr(format!("profile[{k}]"), "must be finite"));
                    }
                    if p[0] < 0.0 {
                        return Err(perr(
                            format!("profile[{k}][0]"),
                            format!("the radius r must be >= 0; got {}", num(p[0])),
                        ));
                    }
                }
                for k in 0..profile.len() - 1 {
                    let (a, b) = (profile[k], profile[k + 1]);
                    if a == b {
                        return Err(perr(
                            format!("profile[{}]", k + 1),
                            "repeats the previous point",
                        ));
                    }
                    if a[0] == 0.0 && b[0] == 0.0 {
                        return Err(perr(
                            format!("profile[{}]", k + 1),
                            "this point and the previous one both lie on the axis (r = 0): the \
                             segment between them sweeps no surface",
                        ));
                    }
                }
                let verts: usize = profile
                    .iter()
                    .map(|p| if p[0] == 0.0 { 1 } else { *segments as usize })
                    .sum();
                budget(verts)
            }
            Primitive::Board { squares, size, .. } => {
                self.check_int("squares", *squares)?;
                positive("size", *size)
            }
            Primitive::Molecule {
                atoms,
                segments,
                rings,
            } => {
                self.check_int("segments", *segments)?;
                self.check_int("rings", *rings)?;
                if atoms.is_empty() {
                    return Err(perr("atoms", "needs at least one [x, y, z, r] atom"));
                }
                for (k, a) in atoms.iter().enumerate() {
                    for (c, x) in a.iter().enumerate() {
                        if !x.is_finite() {
                            return Err(perr(format!("atoms[{k}][{c}]"), "must be finite"));
                        }
                    }
                    if a[3] <= 0.0 {
                        return Err(perr(
                            format!("atoms[{k}][3]"),
                            format!("the radius must be > 0; got {}", num(a[3])),
                        ));
                    }
                }
                let per = (*segments as usize) * (*rings as usize - 1) + 2;
                budget(per * atoms.len())
            }
        }
    }

    /// Validates and builds the mesh.
    pub fn build(&self) -> Result<Mesh, PrimitiveError> {
        self.validate()?;
        let mesh = match self {
            Primitive::Sphere { segments, rings } => {
                let mut b = Builder::default();
                b.sphere([0.0; 3], 1.0, *segments, *rings);
                b.mesh
            }
            Primitive::Icosphere { subdivisions } => build_icosphere(*subdivisions),
            Primitive::Cylinder { sides, caps } => build_cylinder(*sides, *caps),
            Primitive::Cone { sides, caps } => build_cone(*sides, *caps),
            Primitive::Prism { sides, caps } => build_prism(*sides, *caps),
            Primitive::Torus {
                major_radius,
                minor_radius,
                segments,
                rings,
            } => build_torus(*major_radius, *minor_radius, *segments, *rings),
            Primitive::Revolution { profile, segments } => build_revolution(profile, *segments),
            Primitive::Board {
                squares,
                size,
                cells,
            } => build_board(*squares, *size, *cells),
            Primitive::Molecule {
                atoms,
                segments,
                rings,
            } => {
                let mut b = Builder::default();
                for a in atoms {
                    b.sphere([a[0], a[1], a[2]], a[3], *segments, *rings);
                }
                b.mesh
            }
        };
        debug_assert!(mesh.positions.len() <= MAX_VERTICES && mesh.normals.len() <= MAX_VERTICES);
        let finite = |v: &[[f64; 3]]| v.iter().all(|p| p.iter().all(|x| x.is_finite()));
        if !finite(&mesh.positions) || !finite(&mesh.normals) {
            return Err(perr(
                "",
                "these parameters are so large that vertex coordinates overflow to infinity",
            ));
        }
        Ok(mesh)
    }

    fn build_or_panic(self) -> Mesh {
        match self.build() {
            Ok(m) => m,
            Err(e) => panic!("invalid primitive parameter: {e}"),
        }
    }
}

fn range(name: &str, v: u32, lo: u32, hi: u32) -> Result<(), PrimitiveError> {
    if (lo..=hi).contains(&v) {
        Ok(())
    } else {
        Err(perr(
            name,
            format!("must be an integer in {lo}..={hi}; got {v}"),
        ))
    }
}

fn positive(name: &str, v: f64) -> Result<(), PrimitiveError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(perr(
            name,
            format!("must be a finite number > 0; got {}", num(v)),
        ))
    }
}

fn budget(vertices: usize) -> Result<(), PrimitiveError> {
    if vertices <= MAX_VERTICES {
        Ok(())
    } else {
        Err(perr(
            "",
            format!(
                "these parameters make {vertices} vertices; a mesh may have at most \
                 {MAX_VERTICES} (the core indexes vertices with u16)"
            ),
        ))
    }
}

/// Latitude-longitude unit sphere at the origin: `segments` 3..=256, `rings` 2..=256.
/// `segments * (rings - 1) + 2` vertices; triangles at the poles, quads elsewhere.
///
/// # Panics
/// On parameters out of range.
pub fn sphere(segments: u32, rings: u32) -> Mesh {
    Primitive::Sphere { segments, rings }.build_or_panic()
}

/// Subdivided icosahedron of radius 1, `subdivisions` 0..=6 (`10 * 4^s + 2` vertices).
///
/// # Panics
/// On parameters out of range.
pub fn icosphere(subdivisions: u32) -> Mesh {
    Primitive::Icosphere { subdivisions }.build_or_panic()
}

/// Cylinder of radius 1 along Y from -1 to 1, `sides` 3..=256 quads with radial normals,
/// optional caps (triangle fans about a centre vertex, flat normals).
///
/// # Panics
/// On parameters out of range.
pub fn cylinder(sides: u32, caps: bool) -> Mesh {
    Primitive::Cylinder { sides, caps }.build_or_panic()
}

/// Cone with base radius 1 at y = -1 and apex at y = 1, `sides` 3..=256 triangles, optional
/// base cap.
///
/// # Panics
/// On parameters out of range.
pub fn cone(sides: u32, caps: bool) -> Mesh {
    Primitive::Cone { sides, caps }.build_or_panic()
}

/// Regular `sides`-sided prism (3..=256), circumradius 1, Y from -1 to 1, flat normals, caps
/// as single polygons.
///
/// # Panics
/// On parameters out of range.
pub fn prism(sides: u32, caps: bool) -> Mesh {
    Primitive::Prism { sides, caps }.build_or_panic()
}

/// Ring torus about Y.
///
/// # Panics
/// On parameters out of range.
pub fn torus(major_radius: f64, minor_radius: f64, segments: u32, rings: u32) -> Mesh {
    Primitive::Torus {
        major_radius,
        minor_radius,
        segments,
        rings,
    }
    .build_or_panic()
}

/// Surface of revolution of `profile` (`[r, y]` points) about Y.
///
/// # Panics
/// On parameters out of range.
pub fn revolution(profile: &[[f64; 2]], segments: u32) -> Mesh {
    Primitive::Revolution {
        profile: profile.to_vec(),
        segments,
    }
    .build_or_panic()
}

/// Chequered board: `squares` x `squares` unit quads of a `size` x `size` plate in the XZ
/// plane, facing +Y.
///
/// # Panics
/// On parameters out of range.
pub fn board(squares: u32, size: f64, cells: BoardCells) -> Mesh {
    Primitive::Board {
        squares,
        size,
        cells,
    }
    .build_or_panic()
}

/// Cluster of latitude-longitude spheres, `[x, y, z, r]` per atom.
///
/// # Panics
/// On parameters out of range.
pub fn molecule(atoms: &[[f64; 4]], segments: u32, rings: u32) -> Mesh {
    Primitive::Molecule {
        atoms: atoms.to_vec(),
        segments,
        rings,
    }
    .build_or_panic()
}

/// Helps build meshes.
#[derive(Default)]
struct Builder {
    mesh: Mesh,
}

impl Builder {
    fn pos(&mut self, p: [f64; 3]) -> u32 {
        self.mesh.positions.push(p);
        (self.mesh.positions.len() - 1) as u32
    }
    fn nrm(&mut self, n: [f64; 3]) -> u32 {
        self.mesh.normals.push(unit(n));
        (self.mesh.normals.len() - 1) as u32
    }
    /// A vertex whose normal has the same index.
    fn vert(&mut self, p: [f64; 3], n: [f64; 3]) -> u32 {
        debug_assert_eq!(self.mesh.positions.len(), self.mesh.normals.len());
        self.nrm(n);
        self.pos(p)
    }
    fn face(&mut self, corners: &[(u32, u32)]) {
        self.mesh.faces.push(
            corners
                .iter()
                .map(|&(v, n)| Corner { v, n: Some(n) })
                .collect(),
        );
    }

    /// Latitude-longitude sphere; each vertex's normal has its index.
    fn sphere(&mut self, c: [f64; 3], r: f64, segments: u32, rings: u32) {
        let s = segments as usize;
        let at =
            |phi: f64, theta: f64| [phi.sin() * theta.cos(), phi.cos(), -phi.sin() * theta.sin()];
        let place = |d: [f64; 3]| [c[0] + r * d[0], c[1] + r * d[1], c[2] + r * d[2]];
        let north = self.vert(place([0.0, 1.0, 0.0]), [0.0, 1.0, 0.0]);
        let mut ring_start = Vec::new();
        for k in 1..rings {
            let phi = PI * f64::from(k) / f64::from(rings);
            ring_start.push(self.mesh.positions.len() as u32);
            for j in 0..segments {
                let d = at(phi, TAU * f64::from(j) / f64::from(segments));
                self.vert(place(d), d);
            }
        }
        let south = self.vert(place([0.0, -1.0, 0.0]), [0.0, -1.0, 0.0]);
        let idx = |ring: usize, j: usize| ring_start[ring] + (j % s) as u32;
        let rings_inner = ring_start.len();
        for j in 0..s {
            let (a, b) = (idx(0, j), idx(0, j + 1));
            self.face(&[(north, north), (a, a), (b, b)]);
        }
        for k in 0..rings_inner - 1 {
            for j in 0..s {
                let q = [idx(k, j), idx(k + 1, j), idx(k + 1, j + 1), idx(k, j + 1)];
                self.face(&[(q[0], q[0]), (q[1], q[1]), (q[2], q[2]), (q[3], q[3])]);
            }
        }
        for j in 0..s {
            let (a, b) = (idx(rings_inner - 1, j), idx(rings_inner - 1, j + 1));
            self.face(&[(a, a), (south, south), (b, b)]);
        }
    }
}

fn unit(v: [f64; 3]) -> [f64; 3] {
    let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if l > 0.0 {
        [v[0] / l, v[1] / l, v[2] / l]
    } else {
        [0.0; 3]
    }
}

/// Direction at angle `theta` about Y: `(cos, 0, -sin)` (increasing theta turns from +X
/// toward -Z, which makes the faces below counter-clockwise from outside).
fn around(theta: f64) -> [f64; 3] {
    [theta.cos(), 0.0, -theta.sin()]
}

fn angle(j: u32, n: u32) -> f64 {
    TAU * f64::from(j % n) / f64::from(n)
}

fn build_icosphere(subdivisions: u32) -> Mesh {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut pts: Vec<[f64; 3]> = [
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ]
    .iter()
    .map(|&p| unit(p))
    .collect();
    let mut tris: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..subdivisions {
        let mut mid: HashMap<(u32, u32), u32> = HashMap::new();
        let mut split = |a: u32, b: u32, pts: &mut Vec<[f64; 3]>| -> u32 {
            let key = (a.min(b), a.max(b));
            *mid.entry(key).or_insert_with(|| {
                let (p, q) = (pts[a as usize], pts[b as usize]);
                pts.push(unit([p[0] + q[0], p[1] + q[1], p[2] + q[2]]));
                (pts.len() - 1) as u32
            })
        };
        let mut next = Vec::with_capacity(tris.len() * 4);
        for &[a, b, c] in &tris {
            let ab = split(a, b, &mut pts);
            let bc = split(b, c, &mut pts);
            let ca = split(c, a, &mut pts);
            next.extend_from_slice(&[[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        tris = next;
    }
    Mesh {
        normals: pts.clone(),
        positions: pts,
        faces: tris
            .iter()
            .map(|t| t.iter().map(|&v| Corner { v, n: Some(v) }).collect())
            .collect(),
    }
}

fn build_cylinder(sides: u32, caps: bool) -> Mesh {
    let mut b = Builder::default();
    // Bottom ring then top ring; vertex k has normal k (radial).
    for y in [-1.0, 1.0] {
        for j in 0..sides {
            let d = around(angle(j, sides));
            b.vert([d[0], y, d[2]], d);
        }
    }
    let bot = |j: u32| j % sides;
    let top = |j: u32| sides + j % sides;
    for j in 0..sides {
        let q = [top(j), bot(j), bot(j + 1), top(j + 1)];
        b.face(&[(q[0], q[0]), (q[1], q[1]), (q[2], q[2]), (q[3], q[3])]);
    }
    if caps {
        let up = b.nrm([0.0, 1.0, 0.0]);
        let down = b.nrm([0.0, -1.0, 0.0]);
        let ct = b.pos([0.0, 1.0, 0.0]);
        let cb = b.pos([0.0, -1.0, 0.0]);
        for j in 0..sides {
            b.face(&[(ct, up), (top(j), up), (top(j + 1), up)]);
        }
        for j in 0..sides {
            b.face(&[(cb, down), (bot(j + 1), down), (bot(j), down)]);
        }
    }
    b.mesh
}

fn build_cone(sides: u32, caps: bool) -> Mesh {
    let mut b = Builder::default();
    // The surface r = (1 - y) / 2 has the normal (cos t, 1/2, -sin t) (unnormalised).
    let slant = |theta: f64| {
        let d = around(theta);
        [d[0], 0.5, d[2]]
    };
    for j in 0..sides {
        let d = around(angle(j, sides));
        b.vert([d[0], -1.0, d[2]], slant(angle(j, sides)));
    }
    let apex = b.pos([0.0, 1.0, 0.0]);
    for j in 0..sides {
        // The apex takes the slant normal halfway between the triangle's base corners.
        let mid = TAU * (f64::from(j) + 0.5) / f64::from(sides);
        let na = b.nrm(slant(mid));
        let (p, q) = (j, (j + 1) % sides);
        b.face(&[(apex, na), (p, p), (q, q)]);
    }
    if caps {
        let down = b.nrm([0.0, -1.0, 0.0]);
        let cb = b.pos([0.0, -1.0, 0.0]);
        for j in 0..sides {
            b.face(&[(cb, down), ((j + 1) % sides, down), (j, down)]);
        }
    }
    b.mesh
}

fn build_prism(sides: u32, caps: bool) -> Mesh {
    let mut b = Builder::default();
    for y in [-1.0, 1.0] {
        for j in 0..sides {
            let d = around(angle(j, sides));
            b.pos([d[0], y, d[2]]);
        }
    }
    let bot = |j: u32| j % sides;
    let top = |j: u32| sides + j % sides;
    for j in 0..sides {
        let mid = TAU * (f64::from(j) + 0.5) / f64::from(sides);
        let n = b.nrm(around(mid));
        b.face(&[(top(j), n), (bot(j), n), (bot(j + 1), n), (top(j + 1), n)]);
    }
    if caps {
        let up = b.nrm([0.0, 1.0, 0.0]);
        let down = b.nrm([0.0, -1.0, 0.0]);
        let t: Vec<(u32, u32)> = (0..sides).map(|j| (top(j), up)).collect();
        b.face(&t);
        let d: Vec<(u32, u32)> = (0..sides).map(|j| (bot(sides - j), down)).collect();
        b.face(&d);
    }
    b.mesh
}

fn build_torus(major: f64, minor: f64, segments: u32, rings: u32) -> Mesh {
    let mut b = Builder::default();
    for i in 0..segments {
        let d = around(angle(i, segments));
        for j in 0..rings {
            let phi = angle(j, rings);
            let n = [phi.cos() * d[0], phi.sin(), phi.cos() * d[2]];
            b.vert(
                [
                    major * d[0] + minor * n[0],
                    minor * n[1],
                    major * d[2] + minor * n[2],
                ],
                n,
            );
        }
    }
    let idx = |i: u32, j: u32| (i % segments) * rings + j % rings;
    for i in 0..segments {
        for j in 0..rings {
            let q = [idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1)];
            b.face(&[(q[0], q[0]), (q[1], q[1]), (q[2], q[2]), (q[3], q[3])]);
        }
    }
    b.mesh
}

fn build_revolution(profile: &[[f64; 2]], segments: u32) -> Mesh {
    let k_max = profile.len();
    // Unit normal of each profile segment in the (r, y) plane: the direction turned clockwise.
    let seg_n: Vec<[f64; 2]> = (0..k_max - 1)
        .map(|k| {
            let (dr, dy) = (
                profile[k + 1][0] - profile[k][0],
                profile[k + 1][1] - profile[k][1],
            );
            let l = (dr * dr + dy * dy).sqrt();
            [dy / l, -dr / l]
        })
        .collect();
    // Normal at each profile point: the mean of its segments' unit normals.
    let pt_n: Vec<[f64; 2]> = (0..k_max)
        .map(|k| {
            let mut n = [0.0, 0.0];
            if k > 0 {
                n = [n[0] + seg_n[k - 1][0], n[1] + seg_n[k - 1][1]];
            }
            if k < k_max - 1 {
                n = [n[0] + seg_n[k][0], n[1] + seg_n[k][1]];
            }
            n
        })
        .collect();
    let to3 = |n: [f64; 2], theta: f64| {
        let d = around(theta);
        [n[0] * d[0], n[1], n[0] * d[2]]
    };

    let mut b = Builder::default();
    // Per profile point: a ring of `segments` vertices (first position index, first normal
    // index; vertex j has both + j) or one pole vertex on the axis.
    #[derive(Clone, Copy)]
    enum Row {
        Ring(u32, u32),
        Pole(u32),
    }
    let mut rows = Vec::with_capacity(k_max);
    for (k, p) in profile.iter().enumerate() {
        if p[0] == 0.0 {
            rows.push(Row::Pole(b.pos([0.0, p[1], 0.0])));
        } else {
            let (pv, pn) = (b.mesh.positions.len() as u32, b.mesh.normals.len() as u32);
            for j in 0..segments {
                let th = angle(j, segments);
                let d = around(th);
                b.pos([p[0] * d[0], p[1], p[0] * d[2]]);
                b.nrm(to3(pt_n[k], th));
            }
            rows.push(Row::Ring(pv, pn));
        }
    }
    // A pole's normal is per triangle: the point's (r, y) normal turned to the triangle's
    // middle angle (a cusp such as a cone's apex), which is +-Y when the profile leaves the
    // axis horizontally (a smooth pole).
    let corner = |b: &mut Builder, row: Row, k: usize, j: u32| -> (u32, u32) {
        match row {
            Row::Ring(pv, pn) => (pv + j % segments, pn + j % segments),
            Row::Pole(v) => {
                let mid = TAU * (f64::from(j) + 0.5) / f64::from(segments);
                (v, b.nrm(to3(pt_n[k], mid)))
            }
        }
    };
    for k in 0..k_max - 1 {
        let (lo, hi) = (rows[k], rows[k + 1]);
        for j in 0..segments {
            match (lo, hi) {
                (Row::Ring(..), Row::Ring(..)) => {
                    let c0 = corner(&mut b, hi, k + 1, j);
                    let c1 = corner(&mut b, lo, k, j);
                    let c2 = corner(&mut b, lo, k, j + 1);
                    let c3 = corner(&mut b, hi, k + 1, j + 1);
                    b.face(&[c0, c1, c2, c3]);
                }
                (Row::Pole(_), Row::Ring(..)) => {
                    let c0 = corner(&mut b, hi, k + 1, j);
                    let c1 = corner(&mut b, lo, k, j);
                    let c3 = corner(&mut b, hi, k + 1, j + 1);
                    b.face(&[c0, c1, c3]);
                }
                (Row::Ring(..), Row::Pole(_)) => {
                    let c0 = corner(&mut b, hi, k + 1, j);
                    let c1 = corner(&mut b, lo, k, j);
                    let c2 = corner(&mut b, lo, k, j + 1);
                    b.face(&[c0, c1, c2]);
                }
                // Refused by `validate`.
                (Row::Pole(_), Row::Pole(_)) => {}
            }
        }
    }
    b.mesh
}

fn build_board(squares: u32, size: f64, cells: BoardCells) -> Mesh {
    let mut b = Builder::default();
    let up = b.nrm([0.0, 1.0, 0.0]);
    let n = squares as usize;
    let coord = |i: usize| size * (i as f64 / n as f64 - 0.5);
    let mut grid: HashMap<(usize, usize), u32> = HashMap::new();
    let mut at = |b: &mut Builder, i: usize, k: usize| -> u32 {
        *grid
            .entry((i, k))
            .or_insert_with(|| b.pos([coord(i), 0.0, coord(k)]))
    };
    for k in 0..n {
        for i in 0..n {
            let dark = (i + k) % 2 == 0;
            let keep = match cells {
                BoardCells::All => true,
                BoardCells::Dark => dark,
                BoardCells::Light => !dark,
            };
            if !keep {
                continue;
            }
            let p00 = at(&mut b, i, k);
            let p01 = at(&mut b, i, k + 1);
            let p11 = at(&mut b, i + 1, k + 1);
            let p10 = at(&mut b, i + 1, k);
            b.face(&[(p00, up), (p01, up), (p11, up), (p10, up)]);
        }
    }
    b.mesh
}
