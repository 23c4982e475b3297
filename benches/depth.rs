//! The inside test of `--depth`: how many watched points per second are judged
//! against a closed 10,000-triangle mesh (a UV sphere), with every point pushed
//! 0.1 into it so that each one crosses the surface and reaches the solid-depth
//! query, the costliest path.
use articheck::sweep::depth::{Path, Sheet, Watch};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use glam::{DAffine3, DVec3, Vec3};
use rapier3d::parry::shape::TriMesh;
use std::hint::black_box;

/// A unit sphere of `2·rings·(segments − 1)`-ish triangles, wound outwards.
fn sphere(rings: u32, segments: u32) -> TriMesh {
    let mut v = vec![Vec3::Z];
    for i in 1..rings {
        let theta = std::f32::consts::PI * i as f32 / rings as f32;
        for j in 0..segments {
            let phi = std::f32::consts::TAU * j as f32 / segments as f32;
            v.push(Vec3::new(
                theta.sin() * phi.cos(),
                theta.sin() * phi.sin(),
                theta.cos(),
            ));
        }
    }
    v.push(-Vec3::Z);
    let (top, bottom) = (0u32, v.len() as u32 - 1);
    let at = |i: u32, j: u32| 1 + (i - 1) * segments + j % segments;
    let mut t = Vec::new();
    for j in 0..segments {
        t.push([top, at(1, j), at(1, j + 1)]);
        t.push([bottom, at(rings - 1, j + 1), at(rings - 1, j)]);
    }
    for i in 1..rings - 1 {
        for j in 0..segments {
            t.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
            t.push([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
        }
    }
    TriMesh::new(v, t).expect("a valid sphere")
}

fn bench(c: &mut Criterion) {
    let mesh = sphere(71, 71);
    assert!(
        (9_000..11_000).contains(&mesh.num_triangles()),
        "{}",
        mesh.num_triangles()
    );
    let sheet = Sheet::of_part(&mesh, &mesh);
    // 1,024 points on a 32 × 32 grid 0.01 above the north pole, pushed down 0.1.
    let points: Vec<DVec3> = (0..1024)
        .map(|k| {
            DVec3::new(
                (k % 32) as f64 / 31.0 - 0.5,
                (k / 32) as f64 / 31.0 - 0.5,
                0.0,
            ) * 0.5
        })
        .map(|p| p + DVec3::Z * (1.01 - 0.5 * p.length_squared()))
        .collect();
    let n = points.len();
    let bulk = [DVec3::Z * 1.2, DVec3::ZERO];
    let mut watch = Watch::new(points, &DAffine3::IDENTITY, bulk);
    watch.settle(&mesh, &sheet, &DAffine3::IDENTITY, 1e-4, 1.0);
    let down = DAffine3::from_translation(-DVec3::Z * 0.1);
    let d = watch.deepest(&mesh, &sheet, &down, Path::Line, 1e-4, 1.0);
    assert!(d.is_some_and(|d| d.excess > 0.05), "{d:?}");
    let mut g = c.benchmark_group("depth");
    g.throughput(Throughput::Elements(n as u64));
    g.bench_function("inside_test_1024_points_10k_triangles", |b| {
        b.iter(|| black_box(watch.deepest(&mesh, &sheet, &down, Path::Line, 1e-4, 1.0)))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
