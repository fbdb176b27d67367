//! Meshes as caller-owned slices.

use super::{Material, Transform};
use crate::fixed_point::{Point, UnitVec};

/// A triangle mesh in object space, borrowed from the caller.
///
/// Triangles are counter-clockwise seen from the front (as OBJ faces); quads and polygons are
/// the caller's to fan. `normals` holds one vertex normal per position (any length: the core
/// renormalises after the transform); it may be empty for the faceted and Warnock models,
/// which use each triangle's own normal.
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

/// A mesh placed in the world with a material.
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
