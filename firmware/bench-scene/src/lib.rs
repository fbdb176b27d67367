//! The benchmark scenes of `phong`'s Cortex-M benchmark, shared by the QEMU firmware
//! (`qemu-bench`) and the host checker (`host-check`), so that both run the very same code
//! and their picture checksums can be compared bit for bit.
//!
//! 1. **Meshes** ([`mesh`]): a 16 x 8 lat-long sphere, Phong's 12-sided cone, a
//!    two-triangle "patch" and (feature `frame240`, which the `frame240` and `bands` images
//!    of `qemu-bench` turn on) a 48 x 24 torus, built by `const fn` integer code from
//!    [`phong::rom::sine`] into `static`s (so they sit in flash and cost no RAM on a 16 KB
//!    Cortex-M0).
//! 2. **Scenes** ([`scene`]): camera, light, material and frame size of each benchmark.
//! 3. **Cases** ([`case`]): one render of one scene with one shading model, tier and pixel
//!    format, timed by a caller-supplied [`Clock`] around `Frame::new` + `Canvas::new` +
//!    `draw` (and the depth buffer's clear in the 240 x 240 frames), then checksummed
//!    (FNV-1a of the framebuffer bytes); or drawn by the core's band loop, `phong::Bands`
//!    ([`Drawing::Bands`]), each band folded into the same checksum.
//! 4. **The f32 competitor** ([`float`]): the same Phong formula in `f32` over the very spans
//!    the core drew, for the fixed-point/float ratio.

#![no_std]

#[cfg(test)]
extern crate std;

pub mod case;
pub mod float;
pub mod mesh;
pub mod scene;

#[cfg(feature = "frame240")]
pub use case::{band_cases, frame240_cases, frame240_setup_cases, sphere_band_cases};
pub use case::{
    cases, run, BandVertices, Case, Clock, Drawing, Format, Model, NoClock, Outcome, TierSel,
};

/// Bytes of the one framebuffer every case renders into: the 96 x 6 span-benchmark patch
/// whole, or 12-line bands of the 48 x 48 frames, at the widest pixel format built in (3, 2
/// or 1 bytes). Small because the micro:bit has 16 KB of RAM and the core's draw call takes
/// up to 14 KB of stack.
pub const FRAME_BYTES: usize = 96 * 6 * FRAME_PIXEL_BYTES;

/// Bytes of the framebuffer of the 240 x 240 full-frame scenes (Rgb565, whole).
pub const FULL_FRAME_BYTES: usize = 240 * 240 * 2;
/// Values of their 16-bit depth buffer.
pub const FULL_DEPTH_LEN: usize = 240 * 240;
/// Entries of their vertex cache: the torus' 1 152 vertices (48 bytes each).
pub const FULL_VERTEX_LEN: usize = 1152;

/// Lines of a band of the banded 240 x 240 frames ([`case::band_cases`]): as many as fit
/// the micro:bit's 16 KB of RAM with the torus's row index and the core's draw call. Budget
/// (bytes; the `MEM` line of the `bands` image's log has the measured figures):
///
/// | what | bytes |
/// |---|---|
/// | colour band, Rgb565, 240 x K | 480 K = 4 800 |
/// | depth band, `u16`, 240 x K | 480 K = 4 800 |
/// | row index of the torus (1 152 vertices a byte each, 2 304 triangles two bits each, 288 blocks of 8 triangles two bytes each) | 2 304 |
/// | the plain loop's colour table (`phong::DiffuseTable`) | 812 |
/// | other statics (`.bss`, and the harness's stack mark in `.data`) | 20 |
/// | stack, deepest (`stack_peak`, the banded draw under the harness) | 3 404 |
/// | free | 240 |
/// | RAM | 16 384 |
///
/// K = 11 would need 960 bytes more than are free. (K was 6 until the draw's stack shrank
/// from 7 496 bytes; 7 until stage 49 took 1.4 KB off the deepest stack, most of it this
/// harness's own `main` frame; 9 until stage 53 packed the row index's lines into a byte.)
/// The sphere alone needs a row index of 226 bytes: [`SPHERE_BAND_ROWS`].
pub const BAND_ROWS: u16 = 10;
/// The band height of the RP2040 example (`rp2040-st7789`), also measured with the vertex
/// cache on the 4 MB machines.
pub const RP2040_BAND_ROWS: u16 = 24;
/// Bytes of one band's Rgb565 colour buffer.
pub const BAND_FRAME_BYTES: usize = 240 * BAND_ROWS as usize * 2;
/// Values of one band's depth buffer.
pub const BAND_DEPTH_LEN: usize = 240 * BAND_ROWS as usize;
/// Entries of the row index of the banded frames' largest mesh, the torus, in a 240-line
/// frame (2 304 bytes).
#[cfg(feature = "frame240")]
pub const BAND_INDEX_LEN: usize =
    phong::Bands::<phong::Rgb565Be>::row_index_len_for(240, mesh::TORUS_VERTS, mesh::TORUS_TRIS);

/// Lines of a band of `sphere240` drawn on its own on the micro:bit (`qemu-bench`'s
/// `bands-sphere` image): its row index is 226 bytes, not the torus's 2 304, and two more
/// lines of colour and depth (1 920 bytes) fit in the RAM that frees, as they would for an
/// application that draws this mesh. (The `bands` image draws both scenes in
/// [`BAND_ROWS`].)
pub const SPHERE_BAND_ROWS: u16 = 12;
/// Bytes of one such band's Rgb565 colour buffer.
pub const SPHERE_BAND_FRAME_BYTES: usize = 240 * SPHERE_BAND_ROWS as usize * 2;
/// Values of one such band's depth buffer.
pub const SPHERE_BAND_DEPTH_LEN: usize = 240 * SPHERE_BAND_ROWS as usize;
/// Entries of the sphere's row index in a 240-line frame (226 bytes).
#[cfg(feature = "frame240")]
pub const SPHERE_BAND_INDEX_LEN: usize =
    phong::Bands::<phong::Rgb565Be>::row_index_len_for(240, mesh::SPHERE_VERTS, mesh::SPHERE_TRIS);

const FRAME_PIXEL_BYTES: usize = if cfg!(feature = "rgb888") {
    3
} else if cfg!(feature = "rgb565") {
    2
} else {
    1
};

/// 32-bit FNV-1a of `bytes`.
pub fn fnv1a(bytes: &[u8]) -> u32 {
    let mut h: u32 = 0x811c_9dc5;
    for &b in bytes {
        h ^= b as u32;
        h = h.wrapping_mul(0x0100_0193);
    }
    h
}
