//! Where pixels go: the pixel formats, the crate's own framebuffer (direct row writes), and
//! any `embedded-graphics` [`DrawTarget`](embedded_graphics_core::draw_target::DrawTarget)
//! (one `fill_contiguous` per span, what display drivers such as `mipidsi` stream best).

mod display;
mod framebuffer;

pub use display::DisplayTarget;
pub use framebuffer::{BufferTooSmall, Framebuffer};

use embedded_graphics_core::pixelcolor::PixelColor;
use embedded_graphics_core::pixelcolor::{
    Gray8 as EgGray8, Rgb565 as EgRgb565, Rgb888 as EgRgb888,
};

/// A pixel format: how many channels are shaded, their display-code depths, and how codes
/// are packed and stored.
///
/// A type parameter of the draw: each format has its own span loops, so it costs no branch
/// per pixel. What a format costs, Phong fast, instructions a pixel (`firmware/bench.sh`,
/// span loop): Cortex-M0 Rgb565 193.00, Rgb888 220.88, Gray8 153.26; Cortex-M4F 138.56,
/// 160.98, 112.97 (every model in [`crate::Shading`]'s docs). Gray8 shades one channel
/// instead of three.
///
/// ```
/// use phong::{Gray8, PixelFormat, Rgb565Be, Rgb565Le, Rgb888};
/// assert_eq!([Rgb565Be::BYTES, Rgb565Le::BYTES, Rgb888::BYTES, Gray8::BYTES], [2, 2, 3, 1]);
/// let red = Rgb565Be::pack([31, 0, 0]);
/// let mut out = [0u8; 2];
/// Rgb565Be::store(red, &mut out);
/// assert_eq!(out, [0xf8, 0x00]);
/// assert_eq!(Rgb565Le::unpack(red), [31, 0, 0]);
/// ```
pub trait PixelFormat {
    /// A packed pixel.
    type Raw: Copy + Default + PartialEq + core::fmt::Debug;
    /// The embedded-graphics colour type it converts to.
    type Color: PixelColor;
    /// Channels shaded per pixel: 3, or 1 for gray (luminance is shaded directly).
    const CHANNELS: usize;
    /// Largest display code per channel (`M` of the contract); gray uses the first.
    const MAX_CODES: [u8; 3];
    /// Bytes per pixel in a framebuffer.
    const BYTES: usize;
    /// The packed codes `[0, 0, 0]` (black): what a `const` table of pixels starts as
    /// ([`crate::DiffuseTable::new`]).
    const ZERO: Self::Raw;
    /// Packs display codes (gray: `codes[0]`).
    fn pack(codes: [u8; 3]) -> Self::Raw;
    /// Unpacks to display codes (gray: all three equal).
    fn unpack(raw: Self::Raw) -> [u8; 3];
    /// Stores a pixel into `BYTES` bytes.
    fn store(raw: Self::Raw, out: &mut [u8]);
    /// Loads a pixel from `BYTES` bytes.
    fn load(bytes: &[u8]) -> Self::Raw;
    /// The embedded-graphics colour.
    fn color(raw: Self::Raw) -> Self::Color;
    /// The packed form of a contract background (8-bit codes; rgb565 keeps the top bits).
    fn background(rgb: [u8; 3]) -> Self::Raw;
}

/// 16-bit 5/6/5, stored big-endian: what SPI panels such as the ST7789 expect on the wire.
///
/// 2 bytes a pixel; compensation tables of 5 and 6 bits ([`crate::Compensations::rgb565`],
/// 4104 bytes). Phong fast: 193.00 instructions a pixel on Cortex-M0, 138.56 on Cortex-M4F
/// (`firmware/bench.sh`, span loop; the benchmark's Rgb565 figures are for this order).
#[derive(Clone, Copy, Debug, Default)]
pub struct Rgb565Be;
/// 16-bit 5/6/5, stored little-endian (native on Cortex-M), and the format a `DrawTarget`
/// of `Rgb565` shades in ([`ColorFormat`]). 2 bytes a pixel, the same tables as
/// [`Rgb565Be`]; its span loops are not measured separately.
#[derive(Clone, Copy, Debug, Default)]
pub struct Rgb565Le;
/// 24-bit 8/8/8. 3 bytes a pixel, one 8-bit compensation table (2052 bytes). Phong fast:
/// 259.03 instructions a pixel on Cortex-M0, 211.08 on Cortex-M4F (`firmware/bench.sh`, span
/// loop).
#[derive(Clone, Copy, Debug, Default)]
pub struct Rgb888;
/// 8-bit luminance (`0.2126 R + 0.7152 G + 0.0722 B` of the unclamped shade).
/// 1 byte a pixel, one 8-bit compensation table (2052 bytes). Phong fast: 177.82 instructions
/// a pixel on Cortex-M0, 152.05 on Cortex-M4F (`firmware/bench.sh`, span loop).
#[derive(Clone, Copy, Debug, Default)]
pub struct Gray8;

#[inline(always)]
const fn pack565(c: [u8; 3]) -> u16 {
    ((c[0] as u16) << 11) | ((c[1] as u16) << 5) | c[2] as u16
}

#[inline(always)]
const fn unpack565(v: u16) -> [u8; 3] {
    [(v >> 11) as u8, ((v >> 5) & 63) as u8, (v & 31) as u8]
}

macro_rules! rgb565 {
    ($t:ty, $to:ident, $from:ident, $big:expr) => {
        impl PixelFormat for $t {
            type Raw = u16;
            type Color = EgRgb565;
            const CHANNELS: usize = 3;
            const MAX_CODES: [u8; 3] = [31, 63, 31];
            const BYTES: usize = 2;
            const ZERO: u16 = 0;
            #[inline(always)]
            fn pack(codes: [u8; 3]) -> u16 {
                pack565(codes)
            }
            fn unpack(raw: u16) -> [u8; 3] {
                unpack565(raw)
            }
            #[inline(always)]
            fn store(raw: u16, out: &mut [u8]) {
                if crate::math::THUMB1 {
                    // Byte by byte on ARMv6-M, which has no unaligned halfword store: the
                    // array of `to_be_bytes` was a byte reverse and two shifts there, and
                    // the Phong fast loop's registers with it 12 instructions a pixel worse
                    // (Gouraud 3). (On Cortex-M4F the array's `rev16` and one store are
                    // shorter: this form cost its Phong fast loop 1.3 a pixel.)
                    let first = if $big { raw >> 8 } else { raw };
                    let second = if $big { raw } else { raw >> 8 };
                    out[0] = first as u8;
                    out[1] = second as u8;
                } else {
                    out[..2].copy_from_slice(&raw.$to());
                }
            }
            fn load(b: &[u8]) -> u16 {
                u16::$from([b[0], b[1]])
            }
            fn color(raw: u16) -> EgRgb565 {
                let c = unpack565(raw);
                EgRgb565::new(c[0], c[1], c[2])
            }
            fn background(rgb: [u8; 3]) -> u16 {
                pack565([rgb[0] >> 3, rgb[1] >> 2, rgb[2] >> 3])
            }
        }
    };
}
rgb565!(Rgb565Be, to_be_bytes, from_be_bytes, true);
rgb565!(Rgb565Le, to_le_bytes, from_le_bytes, false);

impl PixelFormat for Rgb888 {
    type Raw = [u8; 3];
    type Color = EgRgb888;
    const CHANNELS: usize = 3;
    const MAX_CODES: [u8; 3] = [255; 3];
    const BYTES: usize = 3;
    const ZERO: [u8; 3] = [0; 3];
    #[inline(always)]
    fn pack(codes: [u8; 3]) -> [u8; 3] {
        codes
    }
    fn unpack(raw: [u8; 3]) -> [u8; 3] {
        raw
    }
    #[inline(always)]
    fn store(raw: [u8; 3], out: &mut [u8]) {
        out[..3].copy_from_slice(&raw);
    }
    fn load(b: &[u8]) -> [u8; 3] {
        [b[0], b[1], b[2]]
    }
    fn color(raw: [u8; 3]) -> EgRgb888 {
        EgRgb888::new(raw[0], raw[1], raw[2])
    }
    fn background(rgb: [u8; 3]) -> [u8; 3] {
        rgb
    }
}

impl PixelFormat for Gray8 {
    type Raw = u8;
    type Color = EgGray8;
    const CHANNELS: usize = 1;
    const MAX_CODES: [u8; 3] = [255; 3];
    const BYTES: usize = 1;
    const ZERO: u8 = 0;
    #[inline(always)]
    fn pack(codes: [u8; 3]) -> u8 {
        codes[0]
    }
    fn unpack(raw: u8) -> [u8; 3] {
        [raw; 3]
    }
    #[inline(always)]
    fn store(raw: u8, out: &mut [u8]) {
        out[0] = raw;
    }
    fn load(b: &[u8]) -> u8 {
        b[0]
    }
    fn color(raw: u8) -> EgGray8 {
        EgGray8::new(raw)
    }
    fn background(rgb: [u8; 3]) -> u8 {
        rgb[0]
    }
}

/// Something spans can be written to, like a `DrawTarget` with its `Error`.
///
/// Called once per span, never per pixel: `shade` yields the span's pixels left to right
/// (that call is the span loop of [`crate::Shading`]). [`Framebuffer`] and [`DisplayTarget`]
/// implement it; a driver with its own memory can too:
///
/// ```
/// use phong::{Gray8, SpanTarget};
/// /// Counts the pixels it is given (a stand-in for a panel's line writes).
/// struct Count(u32);
/// impl SpanTarget<Gray8> for Count {
///     type Error = core::convert::Infallible;
///     fn size(&self) -> (u16, u16) {
///         (64, 64)
///     }
///     fn fill_span<S: FnMut() -> u8>(&mut self, _x: u16, _y: u16, len: u16, mut shade: S) -> Result<(), Self::Error> {
///         for _ in 0..len {
///             let _luma = shade();
///             self.0 += 1;
///         }
///         Ok(())
///     }
/// }
/// let mut count = Count(0);
/// count.fill_span(0, 0, 5, || 128).unwrap();
/// assert_eq!(count.0, 5);
/// ```
pub trait SpanTarget<F: PixelFormat> {
    /// What a refused write returns ([`Infallible`](core::convert::Infallible) for memory);
    /// a draw stops at the first one and returns it as [`crate::DrawError::Target`].
    type Error;
    /// Width and height in pixels.
    fn size(&self) -> (u16, u16);
    /// Writes `len` pixels of line `y` from `x` on, left to right, taking each from `shade`.
    /// The span lies inside [`SpanTarget::size`].
    fn fill_span<S: FnMut() -> F::Raw>(
        &mut self,
        x: u16,
        y: u16,
        len: u16,
        shade: S,
    ) -> Result<(), Self::Error>;

    /// Writes `len` pixels of line `y` from `x` on, all `raw` (a piece of one colour: see
    /// [`crate::Canvas::loop_choice`]). The span lies inside [`SpanTarget::size`]. By
    /// default [`SpanTarget::fill_span`] with a constant shade.
    fn fill_solid(&mut self, x: u16, y: u16, len: u16, raw: F::Raw) -> Result<(), Self::Error> {
        self.fill_span(x, y, len, || raw)
    }
}

/// The pixel format a `DrawTarget`'s colour is shaded in, so that [`DisplayTarget`] takes its
/// format from the display (`Rgb565` shades as Rgb565; the byte order of a colour is the
/// driver's business).
///
/// ```
/// use embedded_graphics::pixelcolor::{Gray8, Rgb565};
/// use phong::ColorFormat;
/// fn bytes<C: ColorFormat>() -> usize {
///     <C::Format as phong::PixelFormat>::BYTES
/// }
/// assert_eq!((bytes::<Rgb565>(), bytes::<Gray8>()), (2, 1));
/// ```
pub trait ColorFormat: PixelColor {
    /// The format.
    type Format: PixelFormat<Color = Self>;
}

impl ColorFormat for EgRgb565 {
    type Format = Rgb565Le;
}
impl ColorFormat for EgRgb888 {
    type Format = Rgb888;
}
impl ColorFormat for EgGray8 {
    type Format = Gray8;
}
