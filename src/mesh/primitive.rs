//! URDF primitive geometry (box, cylinder, sphere) as triangle meshes.
use super::TriMesh;

pub fn cuboid(_size: glam::Vec3) -> TriMesh {
    TriMesh::default()
}

pub fn cylinder(_radius: f32, _length: f32) -> TriMesh {
    TriMesh::default()
}

pub fn sphere(_radius: f32) -> TriMesh {
    TriMesh::default()
}

pub fn capsule(_radius: f32, _length: f32) -> TriMesh {
    TriMesh::default()
}
