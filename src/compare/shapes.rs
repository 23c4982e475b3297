//! Surfaces with known geometry (sphere, cube, square plates) for tests and benches, where an
//! exact answer is needed to check the metrics against.

use crate::mesh::TriMesh;
use glam::Vec3;

pub use crate::mesh::primitive::uv_sphere;

/// The unit square `[0,1]²` at height `z`, normal +z, as two triangles.
pub fn unit_square_plate(z: f32) -> TriMesh {
    subdivided_square_plate(z, 1)
}

/// The unit square `[0,1]²` at height `z` as a `k`×`k` grid (2k² triangles).
pub fn subdivided_square_plate(z: f32, k: u32) -> TriMesh {
    grid_face(k, |u, v| Vec3::new(u, v, z))
}

/// An axis-aligned box [0, size] with each face a `k`×`k` grid (12k² triangles).
pub fn cuboid(size: Vec3, k: u32) -> TriMesh {
    let mut m = TriMesh::default();
    let (sx, sy, sz) = (size.x, size.y, size.z);
    m.append(&grid_face(k, |u, v| Vec3::new(0.0, v * sy, u * sz)));
    m.append(&grid_face(k, |u, v| Vec3::new(sx, u * sy, v * sz)));
    m.append(&grid_face(k, |u, v| Vec3::new(u * sx, 0.0, v * sz)));
    m.append(&grid_face(k, |u, v| Vec3::new(v * sx, sy, u * sz)));
    m.append(&grid_face(k, |u, v| Vec3::new(v * sx, u * sy, 0.0)));
    m.append(&grid_face(k, |u, v| Vec3::new(u * sx, v * sy, sz)));
    m
}

/// A `k`×`k` grid over the unit (u, v) square mapped through `at`.
fn grid_face(k: u32, at: impl Fn(f32, f32) -> Vec3) -> TriMesh {
    let k = k.max(1);
    let mut vertices = Vec::new();
    for i in 0..=k {
        for j in 0..=k {
            vertices.push(at(i as f32 / k as f32, j as f32 / k as f32));
        }
    }
    let id = |i: u32, j: u32| i * (k + 1) + j;
    let mut triangles = Vec::new();
    for i in 0..k {
        for j in 0..k {
            triangles.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            triangles.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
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

    #[test]
    fn areas_are_right() {
        assert!((cuboid(Vec3::new(1.0, 2.0, 3.0), 3).area() - 22.0).abs() < 1e-5);
        assert!((subdivided_square_plate(0.5, 4).area() - 1.0).abs() < 1e-6);
        let s = uv_sphere(1.0, 64, 128);
        assert_eq!(s.triangle_count(), 2 * 128 * 63);
        assert!((s.area() - 4.0 * std::f64::consts::PI).abs() < 0.01);
    }
}
