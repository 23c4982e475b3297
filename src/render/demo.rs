//! Generated geometry for tests, benches and the example picture: boxes, spheres and a small
//! cabinet scene. Kept in the library so the bench and the CLI self-check share it.

use super::scene::{PartStyle, Scene};
use crate::mesh::TriMesh;
use glam::{Affine3A, Quat, Vec3};

/// An axis-aligned box with outward-facing (counter-clockwise seen from outside) triangles,
/// 4 vertices per face so every face is flat-shaded on its own.
pub fn box_mesh(lo: Vec3, hi: Vec3) -> TriMesh {
    let mut mesh = TriMesh::default();
    for axis in 0..3 {
        for side in [0.0f32, 1.0] {
            let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
            let corner = |a: f32, b: f32| {
                let mut p = [0.0f32; 3];
                p[axis] = side;
                p[u] = a;
                p[v] = b;
                lo + (hi - lo) * Vec3::from_array(p)
            };
            let base = mesh.vertices.len() as u32;
            mesh.vertices.extend([
                corner(0.0, 0.0),
                corner(1.0, 0.0),
                corner(1.0, 1.0),
                corner(0.0, 1.0),
            ]);
            // e_u × e_v = +e_axis, so the order is already outward on the high side only.
            let quad = if side == 1.0 {
                [0, 1, 2, 0, 2, 3]
            } else {
                [0, 2, 1, 0, 3, 2]
            };
            mesh.triangles.extend(
                quad.chunks(3)
                    .map(|t| [base + t[0], base + t[1], base + t[2]]),
            );
        }
    }
    mesh
}

/// A UV sphere with `2 · segments · (rings − 1)` triangles (poles are fans), outward winding.
/// `segments = 1000, rings = 500` gives about one million triangles.
pub fn uv_sphere(center: Vec3, radius: f32, segments: u32, rings: u32) -> TriMesh {
    crate::mesh::primitive::uv_sphere(radius, rings, segments)
        .transformed(&glam::Affine3A::from_translation(center))
}

/// A 0.4 × 0.6 × 0.8 m cabinet (front facing +X) with its door swung open by
/// `door_angle_deg` about a vertical hinge at the front-left edge, a highlighted shelf
/// and a contact marker on the hinge.
pub fn cabinet_scene(door_angle_deg: f32) -> Scene {
    let t = 0.02;
    let (dx, wy, hz) = (0.4, 0.6, 0.8);
    let (lo, hi) = (
        Vec3::new(-dx / 2.0, -wy / 2.0, 0.0),
        Vec3::new(dx / 2.0, wy / 2.0, hz),
    );
    let mut body = TriMesh::default();
    body.append(&box_mesh(lo, Vec3::new(lo.x + t, hi.y, hi.z))); // back
    body.append(&box_mesh(lo, Vec3::new(hi.x, lo.y + t, hi.z))); // right side
    body.append(&box_mesh(Vec3::new(lo.x, hi.y - t, lo.z), hi)); // left side
    body.append(&box_mesh(lo, Vec3::new(hi.x, hi.y, lo.z + t))); // bottom
    body.append(&box_mesh(Vec3::new(lo.x, lo.y, hi.z - t), hi)); // top
    let shelf = box_mesh(
        Vec3::new(lo.x + t, lo.y + t, 0.39),
        Vec3::new(hi.x - 0.03, hi.y - t, 0.41),
    );
    let hinge = Vec3::new(hi.x, hi.y, 0.0);
    let door_local = box_mesh(Vec3::new(0.0, -wy, t), Vec3::new(t, 0.0, hz - t));
    // The door extends along −Y from the hinge; a positive angle about +Z swings its free
    // edge out towards +X, away from the iso camera so the interior shows.
    let pose = Affine3A::from_rotation_translation(
        Quat::from_rotation_z(door_angle_deg.to_radians()),
        hinge,
    );
    Scene::new()
        .with_part("body", body, PartStyle::Static)
        .with_part("shelf", shelf, PartStyle::Highlight)
        .with_part("door", door_local.transformed(&pose), PartStyle::Moving)
        .with_marker(hinge + Vec3::new(0.0, 0.0, hz / 2.0), 0.015)
}
