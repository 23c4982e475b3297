//! `articheck snap` and the continuous/limited classifier: the perturbed hinged
//! family is snapped back onto its true hinges, exact assets are left byte for
//! byte, nothing moves at q = 0, and the shared assets' rotations are classified
//! as recorded (each looked at).

mod common;

use articheck::compare::joint_error::{axis_error_deg, line_distance};
use articheck::model::urdf::GeometryRole;
use articheck::model::{Asset, LoadOptions};
use articheck::snap::{self, Alignment, SnapOptions, normal::Class};
use glam::{DAffine3, DVec3};
use std::path::{Path, PathBuf};

fn load(path: &Path) -> Asset {
    Asset::load(path, &LoadOptions::default()).unwrap()
}

fn reparse(path: &Path, text: &str) -> Asset {
    Asset::from_bytes(path, text.as_bytes(), &LoadOptions::default())
}

/// `snap`'s own path: snapped, then verified by sweeping before and after.
fn verified(asset: &Asset) -> snap::verify::Verified {
    snap::verify::snap_verified(
        asset,
        &LoadOptions::default(),
        &SnapOptions::default(),
        &Default::default(),
    )
    .unwrap()
}

fn truth(urdf: &Path) -> serde_json::Value {
    let t = std::fs::read_to_string(urdf.with_file_name("truth.json")).unwrap();
    serde_json::from_str::<serde_json::Value>(&t).unwrap()["hinged"].clone()
}

fn v3(v: &serde_json::Value) -> DVec3 {
    DVec3::new(
        v[0].as_f64().unwrap(),
        v[1].as_f64().unwrap(),
        v[2].as_f64().unwrap(),
    )
}

/// The world axis and pivot of joint `name` at the reference.
fn joint_line(asset: &Asset, name: &str) -> (DVec3, DVec3) {
    let kin = asset.kinematics.as_ref().unwrap();
    let ji = kin.joint_index[name];
    let j = kin.joints[ji].as_ref().unwrap();
    let poses = kin.link_poses(&kin.reference().0);
    let frame = poses[j.parent].unwrap() * j.origin;
    (frame.translation, frame.matrix3 * j.axis.unwrap())
}

/// World pose at q = 0 of every visual, collision and inertial of every link.
fn element_poses(asset: &Asset) -> Vec<(String, DAffine3)> {
    let robot = asset.robot.as_ref().unwrap();
    let kin = asset.kinematics.as_ref().unwrap();
    let poses = kin.link_poses(&vec![0.0; robot.joints.len()]);
    let mut out = Vec::new();
    for (li, link) in robot.links.iter().enumerate() {
        let Some(p) = poses[li] else { continue };
        for (k, v) in link.visuals.iter().enumerate() {
            out.push((
                format!("{} visual {k}", link.name),
                p * v.origin.to_affine(),
            ));
        }
        for (k, c) in link.collisions.iter().enumerate() {
            out.push((
                format!("{} collision {k}", link.name),
                p * c.origin.to_affine(),
            ));
        }
        if let Some(i) = &link.inertial {
            out.push((format!("{} inertial", link.name), p * i.origin.to_affine()));
        }
    }
    out
}

fn assert_same_poses(before: &Asset, after: &Asset, what: &str) {
    let (a, b) = (element_poses(before), element_poses(after));
    assert_eq!(a.len(), b.len(), "{what}");
    for ((name, pa), (_, pb)) in a.iter().zip(&b) {
        let dt = (pa.translation - pb.translation).length();
        let dr = (pa.matrix3 - pb.matrix3)
            .abs()
            .to_cols_array()
            .into_iter()
            .fold(0.0, f64::max);
        assert!(
            dt <= 1e-9 && dr <= 1e-9,
            "{what}: {name} moved by {dt:e} (rotation {dr:e})"
        );
    }
}

fn family(seed: u64) -> (tempfile::TempDir, Vec<PathBuf>, Vec<PathBuf>) {
    let dir = tempfile::tempdir().unwrap();
    let written = articheck::scenario::generate("hinged", dir.path(), seed).unwrap();
    let (perturbed, exact): (Vec<PathBuf>, Vec<PathBuf>) = written
        .into_iter()
        .partition(|p| p.components().any(|c| c.as_os_str() == "hinged"));
    (dir, perturbed, exact)
}

fn alignment<'a>(all: &'a [Alignment], joint: &str) -> &'a Alignment {
    all.iter().find(|a| a.joint == joint).unwrap()
}

/// Class, axis error before and after, pivot-line error before and after.
type Row = (String, f64, f64, Option<f64>, Option<f64>);

#[test]
fn snap_recovers_every_perturbed_hinge_and_the_ablation_shows_it() {
    let mut rows = Vec::new();
    for seed in [1u64, 2, 3] {
        let (_dir, perturbed, _) = family(seed);
        assert_eq!(perturbed.len(), 8);
        for urdf in &perturbed {
            let t = truth(urdf);
            let (axis, pivot) = (v3(&t["axis"]), v3(&t["pivot"]));
            let tilt = t["axis_tilt_deg"].as_f64().unwrap();
            let offset = t["pivot_offset"].as_f64().unwrap();
            assert!((1.0..=10.0).contains(&tilt) && (0.002..=0.02).contains(&offset));
            let asset = load(urdf);
            // The command's own path: snapped, then verified by sweeping before and after.
            let v = verified(&asset);
            assert!(
                v.verdicts.iter().all(|v| v.kept),
                "{}: {:?}",
                urdf.display(),
                v.verdicts
            );
            let (text, edits, alignments) = (v.text, v.edits, v.alignments);
            let a = alignment(&alignments, "hinge");
            assert_eq!(
                serde_json::to_value(a.class).unwrap(),
                t["class"],
                "{}: {a:?}",
                urdf.display()
            );
            assert_eq!(edits.len(), 1, "{}: {a:?}", urdf.display());
            let after = reparse(urdf, &text);
            assert_same_poses(&asset, &after, &urdf.display().to_string());
            let (p0, a0) = joint_line(&asset, "hinge");
            let (p1, a1) = joint_line(&after, "hinge");
            let rotational = a.class != Class::Translation;
            let before_axis = axis_error_deg(a0, axis).unwrap();
            let after_axis = axis_error_deg(a1, axis).unwrap();
            let before_pivot = rotational.then(|| line_distance(p0, a0, pivot, axis).unwrap());
            let after_pivot = rotational.then(|| line_distance(p1, a1, pivot, axis).unwrap());
            assert!(
                after_axis <= 0.25,
                "{}: axis {after_axis}° off after snapping",
                urdf.display()
            );
            if let Some(p) = after_pivot {
                assert!(
                    p <= 5e-4,
                    "{}: pivot line {p} off after snapping",
                    urdf.display()
                );
            }
            rows.push((
                t["class"].as_str().unwrap().to_string(),
                before_axis,
                after_axis,
                before_pivot,
                after_pivot,
            ));
        }
    }
    // The ablation (Sketch2Arti, "Geometric snapping"): errors without and with it.
    let mean = |f: &dyn Fn(&Row) -> Option<f64>| {
        let v: Vec<f64> = rows.iter().filter_map(f).collect();
        (
            v.iter().sum::<f64>() / v.len() as f64,
            v.iter().cloned().fold(0.0, f64::max),
        )
    };
    let (ba, bam) = mean(&|r| Some(r.1));
    let (aa, aam) = mean(&|r| Some(r.2));
    let (bp, bpm) = mean(&|r| r.3);
    let (ap, apm) = mean(&|r| r.4);
    eprintln!("ablation over {} perturbed hinges (3 seeds):", rows.len());
    eprintln!("| | axis error mean / max (deg) | pivot line error mean / max (mm) |");
    eprintln!(
        "| without snapping | {ba:.3} / {bam:.3} | {:.3} / {:.3} |",
        bp * 1e3,
        bpm * 1e3
    );
    eprintln!(
        "| with snapping | {aa:.5} / {aam:.5} | {:.5} / {:.5} |",
        ap * 1e3,
        apm * 1e3
    );
    assert!(aa < ba / 20.0 && ap < bp / 20.0);
}

#[test]
fn snapping_an_exact_asset_changes_nothing_and_the_classifier_is_right_on_every_case() {
    let (_dir, _, exact) = family(0);
    assert_eq!(exact.len(), 9);
    for urdf in &exact {
        let t = truth(urdf);
        let asset = load(urdf);
        let (text, edits, alignments) = snap::snap_asset(&asset, &SnapOptions::default()).unwrap();
        let a = alignment(&alignments, "hinge");
        assert_eq!(
            serde_json::to_value(a.class).unwrap(),
            t["class"],
            "{}",
            urdf.display()
        );
        assert!(edits.is_empty(), "{}: {edits:?}", urdf.display());
        assert_eq!(text, asset.source.text, "{}", urdf.display());
        // The faucet lever is a classifier case: its hinge edge touches the round
        // column over too short a stretch to count as a boundary.
        if urdf.parent().unwrap().ends_with("faucet_handle") {
            continue;
        }
        assert_eq!(
            a.boundary,
            snap::Boundary::Found,
            "{}: {a:?}",
            urdf.display()
        );
        assert!(a.axis_off_deg.unwrap() < 1e-3, "{}: {a:?}", urdf.display());
    }
}

#[test]
fn the_fan_uses_its_symmetry_not_its_off_centre_box() {
    let (_dir, _, exact) = family(0);
    let fan = exact
        .iter()
        .find(|p| p.parent().unwrap().ends_with("fan"))
        .unwrap();
    let all = snap::align_asset(&load(fan), &SnapOptions::default());
    let a = alignment(&all, "hinge");
    assert_eq!(a.rule, snap::Rule::Symmetry);
    assert_eq!(a.symmetry.as_deref(), Some("3-fold"));
    // The box rule would put the pivot a few centimetres off the hub.
    let mesh = {
        let asset = load(fan);
        asset.collision_mesh(1).0
    };
    let obb = snap::obb::Obb::of(&mesh).unwrap();
    let off = (obb.centre - DVec3::new(0.0, obb.centre.y, 0.0)).length();
    assert!(off > 0.01, "box centre only {off} off the hub");
    assert!(a.pivot_off.unwrap() < 1e-6);
}

#[test]
fn snapped_text_keeps_every_other_byte() {
    let (_dir, perturbed, _) = family(4);
    let door = perturbed
        .iter()
        .find(|p| p.parent().unwrap().ends_with("door"))
        .unwrap();
    // Decorate the generated URDF with what writers drop: comments, <gazebo>, odd spacing.
    let plain = std::fs::read_to_string(door).unwrap();
    let decorated = plain
        .replace("<robot name=\"door\">", "<robot name=\"door\">\n  <!-- a comment -->\n  <gazebo reference=\"part\"><material>Gazebo/Red</material></gazebo>")
        .replace("<axis xyz=", "<axis   xyz=");
    std::fs::write(door, &decorated).unwrap();
    let asset = load(door);
    let (text, edits, _) = snap::snap_asset(&asset, &SnapOptions::default()).unwrap();
    assert_eq!(edits.len(), 1);
    // Every line is either unchanged, an inserted <origin>, or an origin/axis line whose
    // xyz value alone changed.
    let blank = |l: &str| match l.find("xyz=\"") {
        Some(i) => {
            let rest = &l[i + 5..];
            format!("{}xyz=\"…{}", &l[..i], &rest[rest.find('"').unwrap()..])
        }
        None => l.to_string(),
    };
    let before: Vec<&str> = decorated.lines().collect();
    let after: Vec<&str> = text.lines().collect();
    let (mut i, mut k, mut inserted) = (0, 0, 0);
    while i < before.len() {
        let (b, a) = (before[i], after[k]);
        if b == a {
            i += 1;
        } else if a.trim_start().starts_with("<origin xyz=") && after.get(k + 1) == Some(&b) {
            inserted += 1; // an <origin> added to an element that had none
        } else {
            assert!(b.contains("<origin") || b.contains("<axis"), "{b} -> {a}");
            assert_eq!(blank(b), blank(a));
            i += 1;
        }
        k += 1;
    }
    assert_eq!(k, after.len());
    assert_eq!(
        inserted, 2,
        "the part's visual and collision had no <origin>"
    );
    assert!(text.contains("<!-- a comment -->") && text.contains("Gazebo/Red"));
}

#[test]
fn a_snapped_door_carrying_a_lever_keeps_the_lever_in_place() {
    let (_dir, perturbed, _) = family(5);
    let door = perturbed
        .iter()
        .find(|p| p.parent().unwrap().ends_with("door"))
        .unwrap();
    // Hang a lever on the door by its own joint, so the door's snap must compensate it.
    let text = std::fs::read_to_string(door).unwrap().replace(
        "</robot>",
        "  <link name=\"lever\">\n    <visual>\n      <origin xyz=\"0.01 0 0\" rpy=\"0.1 0.2 0.3\"/>\n      <geometry><box size=\"0.02 0.02 0.1\"/></geometry>\n    </visual>\n  </link>\n  <joint name=\"lever_joint\" type=\"revolute\">\n    <parent link=\"part\"/>\n    <child link=\"lever\"/>\n    <origin xyz=\"0.5 -0.03 0.4\" rpy=\"0 0.3 0\"/>\n    <axis xyz=\"0 1 0\"/>\n    <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>\n  </joint>\n</robot>",
    );
    std::fs::write(door, &text).unwrap();
    let asset = load(door);
    let (out, edits, _) = snap::snap_asset(&asset, &SnapOptions::default()).unwrap();
    assert!(edits.iter().any(|e| e.joint == "hinge"));
    assert_same_poses(&asset, &reparse(door, &out), "door with lever");
}

fn shared_urdfs() -> Option<Vec<PathBuf>> {
    let root = common::shared_assets()?;
    Some(articheck::pipeline::collect_urdfs(&[root]).unwrap())
}

/// Every rotating joint of the shared assets, as classified (after looking at each
/// part; the note of issue 12 explains each disagreement with the declared type).
#[test]
fn shared_rotations_are_classified_as_recorded() {
    let Some(files) = shared_urdfs() else {
        return;
    };
    let mut got = Vec::new();
    for f in &files {
        let name = f
            .strip_prefix(common::shared_assets().unwrap())
            .unwrap()
            .to_string_lossy()
            .to_string();
        // Robot links are neither doors nor wheels: the rule says nothing about them.
        if ["pr2", "hyq", "shadow_hand"]
            .iter()
            .any(|r| name.contains(r))
        {
            continue;
        }
        let asset = load(f);
        for a in snap::align_asset(&asset, &SnapOptions::default()) {
            if a.class == Class::Translation {
                continue;
            }
            got.push(format!(
                "{name} {} {} {}",
                a.joint,
                a.declared_type.name(),
                serde_json::to_value(a.class).unwrap().as_str().unwrap()
            ));
        }
    }
    let recorded: Vec<&str> = RECORDED
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect();
    if std::env::var("PRINT_CLASSES").is_ok() {
        eprintln!("{}", got.join("\n"));
    }
    assert_eq!(got, recorded);
}

/// Disagreements with the declared type, after looking at each part:
/// * kitchen-models/149_faucet joint_2 (declared continuous, classified limited): the
///   gooseneck spout, a tube mostly along its swivel axis, so its surface faces
///   sideways; it does swivel freely, the rule is wrong here (the sweep finds no
///   contact, so A003 stays silent).
/// * kitchen-models/103104_stapler joint_0/joint_1 (declared revolute, classified
///   continuous): the stapler's arms are taller than wide and their largest faces are
///   their sides, perpendicular to the hinge; they are hinged, the rule is wrong here
///   (a limited range, so A004 stays silent).
/// * the double pendulum (continuous, continuous): flat arms turning about their face
///   normal, as a wheel would; right.
const RECORDED: &str = "
example-robot-data/double_pendulum_continuous/example-robot-data/robots/double_pendulum_description/urdf/double_pendulum_continuous.urdf joint1 continuous continuous
example-robot-data/double_pendulum_continuous/example-robot-data/robots/double_pendulum_description/urdf/double_pendulum_continuous.urdf joint2 continuous continuous
genesis/3763_bottle/mobility.urdf joint_0 continuous continuous
genesis/fridge0015_glb/d1bb1e76ecd549767fd650aa211e3ce29be75ad6.urdf fridge0015_door01 revolute limited
genesis/fridge0015_glb/d1bb1e76ecd549767fd650aa211e3ce29be75ad6.urdf fridge0015_door02 revolute limited
gensim2/10040_laptop/mobility.urdf joint_1 revolute limited
gensim2/100952_switch/mobility.urdf joint_0 revolute limited
gensim2/102622_toilet/mobility.urdf joint_0 revolute limited
gensim2/12428_dishwasher_gensim2/mobility.urdf joint_4 revolute limited
kitchen-models/100154_box/mobility.urdf joint_0 revolute limited
kitchen-models/100154_box/mobility.urdf joint_1 revolute limited
kitchen-models/100154_box/mobility.urdf joint_2 revolute limited
kitchen-models/100154_box/mobility.urdf joint_3 revolute limited
kitchen-models/100496_cart/mobility.urdf joint_0 continuous continuous
kitchen-models/100496_cart/mobility.urdf joint_1 continuous continuous
kitchen-models/100496_cart/mobility.urdf joint_2 continuous continuous
kitchen-models/100496_cart/mobility.urdf joint_3 continuous continuous
kitchen-models/101940_oven/mobility.urdf joint_0 revolute limited
kitchen-models/101940_oven/mobility.urdf joint_1 continuous continuous
kitchen-models/101940_oven/mobility.urdf joint_2 continuous continuous
kitchen-models/101940_oven/mobility.urdf joint_3 continuous continuous
kitchen-models/101940_oven/mobility.urdf joint_4 continuous continuous
kitchen-models/103104_stapler/mobility.urdf joint_0 revolute continuous
kitchen-models/103104_stapler/mobility.urdf joint_1 revolute continuous
kitchen-models/11361_trashcan/mobility.urdf joint_0 revolute limited
kitchen-models/11361_trashcan/mobility.urdf joint_2 continuous continuous
kitchen-models/11361_trashcan/mobility.urdf joint_3 continuous continuous
kitchen-models/12036_refrigerator/mobility.urdf joint_0 revolute limited
kitchen-models/12036_refrigerator/mobility.urdf joint_1 revolute limited
kitchen-models/12428_dishwasher/mobility.urdf joint_4 revolute limited
kitchen-models/149_faucet/mobility.urdf joint_0 revolute limited
kitchen-models/149_faucet/mobility.urdf joint_1 revolute limited
kitchen-models/149_faucet/mobility.urdf joint_2 continuous limited
kitchen-models/45213_storagefurniture/mobility.urdf joint_0 revolute limited
kitchen-models/7167_microwave/mobility.urdf joint_0 revolute limited
kitchen-models/7167_microwave/mobility.urdf joint_1 continuous continuous
kitchen-models/7167_microwave/mobility.urdf joint_2 continuous continuous
urdformer/label13/output/label13.urdf doorL2_to_base_link revolute limited
urdformer/label13/output/label13.urdf doorR3_to_base_link revolute limited
";

#[test]
fn snap_then_check_gives_no_new_error_on_any_shared_asset() {
    use articheck::diagnostic::Severity;
    use articheck::pipeline::{CheckOptions, check_file};
    let Some(files) = shared_urdfs() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let options = CheckOptions {
        sweep: Some(Default::default()),
        ..Default::default()
    };
    for f in &files {
        let asset = load(f);
        let t0 = std::time::Instant::now();
        let (text, edits, _) = snap::snap_asset(&asset, &SnapOptions::default()).unwrap();
        let ms = t0.elapsed().as_secs_f64() * 1e3;
        let t1 = std::time::Instant::now();
        let v = verified(&asset);
        let verified_ms = t1.elapsed().as_secs_f64() * 1e3;
        eprintln!(
            "snap {}: {} joint(s) proposed in {ms:.1} ms, {} kept after the sweeps ({verified_ms:.0} ms)",
            f.display(),
            edits.len(),
            v.edits.len()
        );
        // Every proposal keeps the meshes in place, kept or not.
        assert_same_poses(&asset, &reparse(f, &text), &f.display().to_string());
        let (text, edits) = (v.text, v.edits);
        if edits.is_empty() {
            assert_eq!(text, asset.source.text);
            continue;
        }
        assert_same_poses(&asset, &reparse(f, &text), &f.display().to_string());
        // Written next to the original so relative mesh paths still resolve.
        let out = f.with_file_name(format!(".snapped-{}.urdf", std::process::id()));
        std::fs::write(&out, &text).unwrap();
        let after = check_file(&out, &options);
        let _ = std::fs::remove_file(&out);
        let before = check_file(f, &options);
        // What is in error: a joint, a link pair, a file. A joint whose error changes kind
        // is not a new error. (The oven door grazes its body from its closed pose; its
        // snap, 3.4 cm onto the hinge line the rules found, made that contact pass through
        // and is dropped by the verification.)
        let errors = |r: &articheck::report::AssetReport| {
            r.diagnostics
                .iter()
                .filter(|d| d.severity == Severity::Error)
                .map(|d| format!("{:?}", d.subject))
                .collect::<std::collections::BTreeSet<_>>()
        };
        let codes = |r: &articheck::report::AssetReport| {
            let mut c: Vec<_> = r
                .diagnostics
                .iter()
                .filter(|d| d.severity == Severity::Error)
                .map(|d| d.code)
                .collect();
            c.sort();
            c
        };
        eprintln!(
            "  errors before {:?}, after {:?}",
            codes(&before),
            codes(&after)
        );
        let new: Vec<_> = errors(&after)
            .difference(&errors(&before))
            .cloned()
            .collect();
        assert!(
            new.is_empty(),
            "{}: new errors after snapping: {new:?}",
            f.display()
        );
        let _ = &dir;
    }
}

#[test]
fn limit_continuous_turns_the_double_pendulum_into_a_clean_revolute() {
    use articheck::sweep::{self, Status, limit_continuous};
    let Some(root) = common::shared_assets() else {
        return;
    };
    let urdf = root.join("example-robot-data/double_pendulum_continuous/example-robot-data/robots/double_pendulum_description/urdf/double_pendulum_continuous.urdf");
    let asset = load(&urdf);
    let report = sweep::sweep_asset(&asset, &Default::default()).unwrap();
    let edits = limit_continuous::plan(&report, None);
    assert!(!edits.is_empty());
    let text = limit_continuous::patch(&asset.source.text, &edits).unwrap();
    let after = reparse(&urdf, &text);
    for e in &edits {
        let j = after
            .robot
            .as_ref()
            .unwrap()
            .joints
            .iter()
            .find(|j| j.name == e.joint)
            .unwrap();
        assert_eq!(j.kind.name(), "revolute");
    }
    let recheck = sweep::sweep_asset(&after, &Default::default()).unwrap();
    for s in &recheck.sweeps {
        assert_ne!(s.status.upper, Status::LimitPastContact, "{}", s.joint);
        assert_ne!(s.status.lower, Status::LimitPastContact, "{}", s.joint);
    }
    // The role of the hint: the check of the original names the command that fixes it.
    let diags = sweep::rules::diagnostics(&asset, &report);
    assert!(diags.iter().filter(|d| d.code == "C001").all(|d| {
        d.hint
            .as_deref()
            .is_some_and(|h| h.contains("--limit-continuous"))
    }));
    let _ = GeometryRole::Visual;
}
