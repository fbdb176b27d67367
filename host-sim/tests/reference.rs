//! Tests of the f64 reference renderer (`phong_sim::reference`) on small scenes built directly
//! as `Scene` values.
#![allow(clippy::float_arithmetic, reason = "the reference is f64 by design")]
#![allow(missing_docs, reason = "tests")]

use phong::trace::TriangleTrace;
use phong_sim::reference::{
    output, raster, reference_coverage, render, render_on, CoreCoverage, DrawnTriangle, RefImage,
};
use phong_sim::scene::{
    Camera, Corner, Light, Material, Mesh, NormalMethod, Object, PixelFormat, Projection,
    Reflectance, Scene, Shading, Transform,
};

// ---------------------------------------------------------------------------------------------
// Scene building

fn ortho(view_height: f64) -> Camera {
    Camera {
        eye: [0.0, 0.0, 10.0],
        target: [0.0, 0.0, 0.0],
        up: [0.0, 1.0, 0.0],
        projection: Projection::Orthographic { view_height },
    }
}

/// Eye at the origin looking down -z: view space is world space.
fn persp(fov_y_deg: f64, near: f64) -> Camera {
    Camera {
        eye: [0.0, 0.0, 0.0],
        target: [0.0, 0.0, -1.0],
        up: [0.0, 1.0, 0.0],
        projection: Projection::Perspective { fov_y_deg, near },
    }
}

fn material(color: [f64; 3]) -> Material {
    Material {
        color,
        specular: 0.0,
        exponent: 1,
        reflectance: Reflectance::Constant,
    }
}

fn scene(width: u32, height: u32, camera: Camera, shading: Shading) -> Scene {
    Scene {
        source: None,
        width,
        height,
        pixel_format: PixelFormat::Rgb888,
        background: [0, 0, 0],
        shading,
        camera,
        lights: vec![Light {
            direction: [0.0, 0.0, 1.0],
            intensity: 1.0,
        }],
        ambient: 0.1,
        gamma: 1.0,
        objects: Vec::new(),
    }
}

/// A mesh of the given polygons (position indices, no normals).
fn mesh(positions: &[[f64; 3]], faces: &[&[u32]]) -> Mesh {
    Mesh {
        positions: positions.to_vec(),
        normals: Vec::new(),
        faces: faces
            .iter()
            .map(|f| f.iter().map(|&v| Corner { v, n: None }).collect())
            .collect(),
    }
}

fn object(mesh: Mesh, color: [f64; 3]) -> Object {
    Object {
        mesh,
        normals: NormalMethod::Average,
        transform: Transform::default(),
        material: material(color),
        two_sided: false,
    }
}

/// With a 10 x 10 orthographic image of view height 10 (1 px per unit, centre (5, 5)), the
/// world point that lands on screen point `(sx, sy)` at depth `z`.
fn at(sx: f64, sy: f64, z: f64) -> [f64; 3] {
    [sx - 5.0, 5.0 - sy, z]
}

fn covered_set(img: &RefImage) -> Vec<(u32, u32)> {
    let mut out = Vec::new();
    for y in 0..img.height {
        for x in 0..img.width {
            if img.covered[img.index(x, y)] {
                out.push((x, y));
            }
        }
    }
    out
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

// ---------------------------------------------------------------------------------------------
// Coverage

#[test]
fn shared_diagonal_through_pixel_centres_is_covered_exactly_once() {
    // A square from (0.5, 0.5) to (8.5, 8.5), split along either diagonal; both diagonals run
    // through pixel centres.
    let (a, b, c, d) = ([0.5, 0.5], [8.5, 0.5], [8.5, 8.5], [0.5, 8.5]);
    let splits = [[[a, b, c], [a, c, d]], [[a, b, d], [b, c, d]]];
    for tris in splits {
        for flip in [false, true] {
            let tris = tris.map(|t| if flip { [t[0], t[2], t[1]] } else { t });
            for y in 0..10 {
                for x in 0..10 {
                    let p = raster::pixel_centre(x, y);
                    let n = tris.iter().filter(|t| raster::covers(t, p)).count();
                    // Top (y = 0.5) and left (x = 0.5) edges are in, right and bottom out.
                    let want = usize::from(x < 8 && y < 8);
                    assert_eq!(n, want, "pixel ({x}, {y}), flip {flip}");
                }
            }
        }
    }
}

#[test]
fn shared_edges_at_arbitrary_coordinates_never_overlap_or_crack() {
    // A fan of triangles around an interior point, with coordinates that are not dyadic; every
    // pixel centre strictly inside the outer polygon is covered exactly once.
    let centre = [5.1, 4.9];
    let ring: Vec<[f64; 2]> = (0..7)
        .map(|k| {
            let a = f64::from(k) * std::f64::consts::TAU / 7.0 + 0.3;
            [5.0 + 4.3 * a.cos(), 5.0 + 4.1 * a.sin()]
        })
        .collect();
    let tris: Vec<[[f64; 2]; 3]> = (0..7)
        .map(|k| [centre, ring[k], ring[(k + 1) % 7]])
        .collect();
    let mut inside = 0;
    for y in 0..10 {
        for x in 0..10 {
            let p = raster::pixel_centre(x, y);
            let n = tris.iter().filter(|t| raster::covers(t, p)).count();
            assert!(n <= 1, "pixel ({x}, {y}) covered {n} times");
            // Strictly inside the ring polygon (counter-clockwise in y-down terms: all edge
            // functions of the ring's edges positive).
            let strictly_inside =
                (0..7).all(|k| raster::edge(ring[k], ring[(k + 1) % 7], p) > 1e-9);
            if strictly_inside {
                inside += 1;
                assert_eq!(n, 1, "pixel ({x}, {y}) inside but covered {n} times");
            }
        }
    }
    assert!(inside > 30);
}

#[test]
fn top_left_rule_cases() {
    // Upper-left half of the square (2.5, 2.5)-(6.5, 6.5): a top edge (y = 2.5), a left edge
    // (x = 2.5) and the hypotenuse x + y = 9, a right edge for this triangle.
    let upper = [[2.5, 2.5], [6.5, 2.5], [2.5, 6.5]];
    // Lower-right half: a right edge (x = 6.5), a bottom edge (y = 6.5) and the same
    // hypotenuse, a left edge for this one.
    let lower = [[6.5, 2.5], [6.5, 6.5], [2.5, 6.5]];
    let cov = |t: &[[f64; 2]; 3], x, y| raster::covers(t, raster::pixel_centre(x, y));
    assert!(cov(&upper, 2, 2), "top-left vertex");
    assert!(cov(&upper, 4, 2), "on the top edge");
    assert!(cov(&upper, 2, 4), "on the left edge");
    assert!(cov(&upper, 3, 4), "inside");
    assert!(
        !cov(&upper, 4, 4),
        "on the hypotenuse, a right edge of `upper`"
    );
    assert!(!cov(&upper, 6, 2), "the top-right vertex");
    assert!(
        cov(&lower, 4, 4),
        "on the hypotenuse, a left edge of `lower`"
    );
    assert!(!cov(&lower, 6, 4), "on the right edge");
    assert!(!cov(&lower, 4, 6), "on the bottom edge");
    assert!(!cov(&lower, 6, 6), "the bottom-right vertex");
    assert!(cov(&lower, 5, 4), "inside");
    // Both windings give the same coverage.
    for t in [upper, lower] {
        let r = [t[0], t[2], t[1]];
        for y in 0..10 {
            for x in 0..10 {
                assert_eq!(cov(&t, x, y), cov(&r, x, y));
            }
        }
    }
    // A degenerate triangle covers nothing, even on its line.
    assert!(!cov(&[[0.5, 0.5], [4.5, 4.5], [8.5, 8.5]], 2, 2));
}

#[test]
fn exact_orientation_near_collinear() {
    use std::cmp::Ordering;
    // Points whose naive floating-point edge function has the wrong sign or rounds to zero
    // (checked against exact rational arithmetic when the test was written).
    let u = 2f64.powi(-53);
    let a = [0.5 + 41.0 * u, 0.5 + 48.0 * u];
    let naive = (12.0 - a[0]) * (24.0 - a[1]) - (12.0 - a[1]) * (24.0 - a[0]);
    assert!(naive < 0.0, "the premise: naive evaluation says clockwise");
    assert_eq!(
        raster::orient(a, [12.0, 12.0], [24.0, 24.0]),
        Ordering::Greater
    );
    assert_eq!(
        raster::orient([24.0, 24.0], [12.0, 12.0], a),
        Ordering::Less
    );
    let p = [0.5, 0.5 + u * 2.0];
    assert_eq!(
        raster::edge([12.0, 12.0], [24.0, 24.0], p),
        0.0,
        "the premise"
    );
    assert_eq!(
        raster::orient([12.0, 12.0], [24.0, 24.0], p),
        Ordering::Greater
    );
    let p = [0.1 + 0.2, 0.3]; // 0.30000000000000004 vs 0.3
    assert_eq!(raster::orient([0.0, 0.0], [1.0, 1.0], p), Ordering::Less);
    assert_eq!(
        raster::orient([0.0, 0.0], [3.0, 3.0], [1.5, 1.5]),
        Ordering::Equal
    );
    // Antisymmetry on a shared edge.
    for &(u, v, q) in &[
        ([0.1, 0.7], [9.3, 3.3], [4.7, 2.14]),
        (
            [1.0 / 3.0, 2.0 / 3.0],
            [7.0 / 3.0, 11.0 / 3.0],
            [4.0 / 3.0, 5.0 / 3.0],
        ),
    ] {
        assert_eq!(raster::orient(u, v, q), raster::orient(v, u, q).reverse());
    }
}

#[test]
fn square_of_two_triangles_covers_top_left_inclusive_pixels() {
    // The rectangle (2.5, 2.5)-(7.5, 8.5) on screen, one quad fanned into two triangles: its
    // top and left edges run through pixel centres and are in, its right and bottom are out.
    let mut s = scene(10, 10, ortho(10.0), Shading::Faceted);
    let pos = [
        at(2.5, 2.5, 0.0),
        at(2.5, 8.5, 0.0),
        at(7.5, 8.5, 0.0),
        at(7.5, 2.5, 0.0),
    ];
    s.objects
        .push(object(mesh(&pos, &[&[0, 1, 2, 3]]), [0.5; 3]));
    let img = render(&s);
    let want: Vec<(u32, u32)> = (2..8).flat_map(|y| (2..7).map(move |x| (x, y))).collect();
    assert_eq!(covered_set(&img), want);
}

// ---------------------------------------------------------------------------------------------
// Shading

/// A UV sphere of radius 1 with its poles on the z axis, counter-clockwise seen from outside,
/// with analytic normals (the `file` method).
fn sphere(rings: u32, segments: u32) -> Mesh {
    let mut positions = vec![[0.0, 0.0, 1.0]];
    for i in 1..rings {
        let t = f64::from(i) * std::f64::consts::PI / f64::from(rings);
        for k in 0..segments {
            let p = f64::from(k) * std::f64::consts::TAU / f64::from(segments);
            positions.push([t.sin() * p.cos(), t.sin() * p.sin(), t.cos()]);
        }
    }
    positions.push([0.0, 0.0, -1.0]);
    let bottom = positions.len() as u32 - 1;
    let r = |i: u32, k: u32| 1 + (i - 1) * segments + k % segments;
    let mut faces: Vec<Vec<u32>> = Vec::new();
    for k in 0..segments {
        faces.push(vec![0, r(1, k), r(1, k + 1)]);
        for i in 1..rings - 1 {
            faces.push(vec![r(i, k), r(i + 1, k), r(i + 1, k + 1), r(i, k + 1)]);
        }
        faces.push(vec![r(rings - 1, k), bottom, r(rings - 1, k + 1)]);
    }
    // Every face faces outward.
    for f in &faces {
        let p: Vec<[f64; 3]> = f.iter().map(|&v| positions[v as usize]).collect();
        let e1 = [p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]];
        let e2 = [p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]];
        let n = [
            e1[1] * e2[2] - e1[2] * e2[1],
            e1[2] * e2[0] - e1[0] * e2[2],
            e1[0] * e2[1] - e1[1] * e2[0],
        ];
        assert!(n[0] * p[0][0] + n[1] * p[0][1] + n[2] * p[0][2] > 0.0);
    }
    Mesh {
        normals: positions.clone(),
        faces: faces
            .iter()
            .map(|f| f.iter().map(|&v| Corner { v, n: Some(v) }).collect())
            .collect(),
        positions,
    }
}

#[test]
fn unit_sphere_centre_pixel_matches_hand_computation() {
    // The pole (0, 0, 1) faces the eye and lands exactly on the centre of pixel (16, 16).
    let mut s = scene(33, 33, ortho(2.4), Shading::Phong);
    s.lights = vec![Light {
        direction: [1.0, 1.0, 1.0],
        intensity: 1.0,
    }];
    s.ambient = 0.1;
    let mut o = object(sphere(8, 16), [0.5; 3]);
    o.normals = NormalMethod::File;
    o.material.specular = 0.3;
    o.material.exponent = 4;
    s.objects.push(o);
    let img = render(&s);
    let i = img.index(16, 16);
    assert!(img.covered[i]);
    // N = V = (0, 0, 1), L = (1, 1, 1)/sqrt 3: N.L = 1/sqrt 3, R = (-1, -1, 1)/sqrt 3,
    // R.V = 1/sqrt 3, so S = 0.5 * 0.1 + 0.5/sqrt 3 + 0.3 (1/sqrt 3)^4 = 0.372008467928...
    let want = 0.05 + 0.5 / 3f64.sqrt() + 0.3 / 9.0;
    assert!(close(want, 0.372_008_467_928_146, 1e-12));
    for c in img.shade[i] {
        assert!(close(c, want, 1e-12), "{c} vs {want}");
    }
    // round(0.372008... * 255) = round(94.862) = 95 at gamma 1.
    assert_eq!(img.codes[i], [95; 3]);
    // Gamma 2.2: round(0.372008^(1/2.2) * 255) = round(162.69) = 163.
    s.gamma = 2.2;
    assert_eq!(render(&s).codes[i], [163; 3]);
    // The corner is background.
    assert!(!img.covered[0]);
    assert_eq!(img.codes[0], [0; 3]);
}

#[test]
fn gray8_takes_luminance_of_unclamped_shade() {
    let mut s = scene(10, 10, ortho(10.0), Shading::Faceted);
    s.pixel_format = PixelFormat::Gray8;
    s.ambient = 0.0;
    s.lights = vec![Light {
        direction: [0.0, 0.0, 1.0],
        intensity: 3.0,
    }];
    let pos = [at(1.0, 1.0, 0.0), at(1.0, 9.0, 0.0), at(9.0, 9.0, 0.0)];
    s.objects
        .push(object(mesh(&pos, &[&[0, 1, 2]]), [1.0, 0.0, 0.0]));
    for shading in [Shading::Faceted, Shading::Gouraud, Shading::Phong] {
        s.shading = shading;
        let img = render(&s);
        let i = img.index(2, 7);
        // S = (3, 0, 0): luminance 0.6378 (clamping first would give 0.2126).
        assert!(close(img.shade[i][0], 0.6378, 1e-12), "{shading:?}");
        assert_eq!(img.codes[i], [163; 3], "{shading:?}"); // round(162.639)
    }
    s.lights[0].intensity = 10.0;
    assert_eq!(render(&s).codes[s.width as usize * 7 + 2], [255; 3]);
}

#[test]
fn zero_normals_shade_ambient_only() {
    let mut s = scene(10, 10, ortho(10.0), Shading::Phong);
    s.ambient = 0.25;
    let pos = [at(1.0, 1.0, 0.0), at(1.0, 9.0, 0.0), at(9.0, 9.0, 0.0)];
    let mut m = mesh(&pos, &[&[0, 1, 2]]);
    m.normals = vec![[0.0; 3]];
    for f in &mut m.faces {
        for c in f.iter_mut() {
            c.n = Some(0);
        }
    }
    let mut o = object(m, [0.8, 0.4, 0.2]);
    o.normals = NormalMethod::File;
    s.objects.push(o);
    for shading in [Shading::Gouraud, Shading::Phong] {
        s.shading = shading;
        let img = render(&s);
        let sh = img.shade[img.index(2, 7)];
        for (c, cp) in sh.iter().zip([0.8, 0.4, 0.2]) {
            assert!(close(*c, cp * 0.25, 1e-12), "{shading:?}: {sh:?}");
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Output

#[test]
fn gamma_codes_round_half_up() {
    assert_eq!(output::round_half_up(2.5), 3.0);
    assert_eq!(output::round_half_up(126.5), 127.0);
    assert_eq!(output::round_half_up(0.499_999_999_999_999_94), 0.0);
    assert_eq!(output::encode(0.5, 1.0, 255), 128); // 127.5
    let c = 126.5 / 255.0;
    assert_eq!(c * 255.0, 126.5); // the premise: an exact half
    assert_eq!(output::encode(c, 1.0, 255), 127); // half-to-even would give 126
    assert_eq!(output::encode(0.25, 2.0, 63), 32); // 0.5 * 63 = 31.5
    assert_eq!(output::encode(0.25, 2.0, 31), 16); // 15.5
    assert_eq!(output::encode(0.0, 2.2, 255), 0);
    assert_eq!(output::encode(1.0, 2.2, 31), 31);
    assert_eq!(output::encode(7.0, 2.2, 63), 63);
    assert_eq!(output::encode(-1.0, 2.2, 63), 0);
    assert_eq!(output::encode(f64::NAN, 2.2, 63), 0);

    // End to end: a flat S of exactly 126.5 / 255 (no lights, Cp = 1).
    let mut s = scene(10, 10, ortho(10.0), Shading::Faceted);
    s.lights.clear();
    s.ambient = c;
    let pos = [at(1.0, 1.0, 0.0), at(1.0, 9.0, 0.0), at(9.0, 9.0, 0.0)];
    s.objects.push(object(mesh(&pos, &[&[0, 1, 2]]), [1.0; 3]));
    let img = render(&s);
    assert_eq!(img.codes[img.index(2, 7)], [127; 3]);
    // rgb565: 0.25 at gamma 2 is 0.5: red and blue 15.5 -> 16, green 31.5 -> 32.
    s.pixel_format = PixelFormat::Rgb565;
    s.gamma = 2.0;
    s.ambient = 0.25;
    let img = render(&s);
    assert_eq!(img.codes[img.index(2, 7)], [16, 32, 16]);
}

#[test]
fn background_codes_per_format() {
    let mut s = scene(4, 3, ortho(10.0), Shading::Phong);
    s.background = [0xFF, 0x84, 0x13];
    s.pixel_format = PixelFormat::Rgb565;
    let img = render(&s);
    assert_eq!(img.codes.len(), 12);
    assert!(img.codes.iter().all(|&c| c == [31, 33, 2]));
    assert!(img.covered.iter().all(|&c| !c));
    s.pixel_format = PixelFormat::Rgb888;
    assert!(render(&s).codes.iter().all(|&c| c == [0xFF, 0x84, 0x13]));
    s.pixel_format = PixelFormat::Gray8;
    assert!(render(&s).codes.iter().all(|&c| c == [0xFF; 3]));
    assert_eq!(
        output::background_codes([7, 3, 200], PixelFormat::Rgb565),
        [0, 0, 25]
    );
}

// ---------------------------------------------------------------------------------------------
// Depth, culling, clipping

fn two_triangle_scene(camera: Camera, z_first: f64, z_second: f64) -> Scene {
    let mut s = scene(10, 10, camera, Shading::Faceted);
    let tri = |z: f64| [at(1.0, 1.0, z), at(1.0, 9.0, z), at(9.0, 9.0, z)];
    s.objects
        .push(object(mesh(&tri(z_first), &[&[0, 1, 2]]), [1.0, 0.0, 0.0]));
    s.objects
        .push(object(mesh(&tri(z_second), &[&[0, 1, 2]]), [0.0, 1.0, 0.0]));
    s
}

#[test]
fn depth_ties_keep_the_first_drawn() {
    let red = |img: &RefImage| {
        let c = img.codes[img.index(2, 7)];
        assert!(c[0] > 0 && c[1] == 0 || c[1] > 0 && c[0] == 0);
        c[0] > 0
    };
    // Orthographic: a tie keeps the first; a strictly nearer (larger z) second wins.
    assert!(red(&render(&two_triangle_scene(ortho(10.0), 0.0, 0.0))));
    assert!(!red(&render(&two_triangle_scene(ortho(10.0), 0.0, 0.5))));
    assert!(red(&render(&two_triangle_scene(ortho(10.0), 0.0, -0.5))));
    // Same within one object: faces in file order.
    let mut s = scene(10, 10, ortho(10.0), Shading::Faceted);
    let pos = [at(1.0, 1.0, 0.0), at(1.0, 9.0, 0.0), at(9.0, 9.0, 0.0)];
    let o = object(mesh(&pos, &[&[0, 1, 2], &[1, 2, 0]]), [1.0; 3]);
    s.objects.push(o);
    let cov = reference_coverage(&s);
    let i = 7 * 10 + 2;
    assert_eq!(cov.owner[i], 0);
    assert_eq!(cov.triangles.len(), 2);
    // Perspective (1/z): the tie again keeps the first, the nearer (z = -3 vs -4) wins.
    let cam = persp(60.0, 0.5);
    let tri_scene = |z1: f64, z2: f64| {
        let mut s = two_triangle_scene(cam, z1, z2);
        for o in &mut s.objects {
            for p in &mut o.mesh.positions {
                // Scale x, y so the triangle stays in view at these depths.
                p[0] *= 0.3;
                p[1] *= 0.3;
            }
        }
        s
    };
    assert!(red(&render(&tri_scene(-4.0, -4.0))));
    assert!(!red(&render(&tri_scene(-4.0, -3.0))));
    assert!(red(&render(&tri_scene(-3.0, -4.0))));
}

#[test]
fn back_faces_are_culled_unless_two_sided() {
    let mut s = scene(10, 10, ortho(10.0), Shading::Faceted);
    s.lights = vec![Light {
        direction: [0.0, 0.0, 1.0],
        intensity: 1.0,
    }];
    s.ambient = 0.1;
    // Clockwise seen from the eye: a back face.
    let pos = [at(1.0, 1.0, 0.0), at(9.0, 9.0, 0.0), at(1.0, 9.0, 0.0)];
    s.objects.push(object(mesh(&pos, &[&[0, 1, 2]]), [0.5; 3]));
    assert!(covered_set(&render(&s)).is_empty());
    s.objects[0].two_sided = true;
    for shading in [Shading::Faceted, Shading::Gouraud, Shading::Phong] {
        s.shading = shading;
        let img = render(&s);
        assert!(!covered_set(&img).is_empty());
        // The negated normals face the eye and the light: 0.5 * 0.1 + 0.5 * 1.
        let sh = img.shade[img.index(2, 7)];
        assert!(close(sh[0], 0.55, 1e-12), "{shading:?}: {sh:?}");
    }
    // A front face lit from behind: ambient only.
    let mut s = scene(10, 10, ortho(10.0), Shading::Phong);
    s.lights = vec![Light {
        direction: [0.0, 0.0, -1.0],
        intensity: 1.0,
    }];
    let pos = [at(1.0, 1.0, 0.0), at(1.0, 9.0, 0.0), at(9.0, 9.0, 0.0)];
    s.objects.push(object(mesh(&pos, &[&[0, 1, 2]]), [0.5; 3]));
    s.objects[0].two_sided = true;
    let img = render(&s);
    assert!(close(img.shade[img.index(2, 7)][0], 0.05, 1e-12));
}

#[test]
fn perspective_near_clipping_covers_the_clipped_part() {
    // Eye at the origin looking down -z, near = 1. The triangle's apex C is behind the eye;
    // the near plane cuts B-C and C-A at their midpoints (t = 0.5 exactly).
    let a = [-1.0, -0.5, -3.0];
    let b = [1.0, -0.5, -3.0];
    let c = [0.0, 1.0, 1.0];
    let i_bc = [0.5, 0.25, -1.0];
    let i_ca = [-0.5, 0.25, -1.0];
    let mut s = scene(64, 64, persp(90.0, 1.0), Shading::Phong);
    s.objects
        .push(object(mesh(&[a, b, c], &[&[0, 1, 2]]), [0.5; 3]));
    let clipped = render(&s);
    // The same quad, clipped by hand: A, B, I_bc, I_ca (fanned from A just as the clipper
    // fans its output).
    let mut q = s.clone();
    q.objects[0] = object(mesh(&[a, b, i_bc, i_ca], &[&[0, 1, 2, 3]]), [0.5; 3]);
    let by_hand = render(&q);
    let set = covered_set(&clipped);
    assert!(set.len() > 300, "{}", set.len());
    assert_eq!(set, covered_set(&by_hand));
    // Everything covered lies within the projected quad's bounds.
    let f = 32.0 / (45f64.to_radians()).tan();
    let proj = |p: [f64; 3]| [32.0 + f * p[0] / -p[2], 32.0 - f * p[1] / -p[2]];
    let pts = [a, b, i_bc, i_ca].map(proj);
    let (x0, x1) = (
        pts.iter().map(|p| p[0]).fold(f64::MAX, f64::min),
        pts.iter().map(|p| p[0]).fold(f64::MIN, f64::max),
    );
    let (y0, y1) = (
        pts.iter().map(|p| p[1]).fold(f64::MAX, f64::min),
        pts.iter().map(|p| p[1]).fold(f64::MIN, f64::max),
    );
    for &(x, y) in &set {
        let p = raster::pixel_centre(x, y);
        assert!(p[0] >= x0 && p[0] <= x1 && p[1] >= y0 && p[1] <= y1);
    }
    // The clip points' normals are interpolated along the cut edge: shades agree with the
    // hand-made quad only where its normals agree, so just check the picture is lit.
    assert!(clipped.covered[clipped.index(32, 30)]);
    assert!(clipped.shade[clipped.index(32, 30)][0] > 0.05);
    // Entirely behind the near plane: nothing.
    let mut behind = s.clone();
    behind.objects[0].mesh.positions = vec![[-1.0, -0.5, -0.9], [1.0, -0.5, -0.9], [0.0, 1.0, 1.0]];
    assert!(covered_set(&render(&behind)).is_empty());
}

// ---------------------------------------------------------------------------------------------
// The snapped mode

/// A scene whose screen positions are all multiples of 1/256 px: two overlapping objects, one a
/// pyramid with average normals, one a two-sided back-facing triangle.
fn dyadic_scene(shading: Shading) -> Scene {
    let mut s = scene(16, 16, ortho(8.0), shading); // 2 px per unit, centre (8, 8)
    s.lights = vec![
        Light {
            direction: [-1.0, 1.0, 1.0],
            intensity: 0.8,
        },
        Light {
            direction: [0.5, -0.25, 1.0],
            intensity: 0.4,
        },
    ];
    let pyramid = mesh(
        &[
            [-3.0, -2.75, 0.0],
            [3.5, -3.0, -0.5],
            [0.25, 3.25, 0.25],
            [0.125, -0.5, 2.0],
        ],
        &[&[0, 1, 3], &[1, 2, 3], &[2, 0, 3], &[0, 2, 1]],
    );
    let mut o = object(pyramid, [0.9, 0.6, 0.3]);
    o.material.specular = 0.4;
    o.material.exponent = 8;
    o.material.reflectance = Reflectance::Fresnel;
    s.objects.push(o);
    let mut back = object(
        mesh(
            &[[-3.5, 3.5, 1.0], [1.0, -1.5, 0.5], [-3.5, -1.0, 0.75]],
            &[&[0, 1, 2]],
        ),
        [0.2, 0.7, 0.9],
    );
    back.two_sided = true;
    back.normals = NormalMethod::Edges;
    s.objects.push(back);
    s
}

#[test]
fn render_on_identity_weights_reproduces_render() {
    for shading in [
        Shading::Faceted,
        Shading::Warnock,
        Shading::Gouraud,
        Shading::Phong,
    ] {
        let s = dyadic_scene(shading);
        let own = render(&s);
        let cov = reference_coverage(&s);
        assert!(cov.triangles.iter().any(|t| t.trace.back_facing));
        for t in &cov.triangles {
            assert_eq!(
                t.trace.weights,
                [[1 << 30, 0, 0], [0, 1 << 30, 0], [0, 0, 1 << 30]]
            );
        }
        let on = render_on(&s, &cov);
        assert_eq!(on.covered, own.covered, "{shading:?}");
        assert_eq!(on.codes, own.codes, "{shading:?}");
        for (a, b) in on.shade.iter().zip(&own.shade) {
            for k in 0..3 {
                assert!(close(a[k], b[k], 1e-12), "{shading:?}");
            }
        }
        assert!(own.covered.iter().filter(|&&c| c).count() > 60);
    }
}

#[test]
fn render_on_with_a_hand_made_trace() {
    // One triangle; the coverage is built here from its snapped screen positions.
    let mut s = scene(10, 10, ortho(10.0), Shading::Phong);
    let pos = [at(1.25, 0.5, 0.0), at(0.75, 9.0, 0.5), at(9.5, 8.25, -0.5)];
    s.objects.push(object(mesh(&pos, &[&[0, 1, 2]]), [0.7; 3]));
    s.lights = vec![Light {
        direction: [1.0, 0.5, 1.0],
        intensity: 1.0,
    }];
    s.objects[0].material.specular = 0.5;
    s.objects[0].material.exponent = 3;
    let screen_f = [[1.25, 0.5], [0.75, 9.0], [9.5, 8.25]];
    let screen = screen_f.map(|p: [f64; 2]| p.map(|c| (c * 256.0) as i32));
    let one = 1 << 30;
    let trace = TriangleTrace {
        triangle: 0,
        corners: [0, 1, 2],
        screen,
        weights: [[one, 0, 0], [0, one, 0], [0, 0, one]],
        back_facing: false,
    };
    let mut owner = vec![u32::MAX; 100];
    for y in 0..10 {
        for x in 0..10 {
            if raster::covers(&screen_f, raster::pixel_centre(x, y)) {
                owner[(y * 10 + x) as usize] = 0;
            }
        }
    }
    let cov = CoreCoverage {
        triangles: vec![DrawnTriangle { object: 0, trace }],
        owner,
    };
    for shading in [
        Shading::Faceted,
        Shading::Warnock,
        Shading::Gouraud,
        Shading::Phong,
    ] {
        s.shading = shading;
        let own = render(&s);
        let on = render_on(&s, &cov);
        assert_eq!(on.covered, own.covered);
        assert_eq!(on.codes, own.codes, "{shading:?}");
    }
}

#[test]
fn render_on_follows_clip_weights() {
    // The clipped perspective scene through the core-style trace (screen rounded to 1/256 px,
    // weights to 2^-30): within one code of the reference's own picture where both cover.
    let a = [-1.0, -0.5, -3.0];
    let b = [1.0, -0.5, -3.0];
    let c = [0.0, 1.0, 1.0];
    for shading in [Shading::Gouraud, Shading::Phong] {
        let mut s = scene(64, 64, persp(90.0, 1.0), shading);
        s.lights = vec![Light {
            direction: [0.3, 1.0, 1.0],
            intensity: 1.0,
        }];
        let mut o = object(mesh(&[a, b, c], &[&[0, 1, 2]]), [0.6; 3]);
        o.material.specular = 0.5;
        o.material.exponent = 5;
        s.objects.push(o);
        let own = render(&s);
        let cov = reference_coverage(&s);
        assert_eq!(cov.triangles.len(), 2, "the quad's two fan triangles");
        assert!(cov
            .triangles
            .iter()
            .any(|t| t.trace.weights[2] != [0, 0, 1 << 30]));
        let on = render_on(&s, &cov);
        assert_eq!(on.covered, own.covered);
        for (p, q) in on.codes.iter().zip(&own.codes) {
            for k in 0..3 {
                assert!(p[k].abs_diff(q[k]) <= 1, "{shading:?}: {p:?} vs {q:?}");
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Warnock

#[test]
fn warnock_cue_full_at_nearest_half_at_farthest() {
    // Three triangles facing the eye (at z = 10) at z = 0, -2, -4: their centroids are at the
    // nearest, middle and farthest depths of the scene's bounding box (d = 10, 12, 14).
    let mut s = scene(30, 10, ortho(10.0), Shading::Warnock);
    s.lights = vec![
        Light {
            direction: [1.0, 0.0, 0.0],
            intensity: 0.2,
        },
        Light {
            direction: [0.0, -1.0, 0.2],
            intensity: 0.3,
        },
    ];
    s.ambient = 0.1;
    for (k, z) in [0.0, -2.0, -4.0].into_iter().enumerate() {
        // 1 px per unit, centre (15, 5): screen (10 k + 1, 1), (10 k + 1, 9), (10 k + 9, 9).
        let x = 10.0 * k as f64 - 14.0;
        let pos = [[x, 4.0, z], [x, -4.0, z], [x + 8.0, -4.0, z]];
        let mut o = object(mesh(&pos, &[&[0, 1, 2]]), [0.4; 3]);
        o.material.specular = 0.1;
        o.material.exponent = 7;
        s.objects.push(o);
    }
    let img = render(&s);
    // N = V, so N.V = 1, R.V = 1; I = 0.2 + 0.3: S = cue (0.4 * 0.1 + 0.5 (0.4 + 0.1)) = cue 0.29.
    for (k, cue) in [1.0, 0.75, 0.5].into_iter().enumerate() {
        let sh = img.shade[img.index(10 * k as u32 + 2, 7)];
        assert!(close(sh[0], cue * 0.29, 1e-12), "triangle {k}: {sh:?}");
    }
    // No lights: the light at the eye has intensity 0, the ambient term is still cued.
    s.lights.clear();
    let img = render(&s);
    for (k, cue) in [1.0, 0.75, 0.5].into_iter().enumerate() {
        let sh = img.shade[img.index(10 * k as u32 + 2, 7)];
        assert!(close(sh[0], cue * 0.04, 1e-12), "triangle {k}: {sh:?}");
    }
    // A scene with no depth range: cue 1.
    s.objects.truncate(1);
    s.objects[0]
        .mesh
        .positions
        .iter_mut()
        .for_each(|p| p[2] = 3.0);
    let img = render(&s);
    assert!(close(img.shade[img.index(2, 7)][0], 0.04, 1e-12));
}

#[test]
fn warnock_cue_formula() {
    use phong_sim::reference::shade::DepthCue;
    let cue = DepthCue {
        near: 2.0,
        far: 6.0,
    };
    assert_eq!(cue.cue(2.0), 1.0);
    assert_eq!(cue.cue(6.0), 0.5);
    assert_eq!(cue.cue(4.0), 0.75);
    assert_eq!(cue.cue(-5.0), 1.0);
    assert_eq!(cue.cue(60.0), 0.5);
    assert_eq!(
        DepthCue {
            near: 2.0,
            far: 2.0 + 1e-10
        }
        .cue(9.0),
        1.0
    );
}

// ---------------------------------------------------------------------------------------------
// Smaller pieces

#[test]
fn faceted_perspective_views_the_centroid() {
    // A triangle facing the eye at z = -4 with centroid (1, 0, -4): V = normalize(-centroid),
    // N = L = (0, 0, 1) so R = (0, 0, 1) and R.V = 4 / sqrt 17 for every pixel.
    let mut s = scene(40, 40, persp(90.0, 0.5), Shading::Faceted);
    s.ambient = 0.1;
    let mut o = object(
        mesh(
            &[[0.0, -1.0, -4.0], [3.0, -1.0, -4.0], [0.0, 2.0, -4.0]],
            &[&[0, 1, 2]],
        ),
        [0.3; 3],
    );
    o.material.specular = 0.2;
    o.material.exponent = 10;
    s.objects.push(o);
    let img = render(&s);
    let want = 0.03 + 0.3 + 0.2 * (4.0 / 17f64.sqrt()).powi(10);
    let shades: Vec<[f64; 3]> = (0..img.shade.len())
        .filter(|&i| img.covered[i])
        .map(|i| img.shade[i])
        .collect();
    assert!(shades.len() > 20);
    for sh in shades {
        assert!(close(sh[0], want, 1e-12), "{sh:?} vs {want}");
    }
}

#[test]
fn reflectance_curves() {
    use phong_sim::reference::shade::reflectance;
    let mut m = material([0.5; 3]);
    m.specular = 0.2;
    assert_eq!(reflectance(&m, 0.5), 0.2);
    m.reflectance = Reflectance::Fresnel;
    assert!(close(reflectance(&m, 0.5), 0.2 + 0.8 * 0.03125, 1e-15));
    assert!(close(reflectance(&m, 1.0), 0.2, 1e-15));
    assert!(close(reflectance(&m, 0.0), 1.0, 1e-15));
}

#[test]
fn transform_order_sense_and_normals() {
    use phong_sim::reference::geometry::ObjectTransform;
    let xf = |rotate_deg: [f64; 3]| {
        ObjectTransform::new(&Transform {
            scale: [1.0; 3],
            rotate_deg,
            translate: [0.0; 3],
        })
    };
    // Right-handed rotations, exact at multiples of 90 degrees.
    assert_eq!(xf([0.0, 0.0, 90.0]).point([1.0, 0.0, 0.0]), [0.0, 1.0, 0.0]);
    assert_eq!(xf([90.0, 0.0, 0.0]).point([0.0, 1.0, 0.0]), [0.0, 0.0, 1.0]);
    assert_eq!(xf([0.0, 90.0, 0.0]).point([0.0, 0.0, 1.0]), [1.0, 0.0, 0.0]);
    // X first, then Y: (0, 1, 0) -> (0, 0, 1) -> (1, 0, 0).
    assert_eq!(
        xf([90.0, 90.0, 0.0]).point([0.0, 1.0, 0.0]),
        [1.0, 0.0, 0.0]
    );
    // Scale, rotate, then translate.
    let t = ObjectTransform::new(&Transform {
        scale: [2.0, 3.0, 4.0],
        rotate_deg: [0.0, 0.0, 90.0],
        translate: [1.0, 1.0, 1.0],
    });
    assert_eq!(t.point([1.0, 1.0, 1.0]), [-2.0, 3.0, 5.0]);
    // Normals by the inverse transpose: still perpendicular to the transformed surface.
    let t = ObjectTransform::new(&Transform {
        scale: [2.0, 1.0, 1.0],
        rotate_deg: [10.0, 20.0, 30.0],
        translate: [0.0; 3],
    });
    let n = t.normal([1.0, 1.0, 0.0]);
    let (p, q) = (t.point([1.0, -1.0, 0.0]), t.point([0.0, 0.0, 0.0]));
    let tangent = [p[0] - q[0], p[1] - q[1], p[2] - q[2]];
    assert!(close(
        n[0] * tangent[0] + n[1] * tangent[1] + n[2] * tangent[2],
        0.0,
        1e-15
    ));
    assert!(close(n[0] * n[0] + n[1] * n[1] + n[2] * n[2], 1.0, 1e-15));
    assert_eq!(t.normal([0.0; 3]), [0.0; 3]);
}

#[test]
fn winding_names_front_faces_counter_clockwise_seen_from_the_front() {
    use std::cmp::Ordering;
    // A front face (counter-clockwise in the y-up world) has a negative edge function on the
    // y-down screen; the contract calls the other winding "clockwise on screen" (back).
    let front = [[1.0, 1.0], [1.0, 9.0], [9.0, 9.0]];
    assert_eq!(raster::winding(&front), Ordering::Less);
    assert_eq!(
        raster::winding(&[front[0], front[2], front[1]]),
        Ordering::Greater
    );
}
