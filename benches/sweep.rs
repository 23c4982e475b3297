//! The collision sweep end to end (load, rest contacts, every joint): shared
//! assets (a PartNet refrigerator, the box with resting flaps and PR2, the last
//! two also with `certify`; skipped when `../shared/assets` is absent) and the
//! analytic cabinet door re-meshed to about one million triangles (each box face
//! an n×n grid), which keeps its known first contact.
use articheck::pipeline::{CheckOptions, check_file};
use articheck::sweep::SweepOptions;
use criterion::{Criterion, criterion_group, criterion_main};
use std::fmt::Write;
use std::hint::black_box;
use std::path::{Path, PathBuf};

/// Rewrites an OBJ of boxes (8 vertices each, as the scenario builder writes) with
/// every face split into an `n`×`n` grid.
fn subdivide_boxes(path: &Path, n: usize) -> usize {
    let text = std::fs::read_to_string(path).unwrap();
    let v: Vec<[f64; 3]> = text
        .lines()
        .filter_map(|l| l.strip_prefix("v "))
        .map(|l| {
            let p: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            [p[0], p[1], p[2]]
        })
        .collect();
    let mut out = String::new();
    let mut base = 1;
    let mut tris = 0;
    for b in v.chunks(8) {
        let (lo, hi) = (b[0], b[7]);
        // Each face: a fixed axis and value, and the two axes it spans (wound outward).
        for (axis, side) in [(0, 0), (0, 1), (1, 0), (1, 1), (2, 0), (2, 1)] {
            let (u, w) = match axis {
                0 => (1, 2),
                1 => (2, 0),
                _ => (0, 1),
            };
            let fixed = if side == 0 { lo[axis] } else { hi[axis] };
            for i in 0..=n {
                for j in 0..=n {
                    let mut p = [0.0; 3];
                    p[axis] = fixed;
                    p[u] = lo[u] + (hi[u] - lo[u]) * i as f64 / n as f64;
                    p[w] = lo[w] + (hi[w] - lo[w]) * j as f64 / n as f64;
                    let _ = writeln!(out, "v {} {} {}", p[0], p[1], p[2]);
                }
            }
            for i in 0..n {
                for j in 0..n {
                    let k = |a: usize, c: usize| base + a * (n + 1) + c;
                    let (a, b2, c, d) = (k(i, j), k(i + 1, j), k(i + 1, j + 1), k(i, j + 1));
                    if side == 1 {
                        let _ = writeln!(out, "f {a} {b2} {c}\nf {a} {c} {d}");
                    } else {
                        let _ = writeln!(out, "f {a} {c} {b2}\nf {a} {d} {c}");
                    }
                    tris += 2;
                }
            }
            base += (n + 1) * (n + 1);
        }
    }
    std::fs::write(path, out).unwrap();
    tris
}

fn big_cabinet(dir: &Path) -> PathBuf {
    let urdf = articheck::scenario::generate("cabinet_door", dir, 0)
        .unwrap()
        .remove(0);
    let meshes = urdf.parent().unwrap().join("meshes");
    let tris = subdivide_boxes(&meshes.join("base.obj"), 110)
        + subdivide_boxes(&meshes.join("door.obj"), 120);
    eprintln!("re-meshed cabinet: {tris} triangles");
    urdf
}

fn bench(c: &mut Criterion) {
    let options = CheckOptions {
        sweep: Some(SweepOptions::default()),
        ..Default::default()
    };
    let certify = CheckOptions {
        sweep: Some(SweepOptions {
            certify: true,
            ..Default::default()
        }),
        ..Default::default()
    };
    let shared = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/assets");
    let mut g = c.benchmark_group("sweep");
    g.sample_size(10);
    // The slowest shared assets: the box's flaps rest on each other, PR2 has
    // many rest overlaps and long chains, HyQ's hips overlap its trunk (rest
    // pairs measured by vertex depth); some also with the proof between
    // samples (`--certify`).
    let assets = [
        (
            "refrigerator_12036",
            "kitchen-models/12036_refrigerator/mobility.urdf",
            false,
        ),
        (
            "box_100154",
            "kitchen-models/100154_box/mobility.urdf",
            true,
        ),
        (
            "pr2",
            "example-robot-data/pr2/example-robot-data/robots/pr2_description/urdf/pr2.urdf",
            true,
        ),
        (
            "hyq",
            "example-robot-data/hyq/example-robot-data/robots/hyq_description/robots/hyq_no_sensors.urdf",
            false,
        ),
    ];
    for (name, path, also_certified) in assets {
        let urdf = shared.join(path);
        if !urdf.exists() {
            eprintln!("skipping {name}: {} is absent", urdf.display());
            continue;
        }
        g.bench_function(name, |b| b.iter(|| black_box(check_file(&urdf, &options))));
        if also_certified {
            g.bench_function(format!("{name}_certify"), |b| {
                b.iter(|| black_box(check_file(&urdf, &certify)))
            });
        }
    }
    let dir = tempfile::tempdir().unwrap();
    let cabinet = big_cabinet(dir.path());
    g.bench_function("cabinet_door_1M_triangles", |b| {
        b.iter(|| black_box(check_file(&cabinet, &options)))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
