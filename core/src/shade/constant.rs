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

/// Warnock's depth fraction `clamp(((dist - near) << 30) / (far - near), 0, 2^30)`, the
/// quotient truncated as in `i128` words, for `near < far` (a frame's depth range). Below
/// `near` it is 0 and past `far` 2^30 without a division; between them the numerator is
/// below `(far - near) 2^30`, so in 64-bit words wherever the distance past `near` is below
/// 2^34 (every frame's: its depth range is two `Coord`s). (The `i128` division was about
/// 3 300 instructions a triangle on Cortex-M0, `__divti3`.)
fn cue_fraction(dist: i128, near: i64, far: i64) -> i128 {
    let (d, r) = (dist - near as i128, (far - near) as i128);
    if d <= 0 {
        0
    } else if d >= r {
        1 << 30
    } else if d < 1 << 34 {
        // 0 < d < r: the quotient is below 2^30, and d 2^30 below 2^64.
        (((d as u64) << 30) / r as u64) as i128
    } else {
        (d << 30) / r
    }
}

impl<F: PixelFormat, const N: usize> Shader<F> for ConstantShader<'_, F, N> {
    type Run = ();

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
            let t = cue_fraction(dist, near, far);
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
    fn next(&mut self, _: &mut ()) -> F::Raw {
        self.raw
    }
}

#[cfg(test)]
mod tests {
    use super::cue_fraction;

    /// `cue_fraction` is the `i128` expression it replaces, for distances before, inside and
    /// past depth ranges of every size, at their ends and a unit either side, and seeded ones.
    #[test]
    fn cue_fraction_is_the_wide_quotient() {
        let want = |dist: i128, near: i64, far: i64| {
            (((dist - near as i128) << 30) / (far - near) as i128).clamp(0, 1 << 30)
        };
        let mut x = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || crate::math::xorshift64(&mut x);
        let ranges = [
            (0i64, 1i64),
            (-1, 0),
            (8 << 16, 12 << 16),
            (i32::MIN as i64, i32::MAX as i64),
            (i32::MAX as i64 - 1, i32::MAX as i64),
            (-(1 << 20), 1 << 31),
        ];
        for (near, far) in ranges {
            let (n, f) = (near as i128, far as i128);
            for dist in [
                n - 1,
                n,
                n + 1,
                (n + f) / 2,
                f - 1,
                f,
                f + 1,
                n - (1 << 40),
                f + (1 << 40),
            ] {
                assert_eq!(
                    cue_fraction(dist, near, far),
                    want(dist, near, far),
                    "{dist} {near} {far}"
                );
            }
            for _ in 0..20_000 {
                let w = next();
                let dist = n + ((w as i64) >> (w >> 58)) as i128;
                assert_eq!(
                    cue_fraction(dist, near, far),
                    want(dist, near, far),
                    "{dist} {near} {far}"
                );
            }
        }
    }
}
