//! The core's Phong algorithm written the obvious way in `f32`: what a board with an FPU, or
//! a programmer who reaches for floats, would run instead of the fixed-point core.
//!
//! Same scene, same algorithm: vertices transformed once per frame, back faces culled, the
//! view-space vertex normals interpolated linearly in screen space (a plane equation per
//! component, stepped by one add a pixel along a span), renormalised at every pixel, then
//! `S_c = Cp_c (d + sum I max(0, N.L)) + sum I W max(0, R.V)^n` with `R.V = 2 (N.L)(N.V) - L.V`
//! (orthographic: `V = (0, 0, 1)`), each light's terms only where `N.L > 0`, clamped and
//! gamma-encoded to rgb888 codes.
//!
//! Two choices are compile-time parameters, so each variant's pixel loop runs straight:
//! [`Maths`] (std's `sqrt` and `powf`, or micromath's approximations, the cheap choice on a
//! Cortex-M4F) and [`Encode`] (gamma by `powf`, or by the core's exact
//! compensation table). Coverage: pixel centres with `xl <= x + 0.5 < xr` on each line, the
//! usual float rasterizer; it differs from the reference's exact top-left rule only on edges,
//! and errors are measured over pixels covered in both.

use micromath::F32Ext;
use phong::Compensation;
use phong_sim::reference::camera::View;
use phong_sim::scene::{NormalMethod, Projection, Reflectance, Scene};

/// Reciprocal square root and power: the two transcendental steps of a Phong pixel.
pub trait Maths {
    /// `1 / sqrt(x)`, x > 0.
    fn rsqrt(x: f32) -> f32;
    /// `x^y`, x >= 0.
    fn powf(x: f32, y: f32) -> f32;
}

/// std's `sqrt` (one correctly rounded `sqrtss`) and `powf` (glibc's, within 1 ulp).
#[derive(Clone, Copy, Debug, Default)]
pub struct StdMaths;

impl Maths for StdMaths {
    #[inline(always)]
    fn rsqrt(x: f32) -> f32 {
        1.0 / x.sqrt()
    }
    #[inline(always)]
    fn powf(x: f32, y: f32) -> f32 {
        x.powf(y)
    }
}

/// micromath 2.1's `F32Ext::invsqrt` (the bit-trick estimate alone, no Newton step: its docs
/// say about 5%, 3.4% at 1.0) and `F32Ext::powf` (`exp(y ln x)`; its `ln` of `x < 1` goes
/// through the 8% bit-trick `1/x`, so `ln 0.9` comes out -0.182 for -0.105 and `0.9^12` as
/// 0.11 for 0.28: the specular lobe, always below 1, takes that error times the exponent).
#[derive(Clone, Copy, Debug, Default)]
pub struct MicroMaths;

impl Maths for MicroMaths {
    #[inline(always)]
    fn rsqrt(x: f32) -> f32 {
        // Called through the trait: std's inherent methods would win otherwise.
        F32Ext::invsqrt(x)
    }
    #[inline(always)]
    fn powf(x: f32, y: f32) -> f32 {
        F32Ext::powf(x, y)
    }
}

/// Linear intensity (unclamped) to an 8-bit display code.
pub trait Encode {
    /// The code of `c`: `round(clamp(c, 0, 1)^(1/gamma) 255)`.
    fn code(&self, c: f32) -> u8;
}

/// Gamma by `powf` through `M`, rounded half up.
#[derive(Clone, Copy, Debug)]
pub struct PowfGamma<M> {
    inv_gamma: f32,
    _m: core::marker::PhantomData<M>,
}

impl<M> PowfGamma<M> {
    /// For display gamma `gamma`.
    pub fn new(gamma: f64) -> Self {
        PowfGamma {
            inv_gamma: (1.0 / gamma) as f32,
            _m: core::marker::PhantomData,
        }
    }
}

impl<M: Maths> Encode for PowfGamma<M> {
    #[inline(always)]
    fn code(&self, c: f32) -> u8 {
        if c <= 0.0 {
            0
        } else if c >= 1.0 {
            255
        } else {
            // In [0, 255.5): the cast floors a non-negative value.
            (M::powf(c, self.inv_gamma) * 255.0 + 0.5) as u8
        }
    }
}

/// Gamma by the core's compensation table (exact for its Q8.24 input): `c` is rounded down
/// to 2^-24 first.
#[derive(Clone, Debug)]
pub struct TableGamma {
    table: Box<Compensation>,
}

impl TableGamma {
    /// For display gamma `gamma`, 8-bit codes.
    pub fn new(gamma: f64) -> Self {
        TableGamma {
            table: Box::new(Compensation::new(phong::Gamma::from_num(gamma), 255)),
        }
    }
}

impl Encode for TableGamma {
    #[inline(always)]
    fn code(&self, c: f32) -> u8 {
        // `as` saturates: negative and NaN give 0, anything past 256 gives u32::MAX.
        self.table.code((c * 16_777_216.0) as u32)
    }
}

/// One directional light as the pixel loop uses it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light32 {
    /// Unit direction toward the light, view space.
    pub dir: [f32; 3],
    /// `I Cp_c`.
    pub di: [f32; 3],
    /// `I W`.
    pub wi: f32,
    /// `L.V` (orthographic: `L.z`).
    pub lv: f32,
}

/// An object's material under the frame's lights, in view space.
#[derive(Clone, Debug, PartialEq)]
pub struct Lighting32 {
    /// The lights.
    pub lights: Vec<Light32>,
    /// `Cp_c d`.
    pub ambient: [f32; 3],
    /// `n`.
    pub exponent: f32,
}

#[inline(always)]
fn dot(a: [f32; 3], b: [f32; 3]) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

impl Lighting32 {
    /// `S` per channel (unclamped) for an interpolated, not yet unit, normal `n`: deferred
    /// normalisation, as the core does (`N.L` and `N.V` scaled by `1/|N|`).
    #[inline(always)]
    pub fn shade<M: Maths>(&self, n: [f32; 3]) -> [f32; 3] {
        let mut s = self.ambient;
        let nn = dot(n, n);
        if nn > 0.0 {
            let inv = M::rsqrt(nn);
            let nv = n[2] * inv;
            for l in &self.lights {
                let nl = dot(n, l.dir) * inv;
                if nl > 0.0 {
                    for (sc, di) in s.iter_mut().zip(l.di) {
                        *sc += di * nl;
                    }
                    let rv = 2.0 * nl * nv - l.lv;
                    if rv > 0.0 {
                        let t = l.wi * M::powf(rv, self.exponent);
                        for sc in &mut s {
                            *sc += t;
                        }
                    }
                }
            }
        }
        s
    }
}

/// A 3x3 matrix, rows.
pub type Mat3 = [[f32; 3]; 3];

#[inline(always)]
fn mat_vec(m: &Mat3, v: [f32; 3]) -> [f32; 3] {
    [dot(m[0], v), dot(m[1], v), dot(m[2], v)]
}

/// One object, ready to draw: its mesh in object space (f32), and object to view space.
#[derive(Clone, Debug)]
pub struct Object32 {
    /// Vertex positions, object space.
    pub positions: Vec<[f32; 3]>,
    /// Vertex normals, object space, any length.
    pub normals: Vec<[f32; 3]>,
    /// Triangles, counter-clockwise from the front.
    pub triangles: Vec<[u32; 3]>,
    /// Object to view space: `M p + t`.
    pub m: Mat3,
    /// Translation of the same.
    pub t: [f32; 3],
    /// Normals to view space (inverse transpose of `M`'s linear part, up to scale).
    pub nm: Mat3,
    /// The material under the lights.
    pub lighting: Lighting32,
    /// Draw back faces (normals flipped).
    pub two_sided: bool,
}

/// A scene the f32 renderers can draw: orthographic, constant reflectance, rgb888.
#[derive(Clone, Debug)]
pub struct Scene32 {
    /// Image width.
    pub width: usize,
    /// Image height.
    pub height: usize,
    /// Pixels per view-space unit.
    pub scale: f32,
    /// The objects, drawn in order (no depth test: one convex object per scene).
    pub objects: Vec<Object32>,
    /// Display gamma.
    pub gamma: f64,
}

fn mul3(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    core::array::from_fn(|i| core::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum()))
}

fn to_f32(m: &[[f64; 3]; 3]) -> Mat3 {
    m.map(|r| r.map(|c| c as f32))
}

fn normalize64(v: [f64; 3]) -> [f64; 3] {
    let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if l > 0.0 {
        v.map(|c| c / l)
    } else {
        v
    }
}

impl Scene32 {
    /// The scene in f32, or why these renderers cannot draw it.
    pub fn new(scene: &Scene) -> Result<Scene32, String> {
        let Projection::Orthographic { view_height } = scene.camera.projection else {
            return Err("the f32 renderers are orthographic only".into());
        };
        let view = View::new(scene);
        // World to view: rows right, up, back.
        let vw = [view.right, view.up, view.back];
        let lights: Vec<([f64; 3], f64)> = scene
            .lights
            .iter()
            .map(|l| (normalize64(l.direction), l.intensity))
            .collect();
        let mut objects = Vec::new();
        for (i, o) in scene.objects.iter().enumerate() {
            let mat = &o.material;
            if mat.reflectance != Reflectance::Constant {
                return Err(format!(
                    "objects[{i}]: the f32 renderers take a constant W only"
                ));
            }
            let tf = &o.transform;
            let rad = tf.rotate_deg.map(f64::to_radians);
            let (sx, cx) = rad[0].sin_cos();
            let (sy, cy) = rad[1].sin_cos();
            let (sz, cz) = rad[2].sin_cos();
            let rx = [[1.0, 0.0, 0.0], [0.0, cx, -sx], [0.0, sx, cx]];
            let ry = [[cy, 0.0, sy], [0.0, 1.0, 0.0], [-sy, 0.0, cy]];
            let rz = [[cz, -sz, 0.0], [sz, cz, 0.0], [0.0, 0.0, 1.0]];
            let r = mul3(&rz, &mul3(&ry, &rx));
            let diag = |d: [f64; 3]| [[d[0], 0.0, 0.0], [0.0, d[1], 0.0], [0.0, 0.0, d[2]]];
            let vr = mul3(&vw, &r);
            let m = mul3(&vr, &diag(tf.scale));
            let nm = mul3(&vr, &diag(tf.scale.map(|s| 1.0 / s)));
            let d = [0, 1, 2].map(|k| tf.translate[k] - view.eye[k]);
            let t = [0, 1, 2].map(|k| (0..3).map(|j| vw[k][j] * d[j]).sum::<f64>() as f32);
            let (positions, normals, triangles) = mesh32(&o.mesh, o.normals)?;
            let cp = mat.color;
            let lighting = Lighting32 {
                lights: lights
                    .iter()
                    .map(|&(dir, intensity)| {
                        let v = [0, 1, 2].map(|k| (0..3).map(|j| vw[k][j] * dir[j]).sum::<f64>());
                        Light32 {
                            dir: v.map(|c| c as f32),
                            di: cp.map(|c| (c * intensity) as f32),
                            wi: (mat.specular * intensity) as f32,
                            lv: v[2] as f32,
                        }
                    })
                    .collect(),
                ambient: cp.map(|c| (c * scene.ambient) as f32),
                exponent: mat.exponent as f32,
            };
            objects.push(Object32 {
                positions,
                normals,
                triangles,
                m: to_f32(&m),
                t,
                nm: to_f32(&nm),
                lighting,
                two_sided: o.two_sided,
            });
        }
        Ok(Scene32 {
            width: scene.width as usize,
            height: scene.height as usize,
            scale: (scene.height as f64 / view_height) as f32,
            objects,
            gamma: scene.gamma,
        })
    }
}

type Mesh32 = (Vec<[f32; 3]>, Vec<[f32; 3]>, Vec<[u32; 3]>);

/// An indexed f32 mesh with one normal per vertex, as the core's conversion makes it: the
/// computed methods give one normal per position, `File` one vertex per distinct
/// (position, normal) pair.
fn mesh32(mesh: &phong_sim::scene::Mesh, method: NormalMethod) -> Result<Mesh32, String> {
    let f = |v: [f64; 3]| v.map(|c| c as f32);
    let tris = mesh.triangles();
    if method != NormalMethod::File {
        let normals = mesh.vertex_normals(method)?;
        let triangles = tris.iter().map(|t| t.map(|c| c.v)).collect();
        return Ok((
            mesh.positions.iter().map(|&p| f(p)).collect(),
            normals.into_iter().map(f).collect(),
            triangles,
        ));
    }
    let mut index = std::collections::HashMap::new();
    let (mut positions, mut normals, mut triangles) = (Vec::new(), Vec::new(), Vec::new());
    for t in &tris {
        let mut out = [0u32; 3];
        for (k, c) in t.iter().enumerate() {
            let n = c.n.ok_or("a corner has no normal")?;
            let next = index.len() as u32;
            out[k] = *index.entry((c.v, n)).or_insert_with(|| {
                positions.push(f(mesh.positions[c.v as usize]));
                normals.push(f(mesh.normals[n as usize]));
                next
            });
        }
        triangles.push(out);
    }
    Ok((positions, normals, triangles))
}

/// What one frame drew.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counts {
    /// Pixels shaded and written (overdraw counts twice).
    pub pixels: u32,
    /// Triangles that reached the span loop.
    pub triangles: u32,
}

/// The f32 renderer of one scene, with its scratch and its rgba8 picture (alpha 255 where a
/// triangle wrote, so a caller that clears to zero first gets the coverage too).
pub struct Renderer32<M, E> {
    scene: Scene32,
    encode: E,
    screen: Vec<[f32; 2]>,
    vnormal: Vec<[f32; 3]>,
    /// The picture, row-major.
    pub image: Vec<[u8; 4]>,
    _m: core::marker::PhantomData<M>,
}

impl<M: Maths, E: Encode> Renderer32<M, E> {
    /// A renderer of `scene` with gamma encoder `encode`.
    pub fn new(scene: Scene32, encode: E) -> Self {
        let n = scene.width * scene.height;
        Renderer32 {
            scene,
            encode,
            screen: Vec::new(),
            vnormal: Vec::new(),
            image: vec![[0; 4]; n],
            _m: core::marker::PhantomData,
        }
    }

    /// The scene drawn.
    pub fn scene(&self) -> &Scene32 {
        &self.scene
    }

    /// Draws one frame (without clearing).
    pub fn render(&mut self) -> Counts {
        let mut counts = Counts::default();
        let (w, h) = (self.scene.width, self.scene.height);
        let (cx, cy, k) = (w as f32 * 0.5, h as f32 * 0.5, self.scene.scale);
        for o in &self.scene.objects {
            // Per vertex: to view space, project; normals to view space and unit length.
            self.screen.clear();
            self.vnormal.clear();
            for (p, n) in o.positions.iter().zip(&o.normals) {
                let v = mat_vec(&o.m, *p);
                self.screen
                    .push([cx + (v[0] + o.t[0]) * k, cy - (v[1] + o.t[1]) * k]);
                let nv = mat_vec(&o.nm, *n);
                let nn = dot(nv, nv);
                let s = if nn > 0.0 { M::rsqrt(nn) } else { 0.0 };
                self.vnormal.push(nv.map(|c| c * s));
            }
            for tri in &o.triangles {
                let p = tri.map(|i| self.screen[i as usize]);
                let mut n = tri.map(|i| self.vnormal[i as usize]);
                // Doubled signed area; front faces (counter-clockwise) are negative, y down.
                let area = (p[1][0] - p[0][0]) * (p[2][1] - p[0][1])
                    - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]);
                if area == 0.0 || (area > 0.0 && !o.two_sided) {
                    continue;
                }
                if area > 0.0 {
                    n = n.map(|v| v.map(|c| -c));
                }
                counts.triangles += 1;
                counts.pixels +=
                    triangle::<M, E>(&mut self.image, w, h, &o.lighting, &self.encode, p, n, area);
            }
        }
        counts
    }
}

/// Scan-converts and shades one triangle; returns the pixels written.
#[allow(
    clippy::too_many_arguments,
    reason = "one call site; a struct would only rename them"
)]
#[inline]
fn triangle<M: Maths, E: Encode>(
    image: &mut [[u8; 4]],
    w: usize,
    h: usize,
    lighting: &Lighting32,
    encode: &E,
    p: [[f32; 2]; 3],
    n: [[f32; 3]; 3],
    area: f32,
) -> u32 {
    // Screen-space plane of each normal component: value at p0 and gradients.
    let (e1, e2) = (
        [p[1][0] - p[0][0], p[1][1] - p[0][1]],
        [p[2][0] - p[0][0], p[2][1] - p[0][1]],
    );
    let inv = 1.0 / area;
    let mut gx = [0.0f32; 3];
    let mut gy = [0.0f32; 3];
    for c in 0..3 {
        let (d1, d2) = (n[1][c] - n[0][c], n[2][c] - n[0][c]);
        gx[c] = (d1 * e2[1] - d2 * e1[1]) * inv;
        gy[c] = (d2 * e1[0] - d1 * e2[0]) * inv;
    }
    let mut v = [0usize, 1, 2];
    v.sort_unstable_by(|&a, &b| p[a][1].total_cmp(&p[b][1]));
    let [top, mid, bot] = v.map(|i| p[i]);
    let slope = |a: [f32; 2], b: [f32; 2]| {
        if b[1] > a[1] {
            (b[0] - a[0]) / (b[1] - a[1])
        } else {
            0.0
        }
    };
    let (s_long, s_top, s_bot) = (slope(top, bot), slope(top, mid), slope(mid, bot));
    let j0 = ((top[1] - 0.5).ceil().max(0.0)) as usize;
    let j1 = ((bot[1] - 0.5).ceil().max(0.0) as usize).min(h);
    let mut pixels = 0;
    for j in j0..j1 {
        let yc = j as f32 + 0.5;
        let xa = top[0] + (yc - top[1]) * s_long;
        let xb = if yc < mid[1] {
            top[0] + (yc - top[1]) * s_top
        } else {
            mid[0] + (yc - mid[1]) * s_bot
        };
        let (xl, xr) = if xa < xb { (xa, xb) } else { (xb, xa) };
        let i0 = ((xl - 0.5).ceil().max(0.0)) as usize;
        let i1 = ((xr - 0.5).ceil().max(0.0) as usize).min(w);
        if i0 >= i1 {
            continue;
        }
        let (dx, dy) = (i0 as f32 + 0.5 - p[0][0], yc - p[0][1]);
        let mut nx = n[0][0] + gx[0] * dx + gy[0] * dy;
        let mut ny = n[0][1] + gx[1] * dx + gy[1] * dy;
        let mut nz = n[0][2] + gx[2] * dx + gy[2] * dy;
        for px in &mut image[j * w + i0..j * w + i1] {
            let s = lighting.shade::<M>([nx, ny, nz]);
            *px = [encode.code(s[0]), encode.code(s[1]), encode.code(s[2]), 255];
            nx += gx[0];
            ny += gx[1];
            nz += gx[2];
        }
        pixels += (i1 - i0) as u32;
    }
    pixels
}
