//! What a draw did and what it skipped, for benchmarks and for the curious.

/// Counters, summed over the draws that share them.
///
/// 56 bytes. With the figures of `firmware/bench.sh` they estimate a draw's cost: on
/// Cortex-M0, Phong fast, Rgb565, about `pixels` x 193.00 + `spans` x 625 + `drawn` x 6152
/// instructions, plus the vertex and culling work ([`crate::Shading`] has every model).
///
/// ```
/// use phong::prelude::*;
/// # fn main() -> Result<(), Box<dyn core::error::Error>> {
/// # static C5: Compensation = Compensation::new(Gamma::lit("2.2"), 31);
/// # static C6: Compensation = Compensation::new(Gamma::lit("2.2"), 63);
/// # static METAL: Material = Material::polished_metal();
/// # let (one, z) = (ObjCoord::ONE, ObjCoord::ZERO);
/// # let positions = [[z, one, z], [-one, -one, z], [one, -one, z]];
/// # let normals = [[Unit::ZERO, Unit::ZERO, Unit::ONE]; 3];
/// # let mesh = Mesh { positions: &positions, normals: &normals, triangles: &[[0, 1, 2]] };
/// # let object = Object { mesh, transform: phong::Transform::IDENTITY, material: &METAL, two_sided: false };
/// # let lights = [Light::default()];
/// # let frame = Frame::new(&FrameSettings {
/// #     width: 32,
/// #     height: 32,
/// #     camera: Camera {
/// #         eye: [Coord::ZERO, Coord::ZERO, Coord::from_num(10)],
/// #         target: [Coord::ZERO; 3],
/// #         up: [Coord::ZERO, Coord::ONE, Coord::ZERO],
/// #         projection: Projection::Orthographic { view_height: Coord::from_num(3) },
/// #     },
/// #     lights: &lights,
/// #     ambient: Ratio::lit("0.1"),
/// #     depth_range: [Coord::from_num(8), Coord::from_num(12)],
/// # })?;
/// let mut pixels = [0u8; Framebuffer::<Rgb565Be>::bytes(32, 32)];
/// let target = Framebuffer::<Rgb565Be>::new(&mut pixels, 32, 32)?;
/// let mut canvas = Canvas::new(target, Compensations::rgb565(&C5, &C6), None)?;
/// canvas.draw::<Fast>(&frame, &object, Shading::Phong)?;
/// let s = canvas.stats;
/// assert_eq!((s.triangles, s.drawn, s.vertices), (1, 1, 3)); // no cache: 3 corners
/// assert!(s.pixels > 0 && s.spans > 0);
/// assert_eq!(core::mem::size_of::<Stats>(), 56);
/// # Ok(())
/// # }
/// ```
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
    /// Drawn pieces filled with one colour that every pixel of them was proven to have (see
    /// [`crate::Canvas::loop_choice`]): no shading set-up, no span set-up, no shading per
    /// pixel. Their spans and pixels are counted in `spans` and `pixels` too.
    pub solid: u32,
    /// Drawn pieces shaded in the Phong loop without its specular term (either tier), where
    /// the term was proven to be exactly 0 at every pixel of them (see
    /// [`crate::Canvas::loop_choice`]): the same pixels, without the power and the specular
    /// sums.
    pub plain: u32,
    /// Pixels covered but hidden by the depth test.
    pub hidden: u32,
    /// Phong draws asked for in the [`crate::Fast`] tier with a perspective camera, which ran
    /// the [`crate::Exact`] tier's loop instead (the fast tier has no 32-bit loop for a view
    /// vector that changes per pixel yet): their pixels cost the exact tier's instructions.
    pub fast_as_exact: u32,
}

/// Sums counters (saturating: a counter stops at `u32::MAX`): the geometry's and the spans'
/// (the two parts a draw counts on its own) and the rest.
impl core::ops::AddAssign for Stats {
    fn add_assign(&mut self, o: Stats) {
        *self += GeometryCounts {
            vertices: o.vertices,
            triangles: o.triangles,
            culled_back: o.culled_back,
            culled_offscreen: o.culled_offscreen,
            degenerate: o.degenerate,
            outside_band: o.outside_band,
            clipped: o.clipped,
        };
        *self += SpanCounts {
            drawn: o.drawn,
            spans: o.spans,
            pixels: o.pixels,
            solid: o.solid,
            plain: o.plain,
            hidden: o.hidden,
        };
        self.fast_as_exact = self.fast_as_exact.saturating_add(o.fast_as_exact);
    }
}

/// The counters a draw's geometry front end keeps, from 0 for each draw, added to the
/// canvas's [`Stats`] (saturating) where the draw ends: 28 bytes of its frame where a whole
/// `Stats` took 56.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct GeometryCounts {
    pub vertices: u32,
    pub triangles: u32,
    pub culled_back: u32,
    pub culled_offscreen: u32,
    pub degenerate: u32,
    pub outside_band: u32,
    pub clipped: u32,
}

/// The counters a draw's back end keeps (pieces, spans, pixels), as [`GeometryCounts`].
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct SpanCounts {
    pub drawn: u32,
    pub spans: u32,
    pub pixels: u32,
    pub solid: u32,
    pub plain: u32,
    pub hidden: u32,
}

impl core::ops::AddAssign<GeometryCounts> for Stats {
    fn add_assign(&mut self, o: GeometryCounts) {
        self.vertices = self.vertices.saturating_add(o.vertices);
        self.triangles = self.triangles.saturating_add(o.triangles);
        self.culled_back = self.culled_back.saturating_add(o.culled_back);
        self.culled_offscreen = self.culled_offscreen.saturating_add(o.culled_offscreen);
        self.outside_band = self.outside_band.saturating_add(o.outside_band);
        self.degenerate = self.degenerate.saturating_add(o.degenerate);
        self.clipped = self.clipped.saturating_add(o.clipped);
    }
}

impl core::ops::AddAssign<SpanCounts> for Stats {
    fn add_assign(&mut self, o: SpanCounts) {
        self.drawn = self.drawn.saturating_add(o.drawn);
        self.spans = self.spans.saturating_add(o.spans);
        self.pixels = self.pixels.saturating_add(o.pixels);
        self.solid = self.solid.saturating_add(o.solid);
        self.plain = self.plain.saturating_add(o.plain);
        self.hidden = self.hidden.saturating_add(o.hidden);
    }
}
