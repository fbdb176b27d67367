//! Fanning and vertex normals of a [`Mesh`], as the contract (`docs/scene-format.md`) defines
//! them. Everything here is object space and f64; the caller moves the normals to world space
//! (inverse transpose) and normalises them.

use super::model::{Corner, Mesh, NormalMethod};

/// `a - b`.
fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// `a + b`.
fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// `a x b`.
pub fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `v / |v|`, or zero when `v` is zero (or not finite in length).
pub fn normalize_or_zero(v: [f64; 3]) -> [f64; 3] {
    let len = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if len > 0.0 && len.is_finite() {
        [v[0] / len, v[1] / len, v[2] / len]
    } else {
        [0.0; 3]
    }
}

/// The unnormalised normal of triangle `(a, b, c)`: `(b - a) x (c - a)`, twice its vector area,
/// pointing to the side from which `a, b, c` run counter-clockwise.
pub fn face_normal(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> [f64; 3] {
    cross(sub(b, a), sub(c, a))
}

impl Mesh {
    /// Every face fanned from its first corner, in file order: a face with `k` corners gives
    /// the `k - 2` triangles `(c0, c1, c2), (c0, c2, c3), ...`. This is the draw order.
    /// Faces with fewer than 3 corners (which the loaders never produce) give no triangle.
    pub fn triangles(&self) -> Vec<[Corner; 3]> {
        let mut out = Vec::new();
        for face in &self.faces {
            for i in 1..face.len().saturating_sub(1) {
                out.push([face[0], face[i], face[i + 1]]);
            }
        }
        out
    }

    /// Number of triangles [`Mesh::triangles`] gives, without building them.
    pub fn triangle_count(&self) -> usize {
        self.faces.iter().map(|f| f.len().saturating_sub(2)).sum()
    }

    /// Position of corner `c`, or an error naming the missing vertex.
    fn position_of(&self, c: Corner) -> Result<[f64; 3], String> {
        self.positions.get(c.v as usize).copied().ok_or_else(|| {
            format!(
                "face names vertex {} but the mesh has {} vertices",
                c.v as u64 + 1,
                self.positions.len()
            )
        })
    }

    /// The polygon's normal: the sum of its fan cross products, which is twice its vector
    /// area (independent of the corner it is fanned from). Zero for a zero-area polygon.
    pub fn polygon_normal(&self, face: &[Corner]) -> Result<[f64; 3], String> {
        let mut sum = [0.0; 3];
        if face.len() < 3 {
            return Ok(sum);
        }
        let p0 = self.position_of(face[0])?;
        for i in 1..face.len() - 1 {
            let p1 = self.position_of(face[i])?;
            let p2 = self.position_of(face[i + 1])?;
            sum = add(sum, face_normal(p0, p1, p2));
        }
        Ok(sum)
    }

    /// Unnormalised vertex normal per position index, for the computed methods
    /// (`average`, `area`, `edges`). `File` gives an error (it has no per-vertex sum).
    pub fn vertex_normals(&self, method: NormalMethod) -> Result<Vec<[f64; 3]>, String> {
        if method == NormalMethod::File {
            return Err("the `file` method has no per-vertex sum".to_string());
        }
        let mut acc = vec![[0.0; 3]; self.positions.len()];
        for face in &self.faces {
            match method {
                NormalMethod::File => {} // refused above
                NormalMethod::Average | NormalMethod::Area => {
                    let n = self.polygon_normal(face)?;
                    let n = if method == NormalMethod::Average {
                        normalize_or_zero(n)
                    } else {
                        n
                    };
                    // A polygon counts once for each distinct vertex around it, even if it
                    // names the vertex at two of its corners.
                    for (i, c) in face.iter().enumerate() {
                        if face[..i].iter().any(|d| d.v == c.v) {
                            continue;
                        }
                        let slot = acc.get_mut(c.v as usize).ok_or_else(|| {
                            format!("face names missing vertex {}", c.v as u64 + 1)
                        })?;
                        *slot = add(*slot, n);
                    }
                }
                NormalMethod::Edges => {
                    let k = face.len();
                    if k < 3 {
                        continue;
                    }
                    for i in 0..k {
                        let v = self.position_of(face[i])?;
                        let next = self.position_of(face[(i + 1) % k])?;
                        let prev = self.position_of(face[(i + k - 1) % k])?;
                        let n = cross(sub(next, v), sub(prev, v));
                        let slot = &mut acc[face[i].v as usize];
                        *slot = add(*slot, n);
                    }
                }
            }
        }
        Ok(acc)
    }

    /// For each triangle of [`Mesh::triangles`] (same order), the object-space vertex normal
    /// at each of its 3 corners, not normalised (a zero sum stays zero):
    ///
    /// - `File`: the corner's own normal `normals[n]`; an error if a corner has none or it is
    ///   out of range.
    /// - `Average`: sum, over the polygons around the vertex (identified by its `v` index), of
    ///   each polygon's unit normal (a zero-area polygon contributes zero).
    /// - `Area`: sum of the polygons' unnormalised normals (the fan cross-product sums, i.e.
    ///   twice the vector areas).
    /// - `Edges`: sum, at each polygon corner naming the vertex, of `(next - v) x (prev - v)`
    ///   (thesis eq. 4.3).
    pub fn corner_normals(&self, method: NormalMethod) -> Result<Vec<[[f64; 3]; 3]>, String> {
        let tris = self.triangles();
        if method == NormalMethod::File {
            let mut out = Vec::with_capacity(tris.len());
            for t in &tris {
                let mut tri = [[0.0; 3]; 3];
                for (slot, c) in tri.iter_mut().zip(t.iter()) {
                    let n = c.n.ok_or_else(|| {
                        format!(
                            "normals \"file\": vertex {} of a face has no normal index (use \
                             v//vn or v/vt/vn, or another normal method)",
                            c.v as u64 + 1
                        )
                    })?;
                    *slot = *self.normals.get(n as usize).ok_or_else(|| {
                        format!(
                            "face names normal {} but the mesh has {} normals",
                            n as u64 + 1,
                            self.normals.len()
                        )
                    })?;
                }
                out.push(tri);
            }
            return Ok(out);
        }
        let per_vertex = self.vertex_normals(method)?;
        let mut out = Vec::with_capacity(tris.len());
        for t in &tris {
            let mut tri = [[0.0; 3]; 3];
            for (slot, c) in tri.iter_mut().zip(t.iter()) {
                *slot = *per_vertex
                    .get(c.v as usize)
                    .ok_or_else(|| format!("face names missing vertex {}", c.v as u64 + 1))?;
            }
            out.push(tri);
        }
        Ok(out)
    }
}
