//! Comparing the core with the f64 reference: error figures in the format's own LSB.
#![allow(clippy::float_arithmetic, reason = "statistics of the host comparison")]

use crate::core_render::CoreImage;
use crate::reference::RefImage;
use crate::scene::PixelFormat;

/// Error figures of one comparison, per channel (gray8 reports one channel).
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// Channels compared (3, or 1 for gray8).
    pub channels: usize,
    /// Pixels covered in both pictures (the ones compared).
    pub compared: usize,
    /// Worst absolute error, in the channel's LSB.
    pub max_error: Vec<u32>,
    /// Mean absolute error.
    pub mean_error: Vec<f64>,
    /// 99.9th percentile of the absolute error.
    pub p999_error: Vec<u32>,
    /// Fraction of compared pixels whose code is exactly the reference's.
    pub exact_fraction: Vec<f64>,
    /// Pixels covered in one picture and not the other.
    pub coverage_mismatch: usize,
    /// The same figures restricted to pixels whose 3x3 neighbourhood is covered in both
    /// (interior pixels, away from silhouettes).
    pub interior: Option<Box<Report>>,
}

fn channels(f: PixelFormat) -> usize {
    if f == PixelFormat::Gray8 {
        1
    } else {
        3
    }
}

/// Compares `core` with `reference` over the pixels `keep` selects (covered in both).
fn figures(core: &CoreImage, reference: &RefImage, keep: &dyn Fn(usize) -> bool) -> Report {
    let ch = channels(core.format);
    let mut hist = vec![vec![0usize; 256]; ch];
    let mut compared = 0usize;
    for i in 0..core.codes.len() {
        if !keep(i) {
            continue;
        }
        compared += 1;
        for (c, h) in hist.iter_mut().enumerate() {
            let e =
                (core.codes[i][c] as i32 - reference.codes[i][c] as i32).unsigned_abs() as usize;
            h[e] += 1;
        }
    }
    let n = compared.max(1) as f64;
    let max_error = hist
        .iter()
        .map(|h| h.iter().rposition(|&k| k > 0).unwrap_or(0) as u32)
        .collect();
    let mean_error = hist
        .iter()
        .map(|h| {
            h.iter()
                .enumerate()
                .map(|(e, &k)| (e * k) as f64)
                .sum::<f64>()
                / n
        })
        .collect();
    let p999_error = hist
        .iter()
        .map(|h| {
            // Smallest e with at least 99.9% of the pixels at or below it.
            let need = (0.999 * compared as f64).ceil() as usize;
            let mut acc = 0;
            for (e, &k) in h.iter().enumerate() {
                acc += k;
                if acc >= need {
                    return e as u32;
                }
            }
            0
        })
        .collect();
    let exact_fraction = hist
        .iter()
        .map(|h| if compared == 0 { 1.0 } else { h[0] as f64 / n })
        .collect();
    Report {
        channels: ch,
        compared,
        max_error,
        mean_error,
        p999_error,
        exact_fraction,
        coverage_mismatch: 0,
        interior: None,
    }
}

/// Compares a core picture with a reference picture over the pixels `keep` selects (which
/// should be covered in both).
pub fn compare_on(core: &CoreImage, reference: &RefImage, keep: &dyn Fn(usize) -> bool) -> Report {
    figures(core, reference, keep)
}

/// Compares a core picture with a reference picture of the same scene.
pub fn compare(core: &CoreImage, reference: &RefImage) -> Report {
    let covered_core: Vec<bool> = core.coverage.owner.iter().map(|&o| o != u32::MAX).collect();
    let both = |i: usize| covered_core[i] && reference.covered[i];
    let mut r = figures(core, reference, &both);
    r.coverage_mismatch = (0..covered_core.len())
        .filter(|&i| covered_core[i] != reference.covered[i])
        .count();
    let (w, h) = (core.width as i64, core.height as i64);
    let interior = |i: usize| {
        let (x, y) = ((i as i64) % w, (i as i64) / w);
        (-1..=1).all(|dy| {
            (-1..=1).all(|dx| {
                let (xx, yy) = (x + dx, y + dy);
                xx >= 0 && yy >= 0 && xx < w && yy < h && both((yy * w + xx) as usize)
            })
        })
    };
    r.interior = Some(Box::new(figures(core, reference, &interior)));
    r
}

impl Report {
    /// The report as one JSON object (`max_error`, `mean_error`, `p999_error`,
    /// `exact_fraction` per channel; `coverage_mismatch`; the same for `interior`).
    pub fn to_json(&self) -> serde_json::Value {
        let mut v = serde_json::json!({
            "channels": self.channels,
            "compared": self.compared,
            "max_error": self.max_error,
            "mean_error": self.mean_error,
            "p999_error": self.p999_error,
            "exact_fraction": self.exact_fraction,
            "coverage_mismatch": self.coverage_mismatch,
        });
        if let Some(i) = &self.interior {
            v["interior"] = i.to_json();
        }
        v
    }

    /// The report as text.
    pub fn to_text(&self) -> String {
        let names = if self.channels == 1 {
            vec!["gray"]
        } else {
            vec!["red", "green", "blue"]
        };
        let mut s = format!(
            "pixels compared: {}   coverage mismatches: {}\n{:>6} {:>5} {:>9} {:>7} {:>9}\n",
            self.compared, self.coverage_mismatch, "", "max", "mean", "p99.9", "exact"
        );
        for (c, name) in names.iter().enumerate() {
            s += &format!(
                "{:>6} {:>5} {:>9.5} {:>7} {:>8.3}%\n",
                name,
                self.max_error[c],
                self.mean_error[c],
                self.p999_error[c],
                100.0 * self.exact_fraction[c]
            );
        }
        if let Some(i) = &self.interior {
            s += &format!(
                "interior (3x3 neighbourhood covered in both): {} px, max {:?}, p99.9 {:?}\n",
                i.compared, i.max_error, i.p999_error
            );
        }
        s
    }
}

/// A heat map of the absolute error (worst channel): black exact, then blue, green, yellow,
/// red for 1, 2, 3, 4+ LSB; coverage mismatches magenta; background dark gray.
pub fn heatmap(core: &CoreImage, reference: &RefImage) -> Vec<[u8; 3]> {
    let ch = channels(core.format);
    (0..core.codes.len())
        .map(|i| {
            let cc = core.coverage.owner[i] != u32::MAX;
            match (cc, reference.covered[i]) {
                (false, false) => [24, 24, 24],
                (true, true) => {
                    let e = (0..ch)
                        .map(|c| {
                            (core.codes[i][c] as i32 - reference.codes[i][c] as i32).unsigned_abs()
                        })
                        .max()
                        .unwrap_or(0);
                    match e {
                        0 => [0, 0, 0],
                        1 => [0, 80, 255],
                        2 => [0, 200, 0],
                        3 => [255, 220, 0],
                        _ => [255, 0, 0],
                    }
                }
                _ => [255, 0, 255],
            }
        })
        .collect()
}
