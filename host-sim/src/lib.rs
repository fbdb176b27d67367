//! phong-sim: the host simulator of the `phong` core.
//!
//! - [`scene`]: the scene contract's data model, the JSON and OBJ loaders, the primitives.
//! - [`convert`]: the scene in the core's fixed-point formats.
//! - [`core_render`]: the core run on a scene, with its trace.
//! - [`reference`]: the f64 reference renderer, the ground truth.
//! - [`bake`]: an OBJ model as Rust source for flash (`phong-sim bake`).

pub mod api_stress;
pub mod bake;
pub mod budgets;
pub mod builtin;
pub mod check;
pub mod convert;
pub mod core_render;
pub mod figures;
pub mod png_out;
pub mod reference;
pub mod scene;
pub mod stress;
pub mod tables;
