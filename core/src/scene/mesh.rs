//! Meshes as caller-owned slices.

use super::{Material, Transform};
use crate::fixed_point::{Point, UnitVec};

/// A triangle mesh in object space, borrowed from the caller.
///
/// Triangles are counter-clockwise seen from the front (as OBJ faces); quads and polygons are
/// the caller's to fan. `normals` holds one vertex normal per position (any length: the core
/// renormalises after the transform); it may be empty for the faceted and Warnock models,
/// which use each triangle's own normal.
///
/// The struct is three slices (24 bytes on a 32-bit target, 48 on a 64-bit host); the data it
/// borrows is 12 bytes a position ([`Point`]), 12 a normal ([`UnitVec`]) and 6 a triangle, in
/// flash when they are `static`s (`phong-sim bake` writes them from an OBJ file). A draw
/// transforms each position once with a vertex cache (2213 instructions a vertex on
/// Cortex-M0, 810 on Cortex-M4F, `firmware/bench.sh`, `what=vertex`), or each triangle's
/// corners without one.
///
/// ```
/// use phong::prelude::*;
/// const ONE: ObjCoord = ObjCoord::ONE;
/// const Z: ObjCoord = ObjCoord::ZERO;
/// static POSITIONS: [phong::Point; 3] = [[Z, ONE, Z], [ObjCoord::NEG_ONE, Z, Z], [ONE, Z, Z]];
/// static NORMALS: [UnitVec; 3] = [[Unit::ZERO, Unit::ZERO, Unit::ONE]; 3];
/// static TRIANGLES: [[u16; 3]; 1] = [[0, 1, 2]]; // counter-clockwise from the front (+z)
/// static MESH: Mesh<'static> =
///     Mesh { positions: &POSITIONS, normals: &NORMALS, triangles: &TRIANGLES };
/// assert_eq!(core::mem::size_of_val(&POSITIONS) + core::mem::size_of_val(&TRIANGLES), 42);
/// # let _ = &MESH;
/// ```
#[derive(Clone, Copy, Debug)]
pub struct Mesh<'a> {
    /// Vertex positions.
    pub positions: &'a [Point],
    /// Vertex normals, one per position (or empty for faceted and Warnock shading).
    ///
    /// Any length is accepted and renormalised. A zero normal carries no direction: it adds
    /// nothing to the interpolated normal, so the triangle takes its direction from its other
    /// corners; where the interpolated normal is zero (all three corners zero, or two
    /// opposite normals cancelling) the pixel gets the ambient term `Cp d` alone.
    pub normals: &'a [UnitVec],
    /// Triangles as indices into `positions` (and `normals`).
    pub triangles: &'a [[u16; 3]],
}

/// A mesh placed in the world with a material: what [`crate::Canvas::draw`] draws (one
/// object a call) and [`crate::Bands::draw`] takes a slice of.
///
/// 68 bytes on a 32-bit target (96 on a 64-bit host): the [`Mesh`]'s slices, a
/// [`Transform`] and a reference to the [`Material`]; nothing is copied.
///
/// ```
/// use phong::prelude::*;
/// # static MESH: Mesh<'static> = Mesh { positions: &[], normals: &[], triangles: &[] };
/// static METAL: Material = Material::polished_metal();
/// let object = Object {
///     mesh: MESH,
///     transform: phong::Transform {
///         rotate: [phong::Angle::from_degrees(-20), phong::Angle::from_degrees(30), phong::Angle::ZERO],
///         ..phong::Transform::IDENTITY
///     },
///     material: &METAL,
///     two_sided: false,
/// };
/// let bytes = if cfg!(target_pointer_width = "64") { 96 } else { 68 };
/// assert_eq!(core::mem::size_of_val(&object), bytes);
/// ```
#[derive(Clone, Copy, Debug)]
pub struct Object<'a> {
    /// The mesh.
    pub mesh: Mesh<'a>,
    /// Object to world.
    pub transform: Transform,
    /// Its material.
    pub material: &'a Material,
    /// Draw back faces too, with their normals turned toward the viewer.
    pub two_sided: bool,
}
