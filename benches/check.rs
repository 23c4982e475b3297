//! Load + diagnose (no sweep) end to end: the largest shared asset (PR2, 82 links;
//! skipped when `../shared/assets` is absent) and a generated asset of about one
//! million triangles (four links, each a 250k-triangle binary STL grid); and the
//! whole `check --no-sweep` of a 100,000-link chain and a 10,000-link star.
use articheck::checks;
use articheck::model::{Asset, LoadOptions};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::{Path, PathBuf};

/// 354² quads × 2 = 250,632 triangles per link; 4 links ≈ 1.0M triangles.
const GRID: u32 = 354;
const LINKS: usize = 4;

fn write_stl(path: &Path, bump: f32) {
    let v = |i: u32, j: u32| {
        let (x, y) = (i as f32 / GRID as f32, j as f32 / GRID as f32);
        [x * 0.3, y * 0.3, bump * (7.0 * x).sin() * (5.0 * y).cos()]
    };
    let mut out = vec![0u8; 80];
    out.extend_from_slice(&(2 * GRID * GRID).to_le_bytes());
    for i in 0..GRID {
        for j in 0..GRID {
            let (a, b, c, d) = (v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1));
            for tri in [[a, b, c], [a, c, d]] {
                out.extend_from_slice(&[0; 12]);
                for p in tri {
                    p.iter()
                        .for_each(|x| out.extend_from_slice(&x.to_le_bytes()));
                }
                out.extend_from_slice(&[0; 2]);
            }
        }
    }
    std::fs::write(path, out).unwrap();
}

/// A chain of LINKS links on revolute joints, each with one big STL as visual and
/// collision (the same file twice: the loader caches it, the per-link transform
/// and the checks still see both).
fn write_big_asset(dir: &Path) -> PathBuf {
    std::fs::create_dir_all(dir.join("meshes")).unwrap();
    let mut urdf = String::from("<?xml version=\"1.0\"?>\n<robot name=\"big\">\n");
    for l in 0..LINKS {
        let mesh = format!("meshes/part{l}.stl");
        write_stl(&dir.join(&mesh), 0.01 * (l + 1) as f32);
        urdf.push_str(&format!(
            "  <link name=\"l{l}\">\n    <inertial><mass value=\"1\"/><inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial>\n    <visual><geometry><mesh filename=\"{mesh}\"/></geometry></visual>\n    <collision><geometry><mesh filename=\"{mesh}\"/></geometry></collision>\n  </link>\n"
        ));
        if l > 0 {
            urdf.push_str(&format!(
                "  <joint name=\"j{l}\" type=\"revolute\"><parent link=\"l{}\"/><child link=\"l{l}\"/><origin xyz=\"0 0 0.4\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"10\" velocity=\"1\"/></joint>\n",
                l - 1
            ));
        }
    }
    urdf.push_str("</robot>\n");
    let p = dir.join("big.urdf");
    std::fs::write(&p, urdf).unwrap();
    p
}

fn load_and_diagnose(path: &Path) -> usize {
    let asset = Asset::load(path, &LoadOptions::default()).unwrap();
    checks::run_all(&asset).len() + asset.geometry.len()
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("check");
    g.sample_size(10);
    let pr2 = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(
        "../shared/assets/example-robot-data/pr2/example-robot-data/robots/pr2_description/urdf/pr2.urdf",
    );
    if pr2.is_file() {
        g.bench_function("pr2_load_diagnose", |b| {
            b.iter(|| black_box(load_and_diagnose(&pr2)))
        });
    } else {
        eprintln!(
            "SKIP pr2 bench: shared assets not found at {}",
            pr2.display()
        );
    }
    let tmp = tempfile::tempdir().unwrap();
    let big = write_big_asset(tmp.path());
    let tris: usize = {
        let a = Asset::load(&big, &LoadOptions::default()).unwrap();
        (0..LINKS)
            .map(|l| {
                a.link_mesh(l, articheck::model::urdf::GeometryRole::Visual)
                    .triangle_count()
            })
            .sum()
    };
    eprintln!("generated asset: {tris} visual triangles over {LINKS} links");
    g.bench_function("generated_1m_triangles_load_diagnose", |b| {
        b.iter(|| black_box(load_and_diagnose(&big)))
    });
    // Scene-scale trees (issue 10): the whole `check --no-sweep` stage, report included.
    let options = articheck::pipeline::CheckOptions {
        sweep: None,
        ..Default::default()
    };
    for (kind, links) in [("chain", 100_000), ("star", 10_000)] {
        let urdf = articheck::scenario::scale::write(kind, links, tmp.path()).unwrap();
        g.bench_function(format!("{kind}_{links}_links_no_sweep"), |b| {
            b.iter(|| {
                let r = articheck::pipeline::check_file(&urdf, &options);
                black_box(serde_json::to_vec(&r).unwrap().len())
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
