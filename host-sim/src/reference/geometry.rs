//! Stage 2: geometry. Object to world (points, and normals by the inverse transpose), the
//! per-triangle data the shading stage needs, near-plane clipping and fanning.
#![allow(clippy::float_arithmetic, reason = "the reference is f64 by design")]

use super::camera::View;
use super::math::{add, cross, normalize, scale, sub};
use crate::scene::{Object, Transform};

/// `(sin, cos)` of an angle in degrees; exact for multiples of 90 degrees.
pub fn sin_cos_deg(deg: f64) -> (f64, f64) {
    let r = deg.rem_euclid(360.0);
    if r == 0.0 {
        (0.0, 1.0)
    } else if r == 90.0 {
        (1.0, 0.0)
    } else if r == 180.0 {
        (0.0, -1.0)
    } else if r == 270.0 {
        (-1.0, 0.0)
    } else {
        deg.to_radians().sin_cos()
    }
}

/// An object's transform, ready to apply: scale, then rotate about X, then Y, then Z (each a
/// right-handed rotation: a positive angle turns counter-clockwise seen from the positive
/// axis), then translate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObjectTransform {
    scale: [f64; 3],
    /// `(sin, cos)` about X, Y, Z.
    rot: [(f64, f64); 3],
    translate: [f64; 3],
}

impl ObjectTransform {
    /// Ready `t` to apply.
    pub fn new(t: &Transform) -> ObjectTransform {
        ObjectTransform {
            scale: t.scale,
            rot: [
                sin_cos_deg(t.rotate_deg[0]),
                sin_cos_deg(t.rotate_deg[1]),
                sin_cos_deg(t.rotate_deg[2]),
            ],
            translate: t.translate,
        }
    }

    /// The rotation part, X then Y then Z.
    fn rotate(&self, p: [f64; 3]) -> [f64; 3] {
        let [(sx, cx), (sy, cy), (sz, cz)] = self.rot;
        let p = [p[0], cx * p[1] - sx * p[2], sx * p[1] + cx * p[2]];
        let p = [cy * p[0] + sy * p[2], p[1], -sy * p[0] + cy * p[2]];
        [cz * p[0] - sz * p[1], sz * p[0] + cz * p[1], p[2]]
    }

    /// An object-space point in world space.
    pub fn point(&self, p: [f64; 3]) -> [f64; 3] {
        let s = [
            p[0] * self.scale[0],
            p[1] * self.scale[1],
            p[2] * self.scale[2],
        ];
        add(self.rotate(s), self.translate)
    }

    /// An object-space normal in world space: the inverse transpose of the linear part
    /// `R S` is `R S^-1` (the rotation is orthogonal, the scale diagonal), then made unit
    /// length. A zero normal stays zero.
    pub fn normal(&self, n: [f64; 3]) -> [f64; 3] {
        let s = [
            n[0] / self.scale[0],
            n[1] / self.scale[1],
            n[2] / self.scale[2],
        ];
        normalize(self.rotate(s))
    }
}

/// One source triangle (a fan triangle of a file polygon) with everything shading needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SourceTriangle {
    /// Corner positions, world space.
    pub world: [[f64; 3]; 3],
    /// Corner positions, view space.
    pub view: [[f64; 3]; 3],
    /// The unit face normal `normalize((w1 - w0) x (w2 - w0))`, world space (zero if the
    /// triangle is degenerate in space).
    pub face: [f64; 3],
    /// The centroid `(w0 + w1 + w2) / 3`, world space.
    pub centroid: [f64; 3],
    /// Unit vertex normals, world space (zero where the contract's sum is zero). All zero
    /// when the shading model does not use vertex normals.
    pub normals: [[f64; 3]; 3],
}

/// The source triangles of `object`, in `mesh.triangles()` order. Vertex normals are computed
/// only when `with_normals` (gouraud and phong).
///
/// # Panics
///
/// If the mesh's vertex normals cannot be made (`Mesh::corner_normals` fails): a scene that
/// passed the loader's validation never does.
pub fn source_triangles(object: &Object, view: &View, with_normals: bool) -> Vec<SourceTriangle> {
    let xf = ObjectTransform::new(&object.transform);
    let world_pos: Vec<[f64; 3]> = object.mesh.positions.iter().map(|&p| xf.point(p)).collect();
    let view_pos: Vec<[f64; 3]> = world_pos.iter().map(|&p| view.to_view(p)).collect();
    let tris = object.mesh.triangles();
    let normals = if with_normals {
        let n = object
            .mesh
            .corner_normals(object.normals)
            .unwrap_or_else(|e| panic!("reference: vertex normals of a validated scene: {e}"));
        assert_eq!(
            n.len(),
            tris.len(),
            "corner_normals must give one entry per triangle"
        );
        Some(n)
    } else {
        None
    };
    tris.iter()
        .enumerate()
        .map(|(t, corners)| {
            let idx = corners.map(|c| c.v as usize);
            let world = idx.map(|i| world_pos[i]);
            let view = idx.map(|i| view_pos[i]);
            let face = normalize(cross(sub(world[1], world[0]), sub(world[2], world[0])));
            let centroid = scale(add(add(world[0], world[1]), world[2]), 1.0 / 3.0);
            let normals = match &normals {
                Some(n) => n[t].map(|v| xf.normal(v)),
                None => [[0.0; 3]; 3],
            };
            SourceTriangle {
                world,
                view,
                face,
                centroid,
                normals,
            }
        })
        .collect()
}

/// A vertex of a drawn (clipped) polygon: its view-space position and its weights on the
/// source triangle's three corners (the identity for an original corner).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DrawVertex {
    /// View-space position.
    pub view: [f64; 3],
    /// Weights on the source corners, summing to 1.
    pub weights: [f64; 3],
}

const IDENTITY: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// The polygon to draw for a triangle with view-space corners `view`: the triangle itself when
/// there is no near plane, else its part with `z <= -near`.
pub fn drawn_polygon(view: &[[f64; 3]; 3], near: Option<f64>) -> Vec<DrawVertex> {
    let corners: Vec<DrawVertex> = (0..3)
        .map(|k| DrawVertex {
            view: view[k],
            weights: IDENTITY[k],
        })
        .collect();
    match near {
        None => corners,
        Some(near) => clip_near(&corners, near),
    }
}

/// Sutherland-Hodgman against the plane `z = -near`, keeping `z <= -near`, walking the edges
/// from the first corner: for each edge `(cur, next)`, `cur` is output if inside, then the
/// crossing point if the edge crosses the plane. The crossing point is computed from the
/// inside endpoint toward the outside one, `t = (-near - z_in) / (z_out - z_in)`, so the two
/// triangles sharing an edge make the same point bit for bit; its `z` is set to exactly
/// `-near` and its weights are `(1 - t) w_in + t w_out` (attributes linear along the cut edge,
/// not renormalised).
pub fn clip_near(poly: &[DrawVertex], near: f64) -> Vec<DrawVertex> {
    let inside = |v: &DrawVertex| v.view[2] <= -near;
    let mut out = Vec::with_capacity(poly.len() + 1);
    for (k, cur) in poly.iter().enumerate() {
        let next = &poly[(k + 1) % poly.len()];
        if inside(cur) {
            out.push(*cur);
        }
        if inside(cur) != inside(next) {
            let (a, b) = if inside(cur) {
                (cur, next)
            } else {
                (next, cur)
            };
            let t = (-near - a.view[2]) / (b.view[2] - a.view[2]);
            let lerp = |p: f64, q: f64| p + t * (q - p);
            let view = [
                lerp(a.view[0], b.view[0]),
                lerp(a.view[1], b.view[1]),
                -near,
            ];
            let weights = [0, 1, 2].map(|j| (1.0 - t) * a.weights[j] + t * b.weights[j]);
            out.push(DrawVertex { view, weights });
        }
    }
    out
}

/// Fan a convex polygon from its first vertex: `(p0, p1, p2), (p0, p2, p3), ...`.
pub fn fan(poly: &[DrawVertex]) -> Vec<[DrawVertex; 3]> {
    (2..poly.len())
        .map(|k| [poly[0], poly[k - 1], poly[k]])
        .collect()
}
