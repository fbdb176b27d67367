//! The Pareto plot: time per pixel (log scale) against worst and 99.9th-percentile error,
//! one labelled point per variant, the Pareto front as a staircase. Drawn with
//! embedded-graphics (lines, discs, its built-in mono fonts: no system fonts) into an RGB
//! buffer, encoded by `phong_sim::png_out`.

use crate::measure::{Entry, SceneResult};
use crate::variants::Variant;
use embedded_graphics::mono_font::ascii::{FONT_6X10, FONT_7X13, FONT_9X15_BOLD};
use embedded_graphics::mono_font::{MonoFont, MonoTextStyle};
use embedded_graphics::pixelcolor::Rgb888;
use embedded_graphics::prelude::*;
use embedded_graphics::primitives::{Circle, Line, PrimitiveStyle, Rectangle};
use embedded_graphics::text::{Alignment, Baseline, Text, TextStyleBuilder};
use phong_sim::scene::Shading;

/// An RGB canvas for embedded-graphics.
struct Picture {
    w: u32,
    h: u32,
    px: Vec<[u8; 3]>,
}

impl OriginDimensions for Picture {
    fn size(&self) -> Size {
        Size::new(self.w, self.h)
    }
}

impl DrawTarget for Picture {
    type Color = Rgb888;
    type Error = core::convert::Infallible;

    fn draw_iter<I: IntoIterator<Item = Pixel<Rgb888>>>(
        &mut self,
        pixels: I,
    ) -> Result<(), Self::Error> {
        for Pixel(p, c) in pixels {
            if p.x >= 0 && p.y >= 0 && (p.x as u32) < self.w && (p.y as u32) < self.h {
                self.px[p.y as usize * self.w as usize + p.x as usize] = [c.r(), c.g(), c.b()];
            }
        }
        Ok(())
    }
}

const INK: Rgb888 = Rgb888::new(20, 20, 20);
const GRID: Rgb888 = Rgb888::new(225, 225, 225);
const FRONT: Rgb888 = Rgb888::new(230, 150, 0);

fn colour(v: Variant) -> Rgb888 {
    match v {
        Variant::Core {
            shading: Shading::Phong,
            ..
        } => Rgb888::new(20, 90, 200),
        Variant::Core { .. } => Rgb888::new(120, 120, 120),
        Variant::F32 { .. } => Rgb888::new(200, 60, 160),
        Variant::Euc => Rgb888::new(210, 30, 30),
        Variant::Reference => Rgb888::new(20, 150, 60),
    }
}

fn text(p: &mut Picture, s: &str, at: Point, font: &MonoFont<'_>, c: Rgb888, align: Alignment) {
    let style = TextStyleBuilder::new()
        .alignment(align)
        .baseline(Baseline::Middle)
        .build();
    let _ = Text::with_text_style(s, at, MonoTextStyle::new(font, c), style).draw(p);
}

fn line(p: &mut Picture, a: Point, b: Point, c: Rgb888, width: u32) {
    let _ = Line::new(a, b)
        .into_styled(PrimitiveStyle::with_stroke(c, width))
        .draw(p);
}

/// The error axis: `log2(1 + e)`, so 0 stays on the plot and 1, 2, 4 ... LSB are evenly
/// spaced.
fn ey(e: f64) -> f64 {
    (1.0 + e).log2()
}

struct Panel {
    x0: i32,
    y0: i32,
    w: i32,
    h: i32,
    lx: (f64, f64),
    ly: f64,
}

impl Panel {
    fn at(&self, ns: f64, err: f64) -> Point {
        let fx = (ns.log10() - self.lx.0) / (self.lx.1 - self.lx.0);
        let fy = ey(err) / self.ly;
        Point::new(
            self.x0 + (fx * self.w as f64).round() as i32,
            self.y0 + self.h - (fy * self.h as f64).round() as i32,
        )
    }
}

fn overlaps(a: &Rectangle, b: &Rectangle) -> bool {
    a.intersection(b).size != Size::zero()
}

fn panel(p: &mut Picture, pn: &Panel, title: &str, points: &[(Variant, f64, f64)]) {
    let small = &FONT_6X10;
    // Grid and ticks: 1, 2, 5 per decade; 0, 1, 2, 4, ... LSB.
    let (d0, d1) = (pn.lx.0.floor() as i32, pn.lx.1.ceil() as i32);
    for d in d0..=d1 {
        for m in [1.0, 2.0, 5.0] {
            let ns = m * 10f64.powi(d);
            let lg = ns.log10();
            if lg < pn.lx.0 - 1e-9 || lg > pn.lx.1 + 1e-9 {
                continue;
            }
            let x = pn.at(ns, 0.0).x;
            line(
                p,
                Point::new(x, pn.y0),
                Point::new(x, pn.y0 + pn.h),
                GRID,
                1,
            );
            let label = if ns >= 1.0 {
                format!("{ns:.0}")
            } else {
                format!("{ns}")
            };
            text(
                p,
                &label,
                Point::new(x, pn.y0 + pn.h + 10),
                small,
                INK,
                Alignment::Center,
            );
        }
    }
    let mut e = 0.0;
    while ey(e) <= pn.ly + 1e-9 {
        let y = pn.at(10f64.powf(pn.lx.0), e).y;
        line(
            p,
            Point::new(pn.x0, y),
            Point::new(pn.x0 + pn.w, y),
            GRID,
            1,
        );
        text(
            p,
            &format!("{e}"),
            Point::new(pn.x0 - 6, y),
            small,
            INK,
            Alignment::Right,
        );
        e = if e == 0.0 { 1.0 } else { e * 2.0 };
    }
    let _ = Rectangle::new(
        Point::new(pn.x0, pn.y0),
        Size::new(pn.w as u32 + 1, pn.h as u32 + 1),
    )
    .into_styled(PrimitiveStyle::with_stroke(INK, 1))
    .draw(p);
    text(
        p,
        title,
        Point::new(pn.x0 + pn.w / 2, pn.y0 - 12),
        &FONT_7X13,
        INK,
        Alignment::Center,
    );
    text(
        p,
        "ns per pixel (log scale)",
        Point::new(pn.x0 + pn.w / 2, pn.y0 + pn.h + 26),
        &FONT_7X13,
        INK,
        Alignment::Center,
    );

    // Labels first (placed where they overlap no point and no earlier label), so that their
    // white halos go under the front, the points and the text.
    let mut taken: Vec<Rectangle> = points
        .iter()
        .map(|&(_, ns, err)| Rectangle::with_center(pn.at(ns, err), Size::new(9, 9)))
        .collect();
    let bounds = Rectangle::new(
        Point::new(pn.x0, pn.y0),
        Size::new(pn.w as u32, pn.h as u32),
    );
    let mut labels = Vec::new();
    for &(v, ns, err) in points {
        let c = pn.at(ns, err);
        let label = v.label();
        let size = Size::new(6 * label.len() as u32, 10);
        let (lw, left) = (size.width as i32, c.x - 8 - size.width as i32);
        let candidates = [
            Point::new(c.x + 8, c.y - 5),
            Point::new(left, c.y - 5),
            Point::new(c.x - lw / 2, c.y - 17),
            Point::new(c.x - lw / 2, c.y + 7),
            Point::new(c.x + 8, c.y - 16),
            Point::new(c.x + 8, c.y + 6),
            Point::new(left, c.y - 16),
            Point::new(left, c.y + 6),
            Point::new(c.x - lw / 2, c.y - 28),
            Point::new(c.x - lw / 2, c.y + 18),
        ];
        let fits = |r: &Rectangle| {
            bounds.contains(r.top_left)
                && bounds.contains(r.bottom_right().unwrap_or(r.top_left))
                && !taken.iter().any(|t| overlaps(t, r))
        };
        let rect = candidates
            .iter()
            .map(|&tl| Rectangle::new(tl, size))
            .find(|r| fits(r))
            .unwrap_or_else(|| Rectangle::new(candidates[0], size));
        taken.push(rect);
        labels.push((v, label, rect));
    }
    for (_, _, rect) in &labels {
        let halo = Rectangle::new(
            rect.top_left - Point::new(1, 0),
            rect.size + Size::new(2, 1),
        );
        let _ = halo
            .into_styled(PrimitiveStyle::with_fill(Rgb888::WHITE))
            .draw(p);
    }

    // The Pareto front (less time and less error are both better), as a staircase.
    let mut sorted: Vec<_> = points.to_vec();
    sorted.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.2.total_cmp(&b.2)));
    let mut front: Vec<(f64, f64)> = Vec::new();
    for &(_, ns, err) in &sorted {
        if front.last().is_none_or(|&(_, best)| err < best) {
            front.push((ns, err));
        }
    }
    for w in front.windows(2) {
        let (a, b) = (pn.at(w[0].0, w[0].1), pn.at(w[1].0, w[1].1));
        let corner = Point::new(b.x, a.y);
        line(p, a, corner, FRONT, 3);
        line(p, corner, b, FRONT, 3);
    }

    for &(v, ns, err) in points {
        let _ = Circle::with_center(pn.at(ns, err), 9)
            .into_styled(PrimitiveStyle::with_fill(colour(v)))
            .draw(p);
    }
    for (v, label, rect) in &labels {
        let at = Point::new(rect.top_left.x, rect.top_left.y + 5);
        text(p, label, at, &FONT_6X10, colour(*v), Alignment::Left);
    }
}

/// The plot of `r`'s rgb888 variants (8-bit LSB: comparable), against the f64 Phong picture.
pub fn pareto(r: &SceneResult, conditions: &str) -> (u32, u32, Vec<[u8; 3]>) {
    let (w, h) = (1280u32, 620u32);
    let mut p = Picture {
        w,
        h,
        px: vec![[255; 3]; (w * h) as usize],
    };
    let entries: Vec<&Entry> = r
        .entries
        .iter()
        .filter(|e| e.variant.format() == phong_sim::scene::PixelFormat::Rgb888)
        .collect();
    let ns: Vec<f64> = entries.iter().map(|e| e.ns_pixel()).collect();
    let (lo, hi) = ns
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
    let lx = (lo.log10() - 0.08, hi.log10() + 0.08);
    let worst = entries.iter().map(|e| e.vs_phong.max).max().unwrap_or(1) as f64;
    let mut ly = 1.0;
    while ly < ey(worst) + 0.3 {
        ly += 1.0;
    }
    text(
        &mut p,
        &format!(
            "{}: time per pixel against error vs the f64 Phong picture (rgb888, 8-bit LSB)",
            r.name
        ),
        Point::new(w as i32 / 2, 16),
        &FONT_9X15_BOLD,
        INK,
        Alignment::Center,
    );
    // The conditions, wrapped at their "; " separators to fit the width.
    let mut lines = vec![String::new()];
    for part in conditions.split("; ") {
        let last = lines.last_mut().expect("one line");
        if !last.is_empty() && 6 * (last.len() + part.len() + 2) > w as usize - 40 {
            lines.push(part.to_string());
        } else {
            if !last.is_empty() {
                last.push_str("; ");
            }
            last.push_str(part);
        }
    }
    for (i, l) in lines.iter().take(2).enumerate() {
        let at = Point::new(w as i32 / 2, 34 + 11 * i as i32);
        text(&mut p, l, at, &FONT_6X10, INK, Alignment::Center);
    }
    let pw = (w as i32 - 3 * 70) / 2;
    let ph = h as i32 - 80 - 60;
    for (i, (title, pick)) in [
        ("worst error (LSB)", 0),
        ("99.9th percentile error (LSB)", 1),
    ]
    .into_iter()
    .enumerate()
    {
        let pn = Panel {
            x0: 70 + i as i32 * (pw + 70),
            y0: 80,
            w: pw,
            h: ph,
            lx,
            ly,
        };
        let pts: Vec<(Variant, f64, f64)> = entries
            .iter()
            .map(|e| {
                (
                    e.variant,
                    e.ns_pixel(),
                    if pick == 0 {
                        e.vs_phong.max
                    } else {
                        e.vs_phong.p999
                    } as f64,
                )
            })
            .collect();
        panel(&mut p, &pn, title, &pts);
    }
    let legend = [
        (
            "core Phong",
            colour(Variant::exact(phong_sim::scene::PixelFormat::Rgb888)),
        ),
        (
            "core, other models",
            colour(Variant::gouraud(phong_sim::scene::PixelFormat::Rgb888)),
        ),
        (
            "f32 (same algorithm)",
            colour(Variant::F32 {
                maths: crate::variants::MathsChoice::Std,
                gamma: crate::variants::GammaChoice::Powf,
            }),
        ),
        ("euc 0.5", colour(Variant::Euc)),
        ("f64 reference", colour(Variant::Reference)),
        ("Pareto front", FRONT),
    ];
    let mut x = 70;
    let y = h as i32 - 14;
    for (name, c) in legend {
        let _ = Circle::with_center(Point::new(x, y), 9)
            .into_styled(PrimitiveStyle::with_fill(c))
            .draw(&mut p);
        text(
            &mut p,
            name,
            Point::new(x + 9, y),
            &FONT_6X10,
            INK,
            Alignment::Left,
        );
        x += 9 + 6 * name.len() as i32 + 30;
    }
    (w, h, p.px)
}
