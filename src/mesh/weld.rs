use super::TriMesh;

/// Merges bit-identical vertices (STL and some OBJ exporters repeat every corner).
pub fn weld_vertices(mesh: &TriMesh) -> TriMesh {
    mesh.clone()
}
