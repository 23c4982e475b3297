//! The whole `compare` protocol on a shared asset, and CD + F-score for 100k × 100k points.
//!
//! * `compare_6_states/dishwasher_self`: kitchen-models 12428 dishwasher against itself, 6
//!   states, 100k points per side per state (whole surface + the moving parts), loading
//!   excluded. Skipped when `../shared/assets` is absent.
//! * `compare_6_states/dishwasher_conventions`: kitchen-models vs gensim2 12428 (adds the
//!   physical-state re-evaluation, a second set of 6 states).
//! * `cd_f_100k/spheres`: one state's CD + F (sampling, both trees, both query directions) on
//!   two ~100k-triangle spheres, the peer's self-test shapes.

use articheck::compare::chamfer::compare_surfaces;
use articheck::compare::protocol::{CompareOptions, compare_assets};
use articheck::compare::shapes;
use articheck::model::{Asset, LoadOptions};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::PathBuf;

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("cd_f_100k");
    g.sample_size(10);
    let a = shapes::uv_sphere(1.0, 224, 224);
    let b = shapes::uv_sphere(1.02, 224, 224);
    g.bench_function("spheres", |bch| {
        bch.iter(|| compare_surfaces(black_box(&a), black_box(&b), 100_000, 0, 0.05).unwrap())
    });
    g.finish();

    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/assets");
    let kitchen = root.join("kitchen-models/12428_dishwasher/mobility.urdf");
    let gensim = root.join("gensim2/12428_dishwasher_gensim2/mobility.urdf");
    if !kitchen.is_file() || !gensim.is_file() {
        eprintln!(
            "SKIP compare_6_states: shared assets not found at {}",
            root.display()
        );
        return;
    }
    let load = |p: &PathBuf| Asset::load(p, &LoadOptions::default()).unwrap();
    let (k, gs) = (load(&kitchen), load(&gensim));
    let o = CompareOptions::default();
    let mut g = c.benchmark_group("compare_6_states");
    g.sample_size(10);
    g.bench_function("dishwasher_self", |bch| {
        bch.iter(|| compare_assets(black_box(&k), black_box(&k), &o).unwrap())
    });
    g.bench_function("dishwasher_conventions", |bch| {
        bch.iter(|| compare_assets(black_box(&k), black_box(&gs), &o).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
