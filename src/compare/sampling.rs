//! Area-uniform random points on a triangle surface, as a pure function of (surface, N, seed).
//!
//! Every paper we compare against samples i.i.d. points with probability proportional to area
//! (trimesh `sample_surface`, pytorch3d `sample_points_from_meshes`); we do the same, with three
//! deliberate differences:
//!
//! * the random numbers come from a counter-based SplitMix64 stream: point `i` uses the draws
//!   number `3i`, `3i+1`, `3i+2` of the stream for `seed`, so the result does not depend on
//!   how rayon splits the work;
//! * the triangles are put in a canonical order first (corners sorted, then triangles sorted by
//!   their corner coordinates), so the points depend only on the *set of triangles*: reordering
//!   faces, rotating a face's corners, flipping its winding or re-indexing / welding vertices
//!   gives bit-identical points;
//! * triangles with an out-of-range index, a non-finite corner or zero area are skipped, since
//!   they have no surface to sample.
//!
//! **Noise floor.** Two independent samplings of the same surface are not at distance 0: with
//! N points on area A the mean nearest-neighbour distance between the two sets is about
//! `0.5 * sqrt(A / N)` (the 2D Poisson nearest-neighbour law). For the unit sphere at
//! N = 100k that is 0.0056 per direction, which `tests::noise_floor_unit_sphere` measures
//! (measured: accuracy 0.005612, completeness 0.005591, CD 0.005602 with seeds 1 vs 2); for
//! the unit cube (A = 6) it is 0.0039 (measured CD 0.003874). Differences in CD
//! below that floor are sampling noise, not geometry. Comparing an asset with itself uses the
//! same seed on both sides, so the floor does not apply there (CD = 0 exactly).

use crate::mesh::TriMesh;
use glam::{DVec3, Vec3};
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

fn from_ordered_bits(b: u32) -> f32 {
    f32::from_bits(if b & 0x8000_0000 != 0 {
        b & 0x7FFF_FFFF
    } else {
        !b
    })
}

type CornerKey = [u32; 3];

fn corner_key(v: Vec3) -> CornerKey {
    [ordered_bits(v.x), ordered_bits(v.y), ordered_bits(v.z)]
}

fn corner_from_key(k: CornerKey) -> DVec3 {
    DVec3::new(
        from_ordered_bits(k[0]) as f64,
        from_ordered_bits(k[1]) as f64,
        from_ordered_bits(k[2]) as f64,
    )
}

/// The sampleable triangles of `mesh`, each with its corners sorted, the list sorted.
fn canonical_triangles(mesh: &TriMesh) -> Vec<[CornerKey; 3]> {
    let mut tris: Vec<[CornerKey; 3]> = (0..mesh.triangles.len())
        .into_par_iter()
        .filter_map(|i| mesh.corners(i))
        .filter(|c| c.iter().all(|v| v.is_finite()))
        .map(|c| {
            let mut t = c.map(corner_key);
            t.sort_unstable();
            t
        })
        .filter(|t| triangle_area(t) > 0.0)
        .collect();
    tris.par_sort_unstable();
    tris
}

fn triangle_area(t: &[CornerKey; 3]) -> f64 {
    let [a, b, c] = t.map(corner_from_key);
    0.5 * (b - a).cross(c - a).length()
}

/// The sampling distribution of one surface: canonical triangles and their cumulative areas.
/// Build it once to sample the same surface with several seeds.
#[derive(Clone, Debug)]
pub struct SurfaceSampler {
    corners: Vec<[DVec3; 3]>,
    cumulative_area: Vec<f64>,
}

impl SurfaceSampler {
    pub fn new(mesh: &TriMesh) -> SurfaceSampler {
        let canonical = canonical_triangles(mesh);
        let corners: Vec<[DVec3; 3]> = canonical.iter().map(|t| t.map(corner_from_key)).collect();
        // A serial prefix sum: its rounding is part of the deterministic definition.
        let mut total = 0.0;
        let cumulative_area = canonical
            .iter()
            .map(|t| {
                total += triangle_area(t);
                total
            })
            .collect();
        SurfaceSampler {
            corners,
            cumulative_area,
        }
    }

    /// Total sampleable area.
    pub fn area(&self) -> f64 {
        self.cumulative_area.last().copied().unwrap_or(0.0)
    }

    /// Number of triangles that carry area.
    pub fn triangle_count(&self) -> usize {
        self.corners.len()
    }

    /// `n` points; empty when the surface has no area.
    pub fn sample(&self, n: usize, seed: u64) -> Vec<Vec3> {
        if self.corners.is_empty() {
            return Vec::new();
        }
        (0..n as u64)
            .into_par_iter()
            .map(|i| self.point(seed, i))
            .collect()
    }

    fn point(&self, seed: u64, i: u64) -> Vec3 {
        let pick = unit_interval(splitmix64_at(seed, 3 * i)) * self.area();
        let t = self
            .cumulative_area
            .partition_point(|&c| c <= pick)
            .min(self.corners.len() - 1);
        let [a, b, c] = self.corners[t];
        // Square-root warp of the unit square onto the triangle (Osada et al. 2002): uniform
        // in area without rejection.
        let s = unit_interval(splitmix64_at(seed, 3 * i + 1)).sqrt();
        let r = unit_interval(splitmix64_at(seed, 3 * i + 2));
        let p = a * (1.0 - s) + b * (s * (1.0 - r)) + c * (s * r);
        p.as_vec3()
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
    fn ordered_bits_round_trip_and_order() {
        let xs = [-3.5f32, -1e-30, -0.0, 0.0, 1e-30, 2.0, f32::MAX];
        for w in xs.windows(2) {
            assert!(ordered_bits(w[0]) <= ordered_bits(w[1]), "{w:?}");
        }
        for x in xs {
            assert_eq!(from_ordered_bits(ordered_bits(x)), x + 0.0);
        }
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
