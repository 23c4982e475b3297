//! Known-answer tests of `articheck compare` on generated assets, the shared corpus compared
//! with itself, and the two conventions of the PartNet dishwasher 12428.

mod common;

use articheck::compare::chamfer::compare_point_sets;
use articheck::compare::protocol::{Align, CompareOptions, Comparison, Normalize, compare_assets};
use articheck::compare::report;
use articheck::model::{Asset, LoadOptions};
use articheck::scenario::builder::{AssetSpec, Cuboid, JointSpec};
use glam::DVec3;
use std::path::{Path, PathBuf};

fn load(p: &Path) -> Asset {
    Asset::load(p, &LoadOptions::default()).unwrap()
}

fn opts(states: usize, points: usize, normalize: Normalize) -> CompareOptions {
    CompareOptions {
        states,
        points,
        part_points: points,
        threshold: 0.05,
        align: Align::None,
        normalize,
        seed: 3,
        keep_points: false,
    }
}

/// A 1×1×1 cabinet body with a 1×0.1×1 door on a hinge (or slide) at `origin` along `axis`.
fn cabinet(dir: &Path, name: &str, kind: &'static str, origin: DVec3, axis: DVec3) -> PathBuf {
    let mut spec = AssetSpec {
        name: name.into(),
        ..Default::default()
    };
    spec.link("body", vec![Cuboid::new(DVec3::ZERO, DVec3::ONE)])
        .link(
            "door",
            vec![Cuboid::new(
                DVec3::new(0.0, -0.1, 0.0),
                DVec3::new(1.0, 0.0, 1.0),
            )],
        )
        .joint(
            JointSpec::new("hinge", kind, "body", "door")
                .at(origin)
                .axis(axis)
                .limits(0.0, if kind == "prismatic" { 0.5 } else { 1.5 }),
        );
    spec.write(&dir.join(name), &serde_json::json!({})).unwrap()
}

fn compare(pred: &Path, gt: &Path, o: &CompareOptions) -> Comparison {
    compare_assets(&load(pred), &load(gt), o).unwrap()
}

#[test]
fn identical_assets_score_exactly_zero_and_one() {
    let t = tempfile::tempdir().unwrap();
    let a = cabinet(t.path(), "a", "revolute", DVec3::ZERO, DVec3::Z);
    let b = cabinet(t.path(), "b", "revolute", DVec3::ZERO, DVec3::Z);
    for normalize in [Normalize::Gt, Normalize::PerAsset, Normalize::None] {
        let c = compare(&a, &b, &opts(6, 20_000, normalize));
        assert_eq!(c.states.len(), 6);
        for s in &c.states {
            assert_eq!((s.whole.cd, s.whole.cd_squared_sum), (0.0, 0.0));
            assert_eq!(s.whole.fscore, 1.0);
            assert_eq!(s.parts[0].metrics.unwrap().cd, 0.0);
        }
        assert_eq!((c.summary.cd, c.summary.fscore), (0.0, 1.0));
        let j = &c.joints[0];
        assert!(j.type_match);
        assert_eq!((j.axis_error_rad, j.pivot_error), (Some(0.0), Some(0.0)));
        assert_eq!(j.range_error.unwrap().sum, 0.0);
        assert!(c.physical.same_as_protocol);
        let corr = j.correspondence.as_ref().unwrap();
        assert!(corr.same_physical_travel && corr.direction == 1.0);
    }
}

/// The unit cube vs the same cube moved by d along x (`--normalize none`, asset units). The
/// closed form and the bound are those of `chamfer::tests::cube_moved_along_x_matches_the_closed_form`:
/// continuum mean L = (d + 2d² + (1 − (1−2d)³)/6)/6 per direction; a finite sample adds at most
/// ≈ 0.5·sqrt(A/N) (A = 6), Monte-Carlo error σ ≤ d/sqrt(N); we assert L − 5σ ≤ mean ≤
/// L + 0.5·sqrt(6/N) + 5σ.
#[test]
fn translated_prediction_gives_the_closed_form_directional_distances() {
    let t = tempfile::tempdir().unwrap();
    let (d, n) = (0.1f64, 60_000usize);
    let cube = |name: &str, x: f64| {
        let mut spec = AssetSpec {
            name: name.into(),
            ..Default::default()
        };
        spec.link(
            "body",
            vec![Cuboid::new(
                DVec3::new(x, 0.0, 0.0),
                DVec3::new(1.0 + x, 1.0, 1.0),
            )],
        );
        spec.write(&t.path().join(name), &serde_json::json!({}))
            .unwrap()
    };
    let (gt, pred) = (cube("gt", 0.0), cube("pred", d));
    let c = compare(&pred, &gt, &opts(1, n, Normalize::None));
    let continuum = (d + 2.0 * d * d + (1.0 - (1.0 - 2.0 * d).powi(3)) / 6.0) / 6.0;
    let sigma = d / (n as f64).sqrt();
    let upper = continuum + 0.5 * (6.0 / n as f64).sqrt() + 5.0 * sigma;
    for m in [c.summary.accuracy, c.summary.completeness] {
        assert!(
            m >= continuum - 5.0 * sigma && m <= upper,
            "{m} not in [{continuum}, {upper}]"
        );
    }
    // The same in the GT-normalised frame: every length divides by the GT's largest side (1),
    // and `gt` normalisation keeps the misplacement (unlike per-asset).
    // (The normalised vertices round differently in f32, so the samples are independent of
    // the asset-unit ones: the same bound applies, not equality.)
    let g = compare(&pred, &gt, &opts(1, n, Normalize::Gt));
    assert_eq!(g.normalization.gt.scale, 1.0);
    for m in [g.summary.accuracy, g.summary.completeness] {
        assert!(m >= continuum - 5.0 * sigma && m <= upper, "{m}");
    }
    let per_asset = compare(&pred, &gt, &opts(1, n, Normalize::PerAsset));
    assert!(per_asset.summary.cd < 0.01, "{}", per_asset.summary.cd);
    // Rigid alignment recovers the shift and reports it.
    let mut o = opts(1, n, Normalize::None);
    o.align = Align::Rigid;
    let r = compare(&pred, &gt, &o);
    let tr = r.alignment.translation.unwrap();
    assert!((tr - DVec3::new(-d, 0.0, 0.0)).length() < 2e-3, "{tr}");
    assert!(r.summary.cd < 0.01);
}

/// The point clouds a comparison keeps are the ones its metrics were computed on: on each
/// asset's surface in the comparison frame, as many as asked, and giving the same metrics again.
#[test]
fn kept_point_clouds_are_the_measured_ones() {
    let t = tempfile::tempdir().unwrap();
    let (gt, pred) = (
        cabinet(t.path(), "gt", "revolute", DVec3::ZERO, DVec3::Z),
        cabinet(
            t.path(),
            "pred",
            "revolute",
            DVec3::new(0.2, 0.0, 0.0),
            DVec3::Z,
        ),
    );
    let n = 4_000;
    let plain = compare(&pred, &gt, &opts(3, n, Normalize::None));
    assert!(plain.states.iter().all(|s| s.points.is_none()));
    let mut o = opts(3, n, Normalize::None);
    o.keep_points = true;
    let kept = compare(&pred, &gt, &o);
    assert_eq!(kept.states.len(), 3);
    for (s, p) in kept.states.iter().zip(&plain.states) {
        let [pc, gc] = s.points.as_ref().expect("points kept");
        assert_eq!((pc.len(), gc.len()), (n, n));
        let again = compare_point_sets(pc, gc, 0.05).unwrap();
        assert_eq!(again, s.whole);
        // Keeping them changes nothing measured.
        assert_eq!(s.whole, p.whole);
    }
}

#[test]
fn axis_rotated_five_degrees_reads_five_degrees_with_either_sign() {
    let t = tempfile::tempdir().unwrap();
    let gt = cabinet(t.path(), "gt", "revolute", DVec3::ZERO, DVec3::Z);
    let a = 5f64.to_radians();
    let tilted = DVec3::new(a.sin(), 0.0, a.cos());
    for (name, axis) in [("p", tilted), ("n", -tilted)] {
        let pred = cabinet(t.path(), name, "revolute", DVec3::ZERO, axis);
        let c = compare(&pred, &gt, &opts(2, 2_000, Normalize::Gt));
        let j = &c.joints[0];
        assert!((j.axis_error_deg.unwrap() - 5.0).abs() < 1e-9, "{j:?}");
        assert!((j.axis_error_rad.unwrap() - a).abs() < 1e-11);
        // Both axis lines pass through the origin: they intersect.
        assert!(j.pivot_error.unwrap() < 1e-12);
    }
}

#[test]
fn pivot_shift_perpendicular_reads_d_and_along_the_axis_reads_zero() {
    let t = tempfile::tempdir().unwrap();
    let gt = cabinet(t.path(), "gt", "revolute", DVec3::ZERO, DVec3::Z);
    let d = 0.13;
    let across = cabinet(
        t.path(),
        "across",
        "revolute",
        DVec3::new(d * 0.6, -d * 0.8, 0.0),
        DVec3::Z,
    );
    let c = compare(&across, &gt, &opts(2, 2_000, Normalize::Gt));
    let j = &c.joints[0];
    assert!((j.pivot_error_asset.unwrap() - d).abs() < 1e-9, "{j:?}");
    // GT reference bbox: body [0,1]³ plus the door y ∈ [−0.1, 0]: largest side 1.1.
    assert!((c.normalization.to_gt_asset_units - 1.1).abs() < 1e-6);
    assert!((j.pivot_error.unwrap() - d / 1.1).abs() < 1e-6);
    let along = cabinet(
        t.path(),
        "along",
        "revolute",
        DVec3::new(0.0, 0.0, 0.4),
        DVec3::Z,
    );
    let c = compare(&along, &gt, &opts(2, 2_000, Normalize::Gt));
    assert!(c.joints[0].pivot_error.unwrap() < 1e-12);
    assert!(c.joints[0].pivot_error_asset.unwrap() < 1e-12);
}

#[test]
fn prismatic_pivot_is_null_not_zero() {
    let t = tempfile::tempdir().unwrap();
    let gt = cabinet(t.path(), "gt", "prismatic", DVec3::ZERO, DVec3::NEG_Y);
    let pred = cabinet(t.path(), "p", "prismatic", DVec3::ZERO, DVec3::NEG_Y);
    let c = compare(&pred, &gt, &opts(3, 2_000, Normalize::Gt));
    assert_eq!(c.joints[0].pivot_error, None);
    let v = report::to_json(&c, &pred, &gt);
    assert_eq!(v["schema"], "articheck.compare/1");
    assert_eq!(v["matching"]["pairs"][0]["pred"], "hinge");
    for k in [
        "states",
        "joints",
        "parts",
        "summary",
        "conventions",
        "normalization",
        "alignment",
    ] {
        assert!(!v[k].is_null(), "{k}");
    }
    let j = &v["joints"][0];
    assert!(j["pivot_error"].is_null() && j["pivot_error_asset"].is_null());
    assert_eq!(j["axis_error_deg"], 0.0);
    assert_eq!(j["type_match"], true);
    for k in ["cd", "cd_squared_sum", "precision", "recall", "fscore"] {
        assert!(v["summary"][k].is_number(), "{k}");
    }
    assert_eq!(v["summary"]["cd"], 0.0);
}

#[test]
fn every_shared_asset_compared_with_itself_is_perfect() {
    let Some(root) = common::shared_assets() else {
        return;
    };
    let files = articheck::pipeline::collect_urdfs(&[root]).unwrap();
    assert!(!files.is_empty());
    for f in files {
        let a = load(&f);
        let c = match compare_assets(&a, &a, &opts(2, 5_000, Normalize::Gt)) {
            Ok(c) => c,
            Err(e) => panic!("{}: {e}", f.display()),
        };
        let name = f.display();
        for s in &c.states {
            assert_eq!(s.whole.cd, 0.0, "{name} state {}", s.index);
            assert_eq!(s.whole.fscore, 1.0, "{name}");
            for p in &s.parts {
                if let Some(m) = p.metrics {
                    assert_eq!((m.cd, m.fscore), (0.0, 1.0), "{name} {}", p.pred);
                }
            }
        }
        assert_eq!(c.matching.unmatched_pred.len(), 0, "{name}");
        for j in &c.joints {
            assert_eq!(
                j.pred, j.gt,
                "{name}: self-matching pairs each joint with itself"
            );
            assert_eq!(j.axis_error_rad, Some(0.0), "{name} {}", j.pred);
            assert!(j.pivot_error.is_none_or(|p| p == 0.0), "{name} {}", j.pred);
        }
        assert!(c.physical.same_as_protocol, "{name}");
    }
}

/// kitchen-models (door origin rpy −π/2, limits [0, π/2], 4 prismatic buttons) as the
/// prediction against gensim2 (buttons fixed, door limits [−π/2, 0], q = 0 open) as the GT.
/// The door is the same physical hinge with the same physical travel, declared with a zero
/// offset of π/2; the protocol samples each from its own reference (kitchen: closed→open,
/// gensim2: open→closed), so its states are the same poses only in reverse order.
#[test]
fn dishwasher_conventions_same_geometry_at_matching_states_different_declared_ranges() {
    let Some(root) = common::shared_assets() else {
        return;
    };
    let pred = root.join("kitchen-models/12428_dishwasher/mobility.urdf");
    let gt = root.join("gensim2/12428_dishwasher_gensim2/mobility.urdf");
    let n = 20_000;
    let c = compare(&pred, &gt, &opts(6, n, Normalize::Gt));
    eprintln!("{}", report::to_text(&c, &pred, &gt));
    assert_eq!(c.matching.pred_movable, 5);
    assert_eq!(c.matching.gt_movable, 1);
    assert_eq!(c.joints.len(), 1);
    let j = &c.joints[0];
    assert_eq!((j.pred.as_str(), j.gt.as_str()), ("joint_4", "joint_4"));
    assert_eq!(c.matching.unmatched_pred.len(), 4);
    assert!(j.type_match);
    assert!(j.axis_error_deg.unwrap() < 1e-6);
    assert!(j.pivot_error_asset.unwrap() < 1e-6);
    // Declared ranges differ by the zero offset at both ends.
    let r = j.range_error.unwrap();
    let h = std::f64::consts::FRAC_PI_2;
    assert!(
        (r.lower - h).abs() < 1e-9 && (r.upper - h).abs() < 1e-9,
        "{r:?}"
    );
    // ... while the physical travel is the same.
    let k = j.correspondence.as_ref().unwrap();
    assert_eq!(k.direction, 1.0);
    assert!((k.zero_offset - h).abs() < 2e-3, "{k:?}");
    assert!(k.same_physical_travel, "{k:?}");
    // Protocol states: the same poses only reversed, so the door disagrees except near
    // the middle; at the physically matching states the geometry agrees to the sampling floor.
    assert!(!c.physical.same_as_protocol);
    let ph = c.physical.summary.unwrap();
    let floor = 0.5 * (c.states[0].whole.points[1] as f64).recip().sqrt();
    eprintln!(
        "protocol CD {} F {}; physical CD {} F {}",
        c.summary.cd, c.summary.fscore, ph.cd, ph.fscore
    );
    assert!(
        ph.cd < 3.0 * floor * 2.0,
        "physical CD {} floor {floor}",
        ph.cd
    );
    assert!(c.summary.cd > 3.0 * ph.cd);
    assert!(ph.fscore > 0.99);
    // Protocol state 0 (kitchen closed vs gensim2 open) vs state 5 (open vs closed) are the
    // worst; the reversed pairing of protocol state i is physical state i.
    for (s, p) in c.states.iter().zip(&c.physical.states) {
        assert!(p.whole.cd <= s.whole.cd + 1e-3, "state {}", s.index);
    }
}

fn articheck(args: &[&std::ffi::OsStr]) -> (i32, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_articheck"))
        .arg("compare")
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn cli_single_pair_directories_and_bad_input() {
    let t = tempfile::tempdir().unwrap();
    let (pred, gt) = (t.path().join("pred"), t.path().join("gt"));
    for (root, shift) in [(&pred, 0.05), (&gt, 0.0)] {
        for (cat, name) in [("cabinet", "a"), ("cabinet", "b"), ("door", "c")] {
            cabinet(
                &root.join(cat),
                name,
                "revolute",
                DVec3::new(shift, 0.0, 0.0),
                DVec3::Z,
            );
        }
    }
    // One file only on each side.
    cabinet(&pred.join("extra"), "x", "revolute", DVec3::ZERO, DVec3::Z);
    cabinet(&gt.join("missing"), "y", "revolute", DVec3::ZERO, DVec3::Z);
    let os = |s: &str| std::ffi::OsString::from(s);
    let small = ["--points", "2000", "--states", "2"].map(os);
    let mut args = vec![
        pred.clone().into_os_string(),
        gt.clone().into_os_string(),
        os("--format"),
        os("json"),
    ];
    args.extend(small.iter().cloned());
    let refs: Vec<&std::ffi::OsStr> = args.iter().map(|a| a.as_os_str()).collect();
    let (code, out, err) = articheck(&refs);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["rows"].as_array().unwrap().len(), 3);
    assert_eq!(v["categories"]["cabinet"]["assets"], 2);
    assert_eq!(v["categories"]["door"]["assets"], 1);
    assert_eq!(v["overall"]["assets"], 3);
    assert!((v["overall"]["pivot_error_mean"].as_f64().unwrap() - 0.05 / 1.1).abs() < 1e-6);
    assert_eq!(v["unmatched_pred"][0], "extra/x/x.urdf");
    assert_eq!(v["unmatched_gt"][0], "missing/y/y.urdf");

    // A single pair, text output to a file.
    let a = gt.join("cabinet/a/a.urdf");
    let report = t.path().join("r.txt");
    let mut args = vec![
        a.clone().into_os_string(),
        a.clone().into_os_string(),
        os("-o"),
        report.clone().into_os_string(),
    ];
    args.extend(small.iter().cloned());
    let refs: Vec<&std::ffi::OsStr> = args.iter().map(|a| a.as_os_str()).collect();
    assert_eq!(articheck(&refs).0, 0);
    assert!(
        std::fs::read_to_string(&report)
            .unwrap()
            .contains("hinge -> hinge")
    );

    // Bad input: exit 2 with a message, never a panic.
    let missing = t.path().join("nope.urdf");
    for bad in [
        vec![missing.clone().into_os_string(), a.clone().into_os_string()],
        vec![a.clone().into_os_string(), pred.clone().into_os_string()],
        vec![
            a.clone().into_os_string(),
            a.clone().into_os_string(),
            os("--states"),
            os("0"),
        ],
        vec![
            a.clone().into_os_string(),
            a.clone().into_os_string(),
            os("--threshold=-1"),
        ],
    ] {
        let refs: Vec<&std::ffi::OsStr> = bad.iter().map(|a| a.as_os_str()).collect();
        let (code, _, err) = articheck(&refs);
        assert_eq!(code, 2, "{bad:?}: {err}");
        assert!(
            err.starts_with("articheck: ") && !err.contains("panicked"),
            "{err}"
        );
    }
    let empty = t.path().join("empty.urdf");
    std::fs::write(&empty, "<robot name=\"e\"><link name=\"l\"/></robot>").unwrap();
    let (code, _, err) = articheck(&[empty.as_os_str(), a.as_os_str()]);
    assert_eq!(code, 2);
    assert!(
        err.contains("no link has visual or collision geometry"),
        "{err}"
    );
}

/// A shared asset against its calibrated copy (`articheck calibrate --graze 0`, limits
/// narrowed at the first contacts: the box's flaps only graze each other, which calibrate
/// would otherwise leave alone): same joints and geometry, so axis and pivot errors are 0 and the reference
/// state is identical; the range error is exactly the calibration's change of the limits.
#[test]
fn calibrated_copy_differs_only_in_the_ranges() {
    let Some(root) = common::shared_assets() else {
        return;
    };
    let t = tempfile::tempdir().unwrap();
    let src = root.join("kitchen-models/100154_box");
    let dir = t.path().join("box");
    std::fs::create_dir_all(dir.join("textured_objs")).unwrap();
    for e in std::fs::read_dir(src.join("textured_objs")).unwrap() {
        let e = e.unwrap();
        std::fs::copy(e.path(), dir.join("textured_objs").join(e.file_name())).unwrap();
    }
    std::fs::copy(src.join("mobility.urdf"), dir.join("mobility.urdf")).unwrap();
    let (orig, cal) = (dir.join("mobility.urdf"), dir.join("calibrated.urdf"));
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_articheck"))
        .args(["calibrate", "--graze", "0"])
        .arg(&orig)
        .arg("-o")
        .arg(&cal)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let c = compare(&cal, &orig, &opts(3, 5_000, Normalize::Gt));
    let (ca, oa) = (load(&cal), load(&orig));
    let limits = |a: &Asset, name: &str| {
        a.kinematics
            .as_ref()
            .unwrap()
            .joint(name)
            .unwrap()
            .limits
            .unwrap()
    };
    let mut changed = 0;
    for j in &c.joints {
        assert_eq!(j.pred, j.gt);
        assert_eq!(j.axis_error_rad, Some(0.0));
        assert_eq!(j.pivot_error, Some(0.0));
        let (p, g) = (limits(&ca, &j.pred), limits(&oa, &j.gt));
        let r = j.range_error.unwrap();
        assert!(
            (r.lower - (p.0 - g.0).abs()).abs() < 1e-12
                && (r.upper - (p.1 - g.1).abs()).abs() < 1e-12
        );
        changed += (r.sum > 0.0) as usize;
    }
    assert!(changed > 0, "calibration changed no limit");
    assert_eq!(c.states[0].whole.cd, 0.0);
    assert_eq!(c.states[0].whole.fscore, 1.0);
}
