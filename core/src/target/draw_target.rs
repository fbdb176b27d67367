//! Any embedded-graphics `DrawTarget`, one `fill_contiguous` call per span.

use super::{PixelFormat, SpanTarget};
use core::marker::PhantomData;
use embedded_graphics_core::draw_target::DrawTarget;
use embedded_graphics_core::geometry::{Point, Size};
use embedded_graphics_core::primitives::Rectangle;

/// Adapts a `DrawTarget` whose colour is `F::Color`: each span becomes one
/// `fill_contiguous` of a one-line rectangle, with the pixels shaded as the driver pulls
/// them (no span buffer).
pub struct DisplayTarget<'a, D: DrawTarget, F> {
    display: &'a mut D,
    size: (u16, u16),
    /// The first error the display returned; later spans are skipped.
    pub error: Option<<D as DrawTarget>::Error>,
    _f: PhantomData<F>,
}

impl<'a, D, F> DisplayTarget<'a, D, F>
where
    F: PixelFormat,
    D: DrawTarget<Color = F::Color>,
{
    /// Wraps `display`, drawing into its bounding box's `width` x `height` from its top-left.
    pub fn new(display: &'a mut D) -> Self {
        let bb = display.bounding_box();
        let size = (
            bb.size.width.min(4096) as u16,
            bb.size.height.min(4096) as u16,
        );
        DisplayTarget {
            display,
            size,
            error: None,
            _f: PhantomData,
        }
    }
}

impl<D, F> SpanTarget<F> for DisplayTarget<'_, D, F>
where
    F: PixelFormat,
    D: DrawTarget<Color = F::Color>,
{
    fn size(&self) -> (u16, u16) {
        self.size
    }

    fn fill_span<S: FnMut() -> F::Raw>(&mut self, x: u16, y: u16, len: u16, mut shade: S) {
        if self.error.is_some() {
            return;
        }
        let area = Rectangle::new(Point::new(x as i32, y as i32), Size::new(len as u32, 1));
        let colors = (0..len).map(|_| F::color(shade()));
        if let Err(e) = self.display.fill_contiguous(&area, colors) {
            self.error = Some(e);
        }
    }
}
