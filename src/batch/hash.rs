//! Content hashes: what `--resume` keys results by.
//!
//! The hash covers the URDF's bytes and the bytes of every mesh file it
//! references (resolved the way the loader resolves them), in the order they
//! appear, so editing the URDF or any of its meshes changes it. Files a mesh
//! refers to in turn (an `.mtl` beside an `.obj`, a `.bin` beside a `.gltf`)
//! are not followed. A missing mesh hashes as "missing", so the asset is
//! re-checked once the file appears.

use crate::model::LoadOptions;
use crate::model::urdf::{self, Geometry};
use crate::pipeline::CheckOptions;
use std::path::Path;

/// Hex BLAKE3 of the URDF and its meshes; `None` when the URDF cannot be read.
pub fn content_hash(path: &Path, load: &LoadOptions) -> Option<String> {
    let bytes = std::fs::read(path).ok()?;
    let mut h = blake3::Hasher::new();
    let mut part = |tag: &[u8], data: &[u8]| {
        h.update(&(tag.len() as u64).to_le_bytes());
        h.update(tag);
        h.update(&(data.len() as u64).to_le_bytes());
        h.update(data);
    };
    part(b"urdf", &bytes);
    let text = String::from_utf8_lossy(&bytes);
    let (robot, _) = urdf::parse(&text);
    let urdf_dir = path.parent().unwrap_or(Path::new(""));
    if let Some(robot) = robot {
        let elements = robot
            .links
            .iter()
            .flat_map(|l| l.visuals.iter().chain(&l.collisions));
        let mut seen = std::collections::HashSet::new();
        for el in elements {
            let Some(Geometry::Mesh { filename, .. }) = &el.geometry else {
                continue;
            };
            if !seen.insert(filename.clone()) {
                continue;
            }
            match load.packages.resolve(filename, urdf_dir) {
                Ok(p) => match std::fs::read(&p) {
                    Ok(data) => part(filename.as_bytes(), &data),
                    Err(_) => part(filename.as_bytes(), b"missing"),
                },
                Err(_) => part(filename.as_bytes(), b"unresolved"),
            }
        }
    }
    Some(h.finalize().to_hex().to_string())
}

/// The settings that change a result (tool version, sweep, gate, sandbox).
/// `--resume` re-checks an asset whose stored result was made under others.
/// `--package` mappings are not part of it: they are covered by the mesh bytes.
pub fn config_fingerprint(options: &CheckOptions) -> String {
    let sweep = match &options.sweep {
        None => "no-sweep".to_string(),
        Some(s) => format!(
            "sweep tol={:?} step={:?} max={}",
            s.tolerance, s.step, s.max_samples
        ),
    };
    let text = format!(
        "articheck {} | {sweep} | fail_at={} | sandbox={} | root={:?}",
        env!("CARGO_PKG_VERSION"),
        options.gate.fail_at.name(),
        options.load.sandbox,
        options.load.asset_root,
    );
    blake3::hash(text.as_bytes()).to_hex()[..16].to_string()
}
