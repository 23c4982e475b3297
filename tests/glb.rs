//! GLB writer: re-import with the `gltf` crate and check the container and accessors offline.

use articheck::export::glb::{
    AnimationClip, GlbError, GlbNode, NodeTrack, ROOT_NODE_NAME, write_glb,
};
use articheck::render::demo;
use glam::{Quat, Vec3};
use gltf::animation::util::ReadOutputs;

fn cabinet_nodes() -> Vec<GlbNode> {
    let body = GlbNode {
        mesh: Some(demo::box_mesh(
            Vec3::new(-0.2, -0.3, 0.0),
            Vec3::new(0.2, 0.3, 0.8),
        )),
        color: Some([0.7, 0.7, 0.7, 1.0]),
        ..GlbNode::new("body", None)
    };
    let door = GlbNode {
        mesh: Some(demo::box_mesh(
            Vec3::new(0.0, -0.6, 0.0),
            Vec3::new(0.02, 0.0, 0.8),
        )),
        translation: Vec3::new(0.2, 0.3, 0.0),
        ..GlbNode::new("door", Some(0))
    };
    let handle_frame = GlbNode {
        translation: Vec3::new(0.03, -0.55, 0.4),
        ..GlbNode::new("handle_frame", Some(1))
    };
    let drawer = GlbNode {
        mesh: Some(demo::uv_sphere(Vec3::ZERO, 0.05, 12, 6)),
        translation: Vec3::new(0.0, 0.0, 1.0),
        ..GlbNode::new("knob", None)
    };
    vec![body, door, handle_frame, drawer]
}

fn clips() -> Vec<AnimationClip> {
    let times = vec![0.0, 0.5, 1.0, 2.0];
    let door_open = NodeTrack {
        node: 1,
        translations: vec![Vec3::new(0.2, 0.3, 0.0); 4],
        rotations: [0.0f32, 30.0, 60.0, 90.0]
            .iter()
            .map(|d| Quat::from_rotation_z(d.to_radians()))
            .collect(),
    };
    let knob = NodeTrack {
        node: 3,
        translations: (0..3)
            .map(|i| Vec3::new(0.0, 0.0, 1.0 + 0.1 * i as f32))
            .collect(),
        // The second key is the same rotation with the opposite sign; the writer must flip it.
        rotations: vec![Quat::IDENTITY, -Quat::IDENTITY, Quat::from_rotation_x(0.3)],
    };
    vec![
        AnimationClip {
            name: "door".into(),
            times,
            tracks: vec![door_open],
        },
        AnimationClip {
            name: "knob".into(),
            times: vec![0.0, 1.0, 3.0],
            tracks: vec![knob],
        },
    ]
}

fn u32_at(b: &[u8], at: usize) -> u32 {
    u32::from_le_bytes(b[at..at + 4].try_into().unwrap())
}

/// Returns (JSON chunk, BIN chunk) after checking the 12-byte header and chunk alignment.
fn chunks(glb: &[u8]) -> (&[u8], &[u8]) {
    assert_eq!(&glb[..4], b"glTF");
    assert_eq!(u32_at(glb, 4), 2);
    assert_eq!(u32_at(glb, 8) as usize, glb.len());
    assert_eq!(glb.len() % 4, 0);
    let json_len = u32_at(glb, 12) as usize;
    assert_eq!(&glb[16..20], b"JSON");
    assert_eq!(json_len % 4, 0);
    let json = &glb[20..20 + json_len];
    let at = 20 + json_len;
    let bin_len = u32_at(glb, at) as usize;
    assert_eq!(&glb[at + 4..at + 8], b"BIN\0");
    assert_eq!(bin_len % 4, 0);
    assert_eq!(at + 8 + bin_len, glb.len());
    (json, &glb[at + 8..])
}

fn floats(bin: &[u8], a: &gltf::Accessor) -> Vec<f32> {
    let view = a.view().unwrap();
    let start = view.offset() + a.offset();
    let n = a.count() * a.dimensions().multiplicity();
    bin[start..start + 4 * n]
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
        .collect()
}

#[test]
fn glb_reimports_with_expected_structure() {
    let nodes = cabinet_nodes();
    let clips = clips();
    let glb = write_glb(&nodes, &clips).unwrap();
    let (json, bin) = chunks(&glb);
    let doc: serde_json::Value = serde_json::from_slice(json).unwrap();
    assert_eq!(doc["asset"]["version"], "2.0");

    let gltf = gltf::Gltf::from_slice(&glb).expect("valid glTF");
    let blob = gltf.blob.as_deref().expect("BIN chunk");
    assert_eq!(blob, bin);

    // Nodes: the input ones keep their indices, plus the Z-up → Y-up root last.
    assert_eq!(gltf.nodes().count(), nodes.len() + 1);
    let root = gltf.nodes().nth(nodes.len()).unwrap();
    assert_eq!(root.name(), Some(ROOT_NODE_NAME));
    let (_, r, _) = root.transform().decomposed();
    let r = Quat::from_array(r);
    assert!(
        (r * Vec3::Z - Vec3::Y).length() < 1e-6,
        "URDF up becomes glTF up"
    );
    let root_children: Vec<usize> = root.children().map(|c| c.index()).collect();
    assert_eq!(root_children, vec![0, 3]);
    let scene = gltf.default_scene().unwrap();
    assert_eq!(
        scene.nodes().map(|n| n.index()).collect::<Vec<_>>(),
        vec![nodes.len()]
    );
    let door = gltf.nodes().nth(1).unwrap();
    assert_eq!(door.name(), Some("door"));
    assert_eq!(
        door.children().map(|c| c.index()).collect::<Vec<_>>(),
        vec![2]
    );
    assert_eq!(gltf.nodes().next().unwrap().children().count(), 1);

    // Meshes: one per node with triangles; POSITION min/max equal the real bounds.
    assert_eq!(gltf.meshes().count(), 3);
    assert_eq!(gltf.materials().count(), 1);
    for node in gltf.nodes().filter(|n| n.mesh().is_some()) {
        let src = nodes[node.index()].mesh.as_ref().unwrap();
        let prim = node.mesh().unwrap().primitives().next().unwrap();
        let pos = prim.get(&gltf::Semantic::Positions).unwrap();
        assert_eq!(pos.count(), src.vertices.len());
        let (lo, hi) = src.aabb().unwrap();
        let json_vec = |v: serde_json::Value| -> Vec<f32> {
            v.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap() as f32)
                .collect()
        };
        assert_eq!(json_vec(pos.min().unwrap()), lo.to_array().to_vec());
        assert_eq!(json_vec(pos.max().unwrap()), hi.to_array().to_vec());
        let reader = prim.reader(|_| Some(blob));
        let read: Vec<[f32; 3]> = reader.read_positions().unwrap().collect();
        assert_eq!(
            read,
            src.vertices
                .iter()
                .map(|v| v.to_array())
                .collect::<Vec<_>>()
        );
        let idx: Vec<u32> = reader.read_indices().unwrap().into_u32().collect();
        assert_eq!(
            idx,
            src.triangles.iter().flatten().copied().collect::<Vec<_>>()
        );
    }

    // Animations: a translation and a rotation channel per track, LINEAR samplers whose
    // input/output counts equal the keyframe count.
    assert_eq!(gltf.animations().count(), 2);
    for (anim, clip) in gltf.animations().zip(&clips) {
        assert_eq!(anim.name(), Some(clip.name.as_str()));
        assert_eq!(anim.channels().count(), 2 * clip.tracks.len());
        for ch in anim.channels() {
            let s = ch.sampler();
            assert_eq!(s.interpolation(), gltf::animation::Interpolation::Linear);
            assert_eq!(s.input().count(), clip.times.len());
            assert_eq!(s.output().count(), clip.times.len());
            let times: Vec<f32> = ch.reader(|_| Some(blob)).read_inputs().unwrap().collect();
            assert_eq!(times, clip.times);
            assert!(times.windows(2).all(|w| w[1] > w[0]), "strictly increasing");
            let track = clip
                .tracks
                .iter()
                .find(|t| t.node == ch.target().node().index())
                .unwrap();
            match ch.reader(|_| Some(blob)).read_outputs().unwrap() {
                ReadOutputs::Translations(t) => {
                    let t: Vec<[f32; 3]> = t.collect();
                    assert_eq!(
                        t,
                        track
                            .translations
                            .iter()
                            .map(|v| v.to_array())
                            .collect::<Vec<_>>()
                    );
                }
                ReadOutputs::Rotations(r) => {
                    let r: Vec<Quat> = r.into_f32().map(Quat::from_array).collect();
                    for (got, want) in r.iter().zip(&track.rotations) {
                        assert!(got.dot(*want).abs() > 1.0 - 1e-6, "same rotation");
                    }
                    assert!(
                        r.windows(2).all(|w| w[0].dot(w[1]) >= 0.0),
                        "short-way keys"
                    );
                }
                other => panic!("unexpected channel {:?}", std::mem::discriminant(&other)),
            }
        }
    }
}

/// Offline structure rules from the spec that the importer does not all enforce.
#[test]
fn glb_accessors_views_and_buffer_are_consistent() {
    let glb = write_glb(&cabinet_nodes(), &clips()).unwrap();
    let (_, bin) = chunks(&glb);
    let gltf = gltf::Gltf::from_slice(&glb).unwrap();
    let buffer = gltf.buffers().next().unwrap();
    assert_eq!(gltf.buffers().count(), 1);
    // The BIN chunk may carry up to 3 bytes of padding beyond byteLength; ours is aligned.
    assert!(bin.len() >= buffer.length() && bin.len() - buffer.length() < 4);
    assert!(matches!(buffer.source(), gltf::buffer::Source::Bin));
    for view in gltf.views() {
        assert!(
            view.offset() + view.length() <= buffer.length(),
            "view {}",
            view.index()
        );
        assert_eq!(view.offset() % 4, 0);
    }
    for a in gltf.accessors() {
        let view = a.view().unwrap();
        let stride = view.stride().unwrap_or(a.size());
        let end = a.offset() + (a.count() - 1) * stride + a.size();
        assert!(
            end <= view.length(),
            "accessor {} overruns its view",
            a.index()
        );
        assert_eq!(
            (view.offset() + a.offset()) % a.data_type().size(),
            0,
            "component alignment"
        );
    }
    // Animation inputs carry min/max (required) that match their data.
    for anim in gltf.animations() {
        for s in anim.samplers() {
            let input = s.input();
            let t = floats(bin, &input);
            assert_eq!(input.min().unwrap()[0].as_f64().unwrap() as f32, t[0]);
            assert_eq!(
                input.max().unwrap()[0].as_f64().unwrap() as f32,
                *t.last().unwrap()
            );
        }
    }
}

#[test]
fn glb_without_animation_or_meshes() {
    let glb = write_glb(&[GlbNode::new("only", None)], &[]).unwrap();
    assert_eq!(&glb[..4], b"glTF");
    assert_eq!(u32_at(&glb, 8) as usize, glb.len());
    assert_eq!(
        20 + u32_at(&glb, 12) as usize,
        glb.len(),
        "no BIN chunk when there is no data"
    );
    let gltf = gltf::Gltf::from_slice(&glb).unwrap();
    assert_eq!(gltf.nodes().count(), 2);
    assert!(gltf.blob.is_none());
}

#[test]
fn glb_rejects_bad_input() {
    let nodes = cabinet_nodes();
    let mut cyclic = nodes.clone();
    cyclic[0].parent = Some(2);
    assert_eq!(
        write_glb(&cyclic, &[]),
        Err(GlbError::BadHierarchy { node: 0 })
    );
    let mut dangling = nodes.clone();
    dangling[3].parent = Some(99);
    assert!(matches!(
        write_glb(&dangling, &[]),
        Err(GlbError::BadHierarchy { .. })
    ));
    let mut bad_mesh = nodes.clone();
    bad_mesh[0]
        .mesh
        .as_mut()
        .unwrap()
        .triangles
        .push([0, 1, 999]);
    assert!(matches!(
        write_glb(&bad_mesh, &[]),
        Err(GlbError::BadMesh { node: 0, .. })
    ));
    let mut zero_q = nodes.clone();
    zero_q[1].rotation = Quat::from_xyzw(0.0, 0.0, 0.0, 0.0);
    assert_eq!(
        write_glb(&zero_q, &[]),
        Err(GlbError::BadTransform { node: 1 })
    );

    let mut c = clips();
    c[0].times = vec![0.0, 0.5, 0.5, 1.0];
    assert!(
        matches!(write_glb(&nodes, &c), Err(GlbError::BadClip { .. })),
        "non-increasing times"
    );
    let mut c = clips();
    c[0].tracks[0].rotations.pop();
    assert!(
        matches!(write_glb(&nodes, &c), Err(GlbError::BadClip { .. })),
        "key count mismatch"
    );
    let mut c = clips();
    let dup = c[0].tracks[0].clone();
    c[0].tracks.push(dup);
    assert!(
        matches!(write_glb(&nodes, &c), Err(GlbError::BadClip { .. })),
        "two tracks for one node"
    );
    let mut c = clips();
    c[1].times[0] = -1.0;
    assert!(
        matches!(write_glb(&nodes, &c), Err(GlbError::BadClip { .. })),
        "negative time"
    );
}
