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
    let out: PathBuf = urdf.with_file_name("calibrated.urdf");
    let run = articheck()
        .args(["calibrate"])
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

#[test]
fn calibrated_shared_asset_passes_the_sweep() {
    let Some(root) = common::shared_assets() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    copy_dir(&root.join("urdformer/label13"), &dir.path().join("label13"));
    let (before, after) = calibrate_and_recheck(&dir.path().join("label13/output/label13.urdf"));
    assert_ne!(
        before, after,
        "label13's drawer limit passes through its cabinet"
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

/// `--graze` classes depths, which only `--depth` measures: without it the flag would change
/// nothing, so both commands refuse it and say what to add.
#[test]
fn graze_without_depth_is_a_usage_error_that_says_what_to_add() {
    let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/door_small/door_small.urdf");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.urdf");
    let run = |command: &str, extra: &[&str]| {
        let mut c = articheck();
        c.arg(command).arg(&urdf);
        if command == "calibrate" {
            c.arg("-o").arg(&out);
        } else {
            c.args(["--format", "json"]);
        }
        c.args(extra).output().unwrap()
    };
    for command in ["check", "calibrate"] {
        let alone = run(command, &["--graze", "0.01"]);
        let err = String::from_utf8_lossy(&alone.stderr);
        assert_eq!(alone.status.code(), Some(2), "{command}: {err}");
        assert!(err.contains("hint: add --depth"), "{command}: {err}");
        assert_ne!(
            run(command, &["--graze", "0.01", "--depth"]).status.code(),
            Some(2),
            "{command} with --depth"
        );
    }
}
