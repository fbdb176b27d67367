//! Faceted and Warnock shading: one shade per triangle, computed once in `source`, so the
//! span loop only stores a constant.

use super::{encode, toward_eye, Compensations, Drawn, Lighting, Shader, Source};
use crate::frame::{Frame, V_ORTHO};
use crate::pixels::PixelFormat;
use crate::raster::plane::Move;

/// A shade per triangle, at its centroid, with its own normal.
/// `N`: the lights' room ([`Lighting`]).
pub(crate) struct ConstantShader<'a, F: PixelFormat, const N: usize> {
    lighting: Lighting<N>,
    codes: Compensations<'a>,
    perspective: bool,
    /// Warnock's depth cue: `[near, far]` distances, Q.16.
    cue: Option<(i64, i64)>,
    raw: F::Raw,
}

impl<'a, F: PixelFormat, const N: usize> ConstantShader<'a, F, N> {
    pub fn new(
        frame: &Frame,
        lighting: Lighting<N>,
        codes: Compensations<'a>,
        warnock: bool,
    ) -> Self {
        ConstantShader {
            lighting,
            codes,
            perspective: frame.is_perspective(),
            cue: warnock.then_some((frame.depth_near, frame.depth_far)),
            raw: F::Raw::default(),
        }
    }
}

impl<F: PixelFormat, const N: usize> Shader<F> for ConstantShader<'_, F, N> {
    fn source(&mut self, src: &Source<'_>) {
        let centroid: [i64; 3] =
            core::array::from_fn(|i| (src.pos[0][i] + src.pos[1][i] + src.pos[2][i]) / 3);
        let v = if self.perspective {
            toward_eye(&centroid)
        } else {
            V_ORTHO
        };
        let mut s = self.lighting.point(F::CHANNELS, &src.face, &v);
        if let Some((near, far)) = self.cue {
            // cue = 1 - t/2, t = clamp((dist - near) / (far - near), 0, 1), in Q.30.
            let dist = -centroid[2] as i128;
            let t = (((dist - near as i128) << 30) / (far - near) as i128).clamp(0, 1 << 30);
            let cue = (1u64 << 30) - (t as u64 >> 1);
            s = s.map(|c| (c * cue) >> 30);
        }
        self.raw = encode::<F>(&self.codes, &s);
    }

    fn setup(&mut self, _d: &Drawn<'_>) {}

    #[inline(always)]
    fn go(&mut self, _m: Move) {}

    #[inline(always)]
    fn begin(&mut self, _k: i32, _n: u32) {}

    #[inline(always)]
    fn next(&mut self) -> F::Raw {
        self.raw
    }
}
