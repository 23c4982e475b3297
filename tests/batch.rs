//! Batch mode: parallel results equal single checks, shards partition the set,
//! merge equals the unsharded run, faults are contained, resume skips, and the
//! JUnit and SARIF outputs validate against their schemas.

mod common;

use articheck::batch::isolate::{self, Checker};
use articheck::batch::listing;
use articheck::batch::record::Record;
use articheck::batch::runner::{self, BatchOptions, Item};
use articheck::batch::shard::Shard;
use articheck::pipeline::{self, CheckOptions};
use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Arc;
use std::time::Duration;

fn bin() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_articheck"));
    c.env_remove("NO_COLOR");
    c
}

/// Drops wall-clock fields so runs compare equal.
fn untimed(v: &Value) -> Value {
    match v {
        Value::Object(m) => Value::Object(
            m.iter()
                .filter(|(k, _)| !matches!(k.as_str(), "timing_ms" | "time_ms"))
                .map(|(k, v)| (k.clone(), untimed(v)))
                .collect(),
        ),
        Value::Array(a) => Value::Array(a.iter().map(untimed).collect()),
        other => other.clone(),
    }
}

fn run_batch(items: &[Item], options: &BatchOptions, checker: &Checker) -> Vec<Record> {
    let mut out: Vec<Option<Record>> = vec![None; items.len()];
    runner::run(items, options, checker, &|_, _| String::new(), |o| {
        out[o.index] = Some(o.record);
    });
    out.into_iter()
        .map(|r| r.expect("every asset reported"))
        .collect()
}

fn same_as_alone(items: &[Item], check: CheckOptions) {
    let mut options = BatchOptions::new(check.clone());
    options.jobs = 2;
    let batch = run_batch(items, &options, &isolate::default_checker());
    let config = articheck::batch::hash::config_fingerprint(&check);
    for (item, got) in items.iter().zip(&batch) {
        let alone = pipeline::check_file(&item.path, &check);
        let h = articheck::batch::hash::content_hash(&item.path, &check.load);
        let want = Record::from_report(alone, h.as_deref(), &config);
        assert_eq!(
            untimed(got.json()),
            untimed(want.json()),
            "{} differs between batch and single check",
            item.path.display()
        );
    }
}

#[test]
fn batch_results_equal_single_checks() {
    let dir = tempfile::tempdir().unwrap();
    articheck::scenario::generate("defaults", &dir.path().join("defaults"), 0).unwrap();
    let swept = listing::collect(&[dir.path().join("defaults")]).unwrap();
    assert!(swept.len() >= 3);
    same_as_alone(
        &swept,
        CheckOptions {
            sweep: Some(Default::default()),
            ..Default::default()
        },
    );
    common::small_cabinets(&dir.path().join("gen"), 200);
    let mut paths = vec![dir.path().join("gen")];
    paths.extend(common::shared_assets());
    let static_items = listing::collect(&paths).unwrap();
    assert!(static_items.len() >= 200);
    same_as_alone(&static_items, CheckOptions::default());
}

#[test]
fn shards_partition_the_set() {
    let dir = tempfile::tempdir().unwrap();
    common::small_cabinets(dir.path(), 300);
    let items = listing::collect(&[dir.path().to_path_buf()]).unwrap();
    let all: BTreeSet<&str> = items.iter().map(|i| i.key.as_str()).collect();
    for n in 1..=5u64 {
        let mut union = BTreeSet::new();
        let mut total = 0;
        for k in 0..n {
            let shard = Shard { index: k, count: n };
            let part: Vec<&str> = items
                .iter()
                .filter(|i| shard.contains(&i.key))
                .map(|i| i.key.as_str())
                .collect();
            if n > 1 {
                assert!(!part.is_empty() && part.len() < items.len());
            }
            total += part.len();
            union.extend(part);
        }
        assert_eq!(union, all, "N = {n}: union is the whole set");
        assert_eq!(total, items.len(), "N = {n}: no overlap");
    }
    // Stable under reordering and subsetting of the listing.
    let mut reversed = items.clone();
    reversed.reverse();
    let shard = Shard { index: 1, count: 3 };
    let pick = |v: &[Item]| -> BTreeSet<String> {
        v.iter()
            .filter(|i| shard.contains(&i.key))
            .map(|i| i.key.clone())
            .collect()
    };
    assert_eq!(pick(&items), pick(&reversed));
    // Keys do not depend on where the directory is.
    let moved = listing::collect(&[dir.path().join(".")]).unwrap();
    assert_eq!(
        items.iter().map(|i| &i.key).collect::<Vec<_>>(),
        moved.iter().map(|i| &i.key).collect::<Vec<_>>()
    );
}

fn assets_of(json_text: &str) -> Vec<Value> {
    let doc: Value = serde_json::from_str(json_text).expect("valid JSON report");
    assert_eq!(doc["schema"], "articheck.report/1");
    doc["assets"]
        .as_array()
        .unwrap()
        .iter()
        .map(untimed)
        .collect()
}

#[test]
fn merge_of_shards_equals_unsharded_run() {
    let dir = tempfile::tempdir().unwrap();
    let assets = dir.path().join("assets");
    common::small_cabinets(&assets, 60);
    articheck::scenario::generate("broken", &assets, 0).unwrap();
    let whole = bin()
        .args([
            "check",
            "--no-sweep",
            "--format",
            "json",
            "--quiet",
            "-j",
            "2",
        ])
        .arg(&assets)
        .output()
        .unwrap();
    assert_eq!(whole.status.code(), Some(1), "the broken assets fail");
    let whole = assets_of(&String::from_utf8(whole.stdout).unwrap());
    let n = 3;
    let mut shard_files = Vec::new();
    let mut counts = 0;
    for k in 0..n {
        let jsonl = dir.path().join(format!("shard-{k}.jsonl"));
        let out = bin()
            .args(["check", "--no-sweep", "--format", "json", "--quiet"])
            .arg("--shard")
            .arg(format!("{k}/{n}"))
            .arg("--jsonl")
            .arg(&jsonl)
            .arg(&assets)
            .output()
            .unwrap();
        assert!(out.status.code().is_some_and(|c| c <= 1));
        let lines = std::fs::read_to_string(&jsonl).unwrap().lines().count();
        assert_eq!(
            lines,
            assets_of(&String::from_utf8(out.stdout).unwrap()).len()
        );
        counts += lines;
        shard_files.push(jsonl);
    }
    assert_eq!(counts, whole.len(), "shards cover the set once");
    // Twice the same shard: deduplicated.
    shard_files.push(shard_files[0].clone());
    let merged = bin()
        .args(["merge", "--format", "json"])
        .args(&shard_files)
        .output()
        .unwrap();
    assert_eq!(merged.status.code(), Some(1));
    let merged = assets_of(&String::from_utf8(merged.stdout).unwrap());
    assert_eq!(merged, whole);
}

#[test]
fn panics_and_hangs_are_contained() {
    let dir = tempfile::tempdir().unwrap();
    common::small_cabinets(dir.path(), 24);
    let items = listing::collect(&[dir.path().to_path_buf()]).unwrap();
    let checker: Checker = Arc::new(|p: &Path, o: &CheckOptions| {
        isolate::inject("panic:cab_0003,hang:cab_0007", p);
        pipeline::check_file(p, o)
    });
    let mut options = BatchOptions::new(CheckOptions::default());
    options.jobs = 2;
    options.timeout = Some(Duration::from_secs(2));
    let records = run_batch(&items, &options, &checker);
    let by_name: BTreeMap<String, &Record> = records
        .iter()
        .map(|r| {
            let name = Path::new(&r.view.asset)
                .file_stem()
                .unwrap()
                .to_string_lossy();
            (name.into_owned(), r)
        })
        .collect();
    let panicked = by_name["cab_0003"];
    assert_eq!(panicked.view.status, "error");
    assert!(
        panicked.view.diagnostics[0]
            .message
            .starts_with("panic: injected fault"),
        "{:?}",
        panicked.view.diagnostics[0].message
    );
    let hung = by_name["cab_0007"];
    assert_eq!(hung.view.status, "error");
    assert_eq!(hung.view.diagnostics[0].message, "timeout after 2 s");
    let others = records.iter().filter(|r| r.view.status == "pass").count();
    assert_eq!(others, items.len() - 2, "the rest of the batch ran");
}

#[test]
fn resume_skips_unchanged_assets() {
    let dir = tempfile::tempdir().unwrap();
    let assets = dir.path().join("assets");
    let urdfs = common::small_cabinets(&assets, 12);
    let jsonl = dir.path().join("out.jsonl");
    let run = |resume: bool| {
        let mut c = bin();
        c.args(["check", "--no-sweep", "--format", "json", "-o"])
            .arg(dir.path().join("report.json"))
            .arg("--jsonl")
            .arg(&jsonl);
        if resume {
            c.arg("--resume");
        }
        let out = c.arg(&assets).output().unwrap();
        assert_eq!(out.status.code(), Some(0), "{out:?}");
        String::from_utf8(out.stderr).unwrap()
    };
    run(false);
    let first: Vec<Value> = std::fs::read_to_string(&jsonl)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(first.len(), 12);
    assert!(
        first
            .iter()
            .all(|v| v["hash"].as_str().is_some_and(|h| h.len() == 64))
    );
    // Change one mesh: only that asset is checked again.
    let mesh = urdfs[5].parent().unwrap().join("meshes/door.obj");
    let mut text = std::fs::read_to_string(&mesh).unwrap();
    text.push_str("# touched\n");
    std::fs::write(&mesh, text).unwrap();
    let err = run(true);
    assert!(err.contains("(11 reused from --resume)"), "{err}");
    let lines = std::fs::read_to_string(&jsonl).unwrap().lines().count();
    assert_eq!(lines, 13, "one fresh line appended");
    let report: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("report.json")).unwrap())
            .unwrap();
    assert_eq!(report["assets"].as_array().unwrap().len(), 12);
    // Different settings: nothing reused.
    let out = bin()
        .args([
            "check", "--format", "json", "--quiet", "--resume", "--jsonl",
        ])
        .arg(&jsonl)
        .arg(&urdfs[0])
        .output()
        .unwrap();
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(!err.contains("reused"), "{err}");
}

fn ci_assets(dir: &Path) -> PathBuf {
    let assets = dir.join("assets");
    common::small_cabinets(&assets, 5);
    articheck::scenario::generate("broken", &assets, 0).unwrap();
    // A dangling link: listed, but cannot be read (status `error`).
    std::os::unix::fs::symlink(dir.join("nowhere.urdf"), assets.join("unreadable.urdf")).unwrap();
    assets
}

#[test]
fn sarif_validates_against_the_2_1_0_schema() {
    let dir = tempfile::tempdir().unwrap();
    let assets = ci_assets(dir.path());
    let out = bin()
        .current_dir(dir.path())
        .args(["check", "--no-sweep", "--format", "sarif", "assets"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let sarif: Value = serde_json::from_slice(&out.stdout).expect("SARIF is JSON");
    let schema: Value = serde_json::from_str(include_str!("data/sarif-schema-2.1.0.json")).unwrap();
    let validator = jsonschema::validator_for(&schema).expect("schema compiles");
    let errors: Vec<String> = validator
        .iter_errors(&sarif)
        .map(|e| format!("{} at {}", e, e.instance_path))
        .collect();
    assert!(errors.is_empty(), "SARIF invalid: {errors:#?}");
    let run = &sarif["runs"][0];
    let rules = run["tool"]["driver"]["rules"].as_array().unwrap();
    assert_eq!(rules.len(), articheck::rules::all_rules().len() + 1);
    let results = run["results"].as_array().unwrap();
    assert!(!results.is_empty());
    for r in results {
        let id = r["ruleId"].as_str().unwrap();
        let i = r["ruleIndex"].as_u64().unwrap() as usize;
        assert_eq!(rules[i]["id"], id);
        let uri = r["locations"][0]["physicalLocation"]["artifactLocation"]["uri"]
            .as_str()
            .unwrap();
        assert!(uri.starts_with("assets/"), "relative uri: {uri}");
    }
    assert!(
        results.iter().any(
            |r| r["locations"][0]["physicalLocation"]["region"]["startLine"].as_u64() > Some(1)
        )
    );
    let _ = assets;
}

/// The JUnit XSD (tests/data/junit.xsd) checked by hand: Rust has no XSD
/// validator, so this walks the document with roxmltree and enforces the
/// elements, attributes, types and nesting the XSD declares.
fn validate_junit(xml: &str) -> Result<(), String> {
    let doc = roxmltree::Document::parse(xml).map_err(|e| e.to_string())?;
    let root = doc.root_element();
    fn elements<'a, 'i>(n: roxmltree::Node<'a, 'i>) -> Vec<roxmltree::Node<'a, 'i>> {
        n.children().filter(|c| c.is_element()).collect()
    }
    let int = |n: roxmltree::Node<'_, '_>, a: &str| -> Result<u64, String> {
        n.attribute(a)
            .ok_or(format!("<{}> lacks {a}", n.tag_name().name()))?
            .parse::<u64>()
            .map_err(|_| format!("<{}> {a} is not a count", n.tag_name().name()))
    };
    let decimal = |n: roxmltree::Node<'_, '_>, a: &str| -> Result<(), String> {
        match n.attribute(a) {
            None => Ok(()),
            Some(v) => v
                .parse::<f64>()
                .map(|_| ())
                .map_err(|_| format!("{a}={v} is not a decimal")),
        }
    };
    if root.tag_name().name() != "testsuites" {
        return Err("root is not <testsuites>".into());
    }
    for suite in elements(root) {
        if suite.tag_name().name() != "testsuite" {
            return Err(format!("<{}> inside <testsuites>", suite.tag_name().name()));
        }
        suite.attribute("name").ok_or("testsuite without name")?;
        let tests = int(suite, "tests")?;
        let failures = int(suite, "failures")?;
        let errors = int(suite, "errors")?;
        let skipped = int(suite, "skipped")?;
        decimal(suite, "time")?;
        let (mut n, mut f, mut e, mut s) = (0, 0, 0, 0);
        let mut seen_case = false;
        for child in elements(suite) {
            match child.tag_name().name() {
                "properties" if !seen_case => {
                    for p in elements(child) {
                        if p.tag_name().name() != "property"
                            || p.attribute("name").is_none()
                            || p.attribute("value").is_none()
                        {
                            return Err("bad <property>".into());
                        }
                    }
                    if elements(child).is_empty() {
                        return Err("empty <properties>".into());
                    }
                }
                "testcase" => {
                    seen_case = true;
                    n += 1;
                    child.attribute("name").ok_or("testcase without name")?;
                    child
                        .attribute("classname")
                        .ok_or("testcase without classname")?;
                    decimal(child, "time")?;
                    let kids = elements(child);
                    let outcome: Vec<_> = kids
                        .iter()
                        .filter(|k| matches!(k.tag_name().name(), "failure" | "error" | "skipped"))
                        .collect();
                    if outcome.len() > 1 {
                        return Err("more than one outcome in a testcase".into());
                    }
                    for k in &kids {
                        match k.tag_name().name() {
                            "failure" | "error" => {
                                k.attribute("type").ok_or("failure/error without type")?;
                                k.attribute("message")
                                    .ok_or("failure/error without message")?;
                                if k.tag_name().name() == "failure" {
                                    f += 1
                                } else {
                                    e += 1
                                }
                            }
                            "skipped" => s += 1,
                            "system-out" | "system-err" => {}
                            other => return Err(format!("<{other}> inside <testcase>")),
                        }
                    }
                }
                other => return Err(format!("<{other}> inside <testsuite>")),
            }
        }
        if (n, f, e, s) != (tests, failures, errors, skipped) {
            return Err(format!(
                "counts {:?} do not match attributes {:?}",
                (n, f, e, s),
                (tests, failures, errors, skipped)
            ));
        }
    }
    Ok(())
}

#[test]
fn junit_validates_against_the_xsd() {
    // The XSD shipped as test data declares what validate_junit enforces.
    let xsd = include_str!("data/junit.xsd");
    roxmltree::Document::parse(xsd).expect("the XSD is XML");
    for required in [
        "testsuites",
        "testsuite",
        "testcase",
        "failure",
        "error",
        "skipped",
        "properties",
    ] {
        assert!(xsd.contains(&format!("name=\"{required}\"")), "{required}");
    }
    let dir = tempfile::tempdir().unwrap();
    let assets = ci_assets(dir.path());
    for sweep in [false, true] {
        let mut c = bin();
        c.args(["check", "--format", "junit", "-j", "2"]);
        if !sweep {
            c.arg("--no-sweep");
        }
        let target = if sweep {
            assets.join("cab_0000")
        } else {
            assets.clone()
        };
        let out = c.arg(&target).output().unwrap();
        let xml = String::from_utf8(out.stdout).unwrap();
        validate_junit(&xml).unwrap_or_else(|e| panic!("JUnit invalid: {e}\n{xml}"));
        // Real XSD validation where libxml2's xmllint is installed.
        let file = dir.path().join("report.xml");
        std::fs::write(&file, &xml).unwrap();
        let xsd_path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/junit.xsd");
        match Command::new("xmllint")
            .arg("--noout")
            .arg("--schema")
            .arg(&xsd_path)
            .arg(&file)
            .output()
        {
            Ok(o) => assert!(
                o.status.success(),
                "xmllint: {}",
                String::from_utf8_lossy(&o.stderr)
            ),
            Err(_) => eprintln!("SKIP: xmllint absent; structural check only"),
        }
        if !sweep {
            assert!(xml.contains("<failure "));
            assert!(xml.contains("<error "), "the unreadable asset is an error");
            assert!(xml.contains("<skipped "), "sweep rules skipped");
        }
    }
}

#[test]
fn from_list_progress_lines_and_completions() {
    let dir = tempfile::tempdir().unwrap();
    let urdfs = common::small_cabinets(dir.path(), 3);
    let list = dir.path().join("list.txt");
    std::fs::write(
        &list,
        format!(
            "# assets\n{}\n\n{}  # second\n",
            urdfs[0].strip_prefix(dir.path()).unwrap().display(),
            urdfs[2].display()
        ),
    )
    .unwrap();
    let out = bin()
        .args(["check", "--no-sweep", "--from-list"])
        .arg(&list)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("[2/2] PASS"), "{err}");
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert!(
        stdout.contains("cab_0000") && stdout.contains("cab_0002") && !stdout.contains("cab_0001")
    );
    assert!(!stdout.contains('\x1b'), "no colour off a terminal");
    for shell in ["bash", "zsh", "fish"] {
        let out = bin().args(["completions", shell]).output().unwrap();
        assert_eq!(out.status.code(), Some(0));
        let s = String::from_utf8(out.stdout).unwrap();
        assert!(s.contains("articheck") && s.contains("merge"), "{shell}");
    }
    let v = bin().arg("--version").output().unwrap();
    assert!(
        String::from_utf8(v.stdout)
            .unwrap()
            .starts_with("articheck ")
    );
}

/// Peak RSS of a child process that checks `n` generated cabinets.
fn child_peak_rss_kb(n: usize) -> Option<u64> {
    let out = Command::new(std::env::current_exe().ok()?)
        .args(["--exact", "rss_child", "--ignored", "--nocapture"])
        .env("ARTICHECK_RSS_CHILD", n.to_string())
        .output()
        .ok()?;
    let s = String::from_utf8_lossy(&out.stdout);
    s.lines()
        .find_map(|l| l.strip_prefix("VmHWM_KB="))
        .and_then(|v| v.trim().parse().ok())
}

#[test]
#[ignore = "helper: run by memory_stays_flat in a child process"]
fn rss_child() {
    let Ok(n) = std::env::var("ARTICHECK_RSS_CHILD") else {
        return;
    };
    let n: usize = n.parse().unwrap();
    let dir = tempfile::tempdir().unwrap();
    common::small_cabinets(dir.path(), n);
    let items = listing::collect(&[dir.path().to_path_buf()]).unwrap();
    let mut options = BatchOptions::new(CheckOptions {
        sweep: Some(Default::default()),
        ..Default::default()
    });
    options.jobs = 2;
    let format = articheck::batch::output::Format::Json;
    let mut sink = std::io::sink();
    let mut ordered = articheck::batch::output::Ordered::new(&mut sink, format).unwrap();
    let mut summary = articheck::batch::summary::Summary::default();
    runner::run(
        &items,
        &options,
        &isolate::default_checker(),
        &|r, rep| format.asset(r, rep, Default::default()),
        |o| {
            summary.add(&o.record, false);
            ordered.push(o.index, o.rendered).unwrap();
        },
    );
    ordered.finish(&summary).unwrap();
    assert_eq!(summary.assets, n);
    let status = std::fs::read_to_string("/proc/self/status").unwrap();
    let hwm = status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .unwrap()
        .trim()
        .trim_end_matches("kB")
        .trim()
        .to_string();
    println!("VmHWM_KB={hwm}");
}

#[test]
fn memory_stays_flat() {
    if !Path::new("/proc/self/status").exists() {
        eprintln!("SKIP: no /proc (not Linux)");
        return;
    }
    let small = child_peak_rss_kb(4).expect("child ran");
    let big = child_peak_rss_kb(400).expect("child ran");
    eprintln!("peak RSS: 4 assets {small} kB, 400 assets {big} kB");
    // Generous: 100x the assets may add at most 32 MiB (allocator slack, the
    // summary), far below what keeping every asset's meshes would take.
    assert!(
        big < small + 32 * 1024,
        "4 assets: {small} kB, 400: {big} kB"
    );
}

/// The full-size comparison: `../shared/assets` (with the sweep) plus
/// 1,000 generated cabinets (with and without it). Slow in a debug build:
/// `cargo test --test batch -- --ignored big_batch`.
#[test]
#[ignore = "slow: the full-size run of batch_results_equal_single_checks"]
fn big_batch_equals_single_checks() {
    let dir = tempfile::tempdir().unwrap();
    common::small_cabinets(&dir.path().join("gen"), 1000);
    let mut paths = vec![dir.path().join("gen")];
    paths.extend(common::shared_assets());
    let items = listing::collect(&paths).unwrap();
    same_as_alone(&items, CheckOptions::default());
    same_as_alone(
        &items,
        CheckOptions {
            sweep: Some(Default::default()),
            ..Default::default()
        },
    );
}

/// Writes `ARTICHECK_GEN_N` cabinets under `ARTICHECK_GEN_DIR` (for measuring
/// big batches by hand).
#[test]
#[ignore = "tool: writes a generated batch for manual measurements"]
fn write_generated_batch() {
    let (Ok(dir), Ok(n)) = (
        std::env::var("ARTICHECK_GEN_DIR"),
        std::env::var("ARTICHECK_GEN_N"),
    ) else {
        return;
    };
    common::small_cabinets(Path::new(&dir), n.parse().unwrap());
}

/// End to end through the CLI's hook (`cargo test --features fault-injection`).
#[cfg(feature = "fault-injection")]
#[test]
fn cli_fault_injection_hook() {
    let dir = tempfile::tempdir().unwrap();
    common::small_cabinets(dir.path(), 6);
    let out = bin()
        .args(["check", "--no-sweep", "--timeout", "2", "--format", "json"])
        .arg(dir.path())
        .env("ARTICHECK_FAULT", "panic:cab_0001,hang:cab_0004")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let assets = assets_of(&String::from_utf8(out.stdout).unwrap());
    let status: Vec<&str> = assets
        .iter()
        .map(|a| a["status"].as_str().unwrap())
        .collect();
    assert_eq!(status, ["pass", "error", "pass", "pass", "error", "pass"]);
    assert!(assets[4]["diagnostics"][0]["message"] == "timeout after 2 s");
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        !err.contains("panicked at"),
        "the default hook stays quiet: {err}"
    );
}

/// A file name that is not UTF-8 (legal on Linux, common in old archives) is
/// checked like any other: the text report shows it, and the JSON carries it
/// with U+FFFD in place of the bad byte. It panicked before (serde cannot
/// write such a path).
#[cfg(unix)]
#[test]
fn a_file_name_that_is_not_utf8_is_checked_and_reported() {
    use std::os::unix::ffi::OsStrExt;
    let dir = tempfile::tempdir().unwrap();
    let urdf = dir
        .path()
        .join(std::ffi::OsStr::from_bytes(b"caf\xe9.urdf"));
    std::fs::write(
        &urdf,
        "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/>\
         <joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint></robot>",
    )
    .unwrap();
    for args in [vec![], vec!["--format", "json"]] {
        for input in [urdf.as_path(), dir.path()] {
            let out = bin().arg("check").arg(input).args(&args).output().unwrap();
            let stderr = String::from_utf8_lossy(&out.stderr);
            assert!(
                matches!(out.status.code(), Some(0 | 1)) && !stderr.contains("panicked"),
                "{args:?} {input:?}: {:?}\n{stderr}",
                out.status
            );
            let stdout = String::from_utf8_lossy(&out.stdout);
            if args.is_empty() {
                assert!(stdout.contains("caf\u{fffd}.urdf"), "{stdout}");
            } else {
                let v: Value = serde_json::from_str(&stdout).unwrap();
                let asset = v["assets"][0]["asset"].as_str().unwrap();
                assert!(asset.ends_with("caf\u{fffd}.urdf"), "{asset}");
            }
        }
    }
}
