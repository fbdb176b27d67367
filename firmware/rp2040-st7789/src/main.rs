//! A rotating Phong-shaded torus knot on a Raspberry Pi Pico (RP2040, Cortex-M0+) with an
//! ST7789 240 x 240 SPI panel, through `mipidsi` 0.10. The model is in flash, baked from an
//! OBJ file by `phong-sim bake` (`../models/torus_knot.rs`: 1 536 vertices, 3 072 triangles,
//! 55 KB).
//!
//! Each frame is drawn by the core's frame loop, [`phong::Bands`], 24 lines at a time: the
//! core clears a band buffer of 240 x 24 big-endian Rgb565 pixels (11 520 bytes) and its
//! depth band, draws the knot's triangles that reach those lines into it, and hands it to the
//! handler here, which sends it to the panel's window of those lines with one `set_pixels`
//! call. Ten bands make a frame; no 115 200-byte framebuffer (nor a 115 200-byte depth
//! buffer), and the panel never shows a half-cleared picture (each band is sent whole).
//!
//! - Two band buffers (23 KB): bands alternate between them, so a handler that starts a DMA
//!   transfer can return at once and the core draws the next band into the other buffer
//!   while the first is sent. `mipidsi`'s `set_pixels` is a blocking SPI write, so here the
//!   transfer ends before the handler returns and the second buffer only pays once the send
//!   is a DMA transfer; it is here to show the arrangement.
//! - A depth band (240 x 24 `u16`, 11 520 bytes): the knot passes in front of itself.
//! - A vertex cache for the knot's 1 536 vertices (48 bytes each, 74 KB of the RP2040's
//!   264 KB): the vertices are transformed once a frame, in the first band, instead of once
//!   per band. (A board without that RAM gives `Bands::with_row_index` 3 072 bytes instead,
//!   with `row_index` in its `Built`.)
//!
//! The other way, [`phong::DisplayTarget`] over the display (`--features direct`), sends one
//! `fill_contiguous` per span and needs no band buffer at all, but each span costs an
//! address-window command and the old picture has to be cleared on the panel first.
//! `--features no-draw` compiles the draw calls out (for `bench.sh`'s size of the core's draw
//! code).
//!
//! Wiring (SPI0): SCK GP18, MOSI GP19, CS GP17, DC GP16, RST GP20, backlight GP21; 3V3 and
//! GND. See ../README.md for flashing.

#![no_std]
#![no_main]

use bench_scene::scene::{material, AMBIENT, COMP5, COMP6, LIGHT};
use embedded_graphics_core::pixelcolor::Rgb565;
use embedded_hal::digital::OutputPin;
use embedded_hal_bus::spi::ExclusiveDevice;
use hal::clocks::{init_clocks_and_plls, Clock};
use hal::fugit::RateExtU32;
use hal::gpio::{FunctionSpi, Pins};
use hal::{pac, Sio, Spi, Timer, Watchdog};
use mipidsi::interface::SpiInterface;
use mipidsi::models::ST7789;
use mipidsi::options::ColorInversion;
use mipidsi::Builder;
use panic_halt as _;
#[cfg(feature = "direct")]
use phong::Canvas;
use phong::{
    Angle, Camera, Compensations, Coord, Frame, FrameSettings, Object, Projection, Transform,
};
#[cfg(not(feature = "direct"))]
use phong::{Band, Bands, BandsError, Rgb565Be, ViewVertex};
use rp2040_hal as hal;

/// The second-stage boot loader for the Pico's W25Q080 flash (first 256 bytes of flash).
#[link_section = ".boot2"]
#[no_mangle]
#[used]
pub static BOOT2_FIRMWARE: [u8; 256] = rp2040_boot2::BOOT_LOADER_W25Q080;

/// The Pico's crystal.
const XTAL_FREQ_HZ: u32 = 12_000_000;
/// The panel.
const W: u16 = 240;
const H: u16 = 240;

/// Lines of a band (24: ten bands a frame), the height `bench.sh` also measures with the
/// vertex cache (`bands=24 vertices=cache`).
#[cfg(not(feature = "direct"))]
const ROWS: u16 = bench_scene::RP2040_BAND_ROWS;
/// Bytes of a band buffer (240 x 24 Rgb565).
#[cfg(not(feature = "direct"))]
const BAND_BYTES: usize = phong::Framebuffer::<Rgb565Be>::bytes(W, ROWS);

/// The two band buffers and the vertex cache (in `.bss`).
#[cfg(not(feature = "direct"))]
static mut BAND_A: [u8; BAND_BYTES] = [0; BAND_BYTES];
#[cfg(not(feature = "direct"))]
static mut BAND_B: [u8; BAND_BYTES] = [0; BAND_BYTES];
#[cfg(not(feature = "direct"))]
static mut CACHE: [ViewVertex; MODEL_VERTS] = [ViewVertex::EMPTY; MODEL_VERTS];
/// The depth band (the torus knot hides parts of itself).
#[cfg(not(feature = "direct"))]
static mut DEPTH_BAND: [u16; W as usize * ROWS as usize] = [0; W as usize * ROWS as usize];
/// The plain loop's colours by diffuse cosine (812 bytes): made in the first frame's first band,
/// kept while the material and the light stay the same.
#[cfg(not(feature = "direct"))]
static mut DIFFUSE: phong::DiffuseTable<Rgb565Be> = phong::DiffuseTable::new();

/// The model, baked from `host-sim/tests/data/models/torus-knot.obj` by `phong-sim bake`
/// (the file's header has the command): 1 536 vertices and 3 072 triangles in flash.
mod model {
    include!("../../models/torus_knot.rs");
}
/// Vertices of the model (the vertex cache has one entry each: 48 bytes a vertex, 74 KB).
#[cfg(not(feature = "direct"))]
const MODEL_VERTS: usize = model::POSITIONS.len();

/// What this application draws, for the draw call to build only that (`phong::Variants`):
/// Phong, one light, an orthographic camera, a material with a constant specular term, no
/// plain loop without the diffuse table (every draw has one), and no clipper (the knot stays
/// within the frame, far inside the guard band; a triangle past it would stop the draw with
/// `NotBuilt(Clipping)`).
/// The draw code is 24 568 bytes of flash this way, 77 836 with every loop built (the
/// `all-variants` feature, as a draw with a run-time `phong::Shading` builds them;
/// `firmware/bench.sh`, `core_text` and `core_text_all` on Cortex-M0).
// (Unused where `no-draw` compiles the draws out.)
#[cfg_attr(feature = "no-draw", allow(dead_code))]
#[derive(Clone, Copy)]
struct Scene;
impl phong::Variants for Scene {
    #[cfg(not(feature = "all-variants"))]
    const BUILT: phong::Built = phong::Built {
        perspective: false,
        many_lights: false,
        fresnel: false,
        no_specular: false,
        clipping: false,
        // Every draw has a diffuse table (Rgb565): no plain loop without one.
        plain_without_table: false,
        // The bands read their vertices from a cache: no row index.
        row_index: false,
        ..phong::Built::phong()
    };
    #[cfg(feature = "all-variants")]
    const BUILT: phong::Built = phong::Built::ALL;
    fn shading(self) -> phong::Shading {
        phong::Shading::Phong
    }
}

/// The example's draw call: one frame, band by band, each band handed to `send`. With
/// feature `no-draw` it is compiled out: its arguments are kept alive with `black_box` and
/// `send` is called once with a band of no pixels, so that everything else (`Frame::new`,
/// `Material::new`, the panel code) stays; the `.text` difference of the two builds is the
/// code of the core's draw (the band loop and the draws; `bench.sh` reports it as
/// `core_text`).
#[cfg(not(feature = "direct"))]
#[inline(always)]
fn draw_bands<E>(
    bands: &mut Bands<'_, Rgb565Be>,
    frame: &Frame,
    objects: &[Object<'_>],
    send: impl FnMut(Band<'_>) -> Result<(), E>,
) -> Result<phong::Stats, BandsError<E>> {
    #[cfg(not(feature = "no-draw"))]
    return bands.draw::<phong::Fast, E>(frame, objects, Scene, send);
    #[cfg(feature = "no-draw")]
    {
        let mut send = send;
        core::hint::black_box((bands, frame, objects));
        let band = Band {
            index: 0,
            first_row: 0,
            rows: 1,
            width: W,
            pixels: core::hint::black_box(&[]),
        };
        send(band).map_err(BandsError::Send)?;
        Ok(phong::Stats::default())
    }
}

/// The `direct` path's draw call (compiled out by `no-draw` like [`draw_bands`]).
#[cfg(feature = "direct")]
#[inline(always)]
fn draw_direct<F: phong::PixelFormat, T: phong::SpanTarget<F, Error: core::fmt::Debug>>(
    canvas: &mut Canvas<'_, F, T>,
    frame: &Frame,
    object: &Object<'_>,
) {
    #[cfg(not(feature = "no-draw"))]
    canvas.draw::<phong::Fast>(frame, object, Scene).unwrap();
    #[cfg(feature = "no-draw")]
    core::hint::black_box((canvas, frame, object));
}

#[hal::entry]
fn main() -> ! {
    let mut pac = pac::Peripherals::take().unwrap();
    let mut watchdog = Watchdog::new(pac.WATCHDOG);
    let clocks = init_clocks_and_plls(
        XTAL_FREQ_HZ,
        pac.XOSC,
        pac.CLOCKS,
        pac.PLL_SYS,
        pac.PLL_USB,
        &mut pac.RESETS,
        &mut watchdog,
    )
    .ok()
    .unwrap();
    let sio = Sio::new(pac.SIO);
    let pins = Pins::new(
        pac.IO_BANK0,
        pac.PADS_BANK0,
        sio.gpio_bank0,
        &mut pac.RESETS,
    );
    let mut timer = Timer::new(pac.TIMER, &mut pac.RESETS, &clocks);

    // SPI0 at 62.5 MHz (clk_peri / 2), mode 3 as the ST7789 boards without CS need; with CS
    // mode 0 works as well.
    let sck = pins.gpio18.into_function::<FunctionSpi>();
    let mosi = pins.gpio19.into_function::<FunctionSpi>();
    let spi = Spi::<_, _, _, 8>::new(pac.SPI0, (mosi, sck)).init(
        &mut pac.RESETS,
        clocks.peripheral_clock.freq(),
        62_500_000u32.Hz(),
        embedded_hal::spi::MODE_3,
    );
    let cs = pins.gpio17.into_push_pull_output();
    let dc = pins.gpio16.into_push_pull_output();
    let rst = pins.gpio20.into_push_pull_output();
    let mut backlight = pins.gpio21.into_push_pull_output();
    let spi = ExclusiveDevice::new(spi, cs, timer).unwrap();
    let mut spi_buffer = [0u8; 512];
    let di = SpiInterface::new(spi, dc, &mut spi_buffer);
    let mut display = Builder::new(ST7789, di)
        .display_size(W, H)
        .invert_colors(ColorInversion::Inverted)
        .reset_pin(rst)
        .init(&mut timer)
        .unwrap();
    backlight.set_high().unwrap();

    // The knot reaches 1.62 from its centre (the bounds in the baked file's header): it fits
    // a 3.6-unit view however it turns.
    const EYE_Z: Coord = Coord::lit("5");
    const VIEW_HEIGHT: Coord = Coord::lit("3.6");
    const DEPTH: [Coord; 2] = [Coord::lit("3.2"), Coord::lit("6.8")];
    let material = material();
    let lights = [LIGHT];
    let settings = FrameSettings {
        width: W,
        height: H,
        camera: Camera {
            eye: [Coord::ZERO, Coord::ZERO, EYE_Z],
            target: [Coord::ZERO; 3],
            up: [Coord::ZERO, Coord::ONE, Coord::ZERO],
            projection: Projection::Orthographic {
                view_height: VIEW_HEIGHT,
            },
        },
        lights: &lights,
        ambient: AMBIENT,
        depth_range: DEPTH,
    };
    let frame = Frame::new(&settings).unwrap();
    let codes = Compensations::rgb565(&COMP5, &COMP6);
    let step = Angle::from_degrees(3).0;
    let mut turn: u32 = 0;

    #[cfg(not(feature = "direct"))]
    let mut bands = {
        let (a, b, cache, depth, diffuse) = (
            &raw mut BAND_A,
            &raw mut BAND_B,
            &raw mut CACHE,
            &raw mut DEPTH_BAND,
            &raw mut DIFFUSE,
        );
        // SAFETY: the only references to the band buffers, the cache, the depth band and the
        // colour table, taken once before the loop.
        let (a, b, cache, depth, diffuse) =
            unsafe { (&mut *a, &mut *b, &mut *cache, &mut *depth, &mut *diffuse) };
        Bands::<Rgb565Be>::new(codes, ROWS, a)
            .with_second_buffer(b)
            .with_depth(depth)
            .with_vertex_cache(cache)
            .with_diffuse_table(diffuse)
    };

    loop {
        let object = Object {
            mesh: model::MESH,
            transform: Transform {
                scale: [Coord::ONE; 3],
                rotate: [Angle::from_degrees(-25), Angle(turn), Angle::ZERO],
                translate: [Coord::ZERO; 3],
            },
            material: &material,
            two_sided: false,
        };

        #[cfg(not(feature = "direct"))]
        draw_bands(&mut bands, &frame, &[object], |band| {
            // The band's lines of the panel; its bytes are already the panel's big-endian
            // Rgb565.
            let last = band.first_row + band.rows - 1;
            let pixels = band.pixels.chunks_exact(2).map(|b| {
                Rgb565::from(embedded_graphics_core::pixelcolor::raw::RawU16::new(
                    u16::from_be_bytes([b[0], b[1]]),
                ))
            });
            display.set_pixels(0, band.first_row, band.width - 1, last, pixels)
        })
        .unwrap();

        #[cfg(feature = "direct")]
        {
            use embedded_graphics_core::draw_target::DrawTarget;
            use embedded_graphics_core::pixelcolor::RgbColor;
            display.clear(Rgb565::BLACK).unwrap();
            // The pixel format follows from the display's colour (Rgb565).
            let target = phong::DisplayTarget::new(&mut display);
            let mut canvas = Canvas::new(target, codes, None).unwrap();
            draw_direct(&mut canvas, &frame, &object);
        }

        turn = turn.wrapping_add(step);
    }
}
