//! The draw's working memory in the caller's RAM instead of on the stack ([`Scratch`]).

use crate::raster::clip::ClipScratch;
use crate::shade::PerspSteps;
use crate::vertex::RecentVertices;

/// Working memory for the draws of a canvas ([`crate::Canvas::with_scratch`],
/// [`crate::Bands::with_scratch`]), in the caller's RAM (a `static` on a board) instead of
/// on the stack: the vertices the last triangles transformed (the front end's largest
/// local, 272 bytes on a 32-bit target), the clipper's polygons (936 bytes), and a
/// one-light perspective Phong shader's steppers (208 bytes: the position planes and
/// their products, which otherwise sit in the shader under the whole draw).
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
/// `core::mem::size_of::<Scratch>()`: 1 416 bytes on 32-bit Arm (the benchmark's `static`
/// one, `llvm-nm -S`).
pub struct Scratch {
    pub(crate) front: FrontScratch,
    /// A one-light perspective Phong shader's steppers (`PhongExact`'s `Camera`): with
    /// them here, its frame, under the whole draw, is no larger than an orthographic one's.
    pub(crate) persp: PerspSteps<1>,
}

/// The front end's part of a [`Scratch`].
pub(crate) struct FrontScratch {
    pub(crate) clip: ClipScratch,
    pub(crate) recent: RecentVertices,
}

impl Scratch {
    /// An empty scratch (a `const`, so that it can be a `static`; all zeros, so that a
    /// `static` one is in `.bss`, with no initialiser in flash).
    pub const EMPTY: Scratch = Scratch {
        front: FrontScratch {
            clip: ClipScratch::EMPTY,
            recent: RecentVertices::UNSET,
        },
        persp: PerspSteps::EMPTY,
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

/// Where a canvas's draws keep their working memory: on the stack ([`OnStack`], a canvas's
/// and a [`crate::Bands`]'s default) or in a [`Scratch`] ([`InScratch`], made by
/// [`crate::Canvas::with_scratch`] and [`crate::Bands::with_scratch`]).
///
/// A type, not a run-time option, so that a draw links, and reserves stack for, one front
/// end: with the choice made at run time (stage 110), every draw's caller held both, 24 bytes
/// more stack under each draw on Cortex-M0 (`firmware/bench.sh`, `BENCH ... stack`, before
/// and after the choice moved into the type). Sealed: these two are the only ones.
pub trait Workspace<'a>: slot::Slot<'a> {}

/// A canvas's draws keep their working memory on the stack: on Cortex-M0, 1 096 bytes more
/// stack than [`InScratch`] for a draw clipped to the guard band, 148 more for one that does
/// not clip (`firmware/bench.sh`, `BENCH ... stack`: `clip_ortho` against
/// `clip_ortho_scratch`, `phong_fast` against `scratch`).
#[derive(Clone, Copy, Debug, Default)]
pub struct OnStack;

/// A canvas's draws keep their working memory in the caller's [`Scratch`].
#[derive(Debug)]
pub struct InScratch<'a>(Option<&'a mut Scratch>);

impl<'a> Workspace<'a> for OnStack {}
impl<'a> Workspace<'a> for InScratch<'a> {}

impl<'a> InScratch<'a> {
    pub(crate) fn new(scratch: &'a mut Scratch) -> Self {
        InScratch(Some(scratch))
    }
}

/// The sealed part of [`Workspace`]: what a draw does with it.
pub(crate) mod slot {
    use super::{InScratch, OnStack, Scratch, Workspace};

    pub trait Slot<'a> {
        /// Whether a draw works in a scratch (a constant, so that the front end a draw does
        /// not use is not linked).
        const SCRATCH: bool;
        /// The same workspace borrowed for a shorter time (a band's canvas).
        type Reborrow<'b>: Workspace<'b>
        where
            Self: 'b;
        /// The scratch, taken out for one draw (`None` on the stack); [`Slot::put`] puts it
        /// back.
        fn take(&mut self) -> Option<&'a mut Scratch>;
        fn put(&mut self, scratch: Option<&'a mut Scratch>);
        fn reborrow(&mut self) -> Self::Reborrow<'_>;
    }

    impl<'a> Slot<'a> for OnStack {
        const SCRATCH: bool = false;
        type Reborrow<'b>
            = OnStack
        where
            Self: 'b;
        fn take(&mut self) -> Option<&'a mut Scratch> {
            None
        }
        fn put(&mut self, _: Option<&'a mut Scratch>) {}
        fn reborrow(&mut self) -> OnStack {
            OnStack
        }
    }

    impl<'a> Slot<'a> for InScratch<'a> {
        const SCRATCH: bool = true;
        type Reborrow<'b>
            = InScratch<'b>
        where
            Self: 'b;
        fn take(&mut self) -> Option<&'a mut Scratch> {
            self.0.take()
        }
        fn put(&mut self, scratch: Option<&'a mut Scratch>) {
            self.0 = scratch;
        }
        fn reborrow(&mut self) -> InScratch<'_> {
            InScratch(self.0.as_deref_mut())
        }
    }
}
