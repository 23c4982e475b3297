//! The dynamics stage against closed-form truth (`articheck gen dynamics`).

use articheck::model::{Asset, LoadOptions};
use articheck::sim::{self, build::BuildOptions, run};
use serde_json::Value;
use std::path::{Path, PathBuf};

fn scenario(dir: &Path, name: &str) -> (Asset, Value) {
    let root = dir.join("dynamics").join(name);
    let asset = Asset::load(&root.join(format!("{name}.urdf")), &LoadOptions::default()).unwrap();
    let truth: Value =
        serde_json::from_str(&std::fs::read_to_string(root.join("truth.json")).unwrap()).unwrap();
    (asset, truth)
}

fn generated() -> (tempfile::TempDir, PathBuf) {
    let tmp = tempfile::tempdir().unwrap();
    articheck::scenario::generate("dynamics", tmp.path(), 0).unwrap();
    let p = tmp.path().to_path_buf();
    (tmp, p)
}

/// Mean time between upward crossings of `centre`, linearly interpolated.
fn period(samples: &[(f64, f64)], centre: f64) -> f64 {
    let mut ups = Vec::new();
    for w in samples.windows(2) {
        let ((t0, a), (t1, b)) = (w[0], w[1]);
        if a < centre && b >= centre {
            ups.push(t0 + (centre - a) / (b - a) * (t1 - t0));
        }
    }
    assert!(ups.len() >= 2, "fewer than two crossings: {ups:?}");
    (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64
}

fn release_pendulum(asset: &Asset, q: f64, seconds: f64) -> Vec<(f64, f64)> {
    let (mut model, _) = sim::build_at(
        asset,
        1000.0,
        &[("hinge".into(), q)],
        &BuildOptions::default(),
    )
    .unwrap();
    let ji = asset.kinematics.as_ref().unwrap().joint_index["hinge"];
    run::release(&mut model, &[ji], false, seconds, 240.0)
        .column("hinge")
        .unwrap()
}

#[test]
fn compound_pendulum_small_angle_period() {
    let (_tmp, dir) = generated();
    let (asset, truth) = scenario(&dir, "pendulum");
    let eq = truth["equilibrium"].as_f64().unwrap();
    let t0 = truth["period_small_angle"].as_f64().unwrap();
    let q = release_pendulum(&asset, eq + 0.05, 3.5 * t0);
    let got = period(&q, eq);
    let err = (got - t0).abs() / t0;
    eprintln!(
        "small-angle period {got:.5} s, closed form {t0:.5} s, error {:.3} %",
        err * 100.0
    );
    assert!(err < 0.005, "{got} vs {t0}");
}

#[test]
fn compound_pendulum_released_at_ninety_degrees_matches_the_elliptic_integral() {
    let (_tmp, dir) = generated();
    let (asset, truth) = scenario(&dir, "pendulum");
    let eq = truth["equilibrium"].as_f64().unwrap();
    let amp = truth["release_amplitude"].as_f64().unwrap();
    let t = truth["period_at_amplitude"].as_f64().unwrap();
    let q = release_pendulum(&asset, eq + amp, 2.6 * t);
    let got = period(&q, eq);
    let err = (got - t).abs() / t;
    eprintln!(
        "90° period {got:.5} s, elliptic {t:.5} s, error {:.3} %",
        err * 100.0
    );
    assert!(err < 0.01, "{got} vs {t}");
}

#[test]
fn slider_on_a_thirty_degree_incline_accelerates_at_g_sin_30() {
    let (_tmp, dir) = generated();
    let (asset, truth) = scenario(&dir, "incline");
    let want = truth["acceleration"].as_f64().unwrap();
    let (mut model, _) = sim::build_at(&asset, 1000.0, &[], &BuildOptions::default()).unwrap();
    let ji = asset.kinematics.as_ref().unwrap().joint_index["slide"];
    let q = run::release(&mut model, &[ji], false, 0.5, 240.0)
        .column("slide")
        .unwrap();
    // Least squares of q = a t²/2 + b t (b absorbs the integrator's half-step lag).
    let (mut s22, mut s21, mut s11, mut y2, mut y1) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for &(t, v) in &q {
        let (f2, f1) = (t * t / 2.0, t);
        s22 += f2 * f2;
        s21 += f2 * f1;
        s11 += f1 * f1;
        y2 += f2 * v;
        y1 += f1 * v;
    }
    let a = (y2 * s11 - y1 * s21) / (s22 * s11 - s21 * s21);
    let err = (a - want).abs() / want;
    eprintln!(
        "incline acceleration {a:.5} m/s², g sin 30° = {want:.5}, error {:.3} %",
        err * 100.0
    );
    assert!(err < 0.01, "{a} vs {want}");
}
