//! Every error variant of the public API, reached through the call that returns it (not
//! built by hand). Elsewhere: `BandsError` and `DrawError::BandOutsideFrame` in
//! `tests/bands.rs`, `DrawError::Target` in `core/tests/raster.rs`, `DepthBuffer::new`'s
//! `BufferTooSmall` in `tests/api_regressions.rs`.

use phong::*;

mod common;

fn settings(lights: &[Light]) -> FrameSettings<'_> {
    common::settings(lights, 8, [Coord::from_num(2), Coord::from_num(4)])
}

/// The Rgb565 compensation tables of the tests below (gamma 2.2).
fn rgb565() -> Compensations<'static> {
    static C5: Compensation = Compensation::new(Gamma::lit("2.2"), 31);
    static C6: Compensation = Compensation::new(Gamma::lit("2.2"), 63);
    Compensations::rgb565(&C5, &C6)
}

#[test]
fn every_setup_error() {
    let one = [Light::default()];
    let frame = |edit: &dyn Fn(&mut FrameSettings<'_>)| {
        let mut s = settings(&one);
        edit(&mut s);
        Frame::new(&s).err()
    };
    assert_eq!(frame(&|s| s.width = 0), Some(SetupError::BadSize));
    assert_eq!(frame(&|s| s.height = 4097), Some(SetupError::BadSize));
    let five = [Light::default(); MAX_LIGHTS + 1];
    assert_eq!(
        Frame::new(&settings(&five)).err(),
        Some(SetupError::TooManyLights)
    );
    let dark = [Light::default(), Light::new([Coord::ZERO; 3])];
    assert_eq!(
        Frame::new(&settings(&dark)).err(),
        Some(SetupError::ZeroLightDirection(1))
    );
    assert_eq!(
        frame(&|s| s.camera.target = s.camera.eye),
        Some(SetupError::DegenerateCamera)
    );
    assert_eq!(
        frame(&|s| s.camera.up = [Coord::ZERO, Coord::ZERO, Coord::ONE]),
        Some(SetupError::DegenerateCamera)
    );
    assert_eq!(
        frame(&|s| {
            s.camera.projection = Projection::Orthographic {
                view_height: Coord::ZERO,
            }
        }),
        Some(SetupError::BadViewHeight)
    );
    let perspective = |fov: Angle, near: Coord| {
        move |s: &mut FrameSettings<'_>| {
            s.camera.projection = Projection::Perspective { fov_y: fov, near }
        }
    };
    assert_eq!(
        frame(&perspective(Angle::ZERO, Coord::ONE)),
        Some(SetupError::BadFieldOfView)
    );
    assert_eq!(
        frame(&perspective(Angle::from_degrees(180), Coord::ONE)),
        Some(SetupError::BadFieldOfView)
    );
    assert_eq!(
        frame(&perspective(Angle::from_degrees(40), Coord::ZERO)),
        Some(SetupError::BadNear)
    );
    assert_eq!(
        frame(&|s| s.depth_range = [Coord::from_num(4), Coord::from_num(2)]),
        Some(SetupError::ReversedDepthRange)
    );
    assert!(frame(&|_| {}).is_none());
}

const P: i32 = 1 << 24;
static POSITIONS: [Point; 3] = [
    [ObjCoord::ZERO, ObjCoord::ZERO, ObjCoord::ZERO],
    [ObjCoord::from_bits(P), ObjCoord::ZERO, ObjCoord::ZERO],
    [ObjCoord::ZERO, ObjCoord::from_bits(P), ObjCoord::ZERO],
];
static NORMALS: [UnitVec; 3] = [[Unit::ZERO, Unit::ZERO, Unit::ONE]; 3];
static MATERIAL: Material = Material::aluminium();

fn object(triangles: &'static [[u16; 3]], normals: &'static [UnitVec]) -> Object<'static> {
    Object {
        mesh: Mesh {
            positions: &POSITIONS,
            normals,
            triangles,
        },
        transform: Transform::IDENTITY,
        material: &MATERIAL,
        two_sided: false,
    }
}

#[test]
fn every_draw_error() {
    let lights = [Light::default()];
    let frame = Frame::new(&settings(&lights)).unwrap();
    let c8 = Compensation::new(Gamma::lit("2.2"), 255);
    let codes = rgb565();
    let mut bytes = [0u8; 8 * 8 * 2];
    let good = object(&[[0, 1, 2]], &NORMALS);

    let fb = Framebuffer::<Rgb565Be>::new(&mut bytes, 8, 8).unwrap();
    assert_eq!(
        Canvas::new(fb, Compensations::uniform(&c8), None).err(),
        Some(DrawError::CompensationMismatch)
    );
    let fb = Framebuffer::<Rgb565Be>::new(&mut bytes, 8, 8).unwrap();
    let mut canvas = Canvas::new(fb, codes, None).unwrap();
    assert_eq!(
        canvas.draw::<Exact>(&frame, &object(&[[0, 1, 3]], &NORMALS), Shading::Phong),
        Err(DrawError::IndexOutOfRange { triangle: 0 })
    );
    assert_eq!(
        canvas.draw::<Fast>(&frame, &object(&[[0, 1, 2]], &[]), Shading::Gouraud),
        Err(DrawError::MissingNormals)
    );
    // Faceted and Warnock need no vertex normals.
    assert_eq!(
        canvas.draw::<Fast>(&frame, &object(&[[0, 1, 2]], &[]), Shading::Faceted),
        Ok(())
    );
    let mut two = [ViewVertex::EMPTY; 2];
    let mut cached = canvas.with_vertex_cache(&mut two);
    assert_eq!(
        cached.draw::<Exact>(&frame, &good, Shading::Phong),
        Err(DrawError::VertexCacheTooSmall { needed: 3 })
    );

    let fb = Framebuffer::<Rgb565Be>::new(&mut bytes, 8, 7).unwrap();
    let mut short = Canvas::new(fb, codes, None).unwrap();
    assert_eq!(
        short.draw::<Exact>(&frame, &good, Shading::Phong),
        Err(DrawError::SizeMismatch)
    );
    let fb = Framebuffer::<Rgb565Be>::new(&mut bytes, 8, 8).unwrap();
    let mut z = [0u16; 8 * 7];
    let depth = DepthBuffer::new(&mut z, 8, 7).unwrap();
    let mut wrong_depth = Canvas::new(fb, codes, Some(depth)).unwrap();
    assert_eq!(
        wrong_depth.draw::<Exact>(&frame, &good, Shading::Phong),
        Err(DrawError::SizeMismatch)
    );
    let fb = Framebuffer::<Rgb565Be>::new(&mut bytes, 8, 4).unwrap();
    let mut below = Canvas::new(fb, codes, None).unwrap().band(8);
    assert_eq!(
        below.draw::<Exact>(&frame, &good, Shading::Phong),
        Err(DrawError::BandOutsideFrame)
    );
}

/// Phong, orthographic, one light, a constant specular term with `W > 0`: what the RP2040
/// example builds.
#[derive(Clone, Copy)]
struct Lean;
impl Variants for Lean {
    const BUILT: Built = Built {
        perspective: false,
        many_lights: false,
        fresnel: false,
        no_specular: false,
        clipping: false,
        ..Built::phong()
    };
    fn shading(self) -> Shading {
        Shading::Phong
    }
}

/// Every `Unbuilt` reason, through `Canvas::draw` and `Bands::draw`: the draw is refused
/// before anything is written or sent, and the same input with every loop built draws.
#[test]
fn every_not_built_error() {
    static FRESNEL: Material = Material::new(
        [Ratio::lit("0.5"); 3],
        Ratio::lit("0.1"),
        8,
        Reflectance::Fresnel,
    );
    static MATTE: Material = Material::new(
        [Ratio::lit("0.5"); 3],
        Ratio::ZERO,
        8,
        Reflectance::Constant,
    );
    let with = |material: &'static Material| Object {
        material,
        ..object(&[[0, 1, 2]], &NORMALS)
    };
    let one = [Light::default()];
    let two = [Light::default(); 2];
    let ortho = Frame::new(&settings(&one)).unwrap();
    let dark = Frame::new(&settings(&[])).unwrap();
    let lit2 = Frame::new(&settings(&two)).unwrap();
    let mut s = settings(&one);
    s.camera.projection = Projection::Perspective {
        fov_y: Angle::from_degrees(60),
        near: Coord::ONE,
    };
    let persp = Frame::new(&s).unwrap();
    let codes = rgb565();
    let cases: [(&Frame, Object<'_>, Unbuilt); 5] = [
        (&persp, with(&MATERIAL), Unbuilt::Perspective),
        (&dark, with(&MATERIAL), Unbuilt::LightCount),
        (&lit2, with(&MATERIAL), Unbuilt::LightCount),
        (&ortho, with(&FRESNEL), Unbuilt::Fresnel),
        (&ortho, with(&MATTE), Unbuilt::NoSpecular),
    ];
    // (bytes written, or the error) by a whole-frame draw and a banded one.
    fn draw<V: Variants>(
        frame: &Frame,
        object: &Object<'_>,
        codes: Compensations<'_>,
        v: V,
    ) -> (Result<usize, DrawError>, Result<usize, BandsError<()>>) {
        let mut bytes = [0u8; 8 * 8 * 2];
        let fb = Framebuffer::<Rgb565Be>::new(&mut bytes, 8, 8).unwrap();
        let mut canvas = Canvas::new(fb, codes, None).unwrap();
        let whole = canvas.draw::<Fast>(frame, object, v);
        let written = bytes.iter().filter(|&&b| b != 0).count();
        let mut band = [0u8; 8 * 2 * 2];
        let mut sent = 0;
        let banded = Bands::<Rgb565Be>::new(codes, 2, &mut band).draw::<Exact, ()>(
            frame,
            core::slice::from_ref(object),
            v,
            |b| {
                sent += b.pixels.iter().filter(|&&p| p != 0).count() + 1;
                Ok(())
            },
        );
        (whole.map(|()| written), banded.map(|_| sent))
    }
    for (frame, object, why) in &cases {
        let (whole, banded) = draw(frame, object, codes, Lean);
        assert_eq!(whole, Err(DrawError::NotBuilt(*why)), "{why:?}");
        assert_eq!(
            banded,
            Err(BandsError::Draw(DrawError::NotBuilt(*why))),
            "{why:?}"
        );
        // Every loop built: the same input draws (the dark frame with its ambient term).
        let (whole, banded) = draw(frame, object, codes, Shading::Phong);
        assert!(whole.is_ok_and(|n| n > 0), "{why:?}: {whole:?}");
        assert!(banded.is_ok_and(|n| n > 4), "{why:?}: {banded:?}");
    }
    // The model, with every other loop built; and the lean build's own input draws.
    #[derive(Clone, Copy)]
    struct Runtime(Shading);
    impl Variants for Runtime {
        const BUILT: Built = Built::phong();
        fn shading(self) -> Shading {
            self.0
        }
    }
    let good = with(&MATERIAL);
    for m in [Shading::Faceted, Shading::Warnock, Shading::Gouraud] {
        let (whole, banded) = draw(&ortho, &good, codes, Runtime(m));
        assert_eq!(whole, Err(DrawError::NotBuilt(Unbuilt::Model(m))), "{m:?}");
        assert_eq!(
            banded,
            Err(BandsError::Draw(DrawError::NotBuilt(Unbuilt::Model(m))))
        );
    }
    assert!(draw(&ortho, &good, codes, Runtime(Shading::Phong))
        .0
        .is_ok_and(|n| n > 0));
    assert!(draw(&ortho, &good, codes, Lean).0.is_ok_and(|n| n > 0));
    // The messages name what was not built.
    assert_eq!(
        DrawError::<core::convert::Infallible>::NotBuilt(Unbuilt::Perspective).to_string(),
        "the draw's variants do not build perspective frames"
    );
    assert_eq!(
        Unbuilt::Model(Shading::Gouraud).to_string(),
        "the Gouraud model"
    );
}

/// A row index without `Built::row_index` (as the RP2040 example builds: its bands read a
/// vertex cache) is refused before anything is sent; with a vertex cache as well, the cache
/// is used and the draw goes on; with the index built, the same bands draw.
#[test]
fn a_row_index_not_built_is_refused() {
    #[derive(Clone, Copy)]
    struct NoIndex;
    impl Variants for NoIndex {
        const BUILT: Built = Built {
            row_index: false,
            ..Built::phong()
        };
        fn shading(self) -> Shading {
            Shading::Phong
        }
    }
    let codes = rgb565();
    let one = [Light::default()];
    let frame = Frame::new(&settings(&one)).unwrap();
    let objects = [object(&[[0, 1, 2]], &NORMALS)];
    let mut index = [0u16; 16];
    let mut cache = [ViewVertex::EMPTY; 3];
    let mut band = [0u8; 8 * 2 * 2];
    let mut sent = 0;
    let mut bands = Bands::<Rgb565Be>::new(codes, 2, &mut band).with_row_index(&mut index);
    let r = bands.draw::<Fast, ()>(&frame, &objects, NoIndex, |_| {
        sent += 1;
        Ok(())
    });
    assert_eq!(
        r,
        Err(BandsError::Draw(DrawError::NotBuilt(Unbuilt::RowIndex)))
    );
    assert_eq!(sent, 0);
    assert!(bands
        .draw::<Fast, ()>(&frame, &objects, Shading::Phong, |_| Ok(()))
        .is_ok());
    let mut bands = bands.with_vertex_cache(&mut cache);
    assert!(bands
        .draw::<Fast, ()>(&frame, &objects, NoIndex, |_| Ok(()))
        .is_ok());
    assert_eq!(
        Unbuilt::RowIndex.to_string(),
        "the row index of banded draws"
    );
}

/// Without the clipper (`Built::clipping` off, as `Lean`), a triangle past the guard band
/// stops the draw at it, with the triangles before it drawn; the same mesh draws with the
/// clipper, and without the far triangle the picture is the clipper-built draw's.
#[test]
fn clipping_not_built_stops_at_the_triangle() {
    // Scaled by 200: the first triangle spans 2 units (about 5 px of the 8 x 8 frame, 3
    // units high), the second reaches 20 000 units, past the guard band's 28 608 px.
    const Q: i32 = 1 << 24;
    static FAR: [Point; 5] = [
        [ObjCoord::ZERO, ObjCoord::ZERO, ObjCoord::ZERO],
        [ObjCoord::from_bits(Q / 100), ObjCoord::ZERO, ObjCoord::ZERO],
        [ObjCoord::ZERO, ObjCoord::from_bits(Q / 100), ObjCoord::ZERO],
        [
            ObjCoord::from_bits(-100 * Q),
            ObjCoord::ZERO,
            ObjCoord::ZERO,
        ],
        [
            ObjCoord::ZERO,
            ObjCoord::from_bits(-Q / 100),
            ObjCoord::ZERO,
        ],
    ];
    static FAR_NORMALS: [UnitVec; 5] = [[Unit::ZERO, Unit::ZERO, Unit::ONE]; 5];
    let mesh = |triangles: &'static [[u16; 3]]| Object {
        mesh: Mesh {
            positions: &FAR,
            normals: &FAR_NORMALS,
            triangles,
        },
        transform: Transform {
            scale: [Coord::from_num(200); 3],
            ..Transform::IDENTITY
        },
        material: &MATERIAL,
        two_sided: false,
    };
    // (The third triangle, after the far one, is not reached without the clipper.)
    let both = mesh(&[[0, 1, 2], [0, 3, 4], [0, 1, 2]]);
    let near = mesh(&[[0, 1, 2]]);
    let lights = [Light::default()];
    let frame = Frame::new(&settings(&lights)).unwrap();
    let codes = rgb565();
    // The bytes, the draw's result and its counters.
    fn draw<V: Variants>(
        frame: &Frame,
        object: &Object<'_>,
        codes: Compensations<'_>,
        v: V,
    ) -> ([u8; 128], Result<(), DrawError>, Stats) {
        let mut bytes = [0u8; 8 * 8 * 2];
        let fb = Framebuffer::<Rgb565Be>::new(&mut bytes, 8, 8).unwrap();
        let mut canvas = Canvas::new(fb, codes, None).unwrap();
        let result = canvas.draw::<Fast>(frame, object, v);
        let stats = canvas.stats;
        (bytes, result, stats)
    }
    let (stopped, result, stats) = draw(&frame, &both, codes, Lean);
    assert_eq!(result, Err(DrawError::NotBuilt(Unbuilt::Clipping)));
    assert_eq!((stats.triangles, stats.drawn), (2, 1), "{stats:?}");
    let (all, result, stats) = draw(&frame, &both, codes, Shading::Phong);
    assert_eq!(result, Ok(()));
    // (The clipped triangle is a quadrilateral on screen: two pieces.)
    assert_eq!((stats.clipped, stats.drawn), (1, 4), "{stats:?}");
    // (The clipped triangle covers pixels the near one does not.)
    assert_ne!(all, stopped);
    // The near triangle alone: the same pixels as the part drawn before the stop, and as the
    // clipper-built draw's.
    let (lean, result, _) = draw(&frame, &near, codes, Lean);
    assert_eq!(result, Ok(()));
    assert!(lean.iter().any(|&b| b != 0));
    assert_eq!(lean, stopped);
    assert_eq!(lean, draw(&frame, &near, codes, Shading::Phong).0);
    let mut band = [0u8; 8 * 2 * 2];
    let banded = Bands::<Rgb565Be>::new(codes, 2, &mut band).draw::<Fast, ()>(
        &frame,
        core::slice::from_ref(&both),
        Lean,
        |_| Ok(()),
    );
    assert_eq!(
        banded.map(|_| ()),
        Err(BandsError::Draw(DrawError::NotBuilt(Unbuilt::Clipping)))
    );
    assert_eq!(
        DrawError::<core::convert::Infallible>::NotBuilt(Unbuilt::Clipping).to_string(),
        "the draw's variants do not build triangles past the guard band or the near plane"
    );
}

#[test]
fn every_normals_and_buffer_error() {
    let mut scratch = [[0i64; 3]; 3];
    let mut out = [[Unit::ZERO; 3]; 3];
    let tri: [u16; 3] = [0, 1, 2];
    let bad: [u16; 3] = [0, 1, 9];
    let two: [u16; 2] = [0, 1];
    assert_eq!(
        vertex_normals(
            &POSITIONS,
            [&tri[..]].into_iter(),
            NormalMethod::Average,
            &mut scratch[..2],
            &mut out
        ),
        Err(NormalsError::SliceTooShort)
    );
    assert_eq!(
        vertex_normals(
            &POSITIONS,
            [&tri[..], &bad[..]].into_iter(),
            NormalMethod::Area,
            &mut scratch,
            &mut out
        ),
        Err(NormalsError::BadPolygon(1))
    );
    assert_eq!(
        vertex_normals(
            &POSITIONS,
            [&two[..]].into_iter(),
            NormalMethod::Average,
            &mut scratch,
            &mut out
        ),
        Err(NormalsError::BadPolygon(0))
    );
    let mut bytes = [0u8; 8 * 8 * 3 - 1];
    assert_eq!(
        Framebuffer::<Rgb888>::new(&mut bytes, 8, 8).err(),
        Some(BufferTooSmall { needed: 192 })
    );
}
