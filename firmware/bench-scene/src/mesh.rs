//! The benchmark meshes, built at compile time by integer `const fn` code.
//!
//! Angles are binary ([`phong::Angle`]: a turn is 2^32), sines come from the core's own
//! [`phong::rom::sine`] (Q2.30), positions are the core's [`ObjCoord`] and normals Q2.30:
//! no float anywhere,
//! so the firmware and the host build the identical meshes.

use phong::rom::sine::{cos, sin};
use phong::{Angle, Mesh, ObjCoord, Point, Unit, UnitVec};

/// Fraction bits of a mesh coordinate.
const FRAC: u32 = ObjCoord::FRAC_NBITS;

/// Owned mesh arrays of fixed size, for `static`s.
pub struct MeshData<const V: usize, const T: usize> {
    /// Vertex positions, object space.
    pub positions: [Point; V],
    /// One vertex normal per position.
    pub normals: [UnitVec; V],
    /// Counter-clockwise seen from outside.
    pub triangles: [[u16; 3]; T],
}

impl<const V: usize, const T: usize> MeshData<V, T> {
    /// The core's borrowed view of it.
    pub const fn mesh(&'static self) -> Mesh<'static> {
        Mesh {
            positions: &self.positions,
            normals: &self.normals,
            triangles: &self.triangles,
        }
    }
}

/// `a * b` of two Q2.30 numbers, rounded.
const fn mul30(a: i32, b: i32) -> i32 {
    ((a as i64 * b as i64 + (1 << 29)) >> 30) as i32
}

/// A Q2.30 value as a mesh coordinate, rounded.
const fn coord30(v: i32) -> ObjCoord {
    ObjCoord::from_bits((v + (1 << (29 - FRAC))) >> (30 - FRAC))
}

const fn coord_int(v: i32) -> ObjCoord {
    ObjCoord::from_bits(v << FRAC)
}

const fn unit(v: i32) -> Unit {
    Unit::from_bits(v)
}

const fn s30(a: u32) -> i32 {
    sin(Angle(a)).to_bits()
}

const fn c30(a: u32) -> i32 {
    cos(Angle(a)).to_bits()
}

/// Segments around the sphere's axis.
pub const SPHERE_SEGS: usize = 16;
/// Bands from pole to pole.
pub const SPHERE_RINGS: usize = 8;
/// Vertices: the rings' and the two poles.
pub const SPHERE_VERTS: usize = SPHERE_SEGS * (SPHERE_RINGS - 1) + 2;
/// Triangles: two per quad, one per cap segment.
pub const SPHERE_TRIS: usize = 2 * SPHERE_SEGS * (SPHERE_RINGS - 1);

/// Index of the sphere's vertex on ring `i` (1-based), segment `j` (wrapping).
const fn ring_index(i: usize, j: usize) -> u16 {
    (1 + (i - 1) * SPHERE_SEGS + j % SPHERE_SEGS) as u16
}

/// The unit sphere, `SPHERE_SEGS` x `SPHERE_RINGS` lat-long, +y through the poles; its
/// vertex normals are its positions (exact, not averaged).
pub const fn sphere() -> MeshData<SPHERE_VERTS, SPHERE_TRIS> {
    let (s, r) = (SPHERE_SEGS, SPHERE_RINGS);
    let mut positions = [[ObjCoord::ZERO; 3]; SPHERE_VERTS];
    let mut normals = [[Unit::ZERO; 3]; SPHERE_VERTS];
    let one = 1 << 30;
    // Vertex 0 is the north pole, then ring i (1..r), segment j, then the south pole.
    positions[0] = [ObjCoord::ZERO, coord30(one), ObjCoord::ZERO];
    normals[0] = [unit(0), unit(one), unit(0)];
    let mut i = 1;
    while i < r {
        let phi = ((i as u64) << 31) / r as u64; // from the north pole, half a turn in all
        let (sp, cp) = (s30(phi as u32), c30(phi as u32));
        let mut j = 0;
        while j < s {
            let theta = ((j as u64) << 32) / s as u64;
            let (st, ct) = (s30(theta as u32), c30(theta as u32));
            let n = [mul30(sp, ct), cp, mul30(sp, st)];
            let v = 1 + (i - 1) * s + j;
            positions[v] = [coord30(n[0]), coord30(n[1]), coord30(n[2])];
            normals[v] = [unit(n[0]), unit(n[1]), unit(n[2])];
            j += 1;
        }
        i += 1;
    }
    positions[SPHERE_VERTS - 1] = [ObjCoord::ZERO, coord30(-one), ObjCoord::ZERO];
    normals[SPHERE_VERTS - 1] = [unit(0), unit(-one), unit(0)];

    let mut triangles = [[0u16; 3]; SPHERE_TRIS];
    let mut t = 0;
    let south = (SPHERE_VERTS - 1) as u16;
    let mut j = 0;
    while j < s {
        // Seen from outside, segment j + 1 lies left of segment j.
        triangles[t] = [0, ring_index(1, j + 1), ring_index(1, j)];
        t += 1;
        let mut i = 1;
        while i + 1 < r {
            triangles[t] = [
                ring_index(i, j),
                ring_index(i, j + 1),
                ring_index(i + 1, j + 1),
            ];
            triangles[t + 1] = [
                ring_index(i, j),
                ring_index(i + 1, j + 1),
                ring_index(i + 1, j),
            ];
            t += 2;
            i += 1;
        }
        triangles[t] = [ring_index(r - 1, j), ring_index(r - 1, j + 1), south];
        t += 1;
        j += 1;
    }
    assert!(t == SPHERE_TRIS);
    MeshData {
        positions,
        normals,
        triangles,
    }
}

/// Sides of Phong's cone.
pub const CONE_SIDES: usize = 12;
/// One apex copy and one base vertex per side, the cap's centre and ring.
pub const CONE_VERTS: usize = 3 * CONE_SIDES + 1;
/// A triangle per side and per cap segment.
pub const CONE_TRIS: usize = 2 * CONE_SIDES;

/// Phong's 12-sided cone: base radius 1 at y = -1, apex at y = +1, with its base cap.
///
/// The sides are smooth: each base vertex has the true surface normal
/// `(2 cos t, 1, 2 sin t) / sqrt 5`; the apex is split into one vertex per side, with the
/// normal at the side's middle angle (a single apex normal would point straight up). The cap
/// is flat, with its own vertices.
pub const fn cone() -> MeshData<CONE_VERTS, CONE_TRIS> {
    let n = CONE_SIDES;
    // 2/sqrt(5) and 1/sqrt(5) in Q2.30, rounded.
    const TWO_R5: i32 = 960_383_884;
    const ONE_R5: i32 = 480_191_942;
    let mut positions = [[ObjCoord::ZERO; 3]; CONE_VERTS];
    let mut normals = [[Unit::ZERO; 3]; CONE_VERTS];
    let mut triangles = [[0u16; 3]; CONE_TRIS];
    let (apex, base, centre, cap) = (0, n, 2 * n, 2 * n + 1);
    positions[centre] = [ObjCoord::ZERO, coord_int(-1), ObjCoord::ZERO];
    normals[centre] = [unit(0), unit(-(1 << 30)), unit(0)];
    let mut j = 0;
    while j < n {
        let theta = (((j as u64) << 32) / n as u64) as u32;
        let mid = (((2 * j as u64 + 1) << 31) / n as u64) as u32;
        let (st, ct) = (s30(theta), c30(theta));
        let (sm, cm) = (s30(mid), c30(mid));
        positions[apex + j] = [ObjCoord::ZERO, coord_int(1), ObjCoord::ZERO];
        normals[apex + j] = [
            unit(mul30(cm, TWO_R5)),
            unit(ONE_R5),
            unit(mul30(sm, TWO_R5)),
        ];
        let rim = [coord30(ct), coord_int(-1), coord30(st)];
        positions[base + j] = rim;
        normals[base + j] = [
            unit(mul30(ct, TWO_R5)),
            unit(ONE_R5),
            unit(mul30(st, TWO_R5)),
        ];
        positions[cap + j] = rim;
        normals[cap + j] = [unit(0), unit(-(1 << 30)), unit(0)];
        let k = (j + 1) % n;
        triangles[j] = [(apex + j) as u16, (base + k) as u16, (base + j) as u16];
        triangles[n + j] = [centre as u16, (cap + j) as u16, (cap + k) as u16];
        j += 1;
    }
    MeshData {
        positions,
        normals,
        triangles,
    }
}

/// Half the patch's width at stretch 1, in world units (= pixels in the patch scenes).
pub const PATCH_HALF_WIDTH: i32 = 22;
/// Half the patch's height: it reaches past the 24 visible lines, so every line has one span
/// of each of its two triangles.
pub const PATCH_HALF_HEIGHT: i32 = 16;

/// The span benchmark's patch: a rectangle `2 * 22 * stretch` wide, split along the
/// diagonal from top-left to bottom-right, with the same corner normals at every stretch
/// (`(-+0.5, +-0.5, 1)`, not unit: the core renormalises; opposite corners 70.5 degrees
/// apart, inside the 90 degrees the fast tier's table-only path is built for, every pixel
/// lit and most on the specular lobe), so a wider patch samples the same normals more
/// densely along lines of the same count.
pub const fn patch(stretch: i32) -> MeshData<4, 2> {
    let (hw, hh) = (PATCH_HALF_WIDTH * stretch, PATCH_HALF_HEIGHT);
    let a = 1 << 29; // 0.5 in Q2.30
    let z = 1 << 30;
    MeshData {
        // top-left, top-right, bottom-right, bottom-left
        positions: [
            [coord_int(-hw), coord_int(hh), ObjCoord::ZERO],
            [coord_int(hw), coord_int(hh), ObjCoord::ZERO],
            [coord_int(hw), coord_int(-hh), ObjCoord::ZERO],
            [coord_int(-hw), coord_int(-hh), ObjCoord::ZERO],
        ],
        normals: [
            [unit(-a), unit(a), unit(z)],
            [unit(a), unit(a), unit(z)],
            [unit(a), unit(-a), unit(z)],
            [unit(-a), unit(-a), unit(z)],
        ],
        triangles: [[0, 3, 2], [0, 2, 1]],
    }
}

/// Segments around the torus's axis (+y).
pub const TORUS_SEGS: usize = 48;
/// Segments around its tube.
pub const TORUS_RINGS: usize = 24;
/// One vertex per (segment, ring).
pub const TORUS_VERTS: usize = TORUS_SEGS * TORUS_RINGS;
/// Two triangles per quad.
pub const TORUS_TRIS: usize = 2 * TORUS_SEGS * TORUS_RINGS;
/// The torus's major radius (centre of the tube from the axis), Q2.30: 1.
pub const TORUS_MAJOR: i32 = 1 << 30;
/// Its minor radius (the tube's), Q2.30: 0.4, rounded.
pub const TORUS_MINOR: i32 = 429_496_730;

/// Index of the torus's vertex on tube ring `i`, axis segment `j` (both wrapping).
const fn torus_index(i: usize, j: usize) -> u16 {
    ((i % TORUS_RINGS) * TORUS_SEGS + j % TORUS_SEGS) as u16
}

/// The torus, `TORUS_SEGS` x `TORUS_RINGS`, around +y: major radius 1, minor 0.4. Vertex
/// `(i, j)` sits at tube angle `phi = i / 24` turn and axis angle `theta = j / 48` turn:
/// normal `(cos phi cos theta, sin phi, cos phi sin theta)` (exact, not averaged), position
/// `R (cos theta, 0, sin theta) + r * normal`.
pub const fn torus() -> MeshData<TORUS_VERTS, TORUS_TRIS> {
    let (s, r) = (TORUS_SEGS, TORUS_RINGS);
    let mut positions = [[ObjCoord::ZERO; 3]; TORUS_VERTS];
    let mut normals = [[Unit::ZERO; 3]; TORUS_VERTS];
    let mut i = 0;
    while i < r {
        let phi = (((i as u64) << 32) / r as u64) as u32;
        let (sp, cp) = (s30(phi), c30(phi));
        // Distance from the axis, below 1.4: fits Q2.30.
        let rho = TORUS_MAJOR + mul30(TORUS_MINOR, cp);
        let y = mul30(TORUS_MINOR, sp);
        let mut j = 0;
        while j < s {
            let theta = (((j as u64) << 32) / s as u64) as u32;
            let (st, ct) = (s30(theta), c30(theta));
            let v = torus_index(i, j) as usize;
            positions[v] = [coord30(mul30(rho, ct)), coord30(y), coord30(mul30(rho, st))];
            normals[v] = [unit(mul30(cp, ct)), unit(sp), unit(mul30(cp, st))];
            j += 1;
        }
        i += 1;
    }
    let mut triangles = [[0u16; 3]; TORUS_TRIS];
    let mut t = 0;
    let mut i = 0;
    while i < r {
        let mut j = 0;
        while j < s {
            // Seen from outside, ring i + 1 lies above ring i on the outer equator and
            // segment j + 1 to its left (as the sphere's, with the ring order reversed).
            triangles[t] = [
                torus_index(i, j),
                torus_index(i + 1, j + 1),
                torus_index(i, j + 1),
            ];
            triangles[t + 1] = [
                torus_index(i, j),
                torus_index(i + 1, j),
                torus_index(i + 1, j + 1),
            ];
            t += 2;
            j += 1;
        }
        i += 1;
    }
    assert!(t == TORUS_TRIS);
    MeshData {
        positions,
        normals,
        triangles,
    }
}

/// The sphere.
pub static SPHERE: MeshData<SPHERE_VERTS, SPHERE_TRIS> = sphere();
/// Phong's cone.
pub static CONE: MeshData<CONE_VERTS, CONE_TRIS> = cone();
/// The torus (41 KB of flash: built only into the images that draw it).
#[cfg(feature = "frame240")]
pub static TORUS: MeshData<TORUS_VERTS, TORUS_TRIS> = torus();
/// The patch at stretch 1 (44 px wide).
pub static PATCH_1: MeshData<4, 2> = patch(1);
/// The patch at stretch 2 (88 px wide).
pub static PATCH_2: MeshData<4, 2> = patch(2);

#[cfg(test)]
mod tests {
    use super::*;

    fn outward<const V: usize, const T: usize>(m: &MeshData<V, T>, centre: [i64; 3]) {
        for (t, tri) in m.triangles.iter().enumerate() {
            let p = tri.map(|i| m.positions[i as usize].map(|c| c.to_bits() as i64));
            let e1 = [0, 1, 2].map(|k| p[1][k] - p[0][k]);
            let e2 = [0, 1, 2].map(|k| p[2][k] - p[0][k]);
            let n = [
                e1[1] * e2[2] - e1[2] * e2[1],
                e1[2] * e2[0] - e1[0] * e2[2],
                e1[0] * e2[1] - e1[1] * e2[0],
            ];
            let c = [0, 1, 2].map(|k| (p[0][k] + p[1][k] + p[2][k]) / 3 - centre[k]);
            let d: i128 = (0..3).map(|k| n[k] as i128 * c[k] as i128).sum();
            assert!(d > 0, "triangle {t} faces inward");
        }
    }

    /// Every triangle's face normal agrees with its vertex normals.
    fn agrees_with_normals<const V: usize, const T: usize>(m: &MeshData<V, T>) {
        for (t, tri) in m.triangles.iter().enumerate() {
            let p = tri.map(|i| m.positions[i as usize].map(|c| c.to_bits() as i64));
            let e1 = [0, 1, 2].map(|k| p[1][k] - p[0][k]);
            let e2 = [0, 1, 2].map(|k| p[2][k] - p[0][k]);
            let n = [
                e1[1] * e2[2] - e1[2] * e2[1],
                e1[2] * e2[0] - e1[0] * e2[2],
                e1[0] * e2[1] - e1[1] * e2[0],
            ];
            let s: [i64; 3] = [0, 1, 2].map(|k| {
                tri.iter()
                    .map(|&i| m.normals[i as usize][k].to_bits() as i64)
                    .sum()
            });
            let d: i128 = (0..3).map(|k| n[k] as i128 * s[k] as i128).sum();
            assert!(d > 0, "triangle {t} faces against its vertex normals");
        }
    }

    #[test]
    fn torus_is_closed_and_exact() {
        let m = torus();
        agrees_with_normals(&m);
        agrees_with_normals(&SPHERE);
        // Every edge is shared by exactly two triangles, once in each direction.
        let mut edges = std::collections::HashMap::new();
        for tri in m.triangles.iter() {
            for k in 0..3 {
                *edges.entry((tri[k], tri[(k + 1) % 3])).or_insert(0) += 1;
            }
        }
        for (&(a, b), &c) in edges.iter() {
            assert_eq!(c, 1, "edge {a}-{b}");
            assert_eq!(edges.get(&(b, a)), Some(&1), "edge {b}-{a} missing");
        }
        // Positions on the tube: distance from the tube's centre circle is r, and the
        // normals are unit.
        let one = 1.0 / (1u64 << FRAC) as f64;
        for (p, n) in m.positions.iter().zip(m.normals.iter()) {
            let [x, y, z] = p.map(|c| c.to_bits() as f64 * one);
            let rho = (x * x + z * z).sqrt();
            let d = ((rho - 1.0).powi(2) + y * y).sqrt();
            assert!((d - 0.4).abs() < 1e-6, "{d}");
            let n2: f64 = n
                .iter()
                .map(|c| (c.to_bits() as f64 / (1u64 << 30) as f64).powi(2))
                .sum();
            assert!((n2 - 1.0).abs() < 1e-8, "{n2}");
        }
    }

    #[test]
    fn meshes_face_outward() {
        outward(&SPHERE, [0; 3]);
        outward(&CONE, [0; 3]);
        outward(&PATCH_1, [0, 0, -(1 << FRAC)]);
        outward(&PATCH_2, [0, 0, -(1 << FRAC)]);
    }

    #[test]
    fn sphere_is_unit() {
        for p in SPHERE.positions.iter() {
            let r2: i64 = p.iter().map(|c| (c.to_bits() as i64).pow(2)).sum();
            let one = 1i64 << (2 * FRAC);
            assert!((r2 - one).abs() < one >> 12, "{r2}");
        }
    }
}
