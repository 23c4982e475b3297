//! The generated broken fixtures (`articheck gen broken`): each yields the codes its
//! truth.json promises, never panics or hangs; every registered rule has a fixture;
//! the sandbox; batches; exit codes.

use articheck::checks::{self, Severity};
use articheck::model::asset::GeometrySource;
use articheck::model::{Asset, LoadOptions};
use articheck::rules;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::mpsc;
use std::time::Duration;

struct Fixture {
    name: String,
    urdf: PathBuf,
    expect: Vec<String>,
}

fn generate() -> (tempfile::TempDir, Vec<Fixture>) {
    let tmp = tempfile::tempdir().unwrap();
    let written = articheck::scenario::generate("broken", tmp.path(), 0).unwrap();
    let mut fixtures = Vec::new();
    for urdf in written {
        let dir = urdf.parent().unwrap();
        let truth: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("truth.json")).unwrap())
                .unwrap();
        fixtures.push(Fixture {
            name: dir.file_name().unwrap().to_string_lossy().into_owned(),
            urdf,
            expect: truth["expect_codes"]
                .as_array()
                .unwrap()
                .iter()
                .map(|c| c.as_str().unwrap().to_string())
                .collect(),
        });
    }
    (tmp, fixtures)
}

/// Loads and diagnoses on a worker thread: a panic fails the test with the fixture's
/// name, and a generous guard turns a hang into a failure instead of a stuck CI job
/// (no fixture comes near it; the guard is not a performance assertion).
fn diagnose(urdf: &Path, options: LoadOptions) -> Result<(Asset, Vec<checks::Diagnostic>), String> {
    let (tx, rx) = mpsc::channel();
    let p = urdf.to_path_buf();
    std::thread::spawn(move || {
        let r = std::panic::catch_unwind(|| {
            let a = Asset::load(&p, &options).expect("fixture readable");
            let d = checks::run_all(&a);
            (a, d)
        });
        let _ = tx.send(r);
    });
    match rx.recv_timeout(Duration::from_secs(300)) {
        Ok(Ok(v)) => Ok(v),
        Ok(Err(_)) => Err("panicked".into()),
        Err(_) => Err("did not finish (hang?)".into()),
    }
}

#[test]
fn every_fixture_yields_its_codes() {
    let (_tmp, fixtures) = generate();
    assert!(fixtures.len() > 45, "one fixture per rule at least");
    let mut failures = Vec::new();
    for f in &fixtures {
        match diagnose(&f.urdf, LoadOptions::default()) {
            Err(e) => failures.push(format!("{}: {e}", f.name)),
            Ok((_, d)) => {
                let got: BTreeSet<&str> = d.iter().map(|x| x.code).collect();
                for c in &f.expect {
                    if !got.contains(c.as_str()) {
                        failures.push(format!("{}: expected {c}, got {got:?}", f.name));
                    }
                }
                // The fixture's own code comes at the severity its rule documents.
                let own = f.name.split('_').next().unwrap();
                if let Some(rule) = rules::find_rule(own)
                    && let Some(x) = d.iter().find(|x| x.code == rule.code)
                    && x.severity != rule.severity
                {
                    failures.push(format!(
                        "{}: {own} at {:?}, documented {:?}",
                        f.name, x.severity, rule.severity
                    ));
                }
                if f.name == "valid" {
                    let bad: Vec<_> = d
                        .iter()
                        .filter(|x| x.severity >= Severity::Warning)
                        .map(|x| format!("{} {}", x.code, x.message))
                        .collect();
                    if !bad.is_empty() {
                        failures.push(format!("valid: {bad:?}"));
                    }
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn every_registered_rule_has_a_fixture_producing_it() {
    let (_tmp, fixtures) = generate();
    let mut produced = BTreeSet::new();
    for f in &fixtures {
        let (_, d) = diagnose(&f.urdf, LoadOptions::default()).unwrap();
        for x in d {
            if f.expect.iter().any(|c| c == x.code) {
                produced.insert(x.code);
            }
        }
    }
    let missing: Vec<&str> = checks::REGISTRY
        .iter()
        .map(|c| c.rule.code)
        .filter(|c| !produced.contains(c))
        .collect();
    assert!(
        missing.is_empty(),
        "rules without a broken fixture that produces them (add one in src/scenario/broken.rs): {missing:?}"
    );
}

#[test]
fn registry_codes_are_unique_and_documented() {
    let mut seen = BTreeSet::new();
    for r in rules::all_rules() {
        assert!(seen.insert(r.code), "duplicate code {}", r.code);
        assert!(
            !r.summary.is_empty() && !r.why.is_empty() && !r.fix.is_empty(),
            "{}",
            r.code
        );
        assert_eq!(rules::find_rule(r.code).unwrap().code, r.code);
        assert_eq!(rules::find_rule(r.name).unwrap().code, r.code);
    }
}

#[test]
fn hostile_inputs_get_clear_errors() {
    let (_tmp, fixtures) = generate();
    for (name, code) in [
        ("U001_truncated", "U001"),
        ("U001_deep_nesting", "U001"),
        ("U001_entity_bomb", "U001"),
        ("U002_binary", "U002"),
        ("U002_non_utf8", "U002"),
    ] {
        let f = fixtures
            .iter()
            .find(|f| f.name == name)
            .unwrap_or_else(|| panic!("no fixture {name}"));
        let (_, d) = diagnose(&f.urdf, LoadOptions::default()).unwrap();
        let x = d.iter().find(|x| x.code == code).unwrap();
        assert_eq!(x.severity, Severity::Error, "{name}");
        assert!(!x.message.is_empty());
    }
}

fn escape_fixture(fixtures: &[Fixture]) -> &Fixture {
    fixtures
        .iter()
        .find(|f| f.name.starts_with("M008"))
        .expect("an M008 fixture")
}

#[test]
fn escaping_mesh_path_is_a_warning_and_refused_in_the_sandbox() {
    let (_tmp, fixtures) = generate();
    let f = escape_fixture(&fixtures);
    let (_, d) = diagnose(&f.urdf, LoadOptions::default()).unwrap();
    let x = d.iter().find(|x| x.code == "M008").unwrap();
    assert_eq!(x.severity, Severity::Warning);

    let (a, d) = diagnose(
        &f.urdf,
        LoadOptions {
            sandbox: true,
            ..Default::default()
        },
    )
    .unwrap();
    let x = d.iter().find(|x| x.code == "M008").unwrap();
    assert_eq!(x.severity, Severity::Error);
    let mut escaping = 0;
    for g in &a.geometry {
        if let GeometrySource::Mesh {
            escapes, loaded, ..
        } = &g.source
            && *escapes
        {
            escaping += 1;
            assert!(loaded.is_none(), "sandbox must not read {loaded:?}");
            assert!(g.mesh.is_none());
        }
    }
    assert_eq!(escaping, 1);
}

// ---------------------------------------------------------------- the CLI

fn bin() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_articheck"));
    c.env("NO_COLOR", "1").env_remove("ROS_PACKAGE_PATH");
    c
}

fn find<'a>(fixtures: &'a [Fixture], name: &str) -> &'a Fixture {
    fixtures.iter().find(|f| f.name == name).unwrap()
}

#[test]
fn batch_with_a_broken_asset_reports_all_others() {
    let (tmp, fixtures) = generate();
    let valid = find(&fixtures, "valid");
    let binary = find(&fixtures, "U002_binary");
    let truncated = find(&fixtures, "U001_truncated");
    let out = bin()
        .args(["check", "--no-sweep", "--format", "json"])
        .arg(&valid.urdf)
        .arg(&binary.urdf)
        .arg(&truncated.urdf)
        .arg(&valid.urdf)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let assets = v["assets"].as_array().unwrap();
    // The repeated path is checked once: a batch lists each asset once.
    assert_eq!(assets.len(), 3);
    let status: Vec<&str> = assets
        .iter()
        .map(|a| a["status"].as_str().unwrap())
        .collect();
    assert_eq!(status, ["pass", "fail", "fail"]);
    assert_eq!(v["summary"]["assets"], 3);
    assert_eq!(v["summary"]["pass"], 1);

    // The whole broken/ directory in one run: every fixture reported once.
    let out = bin()
        .args(["check", "--no-sweep", "--format", "json"])
        .arg(tmp.path())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["assets"].as_array().unwrap().len(), fixtures.len());
    for a in v["assets"].as_array().unwrap() {
        let path = a["asset"].as_str().unwrap();
        let f = fixtures
            .iter()
            .find(|f| f.urdf == Path::new(path))
            .unwrap_or_else(|| panic!("unknown asset {path}"));
        let codes: BTreeSet<&str> = a["diagnostics"]
            .as_array()
            .unwrap()
            .iter()
            .map(|d| d["code"].as_str().unwrap())
            .collect();
        for c in &f.expect {
            assert!(
                codes.contains(c.as_str()),
                "{}: {c} missing in CLI run",
                f.name
            );
        }
    }
}

#[test]
fn exit_codes() {
    let (tmp, fixtures) = generate();
    let valid = find(&fixtures, "valid");
    let run = |args: &[&std::ffi::OsStr]| bin().args(args).output().unwrap().status.code();
    let os = |s: &str| std::ffi::OsString::from(s);
    let p = |f: &Fixture| f.urdf.clone().into_os_string();

    // pass
    assert_eq!(run(&[&os("check"), &os("--no-sweep"), &p(valid)]), Some(0));
    // fail: an error diagnostic
    let err = find(&fixtures, "U002_binary");
    assert_eq!(run(&[&os("check"), &os("--no-sweep"), &p(err)]), Some(1));
    // a warning-only asset passes, and fails under --deny warnings
    let warn = fixtures
        .iter()
        .find(|f| f.name == "J005_missing_effort_velocity")
        .or_else(|| fixtures.iter().find(|f| f.name.starts_with("J005")))
        .unwrap();
    let (_, d) = diagnose(&warn.urdf, LoadOptions::default()).unwrap();
    assert!(d.iter().all(|x| x.severity <= Severity::Warning), "{d:#?}");
    assert_eq!(run(&[&os("check"), &os("--no-sweep"), &p(warn)]), Some(0));
    assert_eq!(
        run(&[
            &os("check"),
            &os("--no-sweep"),
            &os("--deny"),
            &os("warnings"),
            &p(warn)
        ]),
        Some(1)
    );
    // valid has no warnings: --deny warnings still passes
    assert_eq!(
        run(&[
            &os("check"),
            &os("--no-sweep"),
            &os("--deny"),
            &os("warnings"),
            &p(valid)
        ]),
        Some(0)
    );
    // tool could not run: missing path, bad arguments, no urdf in a directory
    let missing = tmp.path().join("nope.urdf").into_os_string();
    assert_eq!(run(&[&os("check"), &os("--no-sweep"), &missing]), Some(2));
    assert_eq!(
        run(&[&os("check"), &os("--no-such-flag"), &p(valid)]),
        Some(2)
    );
    assert_eq!(run(&[&os("check")]), Some(2));
    assert_eq!(
        run(&[&os("check"), &os("--format"), &os("yaml"), &p(valid)]),
        Some(2)
    );
    let empty = tempfile::tempdir().unwrap();
    assert_eq!(
        run(&[&os("check"), &os("--no-sweep"), empty.path().as_os_str()]),
        Some(2)
    );
    // a missing path among good ones is still "could not run"
    assert_eq!(
        run(&[&os("check"), &os("--no-sweep"), &p(valid), &missing]),
        Some(2)
    );
}

#[test]
fn sandbox_flag_on_the_cli() {
    let (_tmp, fixtures) = generate();
    let f = escape_fixture(&fixtures);
    let json = |sandbox: bool| {
        let mut c = bin();
        c.args(["check", "--no-sweep", "--format", "json"]);
        if sandbox {
            c.arg("--sandbox");
        }
        let out = c.arg(&f.urdf).output().unwrap();
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let d = v["assets"][0]["diagnostics"]
            .as_array()
            .unwrap()
            .iter()
            .find(|d| d["code"] == "M008")
            .cloned()
            .unwrap();
        (
            out.status.code(),
            d["severity"].as_str().unwrap().to_string(),
        )
    };
    assert_eq!(json(false).1, "warning");
    assert_eq!(json(true), (Some(1), "error".to_string()));
}

const TRI_OBJ: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

fn one_mesh_urdf(filename: &str) -> String {
    format!(
        "<?xml version=\"1.0\"?>\n<robot name=\"r\"><link name=\"a\"><visual><geometry><mesh filename=\"{filename}\"/></geometry></visual></link></robot>\n"
    )
}

/// `pkg/urdf/m.urdf` + `pkg/meshes/a.obj`, and `secret/x.obj` beside `pkg`.
fn ros_layout(urdf_mesh: &str) -> tempfile::TempDir {
    let tmp = tempfile::tempdir().unwrap();
    let pkg = tmp.path().join("pkg");
    std::fs::create_dir_all(pkg.join("urdf")).unwrap();
    std::fs::create_dir_all(pkg.join("meshes")).unwrap();
    std::fs::create_dir_all(tmp.path().join("secret")).unwrap();
    std::fs::write(pkg.join("meshes/a.obj"), TRI_OBJ).unwrap();
    std::fs::write(tmp.path().join("secret/x.obj"), TRI_OBJ).unwrap();
    std::fs::write(pkg.join("urdf/m.urdf"), one_mesh_urdf(urdf_mesh)).unwrap();
    tmp
}

fn cli_codes(cwd: &Path, args: &[&str]) -> (Option<i32>, Vec<(String, String)>) {
    let out = bin()
        .current_dir(cwd)
        .args(["check", "--no-sweep", "--format", "json"])
        .args(args)
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let d = v["assets"][0]["diagnostics"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| {
            (
                d["code"].as_str().unwrap().to_string(),
                d["severity"].as_str().unwrap().to_string(),
            )
        })
        .collect();
    (out.status.code(), d)
}

#[test]
fn escape_check_works_with_relative_urdf_paths() {
    // `articheck check m.urdf` from the URDF's own folder: the asset folder is still
    // its parent, so ../../secret escapes (it used to be "inside" an empty root).
    let tmp = ros_layout("../../secret/x.obj");
    let urdf_dir = tmp.path().join("pkg/urdf");
    let (_, d) = cli_codes(&urdf_dir, &["m.urdf"]);
    assert!(d.contains(&("M008".into(), "warning".into())), "{d:?}");
    let (code, d) = cli_codes(&urdf_dir, &["--sandbox", "m.urdf"]);
    assert!(d.contains(&("M008".into(), "error".into())), "{d:?}");
    assert_eq!(code, Some(1));

    // The ROS layout run from the package folder: ../meshes stays inside.
    let tmp = ros_layout("../meshes/a.obj");
    let (code, d) = cli_codes(&tmp.path().join("pkg"), &["--sandbox", "urdf/m.urdf"]);
    assert!(d.iter().all(|(c, _)| c != "M008"), "{d:?}");
    assert_eq!(code, Some(0), "{d:?}");
}

#[test]
fn sandbox_refuses_packages_found_above_the_asset() {
    // package://secret is found by the upward search, outside the asset folder.
    let tmp = ros_layout("package://secret/x.obj");
    let urdf = tmp.path().join("pkg/urdf/m.urdf");
    let a = Asset::load(
        &urdf,
        &LoadOptions {
            sandbox: true,
            ..Default::default()
        },
    )
    .unwrap();
    let GeometrySource::Mesh {
        escapes, loaded, ..
    } = &a.geometry[0].source
    else {
        panic!()
    };
    assert!(*escapes && loaded.is_none(), "{loaded:?}");
    let d = checks::run_all(&a);
    assert!(
        d.iter()
            .any(|x| x.code == "M008" && x.severity == Severity::Error)
    );

    // Named explicitly with --package, the same folder is trusted.
    let secret = tmp.path().join("secret");
    let (code, d) = cli_codes(
        tmp.path(),
        &[
            "--sandbox",
            "--package",
            &format!("secret={}", secret.display()),
            urdf.to_str().unwrap(),
        ],
    );
    assert!(d.iter().all(|(c, _)| c != "M008"), "{d:?}");
    assert_eq!(code, Some(0), "{d:?}");
}
