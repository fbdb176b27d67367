//! Stress tests of numerical stability (tests run with overflow checks on): a short fixed-seed
//! run of `phong-sim stress` in both tiers, the seeds that once failed, and a property test
//! of extreme geometry through the core's own API.

use phong::*;
use phong_sim::core_render::TierChoice;
use phong_sim::stress;
use proptest::prelude::*;

/// Cases each tier runs in the suite (the long runs are `phong-sim stress --cases N`).
const CASES: u64 = 1500;

#[test]
fn fixed_seed_stress_run_exact() {
    let failures: Vec<String> = (0..CASES)
        .filter_map(|k| stress::run(k, TierChoice::Exact).err())
        .collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn fixed_seed_stress_run_fast() {
    let failures: Vec<String> = (0..CASES)
        .filter_map(|k| stress::run(k, TierChoice::Fast).err())
        .collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Every seed that broke an invariant once, with what it found.
#[test]
fn regressions() {
    // Needle triangles one sub-pixel wide whose normals swing across them: the plane
    // gradients saturated in 64 bits and the shade was off by up to 25 codes (now 128 bits).
    for seed in [12510, 14400, 18250] {
        stress::run(seed, TierChoice::Exact).unwrap();
    }
    // Ambient 0 and grazing light, fast tier: the shade accumulated in Q.14 lost up to 4
    // codes near black at gamma 2.2 (now Q.30 with 16-bit products).
    for seed in [1889, 10999, 13359] {
        stress::run(seed, TierChoice::Fast).unwrap();
    }
    // Fresnel with W = 0 still has a specular term: its budget follows its exponent.
    stress::run(4284, TierChoice::Fast).unwrap();
}

mod common;
use common::Strict;

fn coord() -> impl Strategy<Value = f64> {
    prop_oneof![
        -127.0f64..127.0,
        Just(127.99),
        Just(-128.0),
        -1e-6f64..1e-6,
        Just(0.0),
    ]
}

/// `cases` cases from a fixed seed, unless `PROPTEST_RNG_SEED` names another (and
/// `PROPTEST_CASES` overrides the count): the suite draws the same cases every run.
fn fixed_seed(cases: u32) -> ProptestConfig {
    let seed = std::env::var("PROPTEST_RNG_SEED")
        .ok()
        .and_then(|s| s.parse().ok());
    ProptestConfig {
        rng_seed: proptest::test_runner::RngSeed::Fixed(seed.unwrap_or(0x5eed_0011)),
        ..ProptestConfig::with_cases(cases)
    }
}

proptest! {
    #![proptest_config(fixed_seed(300))]

    /// Any triangle at any scale, in front of, across or behind the camera, with any normals
    /// (zero, opposite, huge): no panic, no overflow, no write outside the target, and the
    /// same picture twice.
    #[test]
    fn extreme_geometry_is_safe(
        pts in proptest::collection::vec((coord(), coord(), coord()), 3..12),
        nrm in proptest::collection::vec((-2.0f64..2.0, -2.0f64..2.0, -2.0f64..2.0), 12),
        scale in prop_oneof![Just(1.0 / 65536.0), Just(1.0), Just(255.0), Just(32767.0)],
        persp in any::<bool>(),
        model in 0usize..4,
        fast in any::<bool>(),
        size in 1u16..80,
    ) {
        let (a, b) = extreme_case(&pts, &nrm, scale, persp, model, fast, size);
        prop_assert_eq!(a, b);
    }
}

/// Issue 11: the case `extreme_geometry_is_safe` shrank to when `2 (N.L)(N.V)` overflowed
/// under a perspective camera (also in `stress.proptest-regressions`).
#[test]
fn extreme_geometry_regression_perspective_nv() {
    let z = (0.0, 0.0, 0.0);
    let pts = [
        (-128.0, -128.0, 0.0),
        z,
        z,
        z,
        z,
        z,
        z,
        (113.60011045448313, 127.99, -128.0),
    ];
    let mut nrm = [z; 12];
    nrm[7] = (-0.7035594714811372, 0.0, 0.0);
    let (a, b) = extreme_case(&pts, &nrm, 255.0, true, 3, false, 31);
    assert_eq!(a, b);
}

/// One case of `extreme_geometry_is_safe`: the pixels written and the stats of two draws.
fn extreme_case(
    pts: &[(f64, f64, f64)],
    nrm: &[(f64, f64, f64)],
    scale: f64,
    persp: bool,
    model: usize,
    fast: bool,
    size: u16,
) -> ((u32, Stats), (u32, Stats)) {
    {
        let positions: Vec<Point> = pts
            .iter()
            .map(|&(x, y, z)| {
                [
                    ObjCoord::from_num(x),
                    ObjCoord::from_num(y),
                    ObjCoord::from_num(z),
                ]
            })
            .collect();
        let normals: Vec<UnitVec> = nrm
            .iter()
            .take(positions.len())
            .map(|&(x, y, z)| [Unit::from_num(x), Unit::from_num(y), Unit::from_num(z)])
            .collect();
        let n = positions.len() as u16;
        let triangles: Vec<[u16; 3]> = (0..n - 2)
            .map(|i| [0, i + 1, i + 2])
            .chain([[2, 1, 0]])
            .collect();
        let projection = if persp {
            Projection::Perspective {
                fov_y: Angle::from_degrees(60),
                near: Coord::from_num(0.01),
            }
        } else {
            Projection::Orthographic {
                view_height: Coord::from_num(3),
            }
        };
        let lights = [
            Light::default(),
            Light {
                direction: [Coord::from_num(-1), Coord::ONE, Coord::ZERO],
                intensity: Ratio::from_num(3),
            },
        ];
        let frame = Frame::new(&FrameSettings {
            width: size,
            height: size,
            camera: Camera {
                eye: [Coord::ZERO, Coord::ZERO, Coord::from_num(2)],
                target: [Coord::ZERO; 3],
                up: [Coord::ZERO, Coord::ONE, Coord::ZERO],
                projection,
            },
            lights: &lights,
            ambient: Ratio::lit("0.1"),
            depth_range: [Coord::ZERO, Coord::from_num(100)],
        })
        .unwrap();
        let material = Material::new(
            [Ratio::lit("0.8"); 3],
            Ratio::ONE,
            1024,
            Reflectance::Fresnel,
        );
        let object = Object {
            mesh: Mesh {
                positions: &positions,
                normals: &normals,
                triangles: &triangles,
            },
            transform: Transform {
                scale: [Coord::from_num(scale); 3],
                ..Transform::IDENTITY
            },
            material: &material,
            two_sided: true,
        };
        let shading = [
            Shading::Faceted,
            Shading::Warnock,
            Shading::Gouraud,
            Shading::Phong,
        ][model];
        let c5 = Compensation::new(Gamma::from_num(2.2), 31);
        let c6 = Compensation::new(Gamma::from_num(2.2), 63);
        let run = || {
            let mut z = vec![0u16; size as usize * size as usize];
            let depth = DepthBuffer::new(&mut z, size, size).unwrap();
            let mut canvas = Canvas::new(
                Strict::new(size, size),
                Compensations::rgb565(&c5, &c6),
                Some(depth),
            )
            .unwrap();
            if fast {
                canvas.draw::<Fast>(&frame, &object, shading).unwrap()
            } else {
                canvas.draw::<Exact>(&frame, &object, shading).unwrap()
            }
            (canvas.target.written, canvas.stats)
        };
        (run(), run())
    }
}
