//! The crate's own framebuffer: a caller-owned byte slice written a row at a time.

use super::{PixelFormat, SpanTarget};
use core::marker::PhantomData;

/// A `width` x `height` image in `F`'s byte layout, row-major, in a caller-owned buffer.
///
/// Spans are written straight into the row slice (no per-pixel bounds or clipping work, as
/// `embedded_graphics::framebuffer::Framebuffer`'s `draw_iter` path does), and the bytes can
/// go to a display as they are (use [`super::Rgb565Be`] for SPI panels).
///
/// RAM: [`Framebuffer::bytes`], `width * height * F::BYTES` (240 x 240 Rgb565: 115200
/// bytes, as in `firmware/bench.sh`'s `frame240` image), caller-owned; the struct itself is
/// a slice and a size (12 bytes on a 32-bit target, 24 on a 64-bit host). A pixel store is
/// part of the span loop figures ([`crate::Shading`]: the faceted loop, 6.04 instructions a
/// pixel on Cortex-M0 in Rgb565, is little more than the store).
///
/// ```
/// use phong::prelude::*;
/// let mut bytes = [0u8; Framebuffer::<Rgb565Be>::bytes(240, 24)]; // one 24-line band
/// assert_eq!(bytes.len(), 11520);
/// let mut fb = Framebuffer::<Rgb565Be>::new(&mut bytes, 240, 24)?;
/// fb.clear(0xf800); // red, stored big-endian
/// assert_eq!(fb.pixel(0, 0), Some(0xf800));
/// assert_eq!(&fb.as_bytes()[..2], &[0xf8, 0x00]);
/// # Ok::<(), phong::BufferTooSmall>(())
/// ```
pub struct Framebuffer<'a, F: PixelFormat> {
    buf: &'a mut [u8],
    width: u16,
    height: u16,
    _f: PhantomData<F>,
}

/// The buffer is too small for the size asked for.
///
/// ```
/// use phong::{BufferTooSmall, Framebuffer, Rgb888};
/// let mut bytes = [0u8; 10];
/// let err = Framebuffer::<Rgb888>::new(&mut bytes, 4, 4).err();
/// assert_eq!(err, Some(BufferTooSmall { needed: 48 }));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BufferTooSmall {
    /// Elements needed: bytes for a [`Framebuffer`] or a band buffer, `u16` values for a
    /// depth buffer or a row index.
    pub needed: usize,
}

impl<'a, F: PixelFormat> Framebuffer<'a, F> {
    /// Bytes a `width` x `height` framebuffer needs.
    pub const fn bytes(width: u16, height: u16) -> usize {
        width as usize * height as usize * F::BYTES
    }

    /// Wraps `buf`, which must hold at least [`Framebuffer::bytes`] bytes.
    pub fn new(buf: &'a mut [u8], width: u16, height: u16) -> Result<Self, BufferTooSmall> {
        let needed = Self::bytes(width, height);
        if buf.len() < needed {
            return Err(BufferTooSmall { needed });
        }
        Ok(Framebuffer {
            buf: &mut buf[..needed],
            width,
            height,
            _f: PhantomData,
        })
    }

    /// Fills every pixel with `raw`.
    pub fn clear(&mut self, raw: F::Raw) {
        for px in self.buf.chunks_exact_mut(F::BYTES) {
            F::store(raw, px);
        }
    }

    /// The pixel at `(x, y)`, or `None` outside the image.
    pub fn pixel(&self, x: u16, y: u16) -> Option<F::Raw> {
        if x >= self.width || y >= self.height {
            return None;
        }
        let i = (y as usize * self.width as usize + x as usize) * F::BYTES;
        Some(F::load(&self.buf[i..i + F::BYTES]))
    }

    /// The bytes, row-major.
    pub fn as_bytes(&self) -> &[u8] {
        self.buf
    }
}

impl<F: PixelFormat> SpanTarget<F> for Framebuffer<'_, F> {
    type Error = core::convert::Infallible;

    fn size(&self) -> (u16, u16) {
        (self.width, self.height)
    }

    #[inline]
    fn fill_span<S: FnMut() -> F::Raw>(
        &mut self,
        x: u16,
        y: u16,
        len: u16,
        mut shade: S,
    ) -> Result<(), Self::Error> {
        let start = (y as usize * self.width as usize + x as usize) * F::BYTES;
        let end = start + len as usize * F::BYTES;
        // The rasterizer keeps spans inside the image; `get_mut` keeps a wrong caller safe.
        if let Some(row) = self.buf.get_mut(start..end) {
            for px in row.chunks_exact_mut(F::BYTES) {
                F::store(shade(), px);
            }
        }
        Ok(())
    }
}
