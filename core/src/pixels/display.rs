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
///
/// No RAM beyond the display's own (the adapter is a reference and a size): the RP2040
/// example built with `--features direct`, drawing through it, has 4 bytes of `.bss` and
/// 86876 of `.text`, against 25116 and 80320 with [`crate::Bands`] and its band buffers
/// (`firmware/bench.sh`, size lines). Per pixel, the shading loop ([`crate::Shading`]) plus
/// whatever the driver's `fill_contiguous` costs (not measured here).
///
/// ```
/// use embedded_graphics::{mock_display::MockDisplay, pixelcolor::Rgb565};
/// use phong::prelude::*;
/// # fn main() -> Result<(), Box<dyn core::error::Error>> {
/// # static C5: Compensation = Compensation::new(Gamma::lit("2.2"), 31);
/// # static C6: Compensation = Compensation::new(Gamma::lit("2.2"), 63);
/// # static METAL: Material = Material::polished_metal();
/// # let (one, z) = (ObjCoord::ONE, ObjCoord::ZERO);
/// # let positions = [[z, one, z], [-one, -one, z], [one, -one, z]];
/// # let normals = [[Unit::ZERO, Unit::ZERO, Unit::ONE]; 3];
/// # let mesh = Mesh { positions: &positions, normals: &normals, triangles: &[[0, 1, 2]] };
/// # let object = Object { mesh, transform: phong::Transform::IDENTITY, material: &METAL, two_sided: false };
/// # let lights = [Light::default()];
/// # let frame = Frame::new(&FrameSettings {
/// #     width: 32,
/// #     height: 32,
/// #     camera: Camera {
/// #         eye: [Coord::ZERO, Coord::ZERO, Coord::from_num(10)],
/// #         target: [Coord::ZERO; 3],
/// #         up: [Coord::ZERO, Coord::ONE, Coord::ZERO],
/// #         projection: Projection::Orthographic { view_height: Coord::from_num(3) },
/// #     },
/// #     lights: &lights,
/// #     ambient: Ratio::lit("0.1"),
/// #     depth_range: [Coord::from_num(8), Coord::from_num(12)],
/// # })?;
/// // MockDisplay is 64 x 64 (the frame is 32 x 32) and panics on a pixel drawn twice.
/// let mut display = MockDisplay::<Rgb565>::new();
/// let target = DisplayTarget::new(&mut display); // Rgb565: the format is Rgb565Le
/// let mut canvas = Canvas::new(target, Compensations::rgb565(&C5, &C6), None)?;
/// canvas.draw::<Fast>(&frame, &object, Shading::Phong)?;
/// let pixels = canvas.stats.pixels;
/// assert_eq!(display.affected_area().size.width > 0, pixels > 0);
/// # Ok(())
/// # }
/// ```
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

    /// The display's own `fill_solid` (a driver can send one colour without a pixel
    /// iterator).
    fn fill_solid(
        &mut self,
        x: u16,
        y: u16,
        len: u16,
        raw: <<D::Color as ColorFormat>::Format as PixelFormat>::Raw,
    ) -> Result<(), D::Error> {
        let area = Rectangle::new(Point::new(x as i32, y as i32), Size::new(len as u32, 1));
        self.display
            .fill_solid(&area, <D::Color as ColorFormat>::Format::color(raw))
    }
}
