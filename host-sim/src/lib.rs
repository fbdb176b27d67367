//! phong-sim: the host simulator of the `phong` core.

pub mod scene;
