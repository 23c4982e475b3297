//! Pictures of real assets: posed renders against the sweep's analytic contacts, the
//! `render` and `export-gltf` commands, and the HTML report (opened in headless Chromium
//! when it is installed).

mod common;

use articheck::export::asset::asset_gltf;
use articheck::pipeline::{CheckOptions, check_file_keep};
use articheck::render::asset::{AssetView, render_view};
use articheck::render::camera::Camera;
use articheck::render::shade::MARKER_RGB;
use articheck::render::{Preset, SceneBvh, ViewSpec};
use articheck::sweep::SweepOptions;
use glam::Vec3;
use std::path::{Path, PathBuf};
use std::process::Command;

fn scenario(kind: &str, dir: &Path) -> PathBuf {
    let written = articheck::scenario::generate(kind, dir, 0).unwrap();
    written
        .into_iter()
        .find(|p| p.parent().unwrap().file_name().unwrap() == kind)
        .unwrap_or_else(|| panic!("scenario {kind} written"))
}

fn sweep_scenario(kind: &str, dir: &Path) -> PathBuf {
    let written = articheck::scenario::generate("sweep", dir, 0).unwrap();
    written
        .into_iter()
        .find(|p| p.file_stem().unwrap() == kind)
        .unwrap_or_else(|| panic!("sweep scenario {kind} written"))
}

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_articheck")
}

fn is_bluish(c: [u8; 3]) -> bool {
    c[2] as i32 > c[0] as i32 + 40 && c[2] as i32 > c[1] as i32 + 20
}

#[test]
fn contact_marker_lands_where_the_truth_contact_projects() {
    let tmp = tempfile::tempdir().unwrap();
    let urdf = scenario("cabinet_door", tmp.path());
    let truth: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(urdf.parent().unwrap().join("truth.json")).unwrap(),
    )
    .unwrap();
    let q_truth = truth["joints"]["door_hinge"]["first_contact"]["upper"]
        .as_f64()
        .unwrap();
    let options = CheckOptions {
        sweep: Some(SweepOptions::default()),
        ..Default::default()
    };
    let (report, asset) = check_file_keep(&urdf, &options);
    let asset = asset.unwrap();
    let js = &report.sweep.as_ref().unwrap().sweeps[0];
    let contact = js.first_contact.upper.as_ref().unwrap();
    assert!(
        (contact.q - q_truth).abs() < 1e-4,
        "{} vs {q_truth}",
        contact.q
    );
    let point = Vec3::from_array(contact.point.map(|x| x as f32));

    let view = AssetView::new(&asset).unwrap();
    let kin = view.kin;
    let ji = kin.joint_index["door_hinge"];
    let door = kin.link_index["door"];
    let mut q = view.reference();
    q[ji] = q_truth;
    // The truth's contact is on the door at the truth angle: the point lies on the posed
    // door's surface box (door frame), analytic and independent of the renderer.
    let pose = kin.link_poses(&q)[door].unwrap();
    let local = pose.inverse().transform_point3(point.as_dvec3()).as_vec3();
    let (lo, hi) = view.meshes[door].aabb().unwrap();
    let eps = 1e-3;
    assert!(
        local.cmpge(lo - eps).all() && local.cmple(hi + eps).all(),
        "contact {local} outside door box {lo}..{hi}"
    );

    let moving = kin.moving_links(ji);
    let scene = view.scene(&q, &moving, &[point], view.marker_radius());
    let bvh = SceneBvh::build(&scene);
    let (w, h) = (640, 480);
    for preset in [Preset::Iso, Preset::Top, Preset::Front] {
        let camera: Camera =
            ViewSpec::preset(preset).camera(scene.aabb().unwrap(), w as f32 / h as f32);
        let r = render_view(&scene, &bvh, &camera, w, h, 0);
        let (px, _) = camera
            .project(point, w, h)
            .expect("contact in front of camera");
        let (x, y) = (px.x.floor() as u32, px.y.floor() as u32);
        assert!(
            x < w && y < h,
            "{preset:?}: contact projects off-screen {px}"
        );
        assert_eq!(
            r.image.get(x, y),
            MARKER_RGB,
            "{preset:?}: red marker at the contact pixel ({x}, {y})"
        );
        // The door is tinted: its centre (door frame) shows the moving colour.
        let centre = pose
            .transform_point3(((lo + hi) * 0.5).as_dvec3())
            .as_vec3();
        if preset == Preset::Iso {
            let (c, _) = camera.project(centre, w, h).unwrap();
            let rgb = r.image.get(c.x as u32, c.y as u32);
            assert!(is_bluish(rgb), "door centre tinted, got {rgb:?}");
        }
        // Far from the contact there is no red.
        let far = r.image.get(2, 2);
        assert_ne!(far, MARKER_RGB);
    }
}

fn read_npy(path: &Path) -> (Vec<usize>, Vec<f32>) {
    let b = std::fs::read(path).unwrap();
    assert_eq!(&b[..6], b"\x93NUMPY");
    let hlen = u16::from_le_bytes([b[8], b[9]]) as usize;
    let header = std::str::from_utf8(&b[10..10 + hlen]).unwrap();
    assert!(header.contains("'descr': '<f4'"), "{header}");
    let shape_s = header.split("'shape': (").nth(1).unwrap();
    let shape: Vec<usize> = shape_s[..shape_s.find(')').unwrap()]
        .split(',')
        .filter_map(|s| s.trim().parse().ok())
        .collect();
    let data: Vec<f32> = b[10 + hlen..]
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
        .collect();
    assert_eq!(data.len(), shape.iter().product::<usize>());
    (shape, data)
}

#[test]
fn render_cli_writes_requested_size_and_maps() {
    let tmp = tempfile::tempdir().unwrap();
    let urdf = scenario("cabinet_door", tmp.path());
    let out = tmp.path().join("door.png");
    let (dpng, nnpy) = (tmp.path().join("d.png"), tmp.path().join("n.npy"));
    let status = Command::new(bin())
        .args(["render"])
        .arg(&urdf)
        .args([
            "--joint",
            "door_hinge=60deg",
            "--size",
            "320x200",
            "--camera",
            "front",
        ])
        .arg("-o")
        .arg(&out)
        .arg("--depth")
        .arg(&dpng)
        .arg("--normals")
        .arg(&nnpy)
        .status()
        .unwrap();
    assert!(status.success());
    let img = image::open(&out).unwrap();
    assert_eq!((img.width(), img.height()), (320, 200));
    let depth = image::open(&dpng).unwrap();
    let depth = depth.as_luma16().expect("16-bit grey depth PNG");
    assert_eq!(depth.dimensions(), (320, 200));
    assert_eq!(depth.get_pixel(0, 0).0[0], 0, "background corner is 0");
    let centre_mm = depth.get_pixel(160, 100).0[0];
    assert!(centre_mm > 0, "the asset is at the centre");
    let (shape, normals) = read_npy(&nnpy);
    assert_eq!(shape, vec![200, 320, 3]);
    let n = &normals[3 * (100 * 320 + 160)..3 * (100 * 320 + 160) + 3];
    let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    assert!(
        (len - 1.0).abs() < 1e-3,
        "unit normal at the centre, got {n:?}"
    );

    // The other encodings: depth as .npy (metres, agreeing with the PNG's millimetres),
    // normals as PNG.
    let (dnpy, npng) = (tmp.path().join("d.npy"), tmp.path().join("n.png"));
    let status = Command::new(bin())
        .args(["render"])
        .arg(&urdf)
        .args([
            "--joint",
            "door_hinge=60deg",
            "--size",
            "320x200",
            "--camera",
            "front",
        ])
        .arg("-o")
        .arg(tmp.path().join("again.png"))
        .arg("--depth")
        .arg(&dnpy)
        .arg("--normals")
        .arg(&npng)
        .status()
        .unwrap();
    assert!(status.success());
    let (shape, d) = read_npy(&dnpy);
    assert_eq!(shape, vec![200, 320]);
    assert!((d[100 * 320 + 160] * 1000.0 - centre_mm as f32).abs() <= 0.5 + 1e-3);
    let n = image::open(&npng).unwrap();
    assert_eq!((n.width(), n.height()), (320, 200));

    // Usage errors: an unknown joint and a mimic follower are refused with exit code 2.
    let bad = Command::new(bin())
        .args(["render"])
        .arg(&urdf)
        .args(["--joint", "nope=1", "-o"])
        .arg(tmp.path().join("x.png"))
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("door_hinge"));
}

/// Accessor and bufferView bounds (the validator's offline rules): every view inside the
/// buffer, every accessor inside its view.
fn check_accessor_bounds(gltf: &gltf::Gltf) {
    let blob_len = gltf.blob.as_ref().unwrap().len();
    for b in gltf.buffers() {
        assert!(b.length() <= blob_len);
    }
    for v in gltf.views() {
        assert!(
            v.offset() + v.length() <= v.buffer().length(),
            "view {}",
            v.index()
        );
    }
    for a in gltf.accessors() {
        let view = a.view().expect("accessor has a view");
        let elem = a.size();
        let stride = view.stride().unwrap_or(elem);
        let need = a.offset() + stride * (a.count().max(1) - 1) + elem;
        assert!(
            need <= view.length(),
            "accessor {} overruns its view",
            a.index()
        );
        assert_eq!(a.offset() % 4, 0);
    }
}

fn reimport(path: &Path) -> gltf::Gltf {
    let bytes = std::fs::read(path).unwrap();
    let g = gltf::Gltf::from_slice(&bytes).expect("valid GLB");
    check_accessor_bounds(&g);
    g
}

#[test]
fn export_gltf_reimports_with_expected_nodes_and_channels() {
    let tmp = tempfile::tempdir().unwrap();
    // (scenario, links, clips, channels per clip): 2 channels (translation + rotation) per
    // animated node; a clip animates its joint's child plus each mimic follower's child.
    type Case = (&'static str, usize, Vec<(&'static str, usize)>);
    let cases: [Case; 4] = [
        ("cabinet_door", 2, vec![("door_hinge", 2)]),
        ("mimic_gripper", 3, vec![("finger_l_joint", 4)]),
        (
            "handle_chain",
            3,
            vec![("door_hinge", 2), ("lever_pivot", 2)],
        ),
        ("wheel_continuous", 2, vec![("axle", 2)]),
    ];
    for (kind, links, clips) in cases {
        let urdf = if kind == "cabinet_door" {
            scenario(kind, tmp.path())
        } else {
            sweep_scenario(kind, &tmp.path().join("s"))
        };
        let out = tmp.path().join(format!("{kind}.glb"));
        let status = Command::new(bin())
            .arg("export-gltf")
            .arg(&urdf)
            .arg("-o")
            .arg(&out)
            .args(["--states", "9"])
            .status()
            .unwrap();
        assert!(status.success(), "{kind}");
        let g = reimport(&out);
        assert_eq!(g.nodes().count(), links + 1, "{kind}: links + root");
        assert_eq!(
            g.animations().count(),
            clips.len(),
            "{kind}: one clip per independent movable joint"
        );
        for (anim, (name, channels)) in g.animations().zip(&clips) {
            assert_eq!(anim.name(), Some(*name), "{kind}");
            assert_eq!(anim.channels().count(), *channels, "{kind}/{name}");
            for ch in anim.channels() {
                assert_eq!(ch.sampler().input().count(), 9);
                assert_eq!(ch.sampler().output().count(), 9);
            }
        }
    }
}

#[test]
fn exported_mimic_follower_moves_with_its_leader() {
    use gltf::animation::util::ReadOutputs;
    let tmp = tempfile::tempdir().unwrap();
    let urdf = sweep_scenario("mimic_gripper", tmp.path());
    let asset =
        articheck::model::Asset::load(&urdf, &articheck::model::LoadOptions::default()).unwrap();
    let g = asset_gltf(&asset, 5).unwrap();
    let glb = articheck::export::glb::write_glb(&g.nodes, &g.clips).unwrap();
    let doc = gltf::Gltf::from_slice(&glb).unwrap();
    let blob = doc.blob.as_deref().unwrap();
    let kin = asset.kinematics.as_ref().unwrap();
    let (l, r) = (kin.link_index["finger_l"], kin.link_index["finger_r"]);
    let anim = doc.animations().next().unwrap();
    let translations = |node: usize| -> Vec<Vec3> {
        let ch = anim
            .channels()
            .find(|c| {
                c.target().node().index() == node
                    && c.target().property() == gltf::animation::Property::Translation
            })
            .unwrap();
        match ch.reader(|_| Some(blob)).read_outputs().unwrap() {
            ReadOutputs::Translations(t) => t.map(Vec3::from_array).collect(),
            _ => unreachable!(),
        }
    };
    let (tl, tr) = (translations(l), translations(r));
    // Both fingers travel the full 0.032 m over the clip (multiplier 1).
    let travel = |t: &[Vec3]| (t[t.len() - 1] - t[0]).length();
    assert!((travel(&tl) - 0.032).abs() < 1e-5, "{}", travel(&tl));
    assert!((travel(&tr) - 0.032).abs() < 1e-5, "{}", travel(&tr));
}

fn chromium() -> Option<PathBuf> {
    let p = PathBuf::from("/usr/bin/chromium");
    if p.exists() {
        Some(p)
    } else {
        eprintln!(
            "SKIP: /usr/bin/chromium not found; the HTML report was not opened in a browser \
             (install with `apt-get install -y chromium`)"
        );
        None
    }
}

fn chromium_cmd(exe: &Path, profile: &Path) -> Command {
    let mut c = Command::new(exe);
    c.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--hide-scrollbars",
        "--virtual-time-budget=5000",
    ])
    .arg(format!("--user-data-dir={}", profile.display()))
    .stdin(std::process::Stdio::null());
    c
}

#[test]
fn html_report_is_self_contained_and_its_pictures_load_in_chromium() {
    let tmp = tempfile::tempdir().unwrap();
    let door = scenario("cabinet_door", tmp.path());
    let drawer = scenario("cabinet_drawer", tmp.path());
    let report = tmp.path().join("report");
    let out = Command::new(bin())
        .arg("check")
        .arg(&door)
        .arg(&drawer)
        .arg("--report")
        .arg(&report)
        .args(["-q", "-o"])
        .arg(tmp.path().join("report.txt"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1), "the door fails (C001)");
    let index = std::fs::read_to_string(report.join("index.html")).unwrap();
    let pages: Vec<PathBuf> = std::fs::read_dir(&report)
        .unwrap()
        .flatten()
        .filter(|e| e.path().is_dir())
        .map(|e| e.path().join("index.html"))
        .collect();
    assert_eq!(pages.len(), 2);
    for p in &pages {
        // Each swept direction says whether it was proven between its samples.
        let html = std::fs::read_to_string(p).unwrap();
        for dir in ["upper", "lower"] {
            let row = format!("<tr><th>proven ({dir})</th><td colspan=\"3\">");
            let cell = html.split(&row).nth(1).unwrap_or_else(|| panic!("{row}"));
            assert!(
                cell.starts_with("yes") || cell.starts_with("no: "),
                "{cell}"
            );
        }
        let rel = format!(
            "{}/index.html",
            p.parent().unwrap().file_name().unwrap().to_string_lossy()
        );
        assert!(index.contains(&rel), "index links {rel}");
    }
    let mut images = 0;
    for p in pages
        .iter()
        .map(|p| p.as_path())
        .chain([report.join("index.html").as_path()])
    {
        let html = std::fs::read_to_string(p).unwrap();
        for bad in ["http://", "https://", "<link", "@import", "<script src"] {
            assert!(
                !html.contains(bad),
                "{}: `{bad}` is not self-contained",
                p.display()
            );
        }
        for src in html.split("<img ").skip(1) {
            let src = src.split("src=\"").nth(1).unwrap();
            let src = &src[..src.find('"').unwrap()];
            let file = p.parent().unwrap().join(src);
            let img = image::open(&file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
            assert!(img.width() > 100 && img.height() > 100);
            images += 1;
        }
    }
    assert_eq!(
        images, 2,
        "one sheet per swept joint (door_hinge, drawer slide)"
    );
    let door_page = pages
        .iter()
        .find(|p| p.to_string_lossy().contains("cabinet_door"))
        .unwrap();
    let door_html = std::fs::read_to_string(door_page).unwrap();
    for needle in [
        "C001",
        "hint:",
        "limit-past-contact",
        "door_hinge",
        "Contacts at rest",
    ] {
        assert!(door_html.contains(needle), "door page mentions {needle}");
    }

    let Some(exe) = chromium() else { return };
    // 1. The DOM after load: a probe script counts images that decoded (naturalWidth > 0).
    let probe = door_page.with_file_name("probe.html");
    std::fs::write(
        &probe,
        door_html.replace(
            "</body>",
            "<script>window.addEventListener('load',function(){var a=[].slice.call(document.images);\
var ok=a.filter(function(i){return i.complete&&i.naturalWidth>0;}).length;\
var m=document.createElement('div');m.id='probe';m.textContent='IMAGES '+a.length+' LOADED '+ok;\
document.body.appendChild(m);});</script></body>",
        ),
    )
    .unwrap();
    let profile = tempfile::tempdir().unwrap();
    let dom = chromium_cmd(&exe, profile.path())
        .arg("--dump-dom")
        .arg(format!("file://{}", probe.display()))
        .output()
        .unwrap();
    let dom = String::from_utf8_lossy(&dom.stdout);
    assert!(
        dom.contains("IMAGES 1 LOADED 1"),
        "the probe saw every picture decode; DOM tail: {}",
        &dom[dom.len().saturating_sub(400)..]
    );
    // 2. A screenshot: the contact sheet's moving-part blue is on screen (a broken image
    // would show an icon and alt text, no blue).
    let shot = tmp.path().join("shot.png");
    let profile = tempfile::tempdir().unwrap();
    let status = chromium_cmd(&exe, profile.path())
        .arg(format!("--screenshot={}", shot.display()))
        .arg("--window-size=1200,2000")
        .arg(format!("file://{}", door_page.display()))
        .output()
        .unwrap();
    assert!(shot.exists(), "screenshot written: {status:?}");
    let shot = image::open(&shot).unwrap().to_rgb8();
    let blue = shot.pixels().filter(|p| is_bluish(p.0)).count();
    assert!(
        blue > 2000,
        "the picture's blue shows in the screenshot ({blue} px)"
    );
    let red = shot.pixels().filter(|p| p.0 == MARKER_RGB).count();
    assert!(red > 5, "the red contact marker shows ({red} px)");
}

#[test]
fn framing_the_moving_part_enlarges_it() {
    use articheck::render::asset::{Framing, RenderJob, render_asset};
    let tmp = tempfile::tempdir().unwrap();
    let urdf = scenario("cabinet_door", tmp.path());
    let asset =
        articheck::model::Asset::load(&urdf, &articheck::model::LoadOptions::default()).unwrap();
    let blue = |framing| {
        let job = RenderJob {
            joints: vec![("door_hinge".into(), 1.0)],
            width: 200,
            height: 150,
            view: Some(ViewSpec::preset(Preset::Iso)),
            framing,
            marks: Vec::new(),
            ao_samples: 0,
        };
        let r = render_asset(&asset, &job).unwrap();
        r.image
            .data
            .chunks_exact(3)
            .filter(|c| is_bluish([c[0], c[1], c[2]]))
            .count()
    };
    let (whole, moving) = (blue(Framing::Whole), blue(Framing::Moving));
    assert!(
        whole > 100,
        "the door shows when framing the whole asset ({whole} px)"
    );
    assert!(
        moving as f64 > 1.5 * whole as f64,
        "framing the door enlarges it: {moving} vs {whole} px"
    );
}

#[test]
fn normal_maps_face_the_camera_whatever_the_winding() {
    use articheck::render::Scene;
    use articheck::render::asset::render_view;
    use articheck::render::demo::box_mesh;
    // A cube with every triangle wound inwards (as in many real meshes).
    let mut mesh = box_mesh(Vec3::splat(-0.5), Vec3::splat(0.5));
    for t in &mut mesh.triangles {
        t.swap(1, 2);
    }
    let scene = Scene::new().with_part("cube", mesh, articheck::render::PartStyle::Static);
    let bvh = SceneBvh::build(&scene);
    let camera = ViewSpec::preset(Preset::Front).camera(scene.aabb().unwrap(), 1.0);
    let r = render_view(&scene, &bvh, &camera, 64, 64, 0);
    let n = r.normals();
    // Front view of the +X face: camera-frame normal (0, 0, 1) at the centre.
    let c = n.get(32, 32);
    assert!((c - Vec3::Z).length() < 1e-4, "centre normal {c}");
    let hit_pixels = r.hits.hits.iter().filter(|h| h.is_some()).count();
    assert!(hit_pixels > 500);
}

/// The pictures the closing notes cite, written where a person can open them:
/// `target/tmp/pictures/` (two of a shared refrigerator, one contact sheet of the
/// analytic cabinet door). Each must be a real, non-blank PNG of the asked size.
#[test]
fn pictures_for_the_record() {
    let out = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("pictures");
    std::fs::create_dir_all(&out).unwrap();
    let bin = env!("CARGO_BIN_EXE_articheck");
    let png_size = |p: &std::path::Path| {
        let b = std::fs::read(p).unwrap();
        assert_eq!(&b[1..4], b"PNG", "{}", p.display());
        (
            u32::from_be_bytes(b[16..20].try_into().unwrap()),
            u32::from_be_bytes(b[20..24].try_into().unwrap()),
            b.len(),
        )
    };
    if let Some(shared) = common::shared_assets() {
        let fridge = shared.join("kitchen-models/12036_refrigerator/mobility.urdf");
        for (name, joints) in [
            (
                "fridge_doors_open.png",
                vec!["joint_0=70deg", "joint_1=100deg"],
            ),
            ("fridge_closed.png", vec![]),
        ] {
            let path = out.join(name);
            let mut cmd = std::process::Command::new(bin);
            cmd.arg("render")
                .arg(&fridge)
                .arg("-o")
                .arg(&path)
                .args(["--size", "640x480"]);
            for j in joints {
                cmd.args(["--joint", j]);
            }
            let status = cmd.status().unwrap();
            assert!(status.success());
            let (w, h, bytes) = png_size(&path);
            assert_eq!((w, h), (640, 480));
            assert!(bytes > 5_000, "{name} looks blank ({bytes} bytes)");
        }
    }
    let scen = tempfile::tempdir().unwrap();
    let urdf = articheck::scenario::generate("cabinet_door", scen.path(), 0)
        .unwrap()
        .remove(0);
    let report = out.join("cabinet_door_report");
    let _ = std::fs::remove_dir_all(&report);
    let status = std::process::Command::new(bin)
        .arg("check")
        .arg(&urdf)
        .arg("--report")
        .arg(&report)
        .arg("-o")
        .arg(out.join("cabinet_door.json"))
        .status()
        .unwrap();
    assert_eq!(
        status.code(),
        Some(1),
        "the door's limit passes through the wall"
    );
    let sheets: Vec<_> = walk_pngs(&report);
    assert!(
        !sheets.is_empty(),
        "no contact sheet under {}",
        report.display()
    );
    for s in sheets {
        let (w, h, _) = png_size(&s);
        assert!(w > 300 && h > 200, "{}", s.display());
    }
}

fn walk_pngs(dir: &std::path::Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let p = e.path();
        if p.is_dir() {
            out.extend(walk_pngs(&p));
        } else if p.extension().is_some_and(|x| x == "png") {
            out.push(p);
        }
    }
    out
}

/// The page of the one asset of an HTML report written to `report`.
fn only_asset_page(report: &Path) -> String {
    let page = std::fs::read_dir(report)
        .unwrap()
        .flatten()
        .find(|e| e.path().is_dir())
        .map(|e| e.path().join("index.html"))
        .unwrap();
    std::fs::read_to_string(page).unwrap()
}

#[test]
fn with_depth_the_report_plots_the_depth_against_the_joint_value() {
    let tmp = tempfile::tempdir().unwrap();
    let door = scenario("cabinet_door", tmp.path());
    let report = tmp.path().join("report");
    let out = Command::new(bin())
        .arg("check")
        .arg(&door)
        .arg("--depth")
        .arg("--report")
        .arg(&report)
        .args(["-q", "-o"])
        .arg(tmp.path().join("report.txt"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1), "the door fails (C001)");
    let html = only_asset_page(&report);
    let svg = html
        .split("<svg class=\"depth\"")
        .nth(1)
        .expect("a depth plot");
    let svg = &svg[..svg.find("</svg>").unwrap()];
    assert!(svg.contains("class=\"profile\""), "{svg}");
    assert!(svg.contains("class=\"graze\""), "{svg}");
    assert_eq!(svg.matches("class=\"limit\"").count(), 2, "{svg}");
    assert!(!html.contains("http://"), "still self-contained");
}

/// The numbers of attribute `name` in every `<{tag} class="{class}"` of `svg`.
fn attr_values(svg: &str, tag: &str, class: &str, name: &str) -> Vec<f64> {
    svg.split(&format!("<{tag} class=\"{class}\""))
        .skip(1)
        .map(|el| {
            let key = format!(" {name}=\"");
            let i = el.find(&key).unwrap() + key.len();
            el[i..i + el[i..].find('"').unwrap()].parse().unwrap()
        })
        .collect()
}

/// The pixel pairs of the `<polyline class="q">` of `svg`.
fn q_points(svg: &str) -> Vec<[f64; 2]> {
    articheck::report::plot::polyline_points(svg, "q").expect("a q(t) line")
}

/// `check --simulate --report`: the asset page plots each simulated joint's settle
/// drift and each driven joint's q(t) during the reach test, inline, with finite
/// coordinates inside the picture and at most 200 points a line. Drawn to scale: the
/// hinge, which reaches both limits, touches both limit lines; the slider, stopped by
/// its neighbour on the way down, stays clear of its lower limit line.
#[test]
fn with_simulate_the_report_plots_q_of_t_for_settle_and_reach() {
    let tmp = tempfile::tempdir().unwrap();
    articheck::scenario::generate("dynamics", tmp.path(), 0).unwrap();
    let urdf = tmp
        .path()
        .join("dynamics/separated_pair/separated_pair.urdf");
    let report = tmp.path().join("report");
    let json = tmp.path().join("report.json");
    let out = Command::new(bin())
        .arg("check")
        .arg(&urdf)
        .args(["--simulate", "--format", "json", "--report"])
        .arg(&report)
        .arg("-o")
        .arg(&json)
        .output()
        .unwrap();
    assert!(out.status.code().is_some_and(|c| c <= 1), "{out:?}");
    let r: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    let reach = r["assets"][0]["dynamics"]["reach"]
        .as_array()
        .unwrap()
        .clone();
    let mut joints: Vec<&str> = reach.iter().map(|x| x["joint"].as_str().unwrap()).collect();
    joints.dedup();
    assert_eq!(joints, ["left_hinge", "right_slide"]);
    let html = only_asset_page(&report);
    let plots = |class: &str| -> Vec<String> {
        html.split(&format!("<svg class=\"{class}\""))
            .skip(1)
            .map(|s| s[..s.find("</svg>").unwrap()].to_string())
            .collect()
    };
    let (drift, reached) = (plots("drift"), plots("reach"));
    assert_eq!(drift.len(), 2, "a drift plot per simulated joint");
    assert_eq!(reached.len(), joints.len(), "a reach plot per driven joint");
    for svg in drift.iter().chain(&reached) {
        let pts = q_points(svg);
        assert!(pts.len() > 10 && pts.len() <= 200, "{}", pts.len());
        assert!(
            pts.iter().all(|p| p[0].is_finite()
                && p[1].is_finite()
                && (0.0..=360.0).contains(&p[0])
                && (0.0..=140.0).contains(&p[1])),
            "{svg}"
        );
    }
    for (joint, svg) in joints.iter().zip(&reached) {
        assert!(svg.contains(&format!("q(t) of {joint} ")), "{svg}");
        let limits = attr_values(svg, "line", "limit", "y1"); // lower, upper
        assert_eq!(limits.len(), 2);
        let pts = q_points(svg);
        // Pixel rows grow downward: the lowest value is the largest row.
        let bottom = pts.iter().map(|p| p[1]).fold(f64::NEG_INFINITY, f64::max);
        let top = pts.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min);
        let legs: Vec<&serde_json::Value> = reach.iter().filter(|x| x["joint"] == *joint).collect();
        for leg in legs {
            let (line, extreme) = if leg["direction"] == "lower" {
                (limits[0], bottom)
            } else {
                (limits[1], top)
            };
            if leg["stopped_by"].is_null() {
                assert!(
                    (line - extreme).abs() < 2.0,
                    "{joint} {leg}: {line} vs {extreme}"
                );
            } else {
                assert!(
                    (line - extreme).abs() > 10.0,
                    "{joint} {leg}: {line} vs {extreme}"
                );
            }
        }
    }
    assert!(
        !html.contains("<script") && !html.contains("http://"),
        "plots without script or external files"
    );
}
