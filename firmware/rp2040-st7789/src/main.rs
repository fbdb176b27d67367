//! A rotating Phong-shaded cone on a Raspberry Pi Pico (RP2040, Cortex-M0+) with an ST7789
//! 240 x 240 SPI panel, through `mipidsi` 0.10.
//!
//! Each frame is drawn by the core into a full-screen `phong::Framebuffer<Rgb565Be>` in RAM
//! (240 x 240 x 2 = 115 200 bytes of the RP2040's 264 KB), big-endian as the panel takes it,
//! then pushed with one `set_pixels` call: no flicker, and the SPI transfer is one long
//! burst. (The other way, [`phong::DisplayTarget`] over the display, sends one
//! `fill_contiguous` per span and needs no framebuffer, but each span costs an address-window
//! command and the old picture has to be cleared on the panel first: build with
//! `--features direct` to try it.)
//!
//! Wiring (SPI0): SCK GP18, MOSI GP19, CS GP17, DC GP16, RST GP20, backlight GP21; 3V3 and
//! GND. See ../README.md for flashing.

#![no_std]
#![no_main]

use bench_scene::mesh::CONE;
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
use phong::{
    Angle, Camera, Canvas, Compensations, Coord, Frame, FrameSettings, Object, Projection,
    Transform,
};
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

#[cfg(not(feature = "direct"))]
static mut FRAME: [u8; W as usize * H as usize * 2] = [0; W as usize * H as usize * 2];

/// The example's one draw call. With feature `no-draw` it is compiled out (its arguments
/// are kept alive with `black_box`, so that everything else, `Frame::new`, `Material::new`,
/// `Canvas::new` and the panel code, stays): the `.text` difference of the two builds is the
/// code of the core's draw (`bench.sh` reports it as `core_text`).
#[inline(always)]
fn draw<F: phong::PixelFormat, T: phong::SpanTarget<F>>(
    canvas: &mut Canvas<'_, F, T>,
    frame: &Frame,
    object: &Object<'_>,
) {
    #[cfg(not(feature = "no-draw"))]
    canvas
        .draw::<phong::Fast>(frame, object, phong::Shading::Phong)
        .unwrap();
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

    const EYE_Z: Coord = Coord::lit("5");
    const VIEW_HEIGHT: Coord = Coord::lit("2.6");
    const DEPTH: [Coord; 2] = [Coord::lit("3.5"), Coord::lit("6.5")];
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
    let frame_ptr = &raw mut FRAME;
    #[cfg(not(feature = "direct"))]
    // SAFETY: the only reference to FRAME, taken once before the loop.
    let buf: &mut [u8] = unsafe { &mut *frame_ptr };

    loop {
        let object = Object {
            mesh: CONE.mesh(),
            transform: Transform {
                scale: [Coord::ONE; 3],
                rotate: [Angle::from_degrees(-25), Angle(turn), Angle::ZERO],
                translate: [Coord::ZERO; 3],
            },
            material: &material,
            two_sided: false,
        };

        #[cfg(not(feature = "direct"))]
        {
            let mut fb = phong::Framebuffer::<phong::Rgb565Be>::new(buf, W, H).unwrap();
            fb.clear(0);
            let mut canvas = Canvas::new(fb, codes, None).unwrap();
            draw(&mut canvas, &frame, &object);
            let bytes = canvas.target.as_bytes();
            let pixels = bytes.chunks_exact(2).map(|b| {
                Rgb565::from(embedded_graphics_core::pixelcolor::raw::RawU16::new(
                    u16::from_be_bytes([b[0], b[1]]),
                ))
            });
            display.set_pixels(0, 0, W - 1, H - 1, pixels).unwrap();
        }

        #[cfg(feature = "direct")]
        {
            use embedded_graphics_core::draw_target::DrawTarget;
            use embedded_graphics_core::pixelcolor::RgbColor;
            display.clear(Rgb565::BLACK).unwrap();
            let target = phong::DisplayTarget::<_, phong::Rgb565Be>::new(&mut display);
            let mut canvas = Canvas::new(target, codes, None).unwrap();
            draw(&mut canvas, &frame, &object);
        }

        turn = turn.wrapping_add(step);
    }
}
