//! A binary glTF 2.0 (GLB) writer for a node hierarchy with meshes and animation clips.
//!
//! Axis convention: the input is URDF-style (Z up). glTF is Y up, so every input node without
//! a parent hangs under one extra root node, [`ROOT_NODE_NAME`], rotated −90° about X, which
//! maps URDF +Z to glTF +Y (and URDF +Y to glTF −Z). Nothing else is converted: meshes and
//! local transforms are written exactly as given, so animated local transforms stay in the
//! URDF frames they were computed in.
//!
//! Indexing: input node `i` is glTF node `i`; the root is the last node (`nodes.len()`).
//! Meshes are numbered in node order, skipping nodes without triangles.
//!
//! Layout: one buffer in the BIN chunk; one bufferView per accessor, each 4-byte aligned.
//! Vertex normals are not written: the spec requires viewers to use flat normals then,
//! which is the honest look for CAD-like assets. Rotation keyframes are made
//! hemisphere-consistent so LINEAR (slerp) interpolation takes the short way.

use crate::mesh::TriMesh;
use glam::{Quat, Vec3};
use serde_json::{Value, json};
use std::fmt;
use std::path::Path;

pub const ROOT_NODE_NAME: &str = "urdf_z_up_to_gltf_y_up";

/// One node of the hierarchy. `translation`/`rotation` are its rest transform relative to the
/// parent (or to the URDF world when `parent` is `None`).
#[derive(Clone, Debug, PartialEq)]
pub struct GlbNode {
    pub name: String,
    pub parent: Option<usize>,
    pub mesh: Option<TriMesh>,
    /// Base colour (linear RGBA) of the mesh's material; `None` leaves the glTF default.
    pub color: Option<[f32; 4]>,
    pub translation: Vec3,
    pub rotation: Quat,
}

impl GlbNode {
    pub fn new(name: &str, parent: Option<usize>) -> GlbNode {
        GlbNode {
            name: name.to_string(),
            parent,
            mesh: None,
            color: None,
            translation: Vec3::ZERO,
            rotation: Quat::IDENTITY,
        }
    }
}

/// Keyframed local transforms of one node; both lists have one entry per clip time.
#[derive(Clone, Debug, PartialEq)]
pub struct NodeTrack {
    pub node: usize,
    pub translations: Vec<Vec3>,
    pub rotations: Vec<Quat>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct AnimationClip {
    pub name: String,
    /// Seconds, strictly increasing, starting at or after 0 (glTF requires both).
    pub times: Vec<f32>,
    pub tracks: Vec<NodeTrack>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum GlbError {
    /// A node's parent index is out of range or the parent chain loops.
    BadHierarchy {
        node: usize,
    },
    /// A mesh has an out-of-range index or a non-finite vertex.
    BadMesh {
        node: usize,
        reason: String,
    },
    /// A transform or keyframe is not finite, or a quaternion is zero.
    BadTransform {
        node: usize,
    },
    BadClip {
        clip: String,
        reason: String,
    },
    Io(String),
}

impl fmt::Display for GlbError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GlbError::BadHierarchy { node } => {
                write!(f, "node {node}: bad parent (out of range or cycle)")
            }
            GlbError::BadMesh { node, reason } => write!(f, "node {node}: mesh {reason}"),
            GlbError::BadTransform { node } => write!(f, "node {node}: non-finite transform"),
            GlbError::BadClip { clip, reason } => write!(f, "animation `{clip}`: {reason}"),
            GlbError::Io(e) => write!(f, "writing GLB: {e}"),
        }
    }
}

impl std::error::Error for GlbError {}

const FLOAT: u32 = 5126;
const UNSIGNED_INT: u32 = 5125;
const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;
const GLB_MAGIC: u32 = 0x4654_6C67;
const CHUNK_JSON: u32 = 0x4E4F_534A;
const CHUNK_BIN: u32 = 0x004E_4942;

/// The buffer under construction plus the bufferViews and accessors describing it.
#[derive(Default)]
struct BinBuilder {
    data: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
}

impl BinBuilder {
    /// Appends `bytes` as a new 4-byte-aligned bufferView and an accessor over it whose
    /// fields (componentType, count, type, min/max) are given by `accessor`; returns the
    /// accessor index.
    fn push(&mut self, bytes: &[u8], mut accessor: Value, target: Option<u32>) -> usize {
        pad_to_4(&mut self.data, 0);
        let mut view =
            json!({ "buffer": 0, "byteOffset": self.data.len(), "byteLength": bytes.len() });
        if let Some(t) = target {
            view["target"] = json!(t);
        }
        self.data.extend_from_slice(bytes);
        self.views.push(view);
        accessor["bufferView"] = json!(self.views.len() - 1);
        self.accessors.push(accessor);
        self.accessors.len() - 1
    }

    /// `width` floats per element; `min_max` adds the bounds (required for POSITION and
    /// animation inputs).
    fn floats(
        &mut self,
        values: &[f32],
        kind: &str,
        width: usize,
        min_max: bool,
        target: Option<u32>,
    ) -> usize {
        let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        let mut acc =
            json!({ "componentType": FLOAT, "count": values.len() / width, "type": kind });
        if min_max {
            let (lo, hi) = component_bounds(values, width);
            acc["min"] = json!(lo);
            acc["max"] = json!(hi);
        }
        self.push(&bytes, acc, target)
    }

    fn indices(&mut self, values: &[u32]) -> usize {
        let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        let acc = json!({ "componentType": UNSIGNED_INT, "count": values.len(), "type": "SCALAR" });
        self.push(&bytes, acc, Some(ELEMENT_ARRAY_BUFFER))
    }
}

fn component_bounds(values: &[f32], width: usize) -> (Vec<f32>, Vec<f32>) {
    let mut lo = vec![f32::INFINITY; width];
    let mut hi = vec![f32::NEG_INFINITY; width];
    for chunk in values.chunks(width) {
        for (i, &v) in chunk.iter().enumerate() {
            lo[i] = lo[i].min(v);
            hi[i] = hi[i].max(v);
        }
    }
    (lo, hi)
}

/// Serialises the hierarchy and clips into GLB bytes.
pub fn write_glb(nodes: &[GlbNode], clips: &[AnimationClip]) -> Result<Vec<u8>, GlbError> {
    check_hierarchy(nodes)?;
    let mut bin = BinBuilder::default();
    let mut meshes = Vec::new();
    let mut materials = Vec::new();
    let mut json_nodes = Vec::with_capacity(nodes.len() + 1);
    for (i, node) in nodes.iter().enumerate() {
        let mut n = node_json(i, node)?;
        if let Some(mesh) = node.mesh.as_ref().filter(|m| !m.is_empty()) {
            let material = node.color.map(|c| {
                materials.push(json!({ "pbrMetallicRoughness": { "baseColorFactor": c, "metallicFactor": 0.0 } }));
                materials.len() - 1
            });
            n["mesh"] = json!(meshes.len());
            meshes.push(mesh_json(i, &node.name, mesh, material, &mut bin)?);
        }
        let children: Vec<usize> = (0..nodes.len())
            .filter(|&c| nodes[c].parent == Some(i))
            .collect();
        if !children.is_empty() {
            n["children"] = json!(children);
        }
        json_nodes.push(n);
    }
    let roots: Vec<usize> = (0..nodes.len())
        .filter(|&c| nodes[c].parent.is_none())
        .collect();
    let h = std::f32::consts::FRAC_1_SQRT_2;
    json_nodes
        .push(json!({ "name": ROOT_NODE_NAME, "rotation": [-h, 0.0, 0.0, h], "children": roots }));
    let animations = clips
        .iter()
        .map(|c| clip_json(c, nodes.len(), &mut bin))
        .collect::<Result<Vec<_>, _>>()?;

    let mut doc = json!({
        "asset": { "version": "2.0", "generator": "articheck" },
        "scene": 0,
        "scenes": [{ "nodes": [nodes.len()] }],
        "nodes": json_nodes,
    });
    if !meshes.is_empty() {
        doc["meshes"] = json!(meshes);
    }
    if !materials.is_empty() {
        doc["materials"] = json!(materials);
    }
    if !animations.is_empty() {
        doc["animations"] = json!(animations);
    }
    pad_to_4(&mut bin.data, 0);
    if !bin.data.is_empty() {
        doc["buffers"] = json!([{ "byteLength": bin.data.len() }]);
        doc["bufferViews"] = json!(bin.views);
        doc["accessors"] = json!(bin.accessors);
    }
    Ok(assemble(&doc, &bin.data))
}

pub fn save_glb(path: &Path, nodes: &[GlbNode], clips: &[AnimationClip]) -> Result<(), GlbError> {
    let bytes = write_glb(nodes, clips)?;
    std::fs::write(path, bytes).map_err(|e| GlbError::Io(e.to_string()))
}

/// Every parent in range, and following parents from any node ends at a root.
fn check_hierarchy(nodes: &[GlbNode]) -> Result<(), GlbError> {
    for start in 0..nodes.len() {
        let (mut at, mut steps) = (start, 0);
        while let Some(p) = nodes[at].parent {
            if p >= nodes.len() || steps >= nodes.len() {
                return Err(GlbError::BadHierarchy { node: start });
            }
            at = p;
            steps += 1;
        }
    }
    Ok(())
}

fn node_json(i: usize, node: &GlbNode) -> Result<Value, GlbError> {
    let rotation = unit_quat(node.rotation).ok_or(GlbError::BadTransform { node: i })?;
    if !node.translation.is_finite() {
        return Err(GlbError::BadTransform { node: i });
    }
    Ok(json!({
        "name": node.name,
        "translation": node.translation.to_array(),
        "rotation": rotation.to_array(),
    }))
}

fn unit_quat(q: Quat) -> Option<Quat> {
    let len = q.length();
    (q.is_finite() && len > 1e-12).then(|| q / len)
}

fn mesh_json(
    i: usize,
    name: &str,
    mesh: &TriMesh,
    material: Option<usize>,
    bin: &mut BinBuilder,
) -> Result<Value, GlbError> {
    let bad = |reason: &str| GlbError::BadMesh {
        node: i,
        reason: reason.to_string(),
    };
    if mesh
        .triangles
        .iter()
        .flatten()
        .any(|&v| v as usize >= mesh.vertices.len())
    {
        return Err(bad("has a vertex index out of range"));
    }
    if mesh.vertices.iter().any(|v| !v.is_finite()) {
        return Err(bad("has a non-finite vertex"));
    }
    let positions: Vec<f32> = mesh.vertices.iter().flat_map(|v| v.to_array()).collect();
    let pos = bin.floats(&positions, "VEC3", 3, true, Some(ARRAY_BUFFER));
    let flat: Vec<u32> = mesh.triangles.iter().flatten().copied().collect();
    let idx = bin.indices(&flat);
    let mut prim = json!({ "attributes": { "POSITION": pos }, "indices": idx, "mode": 4 });
    if let Some(m) = material {
        prim["material"] = json!(m);
    }
    Ok(json!({ "name": name, "primitives": [prim] }))
}

fn clip_json(
    clip: &AnimationClip,
    node_count: usize,
    bin: &mut BinBuilder,
) -> Result<Value, GlbError> {
    let bad = |reason: String| GlbError::BadClip {
        clip: clip.name.clone(),
        reason,
    };
    check_times(&clip.times).map_err(|r| bad(r.to_string()))?;
    let mut seen = vec![false; node_count];
    let input = bin.floats(&clip.times, "SCALAR", 1, true, None);
    let (mut samplers, mut channels) = (Vec::new(), Vec::new());
    for track in &clip.tracks {
        let node = track.node;
        if node >= node_count || std::mem::replace(&mut seen[node], true) {
            return Err(bad(format!(
                "track for node {node} is out of range or repeated"
            )));
        }
        let n = clip.times.len();
        if track.translations.len() != n || track.rotations.len() != n {
            return Err(bad(format!(
                "node {node} needs {n} translations and rotations"
            )));
        }
        let rotations = continuous_rotations(&track.rotations)
            .ok_or_else(|| bad(format!("node {node}: bad rotation")))?;
        if track.translations.iter().any(|t| !t.is_finite()) {
            return Err(bad(format!("node {node}: non-finite translation")));
        }
        let t: Vec<f32> = track
            .translations
            .iter()
            .flat_map(|v| v.to_array())
            .collect();
        let r: Vec<f32> = rotations.iter().flat_map(|q| q.to_array()).collect();
        for (path, output) in [
            ("translation", bin.floats(&t, "VEC3", 3, false, None)),
            ("rotation", bin.floats(&r, "VEC4", 4, false, None)),
        ] {
            channels.push(
                json!({ "sampler": samplers.len(), "target": { "node": node, "path": path } }),
            );
            samplers.push(json!({ "input": input, "output": output, "interpolation": "LINEAR" }));
        }
    }
    Ok(json!({ "name": clip.name, "samplers": samplers, "channels": channels }))
}

fn check_times(times: &[f32]) -> Result<(), &'static str> {
    if times.is_empty() {
        return Err("has no keyframes");
    }
    if times.iter().any(|t| !t.is_finite()) || times[0] < 0.0 {
        return Err("times must be finite and start at or after 0");
    }
    if times.windows(2).any(|w| w[1] <= w[0]) {
        return Err("times must be strictly increasing");
    }
    Ok(())
}

/// Unit quaternions, each negated if needed to lie in the same hemisphere as the previous.
fn continuous_rotations(rotations: &[Quat]) -> Option<Vec<Quat>> {
    let mut out: Vec<Quat> = Vec::with_capacity(rotations.len());
    for &q in rotations {
        let q = unit_quat(q)?;
        let q = match out.last() {
            Some(prev) if prev.dot(q) < 0.0 => -q,
            _ => q,
        };
        out.push(q);
    }
    Some(out)
}

/// GLB container: 12-byte header, JSON chunk padded with spaces, BIN chunk padded with zeros.
fn assemble(doc: &Value, bin: &[u8]) -> Vec<u8> {
    let mut json = serde_json::to_vec(doc).expect("JSON values always serialise");
    pad_to_4(&mut json, b' ');
    let bin_chunk = if bin.is_empty() { 0 } else { 8 + bin.len() };
    let total = 12 + 8 + json.len() + bin_chunk;
    let mut out = Vec::with_capacity(total);
    for word in [GLB_MAGIC, 2, total as u32, json.len() as u32, CHUNK_JSON] {
        out.extend_from_slice(&word.to_le_bytes());
    }
    out.extend_from_slice(&json);
    if !bin.is_empty() {
        out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
        out.extend_from_slice(&CHUNK_BIN.to_le_bytes());
        out.extend_from_slice(bin);
    }
    out
}

/// GLB chunks and glTF bufferViews both want 4-byte alignment.
fn pad_to_4(bytes: &mut Vec<u8>, fill: u8) {
    bytes.resize(bytes.len().next_multiple_of(4), fill);
}
