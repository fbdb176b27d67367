//! The bare-metal benchmark: runs every case of `bench-scene` under QEMU and prints, through
//! semihosting, the SysTick ticks each took, its counters and its picture's checksum.
//!
//! Under `-icount shift=0` QEMU's clock advances 1 ns per instruction, so SysTick (clocked
//! by the core, reload 0xFF_FFFF) counts instructions: 62.5 per tick on `microbit`
//! (16 MHz), 40 on `mps2-an385` and `mps2-an386` (25 MHz). The run starts by calibrating
//! that with a `subs/bne` loop of known length and stops with exit status 1 if it is off
//! (QEMU without `-icount` runs the timer on host time). `host-check report` turns the log into
//! instructions per pixel and checks every checksum against the host's render.
//!
//! With feature `frame240` the image runs only the 240 x 240 full frames with a depth buffer
//! (`bench_scene::frame240_cases`, then the set-up cases `frame240_setup_cases`), with a
//! 115 200-byte framebuffer, a 115 200-byte depth buffer and a vertex cache for 1 152
//! vertices; its thumbv6m build links for `mps2-an385` (a Cortex-M3 running the unchanged
//! ARMv6-M code, 4 MB of RAM) instead of the micro:bit. After them it draws the same frames
//! (Phong fast) with the core's band loop, `phong::Bands`, with the vertex cache, in bands of
//! `bench_scene::BAND_ROWS` and `RP2040_BAND_ROWS` lines (`bench_scene::band_cases`).
//!
//! With feature `bands` the image draws those banded frames without a vertex cache, on the
//! micro:bit, in bands of `BAND_ROWS` lines: with the core's row index, then with neither
//! (every band transforms every triangle's corners). One band of colour and depth and the
//! row index in `.bss`, and the draw's stack, in 16 KB of RAM. With `bands-sphere` as well,
//! the sphere alone with the row index, in bands of `bench_scene::SPHERE_BAND_ROWS` lines:
//! the height its smaller index leaves room for.

#![no_std]
#![no_main]

#[cfg(all(feature = "frame240", feature = "bands"))]
compile_error!("features `frame240` and `bands` are two images: build one at a time");

#[cfg(not(any(feature = "frame240", feature = "bands")))]
use bench_scene::case::{time_frame_setup, time_material};
use bench_scene::{run, Case, Clock};
use core::sync::atomic::{AtomicU32, Ordering};
use cortex_m::peripheral::{syst::SystClkSource, SCB, SYST};
use cortex_m_rt::{entry, exception};
use cortex_m_semihosting::{debug, hprintln};
use panic_semihosting as _;

#[cfg(target_abi = "eabihf")]
mod machine {
    pub const TARGET: &str = "m4f";
    pub const MACHINE: &str = "mps2-an386";
    pub const HZ: u32 = 25_000_000;
}
#[cfg(all(not(target_abi = "eabihf"), not(feature = "frame240")))]
mod machine {
    pub const TARGET: &str = "m0";
    pub const MACHINE: &str = "microbit";
    pub const HZ: u32 = 16_000_000;
}
/// The same Cortex-M0 (thumbv6m) code on a Cortex-M3 board with 4 MB of RAM.
#[cfg(all(not(target_abi = "eabihf"), feature = "frame240"))]
mod machine {
    pub const TARGET: &str = "m0";
    pub const MACHINE: &str = "mps2-an385";
    pub const HZ: u32 = 25_000_000;
}
use machine::{HZ, MACHINE, TARGET};

/// SysTick wraps (every 2^24 ticks), counted by its exception.
static WRAPS: AtomicU32 = AtomicU32::new(0);

#[exception]
fn SysTick() {
    // Single core and the only writer: load + store is enough (ARMv6-M has no RMW atomics).
    WRAPS.store(WRAPS.load(Ordering::Relaxed) + 1, Ordering::Relaxed);
}

/// A fault (a stack overflow below RAM, a bad access) ends the run with status 1 at once
/// instead of spinning until the script's timeout.
#[exception]
unsafe fn HardFault(ef: &cortex_m_rt::ExceptionFrame) -> ! {
    hprintln!(
        "ERROR HardFault at pc={:#010x} lr={:#010x}",
        ef.pc(),
        ef.lr()
    );
    debug::exit(debug::EXIT_FAILURE);
    loop {
        cortex_m::asm::wfi();
    }
}

/// SysTick extended to 64 bits by the wrap count.
struct SysTickClock;

impl Clock for SysTickClock {
    #[inline(never)]
    fn now(&mut self) -> u64 {
        loop {
            let w = WRAPS.load(Ordering::Relaxed);
            let v = SYST::get_current();
            // A wrap between the two reads shows as a pending SysTick: read again once the
            // exception has counted it.
            if WRAPS.load(Ordering::Relaxed) == w && !SCB::is_pendst_pending() {
                return ((w as u64) << 24) | (0xFF_FFFF - v) as u64;
            }
        }
    }
}

/// Exactly `2 n` instructions (plus the two of the set-up): `subs` and `bne` per turn.
#[inline(always)]
fn spin(n: u32) {
    // SAFETY: register-only loop, no memory, no stack.
    unsafe {
        core::arch::asm!("1:", "subs r0, #1", "bne 1b", inout("r0") n => _, options(nomem, nostack));
    }
}

/// Milli-instructions per tick: 1e12 / f_cpu (62 500 on the micro:bit, 40 000 on the AN385
/// and AN386).
const MILLI_INSTR_PER_TICK: u64 = 1_000_000_000_000 / HZ as u64;

/// Checks that `2K - K` iterations of the `subs/bne` loop read back as `2K` instructions, to
/// within one tick.
fn calibrate(clock: &mut SysTickClock) -> bool {
    const K: u32 = 100_000;
    let t0 = clock.now();
    spin(K);
    let t1 = clock.now();
    spin(2 * K);
    let t2 = clock.now();
    let (a, b) = (t1 - t0, t2 - t1);
    let diff_milli = (b as i64 - a as i64) * MILLI_INSTR_PER_TICK as i64;
    let want_milli = 2 * K as i64 * 1000;
    let tol_milli = MILLI_INSTR_PER_TICK as i64; // one tick
    let ok = (diff_milli - want_milli).abs() <= tol_milli;
    hprintln!(
        "CAL k={} ticks_k={} ticks_2k={} instr_diff_milli={} want_milli={} ok={}",
        K,
        a,
        b,
        diff_milli,
        want_milli,
        ok as u8
    );
    ok
}

const PAINT: u32 = 0x5AA5_C33C;

extern "C" {
    static mut __sheap: u32;
    static _stack_start: u32;
    static __sdata: u32;
    static __edata: u32;
    static __sbss: u32;
    static __ebss: u32;
}

fn addr<T>(p: *const T) -> usize {
    p as usize
}

/// Fills the free RAM between the end of `.bss` and the stack pointer (less a margin for
/// this function) with a pattern, so the deepest stack use can be read back at the end.
#[inline(never)]
fn paint_stack() {
    paint_from(addr(&raw const __sheap));
}

/// The deepest stack address any case (or the harness between them) reached before the
/// last repaint ([`case_stack_start`]); `usize::MAX` before the first.
static LOWEST: core::sync::atomic::AtomicUsize = core::sync::atomic::AtomicUsize::new(usize::MAX);

/// The lowest address the stack has overwritten since the RAM was last painted.
fn lowest_touched() -> usize {
    let start = addr(&raw const __sheap);
    let top = addr(&raw const _stack_start);
    let mut p = start;
    // SAFETY: reads of RAM between the statics and the top of the stack.
    while p < top && unsafe { core::ptr::read_volatile(p as *const u32) } == PAINT {
        p += 4;
    }
    p
}

/// Before a case: keeps the deepest address reached so far in [`LOWEST`] and paints again
/// what was overwritten, so that the case's own stack can be read back after it
/// ([`lowest_touched`]).
#[inline(never)]
fn case_stack_start() {
    let low = lowest_touched();
    LOWEST.store(LOWEST.load(Ordering::Relaxed).min(low), Ordering::Relaxed);
    paint_from(low);
}

/// Paints from `start` up to this function's stack pointer, less a margin.
#[inline(never)]
fn paint_from(start: usize) {
    let sp = cortex_m::register::msp::read() as usize;
    let mut p = start & !3;
    while p + 4 <= sp - 128 {
        // SAFETY: free RAM below the stack pointer and above every static.
        unsafe { core::ptr::write_volatile(p as *mut u32, PAINT) };
        p += 4;
    }
}

/// Bytes from the top of RAM down to the deepest word the stack overwrote over the whole
/// run, and the bytes that were free for it.
fn stack_peak() -> (usize, usize) {
    let start = addr(&raw const __sheap);
    let top = addr(&raw const _stack_start);
    let p = lowest_touched().min(LOWEST.load(Ordering::Relaxed));
    (top - p, top - start)
}

/// `BENCH_ONLY="tok tok .."` at build time runs only the cases whose log key contains every
/// token, once each (no repeats), for `profile.sh`'s QEMU execution traces. A banded case
/// (key `.. bands=K vertices=..`) only when a token names `bands=` or `vertices=`, so that
/// `"torus240 model=phong tier=fast"` still selects the whole frame alone; likewise a case
/// drawn with a scratch (key `.. scratch=on`) only when a token names `scratch=`.
const ONLY: Option<&str> = option_env!("BENCH_ONLY");

/// Called right before each case's `run`: `host-check profile` counts an execution trace
/// from this function's block to [`bench_mark_end`]'s.
#[no_mangle]
#[inline(never)]
pub extern "C" fn bench_mark() {
    // SAFETY: a nop; it keeps the call from being optimised away.
    unsafe { core::arch::asm!("nop", options(nomem, nostack)) };
}

/// Called right after each case's `run`.
#[no_mangle]
#[inline(never)]
pub extern "C" fn bench_mark_end() {
    // SAFETY: as above (two nops, so the linker cannot fold it into `bench_mark`).
    unsafe { core::arch::asm!("nop", "nop", options(nomem, nostack)) };
}

/// A case's log key, in a stack buffer.
struct KeyBuf {
    buf: [u8; 128],
    len: usize,
}

impl core::fmt::Write for KeyBuf {
    fn write_str(&mut self, s: &str) -> core::fmt::Result {
        let end = (self.len + s.len()).min(self.buf.len());
        self.buf[self.len..end].copy_from_slice(&s.as_bytes()[..end - self.len]);
        self.len = end;
        Ok(())
    }
}

#[inline(never)]
fn selected(case: &Case, only: &str) -> bool {
    use core::fmt::Write;
    let mut key = KeyBuf {
        buf: [0; 128],
        len: 0,
    };
    let _ = write!(key, "{case}");
    let key = core::str::from_utf8(&key.buf[..key.len]).unwrap_or("");
    let banded = key.contains(" bands=");
    let asks_banded = only
        .split_whitespace()
        .any(|t| t.starts_with("bands=") || t.starts_with("vertices="));
    let scratch = key.contains(" scratch=");
    let asks_scratch = only.split_whitespace().any(|t| t.starts_with("scratch="));
    banded == asks_banded
        && scratch == asks_scratch
        && only.split_whitespace().all(|t| key.contains(t))
}

/// Bytes of the framebuffer, values of the depth buffer, and the cases of this image.
#[cfg(not(any(feature = "frame240", feature = "bands")))]
mod image {
    pub use bench_scene::cases as image_cases;
    pub const FRAME_BYTES: usize = bench_scene::FRAME_BYTES;
    pub const DEPTH_LEN: usize = 0;
    pub const VERTEX_LEN: usize = 0;
    pub const INDEX_LEN: usize = 0;
}
#[cfg(feature = "frame240")]
mod image {
    use bench_scene::{band_cases, BandVertices, BAND_ROWS, RP2040_BAND_ROWS};
    /// The full frames, then the set-up cases (vertex cache and culling, nothing drawn),
    /// then the banded frames with the vertex cache (the micro:bit's band height and the
    /// RP2040 example's).
    pub fn image_cases() -> impl Iterator<Item = bench_scene::Case> {
        bench_scene::frame240_cases()
            .chain(bench_scene::frame240_setup_cases())
            .chain(band_cases(BAND_ROWS, BandVertices::Cache))
            .chain(band_cases(RP2040_BAND_ROWS, BandVertices::Cache))
    }
    pub const FRAME_BYTES: usize = bench_scene::FULL_FRAME_BYTES;
    pub const DEPTH_LEN: usize = bench_scene::FULL_DEPTH_LEN;
    pub const VERTEX_LEN: usize = bench_scene::FULL_VERTEX_LEN;
    pub const INDEX_LEN: usize = 0;
}
/// One band of colour and depth and the row index, no vertex cache: what fits the micro:bit.
#[cfg(all(feature = "bands", not(feature = "bands-sphere")))]
mod image {
    use bench_scene::{band_cases, BandVertices, BAND_ROWS};
    /// The banded 240 x 240 frames with the row index, then without it (every band
    /// transforms every triangle's corners again).
    pub fn image_cases() -> impl Iterator<Item = bench_scene::Case> {
        band_cases(BAND_ROWS, BandVertices::RowIndex)
            .chain(band_cases(BAND_ROWS, BandVertices::Corners))
    }
    pub const FRAME_BYTES: usize = bench_scene::BAND_FRAME_BYTES;
    pub const DEPTH_LEN: usize = bench_scene::BAND_DEPTH_LEN;
    pub const VERTEX_LEN: usize = 0;
    pub const INDEX_LEN: usize = bench_scene::BAND_INDEX_LEN;
}
/// The sphere alone on the micro:bit: its band as tall as the RAM its smaller row index
/// leaves allows.
#[cfg(feature = "bands-sphere")]
mod image {
    pub use bench_scene::sphere_band_cases as image_cases;
    pub const FRAME_BYTES: usize = bench_scene::SPHERE_BAND_FRAME_BYTES;
    pub const DEPTH_LEN: usize = bench_scene::SPHERE_BAND_DEPTH_LEN;
    pub const VERTEX_LEN: usize = 0;
    pub const INDEX_LEN: usize = bench_scene::SPHERE_BAND_INDEX_LEN;
}
use image::{image_cases, DEPTH_LEN, FRAME_BYTES, INDEX_LEN, VERTEX_LEN};

/// The one framebuffer (in .bss).
static mut FRAME: [u8; FRAME_BYTES] = [0; FRAME_BYTES];
/// The one depth buffer (in .bss; empty but in the `frame240` and `bands` images).
static mut DEPTH: [u16; DEPTH_LEN] = [0; DEPTH_LEN];
/// The vertex cache of the full frames (in .bss; empty but in the `frame240` image).
static mut VERTICES: [phong::ViewVertex; VERTEX_LEN] = [phong::ViewVertex::EMPTY; VERTEX_LEN];
/// The scratch of the `scratch=on` cases (in .bss, in the images of the small cases, which
/// draw them: the recent vertices and the clipper's polygons off the draw's stack, as a
/// board short of stack would have them; not in the micro:bit's bands images, whose 16 KB
/// are full).
#[cfg(not(any(feature = "frame240", feature = "bands")))]
static mut SCRATCH: phong::Scratch = phong::Scratch::EMPTY;
/// The row index of the banded frames (in .bss; empty but in the `bands` image).
static mut INDEX: [u16; INDEX_LEN] = [0; INDEX_LEN];
/// The plain loop's colour table of the 240 x 240 frames (in .bss; in the `frame240` and
/// `bands` images only: 812 bytes, which the micro:bit's 16 KB hold beside its bands, row
/// index and stack).
#[cfg(any(feature = "frame240", feature = "bands"))]
static mut DIFFUSE: phong::DiffuseTable<phong::Rgb565Be> = phong::DiffuseTable::new();

/// The run's first lines (machine, ROM sizes, calibration, the small images' set-up
/// timings). Out of line, like [`run_cases`]: `main`'s frame is under every case, so what
/// it holds adds to the deepest stack (inlined into `main`, this harness's formatting and
/// the run-time material took 2.7 KB there, more than the draw's own frames).
#[inline(never)]
fn header(clock: &mut SysTickClock) {
    hprintln!(
        "INFO target={} machine={} hz={} frame_bytes={}",
        TARGET,
        MACHINE,
        HZ,
        FRAME_BYTES
    );
    {
        use phong::rom::*;
        hprintln!(
            "ROM rsqrt={} pow={} reflect={} recip={} sine={} gamma={}",
            rsqrt::ROM_BYTES,
            pow::ROM_BYTES,
            reflect::ROM_BYTES,
            recip::ROM_BYTES,
            sine::ROM_BYTES,
            gamma::ROM_BYTES
        );
    }
    if !calibrate(clock) {
        hprintln!("ERROR SysTick does not count instructions: run QEMU with -icount shift=0");
        debug::exit(debug::EXIT_FAILURE);
    }

    // Set-up timings: in the images of the small cases only (the frame240 image runs on
    // another machine, whose clock the host would have to tell apart).
    #[cfg(not(any(feature = "frame240", feature = "bands")))]
    if ONLY.is_none() {
        const N: u32 = 8;
        hprintln!(
            "SETUP what=material n={} ticks={}",
            N,
            time_material(N, clock)
        );
        hprintln!(
            "SETUP what=frame n={} ticks={}",
            N,
            time_frame_setup(N, clock)
        );
    }
}

/// Every case of the image, each in [`run_case`]; returns the lowest stack pointer at the
/// call of a case's [`run`] (what is below it at the deepest is the draw's own stack).
#[inline(never)]
fn run_cases(clock: &mut SysTickClock) -> usize {
    let frame_ptr = &raw mut FRAME;
    // SAFETY: the only reference to FRAME, taken once.
    let buf: &mut [u8] = unsafe { &mut *frame_ptr };
    let depth_ptr = &raw mut DEPTH;
    // SAFETY: the only reference to DEPTH, taken once.
    let depth: &mut [u16] = unsafe { &mut *depth_ptr };
    let vertices_ptr = &raw mut VERTICES;
    // SAFETY: the only reference to VERTICES, taken once.
    let vertices: &mut [phong::ViewVertex] = unsafe { &mut *vertices_ptr };
    let index_ptr = &raw mut INDEX;
    // SAFETY: the only reference to INDEX, taken once.
    let index: &mut [u16] = unsafe { &mut *index_ptr };
    #[cfg(not(any(feature = "frame240", feature = "bands")))]
    let mut scratch = {
        let scratch_ptr = &raw mut SCRATCH;
        // SAFETY: the only reference to SCRATCH, taken once.
        Some(unsafe { &mut *scratch_ptr })
    };
    #[cfg(any(feature = "frame240", feature = "bands"))]
    let mut scratch: Option<&mut phong::Scratch> = None;
    #[cfg(any(feature = "frame240", feature = "bands"))]
    let mut diffuse = {
        let diffuse_ptr = &raw mut DIFFUSE;
        // SAFETY: the only reference to DIFFUSE, taken once.
        Some(unsafe { &mut *diffuse_ptr })
    };
    let mut case_sp = usize::MAX;
    for mut case in image_cases() {
        if let Some(only) = ONLY {
            if !selected(&case, only) {
                continue;
            }
            case.repeats = 1;
        }
        #[cfg(any(feature = "frame240", feature = "bands"))]
        let table = diffuse.as_deref_mut();
        #[cfg(not(any(feature = "frame240", feature = "bands")))]
        let table = None;
        let sp = run_case(
            &case,
            buf,
            depth,
            vertices,
            index,
            table,
            scratch.as_deref_mut(),
            clock,
        );
        case_sp = case_sp.min(sp);
    }
    case_sp
}

/// One case, timed, and its `CASE` line; returns the stack pointer at the call of [`run`].
/// The material is a `static` in flash, built at compile time (as an application's would be).
#[inline(never)]
#[allow(clippy::too_many_arguments)]
fn run_case(
    case: &Case,
    buf: &mut [u8],
    depth: &mut [u16],
    vertices: &mut [phong::ViewVertex],
    index: &mut [u16],
    diffuse: Option<&mut phong::DiffuseTable<phong::Rgb565Be>>,
    scratch: Option<&mut phong::Scratch>,
    clock: &mut SysTickClock,
) -> usize {
    let material = bench_scene::scene::material_static(case.scene);
    case_stack_start();
    let sp = cortex_m::register::msp::read() as usize;
    bench_mark();
    let out = run(
        case, material, buf, depth, vertices, index, diffuse, scratch, clock,
    );
    bench_mark_end();
    let low = lowest_touched();
    hprintln!("CASE {} {}", case, out);
    // The case's own stack: below the stack pointer at its call of `run` (the draw with its
    // frame, canvas and shader, as `stack_draw` but for this case alone).
    hprintln!("STACK {} bytes={}", case, sp.saturating_sub(low));
    sp
}

#[entry]
fn main() -> ! {
    let mut cp = cortex_m::Peripherals::take().expect("peripherals");
    cp.SYST.set_clock_source(SystClkSource::Core);
    cp.SYST.set_reload(0x00FF_FFFF);
    cp.SYST.clear_current();
    cp.SYST.enable_interrupt();
    cp.SYST.enable_counter();
    paint_stack();
    let mut clock = SysTickClock;
    header(&mut clock);
    let case_sp = run_cases(&mut clock);
    let data = addr(&raw const __edata) - addr(&raw const __sdata);
    let bss = addr(&raw const __ebss) - addr(&raw const __sbss);
    let (peak, free) = stack_peak();
    let lowest = addr(&raw const _stack_start) - peak;
    hprintln!(
        "MEM data={} bss={} frame={} depth={} index={} stack_peak={} stack_free={} stack_draw={}",
        data,
        bss,
        FRAME_BYTES,
        DEPTH_LEN * 2,
        INDEX_LEN * 2,
        peak,
        free,
        case_sp.saturating_sub(lowest)
    );
    if peak + 64 > free {
        // The stack reached the statics: the framebuffer (and the checksums) may be garbage.
        hprintln!("ERROR stack overflow: {} of {} bytes used", peak, free);
        debug::exit(debug::EXIT_FAILURE);
    }
    hprintln!("DONE");
    debug::exit(debug::EXIT_SUCCESS);
    loop {
        cortex_m::asm::wfi();
    }
}
