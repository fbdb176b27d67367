//! The host side of the Cortex-M benchmark.
//!
//! - `host-check expect`: renders every benchmark case on the host and prints its checksum.
//! - `host-check picture SCENE MODEL TIER FORMAT OUT.ppm`: one case's picture, as a PPM.
//! - `host-check report m0=LOG[,LOG..] m4f=LOG[,LOG..]`: reads the QEMU logs, renders every
//!   case they name on the host with the same code (`bench-scene`) and fails on any
//!   checksum or counter mismatch (a frame drawn in bands must also be the host's whole
//!   frame), on a failed calibration or on a missing case; then turns SysTick ticks into
//!   instructions and prints the table and the `BENCH` lines.
//!
//! Instructions per tick are `1e9 / f_cpu` (QEMU `-icount shift=0`: 1 ns per instruction),
//! with the clock of each log's own machine: a target's logs may come from two (the M0 code
//! runs its small cases on the micro:bit and its 240 x 240 frames on the MPS2-AN385).

use bench_scene::case::{Format, Model, TierSel, FORMATS, MODELS, PATCHES, TIERS};
use bench_scene::scene::{material_for, Scene};
use bench_scene::{
    band_cases, cases, frame240_cases, frame240_setup_cases, run, sphere_band_cases, BandVertices,
    Case, Drawing, NoClock, Outcome, BAND_INDEX_LEN, BAND_ROWS, FRAME_BYTES, FULL_VERTEX_LEN,
    RP2040_BAND_ROWS, SPHERE_BAND_ROWS,
};
use phong::{Gray8, PixelFormat, Rgb565Be, Rgb888, ViewVertex};
use std::collections::{BTreeMap, HashMap};
use std::fmt::Write as _;
use std::process::ExitCode;

mod profile;

fn scene_from(name: &str) -> Option<Scene> {
    Some(match name {
        "sphere" => Scene::Sphere,
        "cone" => Scene::Cone,
        "offscreen" => Scene::Offscreen,
        "tiny" => Scene::Tiny,
        "clip" => Scene::Clip,
        "near" => Scene::Near,
        "sphere240" => Scene::Sphere240,
        "torus240" => Scene::Torus240,
        "torus240-verts" => Scene::Torus240Vertices,
        "sphere240-verts" => Scene::Sphere240Vertices,
        "offscreen240" => Scene::Offscreen240,
        "patch-w1-h6" => Scene::Patch {
            stretch: 1,
            lines: 6,
        },
        "patch-w2-h6" => Scene::Patch {
            stretch: 2,
            lines: 6,
        },
        "patch-w1-h3" => Scene::Patch {
            stretch: 1,
            lines: 3,
        },
        "patch-w2-h3" => Scene::Patch {
            stretch: 2,
            lines: 3,
        },
        _ => return None,
    })
}

fn model_from(name: &str) -> Option<Model> {
    MODELS.into_iter().find(|m| m.name() == name)
}

fn tier_from(name: &str) -> Option<TierSel> {
    [TierSel::Fast, TierSel::Exact, TierSel::F32]
        .into_iter()
        .find(|t| t.name() == name)
}

fn format_from(name: &str) -> Option<Format> {
    [Format::Rgb565, Format::Rgb888, Format::Gray8]
        .into_iter()
        .find(|f| f.name() == name)
}

fn fields(line: &str) -> HashMap<&str, &str> {
    line.split_whitespace()
        .filter_map(|kv| kv.split_once('='))
        .collect()
}

/// One measured case from a log.
#[derive(Clone, Copy, Debug)]
struct Measured {
    case: Case,
    out: Outcome,
    /// Instructions per tick of the machine that ran it.
    ipt: f64,
    /// Index of its log in [`TargetLog::machines`].
    log: usize,
}

fn parse_case(line: &str) -> Result<Measured, String> {
    let f = fields(line);
    let get = |k: &str| {
        f.get(k)
            .copied()
            .ok_or_else(|| format!("no `{k}` in: {line}"))
    };
    let num = |k: &str| -> Result<u64, String> {
        get(k)?
            .parse::<u64>()
            .map_err(|e| format!("{k}: {e} in: {line}"))
    };
    let case = Case {
        scene: scene_from(get("scene")?).ok_or_else(|| format!("unknown scene in: {line}"))?,
        model: model_from(get("model")?).ok_or_else(|| format!("unknown model in: {line}"))?,
        tier: tier_from(get("tier")?).ok_or_else(|| format!("unknown tier in: {line}"))?,
        format: format_from(get("format")?).ok_or_else(|| format!("unknown format in: {line}"))?,
        repeats: num("r")? as u32,
        drawing: match f.get("bands") {
            None if f.get("scratch") == Some(&"on") => Drawing::Scratch,
            None => Drawing::Whole,
            Some(_) => Drawing::Bands {
                rows: num("bands")? as u16,
                vertices: match get("vertices")? {
                    "corners" => BandVertices::Corners,
                    "cache" => BandVertices::Cache,
                    "index" => BandVertices::RowIndex,
                    v => return Err(format!("unknown vertices={v} in: {line}")),
                },
            },
        },
    };
    let mut out = Outcome {
        ticks: num("ticks")?,
        ..Default::default()
    };
    out.stats.pixels = num("px")? as u32;
    out.stats.spans = num("spans")? as u32;
    out.stats.vertices = num("verts")? as u32;
    out.stats.triangles = num("tris")? as u32;
    out.stats.drawn = num("drawn")? as u32;
    out.stats.clipped = num("clipped")? as u32;
    out.stats.solid = num("solid")? as u32;
    out.stats.plain = num("plain")? as u32;
    out.stats.culled_back = num("back")? as u32;
    out.stats.culled_offscreen = num("off")? as u32;
    out.stats.outside_band = num("band_out")? as u32;
    out.checksum =
        u32::from_str_radix(get("sum")?, 16).map_err(|e| format!("sum: {e} in: {line}"))?;
    Ok(Measured {
        case,
        out,
        ipt: 0.0,
        log: 0,
    })
}

/// A target's parsed logs.
#[derive(Default)]
struct TargetLog {
    /// Machine and clock (Hz) of each log, in order.
    machines: Vec<(String, u64)>,
    cases: Vec<Measured>,
    /// Calls and instructions of each set-up timing.
    setup: BTreeMap<String, (u64, f64)>,
    mem: Vec<String>,
}

impl TargetLog {
    /// The distinct machines, with their clocks, for the header.
    fn machine_list(&self) -> String {
        let mut seen: Vec<String> = Vec::new();
        for (m, hz) in &self.machines {
            let s = format!("{m} ({} MHz)", hz / 1_000_000);
            if !seen.contains(&s) {
                seen.push(s);
            }
        }
        seen.join(" + ")
    }
}

fn read_logs(target: &str, paths: &[&str], errors: &mut Vec<String>) -> TargetLog {
    let mut log = TargetLog::default();
    for path in paths {
        let text = match std::fs::read_to_string(path) {
            Ok(t) => t,
            Err(e) => {
                errors.push(format!("{target}: cannot read {path}: {e}"));
                continue;
            }
        };
        let (mut cal_ok, mut done) = (false, false);
        let index = log.machines.len();
        let mut hz: u64 = 0;
        for line in text.lines() {
            let f = fields(line);
            let ipt = 1e9 / hz.max(1) as f64;
            match line.split_whitespace().next() {
                Some("INFO") => {
                    if f.get("target") != Some(&target) {
                        errors.push(format!("{path}: not a {target} log: {line}"));
                    }
                    hz = f.get("hz").and_then(|h| h.parse().ok()).unwrap_or(0);
                    log.machines
                        .push((f.get("machine").unwrap_or(&"?").to_string(), hz));
                }
                Some("CAL") => cal_ok = f.get("ok") == Some(&"1"),
                Some("SETUP") => {
                    let n = f.get("n").and_then(|v| v.parse().ok()).unwrap_or(1);
                    let t: u64 = f.get("ticks").and_then(|v| v.parse().ok()).unwrap_or(0);
                    log.setup.insert(
                        f.get("what").unwrap_or(&"?").to_string(),
                        (n, t as f64 * ipt),
                    );
                }
                Some("CASE") => match parse_case(line) {
                    Ok(m) => log.cases.push(Measured {
                        ipt,
                        log: index,
                        ..m
                    }),
                    Err(e) => errors.push(format!("{path}: {e}")),
                },
                Some("MEM") => log.mem.push(line.to_string()),
                Some("DONE") => done = true,
                _ => {}
            }
        }
        if !cal_ok {
            errors.push(format!("{path}: SysTick calibration missing or failed"));
        }
        if !done {
            errors.push(format!("{path}: the run did not finish (no DONE line)"));
        }
        if hz == 0 || log.machines.len() != index + 1 {
            errors.push(format!("{path}: not one INFO line with the clock"));
        }
    }
    log
}

/// Renders cases on the host, once each.
#[derive(Default)]
struct Host {
    done: HashMap<String, Outcome>,
}

impl Host {
    fn get(&mut self, case: &Case) -> Outcome {
        let key = case.to_string();
        *self.done.entry(key).or_insert_with(|| {
            let m = material_for(case.scene);
            let (mut buf, mut depth) = buffers(case.scene, FRAME_BYTES);
            let mut verts = vec![ViewVertex::EMPTY; FULL_VERTEX_LEN];
            let mut index = vec![0u16; BAND_INDEX_LEN];
            run(
                case,
                &m,
                &mut buf,
                &mut depth,
                &mut verts,
                &mut index,
                // (No table on the host: the boards' pictures, drawn with one, must still
                // match.)
                None,
                Some(&mut phong::Scratch::default()),
                &mut NoClock,
            )
        })
    }
}

/// The framebuffer (`bytes`, or the whole picture when the scene has a depth buffer, as on
/// the board) and the depth buffer (empty without one) to render `scene` with.
fn buffers(scene: Scene, bytes: usize) -> (Vec<u8>, Vec<u16>) {
    let def = scene.def();
    let pixels = def.width as usize * def.height as usize;
    if def.depth {
        (vec![0u8; bytes.max(pixels * 2)], vec![0u16; pixels])
    } else {
        (vec![0u8; bytes], Vec::new())
    }
}

/// The cases every log set of `target` must hold: the small cases, the full frames, their
/// set-up cases and the banded frames with the vertex cache (the `frame240` images, two band
/// heights), and on `m0` the banded frames with the row index and with neither (the
/// micro:bit's `bands` image).
fn expected_cases(target: &str) -> impl Iterator<Item = Case> {
    let microbit = (target == "m0").then(|| {
        band_cases(BAND_ROWS, BandVertices::RowIndex)
            .chain(band_cases(BAND_ROWS, BandVertices::Corners))
            .chain(sphere_band_cases())
    });
    cases()
        .chain(frame240_cases())
        .chain(frame240_setup_cases())
        .chain(band_cases(BAND_ROWS, BandVertices::Cache))
        .chain(band_cases(RP2040_BAND_ROWS, BandVertices::Cache))
        .chain(microbit.into_iter().flatten())
}

/// Compares every logged case with the host's render: the picture's checksum and every
/// counter. The set-up cases ([`frame240_setup_cases`]) draw nothing (checked on both
/// sides): only their counters are compared, and they are not counted as pictures. A
/// banded case must match the host's banded render (checksum and counters) and its
/// picture the host's whole-frame render of the same case (checksum and pixels).
/// Returns (pictures matched, set-up cases matched).
fn check(
    target: &str,
    log: &TargetLog,
    host: &mut Host,
    errors: &mut Vec<String>,
) -> (usize, usize) {
    let (mut ok, mut setup_ok) = (0, 0);
    for m in &log.cases {
        let h = host.get(&m.case);
        let (a, b) = (&m.out.stats, &h.stats);
        let setup = frame240_setup_cases().any(|c| c == m.case);
        let blank = |s: &phong::Stats| s.pixels == 0 && s.spans == 0 && s.drawn == 0;
        if setup && !(blank(a) && blank(b)) {
            errors.push(format!(
                "{target}: set-up case {} draws something: board px={} spans={} drawn={}, host px={} spans={} drawn={}",
                m.case, a.pixels, a.spans, a.drawn, b.pixels, b.spans, b.drawn
            ));
            continue;
        }
        let same = (setup || m.out.checksum == h.checksum)
            && a.pixels == b.pixels
            && a.spans == b.spans
            && a.vertices == b.vertices
            && a.triangles == b.triangles
            && a.drawn == b.drawn
            && a.clipped == b.clipped
            && a.solid == b.solid
            && a.plain == b.plain
            && a.culled_back == b.culled_back
            && a.culled_offscreen == b.culled_offscreen
            && a.outside_band == b.outside_band;
        if !same {
            errors.push(format!(
                "{target}: MISMATCH {}: board sum={:08x} px={} spans={} verts={} tris={} drawn={} clipped={} solid={} plain={} back={} off={} band_out={}, host sum={:08x} px={} spans={} verts={} tris={} drawn={} clipped={} solid={} plain={} back={} off={} band_out={}",
                m.case, m.out.checksum, a.pixels, a.spans, a.vertices, a.triangles, a.drawn, a.clipped, a.solid, a.plain, a.culled_back, a.culled_offscreen, a.outside_band,
                h.checksum, b.pixels, b.spans, b.vertices, b.triangles, b.drawn, b.clipped, b.solid, b.plain, b.culled_back, b.culled_offscreen, b.outside_band
            ));
            continue;
        }
        if m.case.drawing != Drawing::Whole {
            let whole = host.get(&Case {
                drawing: Drawing::Whole,
                ..m.case
            });
            if m.out.checksum != whole.checksum || a.pixels != whole.stats.pixels {
                errors.push(format!(
                    "{target}: MISMATCH {}: the bands put together (sum={:08x} px={}) are not the whole frame (host sum={:08x} px={})",
                    m.case, m.out.checksum, a.pixels, whole.checksum, whole.stats.pixels
                ));
                continue;
            }
        }
        if setup {
            setup_ok += 1;
        } else {
            ok += 1;
        }
    }
    for c in expected_cases(target) {
        if !log.cases.iter().any(|m| m.case == c) {
            errors.push(format!("{target}: case missing from the logs: {c}"));
        }
    }
    (ok, setup_ok)
}

struct Figures<'a> {
    log: &'a TargetLog,
}

impl Figures<'_> {
    fn find(&self, scene: Scene, model: Model, tier: TierSel, format: Format) -> Option<&Measured> {
        self.log.cases.iter().find(|m| {
            m.case.scene == scene
                && m.case.model == model
                && m.case.tier == tier
                && m.case.format == format
                && m.case.drawing == Drawing::Whole
        })
    }
    fn instr(&self, m: &Measured) -> f64 {
        m.out.ticks as f64 * m.ipt
    }
    /// Whole frame: instructions / pixels.
    fn frame(&self, scene: Scene, model: Model, tier: TierSel, format: Format) -> Option<f64> {
        let m = self.find(scene, model, tier, format)?;
        Some(self.instr(m) / m.out.stats.pixels.max(1) as f64)
    }
    /// Marginal cost of a pixel: the stretch-2 patch minus the stretch-1 patch (same lines,
    /// same spans, same triangles), over the pixel difference.
    fn span(
        &self,
        lines: u8,
        model: Model,
        tier: TierSel,
        format: Format,
        errors: &mut Vec<String>,
    ) -> Option<f64> {
        let a = self.find(Scene::Patch { stretch: 1, lines }, model, tier, format)?;
        let b = self.find(Scene::Patch { stretch: 2, lines }, model, tier, format)?;
        if a.out.stats.spans != b.out.stats.spans || a.out.stats.drawn != b.out.stats.drawn {
            errors.push(format!(
                "span benchmark: spans differ between {} and {}",
                a.case, b.case
            ));
        }
        let dp = b.out.stats.pixels as f64 - a.out.stats.pixels as f64;
        Some((self.instr(b) - self.instr(a)) / dp)
    }
    /// Per span and line (begin, edge step, emit), from the 24- and 12-line patches.
    fn per_span(
        &self,
        model: Model,
        tier: TierSel,
        format: Format,
        errors: &mut Vec<String>,
    ) -> Option<f64> {
        let a24 = self.span(6, model, tier, format, errors)?;
        let a12 = self.span(3, model, tier, format, errors)?;
        let m24 = self.find(
            Scene::Patch {
                stretch: 1,
                lines: 6,
            },
            model,
            tier,
            format,
        )?;
        let m12 = self.find(
            Scene::Patch {
                stretch: 1,
                lines: 3,
            },
            model,
            tier,
            format,
        )?;
        let r24 = self.instr(m24) - a24 * m24.out.stats.pixels as f64;
        let r12 = self.instr(m12) - a12 * m12.out.stats.pixels as f64;
        Some((r24 - r12) / (m24.out.stats.spans as f64 - m12.out.stats.spans as f64))
    }
}

/// Max and mean code difference between two renders of the same case in two tiers.
fn compare_tiers(case: Case, other: TierSel) -> (u32, f64, f64) {
    fn codes<F: PixelFormat>(bytes: &[u8]) -> Vec<[u8; 3]> {
        bytes
            .chunks_exact(F::BYTES)
            .map(|b| F::unpack(F::load(b)))
            .collect()
    }
    let m = material_for(case.scene);
    let render = |c: &Case| {
        let def = c.scene.def();
        let n = def.width as usize * def.height as usize;
        // Room for the whole picture, so `run` draws it in one band.
        let (mut buf, mut depth) = buffers(c.scene, n * 3);
        let mut verts = vec![ViewVertex::EMPTY; FULL_VERTEX_LEN];
        run(
            c,
            &m,
            &mut buf,
            &mut depth,
            &mut verts,
            &mut [],
            None,
            Some(&mut phong::Scratch::default()),
            &mut NoClock,
        );
        match c.format {
            Format::Rgb565 => codes::<Rgb565Be>(&buf[..n * 2]),
            Format::Rgb888 => codes::<Rgb888>(&buf[..n * 3]),
            Format::Gray8 => codes::<Gray8>(&buf[..n]),
        }
    };
    let a = render(&case);
    let b = render(&Case {
        tier: other,
        ..case
    });
    let (mut worst, mut sum, mut differ, mut lit) = (0u32, 0u64, 0u32, 0u32);
    for (p, q) in a.iter().zip(b.iter()) {
        if *p == [0; 3] && *q == [0; 3] {
            continue;
        }
        lit += 1;
        let d = (0..3)
            .map(|c| (p[c] as i32 - q[c] as i32).unsigned_abs())
            .max()
            .unwrap_or(0);
        worst = worst.max(d);
        sum += d as u64;
        differ += (d > 0) as u32;
    }
    (
        worst,
        sum as f64 / lit.max(1) as f64,
        100.0 * differ as f64 / lit.max(1) as f64,
    )
}

fn report(args: &[String]) -> ExitCode {
    let mut errors = Vec::new();
    let mut targets: Vec<(String, Vec<String>)> = Vec::new();
    for a in args {
        match a.split_once('=') {
            Some((t @ ("m0" | "m4f"), paths)) => {
                targets.push((t.to_string(), paths.split(',').map(String::from).collect()))
            }
            _ => {
                eprintln!("usage: host-check report m0=LOG[,LOG..] m4f=LOG[,LOG..]");
                return ExitCode::from(2);
            }
        }
    }
    let mut host = Host::default();
    let mut text = String::new();
    let mut bench = String::new();
    for (target, paths) in &targets {
        let refs: Vec<&str> = paths.iter().map(String::as_str).collect();
        let log = read_logs(target, &refs, &mut errors);
        let (matched, setup_matched) = check(target, &log, &mut host, &mut errors);
        let fig = Figures { log: &log };
        let _ = writeln!(
            text,
            "\n== {target}: QEMU {}, -icount shift=0, release + LTO; INSTRUCTIONS (not cycles)",
            log.machine_list()
        );
        let _ = writeln!(
            text,
            "   {matched} pictures bit-identical to the host render (x86_64, same code); \
             {setup_matched} set-up cases (nothing drawn) with the host's counters"
        );
        let _ = writeln!(
            text,
            "   {:<8} {:<6} {:<7} {:>9} {:>9} {:>11} {:>9} {:>9}",
            "model", "tier", "format", "span/px", "frame/px", "span(3)/px", "per span", "cone/px"
        );
        for model in MODELS {
            for tier in TIERS {
                for &format in FORMATS {
                    let span = fig.span(6, model, tier, format, &mut errors);
                    let span12 = fig.span(3, model, tier, format, &mut errors);
                    let frame = fig.frame(Scene::Sphere, model, tier, format);
                    let cone = fig.frame(Scene::Cone, model, tier, format);
                    let per_span = fig.per_span(model, tier, format, &mut errors);
                    let s = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.2}"));
                    let _ = writeln!(
                        text,
                        "   {:<8} {:<6} {:<7} {:>9} {:>9} {:>11} {:>9} {:>9}",
                        model.name(),
                        tier.name(),
                        format.name(),
                        s(span),
                        s(frame),
                        s(span12),
                        per_span.map_or("-".into(), |v| format!("{v:.0}")),
                        s(cone)
                    );
                    for (scope, v) in [("span", span), ("frame", frame)] {
                        // A constant fill (faceted gray8) measures within +-0.05 of zero,
                        // below the resolution of a tick over 4224 pixels.
                        if let Some(v) = v.map(|v| v.max(0.0)) {
                            let _ = writeln!(
                                bench,
                                "BENCH target={target} model={} tier={} format={} scope={scope} instr_per_px={v:.2}",
                                model.name(),
                                tier.name(),
                                format.name()
                            );
                        }
                    }
                }
            }
        }
        let _ = writeln!(
            text,
            "   f32 Phong (same formula and spans, core's compensation tables):"
        );
        for &format in FORMATS {
            let f = fig.span(6, Model::Phong, TierSel::F32, format, &mut errors);
            let fast = fig.span(6, Model::Phong, TierSel::Fast, format, &mut errors);
            let exact = fig.span(6, Model::Phong, TierSel::Exact, format, &mut errors);
            if let Some(v) = f {
                let ratio = |o: Option<f64>| o.map_or("-".into(), |o| format!("{:.2}", v / o));
                let _ = writeln!(
                    text,
                    "   phong    f32    {:<7} {:>9.2}   f32/exact {} f32/fast {}",
                    format.name(),
                    v,
                    ratio(exact),
                    ratio(fast)
                );
                let _ = writeln!(
                    bench,
                    "BENCH target={target} model=phong tier=f32 format={} scope=span instr_per_px={v:.2}",
                    format.name()
                );
            }
        }
        // Set-up: transform and cull per triangle; triangle set-up; per-frame and per-material.
        let _ = writeln!(text, "   set-up (rgb565 build; instructions):");
        for (what, (n, instr)) in &log.setup {
            let _ = writeln!(text, "     {what:<30} {:>12.0} per call", instr / *n as f64);
        }
        // Per drawn triangle (fast tier), for the `scope=setup` lines.
        let mut triangle: HashMap<&str, f64> = HashMap::new();
        for tier in TIERS {
            let off = fig.find(Scene::Offscreen, Model::Phong, tier, FORMATS[0]);
            if let Some(off) = off {
                let per = fig.instr(off) / off.out.stats.triangles.max(1) as f64;
                let _ = writeln!(
                    text,
                    "     {:<30} {per:>12.0} per triangle ({} triangles, all culled off screen; {} vertex transforms, the rest of the 3 corners each reused from the triangles just before)",
                    format!("off-screen transform+cull/{}", tier.name()),
                    off.out.stats.triangles,
                    off.out.stats.vertices
                );
                for model in MODELS {
                    let (Some(tiny), Some(a), Some(b)) = (
                        fig.find(Scene::Tiny, model, tier, FORMATS[0]),
                        fig.span(6, model, tier, FORMATS[0], &mut errors),
                        fig.per_span(model, tier, FORMATS[0], &mut errors),
                    ) else {
                        continue;
                    };
                    let s = &tiny.out.stats;
                    let rest = fig.instr(tiny)
                        - per * s.triangles as f64
                        - a * s.pixels as f64
                        - b * s.spans as f64;
                    if tier == TierSel::Fast {
                        triangle.insert(model.name(), rest / s.drawn.max(1) as f64);
                    }
                    let _ = writeln!(
                        text,
                        "     {:<30} {:>12.0} per drawn triangle beyond transform+cull ({} drawn, {} back-culled, {} px)",
                        format!("set-up {}/{}", model.name(), tier.name()),
                        rest / s.drawn.max(1) as f64,
                        s.drawn,
                        s.culled_back,
                        s.pixels
                    );
                }
            }
        }
        full_frames(target, &fig, &mut text, &mut bench);
        banded_frames(target, &fig, &mut text, &mut bench, &mut errors);
        setup_lines(target, &fig, &triangle, &mut text, &mut bench, &mut errors);
        for m in &log.mem {
            let _ = writeln!(text, "   {m}");
        }
    }
    // Accuracy of the fast tier and of f32 against the exact tier (host renders: the boards'
    // pictures are bit-identical to them).
    let _ = writeln!(text, "\n== pictures compared with the exact tier (max code diff, mean, % of lit pixels differing)");
    for &format in FORMATS {
        for (scene, other) in [
            (Scene::Sphere, TierSel::Fast),
            (
                Scene::Patch {
                    stretch: 2,
                    lines: 6,
                },
                TierSel::Fast,
            ),
            (
                Scene::Patch {
                    stretch: 2,
                    lines: 6,
                },
                TierSel::F32,
            ),
        ] {
            let case = Case {
                scene,
                model: Model::Phong,
                tier: TierSel::Exact,
                format,
                repeats: if matches!(scene, Scene::Patch { .. }) {
                    bench_scene::case::PATCH_REPEATS
                } else {
                    1
                },
                drawing: Drawing::Whole,
            };
            let (worst, mean, pct) = compare_tiers(case, other);
            let _ = writeln!(
                text,
                "   {:<13} {:<7} {:<5} vs exact: max {worst}, mean {mean:.4}, {pct:.2} %",
                scene.name(),
                format.name(),
                other.name()
            );
        }
    }
    for scene in [Scene::Sphere240, Scene::Torus240] {
        let case = Case {
            scene,
            model: Model::Phong,
            tier: TierSel::Exact,
            format: Format::Rgb565,
            repeats: 1,
            drawing: Drawing::Whole,
        };
        let (worst, mean, pct) = compare_tiers(case, TierSel::Fast);
        let _ = writeln!(
            text,
            "   {:<13} {:<7} {:<5} vs exact: max {worst}, mean {mean:.4}, {pct:.2} %",
            scene.name(),
            Format::Rgb565.name(),
            TierSel::Fast.name()
        );
    }
    print!("{text}");
    println!();
    print!("{bench}");
    if errors.is_empty() {
        println!("host-check: all checksums match, all cases present");
        ExitCode::SUCCESS
    } else {
        for e in &errors {
            eprintln!("host-check: ERROR {e}");
        }
        eprintln!("host-check: {} error(s)", errors.len());
        ExitCode::FAILURE
    }
}

/// The 240 x 240 full frames with a depth buffer: table rows and `scope=scene` BENCH lines,
/// whole-frame instructions (`Frame::new` + depth clear + `Canvas::new` + `draw`), with the
/// split of drawn pieces by loop (`solid`: filled in one colour by the loop choice; `plain`:
/// shaded in the fast Phong loop without its specular term).
fn full_frames(target: &str, fig: &Figures, text: &mut String, bench: &mut String) {
    let _ = writeln!(
        text,
        "   240 x 240 full frames, depth buffer on (Frame::new + depth clear + Canvas::new + draw):"
    );
    let _ = writeln!(
        text,
        "   {:<10} {:<8} {:<6} {:<11} {:>13} {:>7} {:>9} {:>6} {:>6} {:>6} {:>6}",
        "scene",
        "model",
        "tier",
        "machine",
        "instr/frame",
        "pixels",
        "instr/px",
        "drawn",
        "solid",
        "plain",
        "spans"
    );
    for c in frame240_cases() {
        let Some(m) = fig.log.cases.iter().find(|m| m.case == c) else {
            continue;
        };
        let instr = fig.instr(m).round() as u64;
        let s = &m.out.stats;
        let machine = fig
            .log
            .machines
            .get(m.log)
            .map_or("?", |(name, _)| name.as_str());
        let _ = writeln!(
            text,
            "   {:<10} {:<8} {:<6} {:<11} {:>13} {:>7} {:>9.2} {:>6} {:>6} {:>6} {:>6}",
            c.scene.name(),
            c.model.name(),
            c.tier.name(),
            machine,
            instr,
            s.pixels,
            instr as f64 / s.pixels.max(1) as f64,
            s.drawn,
            s.solid,
            s.plain,
            s.spans
        );
        let _ = writeln!(
            bench,
            "BENCH target={target} model={} tier={} format={} scope=scene scene={} depth={} instr_per_frame={instr} pixels={}",
            c.model.name(),
            c.tier.name(),
            c.format.name(),
            c.scene.name(),
            if c.scene.def().depth { "on" } else { "off" },
            s.pixels
        );
    }
}

/// The 240 x 240 frames drawn in bands ([`band_cases`]) beside the whole frames of the same
/// scene (Phong fast): table rows with their ratio to the whole frame (the `frame240`
/// log's, on `mps2-an385` for the M0 code), and `scope=scene ... bands=K` BENCH lines. The
/// line of the micro:bit's draw (with the row index) has the issue's form, `bands=K
/// instr_per_frame=N`; the others say `bands=K vertices=cache|corners instr_per_frame=N`,
/// so that a search for the first never finds them.
fn banded_frames(
    target: &str,
    fig: &Figures,
    text: &mut String,
    bench: &mut String,
    errors: &mut Vec<String>,
) {
    let machine = |m: &Measured| {
        fig.log
            .machines
            .get(m.log)
            .map_or("?".to_string(), |(n, _)| n.clone())
    };
    let _ = writeln!(
        text,
        "   240 x 240 frames in bands of K lines (phong::Bands; Phong fast, Rgb565, depth on), against the whole frame:"
    );
    let _ = writeln!(
        text,
        "   {:<10} {:<22} {:<11} {:>13} {:>8} {:>6} {:>7} {:>8} {:>6}",
        "scene",
        "drawing",
        "machine",
        "instr/frame",
        "x whole",
        "verts",
        "tris",
        "band_out",
        "drawn"
    );
    for whole in frame240_cases().filter(|c| c.model == Model::Phong && c.tier == TierSel::Fast) {
        let Some(w) = fig.log.cases.iter().find(|m| m.case == whole) else {
            continue;
        };
        let base = fig.instr(w).round();
        let banded = [
            (BAND_ROWS, BandVertices::Cache),
            (BAND_ROWS, BandVertices::RowIndex),
            (SPHERE_BAND_ROWS, BandVertices::RowIndex),
            (BAND_ROWS, BandVertices::Corners),
            (RP2040_BAND_ROWS, BandVertices::Cache),
        ]
        .into_iter()
        .flat_map(|(rows, v)| band_cases(rows, v))
        .filter(|c| c.scene == whole.scene);
        let mut rows = vec![(w, "whole frame".to_string())];
        for c in banded {
            if let Some(m) = fig.log.cases.iter().find(|m| m.case == c) {
                if let Drawing::Bands { rows: k, vertices } = c.drawing {
                    rows.push((m, format!("bands={k} {}", vertices.name())));
                }
            }
        }
        for (m, what) in rows {
            let instr = fig.instr(m).round();
            let ratio = instr / base.max(1.0);
            let s = &m.out.stats;
            let _ = writeln!(
                text,
                "   {:<10} {:<22} {:<11} {:>13} {:>8.3} {:>6} {:>7} {:>8} {:>6}",
                whole.scene.name(),
                what,
                machine(m),
                instr as u64,
                ratio,
                s.vertices,
                s.triangles,
                s.outside_band,
                s.drawn
            );
            let Drawing::Bands { rows: k, vertices } = m.case.drawing else {
                continue;
            };
            let head = format!(
                "BENCH target={target} model=phong tier=fast format=rgb565 scope=scene scene={} depth=on bands={k}",
                whole.scene.name()
            );
            let tail = format!(
                "pixels={} machine={} vs_whole={ratio:.3}",
                s.pixels,
                machine(m)
            );
            // The micro:bit's figure (with the row index) has the issue's form; the others
            // name their vertex memory before the figure.
            let _ = match vertices {
                BandVertices::RowIndex => {
                    writeln!(bench, "{head} instr_per_frame={} {tail}", instr as u64)
                }
                v => writeln!(
                    bench,
                    "{head} vertices={} instr_per_frame={} {tail}",
                    v.name(),
                    instr as u64
                ),
            };
        }
    }
    if !fig
        .log
        .cases
        .iter()
        .any(|m| matches!(m.case.drawing, Drawing::Bands { .. }))
    {
        errors.push(format!("{target}: no banded case in the logs"));
    }
}

/// The `scope=setup` figures: per cached vertex and per culled triangle with the cache (the
/// `frame240` image's set-up cases), per drawn triangle (the `tiny` scene's, fast tier) and
/// per span (the patches', fast tier, Rgb565) of Phong and Gouraud: table rows and BENCH
/// lines.
fn setup_lines(
    target: &str,
    fig: &Figures,
    triangle: &HashMap<&str, f64>,
    text: &mut String,
    bench: &mut String,
    errors: &mut Vec<String>,
) {
    let find = |scene| fig.find(scene, Model::Phong, TierSel::Fast, Format::Rgb565);
    let (sphere, torus, off) = (
        find(Scene::Sphere240Vertices),
        find(Scene::Torus240Vertices),
        find(Scene::Offscreen240),
    );
    let mut rows: Vec<(&str, Option<f64>, String)> = Vec::new();
    match (sphere, torus) {
        (Some(s), Some(t)) if t.out.stats.vertices > s.out.stats.vertices => {
            let (vs, vt) = (s.out.stats.vertices, t.out.stats.vertices);
            let machine = fig.log.machines.get(t.log).map_or("?", |(n, _)| n.as_str());
            rows.push((
                "vertex",
                Some((fig.instr(t) - fig.instr(s)) / (vt - vs) as f64),
                format!(
                    "per cached vertex: (torus240-verts {:.0} - sphere240-verts {:.0}) / ({vt} - {vs}); {machine}",
                    fig.instr(t),
                    fig.instr(s)
                ),
            ));
        }
        _ => rows.push(("vertex", None, String::new())),
    }
    match (torus, off) {
        (Some(t), Some(o)) if o.out.stats.triangles > 0 && o.out.stats.drawn == 0 => {
            let s = &o.out.stats;
            rows.push((
                "triangle_culled",
                Some((fig.instr(o) - fig.instr(t)) / s.triangles as f64),
                format!(
                    "per culled triangle, with the cache: (offscreen240 {:.0} - torus240-verts {:.0}) / {} ({} back, {} off screen)",
                    fig.instr(o),
                    fig.instr(t),
                    s.triangles,
                    s.culled_back,
                    s.culled_offscreen
                ),
            ));
        }
        _ => rows.push(("triangle_culled", None, String::new())),
    }
    for (what, model) in [("triangle_phong", "phong"), ("triangle_gouraud", "gouraud")] {
        rows.push((
            what,
            triangle.get(model).copied(),
            format!("per drawn triangle beyond transform+cull: set-up {model}/fast above"),
        ));
    }
    for (what, model) in [
        ("span_phong", Model::Phong),
        ("span_gouraud", Model::Gouraud),
    ] {
        rows.push((
            what,
            fig.per_span(model, TierSel::Fast, Format::Rgb565, errors),
            format!("per span: `per span` of {} fast rgb565 above", model.name()),
        ));
    }
    let _ = writeln!(
        text,
        "   set-up per unit (the scope=setup lines; instructions):"
    );
    for (what, v, how) in rows {
        let Some(v) = v else {
            errors.push(format!(
                "{target}: set-up figure {what} missing (cases not in the logs?)"
            ));
            continue;
        };
        let v = v.round() as i64;
        let _ = writeln!(text, "     {what:<16} {v:>12}  {how}");
        let _ = writeln!(
            bench,
            "BENCH target={target} scope=setup what={what} instr={v}"
        );
    }
}

/// `host-check picture SCENE MODEL TIER FORMAT OUT.ppm`: one case's picture (host render,
/// the boards' are bit-identical), whole, as a binary PPM.
fn picture(args: &[String]) -> Result<(), String> {
    fn rgb<F: PixelFormat>(bytes: &[u8]) -> Vec<u8> {
        bytes
            .chunks_exact(F::BYTES)
            .flat_map(|b| {
                let c = F::unpack(F::load(b));
                (0..3).map(move |k| (c[k] as u32 * 255 / F::MAX_CODES[k].max(1) as u32) as u8)
            })
            .collect()
    }
    let [scene, model, tier, format, out] = args else {
        return Err("usage: host-check picture SCENE MODEL TIER FORMAT OUT.ppm".into());
    };
    let case = Case {
        scene: scene_from(scene).ok_or_else(|| format!("unknown scene {scene}"))?,
        model: model_from(model).ok_or_else(|| format!("unknown model {model}"))?,
        tier: tier_from(tier).ok_or_else(|| format!("unknown tier {tier}"))?,
        format: format_from(format).ok_or_else(|| format!("unknown format {format}"))?,
        repeats: 1,
        drawing: Drawing::Whole,
    };
    let def = case.scene.def();
    let (w, h) = (def.width as usize, def.height as usize);
    let (mut buf, mut depth) = buffers(case.scene, w * h * 3);
    let mut verts = vec![ViewVertex::EMPTY; FULL_VERTEX_LEN];
    let o = run(
        &case,
        &material_for(case.scene),
        &mut buf,
        &mut depth,
        &mut verts,
        &mut [],
        None,
        Some(&mut phong::Scratch::default()),
        &mut NoClock,
    );
    let pixels = match case.format {
        Format::Rgb565 => rgb::<Rgb565Be>(&buf[..w * h * 2]),
        Format::Rgb888 => rgb::<Rgb888>(&buf[..w * h * 3]),
        Format::Gray8 => rgb::<Gray8>(&buf[..w * h]),
    };
    let mut file = format!("P6\n{w} {h}\n255\n").into_bytes();
    file.extend_from_slice(&pixels);
    std::fs::write(out, file).map_err(|e| format!("{out}: {e}"))?;
    println!("CASE {case} {o}");
    Ok(())
}

fn expect() -> ExitCode {
    let mut host = Host::default();
    for c in expected_cases("m0") {
        println!("CASE {c} {}", host.get(&c));
    }
    let _ = PATCHES;
    ExitCode::SUCCESS
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("expect") => expect(),
        Some("report") => report(&args[1..]),
        Some("picture") => match picture(&args[1..]) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("host-check picture: {e}");
                ExitCode::FAILURE
            }
        },
        Some("profile") => match profile::profile(&args[1..]) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("host-check profile: {e}");
                ExitCode::FAILURE
            }
        },
        _ => {
            eprintln!("usage: host-check expect | report m0=LOG[,LOG..] m4f=LOG[,LOG..] | picture SCENE MODEL TIER FORMAT OUT.ppm | profile TRACE STDOUT NM");
            ExitCode::from(2)
        }
    }
}
