//! What each error of the public API says when printed: every error type implements
//! `Display` and `core::error::Error`, so a firmware or host `main` can `?` them into
//! `Box<dyn core::error::Error>` (or log them) without matching each variant.

use crate::frame::SetupError;
use crate::normals::NormalsError;
use crate::pixels::BufferTooSmall;
use crate::render::DrawError;
use crate::variants::Unbuilt;
use core::fmt;

impl fmt::Display for SetupError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SetupError::BadSize => f.write_str("frame width or height outside 1..=4096"),
            SetupError::TooManyLights => {
                write!(f, "more than {} lights", crate::frame::MAX_LIGHTS)
            }
            SetupError::ZeroLightDirection(i) => write!(f, "light {i} has a zero direction"),
            SetupError::DegenerateCamera => {
                f.write_str("camera eye equals its target, or up is parallel to the view direction")
            }
            SetupError::BadViewHeight => f.write_str(
                "orthographic view height not positive, or above 2^28 pixels per unit",
            ),
            SetupError::BadFieldOfView => f.write_str(
                "perspective field of view outside (0, 180) degrees, or a focal length above 2^28 pixels",
            ),
            SetupError::BadNear => f.write_str("perspective near distance not positive"),
            SetupError::ReversedDepthRange => f.write_str("depth range has far < near"),
        }
    }
}

impl core::error::Error for SetupError {}

impl<E: fmt::Display> fmt::Display for DrawError<E> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DrawError::IndexOutOfRange { triangle } => {
                write!(
                    f,
                    "triangle {triangle} names a vertex past the end of the positions"
                )
            }
            DrawError::MissingNormals => {
                f.write_str("Gouraud and Phong shading need one normal per position")
            }
            DrawError::SizeMismatch => f.write_str(
                "the target is narrower than the frame (or shorter, unless drawing a band), or the depth buffer is not the target's part of the frame",
            ),
            DrawError::CompensationMismatch => {
                f.write_str("the compensation tables' code depths are not the pixel format's")
            }
            DrawError::VertexCacheTooSmall { needed } => {
                write!(
                    f,
                    "the vertex cache needs {needed} entries (one per position)"
                )
            }
            DrawError::BandOutsideFrame => {
                f.write_str("the band starts at or below the frame's last line")
            }
            DrawError::NotBuilt(u) => write!(f, "the draw's variants do not build {u}"),
            DrawError::Target(e) => write!(f, "the display refused a span: {e}"),
        }
    }
}

impl<E: fmt::Debug + fmt::Display> core::error::Error for DrawError<E> {}

impl fmt::Display for NormalsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            NormalsError::SliceTooShort => {
                f.write_str("the scratch or output slice is shorter than the positions")
            }
            NormalsError::BadPolygon(i) => {
                write!(f, "polygon {i} names a missing vertex or has fewer than 3")
            }
        }
    }
}

impl core::error::Error for NormalsError {}

impl fmt::Display for BufferTooSmall {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "the buffer needs {} elements (bytes of pixels, or u16 values of depth)",
            self.needed
        )
    }
}

impl core::error::Error for BufferTooSmall {}

impl<E: fmt::Display> fmt::Display for crate::BandsError<E> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use crate::BandsError as B;
        match self {
            B::Draw(e) => e.fmt(f),
            B::Buffer(b) => write!(f, "a band buffer needs {} bytes", b.needed),
            B::Depth(b) => write!(f, "the depth buffer needs {} values for one band", b.needed),
            B::Index(b) => write!(f, "the row index needs {} entries", b.needed),
            B::NoRows => f.write_str("the band height is 0"),
            B::Send(e) => write!(f, "sending a band failed: {e}"),
        }
    }
}

impl<E: fmt::Debug + fmt::Display> core::error::Error for crate::BandsError<E> {}

impl fmt::Display for Unbuilt {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Unbuilt::Model(s) => write!(f, "the {s:?} model"),
            Unbuilt::Perspective => f.write_str("perspective frames"),
            Unbuilt::LightCount => f.write_str("frames with other than one light"),
            Unbuilt::Fresnel => f.write_str("Fresnel materials"),
            Unbuilt::NoSpecular => f.write_str("materials without a specular term"),
            Unbuilt::Clipping => f.write_str("triangles past the guard band or the near plane"),
            Unbuilt::RowIndex => f.write_str("the row index of banded draws"),
        }
    }
}
