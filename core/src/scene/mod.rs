//! What the caller describes: meshes, transforms, the camera, lights and materials.
//!
//! Everything is a plain struct with public fields, in the formats of [`crate::fixed_point`];
//! nothing here allocates or holds more than borrowed slices.

mod camera;
mod light;
mod material;
mod mesh;
mod transform;

pub use camera::{Camera, Projection};
pub use light::Light;
pub use material::{
    Material, Reflectance, LUCKIESH_BLUE, LUCKIESH_GREEN, LUCKIESH_ORANGE, LUCKIESH_RED,
    LUCKIESH_RED_PURPLE, LUCKIESH_VIOLET, LUCKIESH_WHITE, LUCKIESH_YELLOW, LUCKIESH_YELLOW_GREEN,
};
pub use mesh::{Mesh, Object};
pub use transform::Transform;
