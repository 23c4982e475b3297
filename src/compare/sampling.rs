//! Area-uniform random points on a triangle surface, as a pure function of (surface, N, seed).
//!
//! Every paper we compare against samples i.i.d. points with probability proportional to area
//! (trimesh `sample_surface`, pytorch3d `sample_points_from_meshes`); we do the same, with three
//! deliberate differences:
//!
//! * the random numbers come from a counter-based SplitMix64 stream: point `i` uses draws
//!   `4i` .. `4i+3` of the stream for `seed` (alias-table column, alias coin, two barycentric
//!   coordinates), so the result does not depend on how rayon splits the work;
//! * the triangles are put in a canonical order first (each triangle's corners sorted, then
//!   the triangles sorted by a hash of their coordinates, ties by the coordinates), so the
//!   points depend only on the *set of triangles*: reordering faces, rotating a face's
//!   corners, flipping its winding or re-indexing / welding vertices gives bit-identical
//!   points. Triangles are then drawn with a Walker/Vose alias table, O(1) per point. The
//!   canonical order costs about 10 ms per 100k triangles; a consequence is that two
//!   *different* meshes are sampled independently even when they share most triangles, so
//!   their CD includes the noise floor below (as the papers' pipelines do);
//! * triangles with an out-of-range index, a non-finite corner or zero area are skipped, since
//!   they have no surface to sample.
//!
//! **Noise floor.** Two independent samplings of the same surface are not at distance 0: with
//! N points on area A the mean nearest-neighbour distance between the two sets is about
//! `0.5 * sqrt(A / N)` (the 2D Poisson nearest-neighbour law). For the unit sphere at
//! N = 100k that is 0.0056 per direction, which `tests::noise_floor_unit_sphere` measures
//! (measured: accuracy 0.005607, completeness 0.005603, CD 0.005605 with seeds 1 vs 2); for
//! the unit cube (A = 6) it is 0.0039 (measured CD 0.003878). Differences in CD
//! below that floor are sampling noise, not geometry. Comparing an asset with itself uses the
//! same seed on both sides, so the floor does not apply there (CD = 0 exactly).

use crate::mesh::TriMesh;
use glam::Vec3;
use rayon::prelude::*;

/// SplitMix64's increment (2^64 / golden ratio).
const GOLDEN_GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

/// SplitMix64's output function (Steele, Lea & Flood 2014): a bijective 64-bit mixer.
fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Draw number `counter` of the SplitMix64 stream started at `seed`; random access, so the
/// stream can be consumed from any thread in any order.
pub fn splitmix64_at(seed: u64, counter: u64) -> u64 {
    mix64(seed.wrapping_add(counter.wrapping_add(1).wrapping_mul(GOLDEN_GAMMA)))
}

/// A uniform double in [0, 1) from the top 53 bits.
fn unit_interval(bits: u64) -> f64 {
    (bits >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// f32 bits mapped so that unsigned integer order equals numeric order (finite inputs; -0 is
/// folded into +0 so the two zero encodings do not order the same surface differently).
fn ordered_bits(x: f32) -> u32 {
    let b = (x + 0.0).to_bits();
    if b & 0x8000_0000 != 0 {
        !b
    } else {
        b | 0x8000_0000
    }
}

type CornerKey = [u32; 3];

fn corner_key(v: Vec3) -> CornerKey {
    [ordered_bits(v.x), ordered_bits(v.y), ordered_bits(v.z)]
}

/// A sampleable triangle: corners in canonical order (sorted by [`corner_key`]) and its area
/// computed from that order, so that the area's rounding does not depend on the input order.
struct Canonical {
    corners: [Vec3; 3],
    area: f64,
    hash: u64,
}

fn canonical(c: [Vec3; 3]) -> Option<Canonical> {
    if !c.iter().all(|v| v.is_finite()) {
        return None;
    }
    let mut keyed = c.map(|v| (corner_key(v), v));
    // A three-element sorting network: cheaper than a general sort call per triangle.
    for (i, j) in [(0, 1), (1, 2), (0, 1)] {
        if keyed[j].0 < keyed[i].0 {
            keyed.swap(i, j);
        }
    }
    let corners = keyed.map(|k| k.1);
    let [a, b, c] = corners.map(Vec3::as_dvec3);
    let area = 0.5 * (b - a).cross(c - a).length();
    let hash = triangle_hash(&keyed.map(|k| k.0));
    (area > 0.0).then_some(Canonical {
        corners,
        area,
        hash,
    })
}

/// Hash of a canonical triangle: orders triangles independently of the mesh's face order
/// while sorting only 16-byte (hash, index) pairs. Multiply-xor per word and one SplitMix64
/// finish: only the order matters, and ties are broken by the full key anyway.
fn triangle_hash(key: &[CornerKey; 3]) -> u64 {
    let h = key.as_flattened().iter().fold(GOLDEN_GAMMA, |h, &w| {
        (h ^ w as u64)
            .wrapping_mul(0x9FB2_1C65_1E98_DF25)
            .rotate_left(29)
    });
    mix64(h)
}

/// The sampleable triangles of `mesh` in canonical order: by hash, ties by the corner
/// coordinates, so equal hashes cannot reintroduce a face-order dependence.
fn canonical_triangles(mesh: &TriMesh) -> (Vec<Canonical>, Vec<u32>) {
    let tris: Vec<Canonical> = (0..mesh.triangles.len())
        .into_par_iter()
        .filter_map(|i| canonical(mesh.corners(i)?))
        .collect();
    let order = sort_by_hash_then_key(&tris);
    (tris, order)
}

/// Indices of `tris` sorted by (hash, corner key): a counting sort on the top hash bits
/// (about one bucket per triangle, so buckets hold one or two entries), then a comparison
/// sort inside each bucket. The same order as a full comparison sort, several times cheaper.
fn sort_by_hash_then_key(tris: &[Canonical]) -> Vec<u32> {
    let bits = tris.len().next_power_of_two().trailing_zeros().clamp(1, 24);
    let bucket = |t: &Canonical| (t.hash >> (64 - bits)) as usize;
    let mut starts = vec![0usize; (1 << bits) + 1];
    for t in tris {
        starts[bucket(t) + 1] += 1;
    }
    for b in 1..starts.len() {
        starts[b] += starts[b - 1];
    }
    let mut next = starts.clone();
    let mut order = vec![0u32; tris.len()];
    for (i, t) in tris.iter().enumerate() {
        let b = bucket(t);
        order[next[b]] = i as u32;
        next[b] += 1;
    }
    // The corner keys are only computed for the (rare) equal full hashes.
    let cmp = |a: &u32, b: &u32| {
        let (ta, tb) = (&tris[*a as usize], &tris[*b as usize]);
        ta.hash
            .cmp(&tb.hash)
            .then_with(|| ta.corners.map(corner_key).cmp(&tb.corners.map(corner_key)))
    };
    for w in starts.windows(2) {
        if w[1] - w[0] > 1 {
            order[w[0]..w[1]].sort_unstable_by(cmp);
        }
    }
    order
}

/// One column of the alias table, with the triangle it stands for (one cache line per draw).
#[derive(Clone, Copy, Debug)]
struct Column {
    /// Probability of keeping this column's own triangle rather than `alias`.
    keep: f64,
    alias: u32,
    corners: [Vec3; 3],
}

/// The sampling distribution of one surface: Walker/Vose alias table over the canonical
/// triangles, O(1) per draw. Build it once to sample the same surface with several seeds.
#[derive(Clone, Debug)]
pub struct SurfaceSampler {
    columns: Vec<Column>,
    area: f64,
}

impl SurfaceSampler {
    pub fn new(mesh: &TriMesh) -> SurfaceSampler {
        let (tris, order) = canonical_triangles(mesh);
        // A serial sum in canonical order: its rounding is part of the deterministic definition.
        let area: f64 = order.iter().map(|&i| tris[i as usize].area).sum();
        let scale = tris.len() as f64 / area;
        let mut columns: Vec<Column> = order
            .par_iter()
            .enumerate()
            .map(|(k, &i)| Column {
                keep: tris[i as usize].area * scale,
                alias: k as u32,
                corners: tris[i as usize].corners,
            })
            .collect();
        fill_aliases(&mut columns);
        SurfaceSampler { columns, area }
    }

    /// Total sampleable area.
    pub fn area(&self) -> f64 {
        self.area
    }

    /// Number of triangles that carry area.
    pub fn triangle_count(&self) -> usize {
        self.columns.len()
    }

    /// `n` points; empty when the surface has no area.
    pub fn sample(&self, n: usize, seed: u64) -> Vec<Vec3> {
        if self.columns.is_empty() {
            return Vec::new();
        }
        (0..n as u64)
            .into_par_iter()
            .map(|i| self.point(seed, i))
            .collect()
    }

    fn point(&self, seed: u64, i: u64) -> Vec3 {
        // Lemire's multiply-shift maps 64 random bits onto a column without division.
        let col =
            ((splitmix64_at(seed, 4 * i) as u128 * self.columns.len() as u128) >> 64) as usize;
        let column = &self.columns[col];
        let tri = if unit_interval(splitmix64_at(seed, 4 * i + 1)) < column.keep {
            column
        } else {
            &self.columns[column.alias as usize]
        };
        let [a, b, c] = tri.corners.map(Vec3::as_dvec3);
        // Square-root warp of the unit square onto the triangle (Osada et al. 2002): uniform
        // in area without rejection.
        let s = unit_interval(splitmix64_at(seed, 4 * i + 2)).sqrt();
        let r = unit_interval(splitmix64_at(seed, 4 * i + 3));
        let p = a * (1.0 - s) + b * (s * (1.0 - r)) + c * (s * r);
        p.as_vec3()
    }
}

/// Vose's alias construction: pair every under-full column with an over-full one, which
/// gives it the overflow. Deterministic (the work lists are processed in index order).
fn fill_aliases(columns: &mut [Column]) {
    let (mut small, mut large): (Vec<u32>, Vec<u32>) =
        (0..columns.len() as u32).partition(|&i| columns[i as usize].keep < 1.0);
    while let (Some(&s), Some(&l)) = (small.last(), large.last()) {
        small.pop();
        columns[s as usize].alias = l;
        let l_keep = (columns[l as usize].keep + columns[s as usize].keep) - 1.0;
        columns[l as usize].keep = l_keep;
        if l_keep < 1.0 {
            large.pop();
            small.push(l);
        }
    }
    // What is left is full up to rounding.
    for i in small.into_iter().chain(large) {
        columns[i as usize].keep = 1.0;
    }
}

/// `n` area-uniform points on `mesh` for `seed` (see the module docs for the guarantees).
pub fn sample_surface(mesh: &TriMesh, n: usize, seed: u64) -> Vec<Vec3> {
    SurfaceSampler::new(mesh).sample(n, seed)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compare::chamfer::compare_point_sets;
    use crate::compare::shapes;

    #[test]
    fn ordered_bits_follow_numeric_order() {
        let xs = [-3.5f32, -1e-30, -0.0, 0.0, 1e-30, 2.0, f32::MAX];
        for w in xs.windows(2) {
            assert!(ordered_bits(w[0]) <= ordered_bits(w[1]), "{w:?}");
        }
        assert_eq!(ordered_bits(-0.0), ordered_bits(0.0));
    }

    #[test]
    fn same_seed_same_points_different_seed_different_points() {
        let m = shapes::uv_sphere(1.0, 16, 32);
        assert_eq!(sample_surface(&m, 1000, 7), sample_surface(&m, 1000, 7));
        assert_ne!(sample_surface(&m, 1000, 7), sample_surface(&m, 1000, 8));
    }

    #[test]
    fn independent_of_face_order_winding_and_indexing() {
        let m = shapes::uv_sphere(1.0, 12, 24);
        let mut shuffled = m.clone();
        shuffled.triangles.reverse();
        for t in shuffled.triangles.iter_mut().step_by(3) {
            t.swap(0, 1); // flips winding
        }
        for t in shuffled.triangles.iter_mut().skip(1).step_by(3) {
            t.rotate_left(1);
        }
        // Un-indexed copy: every triangle gets its own three vertices.
        let soup = TriMesh {
            vertices: (0..m.triangles.len())
                .flat_map(|i| m.corners(i).unwrap())
                .collect(),
            triangles: (0..m.triangles.len() as u32)
                .map(|i| [3 * i, 3 * i + 1, 3 * i + 2])
                .collect(),
        };
        let reference = sample_surface(&m, 2000, 3);
        assert_eq!(sample_surface(&shuffled, 2000, 3), reference);
        assert_eq!(sample_surface(&soup, 2000, 3), reference);
    }

    #[test]
    fn skips_degenerate_non_finite_and_out_of_range_triangles() {
        let mut m = shapes::unit_square_plate(0.0);
        let clean = sample_surface(&m, 500, 1);
        let n = m.vertices.len() as u32;
        m.vertices.push(Vec3::new(f32::NAN, 0.0, 0.0));
        m.vertices.push(Vec3::new(5.0, 5.0, 5.0));
        m.triangles.push([0, 1, n]); // non-finite corner
        m.triangles.push([0, 0, 1]); // zero area
        m.triangles.push([0, 1, n + 7]); // index out of range
        m.triangles.push([n + 1, n + 1, n + 1]); // a point
        assert_eq!(sample_surface(&m, 500, 1), clean);
        assert!(sample_surface(&TriMesh::default(), 10, 0).is_empty());
    }

    #[test]
    fn points_lie_on_the_surface_and_fill_it_by_area() {
        // Two unit squares at z = 0 and z = 1 with the second split into 8 small triangles:
        // each must get half the points.
        let mut m = shapes::unit_square_plate(0.0);
        m.append(&shapes::subdivided_square_plate(1.0, 2));
        let pts = sample_surface(&m, 20_000, 11);
        assert!(
            pts.iter()
                .all(|p| (0.0..=1.0).contains(&p.x) && (0.0..=1.0).contains(&p.y))
        );
        assert!(pts.iter().all(|p| p.z == 0.0 || p.z == 1.0));
        let top = pts.iter().filter(|p| p.z == 1.0).count() as f64 / pts.len() as f64;
        // Binomial sd at n = 20k is 0.0035; 5 sd.
        assert!((top - 0.5).abs() < 0.018, "top fraction {top}");
        let left = pts.iter().filter(|p| p.x < 0.5).count() as f64 / pts.len() as f64;
        assert!((left - 0.5).abs() < 0.018, "left fraction {left}");
    }

    /// Measures the figure quoted in the module docs.
    #[test]
    fn noise_floor_unit_sphere() {
        let sphere = shapes::uv_sphere(1.0, 256, 512);
        let sampler = SurfaceSampler::new(&sphere);
        let a = sampler.sample(100_000, 1);
        let b = sampler.sample(100_000, 2);
        let m = compare_point_sets(&a, &b, 0.05).unwrap();
        let predicted = 0.5 * (sampler.area() / 100_000.0).sqrt();
        eprintln!(
            "noise floor, unit sphere, N=100k: accuracy {:.6} completeness {:.6} cd {:.6} (0.5*sqrt(A/N) = {predicted:.6})",
            m.accuracy, m.completeness, m.cd
        );
        for d in [m.accuracy, m.completeness] {
            assert!(
                (d - predicted).abs() < 0.05 * predicted,
                "{d} vs {predicted}"
            );
        }
        assert_eq!(m.fscore, 1.0);
    }

    #[test]
    fn noise_floor_unit_cube() {
        let cube = shapes::cuboid(Vec3::ONE, 32);
        let sampler = SurfaceSampler::new(&cube);
        assert!((sampler.area() - 6.0).abs() < 1e-9);
        let m = compare_point_sets(
            &sampler.sample(100_000, 1),
            &sampler.sample(100_000, 2),
            0.05,
        )
        .unwrap();
        let predicted = 0.5 * (6.0f64 / 100_000.0).sqrt();
        eprintln!(
            "noise floor, unit cube, N=100k: cd {:.6} (predicted {predicted:.6})",
            m.cd
        );
        assert!(
            (m.cd - predicted).abs() < 0.05 * predicted,
            "{} vs {predicted}",
            m.cd
        );
    }
}
