//! The public-API stress run in the suite: a fixed-seed subset of `phong-sim stress-api`
//! (tests build with overflow checks on, so an overflow anywhere in the core fails a case).

use phong_sim::api_stress::{self, Outcome};

/// Cases the suite runs; the long runs are `phong-sim stress-api --cases N` (see README).
const CASES: u64 = 20_000;

#[test]
fn fixed_seed_api_cases() {
    let mut failures = Vec::new();
    let mut pictures = 0;
    for seed in 0..CASES {
        match api_stress::run(seed) {
            Ok(Outcome::Picture { stats, .. }) => pictures += (stats.pixels > 0) as u32,
            Ok(_) => {}
            Err(e) => failures.push(format!("seed {seed}: {e}")),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // The generator must reach the shaders, not only the argument checks.
    assert!(
        pictures > CASES as u32 / 20,
        "only {pictures} cases drew a pixel"
    );
}

/// Seeds of the long runs that once failed, with what they found.
#[test]
fn api_regressions() {
    // A light straight toward the orthographic eye: its rotated `L.V` came out one bit above
    // 1.0 and broke the bound `R.V` is formed under (now clamped in `Lighting::new`).
    api_stress::run(75028).unwrap();
    // A vertex normal with a component one rounding past -1.0: the plain loop's proof took
    // its Q.14 truncation, -(2^14 + 1), as out of range (a debug assertion; now a checked
    // unit vector, `shade::lighting::unit_q14`).
    api_stress::run(277217).unwrap();
}
