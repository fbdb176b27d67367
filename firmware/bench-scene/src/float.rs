//! The competitor: the same Phong shader in `f32` (soft float on Cortex-M0, the FPU on
//! Cortex-M4F), over exactly the spans the core drew.
//!
//! Same formula as the core's: one directional light, orthographic `V = (0, 0, 1)`,
//! `S_c = Cp_c d + Cp_c max(0, N.L) + W max(0, R.V)^n` (specular only where `N.L > 0`),
//! the interpolated normal renormalised per pixel (`1 / sqrt(N.N)`), the light-frame
//! `R.V = 2 (N.L)(N.V) - L.V`, `x^n` by repeated squaring, and the core's own compensation
//! tables for gamma (so the ratio compares the shading arithmetic only). Written the way an
//! `f32` programmer would: the normal's three components stepped per pixel, the dot products
//! taken per pixel.
//!
//! The spans come from a core draw of the same patch with a [`Trace`] that records each
//! triangle's snapped screen corners and each span; the normal's plane equations are set up
//! per triangle in `f32` (not timed), its start per span and its steps per pixel (timed).

use crate::case::{codes_for, Case, Clock, Outcome};
use crate::fnv1a;
use crate::scene::{settings, AMBIENT, LIGHT};
use phong::trace::{Trace, TriangleTrace};
use phong::{
    Canvas, Compensation, Fast, Frame, Framebuffer, Material, Object, PixelFormat, Shading, Stats,
};

const MAX_TRIS: usize = 4;
const MAX_SPANS: usize = 64;

#[derive(Clone, Copy, Default)]
struct SpanRec {
    tri: u8,
    y: u16,
    x0: u16,
    len: u16,
}

/// Records the triangles and spans of a draw.
struct Recorder {
    tris: [Option<TriangleTrace>; MAX_TRIS],
    ntri: usize,
    spans: [SpanRec; MAX_SPANS],
    n: usize,
}

impl Trace for Recorder {
    fn triangle(&mut self, t: &TriangleTrace) {
        assert!(self.ntri < MAX_TRIS, "too many triangles for the f32 bench");
        self.tris[self.ntri] = Some(*t);
        self.ntri += 1;
    }
    fn pixel(&mut self, x: u16, y: u16) {
        let tri = (self.ntri - 1) as u8;
        if self.n > 0 {
            let last = &mut self.spans[self.n - 1];
            if last.tri == tri && last.y == y && last.x0 + last.len == x {
                last.len += 1;
                return;
            }
        }
        assert!(self.n < MAX_SPANS, "too many spans for the f32 bench");
        self.spans[self.n] = SpanRec {
            tri,
            y,
            x0: x,
            len: 1,
        };
        self.n += 1;
    }
}

/// `sqrt`: the FPU's `vsqrt.f32` where there is one, else `libm`'s (correctly rounded both).
#[inline(always)]
fn sqrt(x: f32) -> f32 {
    #[cfg(all(target_arch = "arm", target_abi = "eabihf"))]
    {
        // The `sreg` operand class needs a target feature stable Rust cannot name here, so
        // the value goes through s0 by hand (two `vmov`s more than a compiler would emit).
        let r: u32;
        // SAFETY: register-to-register FPU instructions only; s0 is declared clobbered.
        unsafe {
            core::arch::asm!(
                "vmov s0, {x}",
                "vsqrt.f32 s0, s0",
                "vmov {r}, s0",
                x = in(reg) x.to_bits(),
                r = out(reg) r,
                out("s0") _,
                options(pure, nomem, nostack),
            )
        };
        f32::from_bits(r)
    }
    #[cfg(not(all(target_arch = "arm", target_abi = "eabihf")))]
    {
        libm::sqrtf(x)
    }
}

/// `x^n` by repeated squaring.
#[inline(always)]
fn powi(mut x: f32, mut n: u32) -> f32 {
    let mut r = 1.0;
    while n > 0 {
        if n & 1 == 1 {
            r *= x;
        }
        x *= x;
        n >>= 1;
    }
    r
}

/// The per-draw constants.
struct Consts {
    l: [f32; 3],
    lv: f32,
    cp: [f32; 3],
    amb: [f32; 3],
    w: f32,
    n: u32,
}

/// A normal component's plane over the screen (pixels, y down).
#[derive(Clone, Copy, Default)]
struct Plane {
    a0: f32,
    x0: f32,
    y0: f32,
    gx: f32,
    gy: f32,
}

impl Plane {
    fn new(x: [f32; 3], y: [f32; 3], a: [f32; 3]) -> Plane {
        let (dx1, dx2, dy1, dy2) = (x[1] - x[0], x[2] - x[0], y[1] - y[0], y[2] - y[0]);
        let (da1, da2) = (a[1] - a[0], a[2] - a[0]);
        let area = dx1 * dy2 - dx2 * dy1;
        Plane {
            a0: a[0],
            x0: x[0],
            y0: y[0],
            gx: (da1 * dy2 - da2 * dy1) / area,
            gy: (da2 * dx1 - da1 * dx2) / area,
        }
    }
    #[inline(always)]
    fn at(&self, x: f32, y: f32) -> f32 {
        self.a0 + self.gx * (x - self.x0) + self.gy * (y - self.y0)
    }
}

fn ratio(r: phong::Ratio) -> f32 {
    r.to_bits() as f32 / 16_777_216.0
}

fn consts<F: PixelFormat>(m: &Material) -> Consts {
    let d = LIGHT.direction.map(|c| c.to_bits() as f32);
    let len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    let l = d.map(|c| c / len);
    let mut cp = m.color.map(ratio);
    if F::CHANNELS == 1 {
        cp[0] = 0.2126 * cp[0] + 0.7152 * cp[1] + 0.0722 * cp[2];
    }
    let a = ratio(AMBIENT);
    Consts {
        l,
        lv: l[2],
        cp,
        amb: cp.map(|c| c * a),
        w: ratio(m.specular),
        n: m.exponent as u32,
    }
}

/// Shades one span of `len` pixels from normal `n`, stepping by `d`, into `out`.
#[inline(always)]
fn shade_span<F: PixelFormat>(
    k: &Consts,
    comp: [&Compensation; 3],
    mut n: [f32; 3],
    d: [f32; 3],
    out: &mut [u8],
) {
    for px in out.chunks_exact_mut(F::BYTES) {
        let nn = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
        let inv = 1.0 / sqrt(nn);
        let nl = (n[0] * k.l[0] + n[1] * k.l[1] + n[2] * k.l[2]) * inv;
        let mut s = k.amb;
        if nl > 0.0 {
            let nv = n[2] * inv;
            for (sc, cp) in s.iter_mut().zip(k.cp).take(F::CHANNELS) {
                *sc += cp * nl;
            }
            let rv = 2.0 * nl * nv - k.lv;
            if rv > 0.0 {
                let t = k.w * powi(rv, k.n);
                for sc in s.iter_mut().take(F::CHANNELS) {
                    *sc += t;
                }
            }
        }
        let mut codes = [0u8; 3];
        for c in 0..F::CHANNELS {
            codes[c] = comp[c].code((s[c] * 16_777_216.0) as u32);
        }
        F::store(F::pack(codes), px);
        for c in 0..3 {
            n[c] += d[c];
        }
    }
}

/// Renders a patch case in `f32` (see the module docs).
#[inline(never)]
pub fn render<F: PixelFormat>(
    case: &Case,
    material: &Material,
    buf: &mut [u8],
    clock: &mut impl Clock,
) -> Outcome {
    let def = case.scene.def();
    let (w, h) = (def.width, def.height);
    let lights = [LIGHT];
    let frame = Frame::new(&settings(case.scene, &def, &lights)).expect("frame set-up");
    let object = Object {
        mesh: def.mesh,
        transform: def.transform,
        material,
        two_sided: false,
    };

    // The core's spans (any model gives the same; faceted is the cheapest).
    let mut rec = Recorder {
        tris: [None; MAX_TRIS],
        ntri: 0,
        spans: [SpanRec::default(); MAX_SPANS],
        n: 0,
    };
    {
        let fb = Framebuffer::<F>::new(buf, w, h).expect("framebuffer too small");
        let mut canvas = Canvas::new(fb, codes_for::<F>(), None).expect("canvas");
        canvas
            .draw_traced::<Fast, _>(&frame, &object, Shading::Faceted, &mut rec)
            .expect("draw");
    }

    // Per triangle: the view-space corner normals (the patch's transform and view are the
    // identity) made unit, and their screen planes.
    let k = consts::<F>(material);
    let mut planes = [[Plane::default(); 3]; MAX_TRIS];
    for (t, tr) in rec.tris.iter().take(rec.ntri).enumerate() {
        let tr = tr.as_ref().expect("recorded");
        let x = tr.screen.map(|p| p[0] as f32 / 256.0);
        let y = tr.screen.map(|p| p[1] as f32 / 256.0);
        let nrm = tr.corners.map(|i| {
            let v = def.mesh.normals[i as usize].map(|c| c.to_bits() as f32 / 1_073_741_824.0);
            let len = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
            v.map(|c| c / len)
        });
        for c in 0..3 {
            planes[t][c] = Plane::new(x, y, nrm.map(|n| n[c]));
        }
    }

    let codes = codes_for::<F>();
    let comp = [codes.r, codes.g, codes.b];
    let stride = w as usize * F::BYTES;
    let bytes = &mut buf[..stride * h as usize];
    bytes.fill(0);
    let mut stats = Stats::default();
    let t0 = clock.now();
    for _ in 0..case.repeats {
        for s in rec.spans.iter().take(rec.n) {
            let p = &planes[s.tri as usize];
            let (cx, cy) = (s.x0 as f32 + 0.5, s.y as f32 + 0.5);
            let n0 = [p[0].at(cx, cy), p[1].at(cx, cy), p[2].at(cx, cy)];
            let d = [p[0].gx, p[1].gx, p[2].gx];
            let start = s.y as usize * stride + s.x0 as usize * F::BYTES;
            shade_span::<F>(
                &k,
                comp,
                n0,
                d,
                &mut bytes[start..start + s.len as usize * F::BYTES],
            );
        }
    }
    let t1 = clock.now();
    for s in rec.spans.iter().take(rec.n) {
        stats.pixels += s.len as u32 * case.repeats;
        stats.spans += case.repeats;
    }
    stats.triangles = rec.ntri as u32 * case.repeats;
    stats.drawn = stats.triangles;
    Outcome {
        ticks: t1 - t0,
        stats,
        checksum: fnv1a(bytes),
    }
}
