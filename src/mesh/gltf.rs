//! glTF 2.0, both `.glb` and `.gltf` JSON with external or `data:` buffers.
//!
//! The `gltf` crate parses and validates the JSON; buffer and accessor bytes are
//! read here with explicit bounds checks so that no file can make us panic.
//! Node transforms are composed down from the scene roots.
//!
//! Coordinates are used as they are, not turned from glTF's nominal Y-up to Z-up:
//! that is what trimesh (yourdfpy, Genesis) and MuJoCo do with a URDF's GLB, and
//! what real assets are authored for. The shared Habitat fridge proves it: its
//! GLB visuals agree with its collision boxes to 0.1–0.9 mm as they are, and are
//! 0.36–1.56 m off after a Y→Z turn (tests/mesh_formats.rs pins this).
use super::{Budget, LoadedMesh, MeshError, MeshErrorKind, TriMesh};
use glam::{Affine3A, Mat3, Mat4, Vec3};
use gltf::accessor::{DataType, Dimensions};
use gltf::mesh::Mode;
use std::path::{Path, PathBuf};

/// Real hierarchies are shallow; a deeper one is almost certainly a cycle.
const MAX_DEPTH: usize = 64;
/// Compression extensions whose data we cannot decode without extra dependencies.
const COMPRESSION: [&str; 2] = ["KHR_draco_mesh_compression", "EXT_meshopt_compression"];

pub fn load(bytes: &[u8], path: &Path, budget: Budget) -> Result<LoadedMesh, MeshError> {
    if bytes.iter().all(|b| b.is_ascii_whitespace()) {
        return Err(MeshError::malformed(path, None, "empty file"));
    }
    if bytes.starts_with(b"glTF") {
        check_glb_header(bytes, path)?;
    }
    let gltf::Gltf { document, blob } = gltf::Gltf::from_slice_without_validation(bytes)
        .map_err(|e| MeshError::malformed(path, None, format!("not valid glTF: {e}")))?;
    // Check compression before validation: it is the more useful message.
    let json = document.into_json();
    if let Some(ext) = json
        .extensions_used
        .iter()
        .chain(&json.extensions_required)
        .find(|e| COMPRESSION.contains(&e.as_str()))
    {
        return Err(MeshError {
            path: path.to_path_buf(),
            kind: MeshErrorKind::Unsupported(format!(
                "{ext} (compressed glTF geometry) is not supported"
            )),
        });
    }
    check_position_accessors(&json, path)?;
    let document = validate(json, path)?;
    let buffers = load_buffers(&document, blob, path)?;
    let mut reader = SceneReader {
        path,
        budget,
        placements: 0,
        buffers: &buffers,
        mesh: TriMesh::default(),
        notes: Vec::new(),
    };
    for node in scene_roots(&document) {
        reader.node(node, Affine3A::IDENTITY, 0)?;
    }
    Ok(LoadedMesh {
        mesh: reader.mesh,
        notes: reader.notes,
    })
}

/// gltf-json 1.4's validator indexes the accessors by a primitive's POSITION
/// attribute before it checks that index, so an out-of-range one panics inside it.
fn check_position_accessors(json: &gltf::json::Root, path: &Path) -> Result<(), MeshError> {
    use gltf::json::validation::Checked;
    let accessors = json.accessors.len();
    for (m, mesh) in json.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            let position = primitive
                .attributes
                .get(&Checked::Valid(gltf::json::mesh::Semantic::Positions));
            if let Some(index) = position.filter(|i| i.value() >= accessors) {
                return Err(MeshError::malformed(
                    path,
                    None,
                    format!(
                        "invalid glTF: meshes[{m}].primitives[{p}] takes its POSITION from accessor {}, \
                         but the file has {accessors} accessor(s)",
                        index.value()
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// The validator is third-party code that trusts some indices (see
/// [`check_position_accessors`]); should another such gap exist, its panic is
/// contained here and reported as an unreadable mesh rather than a crashed check.
fn validate(json: gltf::json::Root, path: &Path) -> Result<gltf::Document, MeshError> {
    let validated = crate::panic::quietly(|| gltf::Document::from_json(json));
    match validated {
        Ok(Ok(document)) => Ok(document),
        Ok(Err(e)) => Err(MeshError::malformed(
            path,
            None,
            format!("invalid glTF: {e}"),
        )),
        Err(_) => Err(MeshError::malformed(
            path,
            None,
            "invalid glTF: its cross-references are inconsistent (the glTF validator could not check them)",
        )),
    }
}

/// The gltf crate subtracts the header size from the declared length without
/// checking it first, so a hostile length must be rejected here.
fn check_glb_header(bytes: &[u8], path: &Path) -> Result<(), MeshError> {
    let word = |o: usize| {
        bytes
            .get(o..o + 4)
            .map(|w| u32::from_le_bytes([w[0], w[1], w[2], w[3]]))
    };
    let (Some(version), Some(length)) = (word(4), word(8)) else {
        return Err(MeshError::malformed(
            path,
            None,
            "GLB header truncated (needs 12 bytes)",
        ));
    };
    if version != 2 {
        return Err(MeshError::malformed(
            path,
            None,
            format!("GLB version {version}, only 2 is supported"),
        ));
    }
    if (length as usize) < 20 || length as usize > bytes.len() {
        return Err(MeshError::malformed(
            path,
            None,
            format!(
                "GLB header declares {length} bytes but the file has {}",
                bytes.len()
            ),
        ));
    }
    Ok(())
}

/// The default scene, else scene 0, else every node that is nobody's child.
fn scene_roots(document: &gltf::Document) -> Vec<gltf::Node<'_>> {
    if let Some(scene) = document
        .default_scene()
        .or_else(|| document.scenes().next())
    {
        return scene.nodes().collect();
    }
    let mut is_child = vec![false; document.nodes().len()];
    for child in document.nodes().flat_map(|n| n.children()) {
        is_child[child.index()] = true;
    }
    document.nodes().filter(|n| !is_child[n.index()]).collect()
}

fn load_buffers(
    document: &gltf::Document,
    mut blob: Option<Vec<u8>>,
    path: &Path,
) -> Result<Vec<Vec<u8>>, MeshError> {
    document
        .buffers()
        .map(|buffer| {
            let data = match buffer.source() {
                gltf::buffer::Source::Bin => blob.take().ok_or_else(|| {
                    MeshError::malformed(
                        path,
                        None,
                        "buffer refers to a GLB BIN chunk the file does not have",
                    )
                })?,
                gltf::buffer::Source::Uri(uri) => read_uri(uri, path)?,
            };
            if data.len() < buffer.length() {
                return Err(MeshError::malformed(
                    path,
                    None,
                    format!(
                        "buffer {} has {} bytes, byteLength says {}",
                        buffer.index(),
                        data.len(),
                        buffer.length()
                    ),
                ));
            }
            Ok(data)
        })
        .collect()
}

/// The external buffer files a glTF file at `path` reads its geometry from (none
/// for GLB with a BIN chunk or `data:` buffers); empty when it does not parse.
pub fn external_buffers(bytes: &[u8], path: &Path) -> Vec<PathBuf> {
    let Ok(gltf::Gltf { document, .. }) = gltf::Gltf::from_slice_without_validation(bytes) else {
        return Vec::new();
    };
    document
        .buffers()
        .filter_map(|b| match b.source() {
            gltf::buffer::Source::Uri(uri) if !uri.starts_with("data:") => Some(beside(path, uri)),
            _ => None,
        })
        .collect()
}

/// A relative URI resolved against the directory of the file that names it.
fn beside(path: &Path, uri: &str) -> PathBuf {
    path.parent()
        .unwrap_or(Path::new(""))
        .join(percent_decode(uri))
}

fn read_uri(uri: &str, path: &Path) -> Result<Vec<u8>, MeshError> {
    if let Some(rest) = uri.strip_prefix("data:") {
        let (header, payload) = rest.split_once(',').unwrap_or((rest, ""));
        if !header.ends_with(";base64") {
            return Err(MeshError {
                path: path.to_path_buf(),
                kind: MeshErrorKind::Unsupported(format!(
                    "data URI without base64 encoding ({header:?})"
                )),
            });
        }
        return decode_base64(payload).ok_or_else(|| {
            MeshError::malformed(path, None, "buffer data URI is not valid base64")
        });
    }
    let file = beside(path, uri);
    std::fs::read(&file).map_err(|e| MeshError {
        path: path.to_path_buf(),
        kind: MeshErrorKind::Unreadable(format!(
            "external buffer {uri:?} ({}): {e}",
            file.display()
        )),
    })
}

/// URIs in glTF are percent-encoded ("my%20mesh.bin").
fn percent_decode(uri: &str) -> String {
    let bytes = uri.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        let hex = bytes
            .get(i + 1..i + 3)
            .and_then(|h| std::str::from_utf8(h).ok())
            .and_then(|h| u8::from_str_radix(h, 16).ok());
        match (bytes[i], hex) {
            (b'%', Some(b)) => {
                out.push(b);
                i += 3;
            }
            (b, _) => {
                out.push(b);
                i += 1;
            }
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// Standard base64 (RFC 4648), padding optional, whitespace tolerated.
fn decode_base64(text: &str) -> Option<Vec<u8>> {
    let mut out = Vec::with_capacity(text.len() * 3 / 4);
    let (mut acc, mut bits) = (0u32, 0u32);
    for c in text.bytes().filter(|c| !c.is_ascii_whitespace()) {
        let v = match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' | b'-' => 62,
            b'/' | b'_' => 63,
            b'=' => break,
            _ => return None,
        };
        acc = (acc << 6) | v as u32;
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
            acc &= (1 << bits) - 1;
        }
    }
    Some(out)
}

struct SceneReader<'a> {
    path: &'a Path,
    /// Checked before each primitive's triangles are assembled: nodes can list one
    /// child many times, so a few lines place one mesh millions of times.
    budget: Budget<'a>,
    /// Nodes placed so far, against [`super::MAX_PLACEMENTS`].
    placements: usize,
    buffers: &'a [Vec<u8>],
    mesh: TriMesh,
    notes: Vec<String>,
}

impl SceneReader<'_> {
    fn node(&mut self, node: gltf::Node, parent: Affine3A, depth: usize) -> Result<(), MeshError> {
        if depth > MAX_DEPTH {
            return Err(self.malformed("node hierarchy deeper than 64 levels (cycle?)".into()));
        }
        self.placements += 1;
        if self.placements > super::MAX_PLACEMENTS {
            return Err(self.malformed(format!(
                "the scene places more than {} nodes (a node listed as a child more than once?)",
                super::MAX_PLACEMENTS
            )));
        }
        let local = Mat4::from_cols_array_2d(&node.transform().matrix());
        let world = parent * Affine3A::from_mat4(local);
        if let Some(mesh) = node.mesh() {
            for primitive in mesh.primitives() {
                self.primitive(&primitive, &world)?;
            }
        }
        for child in node.children() {
            self.node(child, world, depth + 1)?;
        }
        Ok(())
    }

    fn primitive(
        &mut self,
        primitive: &gltf::Primitive,
        world: &Affine3A,
    ) -> Result<(), MeshError> {
        let mode = primitive.mode();
        if !matches!(
            mode,
            Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan
        ) {
            self.notes
                .push(format!("{mode:?} primitive skipped (not a surface)"));
            return Ok(());
        }
        let Some(accessor) = primitive.get(&gltf::Semantic::Positions) else {
            self.notes.push("primitive without POSITION skipped".into());
            return Ok(());
        };
        let positions = self.positions(&accessor)?;
        let indices = match primitive.indices() {
            Some(a) => self.indices(&a)?,
            None => (0..positions.len() as u32).collect(),
        };
        if let Some(bad) = indices.iter().find(|&&i| i as usize >= positions.len()) {
            return Err(self.malformed(format!(
                "index {bad} out of range ({} positions)",
                positions.len()
            )));
        }
        let count = match mode {
            Mode::Triangles => indices.len() / 3,
            _ => indices.len().saturating_sub(2),
        };
        self.budget.admit(self.mesh.triangle_count() + count)?;
        let mut triangles = assemble(mode, &indices);
        // A mirroring node transform turns faces inside out; the glTF spec says to flip them back.
        if Mat3::from(world.matrix3).determinant() < 0.0 {
            triangles.iter_mut().for_each(|t| t.swap(1, 2));
        }
        let placed = TriMesh {
            vertices: positions
                .iter()
                .map(|p| world.transform_point3(*p))
                .collect(),
            triangles,
        };
        self.mesh.append(&placed);
        Ok(())
    }

    fn positions(&self, accessor: &gltf::Accessor) -> Result<Vec<Vec3>, MeshError> {
        if accessor.dimensions() != Dimensions::Vec3 || accessor.data_type() != DataType::F32 {
            return Err(MeshError {
                path: self.path.to_path_buf(),
                kind: MeshErrorKind::Unsupported(format!(
                    "POSITION as {:?} {:?} (quantized positions) is not supported",
                    accessor.dimensions(),
                    accessor.data_type()
                )),
            });
        }
        let f = |b: &[u8], k: usize| {
            f32::from_le_bytes([b[4 * k], b[4 * k + 1], b[4 * k + 2], b[4 * k + 3]])
        };
        self.elements(accessor, 12, |b| Vec3::new(f(b, 0), f(b, 1), f(b, 2)))
    }

    fn indices(&self, accessor: &gltf::Accessor) -> Result<Vec<u32>, MeshError> {
        match accessor.data_type() {
            DataType::U8 => self.elements(accessor, 1, |b| b[0] as u32),
            DataType::U16 => {
                self.elements(accessor, 2, |b| u16::from_le_bytes([b[0], b[1]]) as u32)
            }
            DataType::U32 => self.elements(accessor, 4, |b| {
                u32::from_le_bytes([b[0], b[1], b[2], b[3]])
            }),
            other => Err(self.malformed(format!("index accessor of type {other:?}"))),
        }
    }

    /// Decodes `count` elements of `size` bytes, bounds-checked against the view and buffer.
    fn elements<T>(
        &self,
        accessor: &gltf::Accessor,
        size: usize,
        decode: impl Fn(&[u8]) -> T,
    ) -> Result<Vec<T>, MeshError> {
        if accessor.sparse().is_some() {
            return Err(MeshError {
                path: self.path.to_path_buf(),
                kind: MeshErrorKind::Unsupported(format!("sparse accessor {}", accessor.index())),
            });
        }
        let count = accessor.count();
        let Some(view) = accessor.view() else {
            // Without a view the accessor is all zeros, only meaningful with sparse data;
            // refusing it also keeps a hostile `count` from sizing an allocation.
            return Err(MeshError {
                path: self.path.to_path_buf(),
                kind: MeshErrorKind::Unsupported(format!(
                    "accessor {} without bufferView",
                    accessor.index()
                )),
            });
        };
        let data = self
            .buffers
            .get(view.buffer().index())
            .map_or(&[][..], |b| &b[..]);
        let view_end = view
            .offset()
            .checked_add(view.length())
            .filter(|&e| e <= data.len());
        let view_bytes = view_end
            .map(|end| &data[view.offset()..end])
            .ok_or_else(|| {
                self.malformed(format!("buffer view {} runs past its buffer", view.index()))
            })?;
        let stride = view.stride().unwrap_or(size).max(size);
        let start = accessor.offset();
        let end = count
            .checked_sub(1)
            .map(|last| {
                last.checked_mul(stride)
                    .and_then(|o| o.checked_add(start + size))
            })
            .unwrap_or(Some(start));
        if end.is_none_or(|e| e > view_bytes.len()) {
            return Err(self.malformed(format!(
                "accessor {} runs past its buffer view",
                accessor.index()
            )));
        }
        Ok((0..count)
            .map(|i| decode(&view_bytes[start + i * stride..start + i * stride + size]))
            .collect())
    }

    fn malformed(&self, reason: String) -> MeshError {
        MeshError::malformed(self.path, None, reason)
    }
}

/// Triangles from a triangle list, strip or fan.
fn assemble(mode: Mode, idx: &[u32]) -> Vec<[u32; 3]> {
    match mode {
        Mode::TriangleStrip => idx
            .windows(3)
            .enumerate()
            .map(|(k, w)| {
                if k % 2 == 0 {
                    [w[0], w[1], w[2]]
                } else {
                    [w[1], w[0], w[2]]
                }
            })
            .collect(),
        Mode::TriangleFan => match idx.split_first() {
            Some((&first, rest)) => rest.windows(2).map(|w| [first, w[0], w[1]]).collect(),
            None => Vec::new(),
        },
        _ => idx.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_round_trip() {
        assert_eq!(decode_base64("SGVsbG8=").unwrap(), b"Hello");
        assert_eq!(decode_base64("SGVsbG8").unwrap(), b"Hello");
        assert_eq!(decode_base64("AAECAw==").unwrap(), [0, 1, 2, 3]);
        assert!(decode_base64("not base64!").is_none());
    }

    #[test]
    fn percent_decoding() {
        assert_eq!(percent_decode("my%20mesh.bin"), "my mesh.bin");
        assert_eq!(percent_decode("bad%2"), "bad%2");
    }

    #[test]
    fn strips_and_fans() {
        assert_eq!(
            assemble(Mode::TriangleStrip, &[0, 1, 2, 3]),
            vec![[0, 1, 2], [2, 1, 3]]
        );
        assert_eq!(
            assemble(Mode::TriangleFan, &[0, 1, 2, 3]),
            vec![[0, 1, 2], [0, 2, 3]]
        );
        assert_eq!(assemble(Mode::Triangles, &[0, 1, 2, 3]), vec![[0, 1, 2]]);
    }

    #[test]
    fn bad_headers_are_malformed_not_panics() {
        let p = Path::new("t.glb");
        for bytes in [
            &b"glTF"[..],
            b"glTF\x02\0\0\0\x04\0\0\0",
            b"glTF\x01\0\0\0\x0c\0\0\0",
            b"glTF\x02\0\0\0\xff\xff\0\0",
            b"{",
            b"   ",
        ] {
            let e = load(bytes, p, Budget::unlimited(p)).unwrap_err();
            assert!(matches!(e.kind, MeshErrorKind::Malformed { .. }), "{e}");
        }
    }
}
