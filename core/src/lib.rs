//! phong: Bui Tuong Phong's 1973 illumination model in integer fixed point.
#![no_std]
#![forbid(unsafe_code)]
#![deny(clippy::float_arithmetic)]

pub mod format;
pub mod rom;
pub mod trace;
