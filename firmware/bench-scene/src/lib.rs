//! The benchmark scenes of `phong`'s Cortex-M benchmark, shared by the QEMU firmware
//! (`qemu-bench`) and the host checker (`host-check`), so that both run the very same code
//! and their picture checksums can be compared bit for bit.
//!
//! 1. **Meshes** ([`mesh`]): a 16 x 8 lat-long sphere, Phong's 12-sided cone and a
//!    two-triangle "patch", built by `const fn` integer code from [`phong::rom::sine`] into
//!    `static`s (so they sit in flash and cost no RAM on a 16 KB Cortex-M0).
//! 2. **Scenes** ([`scene`]): camera, light, material and frame size of each benchmark.
//! 3. **Cases** ([`case`]): one render of one scene with one shading model, tier and pixel
//!    format, timed by a caller-supplied [`Clock`] around `Frame::new` + `Canvas::new` +
//!    `draw`, then checksummed (FNV-1a of the framebuffer bytes).
//! 4. **The f32 competitor** ([`float`]): the same Phong formula in `f32` over the very spans
//!    the core drew, for the fixed-point/float ratio.

#![no_std]

pub mod case;
pub mod float;
pub mod mesh;
pub mod scene;

pub use case::{cases, run, Case, Clock, Format, Model, NoClock, Outcome, TierSel};

/// Bytes of the one framebuffer every case renders into: 48 x 48 Rgb888 = 96 x 24 Rgb888.
/// Sized for the micro:bit's 16 KB of RAM.
pub const FRAME_BYTES: usize = 6912;

/// 32-bit FNV-1a of `bytes`.
pub fn fnv1a(bytes: &[u8]) -> u32 {
    let mut h: u32 = 0x811c_9dc5;
    for &b in bytes {
        h ^= b as u32;
        h = h.wrapping_mul(0x0100_0193);
    }
    h
}
