//! `articheck calibrate`: only limit values change, byte for byte, and the
//! calibrated asset no longer lets any part pass through geometry.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

fn articheck() -> Command {
    Command::new(env!("CARGO_BIN_EXE_articheck"))
}

/// The text with every `lower="..."`/`upper="..."` value blanked, for comparing
/// everything but the limit values.
fn without_limit_values(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(i) = rest
        .find(" lower=\"")
        .or_else(|| rest.find(" upper=\""))
        .map(|i| {
            let j = rest.find(" upper=\"").unwrap_or(usize::MAX);
            i.min(j)
        })
    {
        let start = i + " lower=\"".len();
        out.push_str(&rest[..start]);
        let end = start + rest[start..].find('"').unwrap();
        rest = &rest[end..];
    }
    out.push_str(rest);
    out
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap().flatten() {
        let p = e.path();
        if p.is_dir() {
            copy_dir(&p, &to.join(e.file_name()));
        } else {
            std::fs::copy(&p, to.join(e.file_name())).unwrap();
        }
    }
}

fn calibrate_and_recheck(urdf: &Path) -> (String, String) {
    calibrate_and_recheck_with(urdf, &[])
}

/// The same, calibrating with `flags`.
fn calibrate_and_recheck_with(urdf: &Path, flags: &[&str]) -> (String, String) {
    let out: PathBuf = urdf.with_file_name("calibrated.urdf");
    let run = articheck()
        .args(["calibrate"])
        .args(flags)
        .arg(urdf)
        .arg("-o")
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let (before, after) = (
        std::fs::read_to_string(urdf).unwrap(),
        std::fs::read_to_string(&out).unwrap(),
    );
    assert_eq!(
        without_limit_values(&before),
        without_limit_values(&after),
        "only limit values may change"
    );
    let check = articheck()
        .args(["check", "--format", "json"])
        .arg(&out)
        .output()
        .unwrap();
    let report: serde_json::Value = serde_json::from_slice(&check.stdout).unwrap();
    let codes: Vec<&str> = report["assets"][0]["diagnostics"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| d["code"].as_str().unwrap())
        .collect();
    assert!(
        !codes.contains(&"C001"),
        "{} still has limit-past-contact after calibration: {}",
        urdf.display(),
        String::from_utf8_lossy(&check.stdout)
    );
    (before, after)
}

#[test]
fn calibrated_scenarios_change_only_limit_values_and_pass_the_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let urdfs = articheck::scenario::generate("defaults", dir.path(), 0).unwrap();
    let mut changed = 0;
    for u in urdfs {
        let (before, after) = calibrate_and_recheck(&u);
        changed += usize::from(before != after);
    }
    assert!(changed >= 8, "calibration changed only {changed} scenarios");
}

#[test]
fn calibrate_never_overwrites_the_input_unless_asked() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = articheck::scenario::generate("cabinet_door", dir.path(), 0)
        .unwrap()
        .remove(0);
    let before = std::fs::read(&urdf).unwrap();
    let same = articheck()
        .arg("calibrate")
        .arg(&urdf)
        .arg("-o")
        .arg(&urdf)
        .output()
        .unwrap();
    assert_eq!(same.status.code(), Some(2));
    assert_eq!(std::fs::read(&urdf).unwrap(), before);
    let inplace = articheck()
        .arg("calibrate")
        .arg(&urdf)
        .arg("--in-place")
        .output()
        .unwrap();
    assert!(inplace.status.success());
    assert_ne!(std::fs::read(&urdf).unwrap(), before);
}

/// label13's right door grazes its cabinet from 63°, never deeper than the graze depth,
/// and opens cleanly to its 90° limit in the contact sheet: calibrate keeps that limit.
/// With `--graze 0` every contact counts, and the limit stops before the graze.
#[test]
fn calibrated_shared_asset_keeps_a_graze_and_passes_the_sweep() {
    let Some(root) = common::shared_assets() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    copy_dir(&root.join("urdformer/label13"), &dir.path().join("label13"));
    let urdf = dir.path().join("label13/output/label13.urdf");
    let (before, after) = calibrate_and_recheck(&urdf);
    assert_eq!(
        before, after,
        "label13's only contact before a limit is a graze"
    );
    let (before, after) = calibrate_and_recheck_with(&urdf, &["--graze", "0"]);
    assert_ne!(
        before, after,
        "with --graze 0 the grazing door's limit is cut"
    );
}

/// Lengths that cannot be a tolerance or a step are refused up front, naming the
/// flag, with the usage exit code, by both commands that sweep.
#[test]
fn non_positive_lengths_are_usage_errors() {
    let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/door_small/door_small.urdf");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.urdf");
    for (flag, value) in [("--step", "0"), ("--tolerance", "-1"), ("--step", "inf")] {
        let arg = format!("{flag}={value}");
        let check = articheck()
            .args(["check", "--format", "json", &arg])
            .arg(&urdf)
            .output()
            .unwrap();
        let calibrate = articheck()
            .arg("calibrate")
            .arg(&urdf)
            .arg("-o")
            .arg(&out)
            .arg(&arg)
            .output()
            .unwrap();
        for o in [check, calibrate] {
            assert_eq!(o.status.code(), Some(2), "{arg}");
            let err = String::from_utf8_lossy(&o.stderr);
            assert!(
                err.contains(flag) && err.contains("positive length"),
                "{arg}: {err}"
            );
        }
    }
    assert!(!out.exists(), "nothing is written for a refused command");
}

/// `--graze` classes contacts with or without `--depth`: door_small's door swings
/// through its wall (C001), which a graze depth larger than the door makes a graze
/// (C009, a warning); calibrate then keeps the limit. A negative one is refused.
#[test]
fn graze_classes_contacts_with_or_without_depth() {
    let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/door_small/door_small.urdf");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.urdf");
    let check = |extra: &[&str]| {
        let run = articheck()
            .args(["check", "--format", "json"])
            .args(extra)
            .arg(&urdf)
            .output()
            .unwrap();
        let report: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
        let sweep = &report["assets"][0]["sweeps"][0];
        (run.status.code(), sweep["contact_class"]["upper"].clone())
    };
    for depth in [&[][..], &["--depth"][..]] {
        assert_eq!(
            check(depth),
            (Some(1), "passes-through".into()),
            "{depth:?}"
        );
        let wide = [depth, &["--graze", "10"][..]].concat();
        assert_eq!(check(&wide), (Some(0), "graze".into()), "{depth:?}");
    }
    let kept = articheck()
        .args(["calibrate", "--graze", "10"])
        .arg(&urdf)
        .arg("-o")
        .arg(&out)
        .output()
        .unwrap();
    assert!(kept.status.success());
    assert_eq!(
        std::fs::read_to_string(&out).unwrap(),
        std::fs::read_to_string(&urdf).unwrap(),
        "a graze keeps its limit"
    );
    for command in ["check", "calibrate"] {
        let mut c = articheck();
        c.args([command, "--graze=-1"]).arg(&urdf);
        if command == "calibrate" {
            c.arg("-o").arg(dir.path().join("refused.urdf"));
        }
        let refused = c.output().unwrap();
        let err = String::from_utf8_lossy(&refused.stderr);
        assert_eq!(refused.status.code(), Some(2), "{command}: {err}");
        assert!(
            err.contains("--graze must be a length >= 0"),
            "{command}: {err}"
        );
    }
}

/// The text report's sweep table says each class under the joint's row: without `--depth`
/// the class alone, with it the depth up to the limit too.
#[test]
fn the_text_report_names_the_class_under_the_joint() {
    let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/door_small/door_small.urdf");
    let text = |extra: &[&str]| {
        let run = articheck()
            .arg("check")
            .args(extra)
            .arg(&urdf)
            .output()
            .unwrap();
        String::from_utf8_lossy(&run.stdout).into_owned()
    };
    let plain = text(&[]);
    assert!(
        plain.contains("contact before limit: upper passes-through, lower none"),
        "{plain}"
    );
    let wide = text(&["--graze", "10"]);
    assert!(
        wide.contains("contact before limit: upper graze, lower none"),
        "{wide}"
    );
    let deep = text(&["--depth"]);
    assert!(deep.contains("depth up to limit: upper "), "{deep}");
    assert!(!deep.contains("contact before limit"), "{deep}");
}

/// Two box links without `<inertial>`: a wall (its collision box turned a quarter turn
/// about z) and a door hinged at the origin whose upper limit, 1.5 rad, swings it
/// through the wall (first contact near 0.34 rad).
const BOXES: &str = r#"<?xml version="1.0"?>
<!-- no inertials anywhere; keep me -->
<robot name="boxes">
  <link name="wall">
    <collision><origin xyz="0.3 0.21 0.4" rpy="0 0 1.5707963267948966"/><geometry><box size="0.02 0.6 0.8"/></geometry></collision>
  </link>
  <link name="door">
    <collision><origin xyz="0.3 -0.012 0.4"/><geometry><box size="0.6 0.02 0.8"/></geometry></collision>
  </link>
  <joint name="hinge" type="revolute">
    <parent link="wall"/><child link="door"/>
    <axis xyz="0 0 1"/><limit lower="0" upper="1.5" effort="10" velocity="1"/>
  </joint>
</robot>
"#;

/// A solid box's closed form: mass, centre, and the inertia about it (axis-aligned
/// sides `size` in the link frame).
fn box_inertial(density: f64, centre: [f64; 3], size: [f64; 3]) -> (f64, [f64; 3], [[f64; 3]; 3]) {
    let m = density * size[0] * size[1] * size[2];
    let [a, b, c] = size.map(|s| s * s);
    let d = [m / 12.0 * (b + c), m / 12.0 * (a + c), m / 12.0 * (a + b)];
    let mut i = [[0.0; 3]; 3];
    for k in 0..3 {
        i[k][k] = d[k];
    }
    (m, centre, i)
}

/// The `<inertial>` of link `link` in `text`: mass, origin xyz, tensor.
fn written_inertial(text: &str, link: &str) -> (f64, [f64; 3], [[f64; 3]; 3]) {
    let start = text.find(&format!("<link name=\"{link}\">")).unwrap();
    let el = &text[start..start + text[start..].find("</inertial>").unwrap()];
    let attr = |name: &str| -> f64 {
        let key = format!(" {name}=\"");
        let i = el.find(&key).unwrap_or_else(|| panic!("{link}: no {name}")) + key.len();
        el[i..i + el[i..].find('"').unwrap()].parse().unwrap()
    };
    let xyz = {
        let i = el.find("xyz=\"").unwrap() + 5;
        let v: Vec<f64> = el[i..i + el[i..].find('"').unwrap()]
            .split_whitespace()
            .map(|x| x.parse().unwrap())
            .collect();
        [v[0], v[1], v[2]]
    };
    let (xx, xy, xz, yy, yz, zz) = (
        attr("ixx"),
        attr("ixy"),
        attr("ixz"),
        attr("iyy"),
        attr("iyz"),
        attr("izz"),
    );
    (
        attr("value"),
        xyz,
        [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]],
    )
}

fn codes(urdf: &Path) -> Vec<String> {
    let check = articheck()
        .args(["check", "--format", "json", "--no-sweep"])
        .arg(urdf)
        .output()
        .unwrap();
    let report: serde_json::Value = serde_json::from_slice(&check.stdout).unwrap();
    report["assets"][0]["diagnostics"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| d["code"].as_str().unwrap().to_string())
        .collect()
}

/// `calibrate --inertia [--no-limits] --density 700` through the binary: the written
/// inertials are the closed-form boxes' within 1e-9 (relative to the largest entry),
/// the input is untouched, the re-check has no missing-inertial finding; with
/// `--no-limits` nothing but the inertials changed, without it the limit that
/// passes through the wall was narrowed too and nothing else changed.
#[test]
fn calibrate_inertia_writes_the_closed_form_boxes_and_no_limits_keeps_the_limits() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = dir.path().join("boxes.urdf");
    std::fs::write(&urdf, BOXES).unwrap();
    assert!(
        codes(&urdf).iter().any(|c| c == "I001"),
        "the door has no mass"
    );
    let density = 700.0;
    let truth = [
        (
            "wall",
            box_inertial(density, [0.3, 0.21, 0.4], [0.6, 0.02, 0.8]),
        ),
        (
            "door",
            box_inertial(density, [0.3, -0.012, 0.4], [0.6, 0.02, 0.8]),
        ),
    ];
    for only in [true, false] {
        let out = dir.path().join(format!("out_{only}.urdf"));
        let mut cmd = articheck();
        cmd.args(["calibrate", "--inertia", "--density", "700"])
            .arg(&urdf)
            .arg("-o")
            .arg(&out);
        if only {
            cmd.arg("--no-limits");
        }
        let run = cmd.output().unwrap();
        assert!(
            run.status.success(),
            "{}",
            String::from_utf8_lossy(&run.stderr)
        );
        assert_eq!(std::fs::read_to_string(&urdf).unwrap(), BOXES, "input kept");
        let text = std::fs::read_to_string(&out).unwrap();
        for (link, (m, c, i)) in &truth {
            let (wm, wc, wi) = written_inertial(&text, link);
            let scale = i.iter().flatten().fold(0.0f64, |a, x| a.max(x.abs()));
            assert!((wm - m).abs() <= 1e-9 * m, "{link}: mass {wm} vs {m}");
            for k in 0..3 {
                assert!(
                    (wc[k] - c[k]).abs() <= 1e-9 * 0.5,
                    "{link}: com {wc:?} vs {c:?}"
                );
                for l in 0..3 {
                    assert!(
                        (wi[k][l] - i[k][l]).abs() <= 1e-9 * scale,
                        "{link}: inertia {wi:?} vs {i:?}"
                    );
                }
            }
        }
        let rest = common::without_elements(text.clone(), "<inertial>", "</inertial>");
        if only {
            assert_eq!(rest, BOXES, "--no-limits: only the inertials may change");
        } else {
            assert_ne!(
                rest, BOXES,
                "the hinge's upper limit passes through the wall"
            );
            assert_eq!(
                without_limit_values(&rest),
                without_limit_values(BOXES),
                "only limit values and inertials may change"
            );
        }
        let after = codes(&out);
        assert!(
            !after.iter().any(|c| c.starts_with("I00")),
            "inertial findings after calibrate --inertia: {after:?}"
        );
    }
}

/// `--no-limits` without `--inertia` would write nothing, and with a sweep flag one of
/// the two would be ignored: both are usage errors, and nothing is written.
#[test]
fn no_limits_needs_inertia_and_no_sweep_flags() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = dir.path().join("boxes.urdf");
    std::fs::write(&urdf, BOXES).unwrap();
    let out = dir.path().join("out.urdf");
    for extra in [
        &["--no-limits"][..],
        &["--inertia", "--no-limits", "--margin", "0.1"],
        &["--inertia", "--no-limits", "--snap"],
    ] {
        let run = articheck()
            .arg("calibrate")
            .arg(&urdf)
            .arg("-o")
            .arg(&out)
            .args(extra)
            .output()
            .unwrap();
        assert_eq!(run.status.code(), Some(2), "{extra:?}");
    }
    assert!(!out.exists());
}
