//! A frame drawn in bands ([`phong::Bands`], [`phong::Canvas::band`]) is the whole-frame
//! picture, bit for bit: every built-in scene and an overlapping two-object scene, every
//! model, both tiers, every pixel format, with and without depth, bands of 1 line up to
//! taller than the frame, with and without a vertex cache, one buffer or two.

mod common;

use phong::{
    Bands, BandsError, BufferTooSmall, Canvas, Compensation, Compensations, DepthBuffer, DrawError,
    Exact, Frame, Framebuffer, Rgb565Be, Shading, ViewVertex,
};
use phong_sim::builtin;
use phong_sim::convert::CoreScene;
use phong_sim::core_render::{render, render_plain, Drawing, TierChoice, VariantChoice};
use phong_sim::scene::{
    primitives, Material, NormalMethod, Object, PixelFormat, Scene, Shading as Model, Transform,
};

/// The demo sphere with a cone through it: depth decides most of the picture.
fn overlapping() -> Scene {
    let mut s = builtin::demo(Model::Phong);
    s.width = 120;
    s.height = 90;
    s.objects.push(Object {
        mesh: primitives::cone(12, true),
        normals: NormalMethod::Average,
        transform: Transform {
            scale: [0.6, 0.9, 0.6],
            rotate_deg: [70.0, 10.0, 0.0],
            translate: [0.4, -0.1, 0.3],
        },
        material: Material {
            color: [0.3, 0.5, 0.9],
            ..builtin::metal([0.0; 3])
        },
        two_sided: false,
    });
    s
}

fn scenes() -> Vec<(String, Scene)> {
    let mut v: Vec<(String, Scene)> = builtin::scenes()
        .into_iter()
        .map(|(n, s)| (n.to_string(), s))
        .collect();
    v.push(("overlapping".into(), overlapping()));
    v
}

#[test]
fn bands_give_the_whole_frame_picture() {
    // Band heights cycled over the cases: a line, odd heights, the micro:bit's, more than
    // the frame.
    let heights = [1u16, 7, 24, 5, 13, 500];
    let mut case = 0usize;
    let mut failures = Vec::new();
    for (name, scene, core) in common::every_model_and_format(scenes()) {
        let (model, format) = (scene.shading, scene.pixel_format);
        for tier in [TierChoice::Exact, TierChoice::Fast] {
            for depth in [true, false] {
                let whole = Drawing {
                    depth,
                    cache: true,
                    index: false,
                    bands: None,
                    two_buffers: false,
                    loop_choice: true,
                    diffuse: false,
                    scratch: false,
                    variants: VariantChoice::Runtime,
                };
                let (want, ws) = render_plain(&scene, &core, tier, whole).unwrap();
                if depth {
                    // The plain whole-frame draw is the simulator's (and the goldens').
                    let img = render(&scene, &core, tier).unwrap();
                    assert_eq!(img.codes, want, "{name}: plain draw differs");
                }
                case += 1;
                let how = Drawing {
                    depth,
                    cache: case % 3 == 1,
                    index: case % 3 == 2,
                    bands: Some(heights[case % heights.len()]),
                    two_buffers: case.is_multiple_of(2),
                    // Against the whole frame's draw with the loop choice on.
                    loop_choice: case % 4 != 3,
                    // Every other one with the plain loop's colour table.
                    diffuse: case % 2 == 1,
                    // One in three with the clipper's scratch.
                    scratch: case.is_multiple_of(3),
                    // Two in five with the model's loops alone (`phong::only`).
                    variants: if case % 5 < 2 {
                        VariantChoice::Only
                    } else {
                        VariantChoice::Runtime
                    },
                };
                let (got, bs) = render_plain(&scene, &core, tier, how).unwrap();
                let label = format!("{name} {model:?} {format:?} {tier:?} {how:?}");
                if got != want {
                    let first = got.iter().zip(&want).position(|(a, b)| a != b);
                    failures.push(format!("{label}: first differing pixel {first:?}"));
                }
                // Each pixel is shaded (or hidden) in exactly one band.
                if (bs.pixels, bs.hidden, bs.spans) != (ws.pixels, ws.hidden, ws.spans) {
                    failures.push(format!("{label}: counters {bs:?} vs {ws:?}"));
                }
                if how.cache && bs.vertices != ws.vertices {
                    failures.push(format!("{label}: vertices transformed per band"));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn triangles_outside_a_band_are_skipped_and_counted() {
    let scene = builtin::demo(Model::Phong);
    let core = CoreScene::new(&scene).unwrap();
    let how = |bands| Drawing {
        depth: true,
        cache: true,
        index: false,
        bands,
        two_buffers: false,
        loop_choice: true,
        diffuse: true,
        scratch: false,
        variants: VariantChoice::Runtime,
    };
    let (_, whole) = render_plain(&scene, &core, TierChoice::Fast, how(None)).unwrap();
    let (_, banded) = render_plain(&scene, &core, TierChoice::Fast, how(Some(24))).unwrap();
    assert_eq!(whole.outside_band, 0);
    // 10 bands of the 240-line frame: each looks at every triangle once.
    assert_eq!(banded.triangles, 10 * whole.triangles);
    assert!(banded.outside_band > 0);
    // A triangle crossing bands is set up once in each band it reaches.
    assert!(banded.drawn > whole.drawn);

    // The row index: the same picture; culled triangles are looked at once, then skipped.
    let indexed = Drawing {
        cache: false,
        index: true,
        ..how(Some(24))
    };
    let (_, ix) = render_plain(&scene, &core, TierChoice::Fast, indexed).unwrap();
    assert_eq!((ix.drawn, ix.pixels), (banded.drawn, banded.pixels));
    assert_eq!(ix.culled_back, whole.culled_back);
    assert_eq!(
        ix.culled_back + ix.outside_band,
        banded.culled_back + banded.outside_band
    );
}

/// The inputs of the error tests: a frame and the demo sphere.
struct Fixture {
    frame: Frame,
    c5: Compensation,
    c6: Compensation,
    core: CoreScene,
}

fn fixture() -> Fixture {
    let mut scene = builtin::demo(Model::Phong);
    scene.width = 32;
    scene.height = 20;
    scene.pixel_format = PixelFormat::Rgb565;
    let core = CoreScene::new(&scene).unwrap();
    Fixture {
        frame: Frame::new(&core.settings()).unwrap(),
        c5: Compensation::new(core.gamma, 31),
        c6: Compensation::new(core.gamma, 63),
        core,
    }
}

#[test]
fn a_band_canvas_checks_its_rows() {
    let f = fixture();
    let codes = Compensations::rgb565(&f.c5, &f.c6);
    let object = f.core.objects[0].as_object();
    let mut bytes = vec![0u8; Framebuffer::<Rgb565Be>::bytes(32, 20)];
    let mut draw = |rows: u16, band: Option<u16>, depth: Option<(u16, u16)>| {
        let fb = Framebuffer::<Rgb565Be>::new(&mut bytes, 32, rows).unwrap();
        let mut z = vec![0u16; 32 * 20];
        let depth = depth.map(|(w, h)| DepthBuffer::new(&mut z, w, h).unwrap());
        let canvas = Canvas::new(fb, codes, depth).unwrap();
        let mut canvas = match band {
            Some(y) => canvas.band(y),
            None => canvas,
        };
        canvas.draw::<Exact>(&f.frame, &object, Shading::Phong)
    };
    // A short target is a band only when asked for.
    assert_eq!(draw(8, None, None), Err(DrawError::SizeMismatch));
    assert_eq!(draw(8, Some(0), None), Ok(()));
    assert_eq!(draw(8, Some(16), Some((32, 4))), Ok(()));
    // The last band is cut at the frame's bottom: its depth buffer has the rows drawn.
    assert_eq!(
        draw(8, Some(16), Some((32, 8))),
        Err(DrawError::SizeMismatch)
    );
    assert_eq!(draw(8, Some(20), None), Err(DrawError::BandOutsideFrame));
    assert_eq!(
        draw(8, Some(u16::MAX), None),
        Err(DrawError::BandOutsideFrame)
    );
}

#[test]
fn bands_refuse_bad_memory_before_sending_anything() {
    let f = fixture();
    let codes = Compensations::rgb565(&f.c5, &f.c6);
    let objects = [f.core.objects[0].as_object()];
    let band_bytes = Framebuffer::<Rgb565Be>::bytes(32, 8);
    let sent = std::cell::Cell::new(0);
    let run = |pixels: usize, rows: u16, depth: usize, cache: Option<usize>| {
        let mut px = vec![0u8; pixels];
        let mut z = vec![0u16; depth];
        let mut v = vec![ViewVertex::EMPTY; cache.unwrap_or(0)];
        let mut b = Bands::<Rgb565Be>::new(codes, rows, &mut px).with_depth(&mut z);
        if cache.is_some() {
            b = b.with_vertex_cache(&mut v);
        }
        b.draw::<Exact, ()>(&f.frame, &objects, Shading::Phong, |_| {
            sent.set(sent.get() + 1);
            Ok(())
        })
        .map(|_| ())
    };
    let n = objects[0].mesh.positions.len();
    assert_eq!(run(band_bytes, 0, 256, None), Err(BandsError::NoRows));
    assert_eq!(
        run(band_bytes - 1, 8, 256, None),
        Err(BandsError::Buffer(BufferTooSmall { needed: band_bytes }))
    );
    assert_eq!(
        run(band_bytes, 8, 255, None),
        Err(BandsError::Depth(BufferTooSmall { needed: 256 }))
    );
    assert_eq!(
        run(band_bytes, 8, 256, Some(n - 1)),
        Err(BandsError::Draw(DrawError::VertexCacheTooSmall {
            needed: n
        }))
    );
    let mut px = vec![0u8; band_bytes];
    let tris = objects[0].mesh.triangles.len();
    // A 20-line frame: a byte a vertex, two to an entry.
    let needed = Bands::<Rgb565Be>::row_index_len_for(20, n, tris);
    assert_eq!(
        needed,
        n.div_ceil(2) + 2 * tris.div_ceil(16) + tris.div_ceil(8)
    );
    assert_eq!(
        Bands::<Rgb565Be>::row_index_len_for(255, n, tris),
        Bands::<Rgb565Be>::row_index_len(n, tris)
    );
    assert_eq!(
        Bands::<Rgb565Be>::row_index_len(n, tris),
        n + 2 * tris.div_ceil(16) + tris.div_ceil(8)
    );
    let mut ix = vec![0u16; needed - 1];
    let r = Bands::<Rgb565Be>::new(codes, 8, &mut px)
        .with_row_index(&mut ix)
        .draw::<Exact, ()>(&f.frame, &objects, Shading::Phong, |_| Ok(()));
    assert_eq!(r, Err(BandsError::Index(BufferTooSmall { needed })));
    assert_eq!(sent.get(), 0);
    // 20 lines in bands of 8: 8, 8 and 4.
    assert_eq!(run(band_bytes, 8, 256, Some(n)), Ok(()));
    assert_eq!(sent.get(), 3);
}

/// The row index holds a vertex's line in a byte up to 254 lines and in two beyond: frames
/// either side of that height, drawn in bands with an index of `row_index_len_for`'s size,
/// are the whole-frame picture.
#[test]
fn a_row_index_of_either_width_gives_the_whole_frame_picture() {
    for height in [254u32, 255, 300] {
        let mut scene = overlapping();
        (scene.width, scene.height) = (64, height);
        let core = CoreScene::new(&scene).unwrap();
        let whole = Drawing {
            depth: true,
            cache: true,
            index: false,
            bands: None,
            two_buffers: false,
            loop_choice: true,
            diffuse: false,
            scratch: false,
            variants: VariantChoice::Runtime,
        };
        let (want, ws) = render_plain(&scene, &core, TierChoice::Fast, whole).unwrap();
        for rows in [7u16, 24] {
            let banded = Drawing {
                cache: false,
                index: true,
                bands: Some(rows),
                diffuse: rows == 24,
                scratch: false,
                ..whole
            };
            let (got, bs) = render_plain(&scene, &core, TierChoice::Fast, banded).unwrap();
            assert!(
                got == want,
                "{height} lines, bands of {rows}: picture differs"
            );
            assert_eq!(
                (bs.pixels, bs.spans),
                (ws.pixels, ws.spans),
                "{height} {rows}"
            );
        }
    }
}

#[test]
fn a_send_error_stops_the_frame() {
    let f = fixture();
    let codes = Compensations::rgb565(&f.c5, &f.c6);
    let objects = [f.core.objects[0].as_object()];
    let mut px = vec![0u8; Framebuffer::<Rgb565Be>::bytes(32, 4)];
    let mut bands = Bands::<Rgb565Be>::new(codes, 4, &mut px);
    let mut seen = Vec::new();
    let r = bands.draw::<Exact, &str>(&f.frame, &objects, Shading::Phong, |b| {
        seen.push((b.index, b.first_row, b.rows));
        if b.index == 1 {
            Err("spi")
        } else {
            Ok(())
        }
    });
    assert_eq!(r, Err(BandsError::Send("spi")));
    assert_eq!(seen, [(0, 0, 4), (1, 4, 4)]);
    assert_eq!(
        BandsError::<&str>::Send("spi").to_string(),
        "sending a band failed: spi"
    );
}
