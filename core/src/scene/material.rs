//! Materials: Phong's `Cp`, `W(i)` and `n`, with the thesis' values as presets.

use crate::fixed_point::Ratio;
use crate::rom::pow::PowTable;

/// The reflection curve `W(i)`, the ratio of specular to incident light as a function of the
/// incident angle `i` (thesis section IV.3 and appendix II).
///
/// Chosen per material; the Phong span loops are specialised for it (and for a matte
/// material), so neither curve costs a branch per pixel. The per-pixel figures of
/// `firmware/bench.sh` ([`crate::Shading`]) are for `Constant`; `Fresnel` is not measured.
///
/// ```
/// use phong::{Material, Ratio, Reflectance};
/// static GLAZE: Material =
///     Material::new([Ratio::lit("0.6"); 3], Ratio::lit("0.04"), 32, Reflectance::Fresnel);
/// # let _ = &GLAZE;
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Reflectance {
    /// `W(i) = W`.
    #[default]
    Constant,
    /// `W(i) = W + (1 - W)(1 - cos i)^5` (Schlick's approximation of Fresnel's curve, which
    /// rises toward grazing incidence as the thesis' chapter III describes).
    Fresnel,
}

/// A material: `S = Cp (cos i + d) + W(i) cos^n s` per channel.
///
/// Build it with [`Material::new`] (or a preset), which also builds the fast tier's power
/// table once, as the thesis computes its per-frame constants once.
///
/// 292 bytes on every target, power table included: in flash as a `static` (built by the
/// compiler), or 220875 instructions on Cortex-M0 and 93605 on Cortex-M4F to build at run
/// time (`firmware/bench.sh`, `material ... per call`).
///
/// ```
/// use phong::Material;
/// static METAL: Material = Material::polished_metal();
/// assert_eq!((METAL.exponent, core::mem::size_of::<Material>()), (6, 292));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// `Cp` per channel, 0..=1.
    pub color: [Ratio; 3],
    /// `W`, 0..=1.
    pub specular: Ratio,
    /// `n`, 1..=1024.
    pub exponent: u16,
    /// The reflection curve.
    pub reflectance: Reflectance,
    /// `x^n` over the highlight's range, for the fast tier (built from `exponent`).
    pub(crate) pow: PowTable,
}

impl Material {
    /// A material; `exponent` is clamped to 1..=1024, `color` and `specular` to 0..=1.
    ///
    /// Out-of-range values are clamped, not refused, so that a material can be built in a
    /// `const` without a `Result`: exponent 0 (which would make `cos^0 s = 1`, a uniform
    /// "highlight" over every lit pixel) is drawn as 1, an exponent above 1024 as 1024 (the
    /// power table's limit; at 1024 the lobe is already under a degree wide), and `Cp` or `W`
    /// above 1 (more light reflected than received) as 1. The fields keep the clamped values,
    /// so `material.exponent` says what is drawn. The scene loader refuses all of these with
    /// a message instead.
    ///
    /// A `const fn`: a material, power table and all, can be a `static` in flash and costs
    /// nothing at run time (built at run time it costs 220875 instructions on Cortex-M0,
    /// 93605 on Cortex-M4F, `firmware/bench.sh`: the table's 385 powers).
    ///
    /// ```
    /// use phong::{Material, Ratio, Reflectance};
    /// static COPPER: Material = Material::new(
    ///     [Ratio::lit("0.8"), Ratio::lit("0.45"), Ratio::lit("0.3")],
    ///     Ratio::lit("0.5"),
    ///     8,
    ///     Reflectance::Constant,
    /// );
    /// assert_eq!(COPPER.exponent, 8);
    /// ```
    pub const fn new(
        color: [Ratio; 3],
        specular: Ratio,
        exponent: u16,
        reflectance: Reflectance,
    ) -> Self {
        let exponent = if exponent < 1 {
            1
        } else if exponent > 1024 {
            1024
        } else {
            exponent
        };
        Material {
            color: [
                at_most_one(color[0]),
                at_most_one(color[1]),
                at_most_one(color[2]),
            ],
            specular: at_most_one(specular),
            exponent,
            reflectance,
            pow: PowTable::new(exponent as u32),
        }
    }

    /// A gray material of reflectance `cp`.
    pub const fn gray(cp: Ratio, specular: Ratio, exponent: u16) -> Self {
        Material::new([cp; 3], specular, exponent, Reflectance::Constant)
    }

    /// Flat white paint (section IV.4): `Cp` 0.8 (Luckiesh's white), `W` 0.1, `n` 2.
    pub const fn flat_white_paint() -> Self {
        Material::gray(LUCKIESH_WHITE, Ratio::lit("0.1"), 2)
    }

    /// The diffuse material of the thesis' illustrations (appendix II): `W` 0.2, `n` 2.
    pub const fn diffuse(cp: Ratio) -> Self {
        Material::gray(cp, Ratio::lit("0.2"), 2)
    }

    /// Aluminium (section IV.4): `W` 0.6, `n` 4.
    pub const fn aluminium() -> Self {
        Material::gray(Ratio::lit("0.6"), Ratio::lit("0.6"), 4)
    }

    /// Polished metal (appendix II): `W` 0.6 to 0.8 and `n` 5 or 6; this preset takes 0.7, 6.
    pub const fn polished_metal() -> Self {
        Material::gray(Ratio::lit("0.5"), Ratio::lit("0.7"), 6)
    }

    /// True when the specular term is zero everywhere, so shading can skip it.
    pub fn is_matte(&self) -> bool {
        self.specular == Ratio::ZERO && self.reflectance == Reflectance::Constant
    }
}

/// `min(r, 1)`, usable in a `const fn`.
const fn at_most_one(r: Ratio) -> Ratio {
    if r.to_bits() > Ratio::ONE.to_bits() {
        Ratio::ONE
    } else {
        r
    }
}

impl Default for Material {
    /// The contract's default: `Cp` 0.8 gray, `W` 0, `n` 1.
    fn default() -> Self {
        Material::gray(Ratio::lit("0.8"), Ratio::ZERO, 1)
    }
}

/// Luckiesh's diffuse reflectances (thesis appendix II, after Luckiesh 1916): white.
pub const LUCKIESH_WHITE: Ratio = Ratio::lit("0.80");
/// Luckiesh: red-purple.
pub const LUCKIESH_RED_PURPLE: Ratio = Ratio::lit("0.16");
/// Luckiesh: red.
pub const LUCKIESH_RED: Ratio = Ratio::lit("0.2");
/// Luckiesh: orange.
pub const LUCKIESH_ORANGE: Ratio = Ratio::lit("0.38");
/// Luckiesh: yellow.
pub const LUCKIESH_YELLOW: Ratio = Ratio::lit("0.60");
/// Luckiesh: yellow-green.
pub const LUCKIESH_YELLOW_GREEN: Ratio = Ratio::lit("0.46");
/// Luckiesh: saturated green.
pub const LUCKIESH_GREEN: Ratio = Ratio::lit("0.32");
/// Luckiesh: blue.
pub const LUCKIESH_BLUE: Ratio = Ratio::lit("0.23");
/// Luckiesh: violet.
pub const LUCKIESH_VIOLET: Ratio = Ratio::lit("0.14");
