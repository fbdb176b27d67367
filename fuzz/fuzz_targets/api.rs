//! The core's public API with any input: the fuzzer's bytes become a `phong_sim::api_stress`
//! case (frame settings, camera, lights, material, mesh, transform, model, tier, pixel
//! format, depth buffer), drawn twice. A clear error or the same picture twice, never a
//! panic (this crate builds with overflow checks on) and no write outside the target.
#![no_main]

use libfuzzer_sys::fuzz_target;
use phong_sim::api_stress::{check, Bytes, Case};

fuzz_target!(|data: &[u8]| {
    let case = Case::generate(&mut Bytes(data));
    if let Err(e) = check(&case) {
        panic!("{e}");
    }
});
