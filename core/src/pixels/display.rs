//! Any embedded-graphics `DrawTarget`, one `fill_contiguous` call per span.

use super::{ColorFormat, PixelFormat, SpanTarget};
use embedded_graphics_core::draw_target::DrawTarget;
use embedded_graphics_core::geometry::{Point, Size};
use embedded_graphics_core::primitives::Rectangle;

/// Adapts a `DrawTarget` (a display driver such as `mipidsi`'s): each span becomes one
/// `fill_contiguous` of a one-line rectangle, with the pixels shaded as the driver pulls
/// them (no span buffer). The pixel format follows from the display's colour
/// ([`ColorFormat`]: `Rgb565`, `Rgb888`, `Gray8`), and the display's error comes back from
/// the draw as [`crate::DrawError::Target`].
pub struct DisplayTarget<'a, D: DrawTarget> {
    display: &'a mut D,
    size: (u16, u16),
}

impl<'a, D> DisplayTarget<'a, D>
where
    D: DrawTarget,
    D::Color: ColorFormat,
{
    /// Wraps `display`, drawing into its bounding box's `width` x `height` from its top-left.
    pub fn new(display: &'a mut D) -> Self {
        let bb = display.bounding_box();
        let size = (
            bb.size.width.min(4096) as u16,
            bb.size.height.min(4096) as u16,
        );
        DisplayTarget { display, size }
    }
}

impl<D> SpanTarget<<D::Color as ColorFormat>::Format> for DisplayTarget<'_, D>
where
    D: DrawTarget,
    D::Color: ColorFormat,
{
    type Error = D::Error;

    fn size(&self) -> (u16, u16) {
        self.size
    }

    fn fill_span<S: FnMut() -> <<D::Color as ColorFormat>::Format as PixelFormat>::Raw>(
        &mut self,
        x: u16,
        y: u16,
        len: u16,
        mut shade: S,
    ) -> Result<(), D::Error> {
        let area = Rectangle::new(Point::new(x as i32, y as i32), Size::new(len as u32, 1));
        let colors = (0..len).map(|_| <D::Color as ColorFormat>::Format::color(shade()));
        self.display.fill_contiguous(&area, colors)
    }
}
