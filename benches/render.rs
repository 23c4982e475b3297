//! BVH build and 1024×1024 render of a ~1M-triangle sphere, on 1 thread and on the default
//! rayon pool, for both obvhs hierarchies (this is where the Bvh2 default comes from).
//! Run: `cargo bench --bench render -- --warm-up-time 1 --measurement-time 5`.

use articheck::render::raycast::BvhKind;
use articheck::render::{Camera, PartStyle, Scene, SceneBvh, ShadeOptions, ao, demo, shade};
use criterion::{Criterion, criterion_group, criterion_main};
use glam::Vec3;
use obvhs::BvhBuildParams;
use std::hint::black_box;

const SIZE: u32 = 1024;

fn sphere_scene() -> Scene {
    // 2 · 1000 · 499 = 998,000 triangles.
    let mesh = demo::uv_sphere(Vec3::ZERO, 1.0, 1000, 500);
    Scene::new().with_part("sphere", mesh, PartStyle::Static)
}

fn bench(c: &mut Criterion) {
    let scene = sphere_scene();
    // Close enough that the sphere covers ~58% of the pixels (hit rays cost the most), like
    // an asset framed in a real report.
    let camera = Camera::perspective(Vec3::new(3.0, -1.0, 0.6), Vec3::ZERO, 40.0);
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let mut g = c.benchmark_group(format!("sphere_{}k_tris", scene.triangle_count() / 1000));
    g.sample_size(10);
    for (label, kind) in [("bvh2", BvhKind::Bvh2), ("cwbvh", BvhKind::CwBvh)] {
        g.bench_function(format!("build_{label}"), |b| {
            b.iter(|| {
                black_box(SceneBvh::build_with(
                    &scene,
                    kind,
                    BvhBuildParams::fast_build(),
                ))
            })
        });
        let bvh = SceneBvh::build_with(&scene, kind, BvhBuildParams::fast_build());
        let render = || {
            let hits = bvh.trace(&camera, SIZE, SIZE);
            black_box(shade::shade(
                &scene,
                &camera,
                &hits,
                &ShadeOptions::default(),
            ))
        };
        g.bench_function(format!("render_1024_{label}_1thread"), |b| {
            b.iter(|| one.install(render))
        });
        g.bench_function(format!("render_1024_{label}_default_threads"), |b| {
            b.iter(render)
        });
    }
    // Ambient occlusion on top of the default (Bvh2) render: 8 short rays per hit pixel.
    let bvh = SceneBvh::build(&scene);
    let radius = ao::default_radius(scene.aabb().unwrap());
    let render_ao = || {
        let mut hits = bvh.trace(&camera, SIZE, SIZE);
        ao::add_occlusion(&bvh, &mut hits, 8, radius);
        black_box(shade::shade(
            &scene,
            &camera,
            &hits,
            &ShadeOptions::default(),
        ))
    };
    g.bench_function("render_1024_bvh2_ao8_1thread", |b| {
        b.iter(|| one.install(render_ao))
    });
    g.bench_function("render_1024_bvh2_ao8_default_threads", |b| {
        b.iter(render_ao)
    });
    g.finish();
    let hits = SceneBvh::build(&scene).trace(&camera, SIZE, SIZE);
    let covered = hits.hits.iter().filter(|h| h.is_some()).count();
    println!(
        "pixels hitting the sphere: {:.1}%",
        100.0 * covered as f64 / hits.hits.len() as f64
    );
}

/// A shared real asset (when the corpus is there): FK-posed visual meshes, BVH build and a
/// 1024×1024 render on one thread, through the same path as `articheck render`.
fn bench_shared_asset(c: &mut Criterion) {
    use articheck::render::asset::{AssetView, render_view};
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/assets/kitchen-models/12036_refrigerator/mobility.urdf");
    if !path.exists() {
        eprintln!(
            "SKIP: {} not found; shared-asset render bench not run",
            path.display()
        );
        return;
    }
    let asset =
        articheck::model::Asset::load(&path, &articheck::model::LoadOptions::default()).unwrap();
    let view = AssetView::new(&asset).unwrap();
    let scene = view.scene(&view.reference(), &[], &[], 0.01);
    let bounds = scene.aabb().unwrap();
    let camera =
        articheck::render::ViewSpec::preset(articheck::render::Preset::Iso).camera(bounds, 1.0);
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let mut g = c.benchmark_group(format!(
        "refrigerator_{}k_tris",
        scene.triangle_count() / 1000
    ));
    g.sample_size(10);
    g.bench_function("build_bvh2", |b| {
        b.iter(|| black_box(SceneBvh::build(&scene)))
    });
    let bvh = SceneBvh::build(&scene);
    g.bench_function("render_1024_1thread", |b| {
        b.iter(|| one.install(|| black_box(render_view(&scene, &bvh, &camera, SIZE, SIZE, 0))))
    });
    g.finish();
}

criterion_group!(benches, bench, bench_shared_asset);
criterion_main!(benches);
