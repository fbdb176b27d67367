//! Vertex normals (thesis section IV.1), computed in the core into caller-provided slices.
//!
//! Polygons come as index slices (before fanning, as the contract says: a polygon's normal
//! is its vector area, the sum of its fan cross products). Sums are accumulated in the
//! caller's `i64` scratch slice and normalised at the end; a zero sum stays zero.

use crate::fixed_point::{Point, UnitVec};
use crate::math::{cross, normalize, raw};

/// How vertex normals are made from the polygons around each vertex.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum NormalMethod {
    /// The mean of the unit normals of the polygons around the vertex.
    Average,
    /// The sum of the polygons' vector areas: large polygons weigh more.
    Area,
    /// The sum, at each polygon corner, of `(next - v) x (prev - v)`: the cross products of
    /// the two edges that end at the vertex (thesis eq. 4.3).
    Edges,
}

/// Why normals could not be computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NormalsError {
    /// `scratch` or `out` is shorter than `positions`.
    SliceTooShort,
    /// This polygon (by position in the iterator) names a missing vertex or has under 3.
    BadPolygon(usize),
}

fn p64(p: &Point) -> [i64; 3] {
    [
        p[0].to_bits() as i64,
        p[1].to_bits() as i64,
        p[2].to_bits() as i64,
    ]
}

fn sub(a: &[i64; 3], b: &[i64; 3]) -> [i64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// Fills `out[v]` with the unit normal of every vertex `v`, by `method`.
///
/// `polygons` yields each polygon's vertex indices (counter-clockwise seen from the front);
/// it is walked twice, so pass something cheap to clone (a slice iterator, or a closure's
/// output). `scratch` holds one `i64` sum per vertex.
///
/// RAM: `scratch` is 24 bytes a vertex, `out` 12 (both the caller's, so the scratch can be
/// reused afterwards). Work: one pass over the polygons to check them, one to sum, and one
/// normalisation (128-bit arithmetic) per vertex; not measured by `firmware/bench.sh`. To
/// put normals in flash instead, `phong-sim bake` computes them on the host.
///
/// ```
/// use phong::prelude::*;
/// let (one, z) = (ObjCoord::ONE, ObjCoord::ZERO);
/// let positions = [[z, one, z], [-one, -one, z], [one, -one, z]];
/// let triangles: [[u16; 3]; 1] = [[0, 1, 2]];
/// let mut scratch = [[0i64; 3]; 3];
/// let mut normals = [[Unit::ZERO; 3]; 3];
/// let polygons = triangles.iter().map(|t| &t[..]);
/// vertex_normals(&positions, polygons, NormalMethod::Area, &mut scratch, &mut normals)?;
/// assert!(normals.iter().all(|n| n[2] > Unit::lit("0.99"))); // facing +z
/// # Ok::<(), phong::NormalsError>(())
/// ```
pub fn vertex_normals<'p, I>(
    positions: &[Point],
    polygons: I,
    method: NormalMethod,
    scratch: &mut [[i64; 3]],
    out: &mut [UnitVec],
) -> Result<(), NormalsError>
where
    I: Iterator<Item = &'p [u16]> + Clone,
{
    let n = positions.len();
    if scratch.len() < n || out.len() < n {
        return Err(NormalsError::SliceTooShort);
    }
    for (i, poly) in polygons.clone().enumerate() {
        if poly.len() < 3 || poly.iter().any(|&v| v as usize >= n) {
            return Err(NormalsError::BadPolygon(i));
        }
    }
    // Coordinate differences are below 2^17 units (2^33 raw); their cross products reach
    // 2^66. One shift for the whole mesh brings every difference below 2^28, so a product
    // is below 2^57 and a sum over 64 of them still fits an i64.
    let big = positions
        .iter()
        .flat_map(|p| p.iter())
        .map(|c| c.to_bits().unsigned_abs())
        .max()
        .unwrap_or(0);
    let shift = (33 - big.leading_zeros()).saturating_sub(27);
    let d = |a: &Point, b: &Point| sub(&p64(a), &p64(b)).map(|c| c >> shift);
    let narrow =
        |v: [i128; 3]| v.map(|c| c.clamp(i64::MIN as i128 / 64, i64::MAX as i128 / 64) as i64);
    scratch[..n].fill([0; 3]);
    let add = |acc: &mut [i64; 3], v: [i64; 3]| {
        for i in 0..3 {
            acc[i] = acc[i].saturating_add(v[i]);
        }
    };
    for poly in polygons {
        let k = poly.len();
        match method {
            NormalMethod::Average | NormalMethod::Area => {
                let p0 = &positions[poly[0] as usize];
                let mut area = [0i128; 3];
                for i in 1..k - 1 {
                    let c = cross(
                        d(&positions[poly[i] as usize], p0),
                        d(&positions[poly[i + 1] as usize], p0),
                    );
                    for j in 0..3 {
                        area[j] += c[j];
                    }
                }
                let contribution = if method == NormalMethod::Average {
                    raw(&normalize(area)).map(|c| c as i64)
                } else {
                    narrow(area)
                };
                for &v in poly {
                    add(&mut scratch[v as usize], contribution);
                }
            }
            NormalMethod::Edges => {
                for i in 0..k {
                    let v = &positions[poly[i] as usize];
                    let next = &positions[poly[(i + 1) % k] as usize];
                    let prev = &positions[poly[(i + k - 1) % k] as usize];
                    add(
                        &mut scratch[poly[i] as usize],
                        narrow(cross(d(next, v), d(prev, v))),
                    );
                }
            }
        }
    }
    for (o, s) in out.iter_mut().zip(scratch.iter()) {
        *o = normalize(s.map(|c| c as i128));
    }
    Ok(())
}
