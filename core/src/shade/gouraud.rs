//! Gouraud shading: the contract's shade at each vertex, clamped to 0..=1, interpolated
//! linearly in screen space. The span loop steps one Q2.30 value per channel (2^-31 a step:
//! a 4096-pixel span drifts by under 2^-19, far below an 8-bit code).

use super::{encode32, toward_eye, Compensations, Drawn, Lighting, Shader, Source};
use crate::frame::{Frame, V_ORTHO};
use crate::pixels::PixelFormat;
use crate::raster::plane::{Move, Plane, Walk, G};
use crate::raster::span::Linear;

/// `N`: the lights' room ([`Lighting`]).
pub(crate) struct GouraudShader<'a, F: PixelFormat, const N: usize> {
    lighting: Lighting<N>,
    codes: Compensations<'a>,
    perspective: bool,
    /// Clamped vertex shades of the source triangle, Q2.30, per channel.
    corner: [[i64; 3]; 3],
    planes: [Walk; 3],
    /// Each channel's step per pixel, the same on every span of the triangle.
    step: [i32; 3],
    _f: core::marker::PhantomData<F>,
}

/// The pixel loop's steppers ([`Shader::Run`]: a local of the loop, not the shader's fields,
/// which the loop would store back every pixel), one a channel, wrapping
/// ([`crate::raster::span::Accum`]): at a covered pixel a channel is in 0..=2^30, far inside
/// an `i32`.
#[derive(Clone, Copy)]
pub(crate) struct GouraudRun([Linear<i32>; 3]);

impl<'a, F: PixelFormat, const N: usize> GouraudShader<'a, F, N> {
    pub fn new(frame: &Frame, lighting: Lighting<N>, codes: Compensations<'a>) -> Self {
        GouraudShader {
            lighting,
            codes,
            perspective: frame.is_perspective(),
            corner: [[0; 3]; 3],
            planes: [Walk::default(); 3],
            step: [0; 3],
            _f: core::marker::PhantomData,
        }
    }
}

impl<F: PixelFormat, const N: usize> Shader<F> for GouraudShader<'_, F, N> {
    type Run = GouraudRun;

    fn source(&mut self, src: &Source<'_>) {
        for k in 0..3 {
            let v = if self.perspective {
                toward_eye(src.pos[k])
            } else {
                V_ORTHO
            };
            let s = self.lighting.point(F::CHANNELS, &src.normals[k], &v);
            for (corner, sc) in self.corner.iter_mut().zip(s) {
                // Clamp to 0..=1 (Q8.24), then widen to Q2.30 for stepping.
                corner[k] = (sc.min(1 << 24) as i64) << 6;
            }
        }
    }

    fn solid(&self, d: &Drawn<'_>) -> Option<F::Raw> {
        let whole = d.whole();
        // Equal corner values make exactly constant planes (zero gradients), so every pixel
        // is the corners' shade. Only for the whole triangle: a clipped piece's corners are
        // weighed from these, rounded, and may differ by an LSB.
        let flat = |c: &[i64; 3]| c[0] == c[1] && c[0] == c[2];
        let level = |c: usize| (self.corner[c][0] >> 6) as u32;
        (whole && self.corner[..F::CHANNELS].iter().all(flat))
            .then(|| encode32::<F>(&self.codes, level(0), level(1), level(2)))
    }

    fn setup(&mut self, d: &Drawn<'_>) {
        let anchor = d.basis.anchor();
        for c in 0..F::CHANNELS {
            let a = d.corners(self.corner[c]);
            let p = Plane::new(&d.basis, a);
            self.planes[c].start(&p, anchor);
            // A span of two or more pixels inside the triangle changes by at most 1.0 a pixel.
            self.step[c] = (p.step_x(1 << (30 + G)) >> G) as i32;
        }
    }

    #[inline(always)]
    fn go(&mut self, m: Move) {
        // (Each plane written out: see `crate::math::map3`.)
        let [a, b, c] = &mut self.planes;
        a.go(m);
        if F::CHANNELS == 3 {
            b.go(m);
            c.go(m);
        }
    }

    #[inline(always)]
    fn begin(&mut self, k: i32, _n: u32) -> GouraudRun {
        let start = |c: usize| Linear::new(self.planes[c].at(k, 0, 1 << 30) as i32, self.step[c]);
        let mut ch = [Linear::default(); 3];
        ch[0] = start(0);
        if F::CHANNELS == 3 {
            (ch[1], ch[2]) = (start(1), start(2));
        }
        GouraudRun(ch)
    }

    #[inline(always)]
    fn next(&mut self, run: &mut GouraudRun) -> F::Raw {
        // Per channel, written out (no zeroed array per pixel: the Cortex-M0 build spent a
        // `memclr` call on it).
        // Q2.30 in 0..=1 (the planes clamp their start values there) to Q8.24: a `u32`.
        let level = |ch: &mut Linear<i32>| {
            let v = (ch.v.max(0) >> 6) as u32;
            ch.step();
            v
        };
        let [r, g, b] = &mut run.0;
        if F::CHANNELS == 1 {
            encode32::<F>(&self.codes, level(r), 0, 0)
        } else {
            encode32::<F>(&self.codes, level(r), level(g), level(b))
        }
    }
}
