//! What a draw call builds code for: the draw's third argument, fixed at compile time.
//!
//! The span loops are monomorphised per model, specular curve, light count and camera (see
//! [`crate::shade`]), so a draw that may meet any of them links every one: the RP2040
//! example's draw is 79 296 bytes of flash that way on Cortex-M0, and 24 528 with only the
//! loops of its one material, one light and orthographic camera, and no clipper
//! (`firmware/bench.sh`, `core_text_all` and `core_text`). A [`Variants`] type says at
//! compile time which of them a call can meet; the others are not linked, and an input that
//! would need one of them is refused with [`DrawError::NotBuilt`](crate::DrawError::NotBuilt)
//! before anything is drawn. The pictures of what is built are the same bits either way.
//! (The clipper is the exception: whether a draw needs it depends on its triangles, so it is
//! found at the first triangle that does; see [`Built::clipping`].)

use crate::frame::Frame;
use crate::scene::Object;
use crate::shade::{spec_of, Shading, Spec};

/// The loops a draw call builds (a [`Variants`] type's [`Variants::BUILT`]).
///
/// Start from [`Built::ALL`] and turn off what the application never draws:
///
/// ```
/// use phong::Built;
/// const LAMP: Built = Built { perspective: false, many_lights: false, ..Built::phong() };
/// assert!(LAMP.phong && !LAMP.gouraud && LAMP.fresnel);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Built {
    /// [`Shading::Faceted`].
    pub faceted: bool,
    /// [`Shading::Warnock`].
    pub warnock: bool,
    /// [`Shading::Gouraud`].
    pub gouraud: bool,
    /// [`Shading::Phong`].
    pub phong: bool,
    /// Perspective frames ([`crate::Projection::Perspective`]; the fast tier's Phong draws
    /// them with the exact tier's loops, about 15 KB of their own on Cortex-M0). Off: only
    /// orthographic frames are drawn.
    pub perspective: bool,
    /// Frames with other than one light (Phong's loops for up to [`crate::MAX_LIGHTS`]).
    /// Off: only frames with exactly one light are drawn, and a perspective draw's shaders
    /// hold one light's steppers (on, they hold `MAX_LIGHTS`', whatever the frame's count:
    /// a second set would be about 15 KB of code on Cortex-M0): 320 bytes less stack.
    pub many_lights: bool,
    /// Materials with [`Reflectance::Fresnel`](crate::Reflectance::Fresnel).
    pub fresnel: bool,
    /// Materials with [`Reflectance::Constant`](crate::Reflectance::Constant) and `specular`
    /// 0 (Phong's loops without a specular term).
    pub no_specular: bool,
    /// The clipper, for triangles that reach past the guard band (28 608 px from the frame's
    /// centre across or down, where screen coordinates would leave their 32-bit range) or,
    /// in a perspective frame, behind the near plane (on Cortex-M0 3.9 KB, and 1.1 KB more for
    /// the clipped polygons' pieces and their weighing). Off: such
    /// a triangle stops the draw with [`Unbuilt::Clipping`]. Unlike the other parts, its
    /// need depends on the geometry, so it is found while drawing: at the first triangle that
    /// needs it, with the triangles before it drawn. An orthographic scene inside a few
    /// frames of the screen never needs it.
    pub clipping: bool,
    /// The fast Phong tier's plain loop for draws without a [`crate::DiffuseTable`] (or
    /// whose shade steps through more colours than it holds: Rgb888 and Gray8 often do).
    /// Off: such a draw runs those pieces in the full loop (the same pixels, about 2 % slower
    /// frames), and a draw with a table reads its plain pixels from it; for applications that
    /// give every Rgb565 draw a table, 1.7 KB less flash on Cortex-M0.
    pub plain_without_table: bool,
    /// [`crate::Bands::with_row_index`]: the band index for draws without a vertex cache
    /// (on Cortex-M0 about 0.5 KB: the index's fill, its per-band marking and the front
    /// end's reading of it). Off: a [`crate::Bands`] with a row index and no vertex cache is
    /// refused with [`Unbuilt::RowIndex`] before anything is drawn.
    pub row_index: bool,
    // (No part for the front end that works in a [`crate::Scratch`]: a canvas's type says
    // whether its draws work in one, [`crate::Workspace`], and an application links that
    // front end only where it gives a canvas a scratch: 11.7 KB of `.text` on Cortex-M0.)
}

impl Built {
    /// Every loop the core has: what [`Shading`], chosen at run time, builds.
    pub const ALL: Built = Built {
        faceted: true,
        warnock: true,
        gouraud: true,
        phong: true,
        perspective: true,
        many_lights: true,
        fresnel: true,
        no_specular: true,
        clipping: true,
        plain_without_table: true,
        row_index: true,
    };

    /// One model's loops, for every camera, light count and material.
    pub const fn only(shading: Shading) -> Built {
        Built {
            faceted: matches!(shading, Shading::Faceted),
            warnock: matches!(shading, Shading::Warnock),
            gouraud: matches!(shading, Shading::Gouraud),
            phong: matches!(shading, Shading::Phong),
            ..Built::ALL
        }
    }

    /// [`Built::only`] Phong (a `const` needs the value written out).
    pub const fn phong() -> Built {
        Built::only(Shading::Phong)
    }

    /// Whether `shading` is built.
    #[inline]
    pub const fn has(&self, shading: Shading) -> bool {
        match shading {
            Shading::Faceted => self.faceted,
            Shading::Warnock => self.warnock,
            Shading::Gouraud => self.gouraud,
            Shading::Phong => self.phong,
        }
    }

    /// What drawing `object` into `frame` with `shading` needs that is not built, if
    /// anything (the first of: the model, the camera, the light count, the material).
    /// [`Unbuilt::Clipping`] is not known before the triangles are: the draw finds it.
    #[inline]
    pub fn missing(&self, frame: &Frame, object: &Object<'_>, shading: Shading) -> Option<Unbuilt> {
        // The material's specular kind as the draw's loops are chosen by it.
        let spec = spec_of(object.material);
        if !self.has(shading) {
            Some(Unbuilt::Model(shading))
        } else if !self.perspective && frame.is_perspective() {
            Some(Unbuilt::Perspective)
        } else if !self.many_lights && frame.lights.len() != 1 {
            Some(Unbuilt::LightCount)
        } else if !self.fresnel && spec == Spec::Fresnel {
            Some(Unbuilt::Fresnel)
        } else if !self.no_specular && spec == Spec::None {
            Some(Unbuilt::NoSpecular)
        } else {
            None
        }
    }
}

/// The loops a value's type builds ([`Variants::BUILT`]), for code that has the value (a
/// draw's argument) and not its type's name.
pub(crate) fn built<V: Variants>(_: &V) -> Built {
    V::BUILT
}

/// What a draw needed that its [`Variants`] did not build ([`crate::DrawError::NotBuilt`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Unbuilt {
    /// The shading model ([`Built::has`]).
    Model(Shading),
    /// A perspective frame ([`Built::perspective`]).
    Perspective,
    /// A frame with other than one light ([`Built::many_lights`]).
    LightCount,
    /// A Fresnel material ([`Built::fresnel`]).
    Fresnel,
    /// A material without a specular term ([`Built::no_specular`]).
    NoSpecular,
    /// A triangle that needs the clipper ([`Built::clipping`]): the draw stopped at it.
    Clipping,
    /// A row index for [`crate::Bands`] ([`Built::row_index`]).
    RowIndex,
}

/// The draw's third argument: the shading model, and at compile time the loops the call
/// builds ([`Variants::BUILT`]).
///
/// - [`Shading`] chooses the model at run time and builds every loop.
/// - The unit types of [`only`] each build one model's loops, for any camera, light count
///   and material: `canvas.draw::<Fast>(&frame, &object, only::Phong)`.
/// - An application that knows more about its scenes says so in its own type, and links only
///   what it says (the RP2040 example's one light, orthographic camera and no clipper:
///   24 528 bytes of draw code on Cortex-M0 instead of 79 296, 21 652 instead of 81 672 on
///   Cortex-M4F; `firmware/bench.sh`):
///
/// ```
/// use phong::{Built, Shading, Variants};
///
/// #[derive(Clone, Copy)]
/// struct Lamp;
/// impl Variants for Lamp {
///     const BUILT: Built = Built { perspective: false, many_lights: false, ..Built::phong() };
///     fn shading(self) -> Shading {
///         Shading::Phong
///     }
/// }
/// # assert_eq!(Lamp.shading(), Shading::Phong);
/// ```
pub trait Variants: Copy {
    /// The loops built. A draw whose input needs another is refused
    /// ([`crate::DrawError::NotBuilt`]).
    const BUILT: Built;
    /// The model to draw with.
    fn shading(self) -> Shading;
}

impl Variants for Shading {
    const BUILT: Built = Built::ALL;
    #[inline(always)]
    fn shading(self) -> Shading {
        self
    }
}

/// One model each, with every loop of that model built ([`Built::only`]).
pub mod only {
    use super::{Built, Shading, Variants};

    macro_rules! only {
        ($($name:ident),*) => {$(
            #[doc = concat!("[`Shading::", stringify!($name), "`] alone: [`Built::only`] it.")]
            #[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
            pub struct $name;
            impl Variants for $name {
                const BUILT: Built = Built::only(Shading::$name);
                #[inline(always)]
                fn shading(self) -> Shading {
                    Shading::$name
                }
            }
        )*};
    }
    only!(Faceted, Warnock, Gouraud, Phong);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `only` builds its model and no other, and everything else that `ALL` does.
    #[test]
    fn only_builds_one_model() {
        let all = [
            Shading::Faceted,
            Shading::Warnock,
            Shading::Gouraud,
            Shading::Phong,
        ];
        for s in all {
            let b = Built::only(s);
            for t in all {
                assert_eq!(b.has(t), s == t, "{s:?} {t:?}");
            }
            assert_eq!(
                Built {
                    faceted: true,
                    warnock: true,
                    gouraud: true,
                    phong: true,
                    ..b
                },
                Built::ALL
            );
        }
        assert!(all.iter().all(|&s| Built::ALL.has(s)));
    }
}
