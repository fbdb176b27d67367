//! Helpers shared by the root test crates (`mod common;` in each).
#![allow(dead_code, reason = "each test crate uses some of them")]

use phong::{Camera, Coord, FrameSettings, Light, Projection, Ratio, Rgb565Le, SpanTarget};

/// A target that fails on any write outside it, counts the pixels written and hashes them
/// with their positions.
pub struct Strict {
    pub w: u16,
    pub h: u16,
    pub written: u32,
    pub sum: u64,
}

impl Strict {
    pub fn new(w: u16, h: u16) -> Strict {
        Strict {
            w,
            h,
            written: 0,
            sum: 0,
        }
    }
}

impl SpanTarget<Rgb565Le> for Strict {
    type Error = core::convert::Infallible;
    fn size(&self) -> (u16, u16) {
        (self.w, self.h)
    }
    fn fill_span<S: FnMut() -> u16>(
        &mut self,
        x: u16,
        y: u16,
        len: u16,
        mut shade: S,
    ) -> Result<(), Self::Error> {
        assert!(
            y < self.h && x as u32 + len as u32 <= self.w as u32,
            "span {x}+{len} on line {y}"
        );
        for i in 0..len {
            let v = shade() as u64;
            self.sum = self
                .sum
                .wrapping_mul(31)
                .wrapping_add(v ^ ((x + i) as u64) << 16);
        }
        self.written += len as u32;
        Ok(())
    }
}

/// A `size` x `size` frame looking down -z from (0, 0, 3) at a 3-unit orthographic view, with
/// ambient 0.1.
pub fn settings(lights: &[Light], size: u16, depth_range: [Coord; 2]) -> FrameSettings<'_> {
    FrameSettings {
        width: size,
        height: size,
        camera: Camera {
            eye: [Coord::ZERO, Coord::ZERO, Coord::from_num(3)],
            target: [Coord::ZERO; 3],
            up: [Coord::ZERO, Coord::ONE, Coord::ZERO],
            projection: Projection::Orthographic {
                view_height: Coord::from_num(3),
            },
        },
        lights,
        ambient: Ratio::lit("0.1"),
        depth_range,
    }
}
