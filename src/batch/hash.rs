//! Content hashes: what `--resume` keys results by.
//!
//! The hash covers the URDF's bytes, the bytes of every mesh file it
//! references (resolved the way the loader resolves them) in the order they
//! appear, and the files those meshes read geometry from (a `.gltf`'s external
//! `.bin` buffers), so editing any of them changes it. An OBJ's `.mtl` is left
//! out on purpose: materials change no result. A missing file hashes as
//! "missing", so the asset is re-checked once the file appears.

use crate::model::LoadOptions;
use crate::model::urdf;
use crate::pipeline::CheckOptions;
use std::path::Path;

/// Hex BLAKE3 of the URDF and its meshes; `None` when the URDF cannot be read.
pub fn content_hash(path: &Path, load: &LoadOptions) -> Option<String> {
    let bytes = std::fs::read(path).ok()?;
    let mut h = blake3::Hasher::new();
    part(&mut h, b"urdf", &bytes);
    let text = String::from_utf8_lossy(&bytes);
    let urdf_dir = path.parent().unwrap_or(Path::new(""));
    let mut seen = std::collections::HashSet::new();
    for filename in mesh_filenames(&text) {
        let filename = filename.as_str();
        if !seen.insert(filename.to_string()) {
            continue;
        }
        let Ok(p) = load.packages.resolve(filename, urdf_dir) else {
            part(&mut h, filename.as_bytes(), b"unresolved");
            continue;
        };
        let format = crate::mesh::MeshFormat::from_path(&p);
        if !matches!(
            format,
            Some(crate::mesh::MeshFormat::Gltf | crate::mesh::MeshFormat::Glb)
        ) {
            // Streamed: a mesh refused by --max-triangles from its header is never
            // read whole, and hashing it must not read it whole either.
            if !part_from_file(&mut h, filename.as_bytes(), &p) {
                part(&mut h, filename.as_bytes(), b"missing");
            }
            continue;
        }
        // A glTF's JSON names the buffers it reads, so it is read whole.
        let Ok(data) = std::fs::read(&p) else {
            part(&mut h, filename.as_bytes(), b"missing");
            continue;
        };
        part(&mut h, filename.as_bytes(), &data);
        let side = format
            .map(|f| crate::mesh::geometry_side_files(&data, f, &p))
            .unwrap_or_default();
        for file in side {
            // Named relative to its mesh, so a moved dataset keeps its hashes.
            let dir = p.parent().unwrap_or(Path::new(""));
            let rel = file.strip_prefix(dir).unwrap_or(&file);
            let tag = format!("{filename}#{}", rel.display());
            if !part_from_file(&mut h, tag.as_bytes(), &file) {
                part(&mut h, tag.as_bytes(), b"missing");
            }
        }
    }
    Some(h.finalize().to_hex().to_string())
}

/// One tagged, length-prefixed part of the hash.
fn part(h: &mut blake3::Hasher, tag: &[u8], data: &[u8]) {
    h.update(&(tag.len() as u64).to_le_bytes());
    h.update(tag);
    h.update(&(data.len() as u64).to_le_bytes());
    h.update(data);
}

/// [`part`] with the file's bytes read in pieces (the same hash as reading it
/// whole); `false`, with nothing hashed, when it cannot be opened.
fn part_from_file(h: &mut blake3::Hasher, tag: &[u8], path: &Path) -> bool {
    let Ok(file) = std::fs::File::open(path) else {
        return false;
    };
    let Some(len) = file
        .metadata()
        .ok()
        .filter(|m| m.is_file())
        .map(|m| m.len())
    else {
        return false;
    };
    h.update(&(tag.len() as u64).to_le_bytes());
    h.update(tag);
    h.update(&len.to_le_bytes());
    // A file cut short while read hashes what was there, so the next run re-checks it;
    // bytes appended meanwhile are left out, so the length prefix stays true.
    use std::io::Read;
    let _ = h.update_reader(file.take(len));
    true
}

/// Every `<mesh filename>` of every link, visuals before collisions, as the loader
/// sees them. Only the XML tree is built: the full URDF reader would double the
/// parsing cost of every checked asset (a third of `check --no-sweep` on large trees).
fn mesh_filenames(text: &str) -> Vec<String> {
    // No element named `mesh` without the word: a scene of primitives (a 100,000-link
    // chain of boxes spent a fifth of its `check --no-sweep` here) needs no XML tree.
    if !text.contains("mesh") {
        return Vec::new();
    }
    let opts = roxmltree::ParsingOptions {
        allow_dtd: false,
        nodes_limit: urdf::NODES_LIMIT,
        ..roxmltree::ParsingOptions::default()
    };
    let Ok(doc) = roxmltree::Document::parse_with_options(text, opts) else {
        return Vec::new();
    };
    use urdf::children;
    let mut out = Vec::new();
    for link in children(doc.root_element(), "link") {
        for role in ["visual", "collision"] {
            for el in children(link, role) {
                // The loader's reading: the first <geometry>, its first element.
                let shape = children(el, "geometry")
                    .next()
                    .and_then(|g| g.children().find(|c| c.is_element()));
                let filename = shape
                    .filter(|s| s.tag_name().name() == "mesh")
                    .and_then(|m| m.attribute("filename"));
                out.extend(filename.map(str::to_string));
            }
        }
    }
    out
}

/// The settings that change a result (tool version, every stage's options, gate, sandbox,
/// limits). `--resume` re-checks an asset whose stored result was made under others.
/// `--package` mappings are not part of it: they are covered by the mesh bytes.
pub fn config_fingerprint(options: &CheckOptions) -> String {
    // Each stage's options whole (Debug), so that a new option cannot be left out of it.
    let text = format!(
        "articheck {} | sweep={:?} | snap={:?} | simulate={:?} | fail_at={} | sandbox={} | root={:?} | {:?}",
        env!("CARGO_PKG_VERSION"),
        options.sweep,
        options.snap,
        options.simulate,
        options.gate.fail_at.name(),
        options.load.sandbox,
        options.load.asset_root,
        options.load.limits,
    );
    blake3::hash(text.as_bytes()).to_hex()[..16].to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_stage_option_changes_the_fingerprint() {
        let base = CheckOptions {
            sweep: Some(crate::sweep::SweepOptions::default()),
            ..Default::default()
        };
        let f = config_fingerprint;
        let mut with_graze = base.clone();
        with_graze.sweep.as_mut().unwrap().graze = Some(0.01);
        let mut simulated = base.clone();
        simulated.simulate = Some(crate::sim::SimOptions::default());
        let mut floating = simulated.clone();
        floating.simulate.as_mut().unwrap().build.floating = true;
        let mut no_sweep = base.clone();
        no_sweep.sweep = None;
        let all = [&base, &with_graze, &simulated, &floating, &no_sweep].map(f);
        for i in 0..all.len() {
            for j in 0..i {
                assert_ne!(all[i], all[j], "options {i} and {j}");
            }
        }
        assert_eq!(f(&base), f(&base.clone()));
    }

    /// Streaming a mesh into the hash keeps the hashes `--resume` stored before.
    #[test]
    fn streamed_meshes_hash_as_read_whole() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        let urdf = r#"<robot name="r"><link name="l"><visual><geometry><mesh filename="m.stl"/></geometry></visual>
            <collision><geometry><mesh filename="gone.obj"/></geometry></collision></link></robot>"#;
        std::fs::write(d.join("a.urdf"), urdf).unwrap();
        let stl: Vec<u8> = (0..200_000u32).map(|i| (i * 7 % 251) as u8).collect();
        std::fs::write(d.join("m.stl"), &stl).unwrap();
        let mut h = blake3::Hasher::new();
        part(&mut h, b"urdf", urdf.as_bytes());
        part(&mut h, b"m.stl", &stl);
        part(&mut h, b"gone.obj", b"missing");
        let whole = h.finalize().to_hex().to_string();
        assert_eq!(
            content_hash(&d.join("a.urdf"), &LoadOptions::default()),
            Some(whole)
        );
    }

    #[test]
    fn follows_gltf_buffers_but_not_materials() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        std::fs::write(
            d.join("a.urdf"),
            r#"<robot name="r"><link name="l"><visual><geometry><mesh filename="m.gltf"/></geometry></visual>
               <collision><geometry><mesh filename="o.obj"/></geometry></collision></link></robot>"#,
        )
        .unwrap();
        std::fs::write(
            d.join("m.gltf"),
            r#"{"asset":{"version":"2.0"},"buffers":[{"uri":"m%20data.bin","byteLength":4}]}"#,
        )
        .unwrap();
        std::fs::write(d.join("m data.bin"), [0u8; 4]).unwrap();
        std::fs::write(
            d.join("o.obj"),
            "mtllib o.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
        )
        .unwrap();
        std::fs::write(d.join("o.mtl"), "newmtl a\n").unwrap();
        let hash = || content_hash(&d.join("a.urdf"), &LoadOptions::default()).unwrap();
        let first = hash();
        std::fs::write(d.join("o.mtl"), "newmtl b\n").unwrap();
        assert_eq!(hash(), first, "a material edit changes no result");
        std::fs::write(d.join("m data.bin"), [1u8; 4]).unwrap();
        let edited = hash();
        assert_ne!(edited, first, "the buffer holds the geometry");
        std::fs::remove_file(d.join("m data.bin")).unwrap();
        assert_ne!(hash(), edited, "a vanished buffer is a change too");
    }
}
