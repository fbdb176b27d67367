//! Scene files: the contract's data model, the JSON and OBJ loaders, the built-in primitives.

pub mod model;
pub use model::*;

pub mod normals;
pub use normals::{face_normal, normalize_or_zero};

pub mod error;
pub use error::LoadError;

pub mod obj;
pub use obj::{
    load_obj, load_obj_with_lines, parse_obj, parse_obj_with_lines, ObjMesh, MAX_VERTICES,
};

pub mod primitives;
pub use primitives::{BoardCells, Primitive, PrimitiveError};

mod jval;

pub mod json;
pub use json::{load_scene, parse_scene};
