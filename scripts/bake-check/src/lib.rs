//! The baked torus knot in a `no_std` crate that depends on `phong` and nothing else, the way
//! a firmware crate uses `phong-sim bake`'s output: `include!` with no `use`, and `MESH` in a
//! `phong::Object`. `scripts/check-bake-thumbv6m.sh` builds it for Cortex-M0.
#![no_std]
#![forbid(unsafe_code)]
#![deny(missing_docs)]

/// The model, from `firmware/models/torus_knot.rs`.
pub mod model {
    include!("../../../firmware/models/torus_knot.rs");
}

/// A vertex cache sized from the baked array in a const context, as a board would declare it.
pub const VERTICES: usize = model::POSITIONS.len();

/// The baked mesh placed as an object (what a board hands to `Canvas::draw`).
pub fn object(material: &phong::Material) -> phong::Object<'_> {
    phong::Object {
        mesh: model::MESH,
        transform: phong::Transform::IDENTITY,
        material,
        two_sided: false,
    }
}
