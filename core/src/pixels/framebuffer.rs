//! The crate's own framebuffer: a caller-owned byte slice written a row at a time.

use super::{PixelFormat, SpanTarget};
use core::marker::PhantomData;

/// A `width` x `height` image in `F`'s byte layout, row-major, in a caller-owned buffer.
///
/// Spans are written straight into the row slice (no per-pixel bounds or clipping work, as
/// `embedded_graphics::framebuffer::Framebuffer`'s `draw_iter` path does), and the bytes can
/// go to a display as they are (use [`super::Rgb565Be`] for SPI panels).
pub struct Framebuffer<'a, F: PixelFormat> {
    buf: &'a mut [u8],
    width: u16,
    height: u16,
    _f: PhantomData<F>,
}

/// The buffer is too small for the size asked for.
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
