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
use crate::math::{map3, min_max3};
use crate::pixels::{BufferTooSmall, Framebuffer, PixelFormat};
use crate::raster::{centre_line, Rows};
use crate::render::{check_draw, BandSkip, Canvas, DrawError, Tier, Vertices};
use crate::scene::Object;
use crate::scratch::{InScratch, OnStack, Scratch, Workspace};
use crate::shade::{Compensations, DiffuseTable};
use crate::stats::Stats;
use crate::trace::NoTrace;
use crate::variants::{built, Unbuilt, Variants};
use crate::vertex::{project_perspective, ObjectConsts, Perspective, ViewVertex, OUT_CLIP};

/// The memory of a frame drawn in bands, and the loop that draws it ([`Bands::draw`]).
///
/// RAM (caller's): a band buffer of `width * rows * F::BYTES` (two to overlap sending), a
/// depth band of `2 * width * rows` bytes, and a vertex cache (48 bytes a vertex) or a row
/// index (a byte a vertex up to 254 lines, two beyond, two bits a triangle and two bytes per
/// 8 triangles). Instructions, as a ratio to the whole frame (`firmware/bench.sh`, Cortex-M0,
/// Phong fast, Rgb565, depth on, 240 x 240, every draw with a [`crate::DiffuseTable`]):
/// 24-line bands with a cache 1.177 (sphere) and 1.251 (torus); 10-line bands with a cache
/// 1.407 and 1.603, with the row index 1.571 and 1.861, with neither 2.500 and 5.194; the
/// sphere alone with its own row index (226 bytes) in 12-line bands, the most the micro:bit
/// then holds, 1.485. The micro:bit image (10-line bands, row index, the table) runs in
/// 12 732 bytes of `.bss` with a measured stack peak of 3 404 bytes, harness included (3 068
/// of it the draw's). A draw that clips is deeper: measured, 3 992 bytes for an orthographic
/// one (the guard band) and 4 816 for a perspective one (the near plane) on Cortex-M0, its
/// `Frame` and `Canvas` included (`firmware/bench.sh`, `clip_ortho` and `clip_near`), so
/// budget for that where a scene clips or uses a perspective camera, or give the bands a
/// [`crate::Scratch`] ([`Bands::with_scratch`]: 2 896 and 3 056 bytes then, the second with one light built,
/// `Built::many_lights` off; 2 832 for a draw that does not clip).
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
pub struct Bands<'a, F: PixelFormat, W: Workspace<'a> = OnStack> {
    rows: u16,
    pixels: &'a mut [u8],
    /// The second band buffer: the odd bands go there.
    second: Option<&'a mut [u8]>,
    depth: Option<&'a mut [u16]>,
    cache: Option<&'a mut [ViewVertex]>,
    index: Option<&'a mut [u16]>,
    diffuse: Option<&'a mut DiffuseTable<F>>,
    /// Where the draws keep their working memory ([`Bands::with_scratch`]).
    work: W,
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
            work: OnStack,
            codes,
            background: F::Raw::default(),
            choose: true,
        }
    }
}

impl<'a, F: PixelFormat, W: Workspace<'a>> Bands<'a, F, W> {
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

    /// The draws' working memory in the caller's RAM instead of on the stack (a
    /// [`Scratch`], as [`Canvas::with_scratch`]).
    pub fn with_scratch(self, scratch: &'a mut Scratch) -> Bands<'a, F, InScratch<'a>> {
        Bands {
            rows: self.rows,
            pixels: self.pixels,
            second: self.second,
            depth: self.depth,
            cache: self.cache,
            index: self.index,
            diffuse: self.diffuse,
            work: InScratch::new(scratch),
            codes: self.codes,
            background: self.background,
            choose: self.choose,
        }
    }

    /// Entries of a row index ([`Bands::with_row_index`]) for a mesh of `vertices` positions
    /// and `triangles` triangles, enough for a frame of any height: one per vertex, two per
    /// 16 triangles and one per 8 (for several objects, the sum over their meshes). A frame
    /// of at most 254 lines needs fewer: [`Bands::row_index_len_for`].
    pub const fn row_index_len(vertices: usize, triangles: usize) -> usize {
        vertices + RowIndex::triangle_entries(triangles)
    }

    /// Entries of a row index for a frame `height` lines tall (for several objects, the
    /// sum over their meshes): up to 254 lines a vertex's line is one byte, two to an
    /// entry, so one entry per two vertices, and two per 16 triangles and one per 8; taller,
    /// as [`Bands::row_index_len`].
    pub const fn row_index_len_for(height: u16, vertices: usize, triangles: usize) -> usize {
        RowIndex::line_entries(vertices, RowIndex::packs(height))
            + RowIndex::triangle_entries(triangles)
    }

    /// For boards without RAM for a vertex cache: a band index of a byte a vertex (its
    /// screen line; two bytes in frames taller than 254 lines), two bits a triangle (culled in
    /// an earlier band; passed over in this one) and two bytes per 8 triangles (the lines
    /// they span), at least [`Bands::row_index_len_for`] entries. Once per frame each vertex
    /// position is transformed for its line; before each band, 8 triangles whose lines it
    /// misses cost one test and the others a test on a byte or two per corner, then each
    /// triangle the band passes over costs the front end a bit; only the triangles a band
    /// draws transform their corners again. (A vertex cache, if also given, takes
    /// precedence; a draw whose [`crate::Variants`] do not build the index refuses it,
    /// [`crate::Unbuilt::RowIndex`].) A 1 152-vertex, 2 304-triangle torus in a 240-line
    /// frame needs 2 304 bytes, where its vertex cache would take 55 296.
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
        let built = built(&shading);
        if self.cache.is_none() && self.index.is_some() && !built.row_index {
            return Err(BandsError::Draw(DrawError::NotBuilt(Unbuilt::RowIndex)));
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
                .loop_choice(self.choose)
                .with_work(self.work.reborrow());
            if let Some(t) = self.diffuse.as_deref_mut() {
                canvas = canvas.with_diffuse_table(t);
            }
            let mut offset = 0usize;
            // The index: every object's vertex lines, then every object's triangle parts
            // (each object's start on a new word). (Not built: no index, as checked above.)
            let (mut lines, mut bits) = match self.index.as_deref_mut() {
                Some(ix) if self.cache.is_none() && built.row_index => {
                    let (l, b) = ix.split_at_mut(index_lines.min(ix.len()));
                    (Some(l), Some(b))
                }
                _ => (None, None),
            };
            for o in objects {
                let len = o.mesh.positions.len();
                if objects.len() > 1 {
                    consts = None;
                }
                let c = consts.get_or_insert_with(|| ObjectConsts::new(frame, &o.transform));
                let v = match self.cache.as_deref_mut() {
                    None => match (lines.take(), bits.take()) {
                        (Some(l), Some(b)) => {
                            let line_words = RowIndex::line_entries(len, packed);
                            let words = RowIndex::triangle_entries(o.mesh.triangles.len());
                            let (rows, l_rest) = l.split_at_mut(line_words.min(l.len()));
                            let (tri, b_rest) = b.split_at_mut(words.min(b.len()));
                            (lines, bits) = (Some(l_rest), Some(b_rest));
                            let band = Rows {
                                first: first_row,
                                end: first_row + n,
                            };
                            let made = RowIndex::prepare(rows, tri, frame, c, o, band);
                            stats.vertices = stats.vertices.saturating_add(made);
                            let (culled, skip, _) = RowIndex::split(tri, o.mesh.triangles.len());
                            Vertices::Rows(BandSkip { culled, skip })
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

/// Triangles to a block of the row index ([`RowIndex`]'s `blocks`): two blocks to a word of
/// its bits. (Of 16, a lat-long sphere's blocks were columns from pole to pole, and no band
/// missed one.)
const BLOCK: usize = 8;

/// The compact band index of one mesh ([`Bands::with_row_index`]), in four parts of the
/// caller's slice:
///
/// - `rows`: per vertex its screen line (or [`RowIndex::UNKNOWN`] where it needs clipping);
///   `packed` (frames of at most [`RowIndex::PACKED_LINES`] lines): two vertices' lines to an
///   entry, one byte each, the low byte first.
/// - `culled`: per triangle a bit, set once the triangle was culled in a band (back face, off
///   screen, degenerate: none of which depends on the band).
/// - `skip`: per triangle a bit, made before each band ([`RowIndex::mark_band`]): culled, or
///   outside the band's lines. The front end reads only this and marks `culled`
///   ([`BandSkip`]): its per-triangle test is one bit.
/// - `blocks`: per 8 triangles (half a word of those bits), the lines their corners span, so
///   that a band outside them marks the 8 with one test.
///
/// (The band test on each triangle's three corner lines was in the front end's loop until
/// stage 89: about 80 instructions a triangle a band on Cortex-M0, and a 10-line band of a
/// 240-line frame is outside nine in ten of a mesh's triangles. Made here, in a loop of its
/// own, it is about a third of that, and a block outside the band costs one test.)
pub(crate) struct RowIndex<'c> {
    rows: &'c mut [u16],
    culled: &'c mut [u16],
    skip: &'c mut [u16],
    blocks: &'c mut [u16],
    packed: bool,
    /// A block's lines are in units of `2^block_shift` lines: the smallest shift with
    /// `height <= 254 << block_shift` (0 up to 254 lines), so that a block's top byte at its
    /// largest, 0xFE, stands for lines past the frame's last.
    block_shift: u32,
}

impl<'c> RowIndex<'c> {
    /// A vertex outside a clip plane: its screen line is not known before clipping.
    const UNKNOWN: u16 = u16::MAX;
    /// The tallest frame whose lines a packed index holds: a byte's values but the one
    /// for [`RowIndex::UNKNOWN`], less one, so that the clamp below the frame stays past
    /// every band.
    const PACKED_LINES: u16 = 254;

    /// Whether a frame `height` lines tall keeps two vertices' lines to an entry.
    const fn packs(height: u16) -> bool {
        height <= Self::PACKED_LINES
    }

    /// The entries that hold `vertices` vertices' lines, packed or not.
    const fn line_entries(vertices: usize, packed: bool) -> usize {
        if packed {
            vertices.div_ceil(2)
        } else {
            vertices
        }
    }

    /// The entries of a mesh's triangle parts: a word each per 16 triangles for `culled` and
    /// `skip`, and one per 8 for `blocks`.
    const fn triangle_entries(triangles: usize) -> usize {
        2 * triangles.div_ceil(16) + triangles.div_ceil(BLOCK)
    }

    /// The index over its parts, for a frame `height` lines tall.
    fn new(
        (rows, culled, skip, blocks): (&'c mut [u16], &'c mut [u16], &'c mut [u16], &'c mut [u16]),
        height: u16,
    ) -> Self {
        let mut block_shift = 0;
        while (254u32 << block_shift) < height as u32 {
            block_shift += 1;
        }
        RowIndex {
            rows,
            culled,
            skip,
            blocks,
            packed: RowIndex::packs(height),
            block_shift,
        }
    }

    /// A mesh's triangle parts of its slice ([`RowIndex::triangle_entries`] long): `culled`,
    /// `skip` and `blocks`.
    fn split(bits: &mut [u16], triangles: usize) -> (&mut [u16], &mut [u16], &mut [u16]) {
        let words = triangles.div_ceil(16).min(bits.len() / 2);
        let (culled, rest) = bits.split_at_mut(words);
        let (skip, blocks) = rest.split_at_mut(words);
        (culled, skip, blocks)
    }

    /// The first line whose pixel centre is at or below a screen `y` in 1/256 px
    /// ([`centre_line`]), clamped to `0..=top` (`top` is the largest value the index holds
    /// besides [`RowIndex::UNKNOWN`]). A triangle covers pixels on lines from its top
    /// corner's up to (not including) its bottom corner's, so a band's lines `first..end`
    /// see none of it when the largest is at most `first` or the smallest at least `end`.
    /// The clamps only make that test fail more often (to line 0 above the frame, to `top`,
    /// at or past the frame's last line, below it), so it stays conservative.
    fn line(y: i32, top: u16) -> u16 {
        centre_line(y).clamp(0, top as i32) as u16
    }

    /// What [`RowIndex::get`] gives for a vertex with no line: [`RowIndex::UNKNOWN`], or
    /// packed its low byte. It is the largest value a vertex's line can have.
    const fn unknown_for(packed: bool) -> u16 {
        if packed {
            Self::UNKNOWN & 0xFF
        } else {
            Self::UNKNOWN
        }
    }

    /// [`RowIndex::unknown_for`] this index.
    fn unknown(&self) -> u16 {
        Self::unknown_for(self.packed)
    }

    /// Vertex `i`'s line in `rows`, packed or not, [`RowIndex::unknown_for`] if it has none
    /// (or is past the index). (The one read of a line: [`RowIndex::mark`] calls it with
    /// its packing a constant.)
    #[inline(always)]
    fn line_in(rows: &[u16], i: usize, packed: bool) -> u16 {
        if packed {
            // (Past the index, both bytes read as unknown.)
            let w = rows.get(i >> 1).copied().unwrap_or(Self::UNKNOWN);
            (w >> ((i as u32 & 1) << 3)) & 0xFF
        } else {
            rows.get(i).copied().unwrap_or(Self::UNKNOWN)
        }
    }

    /// Vertex `i`'s line, [`RowIndex::unknown`] if it has none (or is past the index).
    #[inline]
    fn get(&self, i: usize) -> u16 {
        Self::line_in(self.rows, i, self.packed)
    }

    /// Sets vertex `i`'s line from its screen `y`, or to [`RowIndex::UNKNOWN`] (`None`).
    fn set(&mut self, i: usize, y: Option<i32>) {
        if self.packed {
            let b = y.map_or(Self::UNKNOWN & 0xFF, |y| Self::line(y, Self::PACKED_LINES));
            if let Some(w) = self.rows.get_mut(i / 2) {
                let shift = (i % 2) * 8;
                *w = (*w & !(0xFF << shift)) | (b << shift);
            }
        } else if let Some(w) = self.rows.get_mut(i) {
            *w = y.map_or(Self::UNKNOWN, |y| Self::line(y, Self::UNKNOWN - 1));
        }
    }

    /// Once a frame, in its first band: every vertex position transformed for its screen
    /// line (no normals), no triangle culled yet, and each block's lines. Returns the
    /// vertices transformed.
    #[inline(never)]
    fn fill(
        &mut self,
        frame: &Frame,
        consts: &ObjectConsts,
        persp: Perspective,
        object: &Object<'_>,
    ) -> u32 {
        let mesh = &object.mesh;
        let mut v = ViewVertex::EMPTY;
        for (i, p) in mesh.positions.iter().enumerate() {
            v.set(persp, frame, consts, p);
            self.set(i, (v.out() & OUT_CLIP == 0).then_some(v.y()));
        }
        self.culled.fill(0);
        self.fill_blocks(mesh.triangles);
        mesh.positions.len() as u32
    }

    /// Each block's lines, from the vertices': the corners' lowest line rounded down to the
    /// block's unit and the highest rounded up, so that a band the block's lines miss misses
    /// each of its triangles'. A corner without a line (unknown: it needs clipping) gives
    /// the block every line.
    fn fill_blocks(&mut self, triangles: &[[u16; 3]]) {
        let (unknown, k) = (self.unknown(), self.block_shift);
        for (b, block) in triangles.chunks(BLOCK).enumerate() {
            let (mut lo, mut hi) = (u16::MAX, 0u16);
            for tri in block {
                let (l, h) = min_max3(map3(*tri, |i| self.get(i as usize)));
                (lo, hi) = (lo.min(l), hi.max(h));
            }
            // (A block's highest line is the unknown one exactly when some corner has none.)
            let (lo, hi) = if hi == unknown {
                (0, 0xFE)
            } else {
                ((lo >> k).min(0xFE), (hi >> k).min(0xFE))
            };
            if let Some(w) = self.blocks.get_mut(b) {
                *w = lo | hi << 8;
            }
        }
    }

    /// Block `b`'s lines: the lowest as stored and the last line of the highest's unit (at
    /// most 255 << 9, within a `u32`); `None` for a block past the index.
    #[inline(always)]
    fn block_lines(&self, b: usize) -> Option<(u32, u32)> {
        let &e = self.blocks.get(b)?;
        let k = self.block_shift;
        Some((((e & 0xFF) as u32) << k, (((e >> 8) as u32 + 1) << k) - 1))
    }

    /// Block `b`'s triangles are all outside the lines `first..end` (false for a block past
    /// the index).
    #[cfg(test)]
    fn block_outside(&self, b: usize, first: u16, end: u16) -> bool {
        self.block_lines(b)
            .is_some_and(|(lo, hi)| hi <= first as u32 || lo >= end as u32)
    }

    /// Before a band's draw: which triangles it passes over (`skip`), those culled in an
    /// earlier band and, in a band of the frame (`banded`: not the whole of it), those whose
    /// corners' lines are all outside its lines `first..end` (a triangle with a corner
    /// without a line is not: it is clipped, then tested). The same triangles as the front
    /// end's own tests passed over before stage 89.
    ///
    /// The bands go down the frame, so a triangle (or a block) whose lines are all above
    /// this band's is above every later band's too: it joins the culled ones, which the later
    /// bands pass over on their bit (and a word of 16 culled triangles on one compare),
    /// without reading its lines again. (The marks are the same; only the work is less.)
    #[inline(never)]
    fn mark_band(&mut self, triangles: &[[u16; 3]], first: u16, end: u16, banded: bool) {
        if self.packed {
            self.mark::<true>(triangles, first, end, banded);
        } else {
            self.mark::<false>(triangles, first, end, banded);
        }
    }

    /// [`RowIndex::mark_band`] for one packing (`PACKED`), so that a line's read is a
    /// constant shape in the loop.
    #[inline(always)]
    fn mark<const PACKED: bool>(
        &mut self,
        triangles: &[[u16; 3]],
        first: u16,
        end: u16,
        banded: bool,
    ) {
        let rows: &[u16] = self.rows;
        let line = |i: u16| Self::line_in(rows, i as usize, PACKED);
        // A line is below the band when it is in `end..unknown`: one unsigned compare. (The
        // unknown line, the largest, is never above it: `first` is a frame line.)
        let below_span = Self::unknown_for(PACKED).wrapping_sub(end);
        let below = |l: u16| l.wrapping_sub(end) < below_span;
        for (b, block) in triangles.chunks(16).enumerate() {
            let culled = self.culled.get(b).copied().unwrap_or(0);
            let skip = if !banded || culled == u16::MAX {
                culled
            } else {
                // `passed`: the triangles above this band, so above every later one.
                let (mut m, mut passed) = (culled, 0u16);
                for (h, half) in block.chunks(BLOCK).enumerate() {
                    let at = h * BLOCK;
                    if let Some((lo, hi)) = self.block_lines(2 * b + h) {
                        if hi <= first as u32 {
                            m |= 0xFF << at;
                            passed |= 0xFF << at;
                            continue;
                        }
                        if lo >= end as u32 {
                            m |= 0xFF << at;
                            continue;
                        }
                    }
                    for (j, &[c0, c1, c2]) in half.iter().enumerate() {
                        let bit = 1 << (at + j);
                        // (A culled triangle's lines are not read: half a mesh's are.)
                        if m & bit != 0 {
                            continue;
                        }
                        // All three corners above the band, or all three below it (none
                        // unknown): the first corner decides most triangles alone.
                        let l0 = line(c0);
                        let (above0, below0) = (l0 <= first, below(l0));
                        if !(above0 || below0) {
                            continue;
                        }
                        let (l1, l2) = (line(c1), line(c2));
                        if above0 {
                            if l1 <= first && l2 <= first {
                                m |= bit;
                                passed |= bit;
                            }
                        } else if below(l1) && below(l2) {
                            m |= bit;
                        }
                    }
                }
                if let Some(w) = self.culled.get_mut(b) {
                    *w |= passed;
                }
                m
            };
            if let Some(w) = self.skip.get_mut(b) {
                *w = skip;
            }
        }
    }

    /// One mesh's index over its slices (`rows`: its vertices' lines; `tri`: its triangle
    /// parts, [`RowIndex::split`]) made ready for the band `band` of `frame`: in the frame's
    /// first band filled first (`object` transformed under `consts`), then marked
    /// ([`RowIndex::mark_band`]). Returns the vertices transformed. (Out of line, with its
    /// arguments in registers but four words: in the band loop, the index's parts, the
    /// temporaries and the arguments took up to 80 bytes more of the micro:bit's deepest
    /// stack, under the band's draw. The perspective projection is the frame's: a draw that
    /// does not build it refuses a perspective frame before this, `check_draw`.)
    #[inline(never)]
    fn prepare(
        rows: &mut [u16],
        tri: &mut [u16],
        frame: &Frame,
        consts: &ObjectConsts,
        object: &Object<'_>,
        band: Rows,
    ) -> u32 {
        let height = frame.size().1;
        let (culled, skip, blocks) = RowIndex::split(tri, object.mesh.triangles.len());
        let mut ix = RowIndex::new((rows, culled, skip, blocks), height);
        let mut made = 0;
        if band.first == 0 {
            let persp: Perspective = frame.is_perspective().then_some(project_perspective);
            made = ix.fill(frame, consts, persp, object);
        }
        let banded = band.first != 0 || band.end != height;
        ix.mark_band(object.mesh.triangles, band.first, band.end, banded);
        made
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A band's marks are the triangles the front end's own tests passed over before stage
    /// 89 (culled, or with every corner's line known and all outside the band's lines), and
    /// no other: for every band of 1, 7 and 24 lines of frames whose blocks hold lines as
    /// they are (up to 254) and in units of 2 to 8 lines (taller), with vertices past the frame
    /// and without a line among them; and the blocks make at least a third of the marks.
    #[test]
    fn a_band_marks_what_the_triangle_tests_would() {
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || crate::math::xorshift64(&mut seed);
        const VERTS: usize = 90;
        const TRIS: usize = 150;
        for height in [20u16, 254, 255, 300, 700, 1200] {
            let mut lines = [0u16; VERTS];
            let mut bits = [0u16; RowIndex::triangle_entries(TRIS)];
            let (culled, skip, blocks) = RowIndex::split(&mut bits, TRIS);
            let mut ix = RowIndex::new((&mut lines, culled, skip, blocks), height);
            // A strip down the frame: vertex i near line i * height / VERTS, a few past the
            // frame or needing clipping, and each triangle's corners neighbours.
            for i in 0..VERTS {
                let line = (i * height as usize / VERTS) as i32 + (next() % 9) as i32 - 4;
                let y = match next() % 100 {
                    0 => None,
                    1 => Some(-((next() % 5000) as i32)),
                    2 => Some((height as i32 + (next() % 100) as i32) << 8),
                    _ => Some(line << 8 | (next() % 256) as i32),
                };
                ix.set(i, y);
            }
            let triangles: [[u16; 3]; TRIS] = core::array::from_fn(|t| {
                core::array::from_fn(|_| ((t * 3 / 5 + (next() % 6) as usize) % VERTS) as u16)
            });
            ix.culled.fill(0);
            ix.fill_blocks(&triangles);
            for t in 0..TRIS {
                if next() % 5 == 0 {
                    ix.culled[t / 16] |= 1 << (t % 16);
                }
            }
            let unknown = ix.unknown();
            // The triangles culled before the first band (the marks add those they have passed
            // below, but the expected marks are worked out from these).
            let was_culled: [u16; TRIS.div_ceil(16)] = core::array::from_fn(|w| ix.culled[w]);
            let (mut by_block, mut marked) = (0, 0);
            for first in 0..height {
                for n in [1u16, 7, 24] {
                    let end = first.saturating_add(n).min(height);
                    let banded = first != 0 || end != height;
                    // A band at the top is a frame's first (whose index is filled again,
                    // with no triangle culled yet); the others follow it down the frame.
                    if first == 0 {
                        ix.culled.copy_from_slice(&was_culled);
                    }
                    ix.mark_band(&triangles, first, end, banded);
                    for (t, tri) in triangles.iter().enumerate() {
                        let culled = was_culled[t / 16] & (1 << (t % 16)) != 0;
                        let r = map3(*tri, |i| ix.get(i as usize));
                        let known = r.iter().all(|&l| l != unknown);
                        let (lo, hi) = min_max3(r);
                        let want = culled || (banded && known && (hi <= first || lo >= end));
                        let got = ix.skip[t / 16] & (1 << (t % 16)) != 0;
                        assert_eq!(got, want, "{height} lines, band {first}..{end}, {t}: {r:?}");
                        marked += want as u32;
                    }
                    by_block += (0..TRIS.div_ceil(BLOCK))
                        .filter(|&b| banded && ix.block_outside(b, first, end))
                        .map(|b| (TRIS - BLOCK * b).min(BLOCK))
                        .sum::<usize>();
                }
            }
            // The triangles above the last band joined the culled ones: every one whose lines
            // are known and above its first line.
            let last = height - 1;
            for (t, tri) in triangles.iter().enumerate() {
                let r = map3(*tri, |i| ix.get(i as usize));
                let passed = r.iter().all(|&l| l != unknown) && min_max3(r).1 <= last;
                let culled = ix.culled[t / 16] & (1 << (t % 16)) != 0;
                let was = was_culled[t / 16] & (1 << (t % 16)) != 0;
                assert_eq!(culled, was || passed, "{height} lines, {t}: {r:?}");
            }
            // (Measured: 37 % to 74 % of the marks, by height.)
            assert!(
                3 * by_block > marked as usize,
                "{height} lines: {by_block} of {marked} marks by blocks"
            );
        }
    }
}
