//! Chamfer / F-score pipeline at the papers' scale: 100k points per surface on ~100k-triangle
//! meshes (UV spheres of radius 1 and 1.02, 99,904 triangles each, the peer's self-test shapes).
//! Compare with `/work/shared/peers/chamfer.py` on the same spheres (sample + build + query).

use articheck::compare::chamfer::{compare_surfaces, directional_distances};
use articheck::compare::nearest::NearestIndex;
use articheck::compare::sampling::SurfaceSampler;
use articheck::compare::shapes;
use criterion::{Criterion, criterion_group, criterion_main};
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use std::hint::black_box;

const N: usize = 100_000;

fn bench(c: &mut Criterion) {
    let a = shapes::uv_sphere(1.0, 224, 224);
    let b = shapes::uv_sphere(1.02, 224, 224);
    let pa = SurfaceSampler::new(&a).sample(N, 0);
    let pb = SurfaceSampler::new(&b).sample(N, 0);

    let mut g = c.benchmark_group("chamfer_100k");
    g.sample_size(20);
    g.bench_function("sample_2x100k", |bch| {
        bch.iter(|| {
            let sa = SurfaceSampler::new(black_box(&a)).sample(N, 0);
            let sb = SurfaceSampler::new(black_box(&b)).sample(N, 0);
            (sa, sb)
        })
    });
    g.bench_function("build_2_trees", |bch| {
        bch.iter(|| rayon::join(|| NearestIndex::new(&pa), || NearestIndex::new(&pb)))
    });
    g.bench_function("nn_both_ways_incl_build", |bch| {
        bch.iter(|| directional_distances(black_box(&pa), black_box(&pb)).unwrap())
    });
    g.bench_function("full_cd_f_incl_sampling", |bch| {
        bch.iter(|| compare_surfaces(black_box(&a), black_box(&b), N, 0, 0.05).unwrap())
    });
    // Reference point: kiddo's exact nearest_one, single thread, both ways incl. build.
    let fa: Vec<[f32; 3]> = pa.iter().map(|p| p.to_array()).collect();
    let fb: Vec<[f32; 3]> = pb.iter().map(|p| p.to_array()).collect();
    g.bench_function("kiddo_nn_both_ways_single_thread", |bch| {
        bch.iter(|| {
            let ta: ImmutableKdTree<f32, 3> = ImmutableKdTree::new_from_slice(&fa).unwrap();
            let tb: ImmutableKdTree<f32, 3> = ImmutableKdTree::new_from_slice(&fb).unwrap();
            let s1: f32 = fa
                .iter()
                .map(|p| {
                    tb.query(p)
                        .nearest_one::<SquaredEuclidean<f32>>()
                        .execute()
                        .distance
                })
                .sum();
            let s2: f32 = fb
                .iter()
                .map(|p| {
                    ta.query(p)
                        .nearest_one::<SquaredEuclidean<f32>>()
                        .execute()
                        .distance
                })
                .sum();
            s1 + s2
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
