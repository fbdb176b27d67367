//! The host side of the Cortex-M benchmark.
//!
//! - `host-check expect`: renders every benchmark case on the host and prints its checksum.
//! - `host-check report m0=LOG[,LOG..] m4f=LOG[,LOG..]`: reads the QEMU logs, renders every
//!   case they name on the host with the same code (`bench-scene`) and fails on any
//!   checksum or counter mismatch, on a failed calibration or on a missing case; then turns
//!   SysTick ticks into instructions and prints the table and the `BENCH` lines.
//!
//! Instructions per tick are `1e9 / f_cpu` (QEMU `-icount shift=0`: 1 ns per instruction).

use bench_scene::case::{Format, Model, TierSel, FORMATS, MODELS, PATCHES, TIERS};
use bench_scene::scene::{material, Scene};
use bench_scene::{cases, run, Case, NoClock, Outcome, FRAME_BYTES};
use phong::{Gray8, PixelFormat, Rgb565Be, Rgb888};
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
    };
    let mut out = Outcome {
        ticks: num("ticks")?,
        ..Default::default()
    };
    out.stats.pixels = num("px")? as u32;
    out.stats.spans = num("spans")? as u32;
    out.stats.triangles = num("tris")? as u32;
    out.stats.drawn = num("drawn")? as u32;
    out.stats.culled_back = num("back")? as u32;
    out.stats.culled_offscreen = num("off")? as u32;
    out.checksum =
        u32::from_str_radix(get("sum")?, 16).map_err(|e| format!("sum: {e} in: {line}"))?;
    Ok(Measured { case, out })
}

/// A target's parsed logs.
#[derive(Default)]
struct TargetLog {
    hz: u64,
    machine: String,
    cases: Vec<Measured>,
    setup: BTreeMap<String, (u64, u64)>,
    mem: Vec<String>,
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
        for line in text.lines() {
            let f = fields(line);
            match line.split_whitespace().next() {
                Some("INFO") => {
                    if f.get("target") != Some(&target) {
                        errors.push(format!("{path}: not a {target} log: {line}"));
                    }
                    log.hz = f.get("hz").and_then(|h| h.parse().ok()).unwrap_or(0);
                    log.machine = f.get("machine").unwrap_or(&"?").to_string();
                }
                Some("CAL") => cal_ok = f.get("ok") == Some(&"1"),
                Some("SETUP") => {
                    let n = f.get("n").and_then(|v| v.parse().ok()).unwrap_or(1);
                    let t = f.get("ticks").and_then(|v| v.parse().ok()).unwrap_or(0);
                    log.setup
                        .insert(f.get("what").unwrap_or(&"?").to_string(), (n, t));
                }
                Some("CASE") => match parse_case(line) {
                    Ok(m) => log.cases.push(m),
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
    }
    if log.hz == 0 {
        errors.push(format!("{target}: no INFO line with the clock"));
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
            let m = material();
            let mut buf = vec![0u8; FRAME_BYTES];
            run(case, &m, &mut buf, &mut NoClock)
        })
    }
}

fn check(target: &str, log: &TargetLog, host: &mut Host, errors: &mut Vec<String>) -> usize {
    let mut ok = 0;
    for m in &log.cases {
        let h = host.get(&m.case);
        let (a, b) = (&m.out.stats, &h.stats);
        let same = m.out.checksum == h.checksum
            && a.pixels == b.pixels
            && a.spans == b.spans
            && a.triangles == b.triangles
            && a.drawn == b.drawn
            && a.culled_back == b.culled_back
            && a.culled_offscreen == b.culled_offscreen;
        if same {
            ok += 1;
        } else {
            errors.push(format!(
                "{target}: MISMATCH {}: board sum={:08x} px={} spans={} drawn={}, host sum={:08x} px={} spans={} drawn={}",
                m.case, m.out.checksum, a.pixels, a.spans, a.drawn, h.checksum, b.pixels, b.spans, b.drawn
            ));
        }
    }
    for c in cases() {
        if !log.cases.iter().any(|m| m.case == c) {
            errors.push(format!("{target}: case missing from the logs: {c}"));
        }
    }
    ok
}

struct Figures<'a> {
    log: &'a TargetLog,
    ipt: f64,
}

impl Figures<'_> {
    fn find(&self, scene: Scene, model: Model, tier: TierSel, format: Format) -> Option<&Measured> {
        self.log.cases.iter().find(|m| {
            m.case.scene == scene
                && m.case.model == model
                && m.case.tier == tier
                && m.case.format == format
        })
    }
    fn instr(&self, m: &Measured) -> f64 {
        m.out.ticks as f64 * self.ipt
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
    let m = material();
    let render = |c: &Case| {
        // Room for the whole picture, so `run` draws it in one band.
        let mut buf = vec![0u8; 48 * 48 * 3];
        run(c, &m, &mut buf, &mut NoClock);
        let def = c.scene.def();
        let n = def.width as usize * def.height as usize;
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
        let matched = check(target, &log, &mut host, &mut errors);
        let fig = Figures {
            log: &log,
            ipt: 1e9 / log.hz.max(1) as f64,
        };
        let _ = writeln!(
            text,
            "\n== {target}: QEMU {} ({} MHz), -icount shift=0, release + LTO; INSTRUCTIONS (not cycles)",
            log.machine,
            log.hz / 1_000_000
        );
        let _ = writeln!(
            text,
            "   {matched} pictures bit-identical to the host render (x86_64, same code)"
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
        for (what, (n, t)) in &log.setup {
            let _ = writeln!(
                text,
                "     {what:<30} {:>12.0} per call",
                *t as f64 * fig.ipt / *n as f64
            );
        }
        for tier in TIERS {
            let off = fig.find(Scene::Offscreen, Model::Phong, tier, FORMATS[0]);
            if let Some(off) = off {
                let per = fig.instr(off) / off.out.stats.triangles.max(1) as f64;
                let _ = writeln!(
                    text,
                    "     {:<30} {per:>12.0} per triangle ({} triangles, all culled off screen; 3 corners each)",
                    format!("off-screen transform+cull/{}", tier.name()),
                    off.out.stats.triangles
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

fn expect() -> ExitCode {
    let mut host = Host::default();
    for c in cases() {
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
        Some("profile") => match profile::profile(&args[1..]) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("host-check profile: {e}");
                ExitCode::FAILURE
            }
        },
        _ => {
            eprintln!("usage: host-check expect | report m0=LOG[,LOG..] m4f=LOG[,LOG..] | profile TRACE STDOUT NM");
            ExitCode::from(2)
        }
    }
}
