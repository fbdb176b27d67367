//! Cross-crate tests and benchmarks of phong live in `tests/` and `benches/`.
