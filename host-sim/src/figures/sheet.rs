//! The figures' canvas: an RGB8 image with captions (embedded-graphics' 6x10 mono font drawn
//! through a `DrawTarget` over the buffer), lines, dots, plots and the grid layout that puts
//! rendered panels side by side.

use crate::core_render::CoreImage;
use crate::png_out;
use embedded_graphics::mono_font::{ascii::FONT_6X10, MonoTextStyle};
use embedded_graphics::pixelcolor::{Rgb888, RgbColor};
use embedded_graphics::prelude::{DrawTarget, OriginDimensions, Pixel, Point, Size};
use embedded_graphics::text::{Baseline, Text};
use embedded_graphics::Drawable;
use std::convert::Infallible;

/// The sheet behind the panels (a mid-dark gray, so black scene backgrounds stay apart).
pub const PAPER: [u8; 3] = [48, 48, 48];
/// Caption text.
pub const INK: [u8; 3] = [228, 228, 228];
/// Plot axes.
const AXIS: [u8; 3] = [150, 150, 150];
/// Plot grid lines.
const GRID: [u8; 3] = [44, 44, 44];
/// Plot marks (polygon edges).
const MARK: [u8; 3] = [120, 120, 120];
/// Outside margin of a sheet.
const MARGIN: u32 = 8;
/// Space between panels.
const GAP: u32 = 6;
/// Height of a line of text (the font is 10 high).
const LINE: u32 = 12;
/// Width of one character.
const CHAR: u32 = 6;

/// An RGB8 picture.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Row-major pixels.
    pub rgb: Vec<[u8; 3]>,
}

impl Image {
    /// A `width` x `height` image filled with `color`.
    pub fn new(width: u32, height: u32, color: [u8; 3]) -> Image {
        Image {
            width,
            height,
            rgb: vec![color; width as usize * height as usize],
        }
    }

    /// Sets one pixel; outside the image does nothing.
    pub fn set(&mut self, x: i32, y: i32, color: [u8; 3]) {
        if x >= 0 && y >= 0 && (x as u32) < self.width && (y as u32) < self.height {
            self.rgb[y as usize * self.width as usize + x as usize] = color;
        }
    }

    /// Copies `src` with its top-left corner at `(x, y)`.
    pub fn blit(&mut self, src: &Image, x: u32, y: u32) {
        for j in 0..src.height {
            for i in 0..src.width {
                self.set(
                    (x + i) as i32,
                    (y + j) as i32,
                    src.rgb[(j * src.width + i) as usize],
                );
            }
        }
    }

    /// Writes `text` (one line) with its top-left corner at `(x, y)`.
    pub fn text(&mut self, x: i32, y: i32, text: &str, color: [u8; 3]) {
        let style = MonoTextStyle::new(&FONT_6X10, Rgb888::new(color[0], color[1], color[2]));
        let Ok(_) = Text::with_baseline(text, Point::new(x, y), style, Baseline::Top).draw(self);
    }

    /// Writes `text` (one line) centred on column `cx`.
    pub fn text_centred(&mut self, cx: i32, y: i32, text: &str, color: [u8; 3]) {
        self.text(cx - text_width(text) as i32 / 2, y, text, color);
    }

    /// A straight line from `(x0, y0)` to `(x1, y1)` (Bresenham), both ends included.
    pub fn line(&mut self, (x0, y0): (i32, i32), (x1, y1): (i32, i32), color: [u8; 3]) {
        let (dx, dy) = ((x1 - x0).abs(), -(y1 - y0).abs());
        let (sx, sy) = ((x1 - x0).signum(), (y1 - y0).signum());
        let (mut x, mut y, mut err) = (x0, y0, dx + dy);
        loop {
            self.set(x, y, color);
            if x == x1 && y == y1 {
                return;
            }
            let e2 = 2 * err;
            if e2 >= dy {
                err += dy;
                x += sx;
            }
            if e2 <= dx {
                err += dx;
                y += sy;
            }
        }
    }

    /// A filled disc: every pixel whose centre is within `r` of `(cx, cy)`.
    pub fn disc(&mut self, cx: f64, cy: f64, r: f64, color: [u8; 3]) {
        let reach = r.ceil() as i32 + 1;
        let (px, py) = (cx.floor() as i32, cy.floor() as i32);
        for y in py - reach..=py + reach {
            for x in px - reach..=px + reach {
                let (ddx, ddy) = (x as f64 + 0.5 - cx, y as f64 + 0.5 - cy);
                if ddx * ddx + ddy * ddy <= r * r {
                    self.set(x, y, color);
                }
            }
        }
    }

    /// The PNG file of this image.
    pub fn encode(&self) -> Vec<u8> {
        png_out::encode_rgb8(self.width, self.height, &self.rgb)
    }
}

impl OriginDimensions for Image {
    fn size(&self) -> Size {
        Size::new(self.width, self.height)
    }
}

impl DrawTarget for Image {
    type Color = Rgb888;
    type Error = Infallible;

    fn draw_iter<I: IntoIterator<Item = Pixel<Rgb888>>>(
        &mut self,
        pixels: I,
    ) -> Result<(), Infallible> {
        for Pixel(p, c) in pixels {
            self.set(p.x, p.y, [c.r(), c.g(), c.b()]);
        }
        Ok(())
    }
}

/// Width in pixels of one line of caption text.
pub fn text_width(text: &str) -> u32 {
    text.chars().count() as u32 * CHAR
}

/// A picture drawn by the core, with which pixels its triangles covered.
#[derive(Clone, Debug)]
pub struct Shot {
    /// The picture, widened to RGB8 (`png_out::widen`).
    pub image: Image,
    /// Pixels a triangle wrote (the rest is background).
    pub covered: Vec<bool>,
}

impl Shot {
    /// The core's picture.
    pub fn from_core(img: &CoreImage) -> Shot {
        Shot {
            image: Image {
                width: img.width,
                height: img.height,
                rgb: img
                    .codes
                    .iter()
                    .map(|&c| png_out::widen(img.format, c))
                    .collect(),
            },
            covered: img.coverage.owner.iter().map(|&o| o != u32::MAX).collect(),
        }
    }

    /// The green channel's 8-bit code along row `y` where the object covers it (the display
    /// code itself for gray8 and rgb888 scenes).
    pub fn scan_line(&self, y: u32) -> Vec<Option<u8>> {
        let w = self.image.width;
        (0..w)
            .map(|x| (y * w + x) as usize)
            .map(|i| self.covered[i].then_some(self.image.rgb[i][1]))
            .collect()
    }

    /// The picture with row `y` marked by short ticks at both sides (where a plot samples it).
    pub fn with_row_ticks(&self, y: u32, color: [u8; 3]) -> Image {
        let mut out = self.image.clone();
        let w = out.width as i32;
        out.line((0, y as i32), (4, y as i32), color);
        out.line((w - 5, y as i32), (w - 1, y as i32), color);
        out
    }
}

/// A curve of a plot: a value (or nothing) per column, and its colour.
pub struct Curve {
    /// One entry per column: the 8-bit code, or `None` where there is nothing to plot.
    pub values: Vec<Option<u8>>,
    /// Line colour.
    pub color: [u8; 3],
}

/// A `width` x `height` plot of codes 0..=255 against the column: axes on the left and
/// bottom, grid lines at codes 64, 128, 192 and 255, dotted vertical `marks` (columns), and
/// each curve as a polyline through its defined points. Columns line up with a panel of the
/// same width, so a plot can sit right under the picture it samples.
pub fn plot(width: u32, height: u32, curves: &[Curve], marks: &[f64]) -> Image {
    let mut img = Image::new(width, height, [12, 12, 12]);
    let (top, bottom) = (3i32, height as i32 - 2);
    let y_of = |v: u8| bottom - ((bottom - top) * v as i32 + 127) / 255;
    for level in [64u8, 128, 192, 255] {
        let y = y_of(level);
        for x in (0..width as i32).step_by(2) {
            img.set(x, y, GRID);
        }
    }
    for &m in marks {
        let x = m.floor() as i32;
        for y in (top..bottom).step_by(3) {
            img.set(x, y, MARK);
        }
    }
    img.line((0, 0), (0, bottom + 1), AXIS);
    img.line((0, bottom + 1), (width as i32 - 1, bottom + 1), AXIS);
    for c in curves {
        let mut last: Option<(i32, i32)> = None;
        for (x, v) in c.values.iter().enumerate() {
            match v {
                Some(v) => {
                    let p = (x as i32, y_of(*v));
                    img.line(last.unwrap_or(p), p, c.color);
                    last = Some(p);
                }
                None => last = None,
            }
        }
    }
    img
}

/// Stacks images vertically (left-aligned) with `gap` pixels of paper between them.
pub fn stack(parts: &[&Image], gap: u32) -> Image {
    let width = parts.iter().map(|p| p.width).max().unwrap_or(0);
    let height =
        parts.iter().map(|p| p.height).sum::<u32>() + gap * parts.len().saturating_sub(1) as u32;
    let mut out = Image::new(width, height, PAPER);
    let mut y = 0;
    for p in parts {
        out.blit(p, 0, y);
        y += p.height + gap;
    }
    out
}

/// One panel of a figure and its caption (lines separated by `\n`).
pub struct Cell {
    /// The picture.
    pub image: Image,
    /// Caption under it.
    pub caption: String,
}

impl Cell {
    /// A panel with a caption.
    pub fn new(image: Image, caption: impl Into<String>) -> Cell {
        Cell {
            image,
            caption: caption.into(),
        }
    }
}

/// A row of a figure: an optional heading line, then cells side by side.
pub struct Row {
    /// Written above the row (empty: no line).
    pub heading: String,
    /// The panels, left to right.
    pub cells: Vec<Cell>,
}

impl Row {
    /// A row with a heading.
    pub fn new(heading: impl Into<String>, cells: Vec<Cell>) -> Row {
        Row {
            heading: heading.into(),
            cells,
        }
    }
}

/// Lays out a figure: the title, then each row (its heading, its panels side by side with a
/// small gap, each caption centred under its panel).
pub fn grid(title: &str, rows: &[Row]) -> Image {
    let cell_width = |c: &Cell| {
        c.image
            .width
            .max(c.caption.lines().map(text_width).max().unwrap_or(0))
    };
    let row_width = |r: &Row| {
        let cells: u32 = r.cells.iter().map(cell_width).sum::<u32>()
            + GAP * r.cells.len().saturating_sub(1) as u32;
        cells.max(text_width(&r.heading))
    };
    let caption_lines = |r: &Row| {
        r.cells
            .iter()
            .map(|c| c.caption.lines().count() as u32)
            .max()
            .unwrap_or(0)
    };
    let row_height = |r: &Row| {
        let heading = if r.heading.is_empty() { 0 } else { LINE };
        heading
            + r.cells.iter().map(|c| c.image.height).max().unwrap_or(0)
            + 2
            + LINE * caption_lines(r)
    };
    let width = 2 * MARGIN
        + rows
            .iter()
            .map(row_width)
            .max()
            .unwrap_or(0)
            .max(text_width(title));
    let height =
        2 * MARGIN + LINE + 4 + rows.iter().map(row_height).sum::<u32>() + GAP * rows.len() as u32;
    let mut sheet = Image::new(width, height, PAPER);
    sheet.text(MARGIN as i32, MARGIN as i32, title, INK);
    let mut y = MARGIN + LINE + 4;
    for r in rows {
        let top = y;
        if !r.heading.is_empty() {
            sheet.text(MARGIN as i32, y as i32, &r.heading, INK);
            y += LINE;
        }
        let panels_height = r.cells.iter().map(|c| c.image.height).max().unwrap_or(0);
        let mut x = MARGIN;
        for c in &r.cells {
            let w = cell_width(c);
            sheet.blit(&c.image, x + (w - c.image.width) / 2, y);
            for (k, line) in c.caption.lines().enumerate() {
                let ty = y + panels_height + 2 + LINE * k as u32;
                sheet.text_centred((x + w / 2) as i32, ty as i32, line, INK);
            }
            x += w + GAP;
        }
        y = top + row_height(r) + GAP;
    }
    sheet
}
