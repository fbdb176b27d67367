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

/// Every scene of `scenes` under every shading model and pixel format, in that order (scene,
/// then model, then format), with its conversion to the core: the outer loops of the
/// picture-equality tests (`bands.rs`, `loop_choice.rs`, `variants.rs`).
pub fn every_model_and_format<N: std::fmt::Display>(
    scenes: Vec<(N, phong_sim::scene::Scene)>,
) -> impl Iterator<
    Item = (
        String,
        phong_sim::scene::Scene,
        phong_sim::convert::CoreScene,
    ),
> {
    use phong_sim::scene::PixelFormat;
    scenes.into_iter().flat_map(|(name, base)| {
        let name = name.to_string();
        phong_sim::builtin::MODELS
            .into_iter()
            .flat_map(move |model| {
                let (name, base) = (name.clone(), base.clone());
                [PixelFormat::Rgb888, PixelFormat::Rgb565, PixelFormat::Gray8]
                    .into_iter()
                    .map(move |format| {
                        let mut scene = base.clone();
                        scene.shading = model;
                        scene.pixel_format = format;
                        let core = phong_sim::convert::CoreScene::new(&scene).unwrap();
                        (name.clone(), scene, core)
                    })
            })
    })
}
