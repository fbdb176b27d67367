//! Stress cases that hunt for numerical instability: degenerate geometry, extreme normals
//! and lighting, cameras crossing the geometry. Each case asserts no panic, a deterministic
//! result, no write outside the target, and, where the case is well conditioned, a picture
//! within the error budget against the f64 reference.
//!
//! `phong-sim stress --cases N` runs many; the test suite runs a short fixed-seed list.
#![allow(
    clippy::float_arithmetic,
    reason = "random scene generation on the host"
)]

use crate::builtin;
use crate::check;
use crate::convert::CoreScene;
use crate::core_render::{self, TierChoice};
use crate::reference;
use crate::scene::{
    Corner, Light, Material, Mesh, NormalMethod, PixelFormat, Projection, Reflectance, Scene,
    Shading, Transform,
};

/// A small deterministic generator (SplitMix64): the same seed gives the same case anywhere.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }
    /// Uniform in 0..n.
    pub fn below(&mut self, n: u64) -> u64 {
        self.next_u64() % n.max(1)
    }
    /// One of `items`.
    pub fn pick<T: Copy>(&mut self, items: &[T]) -> T {
        items[self.below(items.len() as u64) as usize]
    }
    fn unit(&mut self) -> [f64; 3] {
        loop {
            let v = [
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
            ];
            let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            if n > 0.1 && n <= 1.0 {
                return v.map(|c| c / n);
            }
        }
    }
}

/// What kind of trouble a case looks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// Zero-area, needle, coincident, one-pixel and huge triangles.
    Degenerate,
    /// Vertices at and beyond the coordinate range, far off screen, huge and tiny scales.
    Range,
    /// Perspective triangles crossing the near plane and the eye plane.
    NearPlane,
    /// Opposite, zero-length, non-unit normals, normals 179 degrees apart.
    Normals,
    /// Grazing light, light at the eye and behind, exponents 1 and 1024, W 0 and 1, lights
    /// summing past 1, ambient 0 and large.
    Lighting,
}

/// All kinds, in the order cases cycle through them.
pub const KINDS: [Kind; 5] = [
    Kind::Degenerate,
    Kind::Range,
    Kind::NearPlane,
    Kind::Normals,
    Kind::Lighting,
];

/// The outcome of one case.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The case's kind.
    pub kind: Kind,
    /// Whether the picture was compared with the reference (well-conditioned cases).
    pub compared: bool,
    /// Worst error over channels, when compared.
    pub max_error: u32,
}

fn tri_mesh(pts: Vec<[f64; 3]>, normals: Vec<[f64; 3]>) -> Mesh {
    let n = pts.len() / 3 * 3;
    let faces = (0..n / 3)
        .map(|t| {
            (0..3)
                .map(|k| Corner {
                    v: (3 * t + k) as u32,
                    n: Some((3 * t + k) as u32),
                })
                .collect()
        })
        .collect();
    Mesh {
        positions: pts[..n].to_vec(),
        normals: normals[..n].to_vec(),
        faces,
    }
}

/// Builds case `seed` (its kind is `KINDS[seed % 5]`) and says whether it is well
/// conditioned enough to hold the error budget.
pub fn case(seed: u64) -> (Kind, Scene, bool) {
    let kind = KINDS[(seed % KINDS.len() as u64) as usize];
    let mut r = Rng::new(seed.wrapping_mul(0x2545_F491_4F6C_DD1D) ^ 0x5EED);
    let size = r.pick(&[16u32, 33, 64, 96]);
    let mut s = builtin::one_object(
        size,
        Mesh::default(),
        NormalMethod::File,
        Material {
            color: [r.range(0.0, 1.0), r.range(0.0, 1.0), r.range(0.0, 1.0)],
            specular: r.range(0.0, 1.0),
            exponent: r.pick(&[1u32, 2, 5, 16, 64, 256, 1024]),
            reflectance: r.pick(&[Reflectance::Constant, Reflectance::Fresnel]),
        },
        r.pick(&[
            Shading::Faceted,
            Shading::Warnock,
            Shading::Gouraud,
            Shading::Phong,
        ]),
    );
    s.pixel_format = r.pick(&[PixelFormat::Rgb888, PixelFormat::Rgb565, PixelFormat::Gray8]);
    s.objects[0].two_sided = r.below(2) == 0;
    let mut pts = Vec::new();
    let mut nrm = Vec::new();
    let mut well = true;
    let mut flat_ill = false;
    let tris = 1 + r.below(12) as usize;
    for _ in 0..tris {
        let base = [r.range(-1.0, 1.0), r.range(-1.0, 1.0), r.range(-1.0, 1.0)];
        let mut tri: [[f64; 3]; 3] = core::array::from_fn(|_| {
            [
                base[0] + r.range(-0.8, 0.8),
                base[1] + r.range(-0.8, 0.8),
                base[2] + r.range(-0.8, 0.8),
            ]
        });
        let mut ns: [[f64; 3]; 3] = core::array::from_fn(|_| r.unit());
        match kind {
            Kind::Degenerate => match r.below(5) {
                // A (nearly) zero-area triangle has no well-defined face normal: any rounding
                // of its positions turns it, so faceted and Warnock have no budget there.
                0 => {
                    tri[2] = tri[1]; // coincident
                    flat_ill = true;
                }
                1 => {
                    tri[2] = core::array::from_fn(|i| (tri[0][i] + tri[1][i]) / 2.0); // collinear
                    flat_ill = true;
                }
                2 => {
                    tri[2] = core::array::from_fn(|i| tri[1][i] + r.range(-1e-4, 1e-4)); // needle
                    flat_ill = true;
                }
                3 => {
                    // About one pixel.
                    let px = 2.4 / size as f64;
                    tri = core::array::from_fn(|_| {
                        core::array::from_fn(|i| base[i] + r.range(0.0, px))
                    });
                }
                _ => {
                    // Far larger than the image (thousands of pixels).
                    tri = core::array::from_fn(|_| {
                        [
                            r.range(-300.0, 300.0),
                            r.range(-300.0, 300.0),
                            r.range(-1.0, 1.0),
                        ]
                    });
                }
            },
            Kind::Range => {
                let lim = r.pick(&[100.0, 5000.0, 32000.0, 32767.0]);
                tri = core::array::from_fn(|_| {
                    [r.range(-lim, lim), r.range(-lim, lim), r.range(-2.0, 2.0)]
                });
                s.objects[0].transform.scale = [r.pick(&[1e-3, 1.0, 0.01, 3.0]); 3];
                well = false;
            }
            Kind::NearPlane => {
                s.camera.projection = Projection::Perspective {
                    fov_y_deg: r.range(20.0, 120.0),
                    near: r.pick(&[0.01, 0.5, 2.0]),
                };
                s.camera.eye = [0.0, 0.0, 3.0];
                // Corners from in front of the eye to behind it.
                tri = core::array::from_fn(|_| {
                    [r.range(-3.0, 3.0), r.range(-3.0, 3.0), r.range(-2.0, 8.0)]
                });
            }
            Kind::Normals => {
                match r.below(4) {
                    0 => ns[1] = ns[0].map(|c| -c),                           // opposite
                    1 => ns[1] = [0.0; 3],                                    // zero length
                    2 => ns = ns.map(|n| n.map(|c| c * r.range(0.01, 40.0))), // non-unit
                    _ => {
                        // 179 degrees apart along one edge.
                        let a = 179.0f64.to_radians();
                        ns[0] = [0.0, 0.0, 1.0];
                        ns[1] = [a.sin(), 0.0, a.cos()];
                    }
                }
                well = false;
            }
            Kind::Lighting => {}
        }
        pts.extend_from_slice(&tri);
        nrm.extend_from_slice(&ns);
    }
    if kind == Kind::Lighting {
        s.ambient = r.pick(&[0.0, 0.1, 3.0]);
        s.lights = match r.below(4) {
            0 => vec![Light {
                direction: [0.0, 0.0, 1.0],
                intensity: 1.0,
            }], // at the eye
            1 => vec![Light {
                direction: [0.0, 0.0, -1.0],
                intensity: 1.0,
            }], // behind
            2 => vec![Light {
                direction: [1.0, 0.0, 1e-4],
                intensity: 1.0,
            }], // grazing
            _ => (0..4)
                .map(|_| Light {
                    direction: r.unit(),
                    intensity: r.range(0.5, 2.0),
                })
                .collect(),
        };
        s.objects[0].material.specular = r.pick(&[0.0, 1.0, 0.5]);
        s.objects[0].material.exponent = r.pick(&[1, 1024, 8]);
    }
    if flat_ill && matches!(s.shading, Shading::Faceted | Shading::Warnock) {
        well = false;
    }
    s.objects[0].mesh = tri_mesh(pts, nrm);
    s.objects[0].transform = Transform {
        rotate_deg: [r.range(0.0, 360.0), r.range(0.0, 360.0), 0.0],
        ..s.objects[0].transform
    };
    (kind, s, well)
}

/// Runs case `seed`: returns an error message for any broken invariant.
pub fn run(seed: u64, tier: TierChoice) -> Result<Outcome, String> {
    let (kind, scene, well) = case(seed);
    let core = match CoreScene::new(&scene) {
        Ok(c) => c,
        // A value the core cannot hold is a clear error, which is a correct outcome.
        Err(_) => {
            return Ok(Outcome {
                kind,
                compared: false,
                max_error: 0,
            })
        }
    };
    let run_once = || std::panic::catch_unwind(|| core_render::render(&scene, &core, tier));
    let a = run_once().map_err(|_| format!("case {seed} ({kind:?}): the core panicked"))?;
    let b = run_once().map_err(|_| format!("case {seed} ({kind:?}): the core panicked"))?;
    let (a, b) = match (a, b) {
        (Ok(a), Ok(b)) => (a, b),
        (Err(e), _) | (_, Err(e)) => return Err(format!("case {seed} ({kind:?}): {e}")),
    };
    if a.codes != b.codes || a.coverage != b.coverage {
        return Err(format!("case {seed} ({kind:?}): two renders differ"));
    }
    let n = (a.width * a.height) as usize;
    if a.out_of_bounds != 0 || a.coverage.owner.len() != n {
        return Err(format!(
            "case {seed} ({kind:?}): {} spans outside the target",
            a.out_of_bounds
        ));
    }
    let reference = std::panic::catch_unwind(|| reference::render_on(&scene, &a.coverage))
        .map_err(|_| format!("case {seed} ({kind:?}): the reference panicked"))?;
    let report = check::compare(&a, &reference);
    let max_error = report.max_error.iter().copied().max().unwrap_or(0);
    let budget = crate::budgets::stress_budget(&scene, tier);
    if well {
        if let Some(limit) = budget {
            if max_error > limit {
                return Err(format!(
                    "case {seed} ({kind:?}): error {max_error} LSB > budget {limit}"
                ));
            }
        }
    }
    Ok(Outcome {
        kind,
        compared: well && budget.is_some(),
        max_error,
    })
}
