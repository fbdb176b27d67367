//! Per-object constants and the per-vertex stage: object space to view space, vertex normals
//! to view space by the inverse transpose, projection to the sub-pixel screen grid.

use crate::fixed_point::{Point, UnitVec, SCREEN_LIMIT, SUBPIXEL_BITS};
use crate::frame::{Frame, Proj};
use crate::math::{dot60, map3, mat_mul, mul_wide, normalize, normalize64, raw, Mat3, Raw3};
use crate::scene::Transform;

/// A vertex in view space, Q.16 per component (can exceed `i32` far from the eye).
pub(crate) type ViewPos = [i64; 3];

/// A projected vertex: screen position in 1/256 px (y down) and depth in Q16.16 of the
/// depth buffer's `u16` scale (0 nearest).
#[derive(Clone, Copy, Debug)]
pub(crate) struct ScreenPos {
    pub x: i64,
    pub y: i64,
    pub depth: i64,
}

/// One mesh vertex as a draw uses it, worked out once per draw: its view-space position,
/// its unit view-space normal, whether it is inside every clip plane and, if so, its screen
/// position and depth. 48 bytes.
///
/// A draw reads each vertex from a caller-provided cache of these
/// ([`crate::Canvas::with_vertex_cache`]), one per mesh position, so a vertex shared by six
/// triangles is transformed, normalised and projected once instead of six times. Without a
/// cache the draw works each triangle's three corners out afresh (same pictures, no RAM).
///
/// 48 bytes on both a 32-bit target and a 64-bit host (56 until the outcode moved into the
/// screen `y`'s spare bits: a byte that padded the vertex to the next 8). What the cache costs
/// and saves (`firmware/bench.sh`): 1718 instructions a vertex on Cortex-M0 (577 on
/// Cortex-M4F) to fill it, against 1626 (774) per triangle culled off screen without it (its
/// corners transformed but where the triangles just before share them) and 90 (76) with it;
/// it keeps the 240 x 240 sphere frame drawn in 24-line bands at 1.146 times the whole
/// frame's instructions on Cortex-M0 (see [`crate::Bands`]).
///
/// ```
/// use phong::prelude::*;
/// # fn main() -> Result<(), Box<dyn core::error::Error>> {
/// # static C5: Compensation = Compensation::new(Gamma::lit("2.2"), 31);
/// # static C6: Compensation = Compensation::new(Gamma::lit("2.2"), 63);
/// # static METAL: Material = Material::polished_metal();
/// # let (one, z) = (ObjCoord::ONE, ObjCoord::ZERO);
/// # let positions = [[z, one, z], [-one, -one, z], [one, -one, z]];
/// # let normals = [[Unit::ZERO, Unit::ZERO, Unit::ONE]; 3];
/// # let mesh = Mesh { positions: &positions, normals: &normals, triangles: &[[0, 1, 2]] };
/// # let object = Object { mesh, transform: phong::Transform::IDENTITY, material: &METAL, two_sided: false };
/// # let lights = [Light::default()];
/// # let frame = Frame::new(&FrameSettings {
/// #     width: 32,
/// #     height: 32,
/// #     camera: Camera {
/// #         eye: [Coord::ZERO, Coord::ZERO, Coord::from_num(10)],
/// #         target: [Coord::ZERO; 3],
/// #         up: [Coord::ZERO, Coord::ONE, Coord::ZERO],
/// #         projection: Projection::Orthographic { view_height: Coord::from_num(3) },
/// #     },
/// #     lights: &lights,
/// #     ambient: Ratio::lit("0.1"),
/// #     depth_range: [Coord::from_num(8), Coord::from_num(12)],
/// # })?;
/// let mut cache = [ViewVertex::EMPTY; 3]; // one per position of the largest mesh
/// assert_eq!(core::mem::size_of_val(&cache), 3 * 48);
/// let mut pixels = [0u8; Framebuffer::<Rgb565Be>::bytes(32, 32)];
/// let target = Framebuffer::<Rgb565Be>::new(&mut pixels, 32, 32)?;
/// let mut canvas =
///     Canvas::new(target, Compensations::rgb565(&C5, &C6), None)?.with_vertex_cache(&mut cache);
/// canvas.draw::<Fast>(&frame, &object, Shading::Phong)?;
/// assert_eq!(canvas.stats.vertices, 3); // each position once
/// # Ok(())
/// # }
/// ```
#[derive(Clone, Copy, Debug, Default)]
pub struct ViewVertex {
    pub(crate) pos: ViewPos,
    pub(crate) normal: Raw3,
    /// Screen position in 1/256 px and depth (valid unless the outcode has [`OUT_CLIP`]):
    /// inside the guard band both coordinates are below 2^24 and the depth below 2^32.
    pub(crate) x: i32,
    /// The screen `y` ([`Self::y`]) times 2^OUT_BITS plus the outcode ([`Self::out`]):
    /// `|y| < 2^24`, so the product is far inside an `i32`. (As a byte of its own the
    /// outcode padded the vertex from 49 to 56 bytes: a seventh more vertex cache, and 40
    /// bytes of every draw's recent vertices.)
    y_out: i32,
    pub(crate) depth: u32,
}

/// Bits of [`ViewVertex`]'s outcode: [`OUT_CLIP`] and [`OUT_FRAME`]'s.
const OUT_BITS: u32 = 5;

/// How many recently transformed vertices a draw without a vertex cache keeps
/// ([`RecentVertices`]).
pub(crate) const RECENT: usize = 5;

/// The last few vertices a draw without a vertex cache transformed (and their normals, once
/// a triangle that drew needed them), so that the corners a triangle shares with the
/// triangles just before it are not transformed again. A grid or lat-long mesh in strip
/// order (each quad's two triangles, quad after quad along a row) needs two new vertices a
/// quad once five are kept, not six: `torus240`'s 6 912 corners are 2 329 transforms in one
/// band, the sphere's 672 are 256. A mesh in no such order only pays the few compares.
/// `RECENT` of them are 300 bytes of stack, in place of the three corners a triangle made.
pub(crate) struct RecentVertices {
    /// The mesh index each slot holds; `u32::MAX` for none.
    index: [u32; RECENT],
    /// The slot's normal is made (its triangle drew).
    has_normal: [bool; RECENT],
    v: [ViewVertex; RECENT],
    /// The next slot to take (round robin, skipping the current triangle's).
    next: usize,
}

impl RecentVertices {
    pub const EMPTY: RecentVertices = RecentVertices {
        index: [u32::MAX; RECENT],
        has_normal: [false; RECENT],
        v: [ViewVertex::EMPTY; RECENT],
        next: 0,
    };

    /// All zeros, for a [`crate::Scratch`]'s `const` (so that a `static` one is in `.bss`,
    /// not an initialiser in flash): not a state to read, as `EMPTY` is; every draw sets
    /// its recent vertices to `EMPTY` before it uses them.
    pub const UNSET: RecentVertices = RecentVertices {
        index: [0; RECENT],
        has_normal: [false; RECENT],
        v: [ViewVertex::ZERO; RECENT],
        next: 0,
    };

    /// The slots holding the corners `tri`, making (with `make`) the vertices not held, and
    /// how many were made. The three slots are distinct unless `tri` repeats an index; no
    /// corner's slot is taken for another corner of the same triangle (at most two are held
    /// while one is made, of `RECENT >= 4`). Out of line: inlined, it took registers from
    /// the front end's loop where a vertex cache is read instead (the culled triangle's
    /// test, 8 instructions more on Cortex-M4F). The slots as bytes (below `RECENT`): the
    /// front end keeps them, and passes them on, with its triangle.
    #[inline(never)]
    pub fn corners(
        &mut self,
        tri: [u16; 3],
        mut make: impl FnMut(usize, &mut ViewVertex),
    ) -> ([u8; 3], u32) {
        const NONE: usize = usize::MAX;
        let find = |index: &[u32; RECENT], i: u16| index.iter().position(|&x| x == i as u32);
        let mut slot = map3(tri, |i| find(&self.index, i).unwrap_or(NONE));
        let mut made = 0;
        for c in 0..3 {
            if slot[c] != NONE {
                continue;
            }
            // An index repeated in the triangle was made for an earlier corner.
            if let Some(s) = find(&self.index, tri[c]) {
                slot[c] = s;
                continue;
            }
            let mut s = self.next;
            while slot.contains(&s) {
                s = (s + 1) % RECENT;
            }
            self.next = (s + 1) % RECENT;
            make(tri[c] as usize, &mut self.v[s]);
            self.index[s] = tri[c] as u32;
            self.has_normal[s] = false;
            slot[c] = s;
            made += 1;
        }
        (map3(slot, |s| s as u8), made)
    }

    /// The vertex in slot `s` (of [`Self::corners`], so below `RECENT`; another is read as
    /// slot 0, with no bounds check: a `% RECENT` here was a library division on ARMv6-M).
    #[inline]
    pub fn get(&self, s: u8) -> &ViewVertex {
        self.v.get(s as usize).unwrap_or(&self.v[0])
    }

    /// The normal of mesh vertex `i` (a corner of the triangle [`Self::corners`] was last
    /// given, so held), made by `make` the first time it is asked for. (Looked up again by
    /// index rather than by the slot `corners` gave: only a triangle that draws asks, and a
    /// culled one then carries no slots.)
    #[inline]
    pub fn normal(&mut self, i: u16, make: impl FnOnce() -> Raw3) -> Raw3 {
        let Some(s) = self.index.iter().position(|&x| x == i as u32) else {
            return make();
        };
        if !self.has_normal[s] {
            self.v[s].normal = make();
            self.has_normal[s] = true;
        }
        self.v[s].normal
    }
}

/// Outcode bit: outside a clip plane (the guard band or the near plane), so the screen
/// position is not known before clipping (and is left at 0).
pub(crate) const OUT_CLIP: u8 = 1 << 4;
/// Outcode bits of a projected vertex: left of the frame, right of it (at or past its right
/// edge), above it, below it. A triangle whose three corners share one of them has no pixel
/// centre in the frame: the AND of three outcodes is the whole off-frame test.
pub(crate) const OUT_FRAME: u8 = 0b1111;

/// The [`OUT_FRAME`] bits of a screen position (1/256 px) in a `w` x `h` frame.
#[inline]
fn frame_outcode(x: i64, y: i64, w: i32, h: i32) -> u8 {
    ((x < 0) as u8)
        | (((x >= (w as i64) << 8) as u8) << 1)
        | (((y < 0) as u8) << 2)
        | (((y >= (h as i64) << 8) as u8) << 3)
}

impl ViewVertex {
    /// An unused entry, for initialising a cache (`[ViewVertex::EMPTY; N]` in a `static`).
    pub const EMPTY: ViewVertex = ViewVertex {
        pos: [0; 3],
        normal: [0; 3],
        x: 0,
        y_out: OUT_CLIP as i32,
        depth: 0,
    };

    /// All zeros (outcode 0): a slot to be written before it is read, in a
    /// [`crate::Scratch`]'s `const` (so that a `static` one is in `.bss`).
    pub(crate) const ZERO: ViewVertex = ViewVertex {
        pos: [0; 3],
        normal: [0; 3],
        x: 0,
        y_out: 0,
        depth: 0,
    };

    /// The screen `y` in 1/256 px (valid unless [`Self::out`] has [`OUT_CLIP`]).
    #[inline(always)]
    pub(crate) fn y(&self) -> i32 {
        self.y_out >> OUT_BITS
    }

    /// A clipped polygon's corner (`crate::raster::clip::ClipScratch::next_piece`): view
    /// position `pos`, screen position `x`, `y` (1/256 px, inside the guard band) and depth
    /// code `depth`; no outcode, no normal (a piece's are weighed from the source's).
    pub(crate) fn on_screen(pos: ViewPos, x: i32, y: i32, depth: u32) -> ViewVertex {
        ViewVertex {
            pos,
            normal: [0; 3],
            x,
            y_out: y << OUT_BITS,
            depth,
        }
    }

    /// Where the vertex lies: [`OUT_CLIP`], or any of [`OUT_FRAME`]'s bits.
    #[inline(always)]
    pub(crate) fn out(&self) -> u8 {
        (self.y_out & ((1 << OUT_BITS) - 1)) as u8
    }

    /// Position `p` for this draw (its normal is the caller's: [`ObjectConsts::normal`]), by a
    /// front end built for perspective frames or not (`persp`, see [`Perspective`]), made in
    /// place: the recent vertices make theirs in their slots, the cache in its entries
    /// (returned, a vertex took a 56-byte temporary under the transform's calls, the deepest
    /// of a draw without a vertex cache; with the normal made here too, this frame was under
    /// the normal's, the deepest of a draw with one).
    pub(crate) fn set(
        &mut self,
        persp: Perspective,
        frame: &Frame,
        consts: &ObjectConsts,
        p: &Point,
    ) {
        self.pos = consts.position(p);
        let s = inside_and_project(persp, frame, &self.pos);
        let out = s.as_ref().map_or(OUT_CLIP, |s| {
            frame_outcode(s.x, s.y, frame.width, frame.height)
        });
        let s = s.unwrap_or(ScreenPos {
            x: 0,
            y: 0,
            depth: 0,
        });
        // Inside the guard band (`inside_and_project`), |y| < 2^24: the shift cannot
        // overflow.
        debug_assert!(s.y.unsigned_abs() < 1 << 24);
        let y_out = ((s.y as i32) << OUT_BITS) | out as i32;
        (self.x, self.y_out, self.depth) = (s.x as i32, y_out, s.depth as u32);
    }
}

/// An object's constants for this frame.
pub(crate) struct ObjectConsts {
    /// View rotation times object rotation, Q2.30.
    a: Mat3,
    /// Per-axis scale, Q16.16 bits.
    scale: [i64; 3],
    /// `view * (translate - eye)`, Q.16.
    b: [i64; 3],
    /// The inverse transpose of the linear part, up to a positive factor, Q2.30.
    nm: Mat3,
    /// The linear part mirrors (negative determinant).
    mirrored: bool,
}

/// `a c / cmax` truncated toward zero (as the `i128` expression), for `|c| <= cmax`, `cmax`
/// in `1..2^63` and `|a| < 2^31` (a rotation entry, about 2^30 at most): an entry of the
/// normals' matrix, whose magnitude is at most `|a|`. The quotient has at most 31 bits, so it is worked out bit by
/// bit in `u64` words: `|a c| < cmax 2^31`, so its top bits, `|a c| >> 31`, are below
/// `cmax`, and each step keeps the remainder below `2 cmax < 2^64`. Once a frame and entry
/// (31 steps, nine entries): the 128-bit product and division it replaces were about 850
/// bytes of flash on Cortex-M0, inlined nine times into the draw's caller.
#[inline(never)]
fn scaled_cofactor(a: i32, c: i64, cmax: u64) -> i32 {
    let (ua, uc) = (a.unsigned_abs() as u64, c.unsigned_abs());
    debug_assert!(ua < 1 << 31 && uc <= cmax && (1..1 << 63).contains(&cmax));
    // |a c| = hi 2^32 + lo, from two 32 x 32-bit products (ua < 2^31, uc < 2^64).
    let p0 = ua * (uc & 0xFFFF_FFFF);
    let p1 = ua * (uc >> 32);
    let (hi, lo) = (p1 + (p0 >> 32), p0 as u32);
    // The remainder starts as `|a c| >> 31`; the quotient's 31 bits follow from the low 31
    // bits of `lo`, top first.
    let mut rem = (hi << 1) | (lo >> 31) as u64;
    let mut q = 0u32;
    for k in (0..31).rev() {
        rem = (rem << 1) | ((lo >> k) & 1) as u64;
        q <<= 1;
        if rem >= cmax {
            rem -= cmax;
            q |= 1;
        }
    }
    // q <= |a| < 2^31: an `i32` either way.
    if (a < 0) != (c < 0) {
        -(q as i32)
    } else {
        q as i32
    }
}

impl ObjectConsts {
    pub fn new(frame: &Frame, t: &Transform) -> ObjectConsts {
        let a = mat_mul(&frame.view, &t.rotation());
        let scale = t.scale.map(|s| s.to_bits() as i64);
        let d: [i128; 3] =
            core::array::from_fn(|i| t.translate[i].to_bits() as i128 - frame.eye[i] as i128);
        let b = core::array::from_fn(|i| {
            let s: i128 = (0..3).map(|j| frame.view[i][j] as i128 * d[j]).sum();
            (s >> 30) as i64
        });
        // (A diag(s))^-T = A diag(1/s) = A diag(sy sz, sx sz, sx sy) / det: the cofactors,
        // with the sign of the determinant, scaled so the largest is 1.0 (direction is all
        // that matters: the result is renormalised).
        let cof = [
            scale[1] * scale[2],
            scale[0] * scale[2],
            scale[0] * scale[1],
        ];
        let det_negative = (scale[0] < 0) ^ (scale[1] < 0) ^ (scale[2] < 0);
        let cmax = cof
            .iter()
            .map(|c| c.unsigned_abs())
            .max()
            .unwrap_or(1)
            .max(1) as i128;
        let nm = core::array::from_fn(|i| {
            core::array::from_fn(|j| {
                let v = scaled_cofactor(a[i][j], cof[j], cmax as u64);
                if det_negative {
                    -v
                } else {
                    v
                }
            })
        });
        ObjectConsts {
            a,
            scale,
            b,
            nm,
            mirrored: det_negative,
        }
    }

    /// Object space to view space. Scaled coordinates saturate at +-32768 units (the range
    /// of [`crate::fixed_point::Coord`]), so the rotation's sum stays inside an `i64`.
    #[inline]
    pub fn position(&self, p: &Point) -> ViewPos {
        let q: [i32; 3] = map3([0, 1, 2], |j| {
            // Q16.16 scale (an `i32`'s bits) times Q8.24 position: below 2^62, back to Q.16.
            // (As 32-bit pieces: an `i64` product is a call to `__aeabi_lmul` on ARMv6-M.)
            let s = crate::math::mul_i32(self.scale[j] as i32, p[j].to_bits()) >> 24;
            crate::math::sat_i32(s)
        });
        map3([0, 1, 2], |i| {
            // A unit row times components below 2^31 (see `dot60`).
            let s = dot60(&self.a[i], &q);
            (s >> 30) + self.b[i]
        })
    }

    /// An object-space vertex normal to a unit view-space normal (zero stays zero).
    #[inline]
    pub fn normal(&self, n: &UnitVec) -> Raw3 {
        let n = raw(n);
        // |nm_ij| <= 1 and |n_j| < 2: each sum is below 3 * 2^61 (see `dot60`).
        raw(&normalize64(map3(self.nm, |row| dot60(&row, &n))))
    }
}

impl ObjectConsts {
    /// The unit view-space normal of the triangle `p` (object space), counter-clockwise
    /// front. The object-space cross product is exact; moved by the inverse transpose it is
    /// `cross(M e1, M e2) / (det M)`, so a mirroring transform turns it around.
    pub fn face_normal(&self, p: [&Point; 3]) -> Raw3 {
        let e = |k: usize| -> [i64; 3] {
            core::array::from_fn(|i| p[k][i].to_bits() as i64 - p[0][i].to_bits() as i64)
        };
        // Differences below 2^32; shift both so `cross` gets components below 2^31.
        let (e1, e2) = (e(1).map(|c| c >> 1), e(2).map(|c| c >> 1));
        let n = raw(&normalize(crate::math::cross(e1, e2)));
        let w = self.normal(&crate::math::unit(n));
        if self.mirrored {
            w.map(|c| -c)
        } else {
            w
        }
    }
}

/// Margin kept inside [`SCREEN_LIMIT`] for the image-centre offset and rounding.
const GUARD_PX: i64 = SCREEN_LIMIT as i64 - 4096 - 64;
/// The guard band in 1/256 px.
const GUARD: i128 = (GUARD_PX << SUBPIXEL_BITS) as i128;

/// A clip plane `a x + b y + c z + e >= 0` in view space (Q.16 coordinates).
pub(crate) type Plane = [i128; 4];

/// How many planes a view-space polygon is clipped to ([`clip_plane`]): for perspective the
/// near plane first, then the guard band's four sides, beyond which projected coordinates
/// would leave the range the rasterizer's integer set-up is proven for.
pub(crate) fn clip_planes(frame: &Frame) -> usize {
    match frame.proj {
        Proj::Ortho { .. } => 4,
        Proj::Persp { .. } => 5,
    }
}

/// Clip plane `i` of [`clip_planes`] (made one at a time, so that the clipper holds one
/// 64-byte plane on its stack, not all five).
pub(crate) fn clip_plane(frame: &Frame, i: usize) -> Plane {
    match frame.proj {
        Proj::Ortho { k } => {
            let k = k as i128;
            let e = GUARD << 40;
            match i {
                0 => [-k, 0, 0, e],
                1 => [k, 0, 0, e],
                2 => [0, -k, 0, e],
                _ => [0, k, 0, e],
            }
        }
        Proj::Persp { f, near } => {
            let f = f as i128;
            let c = -(GUARD << 24);
            match i {
                0 => [0, 0, -1, -(near as i128)],
                1 => [-f, 0, c, 0],
                2 => [f, 0, c, 0],
                3 => [0, -f, c, 0],
                _ => [0, f, c, 0],
            }
        }
    }
}

/// [`project`] of `p` when `p` is inside every plane of [`clip_plane`], else `None`. The
/// inside test is `plane_side >= 0` for each plane, with the products the planes share
/// formed once (2 or 3 products instead of 12 or 15), and for the orthographic camera they
/// are the projection's own. Nearly every vertex passes it and its triangles skip the
/// clipper.
#[inline]
fn inside_and_project(persp: Perspective, frame: &Frame, p: &ViewPos) -> Option<ScreenPos> {
    match frame.proj {
        Proj::Ortho { k } => {
            // (ARMv6-M only: with `smull`, the 128-bit product is as cheap.)
            let words = || Some((OrthoWords::new(p[0], k)?, OrthoWords::new(p[1], k)?));
            if let Some((wx, wy)) = crate::math::THUMB1.then(words).flatten() {
                if wx.beyond_guard() || wy.beyond_guard() {
                    return None;
                }
                return Some(project_ortho(frame, p, wx.offset(), wy.offset()));
            }
            let e = GUARD << 40;
            let (kx, ky) = (mul_wide(p[0], k), mul_wide(p[1], k));
            if kx.abs() > e || ky.abs() > e {
                return None;
            }
            Some(project_ortho(
                frame,
                p,
                (kx >> 40) as i64,
                (ky >> 40) as i64,
            ))
        }
        Proj::Persp { f, near } => {
            let dist = -(p[2] as i128);
            if dist - (near as i128) < 0 {
                return None;
            }
            let g = (GUARD << 24) * dist;
            let (fx, fy) = (mul_wide(f, p[0]), mul_wide(f, p[1]));
            (fx.abs() <= g && fy.abs() <= g).then(|| project(persp, frame, p))
        }
    }
}

/// `plane . (p, 1)`.
#[inline(never)]
pub(crate) fn plane_side(pl: &Plane, p: &ViewPos) -> i128 {
    pl[0] * p[0] as i128 + pl[1] * p[1] as i128 + pl[2] * p[2] as i128 + pl[3]
}

/// `n / d` truncated toward zero, as `i128` division does, in 64 bits when both fit: the
/// same quotient, at a fraction of the cost on Cortex-M (a 128-bit division is a long
/// library call there; nearly every vertex of a real scene takes the 64-bit path).
#[inline]
fn div_trunc(n: i128, d: i128) -> i128 {
    match (i64::try_from(n), i64::try_from(d)) {
        (Ok(n), Ok(d)) if d != 0 && !(n == i64::MIN && d == -1) => (n / d) as i128,
        _ => div_wide(n, d),
    }
}

/// [`div_trunc`]'s 128-bit division, out of line: inlined into the perspective projection
/// (three of them), its registers made that frame 472 bytes on Cortex-M0, under every
/// perspective vertex and a clipped polygon's corners.
#[cold]
#[inline(never)]
fn div_wide(n: i128, d: i128) -> i128 {
    n / d
}

/// The orthographic depth scale, `DEPTH_MAX = 65535 * 2^16` (Q16.16 of the last code).
const DEPTH_MAX: i128 = 65535 << 16;

/// The multiplier and shift that divide by `range` (`1..=2^32`): for every `n < 2^62`,
/// `n / range = (n * m) >> s`, exactly (floor). With `l` the bit length of `range`,
/// `m = floor(2^(62 + l) / range) + 1` satisfies Granlund and Montgomery's condition
/// `2^(62 + l) < m range <= 2^(62 + l) + 2^l`. A vertex's depth numerator is below
/// `range * 2^32`, so this serves ranges below 2^30; `None` beyond (the division then).
/// Once per frame: a 64-bit software division per vertex was a fifth of a vertex's cost on
/// Cortex-M0.
pub(crate) fn depth_multiplier(range: i64) -> Option<(u64, u32)> {
    if !(1..1 << 30).contains(&range) {
        return None;
    }
    let (q, bits) = crate::raster::plane::reciprocal(range as u64);
    Some((q + 1, 62 + bits))
}

/// `trunc(dist * DEPTH_MAX / range)` clamped to `[0, DEPTH_MAX]`: outside `(0, range)` the
/// clamp decides alone; inside, by the frame's multiplier when it has one.
/// In `i64` words: `range` is below 2^32 (see [`project_ortho`]), so every value formed here
/// fits one. (In `i128`, the operands and their tests took the vertex transform's deepest
/// frame 128 bytes on Cortex-M0.)
#[inline]
fn depth_fraction(dist: i64, range: i64, recip: Option<(u64, u32)>) -> i64 {
    const MAX: i64 = DEPTH_MAX as i64;
    if dist <= 0 {
        return 0;
    }
    if dist >= range {
        return MAX;
    }
    match recip {
        // dist < range < 2^30: the numerator is below 2^62.
        // `(dist DEPTH_MAX) m >> s` with `s` at least 62 (`depth_multiplier`): the
        // numerator's top words by `depth_top` from one 32 x 64-bit product, then shifted by
        // `s - 62`. (The numerator and its 64 x 64-bit product were five 32 x 32-bit
        // products; on ARMv6-M each is four `muls`.)
        Some((m, s)) => {
            let top = depth_top(crate::math::mul_u32_u64(dist as u32, m));
            crate::math::shr64u(top, s - 62) as i64
        }
        // A range of 2^30 or more (the frame's `Coord` bits: below 2^32). Then dist < range <
        // 2^32 and DEPTH_MAX < 2^32, so the numerator fits a `u64`, and for positive operands
        // the floor is the truncated quotient: exact, with no 128-bit division (which,
        // inlined here, was about 1.4 KB of flash on Cortex-M0).
        None => {
            debug_assert!(dist < range && range < 1 << 32);
            ((dist as u64 * DEPTH_MAX as u64) / range as u64) as i64
        }
    }
}

/// `floor(P DEPTH_MAX / 2^62)` for `P = dist m` (below 2^94: a depth below 2^30 times a
/// multiplier below 2^64), exactly. With DEPTH_MAX = 2^32 - 2^16 it is `floor(P / 2^30 - P /
/// 2^46)`, and with `P = 2^30 A + r` (`r` below 2^30) and `A = 2^16 B + a`, that is `A - B`,
/// less one where `r / 2^30` is below the fraction `(2^30 a + r) / 2^46` of `P / 2^46`: word
/// shifts and one compare. (`P 2^32 - P 2^16` as written, LLVM makes a 128-bit product by a
/// constant, for which ARMv6-M calls the library.)
#[inline(always)]
fn depth_top(p: u128) -> u64 {
    const { assert!(DEPTH_MAX == (1 << 32) - (1 << 16)) };
    debug_assert!(p < 1 << 94);
    let (a_all, r) = ((p >> 30) as u64, p as u64 & ((1 << 30) - 1));
    let (b, a) = (a_all >> 16, a_all & 0xFFFF);
    a_all - b - ((r << 16) < (a << 30) + r) as u64
}

/// A view coordinate `p` times the orthographic scale `k` (at most 2^60), in the words
/// `p k = 2^32 x + rest` (`rest` in `0..2^32`), for `p` within an `i32` (view coordinates
/// within +-32 768 units: nearly every vertex; the others take [`mul_wide`]). With `k = 2^32 kh + kl`, `p k = 2^32 (p kh) + p kl`
/// and `p kl` splits into its own words; each product fits an `i64` (`|p kl| < 2^63`), so no
/// 128-bit word is formed: on Cortex-M0 about 130 instructions a vertex fewer than
/// [`mul_wide`] with the `i128` test and shift.
#[derive(Clone, Copy)]
struct OrthoWords {
    x: i64,
    rest: u32,
}

impl OrthoWords {
    #[inline(always)]
    fn new(p: i64, k: i64) -> Option<OrthoWords> {
        use crate::math::{mul_i32, mul_i32_u32};
        let p = i32::try_from(p).ok()?;
        debug_assert!((0..=1 << 60).contains(&k));
        let b = mul_i32_u32(p, k as u32);
        Some(OrthoWords {
            x: mul_i32(p, (k >> 32) as i32) + (b >> 32),
            rest: b as u32,
        })
    }

    /// `|p k| > GUARD 2^40`: past the guard band (as `mul_wide(p, k).abs() > GUARD << 40`).
    #[inline(always)]
    fn beyond_guard(self) -> bool {
        // Above: 2^32 x + rest > 2^40 GUARD. Below: 2^32 x + rest < -2^40 GUARD, where
        // `rest` < 2^32 cannot lift an `x` below `-2^8 GUARD` to it, nor lower one at it.
        const G8: i64 = (GUARD as i64) << 8;
        self.x > G8 || (self.x == G8 && self.rest != 0) || self.x < -G8
    }

    /// `floor(p k / 2^40)`, the screen offset in 1/256 px: `rest` < 2^32 cannot carry into
    /// a multiple of 2^40, so it is `x >> 8`.
    #[inline(always)]
    fn offset(self) -> i64 {
        self.x >> 8
    }
}

/// [`project`] for the orthographic camera, given `floor(p[0] k / 2^40)` and
/// `floor(p[1] k / 2^40)`, the offsets from the image centre in 1/256 px.
#[inline]
fn project_ortho(frame: &Frame, p: &ViewPos, ox: i64, oy: i64) -> ScreenPos {
    let cx = (frame.width as i64) << (SUBPIXEL_BITS - 1);
    let cy = (frame.height as i64) << (SUBPIXEL_BITS - 1);
    // The frame's depth range in Coord bits (`i32`s, `near < far`): in `1..2^32`.
    let range = frame.depth_far - frame.depth_near;
    // Nearer is larger z; depth grows with the distance -z along the view axis. Saturated,
    // the distance still falls on the right side of 0 and of `range`, which is all the
    // clamp reads where the exact one would not fit an `i64`.
    let dist = p[2].saturating_neg().saturating_sub(frame.depth_near);
    let recip = Some(frame.depth_recip).filter(|r| r.0 != 0);
    ScreenPos {
        x: cx + ox,
        y: cy - oy,
        depth: depth_fraction(dist, range, recip),
    }
}

/// The perspective projection of a draw's front end: [`project_perspective`] for a draw
/// that builds perspective frames (`Built::perspective`), `None` for one that does not, so
/// that an application whose draws all pass `None` does not link the projection's 128-bit
/// divisions (4.5 KB on Cortex-M0). (A pointer, not a const parameter of the front end: a
/// generic front end was inlined differently, 80 bytes more stack and 0.3 % more
/// instructions a torus frame on Cortex-M0; the pointer is called once a perspective vertex.)
pub(crate) type Perspective = Option<fn(&Frame, &ViewPos) -> ScreenPos>;

/// Projects a view-space point that is inside every clip plane, a perspective frame's
/// through `persp`. A draw that passes `None` refuses perspective frames before it starts,
/// so that arm is never reached with `None`; were it, the point would go to the frame's
/// centre and its triangle would be degenerate.
pub(crate) fn project(persp: Perspective, frame: &Frame, p: &ViewPos) -> ScreenPos {
    match frame.proj {
        Proj::Ortho { k } => project_ortho_wide(frame, p, k),
        Proj::Persp { .. } => match persp {
            Some(project) => project(frame, p),
            None => project_ortho(frame, p, 0, 0),
        },
    }
}

/// [`project`]'s orthographic arm. Out of line: its two 128-bit products made `project`'s
/// frame 80 bytes on Cortex-M0, under every perspective vertex's divisions (the deepest path
/// of a draw clipped to the near plane). (An unclipped orthographic vertex is projected by
/// `inside_and_project` directly.)
#[inline(never)]
pub(crate) fn project_ortho_wide(frame: &Frame, p: &ViewPos, k: i64) -> ScreenPos {
    let (kx, ky) = (mul_wide(p[0], k), mul_wide(p[1], k));
    project_ortho(frame, p, (kx >> 40) as i64, (ky >> 40) as i64)
}

/// [`project`] for a perspective frame.
pub(crate) fn project_perspective(frame: &Frame, p: &ViewPos) -> ScreenPos {
    let cx = (frame.width as i64) << (SUBPIXEL_BITS - 1);
    let cy = (frame.height as i64) << (SUBPIXEL_BITS - 1);
    let Proj::Persp { f, near } = frame.proj else {
        return project(None, frame, p);
    };
    let dist = (-(p[2] as i128)).max(1);
    let ox = div_trunc(mul_wide(p[0], f), dist) >> 24;
    let oy = div_trunc(mul_wide(p[1], f), dist) >> 24;
    // 1/z, mapped so the near plane is 0 and infinity 65535.
    let depth = DEPTH_MAX - div_trunc(DEPTH_MAX * near as i128, dist);
    ScreenPos {
        x: cx + ox as i64,
        y: cy - oy as i64,
        depth: depth.clamp(0, DEPTH_MAX) as i64,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `scaled_cofactor` is the `i128` expression it replaces, at the edges of its domain
    /// (`|a|` at 0, 1 and 2^30, `|c|` at 0, 1 and `cmax`, `cmax` at 1, 2^31 and 2^63 - 1) and
    /// for 200 000 seeded random entries of every size.
    #[test]
    fn scaled_cofactor_is_the_wide_quotient() {
        let check = |a: i32, c: i64, cmax: u64| {
            let want = (a as i128 * c as i128) / cmax as i128;
            assert_eq!(scaled_cofactor(a, c, cmax) as i128, want, "{a} {c} {cmax}");
        };
        let maxes = [1u64, 2, 3, 1 << 31, (1 << 62) + 12345, (1 << 63) - 1];
        for &cmax in &maxes {
            let cs = [0, 1, cmax as i64 / 2, cmax as i64 - 1, cmax as i64];
            for &c in &cs {
                for a in [0, 1, 12345, 1 << 30, i32::MAX] {
                    for (sa, sc) in [(1, 1), (-1, 1), (1, -1), (-1, -1)] {
                        check(sa * a, sc * c, cmax);
                    }
                }
            }
        }
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed
        };
        for _ in 0..200_000 {
            let cmax = (next() >> (next() % 63)).clamp(1, (1 << 63) - 1);
            let c = (next() % (cmax + 1)) as i64 * if next() & 1 == 0 { 1 } else { -1 };
            let a = (next() % (1 << 31)) as i32 * if next() & 1 == 0 { 1 } else { -1 };
            check(a, c, cmax);
        }
    }

    /// The orthographic projection's words give exactly the 128-bit product's guard test
    /// and offset: at the guard band's edges (the product at, one below and one past
    /// `+-GUARD 2^40`), and for random coordinates and scales over their whole ranges.
    #[test]
    fn ortho_words_are_the_wide_product() {
        let check = |p: i64, k: i64| {
            let wide = mul_wide(p, k);
            let Some(w) = OrthoWords::new(p, k) else {
                assert!(i32::try_from(p).is_err(), "{p}");
                return;
            };
            assert_eq!(w.beyond_guard(), wide.abs() > GUARD << 40, "{p} {k}");
            assert_eq!(w.offset(), (wide >> 40) as i64, "{p} {k}");
        };
        let mut x = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || crate::math::xorshift64(&mut x);
        for _ in 0..200_000 {
            let (r, q) = (next(), next());
            let p = (r as i64) >> (r % 64);
            let k = ((q >> 4) >> (q % 61)) as i64;
            check(p, k);
            check(-p, k);
        }
        // Products at the guard band's edges: k a power of two, p around GUARD 2^40 / k.
        for e in 9..=60 {
            let k = 1i64 << e;
            let at = (GUARD << 40) / k as i128;
            for d in -2..=2 {
                let p = (at + d) as i64;
                check(p, k);
                check(-p, k);
            }
            check(i32::MAX as i64, k);
            check(i32::MIN as i64, k);
        }
        for k in [0, 1, (1 << 60) - 1, 1 << 60] {
            for p in [0, 1, -1, i32::MAX as i64, i32::MIN as i64] {
                check(p, k);
            }
        }
    }

    /// The orthographic depth's distance in saturating `i64` words clamps as the exact
    /// `i128` one does, for view depths and near planes at and past their extremes.
    #[test]
    fn saturated_distance_clamps_as_the_exact_one() {
        let zs = [
            i64::MIN,
            i64::MIN + 1,
            -(1 << 62),
            -(1 << 40),
            -1,
            0,
            1,
            1 << 40,
            i64::MAX,
        ];
        let nears = [i32::MIN as i64, -(1 << 20), 0, 1 << 20, i32::MAX as i64 - 1];
        for &near in &nears {
            for range in [1i64, 1 << 20, (1 << 30) - 1, 1 << 30, (1i64 << 32) - 1] {
                let recip = depth_multiplier(range);
                for &z in &zs {
                    let exact = -(z as i128) - near as i128;
                    let want = if exact <= 0 {
                        0
                    } else if exact >= range as i128 {
                        DEPTH_MAX
                    } else {
                        depth_fraction(exact as i64, range, recip) as i128
                    };
                    let dist = z.saturating_neg().saturating_sub(near);
                    assert_eq!(
                        depth_fraction(dist, range, recip) as i128,
                        want,
                        "z {z}, near {near}, range {range}"
                    );
                }
            }
        }
    }

    /// Without a multiplier (ranges of 2^30 up to the largest a frame can have, below 2^32)
    /// the depth is the 128-bit quotient it replaces, at the range's ends and at 20 000
    /// seeded depths.
    #[test]
    fn depth_without_multiplier_is_the_wide_quotient() {
        let mut x = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || crate::math::xorshift64(&mut x);
        let check = |range: i64, dist: i128| {
            assert_eq!(depth_multiplier(range), None, "{range}");
            let r = range as i128;
            let want = (dist * DEPTH_MAX / r).clamp(0, DEPTH_MAX);
            assert_eq!(
                depth_fraction(dist as i64, range, None) as i128,
                want,
                "range {range}, dist {dist}"
            );
        };
        for range in [
            1i64 << 30,
            (1 << 30) + 1,
            (1 << 31) - 1,
            1 << 31,
            (1 << 32) - 1,
        ] {
            let r = range as i128;
            for d in [-1, 0, 1, 2, r / 2, r - 2, r - 1, r, r + 1] {
                check(range, d);
            }
        }
        for _ in 0..20_000 {
            let range = (1i64 << 30) + (next() % (3 << 30)) as i64;
            check(range, (next() % range as u64) as i128);
        }
    }

    /// `depth_top` is the numerator's top words, `(P 2^32 - P 2^16) >> 62`, on products
    /// whose low words put the compare at each of its sides and at its edge, and on seeded
    /// ones over the whole domain.
    #[test]
    fn depth_top_is_the_numerator_shifted() {
        let check = |p: u128| {
            let want = ((p << 32) - (p << 16)) >> 62;
            assert_eq!(depth_top(p) as u128, want, "{p:#x}");
        };
        let mut x = 0x3c6e_f372_fe94_f82b_u64;
        let mut next = || crate::math::xorshift64(&mut x);
        for _ in 0..100_000 {
            let p = ((next() as u128) << 64 | next() as u128) >> (34 + next() % 90);
            check(p);
            // The compare's edge: r 2^16 against 2^30 a + r, for r = 2^14 a + e.
            let a_all = next();
            let a = (a_all & 0xFFFF) as u128;
            for e in [-1i128, 0, 1] {
                let r = ((a << 14) as i128 + e).clamp(0, (1 << 30) - 1) as u128;
                check(((a_all as u128) << 30 | r) & ((1 << 94) - 1));
            }
        }
        check(0);
        check((1 << 94) - 1);
    }

    /// The per-frame multiplier gives exactly the division's depth, for ranges at every bit
    /// length up to its limit (and at the limit's edge, where it must decline) and depths
    /// over the whole range, its ends included.
    #[test]
    fn depth_multiplier_is_the_division() {
        assert_eq!(depth_multiplier(1 << 30), None);
        assert_eq!(depth_multiplier(0), None);
        let mut x = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || crate::math::xorshift64(&mut x);
        let check = |range: i64, dist: i128| {
            let recip = depth_multiplier(range);
            assert!(recip.is_some(), "{range}");
            let r = range as i128;
            let want = div_trunc(dist * DEPTH_MAX, r).clamp(0, DEPTH_MAX);
            assert_eq!(
                depth_fraction(dist as i64, range, recip) as i128,
                want,
                "range {range}, dist {dist}"
            );
        };
        for b in 0..30 {
            for range in [1i64 << b, (1 << b) + 1, (2 << b) - 1] {
                let r = range as i128;
                for d in [-1, 0, 1, 2, r / 2, r - 2, r - 1, r, r + 1] {
                    check(range, d);
                }
                for _ in 0..200 {
                    check(range, (next() % range as u64) as i128);
                }
            }
        }
        for _ in 0..2000 {
            let range = (next() % (1 << 30)).max(1) as i64;
            for _ in 0..50 {
                check(range, (next() % range as u64) as i128);
            }
            check(range, range as i128 - 1);
        }
    }
}
