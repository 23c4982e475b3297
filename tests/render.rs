//! Analytic checks of the CPU renderer: coverage, projection, depth, normals, markers, tints.

use articheck::mesh::TriMesh;
use articheck::render::camera::{FRAME_MARGIN, Lens};
use articheck::render::maps::{DepthMap, NormalFrame, NormalMap};
use articheck::render::shade::{MARKER_RGB, shade};
use articheck::render::sheet::{SheetOptions, Tile, contact_sheet};
use articheck::render::{
    Camera, HitBuffer, PartStyle, Preset, Projection, RgbImage, Scene, SceneBvh, ShadeOptions,
    ViewSpec, demo,
};
use glam::{Vec2, Vec3};

fn unit_cube() -> TriMesh {
    demo::box_mesh(Vec3::splat(-0.5), Vec3::splat(0.5))
}

fn cube_scene() -> Scene {
    Scene::new().with_part("cube", unit_cube(), PartStyle::Static)
}

fn trace(scene: &Scene, camera: &Camera, w: u32, h: u32) -> HitBuffer {
    SceneBvh::build(scene).trace(camera, w, h)
}

/// A square at `x = 0` spanning ±`half` in Y and Z, facing +X.
fn quad_x0(half: f32) -> TriMesh {
    TriMesh {
        vertices: vec![
            Vec3::new(0.0, -half, -half),
            Vec3::new(0.0, half, -half),
            Vec3::new(0.0, half, half),
            Vec3::new(0.0, -half, half),
        ],
        triangles: vec![[0, 1, 2], [0, 2, 3]],
    }
}

/// Pixel-centre coordinate (world units on the image plane) of an orthographic camera.
fn ortho_plane_coord(s: u32, size: u32, half_extent: f64) -> f64 {
    (2.0 * (s as f64 + 0.5) / size as f64 - 1.0) * half_extent
}

/// A pixel is covered exactly when the ray through its centre hits, so the expected set is the
/// pixels whose centre projects inside the face. Only centres within `eps` of an edge may go
/// either way (floating point); the test geometry keeps every centre at least 0.1 px away
/// from an edge, so in practice the match is exact and the tolerance never triggers.
#[test]
fn ortho_cube_covers_expected_rectangle() {
    let (w, h, hh) = (101u32, 77u32, 0.8f64);
    let camera = Camera::orthographic(Vec3::new(5.0, 0.0, 0.0), Vec3::ZERO, hh as f32);
    let hits = trace(&cube_scene(), &camera, w, h);
    let hw = hh * w as f64 / h as f64;
    let px = 2.0 * hh / h as f64;
    let (mut expected, mut got, mut ambiguous) = (0, 0, 0);
    for y in 0..h {
        for x in 0..w {
            // Screen x is world +Y (right = forward × up), screen up is world +Z.
            let (wy, wz) = (ortho_plane_coord(x, w, hw), -ortho_plane_coord(y, h, hh));
            let margin = (0.5 - wy.abs()).abs().min((0.5 - wz.abs()).abs());
            let inside = wy.abs() < 0.5 && wz.abs() < 0.5;
            let hit = hits.get(x, y).is_some();
            if margin < 1e-3 * px {
                ambiguous += 1;
                continue;
            }
            expected += inside as u32;
            got += hit as u32;
            assert_eq!(hit, inside, "pixel ({x}, {y})");
        }
    }
    assert_eq!(ambiguous, 0);
    // Pixel size 1.6/77 m; odd image sizes put a pixel centre on the axis, and centres at
    // k·(1.6/77) with |k| ≤ 24 (24·0.0208 = 0.499 < 0.5 < 25·0.0208) are inside: 49 × 49.
    assert_eq!(expected, 49 * 49);
    assert_eq!(got, expected);
}

/// Bounding box of hit pixels; with a pinhole camera of focal length f = (h/2)/tan(fov/2)
/// pixels, the front face (side 1 at distance z) projects to f/z pixels across. The back
/// faces lie inside its outline, so the silhouette is the front face. Discretisation can move
/// each edge by at most one pixel.
#[test]
fn perspective_square_matches_pinhole() {
    let (w, h, fov) = (200u32, 160u32, 40.0f32);
    let dist = 3.0f32;
    let camera = Camera::perspective(Vec3::new(dist, 0.0, 0.0), Vec3::ZERO, fov);
    let hits = trace(&cube_scene(), &camera, w, h);
    let (mut x0, mut x1, mut y0, mut y1) = (u32::MAX, 0, u32::MAX, 0);
    for y in 0..h {
        for x in 0..w {
            if hits.get(x, y).is_some() {
                (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
            }
        }
    }
    let f = (h as f32 / 2.0) / (fov.to_radians() / 2.0).tan();
    let side = f / (dist - 0.5);
    let (sw, sh) = ((x1 - x0 + 1) as f32, (y1 - y0 + 1) as f32);
    assert!((sw - side).abs() <= 1.0, "width {sw} vs {side}");
    assert!((sh - side).abs() <= 1.0, "height {sh} vs {side}");
    // Centred: equal borders left/right and top/bottom, up to one pixel.
    assert!((x0 as i64 - (w - 1 - x1) as i64).abs() <= 1);
    assert!((y0 as i64 - (h - 1 - y1) as i64).abs() <= 1);
}

/// z-depth of a plane perpendicular to the view axis is the same at every pixel (that is what
/// distinguishes it from ray distance); f32 rounding is the only error.
#[test]
fn depth_of_facing_plane_is_constant_z() {
    let scene = Scene::new().with_part("plane", quad_x0(1.0), PartStyle::Static);
    let camera = Camera::perspective(Vec3::new(3.0, 0.0, 0.0), Vec3::ZERO, 60.0);
    let depth = DepthMap::from_hits(&trace(&scene, &camera, 64, 64));
    // At 3 m with a 60° fov the image plane spans ±1.73 m: corners see background (0).
    assert_eq!(depth.get(0, 0), 0.0);
    assert_eq!(depth.get(63, 63), 0.0);
    let mut hit = 0;
    for &d in depth.data.iter().filter(|&&d| d > 0.0) {
        assert!((d - 3.0).abs() < 1e-5, "depth {d}");
        hit += 1;
    }
    // The plane spans ±1 m of the ±√3 m half-view: a square of side 64/√3 ≈ 36.9 px. Each of
    // its four edges can shift by at most one pixel row/column, so the count is within one
    // perimeter (4 · side) of side².
    let side = 64.0 / 3f32.sqrt();
    assert!(
        (hit as f32 - side * side).abs() <= 4.0 * side,
        "{hit} vs {}",
        side * side
    );
}

/// Tilted plane x = a·y under an orthographic camera looking −X from x = e: the depth at a
/// pixel centre with world y is e − a·y. Sampled at pixel centres, so the bound is f32
/// rounding (independent of pixel size); the maximum depth step between neighbours is
/// a · pixel size, which bounds what an off-centre sample could cost.
#[test]
fn depth_of_tilted_plane_matches_analytic() {
    let a = 0.5f32;
    let mut mesh = quad_x0(1.0);
    for v in &mut mesh.vertices {
        v.x = a * v.y;
    }
    let scene = Scene::new().with_part("tilted", mesh, PartStyle::Static);
    let (e, hh, n) = (4.0f32, 1.25f32, 50u32);
    let camera = Camera::orthographic(Vec3::new(e, 0.0, 0.0), Vec3::ZERO, hh);
    let depth = DepthMap::from_hits(&trace(&scene, &camera, n, n));
    let mut checked = 0;
    for y in 0..n {
        for x in 0..n {
            let wy = ortho_plane_coord(x, n, hh as f64) as f32;
            let wz = -ortho_plane_coord(y, n, hh as f64) as f32;
            let d = depth.get(x, y);
            if wy.abs() < 0.99 && wz.abs() < 0.99 {
                assert!(
                    (d - (e - a * wy)).abs() < 1e-5,
                    "({x},{y}) {d} vs {}",
                    e - a * wy
                );
                checked += 1;
            } else if wy.abs() > 1.01 || wz.abs() > 1.01 {
                assert_eq!(d, 0.0, "background at ({x},{y})");
            }
        }
    }
    assert!(checked > 1000);
}

/// Cube face seen head-on by an orthographic camera at distance 5: face at x = 0.5.
#[test]
fn depth_of_cube_face_and_png16() {
    let camera = Camera::orthographic(Vec3::new(5.0, 0.0, 0.0), Vec3::ZERO, 1.0);
    let depth = DepthMap::from_hits(&trace(&cube_scene(), &camera, 40, 40));
    assert!((depth.get(20, 20) - 4.5).abs() < 1e-5);
    assert_eq!(depth.get(0, 0), 0.0);
    let png = depth.to_png16().unwrap();
    assert_eq!(png.depth_scale, 0.001);
    let decoded = image::load_from_memory(&png.png).unwrap().to_luma16();
    assert_eq!(decoded.dimensions(), (40, 40));
    for (i, p) in decoded.pixels().enumerate() {
        let d = depth.data[i];
        let back = p.0[0] as f32 * png.depth_scale;
        assert!(
            (back - d).abs() <= png.depth_scale / 2.0 + 1e-6,
            "{back} vs {d}"
        );
    }
}

#[test]
fn depth_scale_grows_for_far_scenes() {
    let scene = Scene::new().with_part("plane", quad_x0(10.0), PartStyle::Static);
    let camera = Camera::perspective(Vec3::new(100.0, 0.0, 0.0), Vec3::ZERO, 5.0);
    let depth = DepthMap::from_hits(&trace(&scene, &camera, 16, 16));
    let png = depth.to_png16().unwrap();
    assert!((png.depth_scale - 100.0 / 65535.0).abs() < 1e-6);
    let decoded = image::load_from_memory(&png.png).unwrap().to_luma16();
    assert_eq!(decoded.get_pixel(8, 8).0[0], 65535);
}

/// Minimal NPY v1.0 reader: checks the preamble and returns (header dict text, f32 data).
fn parse_npy(bytes: &[u8]) -> (String, Vec<f32>) {
    assert_eq!(&bytes[..8], b"\x93NUMPY\x01\x00");
    let hlen = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    assert_eq!((10 + hlen) % 64, 0, "data must start 64-byte aligned");
    let header = std::str::from_utf8(&bytes[10..10 + hlen])
        .unwrap()
        .to_string();
    assert!(header.ends_with('\n'));
    let data = bytes[10 + hlen..]
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
        .collect();
    (header, data)
}

#[test]
fn npy_round_trips_depth_and_normals() {
    let camera = Camera::perspective(Vec3::new(2.0, -2.0, 1.5), Vec3::ZERO, 40.0);
    let hits = trace(&cube_scene(), &camera, 37, 23);
    let depth = DepthMap::from_hits(&hits);
    let (header, data) = parse_npy(&depth.to_npy());
    assert!(header.contains("'descr': '<f4'") && header.contains("'fortran_order': False"));
    assert!(header.contains("'shape': (23, 37)"), "{header}");
    assert_eq!(data, depth.data);
    let normals = NormalMap::from_hits(&hits, NormalFrame::World);
    let (header, data) = parse_npy(&normals.to_npy());
    assert!(header.contains("'shape': (23, 37, 3)"), "{header}");
    let flat: Vec<f32> = normals.data.iter().flat_map(|n| n.to_array()).collect();
    assert_eq!(data, flat);
    // Writing to disk gives the same bytes.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("d.npy");
    depth.save_npy(&path).unwrap();
    assert_eq!(std::fs::read(&path).unwrap(), depth.to_npy());
}

/// The iso view (eye towards +X, −Y, +Z) sees the +X, −Y and +Z faces; the pixel each face
/// centre projects to carries that face's normal, in world and camera frames.
#[test]
fn normal_map_of_cube_faces() {
    let (w, h) = (120u32, 100u32);
    let camera = ViewSpec::preset(Preset::Iso)
        .camera((Vec3::splat(-0.5), Vec3::splat(0.5)), w as f32 / h as f32);
    let hits = trace(&cube_scene(), &camera, w, h);
    let world = NormalMap::from_hits(&hits, NormalFrame::World);
    let cam = NormalMap::from_hits(&hits, NormalFrame::Camera);
    let rgb = world.to_rgb8();
    let b = camera.basis();
    for n in [Vec3::X, Vec3::NEG_Y, Vec3::Z] {
        let (s, _) = camera.project(n * 0.5, w, h).unwrap();
        let (x, y) = (s.x as u32, s.y as u32);
        assert!(
            (world.get(x, y) - n).length() < 1e-5,
            "{n}: {}",
            world.get(x, y)
        );
        let expected_cam = Vec3::new(n.dot(b.right), n.dot(b.up), -n.dot(b.forward));
        assert!((cam.get(x, y) - expected_cam).length() < 1e-5);
        assert!(cam.get(x, y).z > 0.0, "visible faces point at the viewer");
        let enc = rgb.get(x, y);
        let dec = Vec3::new(enc[0] as f32, enc[1] as f32, enc[2] as f32) / 255.0 * 2.0 - 1.0;
        assert!((dec - n).abs().max_element() <= 1.0 / 255.0 + 1e-6);
    }
    assert_eq!(rgb.get(0, 0), [0, 0, 0], "background encodes as zero");
    assert_eq!(world.get(0, 0), Vec3::ZERO);
}

#[test]
fn marker_is_red_where_projection_puts_it() {
    let point = Vec3::new(0.5, 0.2, -0.3);
    // A second marker on the far face is hidden by the cube but still drawn (on top).
    let hidden = Vec3::new(-0.5, -0.2, 0.1);
    let scene = cube_scene()
        .with_marker(point, 0.02)
        .with_marker(hidden, 0.02);
    let camera = Camera::perspective(Vec3::new(3.0, 0.4, 0.2), Vec3::ZERO, 45.0);
    let (w, h) = (160u32, 120u32);
    let img = shade(
        &scene,
        &camera,
        &trace(&scene, &camera, w, h),
        &ShadeOptions::default(),
    );
    for p in [point, hidden] {
        let (s, _) = camera.project(p, w, h).unwrap();
        assert_eq!(img.get(s.x as u32, s.y as u32), MARKER_RGB, "marker at {p}");
    }
    // Away from markers nothing is marker-red.
    let reds = img.data.chunks(3).filter(|c| *c == MARKER_RGB).count();
    assert!(reds < 2 * 60, "only the two small discs are red ({reds})");
}

fn is_bluish(c: [u8; 3]) -> bool {
    c[2] as i32 > c[0] as i32 + 40 && c[2] as i32 > c[1] as i32 + 20
}

fn is_grey(c: [u8; 3]) -> bool {
    let (lo, hi) = (c.iter().min().unwrap(), c.iter().max().unwrap());
    hi - lo <= 2 && *hi < 250
}

#[test]
fn moving_part_tint_where_it_is() {
    let left = demo::box_mesh(Vec3::new(-0.5, 0.2, -0.4), Vec3::new(0.5, 1.0, 0.4));
    let right = demo::box_mesh(Vec3::new(-0.5, -1.0, -0.4), Vec3::new(0.5, -0.2, 0.4));
    let scene = Scene::new()
        .with_part("fixed", left, PartStyle::Static)
        .with_part("lid", right, PartStyle::Moving);
    let camera = Camera::frame(scene.aabb().unwrap(), Vec3::new(-1.0, 0.3, -0.4), 1.0, 40.0);
    let (w, h) = (128u32, 128u32);
    let hits = trace(&scene, &camera, w, h);
    let img = shade(
        &scene,
        &camera,
        &hits,
        &ShadeOptions {
            outlines: false,
            ..ShadeOptions::default()
        },
    );
    let (mut blue, mut grey) = (0, 0);
    for y in 0..h {
        for x in 0..w {
            match hits.get(x, y).map(|h| h.part) {
                Some(1) => {
                    assert!(is_bluish(img.get(x, y)), "{:?}", img.get(x, y));
                    blue += 1;
                }
                Some(0) => {
                    assert!(is_grey(img.get(x, y)), "{:?}", img.get(x, y));
                    grey += 1;
                }
                _ => assert_eq!(img.get(x, y), [255, 255, 255]),
            }
        }
    }
    assert!(blue > 500 && grey > 500);
    // And the moving box is where the camera says: its centre pixel is blue.
    let (s, _) = camera.project(Vec3::new(0.5, -0.6, 0.0), w, h).unwrap();
    assert!(is_bluish(img.get(s.x as u32, s.y as u32)));
}

/// Every box corner lands inside the frame, and the margin is used (the box is not tiny).
#[test]
fn frame_fits_box_with_margin() {
    let aabb = (Vec3::new(-0.2, -0.7, 0.0), Vec3::new(0.3, 0.4, 1.6));
    for aspect in [0.5f32, 1.0, 1.777] {
        for preset in Preset::ALL {
            for ortho in [false, true] {
                let (w, h) = ((200.0 * aspect) as u32, 200u32);
                let aspect = w as f32 / h as f32;
                let cam = if ortho {
                    Camera::frame_ortho(aabb, preset.view_dir(), aspect)
                } else {
                    Camera::frame(aabb, preset.view_dir(), aspect, 40.0)
                };
                let (mut lo, mut hi) = (Vec2::splat(f32::MAX), Vec2::splat(f32::MIN));
                for i in 0..8 {
                    let c = Vec3::select(
                        glam::BVec3::new(i & 1 != 0, i & 2 != 0, i & 4 != 0),
                        aabb.1,
                        aabb.0,
                    );
                    let (s, z) = cam.project(c, w, h).expect("corner in front of the camera");
                    assert!(z > 0.0);
                    lo = lo.min(s);
                    hi = hi.max(s);
                }
                let m = FRAME_MARGIN * 0.5 * h as f32 * 0.99;
                assert!(
                    lo.x >= 0.0 && lo.y >= 0.0 && hi.x <= w as f32 && hi.y <= h as f32,
                    "{preset:?}"
                );
                // Tight: the box reaches the margin on at least one side.
                let gap = lo.x.min(lo.y).min(w as f32 - hi.x).min(h as f32 - hi.y);
                assert!(
                    gap <= m * 1.5 + 1.0,
                    "{preset:?} ortho={ortho} aspect={aspect} gap={gap}"
                );
            }
        }
    }
}

#[test]
fn view_spec_parsing() {
    let iso: ViewSpec = "iso".parse().unwrap();
    assert_eq!(iso.preset, Some(Preset::Iso));
    assert_eq!(
        "side".parse::<ViewSpec>().unwrap().preset,
        Some(Preset::Left)
    );
    let front: ViewSpec = "front;ortho".parse().unwrap();
    assert_eq!(front.lens, Lens::Orthographic { half_height: None });
    let s: ViewSpec = "eye=1,2,3;target=0,0,0.5;fov=40".parse().unwrap();
    assert_eq!(s.eye, Some(Vec3::new(1.0, 2.0, 3.0)));
    assert_eq!(s.target, Some(Vec3::new(0.0, 0.0, 0.5)));
    assert_eq!(s.lens, Lens::Perspective { fov_y_deg: 40.0 });
    let cam = s.camera((Vec3::ZERO, Vec3::ONE), 1.0);
    assert_eq!(cam.eye, Vec3::new(1.0, 2.0, 3.0));
    assert_eq!(cam.projection, Projection::Perspective { fov_y_deg: 40.0 });
    // Explicit eye without target looks at the scene centre.
    let c = "eye=5,0,0"
        .parse::<ViewSpec>()
        .unwrap()
        .camera((Vec3::ZERO, Vec3::splat(2.0)), 1.0);
    assert_eq!(c.target, Vec3::ONE);
    for bad in [
        "isox",
        "eye=1,2",
        "fov=0",
        "fov=200",
        "iso;eye=1,1,1",
        "target=1,1,1",
        "eye=1,1,1;target=1,1,1",
        "ortho=-1",
        "iso;front",
        "zoom=2",
    ] {
        assert!(bad.parse::<ViewSpec>().is_err(), "{bad} should be rejected");
    }
}

#[test]
fn one_thread_matches_default_pool() {
    let scene = demo::cabinet_scene(30.0);
    let camera = ViewSpec::preset(Preset::Iso).camera(scene.aabb().unwrap(), 1.5);
    let bvh = SceneBvh::build(&scene);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let single = pool.install(|| bvh.trace(&camera, 90, 60));
    let multi = bvh.trace(&camera, 90, 60);
    assert_eq!(single.hits, multi.hits);
}

#[test]
fn empty_scene_and_degenerate_triangles_render_background() {
    let degenerate = TriMesh {
        vertices: vec![Vec3::ZERO, Vec3::X, Vec3::X * 2.0, Vec3::NAN],
        triangles: vec![[0, 1, 2], [0, 1, 3], [0, 1, 9]],
    };
    let scene = Scene::new().with_part("junk", degenerate, PartStyle::Highlight);
    let camera = Camera::perspective(Vec3::new(0.0, -3.0, 0.0), Vec3::ZERO, 40.0);
    let img = shade(
        &scene,
        &camera,
        &trace(&scene, &camera, 20, 20),
        &ShadeOptions::default(),
    );
    assert_eq!(img, RgbImage::new(20, 20, [255, 255, 255]));
    assert_eq!(Scene::new().aabb(), None);
    let hits = trace(&Scene::new(), &camera, 8, 8);
    assert!(hits.hits.iter().all(Option::is_none));
}

#[test]
fn hits_report_part_and_triangle() {
    let scene = Scene::new()
        .with_part(
            "a",
            demo::box_mesh(Vec3::splat(-3.0), Vec3::splat(-2.0)),
            PartStyle::Static,
        )
        .with_part("cube", unit_cube(), PartStyle::Static);
    let bvh = SceneBvh::build(&scene);
    let hit = bvh
        .closest_hit(Vec3::new(5.0, 0.1, 0.2), Vec3::NEG_X)
        .unwrap();
    assert_eq!(hit.part, 1);
    assert!((hit.t - 4.5).abs() < 1e-5);
    assert_eq!(hit.normal, Vec3::X);
    let [a, b, c] = scene.parts[1].mesh.corners(hit.triangle as usize).unwrap();
    assert!(
        [a, b, c].iter().all(|v| v.x == 0.5),
        "triangle {} is on the +X face",
        hit.triangle
    );
}

#[test]
fn contact_sheet_layout_and_captions() {
    let tile = |c: [u8; 3]| RgbImage::new(40, 30, c);
    let tiles: Vec<Tile> = (0..5)
        .map(|i| Tile {
            caption: format!("V{i}"),
            image: tile([255, 0, 0]),
        })
        .collect();
    let opts = SheetOptions {
        columns: 3,
        ..SheetOptions::default()
    };
    let sheet = contact_sheet(&tiles, &opts);
    let band = 7 * opts.text_scale + 2 * opts.gap;
    assert_eq!(sheet.width, opts.gap + 3 * (40 + opts.gap));
    assert_eq!(sheet.height, opts.gap + 2 * (30 + band + opts.gap));
    assert_eq!(sheet.get(opts.gap, opts.gap), [255, 0, 0]);
    let text = sheet.data.chunks(3).filter(|c| *c == opts.text_rgb).count();
    assert!(text > 5 * 20, "captions drawn ({text} text pixels)");
    // A caption wider than its tile wraps: the band grows by one line, and the
    // sheet holds more caption pixels than the same caption cut at the tile width.
    // 40-pixel tiles hold three characters a line: "ABC DEF" takes two.
    let mut long = tiles.clone();
    long[0].caption = "ABC DEF".into();
    let wrapped = contact_sheet(&long, &opts);
    let line = 9 * opts.text_scale;
    assert_eq!(wrapped.height, sheet.height + 2 * line);
    let mut cut = tiles.clone();
    cut[0].caption = "ABC".into();
    let pixels = |s: &RgbImage| s.data.chunks(3).filter(|c| *c == opts.text_rgb).count();
    assert!(pixels(&wrapped) > pixels(&contact_sheet(&cut, &opts)));
}

/// A lone plane sees nothing above it (visibility 1); where a box stands on a floor, floor
/// pixels next to the box are partly occluded, and far from it they are open again.
#[test]
fn ambient_occlusion_darkens_creases_only() {
    use articheck::render::ao::add_occlusion;
    let floor = demo::box_mesh(Vec3::new(-2.0, -2.0, -0.1), Vec3::new(2.0, 2.0, 0.0));
    let block = demo::box_mesh(Vec3::new(-0.5, -0.5, 0.0), Vec3::new(0.5, 0.5, 1.0));
    let camera = Camera::orthographic(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, 2.0);
    let lone = Scene::new().with_part("floor", floor.clone(), PartStyle::Static);
    let bvh = SceneBvh::build(&lone);
    let mut hits = bvh.trace(&camera, 64, 64);
    add_occlusion(&bvh, &mut hits, 16, 0.5);
    assert!(hits.occlusion.as_ref().unwrap().iter().all(|&v| v == 1.0));

    let scene = lone.with_part("block", block, PartStyle::Static);
    let bvh = SceneBvh::build(&scene);
    let mut hits = bvh.trace(&camera, 64, 64);
    add_occlusion(&bvh, &mut hits, 16, 0.5);
    let occ = hits.occlusion.clone().unwrap();
    let at = |p: Vec3| {
        let (s, _) = camera.project(p, 64, 64).unwrap();
        occ[s.y as usize * 64 + s.x as usize]
    };
    assert!(
        at(Vec3::new(0.56, 0.0, 0.0)) < 0.8,
        "floor beside the block is occluded"
    );
    assert_eq!(at(Vec3::new(1.8, 1.8, 0.0)), 1.0, "floor far away is open");
    assert_eq!(at(Vec3::new(0.0, 0.0, 1.0)), 1.0, "block top is open");
    // Deterministic across thread counts.
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let mut single = bvh.trace(&camera, 64, 64);
    pool.install(|| add_occlusion(&bvh, &mut single, 16, 0.5));
    assert_eq!(single.occlusion.unwrap(), occ);
}

#[test]
fn render_sheet_tiles_every_view() {
    let scene = demo::cabinet_scene(40.0);
    let views: Vec<(String, ViewSpec)> = ["iso", "front", "top;ortho"]
        .iter()
        .map(|v| (v.to_string(), v.parse().unwrap()))
        .collect();
    let sheet = articheck::render::render_sheet(&scene, &views, 64, 48, 4);
    let opts = SheetOptions::default();
    assert_eq!(sheet.width, opts.gap + 3 * (64 + opts.gap));
    // The first tile is the iso render, which has blue door pixels.
    let has_blue =
        (0..48).any(|y| (0..64).any(|x| is_bluish(sheet.get(opts.gap + x, opts.gap + y))));
    assert!(has_blue);
    // Same as rendering the view alone without occlusion, apart from AO darkening: same
    // background pixels.
    let cam = views[0].1.camera(scene.aabb().unwrap(), 64.0 / 48.0);
    let alone = articheck::render::render(&scene, &cam, 64, 48);
    for y in 0..48 {
        for x in 0..64 {
            let bg = |c: [u8; 3]| c == [255, 255, 255];
            assert_eq!(
                bg(alone.get(x, y)),
                bg(sheet.get(opts.gap + x, opts.gap + y))
            );
        }
    }
}

/// Both obvhs hierarchies see the same surfaces (the choice is purely about speed). Triangle
/// ids may differ where two triangles tie (a quad's diagonal, the coplanar overlapping
/// panels of the cabinet), so compare coverage and depth.
#[test]
fn bvh_kinds_agree() {
    use articheck::render::raycast::BvhKind;
    let ball = demo::uv_sphere(Vec3::new(0.0, 0.0, 1.0), 0.2, 40, 20);
    let scene = demo::cabinet_scene(50.0).with_part("ball", ball, PartStyle::Moving);
    let camera = ViewSpec::preset(Preset::Iso).camera(scene.aabb().unwrap(), 1.0);
    let params = obvhs::BvhBuildParams::fast_build();
    let a = SceneBvh::build_with(&scene, BvhKind::Bvh2, params).trace(&camera, 80, 80);
    let b = SceneBvh::build_with(&scene, BvhKind::CwBvh, params).trace(&camera, 80, 80);
    let mut mismatches = 0;
    for (ha, hb) in a.hits.iter().zip(&b.hits) {
        match (ha, hb) {
            (Some(ha), Some(hb)) => assert!((ha.depth - hb.depth).abs() < 1e-4),
            (None, None) => {}
            _ => mismatches += 1,
        }
    }
    assert_eq!(mismatches, 0);
    assert!(
        a.hits
            .iter()
            .filter(|h| h.is_some_and(|h| h.part == 3))
            .count()
            > 50
    );
}
