//! The plain loop's colours by cosine: a caller's table that turns the fast Phong loop's
//! diffuse cosine straight into the pixel's display colour.
//!
//! In the fast tier's plain loop (one light, a piece proven free of the specular term) a
//! pixel's colour is a function of one number: the diffuse cosine `ci` (Q.16, `0..=2^16`,
//! 0 where `N.L <= 0` or the normal has no length). Each channel's shade is
//! `ambient_c + di_c ci` (saturating `u32`, Q.30 plus the rounding half), and its display
//! code, through the compensation table, is a non-decreasing step function of it: so the
//! colour changes only at the cosines where some channel's code steps up, at most
//! 31 + 63 + 31 of them in Rgb565. The table holds those cosines ("breaks") and the colour
//! after each; a pixel finds its colour with one bucket read (`ci >> 8`) and, in the rare
//! bucket that holds a break, a compare or two. This replaces the three channels' products,
//! saturating adds, compensation searches and packing: the pixels are the same, bit for bit,
//! because each interval's colour is the loop's own formula evaluated at the interval's
//! first cosine, and no channel's code changes inside an interval (tested over every cosine
//! for every format, `colours_are_the_formula_at_every_cosine`).
//!
//! The full loop (a piece that may have a highlight) reads the same table at each pixel
//! whose specular term is exactly 0 (`R.V` at or below the power table's cut-off, or
//! `N.L <= 0`): its shade there is the plain loop's, so its colour is the table's, and the
//! pixel skips the sums and the encode (since stage 104; `sphere240` 4 % faster on
//! Cortex-M0).
//!
//! The table depends on the material's colour and ambient term, the light's intensity and
//! the compensation tables (its [`DiffuseKey`]); a draw rebuilds it only when they differ
//! from the last draw's (for the benchmark's Rgb565 material, about 49 000 instructions on
//! Cortex-M0: 27 636 in `prepare` and about 21 000 in its divisions, one a break, from
//! `firmware/profile-frame.sh m0 "sphere240 model=phong tier=fast"`). A
//! material whose plain shade steps through more colours than the table holds (Rgb888 and
//! Gray8 usually do: up to 255 codes a channel) draws with the ordinary plain loop.

use super::Compensations;
use crate::fixed_point::RATIO_ONE;
use crate::pixels::PixelFormat;

/// The most cosines at which the colour changes that a table holds (Rgb565 needs at most
/// 125). One below a power of two, so that a break's index and a colour's index are masked,
/// not bounds-checked, in the pixel loop.
pub const DIFFUSE_BREAKS: usize = 127;
/// Buckets of the cosine, `ci >> BUCKET_BITS` for `ci` below 2^16.
const BUCKET_BITS: u32 = 8;
const BUCKETS: usize = 1 << (16 - BUCKET_BITS);
/// Index masks (see [`DIFFUSE_BREAKS`]).
const MASK: usize = DIFFUSE_BREAKS;

/// What a table's colours are made from: the fast loop's per-channel ambient sum (Q.30 plus
/// the final rounding's half, saturated to `u32`) and the one light's diffuse constant
/// (Q.14), with the compensation tables they are encoded by.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct DiffuseKey {
    pub ambient: [u32; 3],
    pub di: [u32; 3],
}

/// The colours of the fast Phong tier's plain loop by diffuse cosine (see the module docs):
/// 812 bytes for Rgb565 on a 32-bit board, in the caller's RAM, given to a draw with
/// [`Canvas::with_diffuse_table`](crate::Canvas::with_diffuse_table) or
/// [`Bands::with_diffuse_table`](crate::Bands::with_diffuse_table).
///
/// The pictures are the same with and without it. The full loop reads it too, at the pixels
/// without a specular term. With it, the plain loop of the 240 x 240
/// frames cost 1.32 M instructions instead of 2.08 M for `sphere240` on Cortex-M0, and
/// 2.71 M instead of 4.23 M for `torus240`, when it came (stage 83;
/// `firmware/profile-frame.sh`, the loop's function with and without the table).
///
/// ```
/// use phong::{DiffuseTable, Rgb565Be};
/// // In a `static` (it is `const`-constructible) or on the stack: for Rgb565, 812 bytes on
/// // a 32-bit board (832 on a 64-bit host).
/// static TABLE: DiffuseTable<Rgb565Be> = DiffuseTable::new();
/// assert!(core::mem::size_of::<DiffuseTable<Rgb565Be>>() <= 832);
/// ```
#[derive(Clone, Debug)]
pub struct DiffuseTable<F: PixelFormat> {
    /// Per bucket of `ci`, the breaks below the bucket's start (the bucket's own are those
    /// up to the next bucket's entry; the last entry is every break). A byte each: the table
    /// is 812 bytes for Rgb565 on a 32-bit board (with `u16` entries of start and count,
    /// 1 068).
    index: [u8; BUCKETS + 1],
    /// The cosines at which the colour changes, increasing (the first `count`), all in
    /// `1..2^16`.
    breaks: [u16; DIFFUSE_BREAKS + 1],
    /// The colour from `ci = 0` up to the first break, then after each break.
    colours: [F::Raw; DIFFUSE_BREAKS + 1],
    /// The colour at `ci = 2^16` (the cosine's top, outside the buckets).
    top: F::Raw,
    /// What the table was made for; `None`: empty, or too many breaks for the last key.
    made: Option<(DiffuseKey, [usize; 3])>,
    /// The last key was refused (more than [`DIFFUSE_BREAKS`] breaks).
    refused: bool,
}

impl<F: PixelFormat> Default for DiffuseTable<F> {
    fn default() -> Self {
        Self::new()
    }
}

impl<F: PixelFormat> DiffuseTable<F> {
    /// An empty table (the first draw that can use it fills it).
    pub const fn new() -> Self {
        DiffuseTable {
            index: [0; BUCKETS + 1],
            breaks: [0; DIFFUSE_BREAKS + 1],
            colours: [F::ZERO; DIFFUSE_BREAKS + 1],
            top: F::ZERO,
            made: None,
            refused: false,
        }
    }

    /// The table for `key` under `codes`: kept if it was made for them, else made again;
    /// `None` where the shade steps through more than [`DIFFUSE_BREAKS`] colours. Out of
    /// line: its locals are not on the stack under the draw.
    #[inline(never)]
    pub(crate) fn prepare(&mut self, key: &DiffuseKey, codes: &Compensations<'_>) -> Option<&Self> {
        let tables = [codes.r, codes.g, codes.b].map(|c| c as *const _ as usize);
        if self
            .made
            .as_ref()
            .is_some_and(|(k, t)| k == key && *t == tables)
        {
            return Some(self);
        }
        self.made = None;
        self.refused = !self.make(key, codes);
        if self.refused {
            return None;
        }
        self.made = Some((*key, tables));
        Some(self)
    }

    /// Fills the table for `key`; false (and the table unusable) where it has too many breaks.
    /// Each channel's code is counted up from its code at `ci = 0` as the cosine passes the
    /// channel's breaks, so a colour is its codes packed (the codes are the compensation's,
    /// by [`reached`]; `colours_are_the_formula_at_every_cosine` checks every cosine against
    /// the loop's own formula).
    fn make(&mut self, key: &DiffuseKey, codes: &Compensations<'_>) -> bool {
        let chans = [codes.r, codes.g, codes.b];
        let live = F::CHANNELS;
        // Per channel, its code at the current cosine and the cosine of its next step.
        let mut code = [0u16; 3];
        let mut at = [NEVER; 3];
        for c in 0..live {
            code[c] = chans[c].code(key.ambient[c] >> 6) as u16;
            at[c] = reached(key, c, chans[c], code[c] + 1);
        }
        // (Codes are at most 255.)
        let pack = |code: &[u16; 3]| F::pack(code.map(|c| c as u8));
        self.colours[0] = pack(&code);
        let mut count = 0;
        loop {
            let b = at[..live].iter().copied().min().unwrap_or(NEVER);
            if b == NEVER {
                break;
            }
            for c in 0..live {
                while at[c] == b {
                    code[c] += 1;
                    at[c] = reached(key, c, chans[c], code[c] + 1);
                }
            }
            // The cosine's top, 2^16, has a colour of its own (`top`), not a break.
            if b == 1 << 16 {
                break;
            }
            if count == DIFFUSE_BREAKS {
                return false;
            }
            // (`b` in 1..2^16: a code reached at 0 is already the colour at 0.)
            self.breaks[count] = b as u16;
            count += 1;
            self.colours[count] = pack(&code);
        }
        self.top = pack(&code);
        // The buckets: the breaks below each one's start (at most 127: a byte).
        let mut below = 0;
        for (i, e) in self.index.iter_mut().enumerate() {
            let start = (i << BUCKET_BITS) as u32;
            while below < count && (self.breaks[below] as u32) < start {
                below += 1;
            }
            *e = below as u8;
        }
        true
    }

    /// The colour at cosine `ci` (Q.16; any `ci` at or above 2^16 is taken as 2^16): the
    /// plain loop's pixel.
    #[inline(always)]
    pub(crate) fn colour(&self, ci: u32) -> F::Raw {
        if ci >> 16 != 0 {
            return self.top;
        }
        let b = (ci >> BUCKET_BITS) as usize & (BUCKETS - 1);
        let (mut i, end) = (self.index[b] as usize, self.index[b + 1] as usize);
        while i < end && self.breaks[i & MASK] as u32 <= ci {
            i += 1;
        }
        self.colours[i & MASK]
    }

    /// Forgets what the table was made for: the next draw that can use it makes it again
    /// (for measuring that cost; a draw remakes it by itself when its material, light or
    /// tables differ).
    pub fn forget(&mut self) {
        self.made = None;
    }

    /// Whether the table holds the colours of a draw's material and light (made by a draw of
    /// the fast Phong tier with one light and a specular term, and the loop choice on).
    pub fn made(&self) -> bool {
        self.made.is_some()
    }

    /// Whether the last draw that could use the table found more colours than it holds.
    pub fn refused(&self) -> bool {
        self.refused
    }
}

/// No such cosine (the code is not reached below 2^16).
const NEVER: u32 = u32::MAX;

/// The smallest cosine in `1..=2^16` at which channel `c`'s code reaches `k`, else
/// [`NEVER`] (`k` past the channel's top code, or not reached at all). The
/// code of a shade `s` is at least `k` exactly when `s >> 6` is at least the compensation's
/// threshold `t` for `k` (at most 2^24: [`RATIO_ONE`] gives the top code), that is when
/// `s >= 64 t`; `s = ambient + di ci` (saturated at 2^32 - 1, which is past 64 t anyway), so
/// the cosine is `ceil((64 t - ambient) / di)`.
fn reached(key: &DiffuseKey, c: usize, comp: &crate::Compensation, k: u16) -> u32 {
    if k > comp.max_code() as u16 || k == 0 {
        return NEVER;
    }
    let need = comp.threshold(k as u8).min(RATIO_ONE) << 6;
    let (a, d) = (key.ambient[c], key.di[c]);
    if a >= need {
        // Reached at 0 (only for the code at the start, which `make` skips past).
        return 0;
    }
    if d == 0 {
        return NEVER;
    }
    // need - a < 2^30 and d < 2^16: no overflow.
    let ci = (need - a).div_ceil(d);
    if ci <= 1 << 16 {
        ci
    } else {
        NEVER
    }
}

/// The plain loop's colour at cosine `ci`, by its own formula ([`super::phong_fast`]'s
/// `lit` for one light without the specular term, then its final shift and encode).
#[cfg(test)]
fn colour_at<F: PixelFormat>(key: &DiffuseKey, codes: &Compensations<'_>, ci: u32) -> F::Raw {
    let s = core::array::from_fn::<u32, 3, _>(|c| key.ambient[c].saturating_add(key.di[c] * ci));
    super::encode32::<F>(codes, s[0] >> 6, s[1] >> 6, s[2] >> 6)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixed_point::Gamma;
    use crate::{Compensation, Gray8, Rgb565Be, Rgb888};

    fn check<F: PixelFormat>(codes: &Compensations<'_>, key: &DiffuseKey) -> bool {
        let mut t = DiffuseTable::<F>::new();
        let Some(t) = t.prepare(key, codes) else {
            return false;
        };
        for ci in 0..=1u32 << 16 {
            assert_eq!(
                t.colour(ci),
                colour_at::<F>(key, codes, ci),
                "{key:?} ci {ci}"
            );
        }
        // The table loop's cosine before its clamp (below 2^17.5) is taken as 2^16.
        for ci in [(1 << 16) + 1, 1 << 17, 185_363, u32::MAX] {
            assert_eq!(t.colour(ci), colour_at::<F>(key, codes, 1 << 16), "ci {ci}");
        }
        true
    }

    /// The table's colour is the plain loop's formula at every cosine, for ambient sums and
    /// diffuse constants from black to saturation, in every format.
    #[test]
    fn colours_are_the_formula_at_every_cosine() {
        let g22 = Compensation::new(Gamma::from_bits(0x23333), 255);
        let (c5, c6) = (
            Compensation::new(Gamma::from_bits(0x23333), 31),
            Compensation::new(Gamma::from_bits(0x23333), 63),
        );
        let lin = Compensation::new(Gamma::from_bits(0x10000), 31);
        let c565 = Compensations::rgb565(&c5, &c6);
        let lin565 = Compensations::rgb565(&lin, &c6);
        let uni = Compensations::uniform(&g22);
        let mut x = 0x9e37_79b9_7f4a_7c15u64;
        let fixed = [
            // The benchmark's material: Cp (0.8, 0.55, 0.3), ambient 0.1, a unit light.
            DiffuseKey {
                ambient: [85_899_345 + 32, 59_055_800 + 32, 32_212_254 + 32],
                di: [13107, 9011, 4915],
            },
            // No ambient (black below the terminator), and a saturating one.
            DiffuseKey {
                ambient: [32; 3],
                di: [16384; 3],
            },
            DiffuseKey {
                ambient: [u32::MAX; 3],
                di: [65535; 3],
            },
            DiffuseKey {
                ambient: [32, 1 << 29, 1 << 31],
                di: [0, 65535, 1],
            },
        ];
        let keys: [DiffuseKey; 44] = core::array::from_fn(|i| {
            fixed.get(i).copied().unwrap_or_else(|| DiffuseKey {
                ambient: core::array::from_fn(|_| {
                    (crate::math::xorshift64(&mut x) >> 34) as u32 + 32
                }),
                di: core::array::from_fn(|_| (crate::math::xorshift64(&mut x) >> 48) as u32),
            })
        });
        let mut made = 0;
        for key in &keys {
            assert!(check::<Rgb565Be>(&c565, key), "Rgb565 always fits: {key:?}");
            assert!(
                check::<Rgb565Be>(&lin565, key),
                "Rgb565 always fits: {key:?}"
            );
            made += check::<Rgb888>(&uni, key) as u32 + check::<Gray8>(&uni, key) as u32;
        }
        // The 8-bit formats fit where the shade spans few codes (a dark or saturated one).
        assert!(made > 0);
    }

    /// A table is kept for the same key and remade for another; one with too many breaks
    /// is refused, and says so.
    #[test]
    fn kept_remade_and_refused() {
        let g = Compensation::new(Gamma::from_bits(0x23333), 255);
        let codes = Compensations::uniform(&g);
        let mut t = DiffuseTable::<Gray8>::new();
        let dark = DiffuseKey {
            ambient: [32; 3],
            di: [200; 3],
        };
        assert!(t.prepare(&dark, &codes).is_some());
        assert!(!t.refused());
        let full = DiffuseKey {
            ambient: [32; 3],
            di: [16384; 3],
        };
        assert!(t.prepare(&full, &codes).is_none());
        assert!(t.refused());
        let t = t.prepare(&dark, &codes).expect("made again");
        assert_eq!(t.colour(0), colour_at::<Gray8>(&dark, &codes, 0));
    }
}
