//! # phong
//!
//! Bui Tuong Phong's 1973 illumination model (*Illumination for Computer Generated Images*,
//! University of Utah) in integer fixed point, `no_std`, no allocation, no `unsafe`, no
//! floating point at run time: for microcontroller display boards with no FPU.
//!
//! ## The data flow
//!
//! 1. **Scene** ([`Mesh`], [`Object`]): caller-owned slices of object-space positions (Q8.24), vertex
//!    normals (Q2.30) and triangles, a [`Transform`] per object (angles through a sine table), a
//!    [`Camera`], [`Light`]s and [`Material`]s. Vertex normals can be made in the core
//!    ([`vertex_normals`]: average, area-weighted, or the thesis' eq. 4.3).
//! 2. **Per-frame constants** ([`Frame`]): the view basis, the lights rotated into view
//!    space, the projection, once per frame (chapter V); the compensation tables
//!    ([`rom::gamma::Compensation`]) once per gamma; the material's power table once per
//!    material.
//! 3. **Per vertex**: object to view space, normals by the inverse transpose (cofactors, no
//!    division) and renormalised; projected to a 1/256-pixel grid. With a vertex cache
//!    ([`Canvas::with_vertex_cache`], 48 bytes a [`ViewVertex`]) once per mesh vertex per
//!    draw; without one, per triangle corner (same pictures, no RAM).
//! 4. **Per triangle**: clipped in view space (near plane; a guard band that keeps every
//!    coordinate inside the range where the set-up is proven not to overflow), back faces
//!    culled, off-screen triangles skipped before any per-pixel work, plane equations set
//!    up with 24 extra fraction bits.
//! 5. **Scan conversion** (`raster`): exact integer edge walking with the top-left
//!    rule, so triangles sharing an edge cover each pixel on it exactly once.
//! 6. **Spans**: optional 16-bit depth test, then the shading model's span loop, chosen per
//!    draw and monomorphised ([`Shading`], tier [`Exact`] or [`Fast`]): the normal's dot
//!    products stepped linearly and `N.N` by forward differences, renormalised per pixel with
//!    the reciprocal-square-root ROM table, `R.V` from the light-frame identity
//!    `R.V = 2 (N.L)(N.V) - L.V` (section IV.3), `cos^n s` from the power table.
//! 7. **Pixels**: each channel clamped and passed through the compensation table (exact:
//!    `round(c^(1/gamma) M)` for every internal intensity), packed as Rgb565 (either byte
//!    order), Rgb888 or Gray8, and written a span at a time into the crate's [`Framebuffer`]
//!    (direct row writes) or any `embedded-graphics` `DrawTarget` ([`DisplayTarget`], one
//!    `fill_contiguous` per span).
//! 8. **Bands** ([`Bands`]): a frame can be drawn a band of lines at a time into a band-sized
//!    colour and depth buffer, each finished band handed to the caller (for the panel) while
//!    the next is drawn. Steps 3-7 run per band on the band's lines only; triangles outside a
//!    band cost a bounds test on cached screen coordinates ([`Canvas::with_vertex_cache`], or
//!    the two-bytes-a-vertex [`Bands::with_row_index`]), and the bands put together are the
//!    whole-frame picture, bit for bit.
//! 9. **Per piece, the cheapest loop that gives the same pixels** ([`Canvas::loop_choice`],
//!    on by default): a piece proven to have one display code everywhere (a Phong triangle
//!    every light misses, a Gouraud triangle with three equal vertex shades) skips steps 4's
//!    shading set-up and 6's span set-up and shading, and is filled through
//!    [`SpanTarget::fill_solid`]; [`Stats::solid`] counts them. A Phong piece under one light
//!    (orthographic, either tier) whose specular term is proven to be exactly 0 at every pixel
//!    runs step 6's plain loop, without the term; [`Stats::plain`] counts them. The pictures
//!    are the same with the choice on and off. Given a [`DiffuseTable`]
//!    ([`Canvas::with_diffuse_table`], 812 bytes for Rgb565), the fast tier's plain loop reads each
//!    pixel's colour from it by the pixel's diffuse cosine (the colour is a step function of
//!    that one number there), instead of shading and encoding three channels: the same
//!    pixels again; so does the full loop at each pixel whose specular term is 0.
//! 10. **Working memory off the stack** ([`Scratch`], [`Canvas::with_scratch`]): steps 3-4's
//!    recent vertices, the clipper's polygons and a one-light perspective shader's steppers in
//!    the caller's RAM (1 416 bytes on 32-bit Arm), the clipped pieces drawn by the front end
//!    itself: a draw's stack is then at most about 3 KB on Cortex-M0 whether it clips or not
//!    (3 056 bytes to a perspective near plane, with one light built; without: about 3 KB,
//!    and 4-5 KB for a draw that clips). The same pictures. Where the draws work is the
//!    canvas's type ([`Workspace`]: [`OnStack`] or [`InScratch`]), so a draw links one front
//!    end, and its caller holds one.
//!
//! ## From a mesh to pixels on a panel
//!
//! A whole program (it is `examples/readme.rs`, and the README's example):
//!
//! 1. The mesh ([`Mesh`]: positions [`Point`] in Q8.24, vertex normals [`UnitVec`] in Q2.30,
//!    `u16` triangles), the [`Material`] and the [`Compensation`] tables are `static`s: in
//!    flash, built at compile time (`phong-sim bake` writes a mesh from an OBJ file).
//! 2. [`Frame::new`] works out the per-frame constants from the camera and the lights, once
//!    a frame.
//! 3. [`Bands`] draws the frame 24 lines at a time into 23 KB of band buffers (colour and
//!    depth) and hands each band to the closure, which sends it to the panel; or
//!    [`Canvas`] draws into a whole-frame [`Framebuffer`], or straight into any
//!    `embedded-graphics` `DrawTarget` through [`DisplayTarget`].
//! 4. Every error implements `core::error::Error`, so `?` works in a `main` that returns
//!    `Result<(), Box<dyn core::error::Error>>`; a display's own error comes back from the draw
//!    ([`DrawError::Target`]).
//!
#![doc = concat!("```rust\n", include_str!("../examples/readme.rs"), "```\n")]
//!
//! ## What it costs
//!
//! Measured by `firmware/bench.sh` (one run; the README has the figures of the latest):
//! instructions (not cycles) counted by QEMU
//! (`-icount shift=0`), release, fat LTO, opt-level "s"; M0 is Cortex-M0
//! (`thumbv6m-none-eabi`), M4F Cortex-M4F (`thumbv7em-none-eabihf`); one light, Rgb565 into a
//! [`Framebuffer`], fast tier unless named. Each type's docs give its own figures; [`Shading`]
//! has the span loops of every model, tier and format.
//!
//! | what | M0 | M4F |
//! |---|---|---|
//! | span loop, Phong fast, per pixel | 193.00 | 138.56 |
//! | span loop, Phong exact, per pixel | 762.22 | 398.71 |
//! | span loop, Gouraud, per pixel | 73.45 | 53.81 |
//! | span loop, faceted, per pixel | 5.03 | 2.99 |
//! | per span, Phong / Gouraud | 625 / 384 | 348 / 218 |
//! | per drawn triangle beyond transform and cull, Phong / Gouraud (without a cache) | 6152 / 7246 | 2689 / 3229 |
//! | per triangle culled off screen, without / with a vertex cache | 1607 / 93 | 767 / 75 |
//! | per vertex into the vertex cache | 1602 | 539 |
//! | [`Frame::new`] | 7836 | 2495 |
//! | [`Material::new`] at run time (nothing as a `static`) | 210797 | 90140 |
//! | 240 x 240 sphere (33659 px, 112 triangles drawn: 28 one colour, 53 in the plain loop), depth on, a [`DiffuseTable`], a frame | 7275960 | 5046960 |
//! | the same frame in [`Bands`] of 24 lines, with a vertex cache | 8567080 | 5763880 |
//! | the same frame in [`Bands`] of 10 lines with a row index, micro:bit (16 KB of RAM) | 11429438 | - |
//! | the same in 12 lines, the most the micro:bit holds beside this mesh's own row index | 10804563 | - |
//! | core draw code, flash (RP2040 example less the same without its draw; its [`Variants`]: Phong, one light, orthographic, no clipper, no plain loop without a table, no row index) | 24528 bytes | 21652 bytes |
//! | the same with every loop built (a draw with a run-time [`Shading`]) | 79296 bytes | 81672 bytes |
//! | core ROM tables in the benchmark image (`rsqrt`, `pow`, `recip`, `sine`) | 3597 bytes | 3597 bytes |
//! | stack peak of the benchmark image (harness and draw; its deepest case a perspective draw that clips) | 6224 bytes | 5788 bytes |
//! | one Phong fast draw's stack, with its frame and canvas (the deepest of the image's cases that do not clip) | 2964 bytes | 2844 bytes |
//! | the same, the 240 x 240 frames with depth / the micro:bit's bands | 3004 / 3068 bytes | 2844 bytes / - |
//! | one exact / Gouraud / faceted draw's stack | 3040 / 2968 / 2992 bytes | 2884 / 2808 / 2808 bytes |
//! | a draw that clips, any model: to the guard band (orthographic) / to the near plane (perspective) | 4044 / 4936 bytes | 3864 / 4564 bytes |
//!
//! RAM is the caller's: the target's pixels, 2 bytes a pixel of [`DepthBuffer`], 48 bytes a
//! vertex of [`ViewVertex`] cache, 812 bytes for an Rgb565 [`DiffuseTable`], 2052 bytes per
//! [`Compensation`] table built at run time
//! (in flash as a `static`).
//!
//! ## Choices and their reasons
//!
//! - Generic only at the span: steps 3-5 are one non-generic front end for every model,
//!   tier and pixel format, handing each triangle and span to the draw's monomorphised
//!   shader through one dynamic call (`render.rs`, `BackEnd`): one copy of the set-up in
//!   flash instead of one per shader variant (the Cortex-M0 benchmark image went from 182 KB
//!   to 107 KB of `.text` over the redesign, `firmware/README.md`).
//! - What a draw links is chosen where it is called: its third argument is a [`Shading`]
//!   (every loop, the model at run time) or a [`Variants`] type whose [`Built`] constant
//!   names what the application draws, so the monomorphised loops it never meets are not in
//!   its flash, and an input that would need one is refused ([`DrawError::NotBuilt`]).
//! - A span's start values are walked, not evaluated: every plane of a triangle follows the
//!   span starts down its left edge by one or two 64-bit adds (`raster::plane::Walk`), exact
//!   because the arithmetic is modulo 2^64 and the true value at a covered pixel fits. The
//!   fast tier goes further: its normal lies on a Q.30 lattice (`raster::starts`), so that
//!   `N.N` and its first difference, `N.L` and `N.V` are integer polynomials of the pixel,
//!   carried down the edge by adds too (no product a span on ARMv6-M), within `(W + H) / 2`
//!   Q.30 LSB of the planes.
//! - Set-up products from 32 x 32 -> 64-bit pieces on the magnitudes (`math::mul_wide`): a
//!   128-bit product or division is a long library call on Cortex-M, and ARMv6-M has no
//!   32 x 32 -> 64 multiply at all (there each piece is four 16-bit `muls`, inline), nor a
//!   divide: the triangle's one reciprocal is a 64-bit long division (`Basis::new`).
//! - Normals and cosines in Q2.30 and dot products in 64 bits: length errors are multiplied
//!   by the exponent (`docs/numerics`: `e = 256` needs relative errors below 2^-19).
//! - Deferred normalisation: `N.L` and `N.V` are scaled by `1/|N|` instead of forming the unit
//!   normal, which saves the products and a rounding.
//! - The fast tier keeps every per-pixel product inside 32 bits for Cortex-M0's single-cycle
//!   `muls`; a 32x32->64 product is a library call there.

#![no_std]
#![forbid(unsafe_code)]
#![deny(clippy::float_arithmetic)]
#![warn(missing_docs)]

mod bands;
mod depth;
mod error;
mod fixed_point;
mod frame;
mod math;
mod normals;
mod pixels;
mod raster;
mod render;
pub mod rom;
mod scene;
mod scratch;
mod shade;
mod stats;
pub mod trace;
mod variants;
mod vertex;

pub use bands::{Band, Bands, BandsError};
pub use depth::DepthBuffer;
pub use fixed_point::{
    Angle, Coord, Depth, Gamma, ObjCoord, Point, Ratio, ScreenCoord, Unit, UnitVec, WorldPoint,
    RATIO_ONE, SCREEN_LIMIT, SUBPIXEL_BITS, UNIT_ONE,
};
pub use frame::{Frame, FrameSettings, SetupError, MAX_LIGHTS};
pub use normals::{vertex_normals, NormalMethod, NormalsError};
pub use pixels::{
    BufferTooSmall, ColorFormat, DisplayTarget, Framebuffer, Gray8, PixelFormat, Rgb565Be,
    Rgb565Le, Rgb888, SpanTarget,
};
pub use render::{Canvas, DrawError, Exact, Fast, Tier};
pub use rom::gamma::Compensation;
pub use scene::{
    Camera, Light, Material, Mesh, Object, Projection, Reflectance, Transform, LUCKIESH_BLUE,
    LUCKIESH_GREEN, LUCKIESH_ORANGE, LUCKIESH_RED, LUCKIESH_RED_PURPLE, LUCKIESH_VIOLET,
    LUCKIESH_WHITE, LUCKIESH_YELLOW, LUCKIESH_YELLOW_GREEN,
};
pub use scratch::{InScratch, OnStack, Scratch, Workspace};
pub use shade::{Compensations, DiffuseTable, Shading};
pub use stats::Stats;
pub use variants::{only, Built, Unbuilt, Variants};
pub use vertex::ViewVertex;

/// The names a drawing program uses, for `use phong::prelude::*;` next to
/// `use embedded_graphics::prelude::*;`: no name here is also in embedded-graphics' prelude.
/// Left out for that reason, and named by path instead: [`crate::Point`] (an object-space
/// point), [`crate::Angle`] (a binary angle) and [`crate::Transform`] (an object's placement).
///
/// Re-exports only: it costs nothing in flash or RAM.
///
/// ```
/// use embedded_graphics::prelude::*;
/// use phong::prelude::*;
///
/// let material = Material::polished_metal(); // phong's
/// let centre = Point::new(120, 120); // embedded-graphics' `Point`
/// let turn = phong::Transform {
///     rotate: [phong::Angle::ZERO, phong::Angle::from_degrees(30), phong::Angle::ZERO],
///     ..phong::Transform::IDENTITY
/// };
/// # let _ = (material, centre, turn);
/// ```
pub mod prelude {
    pub use crate::{
        vertex_normals, Band, Bands, BandsError, Built, Camera, Canvas, Compensation,
        Compensations, Coord, DepthBuffer, DisplayTarget, DrawError, Exact, Fast, Frame,
        FrameSettings, Framebuffer, Gamma, Gray8, InScratch, Light, Material, Mesh, NormalMethod,
        ObjCoord, Object, OnStack, PixelFormat, Projection, Ratio, Reflectance, Rgb565Be, Rgb565Le,
        Rgb888, Scratch, SetupError, Shading, SpanTarget, Stats, Tier, Unit, UnitVec, Variants,
        ViewVertex, Workspace,
    };
}
