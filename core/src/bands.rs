//! A frame drawn a band of lines at a time, for boards that cannot hold a whole frame: the
//! colour and depth buffers hold one band (say 240 x 24 pixels: 11.5 KB of Rgb565 and as
//! much of depth instead of 115 KB each), and each finished band goes to the caller, to be
//! sent to the panel, while the next one is drawn.
//!
//! Per band, every object is drawn into the band's rows only ([`Canvas::band`]): a triangle
//! outside the band costs a bounds test on its screen coordinates, and a triangle that
//! crosses bands is set up once in each band it touches. With a vertex cache the vertices
//! are transformed once per frame, in the first band, and the later bands read their screen
//! coordinates from it; without one each band transforms the corners of every triangle
//! again (no RAM, more instructions: `firmware/README.md` has both figures).
//!
//! Every pixel is computed as in a whole-frame draw, so the bands put together are the
//! whole-frame picture, bit for bit (`tests/bands.rs` checks every model, tier and format,
//! with and without depth).

use crate::depth::DepthBuffer;
use crate::frame::Frame;
use crate::pixels::{BufferTooSmall, Framebuffer, PixelFormat};
use crate::render::{check_draw, Canvas, DrawError, RowIndex, Tier, Vertices};
use crate::scene::Object;
use crate::shade::{Compensations, DiffuseTable};
use crate::stats::Stats;
use crate::trace::NoTrace;
use crate::variants::Variants;
use crate::vertex::ObjectConsts;
use crate::vertex::ViewVertex;

/// The memory of a frame drawn in bands, and the loop that draws it ([`Bands::draw`]).
///
/// RAM (caller's): a band buffer of `width * rows * F::BYTES` (two to overlap sending), a
/// depth band of `2 * width * rows` bytes, and a vertex cache (48 bytes a vertex) or a row
/// index (a byte a vertex up to 254 lines, two beyond, and 1 bit a triangle). Instructions,
/// as a ratio to the whole frame (`firmware/bench.sh`, Cortex-M0, Phong fast, Rgb565, depth
/// on, 240 x 240, every draw with a [`crate::DiffuseTable`]): 24-line bands with a cache
/// 1.161 (sphere) and 1.221 (torus); 10-line bands with a cache 1.333 and 1.519, with the
/// row index 1.469 and 1.852, with neither 2.207 and 4.668. The micro:bit image (10-line
/// bands, row index, the table) runs in 11 868 bytes of `.bss` with a measured stack peak of
/// 3 380 bytes, harness included (3 044 of it the draw's). A draw that clips is deeper:
/// measured, 4 060 bytes for an orthographic one (the guard band) and 4 936 for a perspective one (the near plane) on Cortex-M0, its
/// `Frame` and `Canvas` included (`firmware/bench.sh`, `clip_ortho` and `clip_near`), so
/// budget for that where a scene clips or uses a perspective camera.
///
/// ```
/// # use phong::*;
/// # fn demo(codes: Compensations<'_>, frame: &Frame, objects: &[Object<'_>]) {
/// const W: u16 = 240;
/// const ROWS: u16 = 24;
/// let mut pixels = [0u8; Framebuffer::<Rgb565Be>::bytes(W, ROWS)];
/// let mut depth = [0u16; W as usize * ROWS as usize];
/// let mut bands = Bands::<Rgb565Be>::new(codes, ROWS, &mut pixels).with_depth(&mut depth);
/// let stats = bands.draw::<Fast, ()>(frame, objects, Shading::Phong, |band| {
///     // Send `band.pixels` (big-endian Rgb565, `band.rows` lines from line
///     // `band.first_row`) to the panel's window of those lines.
///     Ok(())
/// });
/// # let _ = stats;
/// # }
/// ```
pub struct Bands<'a, F: PixelFormat> {
    rows: u16,
    pixels: &'a mut [u8],
    /// The second band buffer: the odd bands go there.
    second: Option<&'a mut [u8]>,
    depth: Option<&'a mut [u16]>,
    cache: Option<&'a mut [ViewVertex]>,
    index: Option<&'a mut [u16]>,
    diffuse: Option<&'a mut DiffuseTable<F>>,
    codes: Compensations<'a>,
    background: F::Raw,
    /// [`Bands::loop_choice`].
    choose: bool,
}

/// A finished band: `rows` lines of the frame from line `first_row`, `width` pixels each.
#[derive(Debug)]
pub struct Band<'b> {
    /// Which band of the frame, from 0 at the top.
    pub index: u16,
    /// The frame line of the band's first row.
    pub first_row: u16,
    /// Lines in this band (the last band of a frame may have fewer than the others).
    pub rows: u16,
    /// Pixels per line (the frame's width).
    pub width: u16,
    /// The band's pixels in the format's byte layout, row-major: `width * rows` pixels.
    pub pixels: &'b [u8],
}

/// Why a frame drawn in bands stopped. Nothing is drawn, and no band sent, when an input is
/// wrong: every check runs before the first band.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BandsError<E> {
    /// A draw was refused (the same reasons as [`Canvas::draw`]; a too-small vertex cache
    /// reports the entries of all the objects together).
    Draw(DrawError),
    /// A band buffer holds fewer bytes than one band needs.
    Buffer(BufferTooSmall),
    /// The depth buffer holds fewer values than one band needs (`needed` values).
    Depth(BufferTooSmall),
    /// The row index holds fewer entries than [`Bands::row_index_len_for`] the frame's height
    /// (`needed`).
    Index(BufferTooSmall),
    /// The band height is 0.
    NoRows,
    /// The caller's band handler returned this error; the frame stopped there.
    Send(E),
}

impl<'a, F: PixelFormat> Bands<'a, F> {
    /// Bands of `rows` lines, drawn into `pixels` (at least
    /// [`Framebuffer::bytes`]`(frame width, rows)` bytes) with the compensation tables
    /// `codes`. No depth buffer, no vertex cache, a black background: add them with the
    /// `with_` methods.
    pub fn new(codes: Compensations<'a>, rows: u16, pixels: &'a mut [u8]) -> Self {
        Bands {
            rows,
            pixels,
            second: None,
            depth: None,
            cache: None,
            index: None,
            diffuse: None,
            codes,
            background: F::Raw::default(),
            choose: true,
        }
    }

    /// A second band buffer: bands then alternate between the two, so one can be sent while
    /// the other is drawn. The buffer handed to the handler is not written again until the
    /// handler's next call has returned: a handler that starts a transfer should, on its next
    /// call, wait for that transfer before starting the new one (and once more after
    /// [`Bands::draw`] returns).
    pub fn with_second_buffer(mut self, pixels: &'a mut [u8]) -> Self {
        self.second = Some(pixels);
        self
    }

    /// A depth buffer of at least `frame width * rows` values, cleared before each band.
    pub fn with_depth(mut self, depth: &'a mut [u16]) -> Self {
        self.depth = Some(depth);
        self
    }

    /// A vertex cache with one entry per position of all the objects together (48 bytes a
    /// vertex): the vertices are transformed once per frame instead of once per band, and a
    /// triangle outside a band costs a bounds test on its cached screen coordinates.
    pub fn with_vertex_cache(mut self, cache: &'a mut [ViewVertex]) -> Self {
        self.cache = Some(cache);
        self
    }

    /// Entries of a row index ([`Bands::with_row_index`]) for a mesh of `vertices` positions
    /// and `triangles` triangles, enough for a frame of any height: one per vertex and one
    /// per 16 triangles (for several objects, the sum over their meshes). A frame of at most
    /// 254 lines needs fewer: [`Bands::row_index_len_for`].
    pub const fn row_index_len(vertices: usize, triangles: usize) -> usize {
        vertices + triangles.div_ceil(16)
    }

    /// Entries of a row index for a frame `height` lines tall (for several objects, the
    /// sum over their meshes): up to 254 lines a vertex's line is one byte, two to an
    /// entry, so one entry per two vertices and one per 16 triangles; taller, as
    /// [`Bands::row_index_len`].
    pub const fn row_index_len_for(height: u16, vertices: usize, triangles: usize) -> usize {
        RowIndex::line_entries(vertices, RowIndex::packs(height)) + triangles.div_ceil(16)
    }

    /// For boards without RAM for a vertex cache: a band index of a byte a vertex (its
    /// screen line; two bytes in frames taller than 254 lines) and one bit a triangle
    /// (culled in an earlier band), at least [`Bands::row_index_len_for`] entries. Once per
    /// frame each vertex position is transformed for its line; then a triangle outside a
    /// band, or culled before, costs a bounds test on a byte or two per corner, and only the
    /// triangles a band draws transform their corners again. (A vertex cache, if also given,
    /// takes precedence.) A 1 152-vertex, 2 304-triangle torus in a 240-line frame needs
    /// 1 440 bytes, where its vertex cache would take 55 296.
    pub fn with_row_index(mut self, index: &'a mut [u16]) -> Self {
        self.index = Some(index);
        self
    }

    /// The colour each band is cleared to before it is drawn.
    pub fn with_background(mut self, raw: F::Raw) -> Self {
        self.background = raw;
        self
    }

    /// [`Canvas::with_diffuse_table`] for every band's draws: the table is made in the first
    /// band (for each material and light) and kept for the others.
    pub fn with_diffuse_table(mut self, table: &'a mut DiffuseTable<F>) -> Self {
        self.diffuse = Some(table);
        self
    }

    /// [`Canvas::loop_choice`] for every band's draws (on by default).
    pub fn loop_choice(mut self, on: bool) -> Self {
        self.choose = on;
        self
    }

    /// Draws `objects` with `shading` in tier `Ti`, band after band from the top: clears the
    /// band, draws every object into it, and hands it to `send`. Returns the counters
    /// summed over the bands.
    pub fn draw<Ti: Tier, E>(
        &mut self,
        frame: &Frame,
        objects: &[Object<'_>],
        shading: impl Variants,
        mut send: impl FnMut(Band<'_>) -> Result<(), E>,
    ) -> Result<Stats, BandsError<E>> {
        let (width, height) = frame.size();
        let rows = self.rows.min(height);
        if rows == 0 {
            return Err(BandsError::NoRows);
        }
        let needed = Framebuffer::<F>::bytes(width, rows);
        if self.pixels.len() < needed || self.second.as_ref().is_some_and(|b| b.len() < needed) {
            return Err(BandsError::Buffer(BufferTooSmall { needed }));
        }
        let depth_needed = width as usize * rows as usize;
        if self.depth.as_ref().is_some_and(|d| d.len() < depth_needed) {
            return Err(BandsError::Depth(BufferTooSmall {
                needed: depth_needed,
            }));
        }
        // Frames of at most 254 lines keep a vertex's line in one byte (`row_index_len_for`).
        let packed = RowIndex::packs(height);
        let (mut vertices, mut index_len, mut index_lines) = (0usize, 0usize, 0usize);
        for o in objects {
            check_draw(frame, o, shading).map_err(BandsError::Draw)?;
            let (v, t) = (o.mesh.positions.len(), o.mesh.triangles.len());
            vertices = vertices.saturating_add(v);
            index_len = index_len.saturating_add(Self::row_index_len_for(height, v, t));
            index_lines = index_lines.saturating_add(RowIndex::line_entries(v, packed));
        }
        if self.cache.is_none() && self.index.as_ref().is_some_and(|i| i.len() < index_len) {
            return Err(BandsError::Index(BufferTooSmall { needed: index_len }));
        }
        if self.cache.as_ref().is_some_and(|c| c.len() < vertices) {
            return Err(BandsError::Draw(DrawError::VertexCacheTooSmall {
                needed: vertices,
            }));
        }
        if !self.codes.fits::<F>() {
            return Err(BandsError::Draw(DrawError::CompensationMismatch));
        }

        let mut stats = Stats::default();
        // An object's transforms in view space (a matrix product and nine 128-bit divisions
        // for the normal matrix: 24 000 instructions on Cortex-M0) are the same in every
        // band: a one-object frame makes them once; with more, each band makes each again
        // (kept, they would cost 128 bytes of stack an object).
        let mut consts: Option<ObjectConsts> = None;
        let (mut first_row, mut index) = (0u16, 0u16);
        while first_row < height {
            let n = rows.min(height - first_row);
            let buf: &mut [u8] = match self.second.as_deref_mut() {
                Some(b) if index & 1 == 1 => b,
                _ => &mut *self.pixels,
            };
            let mut target = Framebuffer::<F>::new(buf, width, n).map_err(BandsError::Buffer)?;
            target.clear(self.background);
            let depth = match self.depth.as_deref_mut() {
                Some(d) => {
                    // Cleared by `new`.
                    Some(DepthBuffer::new(d, width, n).map_err(BandsError::Depth)?)
                }
                None => None,
            };
            let mut canvas = Canvas::new(target, self.codes, depth)
                .map_err(BandsError::Draw)?
                .band(first_row)
                .loop_choice(self.choose);
            if let Some(t) = self.diffuse.as_deref_mut() {
                canvas = canvas.with_diffuse_table(t);
            }
            let mut offset = 0usize;
            // The index: every object's vertex lines, then every object's triangle bits
            // (each object's bits start on a new word).
            let (mut lines, mut bits) = match self.index.as_deref_mut() {
                Some(ix) if self.cache.is_none() => {
                    let (l, b) = ix.split_at_mut(index_lines.min(ix.len()));
                    (Some(l), Some(b))
                }
                _ => (None, None),
            };
            for o in objects {
                let len = o.mesh.positions.len();
                let words = o.mesh.triangles.len().div_ceil(16);
                let line_words = RowIndex::line_entries(len, packed);
                let v = match self.cache.as_deref_mut() {
                    None => match (lines.take(), bits.take()) {
                        (Some(l), Some(b)) => {
                            let (rows, l_rest) = l.split_at_mut(line_words.min(l.len()));
                            let (culled, b_rest) = b.split_at_mut(words.min(b.len()));
                            (lines, bits) = (Some(l_rest), Some(b_rest));
                            Vertices::Rows {
                                index: RowIndex {
                                    rows,
                                    culled,
                                    packed,
                                },
                                fill: index == 0,
                            }
                        }
                        _ => Vertices::Corners,
                    },
                    Some(c) => match c.get_mut(offset..offset + len) {
                        // The first band fills the cache; the later ones read it.
                        Some(seg) if index == 0 => Vertices::Fill(seg),
                        Some(seg) => Vertices::Ready(seg),
                        None => {
                            return Err(BandsError::Draw(DrawError::VertexCacheTooSmall {
                                needed: vertices,
                            }))
                        }
                    },
                };
                offset += len;
                if objects.len() > 1 {
                    consts = None;
                }
                let c = consts.get_or_insert_with(|| ObjectConsts::new(frame, &o.transform));
                canvas
                    .draw_from::<Ti, NoTrace, _>(frame, o, c, shading, &mut NoTrace, v)
                    .map_err(BandsError::Draw)?;
            }
            stats += canvas.stats;
            let band = Band {
                index,
                first_row,
                rows: n,
                width,
                pixels: canvas.target.as_bytes(),
            };
            send(band).map_err(BandsError::Send)?;
            first_row += n;
            index = index.wrapping_add(1);
        }
        Ok(stats)
    }
}
