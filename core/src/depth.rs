//! The optional depth buffer, supplied by the caller.

use crate::pixels::BufferTooSmall;

/// A 16-bit depth buffer, one value per pixel, row-major; 0 is nearest.
///
/// Orthographic cameras store view-space depth scaled over the frame's depth range;
/// perspective cameras store `1/z` (65535 at infinity, 0 at the near plane), both
/// interpolated in screen space as the contract says. A pixel changes only for a strictly
/// nearer surface, so on a tie the triangle drawn first keeps it.
///
/// RAM: 2 bytes a pixel, caller-owned (240 x 240: 115200 bytes, as in `firmware/bench.sh`'s
/// `frame240` image; a 240 x 24 band: 11520). [`DepthBuffer::clear`] is one store a pixel.
/// The test runs a span at a time before shading, so a hidden pixel costs a compare and no
/// shading (not measured separately: the whole-frame figures of [`crate::Canvas`] include it).
///
/// ```
/// use phong::DepthBuffer;
/// let mut values = [0u16; 240 * 24];
/// let mut depth = DepthBuffer::new(&mut values, 240, 24)?; // cleared to the farthest
/// assert_eq!(depth.size(), (240, 24));
/// depth.clear(); // before each later frame
/// assert!(DepthBuffer::new(&mut [0u16; 10], 4, 4).is_err());
/// # Ok::<(), phong::BufferTooSmall>(())
/// ```
pub struct DepthBuffer<'a> {
    data: &'a mut [u16],
    width: u16,
    height: u16,
}

impl<'a> DepthBuffer<'a> {
    /// Wraps `data` (at least `width * height` values: [`BufferTooSmall`] otherwise) and
    /// clears it to the farthest depth, so zeroed memory (a `static`, `[0; N]`) is ready to
    /// draw into. Before each later frame, [`DepthBuffer::clear`] it (one store a pixel).
    pub fn new(data: &'a mut [u16], width: u16, height: u16) -> Result<Self, BufferTooSmall> {
        let n = width as usize * height as usize;
        let Some(data) = data.get_mut(..n) else {
            return Err(BufferTooSmall { needed: n });
        };
        let mut d = DepthBuffer {
            data,
            width,
            height,
        };
        d.clear();
        Ok(d)
    }

    /// Sets every value to the farthest, before a frame.
    pub fn clear(&mut self) {
        self.data.fill(u16::MAX);
    }

    /// Width and height.
    pub fn size(&self) -> (u16, u16) {
        (self.width, self.height)
    }

    /// The row `y`.
    #[inline]
    pub(crate) fn row(&mut self, y: i32) -> &mut [u16] {
        let w = self.width as usize;
        let start = y as usize * w;
        &mut self.data[start..start + w]
    }
}
