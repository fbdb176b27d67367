//! The markdown report: one table per scene, and the goals checked against the figures of
//! the same run.

use crate::measure::{Entry, Errors, SceneResult};
use crate::variants::Variant;
use phong_sim::scene::PixelFormat;
use std::fmt::Write;

/// The conditions every figure was measured under.
#[derive(Clone, Debug)]
pub struct Conditions {
    /// CPU model (`lscpu`'s model name).
    pub cpu: String,
    /// Cores available.
    pub cores: usize,
    /// rustc version.
    pub rustc: String,
    /// The build profile as the script set it.
    pub profile: String,
    /// Timing time per variant and rounds.
    pub budget_ms: u64,
    /// Rounds of the interleaved timing.
    pub rounds: usize,
}

fn lsb(e: &Errors) -> String {
    format!("{} | {} | {:.2}%", e.max, e.p999, 100.0 * e.exact)
}

/// The ratio of `e`'s per-pixel time to `base`'s, as text.
fn ratio(e: &Entry, base: Option<&Entry>) -> String {
    base.map_or("-".into(), |b| {
        format!("{:.2}", e.ns_pixel() / b.ns_pixel())
    })
}

/// The variant's own format's Gouraud and exact Phong (rgb888 for the alternatives).
fn bases(r: &SceneResult, v: Variant) -> (Option<&Entry>, Option<&Entry>) {
    let f = v.format();
    (r.get(Variant::gouraud(f)), r.get(Variant::exact(f)))
}

/// One scene's table.
pub fn table(r: &SceneResult) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "#### {} ({} x {})\n", r.name, r.size.0, r.size.1);
    s += "| variant | px | tri | ns/px | ns/tri | x Gouraud | x exact Phong | worst | p99.9 | exact \
          | worst vs f64 Phong | p99.9 vs f64 Phong | snapped: worst, exact |\n";
    s += "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for e in &r.entries {
        let (g, x) = bases(r, e.variant);
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.2} | {:.0} | {} | {} | {} | {} | {} | {} |",
            e.variant.name(),
            e.counts.pixels,
            e.counts.triangles,
            e.ns_pixel(),
            e.ns_triangle(),
            ratio(e, g),
            ratio(e, x),
            lsb(&e.err),
            e.vs_phong.max,
            e.vs_phong.p999,
            e.snapped.map_or("-".into(), |x| format!(
                "{}, {:.2}%",
                x.max,
                100.0 * x.exact
            )),
        );
    }
    s
}

fn verdict(ok: bool) -> &'static str {
    if ok {
        "**met**"
    } else {
        "**missed**"
    }
}

/// The goals, checked on every scene of the run.
pub fn goals(results: &[SceneResult]) -> String {
    let mut s = String::new();
    s += "1. Fast tier at most 2x the cost of Gouraud per pixel (same format):\n";
    for r in results {
        let mut parts = Vec::new();
        for f in [PixelFormat::Rgb565, PixelFormat::Rgb888, PixelFormat::Gray8] {
            if let (Some(fast), Some(g)) = (r.get(Variant::fast(f)), r.get(Variant::gouraud(f))) {
                let q = fast.ns_pixel() / g.ns_pixel();
                parts.push(format!("{:?} {q:.2}x {}", f, verdict(q <= 2.0)));
            }
        }
        let _ = writeln!(s, "   - {}: {}", r.name, parts.join(", "));
    }
    s += "2. Exact tier faster than the f32 version of the same algorithm (std `sqrt`/`powf`, \
          gamma by `powf`) and more accurate (rgb888):\n";
    let f32_std = Variant::F32 {
        maths: crate::variants::MathsChoice::Std,
        gamma: crate::variants::GammaChoice::Powf,
    };
    let f32_tab = Variant::F32 {
        maths: crate::variants::MathsChoice::Std,
        gamma: crate::variants::GammaChoice::Table,
    };
    for r in results {
        let ex = r.get(Variant::exact(PixelFormat::Rgb888));
        for alt in [f32_std, f32_tab] {
            if let (Some(ex), Some(a)) = (ex, r.get(alt)) {
                let q = ex.ns_pixel() / a.ns_pixel();
                let better = ex.err.max <= a.err.max
                    && ex.err.p999 <= a.err.p999
                    && ex.err.exact >= a.err.exact;
                let _ = writeln!(
                    s,
                    "   - {} vs {}: time {q:.2}x {}; error worst {} vs {}, p99.9 {} vs {}, exact {:.2}% vs {:.2}% {}",
                    r.name,
                    alt.name(),
                    verdict(q < 1.0),
                    ex.err.max,
                    a.err.max,
                    ex.err.p999,
                    a.err.p999,
                    100.0 * ex.err.exact,
                    100.0 * a.err.exact,
                    verdict(better)
                );
            }
        }
    }
    s += "3. Both tiers faster than euc (rgb888):\n";
    for r in results {
        let euc = r.get(Variant::Euc);
        let ex = r.get(Variant::exact(PixelFormat::Rgb888));
        let fast = r.get(Variant::fast(PixelFormat::Rgb888));
        if let (Some(euc), Some(ex), Some(fast)) = (euc, ex, fast) {
            let (qe, qf) = (
                ex.ns_pixel() / euc.ns_pixel(),
                fast.ns_pixel() / euc.ns_pixel(),
            );
            let _ = writeln!(
                s,
                "   - {}: exact {qe:.2}x of euc {}, fast {qf:.2}x {}",
                r.name,
                verdict(qe < 1.0),
                verdict(qf < 1.0)
            );
        }
    }
    s
}

/// The whole generated section.
pub fn section(c: &Conditions, results: &[SceneResult]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Measured on {} ({} cores), {}, {}; each variant timed about {} ms in {} interleaved \
         rounds (the fastest batch: interference only slows). Times are per frame divided by the pixels shaded (`px`) or the \
         triangles drawn (`tri`) in that frame; compare the ratios, which come from the same \
         run. Errors: worst, 99.9th percentile and exact fraction of the worst channel against \
         the f64 reference of the same model and format (`reference::render`, its own geometry), \
         over pixels covered in both, in the format's own LSB (rgb565: 5/6-bit codes); `vs f64 \
         Phong` compares with the f64 Phong picture instead (what a cheaper model costs); \
         `snapped` (core only) with f64 shading on the core's own snapped geometry and coverage \
         (`reference::render_on`, as the error budgets do), so only the shading arithmetic \
         differs.\n",
        c.cpu, c.cores, c.rustc, c.profile, c.budget_ms, c.rounds
    );
    for r in results {
        s += &table(r);
        s += "\n";
    }
    s += "#### Goals (this run)\n\n";
    s += &goals(results);
    s
}

/// Replaces the text between `begin` and `end` markers in `doc` (appends both if missing).
pub fn splice(doc: &str, begin: &str, end: &str, body: &str) -> String {
    match (doc.find(begin), doc.find(end)) {
        (Some(b), Some(e)) if e > b => format!("{}{begin}\n{body}{}", &doc[..b], &doc[e..]),
        _ => format!("{doc}\n{begin}\n{body}{end}\n"),
    }
}

#[cfg(test)]
mod tests {
    use super::splice;

    #[test]
    fn splice_replaces_between_markers() {
        let doc = "a\n<!-- b -->\nold\n<!-- e -->\nz\n";
        assert_eq!(
            splice(doc, "<!-- b -->", "<!-- e -->", "new\n"),
            "a\n<!-- b -->\nnew\n<!-- e -->\nz\n"
        );
        assert_eq!(splice("a\n", "<b>", "<e>", "x\n"), "a\n\n<b>\nx\n<e>\n");
    }
}
