//! Stage 5: output. Clamping, gray8 luminance, gamma and display codes, background codes.
#![allow(clippy::float_arithmetic, reason = "the reference is f64 by design")]

use crate::scene::PixelFormat;

/// Rec. 709 luminance weights of the contract.
pub const LUMA: [f64; 3] = [0.2126, 0.7152, 0.0722];

/// `min(1, max(0, s))` (NaN gives 0).
pub fn clamp01(s: f64) -> f64 {
    if s > 0.0 {
        s.min(1.0)
    } else {
        0.0
    }
}

/// The clamped linear intensity of a shade `s`: per channel `clamp01(s_c)`; gray8 takes the
/// luminance of the unclamped `s`, clamps it, and puts it in all three channels.
pub fn linear(s: [f64; 3], format: PixelFormat) -> [f64; 3] {
    match format {
        PixelFormat::Gray8 => [clamp01(LUMA[0] * s[0] + LUMA[1] * s[1] + LUMA[2] * s[2]); 3],
        PixelFormat::Rgb888 | PixelFormat::Rgb565 => s.map(clamp01),
    }
}

/// Round to nearest, halves up (toward +infinity), exactly: `floor(x)`, plus one when
/// `x - floor(x) >= 0.5` (no `x + 0.5` rounding).
pub fn round_half_up(x: f64) -> f64 {
    let f = x.floor();
    if x - f >= 0.5 {
        f + 1.0
    } else {
        f
    }
}

/// The display code `round(c^(1 / gamma) * max)` of a linear intensity (clamped to 0..=1
/// first), rounding halves up.
pub fn encode(c: f64, gamma: f64, max: u8) -> u8 {
    let x = clamp01(c).powf(1.0 / gamma) * f64::from(max);
    // 0 <= x <= max, so the cast is exact.
    round_half_up(x) as u8
}

/// The largest code of each channel: 255 (rgb888, gray8) or 31, 63, 31 (rgb565).
pub fn code_max(format: PixelFormat) -> [u8; 3] {
    match format {
        PixelFormat::Rgb888 | PixelFormat::Gray8 => [255; 3],
        PixelFormat::Rgb565 => [31, 63, 31],
    }
}

/// The display codes of a linear intensity `c` (as [`linear`] makes it; gray8 reads `c[0]`
/// and repeats its code in all three).
pub fn codes(c: [f64; 3], gamma: f64, format: PixelFormat) -> [u8; 3] {
    let m = code_max(format);
    match format {
        PixelFormat::Gray8 => [encode(c[0], gamma, m[0]); 3],
        PixelFormat::Rgb888 | PixelFormat::Rgb565 => [
            encode(c[0], gamma, m[0]),
            encode(c[1], gamma, m[1]),
            encode(c[2], gamma, m[2]),
        ],
    }
}

/// The background's codes in the format's units: rgb888 as given, rgb565 its top bits
/// (`r >> 3`, `g >> 2`, `b >> 3`), gray8 `background[0]` in all three.
pub fn background_codes(background: [u8; 3], format: PixelFormat) -> [u8; 3] {
    let [r, g, b] = background;
    match format {
        PixelFormat::Rgb888 => background,
        PixelFormat::Rgb565 => [r >> 3, g >> 2, b >> 3],
        PixelFormat::Gray8 => [r; 3],
    }
}
