//! Stage 4: shading. The contract's shading equation, the project's Warnock depth cue, and the
//! four models evaluated at one pixel from its weights on the source triangle's corners.
//!
//! Shading is evaluated in world space (the view transform is rigid, so this equals shading in
//! view space up to rounding).
#![allow(clippy::float_arithmetic, reason = "the reference is f64 by design")]

use super::camera::View;
use super::geometry::SourceTriangle;
use super::math::{add, dot, neg, normalize, scale, sub};
use super::output::linear;
use crate::scene::{Material, PixelFormat, Reflectance, Scene, Shading};

/// A light ready to shade with: unit direction toward the light (world) and intensity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnitLight {
    /// Unit direction from the surface toward the light.
    pub dir: [f64; 3],
    /// Intensity `I`.
    pub intensity: f64,
}

/// The scene's lights with unit directions.
pub fn unit_lights(scene: &Scene) -> Vec<UnitLight> {
    scene
        .lights
        .iter()
        .map(|l| UnitLight {
            dir: normalize(l.direction),
            intensity: l.intensity,
        })
        .collect()
}

/// `W(i)` for `cos i`: `specular`, or `specular + (1 - specular)(1 - cos i)^5`.
pub fn reflectance(material: &Material, cos_i: f64) -> f64 {
    match material.reflectance {
        Reflectance::Constant => material.specular,
        Reflectance::Fresnel => {
            material.specular + (1.0 - material.specular) * (1.0 - cos_i).powi(5)
        }
    }
}

/// `max(0, cos s)^n`.
fn highlight(cos_s: f64, exponent: u32) -> f64 {
    // exponent is 1..=1024, well inside i32.
    cos_s.max(0.0).powi(exponent as i32)
}

/// The contract's `S` (unclamped) for unit normal `n` (or zero) and unit view direction `v`:
/// `Cp_c d + sum I (Cp_c max(0, N.L) + W(i) max(0, R.V)^n)`, the light terms only where
/// `N.L > 0`, `R = 2 (N.L) N - L`, `cos i = N.L`. A zero `n` gives the ambient term alone.
pub fn surface(
    n: [f64; 3],
    v: [f64; 3],
    lights: &[UnitLight],
    material: &Material,
    ambient: f64,
) -> [f64; 3] {
    let cp = material.color;
    let mut s = scale(cp, ambient);
    for light in lights {
        let nl = dot(n, light.dir);
        if nl > 0.0 {
            let r = sub(scale(n, 2.0 * nl), light.dir);
            let spec = reflectance(material, nl) * highlight(dot(r, v), material.exponent);
            for c in 0..3 {
                s[c] += light.intensity * (cp[c] * nl + spec);
            }
        }
    }
    s
}

/// The project's Warnock shade (unclamped): the light at the eye (`L = V`) with intensity
/// `intensity`, so `cos i = N.V` and `R.V = 2 (N.V)^2 - 1`, all times the depth cue `cue`:
/// `cue (Cp_c d + I (Cp_c max(0, N.V) + W(i) max(0, R.V)^n))`, the light term only where
/// `N.V > 0`.
pub fn warnock(
    n: [f64; 3],
    v: [f64; 3],
    intensity: f64,
    material: &Material,
    ambient: f64,
    cue: f64,
) -> [f64; 3] {
    let cp = material.color;
    let nv = dot(n, v);
    let mut s = scale(cp, ambient);
    if nv > 0.0 {
        let spec = reflectance(material, nv) * highlight(2.0 * nv * nv - 1.0, material.exponent);
        for c in 0..3 {
            s[c] += intensity * (cp[c] * nv + spec);
        }
    }
    scale(s, cue)
}

/// The project's Warnock depth cue: `cue = 1 - 0.5 t`, `t = clamp((d - near) / (far - near),
/// 0, 1)`, where `d` is a point's distance along the view axis (`-z` in view space) and
/// `[near, far]` the range of `-z` over the 8 corners of the world-space axis-aligned bounding
/// box of every object's transformed vertices. `cue = 1` when `far - near < 1e-9` (or the scene
/// has no vertices).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DepthCue {
    /// Smallest `-z` of the box corners.
    pub near: f64,
    /// Largest `-z` of the box corners.
    pub far: f64,
}

impl DepthCue {
    /// The cue range of a scene.
    pub fn new(scene: &Scene, view: &View) -> DepthCue {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for object in &scene.objects {
            let xf = super::geometry::ObjectTransform::new(&object.transform);
            for &p in &object.mesh.positions {
                let w = xf.point(p);
                for k in 0..3 {
                    lo[k] = lo[k].min(w[k]);
                    hi[k] = hi[k].max(w[k]);
                }
            }
        }
        if lo[0] > hi[0] {
            return DepthCue {
                near: 0.0,
                far: 0.0,
            };
        }
        let mut near = f64::INFINITY;
        let mut far = f64::NEG_INFINITY;
        for corner in 0..8 {
            let p = [0, 1, 2].map(|k| if corner >> k & 1 == 0 { lo[k] } else { hi[k] });
            let d = -view.to_view(p)[2];
            near = near.min(d);
            far = far.max(d);
        }
        DepthCue { near, far }
    }

    /// The cue at distance `d` along the view axis.
    pub fn cue(&self, d: f64) -> f64 {
        let span = self.far - self.near;
        if span < 1e-9 {
            return 1.0;
        }
        1.0 - 0.5 * ((d - self.near) / span).clamp(0.0, 1.0)
    }
}

/// Everything the per-pixel shading needs besides the triangle.
#[derive(Clone, Debug)]
pub struct Shader<'a> {
    /// The scene.
    pub scene: &'a Scene,
    /// Its view.
    pub view: View,
    /// Its lights, unit directions.
    pub lights: Vec<UnitLight>,
    /// Warnock: the light intensity at the eye, the sum of the scene's intensities (0 with no
    /// lights).
    pub warnock_intensity: f64,
    /// Warnock: the depth cue range.
    pub cue: DepthCue,
}

impl<'a> Shader<'a> {
    /// Ready `scene` for shading.
    pub fn new(scene: &'a Scene, view: View) -> Shader<'a> {
        let lights = unit_lights(scene);
        let warnock_intensity = scene.lights.iter().map(|l| l.intensity).sum();
        let cue = if scene.shading == Shading::Warnock {
            DepthCue::new(scene, &view)
        } else {
            DepthCue {
                near: 0.0,
                far: 0.0,
            }
        };
        Shader {
            scene,
            view,
            lights,
            warnock_intensity,
            cue,
        }
    }

    fn s_at(&self, n: [f64; 3], p: [f64; 3], material: &Material) -> [f64; 3] {
        surface(
            n,
            self.view.toward_eye(p),
            &self.lights,
            material,
            self.scene.ambient,
        )
    }

    /// Gouraud vertex values of `tri`: at each corner `S` with its vertex normal (negated when
    /// `back_facing`) and `V` at its position, made linear display intensity (`linear`:
    /// clamped per channel, or for gray8 the clamped luminance in all three).
    pub fn gouraud_vertices(
        &self,
        tri: &SourceTriangle,
        material: &Material,
        back_facing: bool,
    ) -> [[f64; 3]; 3] {
        [0, 1, 2].map(|k| {
            let n = if back_facing {
                neg(tri.normals[k])
            } else {
                tri.normals[k]
            };
            linear(
                self.s_at(n, tri.world[k], material),
                self.scene.pixel_format,
            )
        })
    }

    /// The clamped linear intensity `c` (per channel; gray8: the clamped luminance in all three)
    /// of a pixel of `tri` whose weights on the source corners are `w`. `gouraud` holds the
    /// triangle's [`Shader::gouraud_vertices`] for its facing (used by gouraud only).
    pub fn pixel(
        &self,
        tri: &SourceTriangle,
        material: &Material,
        back_facing: bool,
        w: [f64; 3],
        gouraud: &[[f64; 3]; 3],
    ) -> [f64; 3] {
        let interp =
            |a: &[[f64; 3]; 3]| add(add(scale(a[0], w[0]), scale(a[1], w[1])), scale(a[2], w[2]));
        let face = if back_facing { neg(tri.face) } else { tri.face };
        let material_s = match self.scene.shading {
            Shading::Faceted => self.s_at(face, tri.centroid, material),
            Shading::Warnock => {
                let v = self.view.toward_eye(tri.centroid);
                let d = -self.view.to_view(tri.centroid)[2];
                let cue = self.cue.cue(d);
                warnock(
                    face,
                    v,
                    self.warnock_intensity,
                    material,
                    self.scene.ambient,
                    cue,
                )
            }
            Shading::Phong => {
                let n = interp(&tri.normals);
                let n = if back_facing { neg(n) } else { n };
                // normalize gives zero for a zero vector: ambient only.
                self.s_at(normalize(n), interp(&tri.world), material)
            }
            Shading::Gouraud => {
                let g = interp(gouraud);
                // The vertex values are already linear; clamp against the rounding of weights.
                return match self.scene.pixel_format {
                    PixelFormat::Gray8 => [g[0].clamp(0.0, 1.0); 3],
                    _ => g.map(|c| c.clamp(0.0, 1.0)),
                };
            }
        };
        linear(material_s, self.scene.pixel_format)
    }
}
