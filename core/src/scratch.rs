//! The draw's working memory in the caller's RAM instead of on the stack ([`Scratch`]).

use crate::raster::clip::ClipScratch;
use crate::vertex::RecentVertices;

/// Working memory for the draws of a canvas ([`crate::Canvas::with_scratch`],
/// [`crate::Bands::with_scratch`]), in the caller's RAM (a `static` on a board) instead of
/// on the stack: the vertices the last triangles transformed (the front end's largest
/// local, 272 bytes on a 32-bit target) and the clipper's polygons (936 bytes).
///
/// Without a scratch, a triangle that reaches past the guard band or a perspective
/// camera's near plane is clipped in polygons on the stack, below the draw's front end, and
/// its pieces are drawn from under them: a draw that clips needs about 1 KB more stack than
/// one that does not. With one, the polygons are here, and the front end draws the pieces
/// itself, as it draws an unclipped triangle, from a frame that no longer holds the recent
/// vertices: every draw's stack is then below that of a draw without one, whether it clips
/// or not (the measured figures are in `firmware/README.md`: `BENCH ... stack`, the keys
/// `scratch`, `clip_ortho_scratch` and `clip_near_scratch`).
///
/// The pictures and [`crate::Stats`] are the same with and without it. One scratch serves
/// every draw of a canvas, one draw at a time; its size on the target is
/// `core::mem::size_of::<Scratch>()`: 1 208 bytes on 32-bit Arm (the benchmark's `static`
/// one, `llvm-nm -S`).
pub struct Scratch {
    pub(crate) clip: ClipScratch,
    pub(crate) recent: RecentVertices,
}

impl Scratch {
    /// An empty scratch (a `const`, so that it can be a `static`; all zeros, so that a
    /// `static` one is in `.bss`, with no initialiser in flash).
    pub const EMPTY: Scratch = Scratch {
        clip: ClipScratch::EMPTY,
        recent: RecentVertices::UNSET,
    };
}

impl Default for Scratch {
    fn default() -> Self {
        Self::EMPTY
    }
}

impl core::fmt::Debug for Scratch {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        // (Its contents are the last draw's leftovers: nothing a caller reads.)
        f.debug_struct("Scratch").finish_non_exhaustive()
    }
}
