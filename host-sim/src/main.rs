//! `phong-sim`: preview, check and regenerate the pictures of the `phong` core on the host.
#![allow(clippy::float_arithmetic, reason = "host-side reporting")]

use clap::{Parser, Subcommand, ValueEnum};
use phong_sim::core_render::{self, TierChoice};
use phong_sim::scene::{self, Scene, Shading};
use phong_sim::{builtin, check, convert::CoreScene, png_out, reference};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Render scenes with the fixed-point `phong` core, compare them with the f64 reference,
/// and regenerate the figures of Phong's 1973 thesis.
///
/// With no command, renders the built-in demo (one sphere under the four shading models,
/// side by side) to `phong-demo.png` in the current folder.
#[derive(Parser)]
#[command(name = "phong-sim", version, about, long_about)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// The core's per-piece loop choice (`phong::Canvas::loop_choice`): `off` draws every
    /// piece with its model's full loop. The pictures are the same either way; this is for
    /// running the same measurements both ways.
    #[arg(long, global = true, value_enum, default_value = "on")]
    loop_choice: Switch,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Switch {
    On,
    Off,
}

#[derive(Subcommand)]
enum Command {
    /// Render a scene file (docs/scene-format.md) with the fixed-point core to a PNG.
    Render {
        /// The scene file (JSON).
        scene: PathBuf,
        /// Where to write the PNG.
        #[arg(short, long)]
        output: PathBuf,
        /// Override the scene's shading model.
        #[arg(long)]
        shading: Option<Model>,
        /// The core's accuracy tier.
        #[arg(long, value_enum, default_value = "exact")]
        tier: Tier,
    },
    /// Render a scene with the core and with the f64 reference and report the difference in
    /// the format's own LSB (max, mean, 99.9th percentile, exact fraction, coverage).
    Check {
        /// The scene file (JSON).
        scene: PathBuf,
        /// Print one JSON object instead of a table.
        #[arg(long)]
        json: bool,
        /// The core's accuracy tier.
        #[arg(long, value_enum, default_value = "exact")]
        tier: Tier,
        /// Use the reference's own f64 geometry and coverage (default: shade in f64 on the
        /// core's snapped geometry and coverage, so only arithmetic differs).
        #[arg(long)]
        end_to_end: bool,
        /// Override the scene's shading model.
        #[arg(long)]
        shading: Option<Model>,
        /// Write an error heat map PNG (black exact; blue, green, yellow, red for 1, 2, 3,
        /// 4+ LSB; magenta coverage mismatch).
        #[arg(long)]
        heatmap: Option<PathBuf>,
    },
    /// Regenerate a figure of the thesis (or `all`) as PNGs in DIR.
    Figure {
        /// The figure: see `phong-sim figure list`.
        name: String,
        /// The folder to write into (created if missing).
        #[arg(short, long, default_value = "figures")]
        output: PathBuf,
    },
    /// Print every ROM table's size, domain and measured worst error against f64.
    Tables,
    /// Measure the error budgets: every built-in scene under every model, pixel format and
    /// tier, and Phong on a highlight sphere at each exponent (the figures in the README).
    Budgets,
    /// Run random stress cases (degenerate geometry, extreme normals and lighting, cameras
    /// crossing the geometry): each must not panic, must be deterministic, must stay inside
    /// the target, and where well conditioned must meet the error budget.
    Stress {
        /// How many cases.
        #[arg(long, default_value_t = 1000)]
        cases: u64,
        /// The first case's seed (cases are seed, seed + 1, ...).
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// The core's accuracy tier.
        #[arg(long, value_enum, default_value = "exact")]
        tier: Tier,
    },
    /// Bake an OBJ model into a Rust source file for flash, ready to `include!` in a `no_std`
    /// crate that depends on `phong`.
    ///
    /// The file holds `pub static POSITIONS: [phong::Point; N]` (Q8.24), `NORMALS:
    /// [phong::UnitVec; N]` (Q2.30), `TRIANGLES: [[u16; 3]; T]` and `MESH: phong::Mesh<'static>`
    /// over them, with fully qualified paths, under a header with the command that made it,
    /// the counts, the model's bounds and the bytes of flash each array takes. The numbers are
    /// converted exactly as `phong-sim render` converts a scene naming the same OBJ with the
    /// same `normals`, so a board draws the simulator's picture bit for bit (with --scale 1).
    /// The same model and options always give the same bytes.
    ///
    /// Fails, writing nothing, if the model cannot be read, has no faces, has a coordinate
    /// that times --scale is outside -128..128 (the message names the vertex and the largest
    /// --scale that fits), lacks a normal at a corner with --normals file, or has more than
    /// 65535 vertices (u16 indices; with --normals file, distinct position/normal pairs).
    ///
    /// Example: `phong-sim bake host-sim/tests/data/models/torus-knot.obj -o
    /// firmware/models/torus_knot.rs`
    Bake {
        /// The Wavefront OBJ model (`v`, `vn`, `f`; polygons are fanned from their first
        /// corner, as in a scene).
        model: PathBuf,
        /// Vertex normals: the OBJ's own `vn` (`file`), or computed from the polygons as a
        /// scene's `normals` would be (mean of unit face normals, area-weighted, or the
        /// thesis' eq. 4.3).
        #[arg(long, value_enum, default_value = "average")]
        normals: Normals,
        /// Multiply every coordinate by S before converting (finite, above 0).
        #[arg(
            long,
            value_name = "S",
            default_value_t = 1.0,
            allow_negative_numbers = true
        )]
        scale: f64,
        /// The Rust file to write.
        #[arg(short, long, value_name = "MESH.rs")]
        output: PathBuf,
    },
    /// Run random cases straight through the core's public API (any value of every setting,
    /// every model, tier, pixel format, depth on and off): each must end in a clear error or
    /// a picture, never a panic, and the same twice. Build with `--profile stress` so an
    /// overflow is a failing case.
    StressApi {
        /// How many cases.
        #[arg(long, default_value_t = 100_000)]
        cases: u64,
        /// The first case's seed (cases are seed, seed + 1, ...).
        #[arg(long, default_value_t = 0)]
        seed: u64,
    },
}

#[derive(Clone, Copy, ValueEnum)]
enum Tier {
    Exact,
    Fast,
}

#[derive(Clone, Copy, ValueEnum)]
enum Normals {
    File,
    Average,
    Area,
    Edges,
}

impl From<Normals> for scene::NormalMethod {
    fn from(n: Normals) -> scene::NormalMethod {
        match n {
            Normals::File => scene::NormalMethod::File,
            Normals::Average => scene::NormalMethod::Average,
            Normals::Area => scene::NormalMethod::Area,
            Normals::Edges => scene::NormalMethod::Edges,
        }
    }
}

#[derive(Clone, Copy, ValueEnum)]
enum Model {
    Faceted,
    Warnock,
    Gouraud,
    Phong,
}

impl From<Model> for Shading {
    fn from(m: Model) -> Shading {
        match m {
            Model::Faceted => Shading::Faceted,
            Model::Warnock => Shading::Warnock,
            Model::Gouraud => Shading::Gouraud,
            Model::Phong => Shading::Phong,
        }
    }
}

impl From<Tier> for TierChoice {
    fn from(t: Tier) -> TierChoice {
        match t {
            Tier::Exact => TierChoice::Exact,
            Tier::Fast => TierChoice::Fast,
        }
    }
}

fn load(path: &Path, shading: Option<Model>) -> Result<Scene, String> {
    let mut s = scene::load_scene(path).map_err(|e| e.to_string())?;
    if let Some(m) = shading {
        s.shading = m.into();
    }
    Ok(s)
}

fn core_image(s: &Scene, tier: TierChoice) -> Result<core_render::CoreImage, String> {
    let name = s
        .source
        .as_ref()
        .map(|p| p.display().to_string())
        .unwrap_or_else(|| "(built-in)".into());
    let core = CoreScene::new(s).map_err(|e| format!("{name}: {e}"))?;
    core_render::render(s, &core, tier).map_err(|e| format!("{name}: {e}"))
}

fn demo() -> Result<(), String> {
    let panels: Vec<_> = builtin::MODELS
        .iter()
        .map(|&m| core_image(&builtin::demo(m), TierChoice::Exact))
        .collect::<Result<_, _>>()?;
    let (w, h) = (panels[0].width, panels[0].height);
    let mut rgb = vec![[0u8; 3]; (w * 4 * h) as usize];
    for (k, p) in panels.iter().enumerate() {
        for y in 0..h {
            for x in 0..w {
                rgb[(y * w * 4 + k as u32 * w + x) as usize] =
                    png_out::widen(p.format, p.codes[(y * w + x) as usize]);
            }
        }
    }
    let path = PathBuf::from("phong-demo.png");
    png_out::write(&path, &png_out::encode_rgb8(w * 4, h, &rgb))
        .map_err(|e| format!("{}: {e}", path.display()))?;
    let full = std::fs::canonicalize(&path).unwrap_or(path);
    println!(
        "wrote {} ({}x{}: faceted, Warnock, Gouraud, Phong)",
        full.display(),
        w * 4,
        h
    );
    Ok(())
}

fn run(cli: Cli) -> Result<(), String> {
    core_render::set_loop_choice(cli.loop_choice == Switch::On);
    match cli.command {
        None => demo(),
        Some(Command::Render {
            scene,
            output,
            shading,
            tier,
        }) => {
            let s = load(&scene, shading)?;
            let img = core_image(&s, tier.into())?;
            png_out::write(
                &output,
                &png_out::encode(img.width, img.height, img.format, &img.codes),
            )
            .map_err(|e| format!("{}: {e}", output.display()))?;
            println!("wrote {}", output.display());
            Ok(())
        }
        Some(Command::Check {
            scene,
            json,
            tier,
            end_to_end,
            shading,
            heatmap,
        }) => {
            let s = load(&scene, shading)?;
            let img = core_image(&s, tier.into())?;
            let r = if end_to_end {
                reference::render(&s)
            } else {
                reference::render_on(&s, &img.coverage)
            };
            let report = check::compare(&img, &r);
            if json {
                println!("{}", report.to_json());
            } else {
                print!("{}", report.to_text());
            }
            if let Some(path) = heatmap {
                let map = check::heatmap(&img, &r);
                png_out::write(&path, &png_out::encode_rgb8(img.width, img.height, &map))
                    .map_err(|e| format!("{}: {e}", path.display()))?;
            }
            Ok(())
        }
        Some(Command::Figure { name, output }) => {
            if name == "list" {
                for n in phong_sim::figures::NAMES {
                    println!("{n}");
                }
                return Ok(());
            }
            std::fs::create_dir_all(&output).map_err(|e| format!("{}: {e}", output.display()))?;
            let names: Vec<&str> = if name == "all" {
                phong_sim::figures::NAMES.to_vec()
            } else {
                vec![name.as_str()]
            };
            let bar = indicatif::ProgressBar::new(names.len() as u64);
            if names.len() == 1 {
                bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
            }
            for n in names {
                bar.set_message(n.to_string());
                let files = phong_sim::figures::render(n, &output)?;
                bar.suspend(|| {
                    for f in &files {
                        println!("wrote {}", f.display());
                    }
                });
                bar.inc(1);
            }
            bar.finish_and_clear();
            Ok(())
        }
        Some(Command::Stress { cases, seed, tier }) => {
            let bar = indicatif::ProgressBar::new(cases);
            let mut compared = 0u64;
            let mut worst = 0u32;
            let mut failures = Vec::new();
            for k in seed..seed.saturating_add(cases) {
                match phong_sim::stress::run(k, tier.into()) {
                    Ok(o) => {
                        compared += o.compared as u64;
                        if o.compared {
                            worst = worst.max(o.max_error);
                        }
                    }
                    Err(e) => {
                        bar.suspend(|| eprintln!("{e}"));
                        failures.push(k);
                    }
                }
                bar.inc(1);
            }
            bar.finish_and_clear();
            println!(
                "{cases} cases from seed {seed}: {} failed; {compared} compared with the reference, worst {worst} LSB",
                failures.len()
            );
            if failures.is_empty() {
                Ok(())
            } else {
                Err(format!("failing seeds: {failures:?}"))
            }
        }
        Some(Command::StressApi { cases, seed }) => {
            use phong_sim::api_stress;
            let bar = indicatif::ProgressBar::new(cases);
            bar.set_draw_target(indicatif::ProgressDrawTarget::stderr_with_hz(2));
            let mut kinds = std::collections::BTreeMap::<String, u64>::new();
            let mut failures = Vec::new();
            let start = std::time::Instant::now();
            for k in seed..seed.saturating_add(cases) {
                match std::panic::catch_unwind(|| api_stress::run(k)) {
                    Ok(Ok(o)) => *kinds.entry(o.label()).or_default() += 1,
                    Ok(Err(e)) => {
                        bar.suspend(|| eprintln!("seed {k}: {e}"));
                        failures.push(k);
                    }
                    Err(_) => {
                        bar.suspend(|| eprintln!("seed {k}: panicked"));
                        failures.push(k);
                    }
                }
                bar.inc(1);
            }
            bar.finish_and_clear();
            println!(
                "{cases} API cases from seed {seed} in {:.1} s: {} failed",
                start.elapsed().as_secs_f64(),
                failures.len()
            );
            for (kind, n) in &kinds {
                println!("{n:>10}  {kind}");
            }
            if failures.is_empty() {
                Ok(())
            } else {
                Err(format!("failing seeds: {failures:?}"))
            }
        }
        Some(Command::Budgets) => {
            use phong_sim::budgets;
            let scenes: Vec<(String, Scene)> = builtin::scenes()
                .into_iter()
                .map(|(n, s)| (n.to_string(), s))
                .collect();
            println!("| scene | model | format | tier | n | max | p99.9 | exact | budget |");
            println!("|---|---|---|---|---|---|---|---|---|");
            for r in budgets::matrix(&scenes)? {
                println!(
                    "| {} | {:?} | {:?} | {:?} | {} | {} | {} | {:.3}% | {} {} |",
                    r.scene,
                    r.shading,
                    r.format,
                    r.tier,
                    r.exponent,
                    r.max(),
                    r.report.p999_error.iter().max().unwrap_or(&0),
                    100.0 * r.exact(),
                    r.budget.map_or("-".into(), |b| format!("<= {b}")),
                    if r.passes() { "ok" } else { "MISSED" }
                );
            }
            println!("\nEnd to end (the reference's own geometry), exact tier:\n");
            println!("| scene | model | coverage mismatches | on silhouette of px | owner mismatches | interior worst | interior p99.9 |");
            println!("|---|---|---|---|---|---|---|");
            for (name, base) in &scenes {
                for shading in builtin::MODELS {
                    let mut s = base.clone();
                    s.shading = shading;
                    let e = budgets::end_to_end(name, &s, TierChoice::Exact)?;
                    println!(
                        "| {name} | {shading:?} | {} | {} of {} | {} | {} | {} |",
                        e.mismatches,
                        e.mismatches - e.off_silhouette,
                        e.silhouette,
                        e.owner_mismatches,
                        e.interior.max_error.iter().max().unwrap_or(&0),
                        e.interior.p999_error.iter().max().unwrap_or(&0)
                    );
                }
            }
            println!("\n| n | exact max | exact exact% | fast max | fast exact% | rgb565 exact max | rgb565 exact% |");
            println!("|---|---|---|---|---|---|---|");
            for e in budgets::EXPONENTS {
                let m = |f, t| budgets::measure("highlight", &budgets::highlight_sphere(e, f), t);
                let a = m(scene::PixelFormat::Rgb888, TierChoice::Exact)?;
                let b = m(scene::PixelFormat::Rgb888, TierChoice::Fast)?;
                let c = m(scene::PixelFormat::Rgb565, TierChoice::Exact)?;
                println!(
                    "| {e} | {} | {:.3}% | {} | {:.3}% | {} | {:.3}% |",
                    a.max(),
                    100.0 * a.exact(),
                    b.max(),
                    100.0 * b.exact(),
                    c.max(),
                    100.0 * c.exact()
                );
            }
            Ok(())
        }
        Some(Command::Bake {
            model,
            normals,
            scale,
            output,
        }) => {
            let opts = phong_sim::bake::Options {
                normals: normals.into(),
                scale,
            };
            let baked =
                phong_sim::bake::bake_file(&model, &output, &opts).map_err(|e| e.to_string())?;
            std::fs::write(&output, &baked.source)
                .map_err(|e| format!("{}: {e}", output.display()))?;
            println!(
                "wrote {}: {} vertices, {} triangles",
                output.display(),
                baked.mesh.positions.len(),
                baked.mesh.triangles.len()
            );
            Ok(())
        }
        Some(Command::Tables) => {
            print!("{}", phong_sim::tables::report());
            Ok(())
        }
    }
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("phong-sim: {e}");
            ExitCode::FAILURE
        }
    }
}
