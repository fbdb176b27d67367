//! The f64 reference renderer: the ground truth of every error figure.
//!
//! It follows the contract (`docs/scene-format.md`) in f64 and shares nothing of the
//! fixed-point core's arithmetic; `docs/reference.md` lists every convention it adds where the
//! contract is silent, and the project's Warnock depth cue.
//!
//! Two entry points:
//!
//! - [`render`]: the reference end to end, with its own f64 geometry and coverage.
//! - [`render_on`]: the "snapped" mode. It shades in f64 on exactly the core's own snapped
//!   screen triangles and coverage (as the core's trace reports them), so that only the
//!   shading arithmetic differs from the core.
//!
//! Stages, one file each: [`camera`] (view basis, projection), [`geometry`] (transforms,
//! normals, near clipping), [`raster`] (coverage, barycentrics), [`shade`] (the shading
//! equation and the four models), [`output`] (clamp, gamma, codes).
#![allow(clippy::float_arithmetic, reason = "the reference is f64 by design")]

pub mod camera;
pub mod geometry;
pub mod output;
pub mod raster;
pub mod shade;

use std::cmp::Ordering;

use crate::scene::{PixelFormat, Scene, Shading};
use camera::View;
use geometry::SourceTriangle;
use shade::Shader;

/// A picture drawn by the reference.
#[derive(Clone, Debug, PartialEq)]
pub struct RefImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// The scene's pixel format.
    pub format: PixelFormat,
    /// Display codes, row-major, in the format's own units: rgb888 0..=255 each; rgb565 red and
    /// blue 0..=31, green 0..=63; gray8 the code in all three.
    pub codes: Vec<[u8; 3]>,
    /// Whether some triangle covers the pixel (false: background).
    pub covered: Vec<bool>,
    /// The clamped linear intensity `c` per channel before gamma (gray8: the clamped luminance
    /// in all three); zero for background pixels. For diagnostics.
    pub shade: Vec<[f64; 3]>,
}

impl RefImage {
    /// The index of pixel `(x, y)` in the row-major vectors.
    pub fn index(&self, x: u32, y: u32) -> usize {
        y as usize * self.width as usize + x as usize
    }
}

/// One triangle the core drew, with the object it belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DrawnTriangle {
    /// Index of the object in `scene.objects`.
    pub object: usize,
    /// What the core reported for it; `trace.triangle` indexes `mesh.triangles()`.
    pub trace: phong::trace::TriangleTrace,
}

/// The core's geometry and coverage of one picture.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct CoreCoverage {
    /// Every triangle the core drew, in draw order.
    pub triangles: Vec<DrawnTriangle>,
    /// Per pixel, row-major: the index into `triangles` of the triangle that wrote it last;
    /// `u32::MAX` for background.
    pub owner: Vec<u32>,
}

/// A triangle as it is drawn, in f64: the source triangle it comes from, its screen vertices
/// and each vertex's weights on the source corners.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Drawn {
    object: usize,
    triangle: usize,
    back_facing: bool,
    screen: [[f64; 2]; 3],
    weights: [[f64; 3]; 3],
}

/// What `render` and `render_on` share: the scene ready to shade.
struct Prepared<'a> {
    shader: Shader<'a>,
    /// Per object, its source triangles in `mesh.triangles()` order.
    objects: Vec<Vec<SourceTriangle>>,
}

impl<'a> Prepared<'a> {
    fn new(scene: &'a Scene) -> Prepared<'a> {
        let view = View::new(scene);
        let with_normals = matches!(scene.shading, Shading::Gouraud | Shading::Phong);
        let objects = scene
            .objects
            .iter()
            .map(|o| geometry::source_triangles(o, &view, with_normals))
            .collect();
        Prepared {
            shader: Shader::new(scene, view),
            objects,
        }
    }

    /// Shades every owned pixel; the rest is background.
    fn finish(&self, drawn: &[Drawn], owner: &[u32]) -> RefImage {
        let scene = self.shader.scene;
        let (width, height) = (scene.width, scene.height);
        let n = width as usize * height as usize;
        assert_eq!(owner.len(), n, "one owner per pixel");
        // Gouraud vertex values, once per drawn triangle.
        let gouraud: Vec<[[f64; 3]; 3]> = drawn
            .iter()
            .map(|d| {
                if scene.shading == Shading::Gouraud {
                    let material = &scene.objects[d.object].material;
                    let tri = &self.objects[d.object][d.triangle];
                    self.shader.gouraud_vertices(tri, material, d.back_facing)
                } else {
                    [[0.0; 3]; 3]
                }
            })
            .collect();
        let background = output::background_codes(scene.background, scene.pixel_format);
        let mut image = RefImage {
            width,
            height,
            format: scene.pixel_format,
            codes: vec![background; n],
            covered: vec![false; n],
            shade: vec![[0.0; 3]; n],
        };
        for y in 0..height {
            for x in 0..width {
                let i = image.index(x, y);
                if owner[i] == u32::MAX {
                    continue;
                }
                let k = owner[i] as usize;
                let d = &drawn[k];
                let b = raster::barycentric(&d.screen, raster::pixel_centre(x, y));
                let w = [0, 1, 2].map(|j| (0..3).map(|v| b[v] * d.weights[v][j]).sum::<f64>());
                let material = &scene.objects[d.object].material;
                let tri = &self.objects[d.object][d.triangle];
                let c = self
                    .shader
                    .pixel(tri, material, d.back_facing, w, &gouraud[k]);
                image.covered[i] = true;
                image.shade[i] = c;
                image.codes[i] = output::codes(c, scene.gamma, scene.pixel_format);
            }
        }
        image
    }

    /// The reference's own drawn triangles (culled, clipped, fanned, in draw order) and the
    /// depth-tested owner of every pixel.
    fn rasterize(&self) -> (Vec<Drawn>, Vec<u32>) {
        let scene = self.shader.scene;
        let view = &self.shader.view;
        let (width, height) = (scene.width, scene.height);
        let n = width as usize * height as usize;
        let mut owner = vec![u32::MAX; n];
        let mut depth = vec![f64::NEG_INFINITY; n];
        let mut drawn = Vec::new();
        for (o, object) in scene.objects.iter().enumerate() {
            for (t, tri) in self.objects[o].iter().enumerate() {
                let poly = geometry::drawn_polygon(&tri.view, view.near());
                for piece in geometry::fan(&poly) {
                    let screen = piece.map(|v| view.project(v.view));
                    let back_facing = match raster::winding(&screen) {
                        Ordering::Equal => continue,
                        Ordering::Greater => true,
                        Ordering::Less => false,
                    };
                    if back_facing && !object.two_sided {
                        continue;
                    }
                    let index = u32::try_from(drawn.len()).expect("fewer than 2^32 triangles");
                    let keys = piece.map(|v| view.depth_key(v.view));
                    raster::for_each_covered(&screen, width, height, |x, y| {
                        let b = raster::barycentric(&screen, raster::pixel_centre(x, y));
                        let key = b[0] * keys[0] + b[1] * keys[1] + b[2] * keys[2];
                        let i = y as usize * width as usize + x as usize;
                        // Strictly nearer wins: on a tie the first drawn keeps the pixel.
                        if key > depth[i] {
                            depth[i] = key;
                            owner[i] = index;
                        }
                    });
                    drawn.push(Drawn {
                        object: o,
                        triangle: t,
                        back_facing,
                        screen,
                        weights: piece.map(|v| v.weights),
                    });
                }
            }
        }
        (drawn, owner)
    }
}

/// Draws `scene` with the reference's own f64 geometry, coverage and shading.
///
/// # Panics
///
/// On a scene the loader would reject (for instance vertex normals that cannot be made).
pub fn render(scene: &Scene) -> RefImage {
    let prepared = Prepared::new(scene);
    let (drawn, owner) = prepared.rasterize();
    prepared.finish(&drawn, &owner)
}

/// Q2.30 / Q24.8 scale factors.
const WEIGHT_ONE: f64 = (1u64 << 30) as f64;
const SUBPIXELS: f64 = 256.0;

/// Shades `scene` in f64 on the core's own geometry and coverage (the "snapped" mode): each
/// owned pixel takes the barycentrics of its centre on the drawn triangle's snapped screen
/// vertices (`screen / 256`), combines them with the drawn vertices' weights (`weights /
/// 2^30`, used as they are, not renormalised) into weights on the source corners, and
/// interpolates the source triangle's f64 attributes with them; `back_facing` is the core's.
/// Pixels whose owner is `u32::MAX` are background.
///
/// # Panics
///
/// If `coverage.owner` does not have one entry per pixel, or names a triangle, object or
/// source triangle that does not exist.
pub fn render_on(scene: &Scene, coverage: &CoreCoverage) -> RefImage {
    let prepared = Prepared::new(scene);
    let drawn: Vec<Drawn> = coverage
        .triangles
        .iter()
        .map(|d| {
            let t = &d.trace;
            let triangle = t.triangle as usize;
            assert!(
                d.object < prepared.objects.len() && triangle < prepared.objects[d.object].len(),
                "drawn triangle {triangle} of object {} does not exist",
                d.object
            );
            Drawn {
                object: d.object,
                triangle,
                back_facing: t.back_facing,
                screen: t.screen.map(|p| p.map(|c| f64::from(c) / SUBPIXELS)),
                weights: t.weights.map(|w| w.map(|c| f64::from(c) / WEIGHT_ONE)),
            }
        })
        .collect();
    assert!(
        coverage
            .owner
            .iter()
            .all(|&o| o == u32::MAX || (o as usize) < drawn.len()),
        "an owner names a triangle that was not drawn"
    );
    prepared.finish(&drawn, &coverage.owner)
}

/// The reference's own geometry and coverage in the core's trace form: screen positions
/// rounded to the nearest 1/256 px, weights to the nearest 2^-30, `corners` the position
/// indices (saturated to `u16`). `render_on(scene, &reference_coverage(scene))` equals
/// `render(scene)` when every screen position is a multiple of 1/256 px; it also lets a caller
/// compare the core's coverage with the reference's.
pub fn reference_coverage(scene: &Scene) -> CoreCoverage {
    let prepared = Prepared::new(scene);
    let (drawn, owner) = prepared.rasterize();
    let source: Vec<_> = scene.objects.iter().map(|o| o.mesh.triangles()).collect();
    let triangles = drawn
        .iter()
        .map(|d| {
            let corners =
                source[d.object][d.triangle].map(|c| u16::try_from(c.v).unwrap_or(u16::MAX));
            DrawnTriangle {
                object: d.object,
                trace: phong::trace::TriangleTrace {
                    triangle: u32::try_from(d.triangle).unwrap_or(u32::MAX),
                    corners,
                    screen: d
                        .screen
                        .map(|p| p.map(|c| output::round_half_up(c * SUBPIXELS) as i32)),
                    weights: d
                        .weights
                        .map(|w| w.map(|c| output::round_half_up(c * WEIGHT_ONE) as i32)),
                    back_facing: d.back_facing,
                },
            }
        })
        .collect();
    CoreCoverage { triangles, owner }
}

/// Small vector helpers (f64 triples).
mod math {
    #![allow(clippy::float_arithmetic, reason = "the reference is f64 by design")]

    pub fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
        [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
    }

    pub fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
        [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
    }

    pub fn scale(a: [f64; 3], s: f64) -> [f64; 3] {
        [a[0] * s, a[1] * s, a[2] * s]
    }

    pub fn neg(a: [f64; 3]) -> [f64; 3] {
        [-a[0], -a[1], -a[2]]
    }

    pub fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
        a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    }

    pub fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    }

    /// Unit length, computed without overflow or underflow; zero stays zero.
    pub fn normalize(a: [f64; 3]) -> [f64; 3] {
        let m = a[0].abs().max(a[1].abs()).max(a[2].abs());
        if m == 0.0 || !m.is_finite() {
            return [0.0; 3];
        }
        let s = [a[0] / m, a[1] / m, a[2] / m];
        let len = dot(s, s).sqrt();
        [s[0] / len, s[1] / len, s[2] / len]
    }
}
