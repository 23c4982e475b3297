//! URDF primitive geometry (box, cylinder, sphere) as triangle meshes.
use super::TriMesh;

pub fn cuboid(_size: glam::Vec3) -> TriMesh {
    TriMesh::default()
}
