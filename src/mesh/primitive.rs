//! URDF primitive geometry (box, cylinder, sphere, capsule) as triangle meshes,
//! centred on the origin with the cylinder/capsule axis along Z, as URDF defines them.
//!
//! All meshes are closed, welded (each position stored once) and wound
//! counter-clockwise seen from outside, so they pass the same topology and
//! orientation checks as a good mesh file.
//!
//! Tessellation: curved surfaces use [`SEGMENTS`] = 32 segments around Z and
//! [`STACKS`] = 16 from pole to pole. The polygons are inscribed, so the volume
//! falls short of the analytic one by about (2π/32)²/6 ≈ 0.64% for a cylinder
//! and ≈ 1.9% for a sphere: well under the tolerance of any collision or
//! bounding check, while keeping a primitive at ~1k triangles so that dozens
//! of them (the fridge asset has 60+ boxes) stay cheap.
use super::TriMesh;
use glam::Vec3;
use std::f32::consts::PI;

/// Segments around the Z axis for curved primitives.
pub const SEGMENTS: usize = 32;
/// Latitude bands from pole to pole for spheres (and capsule end caps together); even,
/// so a capsule splits cleanly at the equator.
pub const STACKS: usize = 16;

/// An axis-aligned box with full edge lengths `size` (URDF `<box size>`).
pub fn cuboid(size: Vec3) -> TriMesh {
    let h = size * 0.5;
    let vertices = (0..8)
        .map(|i| Vec3::new(sign(i & 1) * h.x, sign(i & 2) * h.y, sign(i & 4) * h.z))
        .collect();
    // Corner index bits: 1 = +x, 2 = +y, 4 = +z. Each face is listed CCW from outside.
    let faces: [[u32; 4]; 6] = [
        [0, 2, 3, 1], // -z
        [4, 5, 7, 6], // +z
        [0, 1, 5, 4], // -y
        [2, 6, 7, 3], // +y
        [0, 4, 6, 2], // -x
        [1, 3, 7, 5], // +x
    ];
    let triangles = faces
        .iter()
        .flat_map(|&[a, b, c, d]| [[a, b, c], [a, c, d]])
        .collect();
    TriMesh {
        vertices,
        triangles,
    }
}

fn sign(bit: usize) -> f32 {
    if bit != 0 { 1.0 } else { -1.0 }
}

/// A cylinder of `radius` whose axis is Z, spanning z in [-length/2, length/2].
pub fn cylinder(radius: f32, length: f32) -> TriMesh {
    let h = 0.5 * length;
    lathe(&[(radius, h), (radius, -h)], h, -h)
}

/// A sphere of `radius`, as a UV sphere with poles on the Z axis.
pub fn sphere(radius: f32) -> TriMesh {
    let rings: Vec<(f32, f32)> = (1..STACKS).map(|i| polar_ring(radius, i, 0.0)).collect();
    lathe(&rings, radius, -radius)
}

/// A capsule: a cylinder of `radius` and `length` (the straight part, as in
/// SDF and parry) with hemispherical caps, so it spans z in [-(length/2 + radius), length/2 + radius].
pub fn capsule(radius: f32, length: f32) -> TriMesh {
    let h = 0.5 * length.max(0.0);
    let half = STACKS / 2;
    let mut rings: Vec<(f32, f32)> = (1..=half).map(|i| polar_ring(radius, i, h)).collect();
    // With no straight part the two equator rings would coincide and leave zero-area triangles.
    let lower_start = if h > 0.0 { half } else { half + 1 };
    rings.extend((lower_start..STACKS).map(|i| polar_ring(radius, i, -h)));
    lathe(&rings, h + radius, -h - radius)
}

/// Ring `i` of a UV sphere (polar angle i·π/STACKS), shifted by `dz` along Z.
fn polar_ring(radius: f32, i: usize, dz: f32) -> (f32, f32) {
    let theta = PI * i as f32 / STACKS as f32;
    (radius * theta.sin(), radius * theta.cos() + dz)
}

/// A closed surface of revolution about Z: a top pole vertex at `z_top`, the
/// given rings `(radius, z)` from top to bottom, and a bottom pole at `z_bottom`.
fn lathe(rings: &[(f32, f32)], z_top: f32, z_bottom: f32) -> TriMesh {
    let n = SEGMENTS as u32;
    let mut vertices = vec![Vec3::new(0.0, 0.0, z_top)];
    for &(r, z) in rings {
        vertices.extend((0..SEGMENTS).map(|j| {
            let a = 2.0 * PI * j as f32 / SEGMENTS as f32;
            Vec3::new(r * a.cos(), r * a.sin(), z)
        }));
    }
    let bottom = vertices.len() as u32;
    vertices.push(Vec3::new(0.0, 0.0, z_bottom));

    let ring = |k: usize, j: u32| 1 + k as u32 * n + j % n;
    let mut triangles = Vec::with_capacity(2 * SEGMENTS * rings.len());
    for j in 0..n {
        triangles.push([0, ring(0, j), ring(0, j + 1)]);
    }
    for k in 0..rings.len().saturating_sub(1) {
        for j in 0..n {
            let (a0, a1, b0, b1) = (
                ring(k, j),
                ring(k, j + 1),
                ring(k + 1, j),
                ring(k + 1, j + 1),
            );
            triangles.push([a0, b0, b1]);
            triangles.push([a0, b1, a1]);
        }
    }
    let last = rings.len() - 1;
    for j in 0..n {
        triangles.push([bottom, ring(last, j + 1), ring(last, j)]);
    }
    TriMesh {
        vertices,
        triangles,
    }
}

/// A UV sphere centred at the origin: `stacks` latitude bands, `slices` longitude sectors,
/// `2 * slices * (stacks - 1)` triangles. Vertices lie exactly on the sphere (to f32), so the
/// surface is inscribed: its area is slightly below 4πr².
pub fn uv_sphere(radius: f32, stacks: u32, slices: u32) -> TriMesh {
    let (stacks, slices) = (stacks.max(2), slices.max(3));
    let mut vertices = vec![Vec3::new(0.0, 0.0, radius)];
    for i in 1..stacks {
        let theta = std::f64::consts::PI * i as f64 / stacks as f64;
        for j in 0..slices {
            let phi = std::f64::consts::TAU * j as f64 / slices as f64;
            let v = [
                theta.sin() * phi.cos(),
                theta.sin() * phi.sin(),
                theta.cos(),
            ];
            vertices.push(Vec3::new(v[0] as f32, v[1] as f32, v[2] as f32) * radius);
        }
    }
    vertices.push(Vec3::new(0.0, 0.0, -radius));
    let ring = |i: u32, j: u32| 1 + (i - 1) * slices + j % slices;
    let south = vertices.len() as u32 - 1;
    let mut triangles = Vec::new();
    for j in 0..slices {
        triangles.push([0, ring(1, j), ring(1, j + 1)]);
        triangles.push([south, ring(stacks - 1, j + 1), ring(stacks - 1, j)]);
    }
    for i in 1..stacks - 1 {
        for j in 0..slices {
            let (a, b, c, d) = (
                ring(i, j),
                ring(i, j + 1),
                ring(i + 1, j),
                ring(i + 1, j + 1),
            );
            triangles.push([a, c, d]);
            triangles.push([a, d, b]);
        }
    }
    TriMesh {
        vertices,
        triangles,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    /// Closed and consistently oriented: every directed edge appears exactly once
    /// and its reverse exactly once.
    fn assert_closed_oriented(m: &TriMesh) {
        let mut directed: HashMap<(u32, u32), usize> = HashMap::new();
        for t in &m.triangles {
            for k in 0..3 {
                *directed.entry((t[k], t[(k + 1) % 3])).or_default() += 1;
            }
        }
        for (&(a, b), &count) in &directed {
            assert_eq!(
                count, 1,
                "edge {a}->{b} used {count} times in one direction"
            );
            assert_eq!(
                directed.get(&(b, a)),
                Some(&1),
                "edge {a}-{b} is a boundary"
            );
        }
        assert_eq!(
            super::super::weld_vertices(m).vertices.len(),
            m.vertices.len(),
            "not welded"
        );
    }

    fn signed_volume(m: &TriMesh) -> f64 {
        (0..m.triangles.len())
            .filter_map(|i| m.corners(i))
            .map(|[a, b, c]| a.as_dvec3().dot(b.as_dvec3().cross(c.as_dvec3())) / 6.0)
            .sum()
    }

    fn assert_volume(m: &TriMesh, analytic: f64, rel_tol: f64) {
        let v = signed_volume(m);
        assert!(v > 0.0, "inward-facing: volume {v}");
        assert!(
            ((v - analytic) / analytic).abs() <= rel_tol,
            "volume {v} vs analytic {analytic}"
        );
    }

    #[test]
    fn cuboid_is_exact() {
        let m = cuboid(Vec3::new(1.0, 2.0, 3.0));
        assert_eq!((m.vertices.len(), m.triangles.len()), (8, 12));
        assert_closed_oriented(&m);
        assert_volume(&m, 6.0, 1e-6);
        assert_eq!(
            m.aabb(),
            Some((Vec3::new(-0.5, -1.0, -1.5), Vec3::new(0.5, 1.0, 1.5)))
        );
    }

    #[test]
    fn cylinder_within_tessellation_error() {
        let m = cylinder(0.5, 2.0);
        assert_closed_oriented(&m);
        // Inscribed 32-gon: area factor sin(2π/32)/(2π/32) = 0.99359.
        let analytic = std::f64::consts::PI * 0.25 * 2.0;
        assert_volume(&m, analytic, 0.0065);
        assert_eq!(m.aabb().unwrap().1.z, 1.0);
    }

    #[test]
    fn sphere_within_tessellation_error() {
        let m = sphere(2.0);
        assert_closed_oriented(&m);
        assert_volume(&m, 4.0 / 3.0 * std::f64::consts::PI * 8.0, 0.025);
    }

    #[test]
    fn capsule_within_tessellation_error() {
        for length in [0.0f32, 1.0] {
            let m = capsule(0.5, length);
            assert_closed_oriented(&m);
            let r = 0.5f64;
            let analytic = std::f64::consts::PI * r * r * (length as f64 + 4.0 / 3.0 * r);
            assert_volume(&m, analytic, 0.025);
            assert!((m.aabb().unwrap().1.z - (length / 2.0 + 0.5)).abs() < 1e-6);
        }
    }
}
