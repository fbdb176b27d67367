//! The fast tier's span starts, carried down the left edge by adds (issue 12, item 4).
//!
//! A fast Phong span starts from `N.N` (Q.60) with its first difference along the line,
//! `N.L` for each light and `N.V` (`n_z`, the orthographic eye), all at its first pixel.
//! Worked out there from the normal, that is a dozen wide products a span (three squares,
//! three products with the per-pixel step, a dot product per light): about 430 instructions
//! a span on Cortex-M0, the largest piece of a dense mesh's frame.
//!
//! Here the normal of a piece is an integer affine function of the pixel, its *lattice*
//! `U(X, Y) = uR + gx (X - XR) + gy (Y - YR)` in Q.30: `gx`, `gy` are the normal's gradients
//! rounded to Q.30 ([`Plane::rounded`]) and `uR` the plane's exact value, rounded, at a
//! reference pixel `R` in the frame that does not depend on the band drawn
//! ([`Starts::reset`]). Then `U.U`, `U.gx`
//! (half the first difference of `U.U` along the line) and `U.L` are integer polynomials of
//! the pixel, and each follows the cursor's moves ([`Move`]) exactly, by adds of per-piece
//! constants: a move one line down and `slope` pixels across adds `row = gy + slope gx` to
//! `U`, so `U.U` gains `2 U.row + row.row`, `U.row` gains `row.row`, `U.gx` gains `row.gx`
//! and `U.L` gains `L.row`; a pixel across adds `gx` the same way. The arithmetic is modulo
//! 2^64 (modulo 2^32 for `U`), on purpose: at a span start, a covered pixel, each value is
//! far inside its type (`|U| <= 1` and a little, so `U.U <= 2^61`), and a congruent value in
//! range is the value itself; on the way (a needle's gradients, a slope's products) any of
//! them may wrap. Within a span `U.U` then steps exactly (first difference `2 U.gx + gx.gx`,
//! second `2 gx.gx`), and so does `n_z` (by `gx_z`).
//!
//! What it costs in accuracy: `gx` and `gy` are each within 1/2 LSB (Q.30) a pixel of the
//! plane's, so `U` is off the normal interpolated between the vertex normals by at most 1/2
//! LSB at `R` plus 1/2 LSB a pixel of distance from it, across and down: in a `W x H` frame
//! within `(W + H) / 2` LSB, below 2^-22 of a unit normal at 240 x 240. That moves a direction, not a length (`N.N`, `N.L` and `N.V`
//! are all of the same `U`), and the fast tier's own arithmetic works in Q1.15 (2^-15).
//! `N.L` is stepped along the line in Q.30 from the rounded `L.gx`, as before.

use super::plane::{Move, Plane, G};
use super::span::{Linear, Quadratic};
use crate::math::Raw3;
use crate::math::{dot_unit, mul_i32, mul_lo, mul_mod, mul_mod_i32, sat_i32};

/// Whether [`Starts`] carries `U.U`, `U.gx` and `U.L` by adds (`true`), or carries `U` alone
/// and works them out at each span start from it (`false`). Both give the same values, bit
/// for bit (the same integer polynomials of the same lattice); which is shorter depends on
/// the core: ARMv6-M has no 32 x 32 -> 64-bit multiply, so there the nine products a span
/// are about 250 instructions and the adds about 60, while on Cortex-M4F (and the host) the
/// products are a dozen instructions and the carried words' loads and stores cost more
/// (`torus240` 3 % slower carried).
pub(crate) const CARRY: bool = crate::math::THUMB1;

/// The lattice of one piece's normal (see the module's docs), for up to `N` lights; `C`: see
/// [`CARRY`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct Starts<const N: usize, const C: bool = { CARRY }> {
    /// The gradient per pixel across, Q.30, modulo 2^64 (the one per line down is needed
    /// only until the first span: [`State::Anchor`]).
    gx: [i64; 3],
    /// `gx.gx` and `L.gx` per light (the per-pixel step of `U.L`, Q.60), modulo 2^64.
    xx: i64,
    lx: [i64; N],
    /// The steppers' per-pixel steps, the same for every run of the piece: `N.N`'s second
    /// difference `2 gx.gx`, and `N.L` (rounded to Q.30) and `N.V`'s steps. (Worked out per
    /// run, they were a tenth of a run's start on Cortex-M0.)
    d2: i64,
    nl_step: [i32; N],
    nz_step: i32,
    /// The cursor's slope: what a [`Move::Row`] goes across with one line down.
    slope: i32,
    state: State<N>,
}

#[derive(Clone, Copy, Debug)]
enum State<const N: usize> {
    /// Before the piece's first span: the lattice at its reference pixel `R` (see
    /// [`Starts::reset`]; its low word is what counts) and its gradient per line down,
    /// modulo 2^64, and `R` less the
    /// anchor pixel, where the cursor starts. (Afterwards `row` holds what moves need of the
    /// gradient down: a jump's is `row dy + gx (dx - slope dy)`.)
    Anchor {
        v: [i64; 3],
        gy: [i64; 3],
        off: (i32, i32),
    },
    /// At the cursor, a span start.
    At(At<N>),
}

/// The lattice's values at the cursor, and the constants of its slope.
#[derive(Clone, Copy, Debug)]
struct At<const N: usize> {
    /// `U`, Q.30 (modulo 2^32).
    u: [i32; 3],
    /// `gy + slope gx`, modulo 2^64.
    row: [i64; 3],
    /// `U.U` (Q.60), `U.row`, `U.gx`, `U.L` per light (Q.60), modulo 2^64.
    q: i64,
    sr: i64,
    sx: i64,
    nl: [i64; N],
    /// `row.row`, `row.gx`, `L.row` per light.
    rr: i64,
    rx: i64,
    lr: [i64; N],
}

impl<const N: usize, const C: bool> Default for Starts<N, C> {
    fn default() -> Self {
        Starts {
            gx: [0; 3],
            xx: 0,
            lx: [0; N],
            d2: 0,
            nl_step: [0; N],
            nz_step: 0,
            slope: 0,
            state: State::Anchor {
                v: [0; 3],
                gy: [0; 3],
                off: (0, 0),
            },
        }
    }
}

/// `u + k d`, modulo 2^32 (the lattice's normal is kept in its low words: at a span start it
/// is in range, so they are it). Written out, as the walks' moves are: at opt-level "s" a
/// loop over three went through an index.
#[inline(always)]
fn moved(u: [i32; 3], d: &[i64; 3], k: i32) -> [i32; 3] {
    let [u0, u1, u2] = u;
    let [d0, d1, d2] = d.map(|d| d as i32);
    [
        u0.wrapping_add(d0.wrapping_mul(k)),
        u1.wrapping_add(d1.wrapping_mul(k)),
        u2.wrapping_add(d2.wrapping_mul(k)),
    ]
}

/// Q.60 to Q.30, rounded, saturated.
#[inline(always)]
fn q30(v: i64) -> i32 {
    sat_i32(v.wrapping_add(1 << 29) >> 30)
}

/// `a . b` with the product `mul`, modulo 2^64 (written out: at opt-level "s" a loop over
/// three went through an index).
#[inline(always)]
fn dot3<A: Copy, B: Copy>(a: &[A; 3], b: &[B; 3], mul: impl Fn(A, B) -> i64) -> i64 {
    mul(a[0], b[0])
        .wrapping_add(mul(a[1], b[1]))
        .wrapping_add(mul(a[2], b[2]))
}

// The lattice's dot products, each out of line: per piece, and the products' pieces are long
// on ARMv6-M.

/// One light's `L . a` for a vector `a` modulo 2^64 (`L` Q2.30).
#[inline(never)]
fn dot_mod(l: &Raw3, a: &[i64; 3]) -> i64 {
    dot3(a, l, mul_mod_i32)
}

/// `a . b` modulo 2^64.
#[inline(never)]
fn dot_mod64(a: &[i64; 3], b: &[i64; 3]) -> i64 {
    dot3(a, b, mul_mod)
}

/// `a . u` modulo 2^64 for the lattice's `u`.
#[inline(never)]
fn dot_mod_u(a: &[i64; 3], u: &[i32; 3]) -> i64 {
    dot3(a, u, mul_mod_i32)
}

/// `a . b` of two `i32` vectors, modulo 2^64 (exact for a span start's `U`, whose squares
/// sum below 2^62).
#[inline(never)]
fn dot_i32(a: &[i32; 3], b: &[i32; 3]) -> i64 {
    dot3(a, b, mul_i32)
}

/// `nl = op(nl, d)` per light (`wrapping_add` or `wrapping_sub`): one operation for one
/// light, whatever the loop's shape.
#[inline(always)]
fn each_light<const N: usize>(
    nl: &mut [i64; N],
    d: &[i64; N],
    lights: usize,
    op: impl Fn(i64, i64) -> i64,
) {
    if N == 1 {
        nl[0] = op(nl[0], d[0]);
    } else {
        for (v, &d) in nl.iter_mut().zip(d).take(lights) {
            *v = op(*v, d);
        }
    }
}

impl<const N: usize, const C: bool> Starts<N, C> {
    /// A new piece whose cursor starts at the `anchor` pixel, in a frame of `size` pixels;
    /// then [`Self::component`] for each component of the normal, then [`Self::finish`].
    ///
    /// The lattice is the planes' rounded value at the reference pixel `R`, the anchor
    /// clamped into the frame, plus the rounded gradients times the distance from it. `R`
    /// depends on the piece and the frame only, not on the band being drawn, so a frame
    /// drawn band by band has the same lattice, and the same pixels, as one drawn whole; and
    /// every covered pixel of the frame is within `W + H` pixels of it (the error bound of
    /// the module's docs).
    #[inline(always)]
    pub fn reset(&mut self, anchor: (i64, i64), size: (u16, u16)) -> (i32, i32) {
        // The anchor is inside the guard band (below 2^17 in magnitude), so `R`, and `R`
        // less the anchor, are `i32`s.
        let clamp = |a: i64, n: u16| a.clamp(0, (n as i64 - 1).max(0)) as i32;
        let r = (clamp(anchor.0, size.0), clamp(anchor.1, size.1));
        self.slope = 0;
        let off = (r.0 - anchor.0 as i32, r.1 - anchor.1 as i32);
        self.state = State::Anchor {
            v: [0; 3],
            gy: [0; 3],
            off,
        };
        r
    }

    /// Component `c`'s plane `p`, given one at a time (so that one plane at a time is on the
    /// set-up's stack), with `r` the reference pixel [`Self::reset`] returned. (Out of line,
    /// so that its words are not slots of the set-up's frame, which is under the planes'
    /// divisions, the deepest calls of a draw: inline, 40 bytes more there.)
    #[inline(never)]
    pub fn component(&mut self, c: usize, p: &Plane, r: (i32, i32)) {
        let (gx, gy) = p.rounded();
        self.gx[c] = gx;
        if let State::Anchor {
            ref mut v,
            gy: ref mut gya,
            ..
        } = self.state
        {
            gya[c] = gy;
            // The plane's value there rounded to Q.30, modulo 2^32 (all the first move reads
            // of it: `U` is kept modulo 2^32), from its fine value modulo 2^64. On ARMv6-M as
            // a walk starts, at the anchor itself (nearly every piece's `R`) without a
            // 128-bit word (`Plane::at_fine` was 250 instructions a component there);
            // elsewhere `at_fine`, inline (the walk's way cost Cortex-M4F 110 a piece).
            let r = (r.0 as i64, r.1 as i64);
            let exact = || p.at_fine(r.0 * 256 + 128, r.1 * 256 + 128) as i64;
            let fine = if crate::math::THUMB1 {
                p.fine_short_out(r).unwrap_or_else(exact)
            } else {
                exact()
            };
            v[c] = fine.wrapping_add(1 << (G - 1)) >> G;
        }
    }

    /// After the three components: the per-pixel constants, for the light directions `dir`
    /// (the first `lights` of them).
    #[inline(always)]
    pub fn finish(&mut self, dir: &[Raw3; N], lights: usize) {
        self.xx = dot_mod64(&self.gx, &self.gx);
        for ((lx, step), l) in self
            .lx
            .iter_mut()
            .zip(&mut self.nl_step)
            .zip(dir)
            .take(lights)
        {
            *lx = dot_mod(l, &self.gx);
            *step = q30(*lx);
        }
        self.d2 = self.xx.wrapping_mul(2);
        self.nz_step = sat_i32(self.gx[2]);
    }

    /// Follows the cursor's move to the next span start. (Both cases out of line, so that
    /// the back end's span does not hold the next line's registers under the first span's
    /// products: inline, they were 144 bytes of the draw's deepest frames on Cortex-M0.)
    #[inline(always)]
    pub fn go(&mut self, m: Move, dir: &[Raw3; N], lights: usize) {
        match (&self.state, m) {
            (State::At(_), Move::Row(e)) => self.next_line(e, lights),
            _ => self.go_rare(m, dir, lights),
        }
    }

    /// The next line of the same edge, `slope + e` pixels across.
    #[inline(never)]
    fn next_line(&mut self, e: i8, lights: usize) {
        let State::At(at) = &mut self.state else {
            return;
        };
        if C {
            at.down(lights);
            if e != 0 {
                at.across(e, &self.gx, self.xx, &self.lx, lights);
            }
        } else {
            at.move_row(1);
            if e != 0 {
                at.move_u(&self.gx, e as i32);
            }
        }
    }

    /// [`Self::go`]'s moves that are not the next line of the same edge: the first span of a
    /// piece, a new slope, a jump (a few a piece).
    #[inline(never)]
    fn go_rare(&mut self, m: Move, dir: &[Raw3; N], lights: usize) {
        let Starts {
            gx,
            xx,
            lx,
            slope,
            state,
            ..
        } = self;
        match state {
            State::Anchor { v, gy, off } => {
                // The move from the anchor, and so the span start's distance from `R`.
                let (dx, dy) = match m {
                    Move::Row(e) => (*slope + e as i32, 1),
                    Move::Slope(dx) => {
                        *slope = dx;
                        (dx, 1)
                    }
                    Move::Jump(dx, dy) => (dx, dy),
                };
                let (dx, dy) = (dx.wrapping_sub(off.0), dy.wrapping_sub(off.1));
                // Modulo 2^32: `U` at a span start is in range, so its low word is it.
                // (Written out: as `moved` twice, 88 bytes more flash on ARMv6-M.)
                let u: [i32; 3] = crate::math::map3([0, 1, 2], |c| {
                    (v[c] as i32)
                        .wrapping_add((gx[c] as i32).wrapping_mul(dx))
                        .wrapping_add((gy[c] as i32).wrapping_mul(dy))
                });
                // Written in place (built here and moved, the 96-byte value was a temporary
                // of this frame).
                let gy = *gy;
                *state = State::At(At {
                    u,
                    row: gy,
                    q: 0,
                    sr: 0,
                    sx: 0,
                    nl: [0; N],
                    rr: 0,
                    rx: 0,
                    lr: [0; N],
                });
                let State::At(at) = state else {
                    return;
                };
                // The constants of slope 0 (`row = gy`), then of the cursor's slope.
                if C {
                    at.rr = dot_mod64(&gy, &gy);
                    at.rx = dot_mod64(&gy, gx);
                    for (lr, l) in at.lr.iter_mut().zip(dir).take(lights) {
                        *lr = dot_mod(l, &gy);
                    }
                    at.values(gx, dir, lights);
                    if *slope != 0 {
                        at.turn(*slope, gx, *xx, lx, lights);
                    }
                } else if *slope != 0 {
                    at.turn_row(*slope, gx);
                }
            }
            State::At(at) => match m {
                // (Taken by `go`.)
                Move::Row(e) => self.next_line(e, lights),
                Move::Slope(dx) => {
                    let ds = dx.wrapping_sub(*slope);
                    *slope = dx;
                    if C {
                        at.turn(ds, gx, *xx, lx, lights);
                        at.down(lights);
                    } else {
                        at.turn_row(ds, gx);
                        at.move_row(1);
                    }
                }
                Move::Jump(dx, dy) => {
                    // `gx dx + gy dy = row dy + gx (dx - slope dy)`, modulo 2^32: `U` at the
                    // new start is in range, so its low words are it.
                    let across = dx.wrapping_sub(slope.wrapping_mul(dy));
                    at.move_row(dy);
                    at.move_u(gx, across);
                    if C {
                        at.values(gx, dir, lights);
                    }
                }
            },
        }
    }

    /// The steppers of a run `k >= 0` pixels right of the cursor: `N.N` (Q.60) with its
    /// differences, `N.L` per light and `N.V` (Q.30).
    #[inline(always)]
    pub fn at(
        &self,
        k: i32,
        dir: &[Raw3; N],
        lights: usize,
    ) -> (Quadratic<i64>, [Linear<i32>; N], Linear<i32>) {
        let State::At(a) = &self.state else {
            // Not reached: a run starts at a span start, after the cursor's move there.
            return (
                Quadratic::default(),
                [Linear::default(); N],
                Linear::default(),
            );
        };
        let (q, sx, nl, nz) = if C {
            if k == 0 {
                (a.q, a.sx, a.nl, a.u[2])
            } else {
                self.shifted(a, k, lights)
            }
        } else {
            // The same values from `U` at the run's first pixel (products, not adds).
            let u = if k == 0 { a.u } else { moved(a.u, &self.gx, k) };
            let q = dot3(&u, &u, mul_i32);
            let sx = dot3(&self.gx, &u, mul_mod_i32);
            let mut nl = [0; N];
            for (nl, l) in nl.iter_mut().zip(dir).take(lights) {
                *nl = dot_unit(&u, l);
            }
            (q, sx, nl, u[2])
        };
        let nn = Quadratic::new(q, sx.wrapping_mul(2).wrapping_add(self.xx), self.d2);
        let mut nls = [Linear::default(); N];
        for ((s, &v), &d) in nls.iter_mut().zip(&nl).zip(&self.nl_step).take(lights) {
            *s = Linear::new(q30(v), d);
        }
        (nn, nls, Linear::new(nz, self.nz_step))
    }

    /// [`Self::at`]'s carried values `k > 0` pixels right of the cursor (a run after hidden
    /// pixels): `U.U + 2 k U.gx + k^2 gx.gx`, `U.gx + k gx.gx`, `U.L + k L.gx`, `n_z + k gx_z`.
    /// Out of line: inline, its products were most of a run start's frame on Cortex-M0.
    #[inline(never)]
    fn shifted(&self, a: &At<N>, k: i32, lights: usize) -> (i64, i64, [i64; N], i32) {
        // k < 2^16 (a line of a frame), so k^2 fits a `u32`.
        let k32 = k as u32;
        let q =
            a.q.wrapping_add(mul_lo(a.sx, k32).wrapping_mul(2))
                .wrapping_add(mul_lo(self.xx, k32.wrapping_mul(k32)));
        let sx = a.sx.wrapping_add(mul_lo(self.xx, k32));
        let mut nl = a.nl;
        for (nl, &lx) in nl.iter_mut().zip(&self.lx).take(lights) {
            *nl = nl.wrapping_add(mul_lo(lx, k32));
        }
        (
            q,
            sx,
            nl,
            a.u[2].wrapping_add((self.gx[2] as i32).wrapping_mul(k)),
        )
    }
}

impl<const N: usize> At<N> {
    /// One line down and `slope` pixels across.
    #[inline(always)]
    fn down(&mut self, lights: usize) {
        self.q = self
            .q
            .wrapping_add(self.sr.wrapping_mul(2))
            .wrapping_add(self.rr);
        self.sr = self.sr.wrapping_add(self.rr);
        self.sx = self.sx.wrapping_add(self.rx);
        each_light(&mut self.nl, &self.lr, lights, i64::wrapping_add);
        // (Written out, not `move_row(1)`: through `moved`, 104 bytes more flash on ARMv6-M.)
        let [u0, u1, u2] = self.u;
        let [r0, r1, r2] = self.row;
        self.u = [
            u0.wrapping_add(r0 as i32),
            u1.wrapping_add(r1 as i32),
            u2.wrapping_add(r2 as i32),
        ];
    }

    /// One pixel across, right for `e > 0`, left for `e < 0`. (Two paths: one with the
    /// constants' signs chosen by the move took 52 instructions a span more on Cortex-M0 for
    /// 20 bytes less flash.)
    #[inline(always)]
    fn across(&mut self, e: i8, gx: &[i64; 3], xx: i64, lx: &[i64; N], lights: usize) {
        if e > 0 {
            self.q = self
                .q
                .wrapping_add(self.sx.wrapping_mul(2))
                .wrapping_add(xx);
            self.sr = self.sr.wrapping_add(self.rx);
            self.sx = self.sx.wrapping_add(xx);
            each_light(&mut self.nl, lx, lights, i64::wrapping_add);
            self.move_u(gx, 1);
        } else {
            self.q = self
                .q
                .wrapping_sub(self.sx.wrapping_mul(2))
                .wrapping_add(xx);
            self.sr = self.sr.wrapping_sub(self.rx);
            self.sx = self.sx.wrapping_sub(xx);
            each_light(&mut self.nl, lx, lights, i64::wrapping_sub);
            self.move_u(gx, -1);
        }
    }

    /// `U += k d` ([`moved`]).
    #[inline(always)]
    fn move_u(&mut self, d: &[i64; 3], k: i32) {
        self.u = moved(self.u, d, k);
    }

    /// `U += k row`: `k` lines down the cursor's slope.
    #[inline(always)]
    fn move_row(&mut self, k: i32) {
        self.u = moved(self.u, &self.row, k);
    }

    /// `row` for a slope `ds` more (what [`Self::turn`] does to it alone).
    #[inline(always)]
    fn turn_row(&mut self, ds: i32, gx: &[i64; 3]) {
        for (r, &g) in self.row.iter_mut().zip(gx) {
            *r = r.wrapping_add(mul_mod_i32(g, ds));
        }
    }

    /// The slope changes by `ds`: `row` gains `ds gx`, and so `row.row` gains `2 ds row.gx +
    /// ds^2 gx.gx`, `row.gx` gains `ds gx.gx`, `L.row` gains `ds L.gx` and `U.row` gains
    /// `ds U.gx` (products by a word, not the slope's constants from scratch).
    #[inline(never)]
    fn turn(&mut self, ds: i32, gx: &[i64; 3], xx: i64, lx: &[i64; N], lights: usize) {
        self.turn_row(ds, gx);
        let dxx = mul_mod_i32(xx, ds);
        self.rr = self
            .rr
            .wrapping_add(mul_mod_i32(self.rx, ds).wrapping_mul(2))
            .wrapping_add(mul_mod_i32(dxx, ds));
        self.rx = self.rx.wrapping_add(dxx);
        for (lr, &d) in self.lr.iter_mut().zip(lx).take(lights) {
            *lr = lr.wrapping_add(mul_mod_i32(d, ds));
        }
        self.sr = self.sr.wrapping_add(mul_mod_i32(self.sx, ds));
    }

    /// `U.U`, `U.row`, `U.gx` and `U.L` from `U` (a span start's: in range, so the products
    /// of its values are exact).
    fn values(&mut self, gx: &[i64; 3], dir: &[Raw3; N], lights: usize) {
        let u = &self.u;
        self.q = dot_i32(u, u);
        self.sr = dot_mod_u(&self.row, u);
        self.sx = dot_mod_u(gx, u);
        for (nl, l) in self.nl.iter_mut().zip(dir).take(lights) {
            *nl = dot_i32(u, l);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::plane::{Basis, Cursor};
    use super::super::{scan, Rows, SpanSink};
    use super::*;
    use crate::math::{map3, xorshift64};

    /// Follows a piece's spans as the fast shader does, checking every run start against the
    /// lattice written out (in `i128`) and against the planes.
    struct Check<'a, const C: bool> {
        planes: &'a [Plane; 3],
        dir: [Raw3; 1],
        cursor: Cursor,
        starts: Starts<1, C>,
        /// The reference pixel and the lattice there (the planes' rounded values).
        r: (i32, i32),
        ur: [i128; 3],
        spans: u32,
        /// The largest distance from the planes seen, in thousandths of the bound.
        worst: i128,
    }

    impl<const C: bool> SpanSink for Check<'_, C> {
        fn span(&mut self, y: i32, x0: i32, x1: i32) {
            let m = self.cursor.to(x0, y);
            self.starts.go(m, &self.dir, 1);
            let g = map3([0, 1, 2], |c| self.planes[c].rounded());
            let gx = map3([0, 1, 2], |c| g[c].0 as i128);
            for k in [0, 1, (x1 - x0) / 2, x1 - x0 - 1]
                .into_iter()
                .filter(|&k| k < x1 - x0)
            {
                let (dx, dy) = (
                    (x0 + k) as i64 - self.r.0 as i64,
                    y as i64 - self.r.1 as i64,
                );
                let u = map3([0, 1, 2], |c| {
                    self.ur[c] + g[c].0 as i128 * dx as i128 + g[c].1 as i128 * dy as i128
                });
                let (nn, nl, nv) = self.starts.at(k, &self.dir, 1);
                let uu: i128 = u.iter().map(|v| v * v).sum();
                assert_eq!(nn.v as i128, uu, "N.N at {y} {x0}+{k}");
                let d1: i128 = (0..3).map(|c| 2 * u[c] * gx[c] + gx[c] * gx[c]).sum();
                let d2: i128 = (0..3).map(|c| 2 * gx[c] * gx[c]).sum();
                assert_eq!((nn.d1, nn.d2), (d1 as i64, d2 as i64), "differences");
                let l = self.dir[0].map(|c| c as i128);
                let q30 =
                    |v: i128| ((v + (1 << 29)) >> 30).clamp(i32::MIN as i128, i32::MAX as i128);
                let ul: i128 = (0..3).map(|c| l[c] * u[c]).sum();
                let gl: i128 = (0..3).map(|c| l[c] * gx[c]).sum();
                assert_eq!(nl[0].v as i128, q30(ul), "N.L");
                assert_eq!(nv.v as i128, u[2], "N.V");
                // The steps where they are read: a run of two pixels or more (a needle's
                // gradients, past any pixel's difference, leave one-pixel runs).
                if x1 - x0 - k >= 2 {
                    assert_eq!(nl[0].d as i128, q30(gl), "N.L step");
                    assert_eq!(nv.d as i128, gx[2], "N.V step");
                }
                // The lattice against the planes: within 1/2 LSB at the reference pixel and
                // 1/2 LSB a pixel of distance from it.
                let (px, py) = ((x0 + k) as i64 * 256 + 128, y as i64 * 256 + 128);
                let bound = (1i128 << (G - 1)) * (1 + dx.abs() as i128 + dy.abs() as i128);
                for (u, plane) in u.iter().zip(self.planes) {
                    let off = (u << G) - plane.at_fine(px, py);
                    self.worst = self.worst.max(off.abs() * 1000 / bound);
                    assert!(
                        off.abs() <= bound,
                        "lattice off the plane by {off} at {dx} {dy}"
                    );
                }
            }
            self.spans += 1;
        }
    }

    /// The span starts are the lattice's values exactly, at every run start of every span
    /// (and `k` pixels into it), and the lattice stays within its bound of the planes:
    /// random triangles of normals up to unit length, on screen, reaching into the guard band,
    /// needles a sub-pixel wide (gradients past 2^63), whole frames and bands.
    #[test]
    fn starts_follow_the_lattice() {
        // Both ways of working the values out: carried by adds (ARMv6-M's) and from `U` by
        // products (every other target's).
        lattice_cases::<true>();
        lattice_cases::<false>();
    }

    fn lattice_cases<const C: bool>() {
        let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
        let mut r = |lo: i64, hi: i64| lo + (xorshift64(&mut seed) % (hi - lo) as u64) as i64;
        let (mut spans, mut needles, mut worst, mut shorts) = (0, 0, 0, 0);
        for case in 0..3000 {
            let Some((x, y)) = super::super::plane::test_corners(case, &mut r) else {
                continue;
            };
            let basis = Basis::new(map3(x, |c| c as i32), map3(y, |c| c as i32));
            // Corner normals with components within 2^29 (so |n| < 1); a unit light.
            let n: [[i64; 3]; 3] =
                core::array::from_fn(|_| core::array::from_fn(|_| r(-(1 << 29), 1 << 29)));
            let planes = map3([0, 1, 2], |c| Plane::new(&basis, map3(n, |v| v[c])));
            needles += planes.iter().any(|p| {
                p.rounded().0.unsigned_abs() > 1 << 33 || p.rounded().1.unsigned_abs() > 1 << 33
            }) as u32;
            let dir = [[
                r(-(1 << 29), 1 << 29) as i32,
                r(-(1 << 29), 1 << 29) as i32,
                1 << 29,
            ]];
            let anchor = basis.anchor();
            let mut starts = Starts::<1, C>::default();
            let rp = starts.reset(anchor, (240, 240));
            assert!((0..240).contains(&rp.0) && (0..240).contains(&rp.1));
            for (c, plane) in planes.iter().enumerate() {
                starts.component(c, plane, rp);
                // ARMv6-M's way to the value at `R` (its short path where it has one) is
                // the exact one's, modulo 2^64.
                let (x, y) = (rp.0 as i64, rp.1 as i64);
                let exact = plane.at_fine(x * 256 + 128, y * 256 + 128) as i64;
                assert!(plane.fine_short_out((x, y)).is_none_or(|v| v == exact));
                shorts += plane.fine_short_out((x, y)).is_some() as u32;
            }
            starts.finish(&dir, 1);
            let ur = map3([0, 1, 2], |c| {
                (planes[c].at_fine(rp.0 as i64 * 256 + 128, rp.1 as i64 * 256 + 128)
                    + (1 << (G - 1)))
                    >> G
            });
            let mut check = Check {
                planes: &planes,
                dir,
                cursor: Cursor::new(anchor),
                starts,
                r: rp,
                ur,
                spans: 0,
                worst: 0,
            };
            let first = r(0, 200) as u16;
            let rows = if case % 5 == 4 {
                Rows {
                    first,
                    end: first + 24,
                }
            } else {
                Rows { first: 0, end: 240 }
            };
            scan(&basis, 240, rows, &mut check);
            spans += check.spans;
            worst = worst.max(check.worst);
        }
        assert!(spans > 100_000, "{spans} spans");
        assert!(shorts > 500, "{shorts} components by the short path");
        // (Gradients past 8 a pixel: no two neighbouring pixels of such a piece are covered.)
        assert!(needles > 50, "{needles} needles");
        // The bound is not loose by orders of magnitude (the distances reach hundreds of px).
        assert!(worst > 200, "worst {worst} thousandths of the bound");
    }
}
