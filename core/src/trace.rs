//! Watching the rasterizer: what the host simulator records to shade the core's own geometry
//! in f64 (the `check` command's default mode).
//!
//! The observer is a type parameter of the draw call; [`NoTrace`] has empty inline methods, so
//! a draw that does not trace compiles to the same loop as if this module did not exist.

/// One triangle as the rasterizer is about to fill it, after culling, clipping and snapping.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TriangleTrace {
    /// Index of the source triangle in the mesh's triangle slice.
    pub triangle: u32,
    /// The source triangle's vertex indices.
    pub corners: [u16; 3],
    /// The snapped screen positions of the three drawn vertices, in 1/256 px (Q24.8 bits).
    pub screen: [[i32; 2]; 3],
    /// For each drawn vertex, its weights on the source triangle's three corners, Q2.30 bits
    /// (summing to about 2^30). An unclipped triangle has the identity; a vertex made by
    /// clipping has the weights its attributes were interpolated with.
    pub weights: [[i32; 3]; 3],
    /// The triangle faced away from the camera and is drawn two-sided (normals negated).
    pub back_facing: bool,
}

/// Receives what the rasterizer does. Every method has an empty default.
pub trait Trace {
    /// Whether this trace reads anything: when `false` the draw does not even assemble the
    /// [`TriangleTrace`] records (80 bytes of stack and a copy per drawn triangle).
    const ENABLED: bool = true;
    /// A triangle is about to be filled; the pixels that follow belong to it.
    #[inline(always)]
    fn triangle(&mut self, _tri: &TriangleTrace) {}
    /// Pixel `(x, y)` was written by the current triangle (it passed the depth test).
    #[inline(always)]
    fn pixel(&mut self, _x: u16, _y: u16) {}
}

/// Traces nothing, at no cost.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoTrace;

impl Trace for NoTrace {
    const ENABLED: bool = false;
}
