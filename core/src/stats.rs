//! What a draw did and what it skipped, for benchmarks and for the curious.

/// Counters, summed over the draws that share them.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Vertices transformed (and normalised and projected): once per mesh vertex with a
    /// vertex cache, three per triangle without.
    pub vertices: u32,
    /// Triangles looked at.
    pub triangles: u32,
    /// Not drawn: facing away from the camera (and not two-sided).
    pub culled_back: u32,
    /// Not drawn: entirely off screen, behind the near plane, or covering no pixel centre.
    pub culled_offscreen: u32,
    /// Not drawn: zero area on screen.
    pub degenerate: u32,
    /// Cut by the near plane or the guard band.
    pub clipped: u32,
    /// Triangles (pieces after clipping) that reached the span loop.
    pub drawn: u32,
    /// Spans (runs of pixels on one line) shaded.
    pub spans: u32,
    /// Pixels shaded and written.
    pub pixels: u32,
    /// Pixels covered but hidden by the depth test.
    pub hidden: u32,
    /// Phong draws asked for in the [`crate::Fast`] tier with a perspective camera, which ran
    /// the [`crate::Exact`] tier's loop instead (the fast tier has no 32-bit loop for a view
    /// vector that changes per pixel yet): their pixels cost the exact tier's instructions.
    pub fast_as_exact: u32,
}
