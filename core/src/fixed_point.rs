//! The fixed-point formats of the core, as named types.
//!
//! Every number that crosses a stage boundary carries its format in its type. Inside the
//! per-pixel loops the raw bits are used directly (the loops are the few places that need
//! them); everywhere else these aliases say what a value means.

use fixed::types::{I16F16, I24F8, I2F30, I8F24, U16F16, U8F24};

/// A unit-vector component or a cosine: Q2.30 in an `i32`.
///
/// Range [-2, 2), resolution 2^-30 (9.3e-10). The extra integer bit lets an interpolated or
/// slightly over-long vector be held without saturating, and keeps every product of two such
/// numbers plus a sum of three inside an `i64` (3 * 2^62 < 2^63).
pub type Unit = I2F30;

/// A world-space coordinate (camera, translations, scales, light directions): Q16.16 in an
/// `i32`.
///
/// Range [-32768, 32768) scene units, resolution 2^-16 (1.5e-5). Scene files describe objects
/// of a few units seen from a few units away; 16 fraction bits put the rounding of a position
/// far below a sub-pixel at 4096 px across a unit sphere.
///
/// Every fixed-point type here is 4 bytes (an [`Angle`] too); build them with `from_num` on
/// integers, `lit` on decimal strings (both `const`), or `from_bits`:
///
/// ```
/// use phong::{Coord, ObjCoord, Ratio, Unit};
/// const HALF: Coord = Coord::lit("0.5");
/// assert_eq!(Coord::from_num(3) + HALF, Coord::lit("3.5"));
/// assert_eq!(ObjCoord::from_bits(1 << 24), ObjCoord::ONE);
/// assert_eq!(Unit::ONE.to_bits(), phong::UNIT_ONE);
/// assert_eq!(core::mem::size_of::<Ratio>(), 4);
/// ```
pub type Coord = I16F16;

/// An object-space mesh coordinate: Q8.24 in an `i32`.
///
/// Range [-128, 128) units, resolution 2^-24 (6e-8). Meshes are modelled near unit size and
/// placed by their [`crate::Transform`]; 24 fraction bits keep a faceted triangle's own normal
/// (a cross product of two edges a few tenths of a unit long) within 2^-21 radian, which at
/// exponent 64 keeps its shade within 0.002 of an 8-bit code. (With Q16.16 positions the
/// normal alone moved shades by up to 0.05 code and made about 1 % of faceted triangles miss
/// the exact code.) A larger mesh is scaled down by a power of two and its transform's scale
/// up by the same, which is exact.
pub type ObjCoord = I8F24;

/// A screen coordinate in pixels with sub-pixel precision: Q24.8 in an `i32`.
///
/// Resolution 1/256 px. The rasterizer accepts vertices within [`SCREEN_LIMIT`] pixels of the
/// origin; geometry beyond is clipped before snapping (so nothing wraps).
pub type ScreenCoord = I24F8;

/// A ratio or a linear light intensity: Q8.24 in a `u32`.
///
/// Range [0, 256), resolution 2^-24 (6e-8). Used for `Cp`, `W`, the ambient ratio `d`, light
/// intensities and the shade `S` before it is clamped. 24 fraction bits hold the compensation
/// table's darkest threshold at 8 bits and gamma 2.2, `(0.5/255)^2.2 = 2^-19.8`, with 4 bits
/// to spare.
pub type Ratio = U8F24;

/// A display gamma (> 0): Q16.16 in a `u32`.
pub type Gamma = U16F16;

/// A depth-buffer value: 0 is nearest. `u16`, as the caller's depth buffer stores it.
pub type Depth = u16;

/// Sub-pixel bits of [`ScreenCoord`].
pub const SUBPIXEL_BITS: u32 = 8;

/// The largest distance from the screen origin, in whole pixels, at which a vertex is snapped
/// as it is. Polygons that reach past it are clipped to it first.
///
/// 2^15 px keeps every coordinate difference inside 2^24 sub-pixel units, so the edge and
/// plane-equation set-up (a difference of two products of a 31-bit attribute and a 25-bit
/// coordinate difference) stays inside an `i64` by construction.
pub const SCREEN_LIMIT: i32 = 1 << 15;

/// A binary angle: a whole turn is 2^32, so angles wrap exactly as `u32` arithmetic does.
///
/// Resolution 2^-32 turn (8.4e-8 degrees).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Angle(pub u32);

impl Angle {
    /// The zero angle.
    pub const ZERO: Angle = Angle(0);
    /// A quarter turn, 90 degrees.
    pub const QUARTER: Angle = Angle(1 << 30);

    /// An angle from a whole number of degrees (any sign; wraps).
    pub const fn from_degrees(deg: i32) -> Angle {
        // 2^32 / 360 is not an integer: scale in i64 and round to nearest.
        let turns = (deg as i64).rem_euclid(360);
        Angle((((turns << 32) + 180) / 360) as u32)
    }

    /// An angle from degrees in Q16.16 (any sign; wraps), rounded to the nearest 2^-32 turn.
    pub const fn from_degrees_q16(deg: I16F16) -> Angle {
        let bits = deg.to_bits() as i64;
        // bits / 65536 degrees = bits * 2^32 / (360 * 65536) turns-units = bits * 2^16 / 360.
        let full = 360i64 << 16;
        let wrapped = bits.rem_euclid(full);
        Angle((((wrapped << 16) + 180) / 360) as u32)
    }
}

/// A vector of three [`Unit`]s: a normal, a light or view direction. 12 bytes: a mesh's
/// normals cost 12 bytes a vertex of flash.
pub type UnitVec = [Unit; 3];

/// A mesh vertex: three [`ObjCoord`]s. 12 bytes: a mesh's positions cost 12 bytes a vertex
/// of flash.
pub type Point = [ObjCoord; 3];

/// A world-space point: three [`Coord`]s.
pub type WorldPoint = [Coord; 3];

/// `1.0` in [`Unit`] raw bits.
pub const UNIT_ONE: i32 = 1 << 30;

/// `1.0` in [`Ratio`] raw bits.
pub const RATIO_ONE: u32 = 1 << 24;
