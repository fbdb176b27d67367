//! An independent f32 renderer: `euc` 0.5 (a software rasterizer with shader traits) drawing
//! the same mesh with the same camera, light and material through a per-pixel Phong
//! fragment shader.
//!
//! The vertex shader transforms each corner to view space (the same matrices as
//! [`crate::f32_phong`]), maps it to euc's normalised device coordinates (`w = 1`: euc's
//! perspective-correct weights reduce to screen-space ones, as orthographic Phong needs) and
//! passes the unit view-space normal on; euc interpolates it with its barycentric weights;
//! the fragment shader is [`crate::f32_phong::Lighting32::shade`] with std's `sqrt` and `powf`, gamma by
//! `powf`. euc walks each triangle's bounding box and tests every pixel centre (inclusive
//! edges: pixels on a shared edge are shaded twice), so its cost per pixel includes that.

use crate::f32_phong::{Counts, Encode, Maths, Object32, PowfGamma, Scene32, StdMaths};
use core::cell::Cell;
use euc::buffer::Buffer2d;
use euc::rasterizer::Triangles;
use euc::{DepthStrategy, Pipeline};

/// A corner of a triangle: euc draws vertex lists, three per triangle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Corner {
    /// Object-space position.
    pub pos: [f32; 3],
    /// Object-space normal, any length.
    pub normal: [f32; 3],
}

/// One object's pipeline: its uniforms and a counter of shaded fragments.
struct Phong<'a> {
    object: &'a Object32,
    /// View units to NDC, x and y.
    ndc: [f32; 2],
    encode: &'a PowfGamma<StdMaths>,
    fragments: Cell<u32>,
}

#[inline(always)]
fn mat_vec(m: &[[f32; 3]; 3], v: [f32; 3]) -> [f32; 3] {
    m.map(|r| r[0] * v[0] + r[1] * v[1] + r[2] * v[2])
}

impl Pipeline for Phong<'_> {
    type Vertex = Corner;
    type VsOut = (f32, f32, f32);
    type Pixel = [u8; 4];

    #[inline(always)]
    fn vert(&self, c: &Corner) -> ([f32; 4], Self::VsOut) {
        let o = self.object;
        let v = mat_vec(&o.m, c.pos);
        let n = mat_vec(&o.nm, c.normal);
        let nn = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
        let s = if nn > 0.0 { StdMaths::rsqrt(nn) } else { 0.0 };
        let pos = [
            (v[0] + o.t[0]) * self.ndc[0],
            (v[1] + o.t[1]) * self.ndc[1],
            0.0,
            1.0,
        ];
        (pos, (n[0] * s, n[1] * s, n[2] * s))
    }

    #[inline(always)]
    fn frag(&self, n: &Self::VsOut) -> [u8; 4] {
        self.fragments.set(self.fragments.get() + 1);
        let s = self.object.lighting.shade::<StdMaths>([n.0, n.1, n.2]);
        let e = self.encode;
        [e.code(s[0]), e.code(s[1]), e.code(s[2]), 255]
    }

    fn get_depth_strategy(&self) -> DepthStrategy {
        DepthStrategy::None
    }
}

/// The euc renderer of one scene and its rgba8 picture (alpha 255 where a fragment landed).
pub struct EucRenderer {
    scene: Scene32,
    corners: Vec<Vec<Corner>>,
    encode: PowfGamma<StdMaths>,
    /// Front-facing triangles per frame (euc does not report them; counted once).
    front: u32,
    /// The picture.
    pub image: Buffer2d<[u8; 4]>,
}

impl EucRenderer {
    /// A renderer of `scene` (one-sided objects only: euc culls back faces by winding).
    pub fn new(scene: Scene32, front_triangles: u32) -> Result<Self, String> {
        if scene.objects.iter().any(|o| o.two_sided) {
            return Err("the euc renderer draws one-sided objects only".into());
        }
        let corners = scene
            .objects
            .iter()
            .map(|o| {
                o.triangles
                    .iter()
                    .flat_map(|t| {
                        t.map(|i| Corner {
                            pos: o.positions[i as usize],
                            normal: o.normals[i as usize],
                        })
                    })
                    .collect()
            })
            .collect();
        let image = Buffer2d::new([scene.width, scene.height], [0; 4]);
        let encode = PowfGamma::new(scene.gamma);
        Ok(EucRenderer {
            scene,
            corners,
            encode,
            front: front_triangles,
            image,
        })
    }

    /// Draws one frame (without clearing).
    pub fn render(&mut self) -> Counts {
        let (w, h) = (self.scene.width as f32, self.scene.height as f32);
        let k = self.scene.scale;
        let mut pixels = 0;
        for (o, corners) in self.scene.objects.iter().zip(&self.corners) {
            let p = Phong {
                object: o,
                ndc: [2.0 * k / w, 2.0 * k / h],
                encode: &self.encode,
                fragments: Cell::new(0),
            };
            p.draw::<Triangles<(f32,)>, _>(corners, &mut self.image, None);
            pixels += p.fragments.get();
        }
        Counts {
            pixels,
            triangles: self.front,
        }
    }
}
