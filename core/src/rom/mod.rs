//! The ROM tables of Phong's chapter V: "all the operations requiring a multiplication or
//! division ... are performed by a lookup into read-only memory tables".
//!
//! Each file holds one table (or one family), computed at compile time, with its domain,
//! format, size, method and worst-case error in its docs and a test that sweeps its domain.

mod exact;
pub mod gamma;
pub mod pow;
pub mod recip;
pub mod reflect;
pub mod rsqrt;
pub mod sine;
