//! Scene files: the contract's data model, the JSON and OBJ loaders, the built-in primitives.

pub mod model;
pub use model::*;
