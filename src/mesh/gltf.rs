use super::{LoadedMesh, MeshError, MeshErrorKind};
use std::path::Path;

pub fn load(_bytes: &[u8], path: &Path) -> Result<LoadedMesh, MeshError> {
    Err(MeshError { path: path.to_path_buf(), kind: MeshErrorKind::Unsupported("gltf loader not written yet".into()) })
}
