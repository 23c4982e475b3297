//! Shared helpers for integration tests.
use std::path::PathBuf;

/// The shared real-asset corpus (`../shared/assets` from the repo root), if present.
///
/// Absent corpus: the caller should skip, after the clear message printed here,
/// except on CI (`CI=true`), where a missing corpus means a broken setup and panics.
/// `ARTICHECK_HIDE_SHARED=1` makes the corpus count as absent, even on CI: that is
/// how CI also runs the suite as a fresh clone without `../shared` sees it.
#[allow(dead_code)]
pub fn shared_assets() -> Option<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/assets");
    if std::env::var("ARTICHECK_HIDE_SHARED").is_ok_and(|v| v == "1") {
        eprintln!(
            "SKIP: ARTICHECK_HIDE_SHARED=1 hides {}; real-asset tests not run",
            dir.display()
        );
        return None;
    }
    if dir.is_dir() {
        return Some(dir);
    }
    if std::env::var("CI").is_ok_and(|v| v == "true") {
        panic!(
            "shared assets not found at {} (required when CI=true)",
            dir.display()
        );
    }
    eprintln!(
        "SKIP: shared assets not found at {}; real-asset tests not run",
        dir.display()
    );
    None
}

/// Writes `n` small two-box cabinets (a carcass box and a hinged door box,
/// sizes varied by index) as `dir/cab_NNNN/cab_NNNN.urdf`; returns the URDFs.
#[allow(dead_code)]
pub fn small_cabinets(dir: &std::path::Path, n: usize) -> Vec<PathBuf> {
    use articheck::scenario::builder::{AssetSpec, Cuboid, JointSpec};
    use glam::DVec3;
    (0..n)
        .map(|i| {
            let s = 1.0 + (i % 7) as f64 * 0.1;
            let name = format!("cab_{i:04}");
            let mut spec = AssetSpec {
                name: name.clone(),
                ..Default::default()
            };
            spec.link(
                "body",
                vec![Cuboid::new(DVec3::ZERO, DVec3::new(0.6, 0.5, 0.8) * s)],
            );
            spec.link(
                "door",
                vec![Cuboid::new(
                    DVec3::new(0.0, -0.03, 0.0) * s,
                    DVec3::new(0.6, -0.01, 0.8) * s,
                )],
            );
            spec.joint(
                JointSpec::new("hinge", "revolute", "body", "door")
                    .axis(DVec3::Z)
                    .limits(0.0, 1.5),
            );
            spec.write(&dir.join(&name), &serde_json::json!({}))
                .expect("write a generated cabinet")
        })
        .collect()
}

/// `text` without every element that starts with `element_start` (through its
/// `</inertial>`-style end tag `end`) and the whitespace after it: what is left of a
/// URDF once the elements a writer inserted or replaced are taken out.
#[allow(dead_code)]
pub fn without_elements(mut text: String, element_start: &str, end: &str) -> String {
    while let Some(i) = text.find(element_start) {
        let close = i + text[i..].find(end).expect("a closed element") + end.len();
        let ws = text[close..].len() - text[close..].trim_start().len();
        text.replace_range(i..close + ws, "");
    }
    text
}

/// Checks `urdf` (the sweep with `depth` and `--certify`) on rayon pools of one
/// and of three threads, and asserts that the JSON reports are equal but for
/// their timings: all that the thread count may change.
#[allow(dead_code)]
pub fn assert_same_on_one_and_three_threads(urdf: &std::path::Path, depth: bool) {
    let options = articheck::pipeline::CheckOptions {
        sweep: Some(articheck::sweep::SweepOptions {
            depth,
            certify: true,
            ..Default::default()
        }),
        ..Default::default()
    };
    let on = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let report = pool.install(|| articheck::pipeline::check_file(urdf, &options));
        let json = articheck::report::json::render(std::slice::from_ref(&report));
        without_timings(serde_json::from_str(&json).unwrap())
    };
    assert_eq!(on(1), on(3), "{} (depth {depth})", urdf.display());
}

fn without_timings(v: serde_json::Value) -> serde_json::Value {
    use serde_json::Value;
    match v {
        Value::Object(m) => Value::Object(
            m.into_iter()
                .filter(|(k, _)| k != "time_ms" && k != "timing_ms")
                .map(|(k, v)| (k, without_timings(v)))
                .collect(),
        ),
        Value::Array(a) => Value::Array(a.into_iter().map(without_timings).collect()),
        other => other,
    }
}
