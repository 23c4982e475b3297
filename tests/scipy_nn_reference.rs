//! Cross-check of the exact nearest-neighbour distances against scipy's cKDTree.
//!
//! `tests/data/scipy_nn_reference.json` was produced once, offline:
//!
//! 1. `cargo test --test scipy_nn_reference -- --ignored export_inputs` writes the two point sets
//!    below to `$TMPDIR/articheck_scipy_nn_input.txt` (one point per line, `set x y z`, f32
//!    values printed with Rust's shortest round-trip formatting);
//! 2. `python tests/data/make_scipy_nn_reference.py $TMPDIR/articheck_scipy_nn_input.txt
//!    tests/data/scipy_nn_reference.json` (numpy 2.4.6, scipy 1.17.1) parses them as float32,
//!    widens to float64 and runs `cKDTree(b).query(a, k=1)` and the reverse.
//!
//! The inputs: A = 5000 points of `sample_surface(uv_sphere(1.0, 64, 128), seed 1)`,
//! B = 4000 points of `sample_surface(cuboid(1.5³, k = 3) translated by (−0.75, −0.75, −0.6),
//! seed 2)`: a sphere partly inside, partly outside a box, so distances range from ~0 to ~0.3.

use articheck::compare::nearest::nearest_distances;
use articheck::compare::sampling::sample_surface;
use articheck::compare::shapes;
use glam::{Affine3A, Vec3};
use std::fmt::Write;

fn inputs() -> (Vec<Vec3>, Vec<Vec3>) {
    let a = sample_surface(&shapes::uv_sphere(1.0, 64, 128), 5000, 1);
    let cube = shapes::cuboid(Vec3::splat(1.5), 3)
        .transformed(&Affine3A::from_translation(Vec3::new(-0.75, -0.75, -0.6)));
    let b = sample_surface(&cube, 4000, 2);
    (a, b)
}

#[test]
#[ignore = "writes the scipy input file; run by hand to regenerate the reference"]
fn export_inputs() {
    let (a, b) = inputs();
    let mut s = String::new();
    for (name, set) in [("a", &a), ("b", &b)] {
        for p in set {
            writeln!(s, "{name} {} {} {}", p.x, p.y, p.z).unwrap();
        }
    }
    let path = std::env::temp_dir().join("articheck_scipy_nn_input.txt");
    std::fs::write(&path, s).unwrap();
    eprintln!("wrote {}", path.display());
}

fn number(v: &serde_json::Value, key: &str) -> f64 {
    v[key].as_f64().unwrap_or_else(|| panic!("{key} missing"))
}

#[test]
fn agrees_with_scipy_ckdtree() {
    let reference: serde_json::Value =
        serde_json::from_str(include_str!("data/scipy_nn_reference.json")).unwrap();
    let (a, b) = inputs();
    assert_eq!(number(&reference, "n_a") as usize, a.len());
    assert_eq!(number(&reference, "n_b") as usize, b.len());
    let ab = nearest_distances(&a, &b).unwrap();
    let ba = nearest_distances(&b, &a).unwrap();
    let mean = |d: &[f64]| d.iter().sum::<f64>() / d.len() as f64;
    let mean_sq = |d: &[f64]| d.iter().map(|x| x * x).sum::<f64>() / d.len() as f64;
    for (key, ours) in [
        ("mean_a_to_b", mean(&ab)),
        ("mean_b_to_a", mean(&ba)),
        ("mean_sq_a_to_b", mean_sq(&ab)),
        ("mean_sq_b_to_a", mean_sq(&ba)),
        ("max_a_to_b", ab.iter().cloned().fold(0.0, f64::max)),
        ("max_b_to_a", ba.iter().cloned().fold(0.0, f64::max)),
    ] {
        let theirs = number(&reference, key);
        assert!(
            (ours - theirs).abs() <= 1e-6,
            "{key}: ours {ours} scipy {theirs}"
        );
    }
    for (key, ours) in [("a_to_b", &ab), ("b_to_a", &ba)] {
        let table = reference[format!("samples_{key}")].as_array().unwrap();
        assert!(table.len() >= 10);
        for row in table {
            let (i, d) = (row[0].as_u64().unwrap() as usize, row[1].as_f64().unwrap());
            assert!(
                (ours[i] - d).abs() <= 1e-6,
                "{key}[{i}]: ours {} scipy {d}",
                ours[i]
            );
        }
    }
    for (key, ours) in [
        ("count_a_to_b_below_0.05", &ab),
        ("count_b_to_a_below_0.05", &ba),
    ] {
        let count = ours.iter().filter(|&&d| d < 0.05).count();
        assert_eq!(count as f64, number(&reference, key), "{key}");
    }
}
