//! Triangle set-up and scan conversion: which pixels a snapped screen triangle covers.

pub(crate) mod clip;
pub(crate) mod edge;
pub(crate) mod plane;
pub(crate) mod span;
pub(crate) mod starts;

use crate::math::{map3, mul_31_32};
use edge::{first_centre_at_or_after, Edge};
use plane::Basis;

/// The lines `first..end` of the frame that a draw writes: all of them, or one band.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Rows {
    pub first: u16,
    pub end: u16,
}

/// The first line whose pixel centre is at or below `y` (1/256 px): [`scan`] walks a
/// triangle's lines from its top corner's to (not including) its bottom corner's, so this
/// is what a band's bounds test compares. `first_centre_at_or_after` in 32 bits, written
/// so that no `y` overflows.
#[inline]
pub(crate) fn centre_line(y: i32) -> i32 {
    (y >> 8) + (((y & 0xFF) + 127) >> 8)
}

/// Receives the spans of a triangle, top to bottom: pixels `x0..x1` of line `y`, all inside
/// the image.
pub(crate) trait SpanSink {
    fn span(&mut self, y: i32, x0: i32, x1: i32);
}

/// Walks the covered pixels of a triangle with non-zero area (either winding) inside a
/// `width` pixels wide image, on its lines `rows` (the whole frame, or one band of it). Lines
/// and pixels outside are never visited: a triangle far off screen costs its set-up only.
/// Which pixels a line covers does not depend on `rows`, so a frame drawn band by band is
/// covered exactly as when drawn whole. (Inline: with two callers, the front end's and the
/// clipped polygons' (`render::draw_pieces`), it was called out of line: about 20
/// instructions a drawn triangle more on Cortex-M0, `triangle_phong` 8 065 against 8 043.)
#[inline(always)]
pub(crate) fn scan(b: &Basis, width: i32, rows: Rows, sink: &mut impl SpanSink) {
    // By y, ties in their order (three compares written out: at opt-level "s" a slice sort is
    // a call and a loop).
    let (x, y) = (map3(b.x, |c| c as i64), map3(b.y, |c| c as i64));
    let (mut t, mut m, mut bot) = ((x[0], y[0]), (x[1], y[1]), (x[2], y[2]));
    if m.1 < t.1 {
        (t, m) = (m, t);
    }
    if bot.1 < m.1 {
        (m, bot) = (bot, m);
    }
    if m.1 < t.1 {
        (t, m) = (m, t);
    }
    // Mid vertex left of the long edge t -> bot? Coordinate differences are below 2^24
    // (the screen limit): each product below 2^48, exact in an `i64`.
    let s = mul_31_32(bot.0 - t.0, m.1 - t.1) - mul_31_32(m.0 - t.0, bot.1 - t.1);
    if s == 0 {
        return;
    }
    let mid_left = s > 0;
    let (top, h) = (rows.first as i64, rows.end as i64);
    let j0 = first_centre_at_or_after(t.1).max(top);
    let j_mid = first_centre_at_or_after(m.1).clamp(top, h);
    let j_end = first_centre_at_or_after(bot.1).min(h);
    if j0 >= j_end {
        return;
    }
    let mut long = Edge::new(t, bot, j0);
    // Lines are within the frame (below 4 096): 32-bit from here on.
    let (j0, j_mid, j_end) = (j0 as i32, j_mid as i32, j_end as i32);
    let mut run = |short: &mut Edge, long: &mut Edge, from: i32, to: i32| {
        for j in from..to {
            let (l, r) = if mid_left {
                (short.x, long.x)
            } else {
                (long.x, short.x)
            };
            let (l, r) = (l.max(0), r.min(width));
            if l < r {
                sink.span(j, l, r);
            }
            short.step();
            long.step();
        }
    };
    if j0 < j_mid {
        // Lines with centres in [t.y, m.y): t.y < m.y here.
        let mut short = Edge::new(t, m, j0 as i64);
        run(&mut short, &mut long, j0, j_mid.min(j_end));
    }
    let from = j_mid.max(j0);
    if from < j_end {
        let mut short = Edge::new(m, bot, from as i64);
        run(&mut short, &mut long, from, j_end);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `centre_line` is the 64-bit ceiling `scan` uses, at every pixel boundary's and
    /// centre's neighbourhood near zero and at the ends of `i32`.
    #[test]
    fn centre_line_is_the_scan_ceiling() {
        let near =
            (-1024..1024).flat_map(|p: i32| [p * 256 + 127, p * 256 + 128, p * 256 + 129, p * 256]);
        let ends = [
            i32::MIN,
            i32::MIN + 1,
            i32::MIN + 255,
            -1,
            0,
            1,
            i32::MAX - 255,
            i32::MAX - 128,
            i32::MAX,
        ];
        for y in near.chain(ends) {
            assert_eq!(
                centre_line(y) as i64,
                first_centre_at_or_after(y as i64),
                "{y}"
            );
        }
    }
}
