//! Arbitrary bytes through every mesh decoder. Must never panic.
#![no_main]

use articheck::mesh::{MeshFormat, load_bytes};
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    for (format, name) in [
        (MeshFormat::Obj, "/nonexistent/fuzz/m.obj"),
        (MeshFormat::Stl, "/nonexistent/fuzz/m.stl"),
        (MeshFormat::Collada, "/nonexistent/fuzz/m.dae"),
        (MeshFormat::Gltf, "/nonexistent/fuzz/m.gltf"),
        (MeshFormat::Glb, "/nonexistent/fuzz/m.glb"),
    ] {
        if let Ok(m) = load_bytes(data, format, Path::new(name)) {
            let _ = m.mesh.aabb();
            let _ = m.mesh.area();
        }
    }
});
