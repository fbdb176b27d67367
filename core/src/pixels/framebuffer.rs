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

    /// Fills every pixel with `raw`. (A colour whose bytes are all the same, black and
    /// white among them, as one `memset`, by words: stored a byte at a time it took about 5
    /// instructions a pixel on Cortex-M0, 0.29 M a 240 x 240 frame, which [`crate::Bands`]
    /// pays once a frame, band by band.)
    pub fn clear(&mut self, raw: F::Raw) {
        // Pixels of one to four bytes (the indices below wrap onto the pixel's own).
        const { assert!(F::BYTES >= 1 && F::BYTES <= 4) };
        let mut px = [0u8; 4];
        F::store(raw, &mut px[..F::BYTES]);
        let b = F::BYTES;
        if px[0] == px[1 % b] && px[0] == px[2 % b] && px[0] == px[3 % b] {
            self.buf.fill(px[0]);
            return;
        }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Gray8, Rgb565Be, Rgb565Le, Rgb888};

    /// `clear` leaves every pixel at the colour, whether its bytes are all alike (the
    /// `memset` path) or not, in every format, for buffers of every small size and with
    /// bytes past the last whole pixel left alone.
    fn clears<F: PixelFormat>(colours: &[[u8; 3]]) {
        for &codes in colours {
            let raw = F::pack(codes);
            for pixels in 0..9usize {
                let mut buf = [0xA5u8; 64];
                let len = pixels * F::BYTES;
                let mut fb = Framebuffer::<F>::new(&mut buf[..len], pixels as u16, 1).unwrap();
                fb.clear(raw);
                for x in 0..pixels as u16 {
                    assert_eq!(
                        F::unpack(fb.pixel(x, 0).unwrap()),
                        F::unpack(raw),
                        "{codes:?}"
                    );
                }
                assert!(buf[len..].iter().all(|&b| b == 0xA5));
            }
        }
    }

    #[test]
    fn clear_fills_every_pixel() {
        // Black, white, one channel, and codes whose packed bytes differ or agree.
        let colours = [
            [0, 0, 0],
            [31, 63, 31],
            [255, 255, 255],
            [31, 0, 0],
            [0, 1, 0],
            [5, 10, 20],
            [8, 16, 8],
        ];
        clears::<Rgb565Be>(&colours);
        clears::<Rgb565Le>(&colours);
        let wide = [
            [0, 0, 0],
            [255, 255, 255],
            [7, 7, 7],
            [1, 2, 3],
            [255, 0, 255],
        ];
        clears::<Rgb888>(&wide);
        clears::<Gray8>(&wide);
    }
}
