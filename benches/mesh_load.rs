//! Load throughput per mesh format: the biggest shared-asset file of each format
//! (skipped when `../shared/assets` is absent) plus generated ~1M-triangle
//! binary STL and OBJ grids.
use articheck::mesh::{self, MeshFormat};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::fmt::Write as _;
use std::hint::black_box;
use std::path::{Path, PathBuf};

/// 708² quads = 1,002,528 triangles.
const GRID: u32 = 708;

fn biggest_per_format(dir: &Path, best: &mut Vec<(MeshFormat, u64, PathBuf)>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for path in entries.flatten().map(|e| e.path()) {
        if path.is_dir() {
            biggest_per_format(&path, best);
            continue;
        }
        let (Some(format), Ok(meta)) = (MeshFormat::from_path(&path), path.metadata()) else {
            continue;
        };
        match best.iter_mut().find(|(f, _, _)| *f == format) {
            Some(entry) if entry.1 >= meta.len() => {}
            Some(entry) => *entry = (format, meta.len(), path),
            None => best.push((format, meta.len(), path)),
        }
    }
}

fn grid_vertex(i: u32, j: u32) -> [f32; 3] {
    let (x, y) = (i as f32 / GRID as f32, j as f32 / GRID as f32);
    [x, y, 0.1 * (7.0 * x).sin() * (5.0 * y).cos()]
}

fn grid_quads() -> impl Iterator<Item = [(u32, u32); 4]> {
    (0..GRID).flat_map(|i| (0..GRID).map(move |j| [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)]))
}

fn write_stl(path: &Path) {
    let mut out = vec![0u8; 80];
    out.extend_from_slice(&(2 * GRID * GRID).to_le_bytes());
    for [a, b, c, d] in grid_quads() {
        for tri in [[a, b, c], [a, c, d]] {
            out.extend_from_slice(&[0; 12]);
            for (i, j) in tri {
                grid_vertex(i, j)
                    .iter()
                    .for_each(|x| out.extend_from_slice(&x.to_le_bytes()));
            }
            out.extend_from_slice(&[0; 2]);
        }
    }
    std::fs::write(path, out).unwrap();
}

fn write_obj(path: &Path) {
    let mut s = String::with_capacity(48 << 20);
    for i in 0..=GRID {
        for j in 0..=GRID {
            let [x, y, z] = grid_vertex(i, j);
            writeln!(s, "v {x:.6} {y:.6} {z:.6}").unwrap();
        }
    }
    let index = |(i, j): (u32, u32)| i * (GRID + 1) + j + 1;
    for [a, b, c, d] in grid_quads() {
        writeln!(
            s,
            "f {} {} {}\nf {} {} {}",
            index(a),
            index(b),
            index(c),
            index(a),
            index(c),
            index(d)
        )
        .unwrap();
    }
    std::fs::write(path, s).unwrap();
}

fn bench_file(c: &mut Criterion, label: &str, path: &Path) {
    let triangles = mesh::load(path)
        .expect("bench input loads")
        .mesh
        .triangle_count();
    let bytes = std::fs::read(path).unwrap();
    let mut group = c.benchmark_group("mesh_load");
    group.throughput(Throughput::Elements(triangles as u64));
    if triangles > 100_000 {
        group.sample_size(10);
    }
    println!(
        "{label}: {} ({triangles} triangles, {} bytes)",
        path.display(),
        bytes.len()
    );
    let format = MeshFormat::from_path(path).unwrap();
    group.bench_function(label, |b| {
        b.iter(|| mesh::load_bytes(black_box(&bytes), format, path).unwrap())
    });
    group.finish();
}

fn mesh_load(c: &mut Criterion) {
    let assets = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/assets");
    let mut best = Vec::new();
    biggest_per_format(&assets, &mut best);
    if best.is_empty() {
        eprintln!(
            "SKIP: no shared assets at {}; only generated meshes benchmarked",
            assets.display()
        );
    }
    best.sort_by_key(|(f, _, _)| f.name());
    for (format, _, path) in &best {
        bench_file(c, &format!("shared {}", format.name()), path);
    }
    let dir = tempfile::tempdir().unwrap();
    let (stl, obj) = (dir.path().join("grid.stl"), dir.path().join("grid.obj"));
    write_stl(&stl);
    write_obj(&obj);
    bench_file(c, "generated 1M STL", &stl);
    bench_file(c, "generated 1M OBJ", &obj);
}

criterion_group!(benches, mesh_load);
criterion_main!(benches);
