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
    /// Not drawn in this band ([`crate::Canvas::band`], [`crate::Bands`]): inside the frame
    /// but outside the band's lines, skipped by a bounds test before any set-up. In a frame
    /// drawn in bands every counter is summed over the bands (a triangle is looked at once
    /// per band).
    pub outside_band: u32,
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

/// Sums counters (saturating: a counter stops at `u32::MAX`).
impl core::ops::AddAssign for Stats {
    fn add_assign(&mut self, o: Stats) {
        self.vertices = self.vertices.saturating_add(o.vertices);
        self.triangles = self.triangles.saturating_add(o.triangles);
        self.culled_back = self.culled_back.saturating_add(o.culled_back);
        self.culled_offscreen = self.culled_offscreen.saturating_add(o.culled_offscreen);
        self.outside_band = self.outside_band.saturating_add(o.outside_band);
        self.degenerate = self.degenerate.saturating_add(o.degenerate);
        self.clipped = self.clipped.saturating_add(o.clipped);
        self.drawn = self.drawn.saturating_add(o.drawn);
        self.spans = self.spans.saturating_add(o.spans);
        self.pixels = self.pixels.saturating_add(o.pixels);
        self.hidden = self.hidden.saturating_add(o.hidden);
        self.fast_as_exact = self.fast_as_exact.saturating_add(o.fast_as_exact);
    }
}
