//! The ROM tables of Phong's chapter V: "all the operations requiring a multiplication or
//! division ... are performed by a lookup into read-only memory tables".
//!
//! Each file holds one table (or one family), computed at compile time, with its domain,
//! format, size, method and worst-case error in its docs and a test that sweeps its domain.
//!
//! Every table is built by a `const fn` from integer arithmetic (`exact`: shift-and-add
//! log2/exp2, Machin's pi, an integer Taylor sine, `isqrt`), so nothing is pasted and no float
//! reaches the target. The tables, their flash bytes and their measured worst error
//! (`phong-sim tables` prints the same, measured at run time):
//!
//! | file | table | bytes | worst error |
//! |---|---|---|---|
//! | [`rsqrt`] | 128 packed base + slope words, and the fast path's 256 re-cut pairs | 2560 | 1.34 LSB Q2.30; fast 0.74 LSB Q2.14 |
//! | [`pow`] | `LOG2` 513 + `EXP2` 129 `u32` nodes | 2568 | 0.0042 8-bit LSB for n <= 256 |
//! | [`recip`] | 257 `u8` seeds, 2 Newton steps | 257 | 2^-31.15 relative |
//! | [`sine`] | 65 `u32`, quarter wave, Taylor | 260 | 0.99 LSB Q2.30 |
//! | [`reflect`] | none: three products | 0 | 2 LSB Q2.30; fast 1.1 LSB Q1.15 |
//! | [`gamma`] | `LOG1P` 32 `u64` for set-up | 256 | exact (see [`gamma`]) |
//!
//! Total [`ROM_BYTES`] = 5901 bytes of flash, well under the 8 KB budget. Per instance, not in
//! the total: a [`gamma::Compensation`] is 2052 bytes and a [`pow::PowTable`] 272 bytes (RAM
//! when built at run time, flash when built into a `static`).

mod exact;
pub mod gamma;
pub mod pow;
pub mod recip;
pub mod reflect;
pub mod rsqrt;
pub mod sine;

/// Bytes of flash taken by all the static ROM tables of this module.
pub const ROM_BYTES: usize = rsqrt::ROM_BYTES
    + pow::ROM_BYTES
    + recip::ROM_BYTES
    + sine::ROM_BYTES
    + reflect::ROM_BYTES
    + gamma::ROM_BYTES;

const _: () = assert!(ROM_BYTES == 5901 && ROM_BYTES < 8 * 1024);
