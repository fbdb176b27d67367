//! Cross-crate tests and benchmarks of phong live in `tests/` and `benches/`; this library
//! holds what the benchmarks compare the core with, so the criterion benches
//! (`benches/shading.rs`) and the report (`src/bin/bench-host.rs`, run by
//! `scripts/bench-host.sh`) time and measure the same code:
//!
//! 1. [`f32_phong`]: the core's Phong algorithm in `f32`, with std's or micromath's maths
//!    and gamma by `powf` or by the core's exact table.
//! 2. [`euc_phong`]: the same shading as a fragment shader in `euc` 0.5, an independent
//!    f32 rasterizer.
//! 3. [`variants`]: every renderer (the core's models, tiers and pixel formats, the f32
//!    rivals, the f64 reference) behind one `Runner` interface, and the benchmark scenes.
//! 4. [`measure`]: the interleaved timing loop and the error figures against the f64
//!    reference; [`report`] the markdown table; [`plot`] the Pareto plot.

pub mod euc_phong;
pub mod f32_phong;
pub mod measure;
pub mod plot;
pub mod report;
pub mod variants;
