//! Cases that once panicked through the public API (tests run with overflow checks on).

use phong::*;

mod common;
use common::Strict;

/// Issue 11: `2 * ci * nv` overflowed in the exact Phong loop under a perspective camera.
/// The stepped `N.P` and `P.P` of a triangle at the edge of the coordinate range gave
/// `|N.V|` far above 1 (it was never clamped to its Cauchy-Schwarz bound).
#[test]
fn perspective_nv_overflow() {
    let lights = [Light::new([Coord::ZERO, Coord::ZERO, Coord::ONE])];
    let frame = Frame::new(&FrameSettings {
        width: 8,
        height: 8,
        camera: Camera {
            eye: [Coord::ZERO, Coord::ZERO, Coord::MAX],
            target: [Coord::ZERO; 3],
            up: [Coord::ZERO, Coord::from_num(-1), Coord::ZERO],
            projection: Projection::Perspective {
                fov_y: Angle::from_degrees(60),
                near: Coord::ONE,
            },
        },
        lights: &lights,
        ambient: Ratio::ZERO,
        depth_range: [Coord::ZERO, Coord::from_num(100)],
    })
    .unwrap();
    let material = Material::new(
        [Ratio::ONE, Ratio::lit("0.5"), Ratio::lit("0.5")],
        Ratio::lit("0.5"),
        1,
        Reflectance::Constant,
    );
    let positions = [
        [
            ObjCoord::ZERO,
            ObjCoord::from_num(-50.26876926),
            ObjCoord::ZERO,
        ],
        [ObjCoord::ONE, ObjCoord::ZERO, ObjCoord::ZERO],
        [ObjCoord::from_num(-1), ObjCoord::ZERO, ObjCoord::ZERO],
    ];
    let normals = [[Unit::ZERO, Unit::ZERO, Unit::ONE]; 3];
    let object = Object {
        mesh: Mesh {
            positions: &positions,
            normals: &normals,
            triangles: &[[1, 0, 2]],
        },
        transform: Transform {
            scale: [
                Coord::from_num(-30000),
                Coord::from_num(3046.07693),
                Coord::ONE,
            ],
            rotate: [Angle(0), Angle(1523071164), Angle(1694369741)],
            translate: [Coord::ZERO, Coord::ZERO, Coord::MIN],
        },
        material: &material,
        two_sided: true,
    };
    let c5 = Compensation::new(Gamma::from_num(2.2), 31);
    let c6 = Compensation::new(Gamma::from_num(2.2), 63);
    for fast in [false, true] {
        let mut canvas =
            Canvas::new(Strict::new(8, 8), Compensations::rgb565(&c5, &c6), None).unwrap();
        if fast {
            canvas
                .draw::<Fast>(&frame, &object, Shading::Phong)
                .unwrap();
        } else {
            canvas
                .draw::<Exact>(&frame, &object, Shading::Phong)
                .unwrap();
        }
        // The fast tier has no perspective loop of its own, and says so.
        assert_eq!(canvas.stats.fast_as_exact, fast as u32);
    }
}

fn settings(lights: &[Light], depth_range: [Coord; 2]) -> FrameSettings<'_> {
    common::settings(lights, 4, depth_range)
}

/// A reversed depth range was once taken silently as a range of one LSB; now it is refused,
/// and an empty one (a flat scene seen edge on) is still accepted.
#[test]
fn depth_range_reversed_is_refused_and_empty_is_accepted() {
    let lights = [Light::default()];
    let reversed = settings(&lights, [Coord::from_num(5), Coord::from_num(1)]);
    assert_eq!(
        Frame::new(&reversed).err(),
        Some(SetupError::ReversedDepthRange)
    );
    let empty = settings(&lights, [Coord::from_num(2); 2]);
    assert!(Frame::new(&empty).is_ok());
}

/// `Material::new` clamps what it cannot draw, and says so in its fields.
#[test]
fn material_exponent_is_clamped_visibly() {
    let m = Material::new(
        [Ratio::from_num(3); 3],
        Ratio::from_num(2),
        0,
        Reflectance::Constant,
    );
    assert_eq!(
        (m.exponent, m.specular, m.color[0]),
        (1, Ratio::ONE, Ratio::ONE)
    );
    assert_eq!(Material::gray(Ratio::ONE, Ratio::ONE, 5000).exponent, 1024);
}

/// Every error type prints a message and converts into `Box<dyn Error>` with `?`.
#[test]
fn errors_print_and_convert() {
    let setup = [
        SetupError::BadSize,
        SetupError::TooManyLights,
        SetupError::ZeroLightDirection(2),
        SetupError::DegenerateCamera,
        SetupError::BadViewHeight,
        SetupError::BadFieldOfView,
        SetupError::BadNear,
        SetupError::ReversedDepthRange,
    ];
    let draw: [DrawError<&str>; 7] = [
        DrawError::IndexOutOfRange { triangle: 7 },
        DrawError::MissingNormals,
        DrawError::SizeMismatch,
        DrawError::CompensationMismatch,
        DrawError::VertexCacheTooSmall { needed: 114 },
        DrawError::BandOutsideFrame,
        DrawError::Target("spi bus"),
    ];
    let mut messages: Vec<String> = setup.iter().map(|e| e.to_string()).collect();
    messages.extend(draw.iter().map(|e| e.to_string()));
    messages.push(NormalsError::SliceTooShort.to_string());
    messages.push(NormalsError::BadPolygon(3).to_string());
    messages.push(BufferTooSmall { needed: 115_200 }.to_string());
    let bands: [BandsError<&str>; 5] = [
        BandsError::Buffer(BufferTooSmall { needed: 11 }),
        BandsError::Depth(BufferTooSmall { needed: 12 }),
        BandsError::Index(BufferTooSmall { needed: 13 }),
        BandsError::NoRows,
        BandsError::Send("spi"),
    ];
    messages.extend(bands.iter().map(|e| e.to_string()));
    for m in &messages {
        assert!(m.len() > 10, "{m:?}");
    }
    let distinct: std::collections::HashSet<_> = messages.iter().collect();
    assert_eq!(
        distinct.len(),
        messages.len(),
        "messages must tell the variants apart"
    );
    assert!(messages.iter().any(|m| m.contains("light 2")));
    assert!(messages.iter().any(|m| m.contains("114 entries")));

    fn frame(depth_range: [Coord; 2]) -> Result<Frame, Box<dyn std::error::Error>> {
        let lights = [Light::default()];
        Ok(Frame::new(&settings(&lights, depth_range))?)
    }
    let err = frame([Coord::ONE, Coord::ZERO]).unwrap_err();
    assert_eq!(err.to_string(), "depth range has far < near");
    assert!(frame([Coord::ZERO, Coord::ONE]).is_ok());
}

/// A material, power table and all, is a `static` (built at compile time).
#[test]
fn material_is_a_static() {
    static SHINY: Material = Material::new(
        [Ratio::ONE; 3],
        Ratio::lit("0.5"),
        2000,
        Reflectance::Fresnel,
    );
    assert_eq!(SHINY.exponent, 1024);
    assert_eq!(
        SHINY,
        Material::new(
            [Ratio::ONE; 3],
            Ratio::lit("0.5"),
            1024,
            Reflectance::Fresnel
        )
    );
}

#[test]
fn a_depth_buffer_over_zeroed_memory_is_ready_to_draw() {
    // Zeroed memory means "everything nearest": `new` clears it, so nothing is hidden.
    let mut z = [0u16; 16 * 16];
    assert_eq!(DepthBuffer::new(&mut z, 16, 16).unwrap().size(), (16, 16));
    assert!(z.iter().all(|&d| d == u16::MAX));
    let mut short = [0u16; 255];
    assert_eq!(
        DepthBuffer::new(&mut short, 16, 16).err(),
        Some(BufferTooSmall { needed: 256 })
    );
}
