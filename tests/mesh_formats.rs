//! Known-answer, malformed-input and real-asset tests for the mesh loaders.
mod common;

use articheck::mesh::{self, LoadedMesh, MeshErrorKind, MeshFormat, TriMesh};
use glam::{EulerRot, Mat3, Vec3};
use std::path::{Path, PathBuf};

// ---------------------------------------------------------------- fixtures

/// Unit cube [0,1]³; corner index bits: 1 = +x, 2 = +y, 4 = +z.
fn cube_corner(i: u32) -> Vec3 {
    Vec3::new((i & 1) as f32, ((i >> 1) & 1) as f32, ((i >> 2) & 1) as f32)
}

/// Faces counter-clockwise seen from outside.
const CUBE_QUADS: [[u32; 4]; 6] = [
    [0, 2, 3, 1],
    [4, 5, 7, 6],
    [0, 1, 5, 4],
    [2, 6, 7, 3],
    [0, 4, 6, 2],
    [1, 3, 7, 5],
];

fn cube_triangles() -> Vec<[Vec3; 3]> {
    CUBE_QUADS
        .iter()
        .flat_map(|&[a, b, c, d]| [[a, b, c], [a, c, d]])
        .map(|t| t.map(cube_corner))
        .collect()
}

fn signed_volume(m: &TriMesh) -> f64 {
    (0..m.triangle_count())
        .filter_map(|i| m.corners(i))
        .map(|[a, b, c]| a.as_dvec3().dot(b.as_dvec3().cross(c.as_dvec3())) / 6.0)
        .sum()
}

/// Asserts the mesh is the unit cube mapped through `f`: 8 shared corners, 12 triangles.
fn assert_cube(m: &TriMesh, f: impl Fn(Vec3) -> Vec3, volume: f64) {
    assert_eq!(m.triangle_count(), 12);
    assert_eq!(
        m.vertices.len(),
        8,
        "corners should stay shared: {:?}",
        m.vertices
    );
    for i in 0..8 {
        let want = f(cube_corner(i));
        assert!(
            m.vertices.iter().any(|v| v.abs_diff_eq(want, 1e-6)),
            "corner {want} missing from {:?}",
            m.vertices
        );
    }
    assert!(
        (signed_volume(m) - volume).abs() < 1e-5,
        "volume {} (inside out?)",
        signed_volume(m)
    );
}

fn load_bytes(bytes: &[u8], name: &str) -> Result<LoadedMesh, mesh::MeshError> {
    let path = Path::new(name);
    mesh::load_bytes(bytes, MeshFormat::from_path(path).unwrap(), path)
}

fn cube_obj() -> String {
    let mut s = String::from("# unit cube\nmtllib cube.mtl\no cube\n");
    for i in 0..8 {
        let v = cube_corner(i);
        s += &format!("v {} {} {}\n", v.x, v.y, v.z);
    }
    for q in CUBE_QUADS {
        s += &format!(
            "f {}/1/1 {}/1/1 {}/1/1 {}/1/1\n",
            q[0] + 1,
            q[1] + 1,
            q[2] + 1,
            q[3] + 1
        );
    }
    s
}

fn cube_ascii_stl() -> String {
    let mut s = String::from("solid cube\n");
    for t in cube_triangles() {
        s += "  facet normal 0 0 0\n    outer loop\n";
        for v in t {
            s += &format!("      vertex {:e} {:e} {:e}\n", v.x, v.y, v.z);
        }
        s += "    endloop\n  endfacet\n";
    }
    s + "endsolid cube\n"
}

fn binary_stl(tris: &[[Vec3; 3]]) -> Vec<u8> {
    let mut out = b"solid binary file whose header starts like ASCII".to_vec();
    out.resize(80, b' ');
    out.extend_from_slice(&(tris.len() as u32).to_le_bytes());
    for t in tris {
        out.extend_from_slice(&[0; 12]);
        for v in t {
            for x in v.to_array() {
                out.extend_from_slice(&x.to_le_bytes());
            }
        }
        out.extend_from_slice(&[0; 2]);
    }
    out
}

/// A COLLADA cube in centimetres, Y up, placed by a `<translate>` of 50 cm along x.
fn cube_dae() -> String {
    let positions: Vec<String> = (0..8)
        .map(|i| {
            let v = cube_corner(i) * 100.0;
            format!("{} {} {}", v.x, v.y, v.z)
        })
        .collect();
    // Interleave a dummy normal index (offset 1) to exercise the input stride.
    let p: Vec<String> = CUBE_QUADS
        .iter()
        .flatten()
        .map(|i| format!("{i} 0"))
        .collect();
    format!(
        r##"<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="centimeter" meter="0.01"/><up_axis>Y_UP</up_axis></asset>
  <library_geometries>
    <geometry id="cube" name="cube"><mesh>
      <source id="cube-pos"><float_array id="cube-pos-array" count="24">{}</float_array>
        <technique_common><accessor source="#cube-pos-array" count="8" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common></source>
      <source id="cube-nrm"><float_array id="cube-nrm-array" count="3">0 0 1</float_array>
        <technique_common><accessor source="#cube-nrm-array" count="1" stride="3"/></technique_common></source>
      <vertices id="cube-vtx"><input semantic="POSITION" source="#cube-pos"/></vertices>
      <polylist count="6">
        <input semantic="VERTEX" source="#cube-vtx" offset="0"/>
        <input semantic="NORMAL" source="#cube-nrm" offset="1"/>
        <vcount>4 4 4 4 4 4</vcount>
        <p>{}</p>
      </polylist>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="scene"><node id="n"><translate>50 0 0</translate><instance_geometry url="#cube"/></node></visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>"##,
        positions.join(" "),
        p.join(" ")
    )
}

/// Cube positions (96 bytes) then u16 indices (72 bytes).
fn cube_bin() -> Vec<u8> {
    let mut bin = Vec::new();
    for i in 0..8 {
        for x in cube_corner(i).to_array() {
            bin.extend_from_slice(&x.to_le_bytes());
        }
    }
    for &[a, b, c, d] in &CUBE_QUADS {
        for i in [a, b, c, a, c, d] {
            bin.extend_from_slice(&(i as u16).to_le_bytes());
        }
    }
    bin
}

/// Node 0 translates by (1,2,3); its child node 1 translates by (0,0,1), scales by 2 and holds the cube.
fn cube_gltf_json(buffer: &str, extensions: &str) -> String {
    format!(
        r#"{{"asset":{{"version":"2.0"}},{extensions}"scene":0,"scenes":[{{"nodes":[0]}}],
"nodes":[{{"translation":[1,2,3],"children":[1]}},{{"translation":[0,0,1],"scale":[2,2,2],"mesh":0}}],
"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"indices":1,"mode":4}}]}}],
"accessors":[{{"bufferView":0,"componentType":5126,"count":8,"type":"VEC3","min":[0,0,0],"max":[1,1,1]}},
{{"bufferView":1,"componentType":5123,"count":36,"type":"SCALAR"}}],
"bufferViews":[{{"buffer":0,"byteOffset":0,"byteLength":96}},{{"buffer":0,"byteOffset":96,"byteLength":72}}],
"buffers":[{{{buffer}"byteLength":168}}]}}"#
    )
}

fn glb(json: &str, bin: &[u8]) -> Vec<u8> {
    let mut json = json.as_bytes().to_vec();
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    let mut bin = bin.to_vec();
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut out = b"glTF".to_vec();
    for w in [2, total as u32, json.len() as u32, 0x4E4F_534A] {
        out.extend_from_slice(&w.to_le_bytes());
    }
    out.extend_from_slice(&json);
    for w in [bin.len() as u32, 0x004E_4942] {
        out.extend_from_slice(&w.to_le_bytes());
    }
    out.extend_from_slice(&bin);
    out
}

fn base64(bytes: &[u8]) -> String {
    const ABC: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::new();
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
        for k in 0..4 {
            s.push(if k <= chunk.len() {
                ABC[(n >> (18 - 6 * k) & 63) as usize] as char
            } else {
                '='
            });
        }
    }
    s
}

/// glTF's Y up to Z up: (x, y, z) → (x, -z, y).
fn z_up(v: Vec3) -> Vec3 {
    Vec3::new(v.x, -v.z, v.y)
}

/// glTF coordinates are used as they are (see src/mesh/gltf.rs for why).
fn gltf_cube_expected(v: Vec3) -> Vec3 {
    Vec3::new(1.0, 2.0, 4.0) + 2.0 * v
}

// ---------------------------------------------------------------- known answers

#[test]
fn obj_cube_of_quads() {
    let l = load_bytes(cube_obj().as_bytes(), "/nonexistent/cube.obj").unwrap();
    assert_cube(&l.mesh, |v| v, 1.0);
    assert!(
        l.notes.iter().any(|n| n.contains("cube.mtl")),
        "missing .mtl should be a note"
    );
}

#[test]
fn ascii_stl_cube_is_welded() {
    let l = load_bytes(cube_ascii_stl().as_bytes(), "cube.STL").unwrap();
    assert_cube(&l.mesh, |v| v, 1.0);
}

#[test]
fn binary_stl_cube_starting_with_solid() {
    let l = load_bytes(&binary_stl(&cube_triangles()), "cube.stl").unwrap();
    assert_cube(&l.mesh, |v| v, 1.0);
}

#[test]
fn collada_cube_units_translate_and_y_up() {
    let l = load_bytes(cube_dae().as_bytes(), "cube.dae").unwrap();
    assert_cube(&l.mesh, |v| z_up(v + Vec3::new(0.5, 0.0, 0.0)), 1.0);
}

#[test]
fn glb_cube_with_node_hierarchy() {
    let bytes = glb(&cube_gltf_json("", ""), &cube_bin());
    let l = load_bytes(&bytes, "cube.glb").unwrap();
    assert_cube(&l.mesh, gltf_cube_expected, 8.0);
}

#[test]
fn gltf_with_data_uri_and_external_buffer() {
    let uri = format!(
        r#""uri":"data:application/octet-stream;base64,{}","#,
        base64(&cube_bin())
    );
    let l = load_bytes(cube_gltf_json(&uri, "").as_bytes(), "cube.gltf").unwrap();
    assert_cube(&l.mesh, gltf_cube_expected, 8.0);

    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("cube data.bin"), cube_bin()).unwrap();
    let gltf = dir.path().join("cube.gltf");
    std::fs::write(&gltf, cube_gltf_json(r#""uri":"cube%20data.bin","#, "")).unwrap();
    assert_cube(&mesh::load(&gltf).unwrap().mesh, gltf_cube_expected, 8.0);

    std::fs::write(&gltf, cube_gltf_json(r#""uri":"gone.bin","#, "")).unwrap();
    let e = mesh::load(&gltf).unwrap_err();
    assert!(
        matches!(e.kind, MeshErrorKind::Unreadable(_)) && e.to_string().contains("gone.bin"),
        "{e}"
    );
}

/// A non-indexed triangle under a mirroring node, plus a points primitive.
#[test]
fn glb_non_indexed_mirrored_and_points() {
    let json = r#"{"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],
"nodes":[{"scale":[-1,1,1],"mesh":0}],
"meshes":[{"primitives":[{"attributes":{"POSITION":0}},{"attributes":{"POSITION":0},"mode":0}]}],
"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}],
"bufferViews":[{"buffer":0,"byteLength":36}],"buffers":[{"byteLength":36}]}"#;
    let bin: Vec<u8> = [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]
        .iter()
        .flat_map(|x| x.to_le_bytes())
        .collect();
    let l = load_bytes(&glb(json, &bin), "tri.glb").unwrap();
    assert_eq!(
        l.mesh.vertices,
        vec![
            Vec3::ZERO,
            Vec3::new(-1.0, 0.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0)
        ]
    );
    // Mirrored, so the winding is flipped back: the normal still faces +Z.
    assert_eq!(l.mesh.triangles, vec![[0, 2, 1]]);
    let [a, b, c] = l.mesh.corners(0).unwrap();
    assert!((b - a).cross(c - a).z > 0.0);
    assert!(
        l.notes.iter().any(|n| n.contains("Points")),
        "{:?}",
        l.notes
    );
}

#[test]
fn compressed_gltf_is_unsupported_by_name() {
    for ext in ["KHR_draco_mesh_compression", "EXT_meshopt_compression"] {
        let json = cube_gltf_json("", &format!(r#""extensionsUsed":["{ext}"],"#));
        let e = load_bytes(&glb(&json, &cube_bin()), "c.glb").unwrap_err();
        assert!(
            matches!(&e.kind, MeshErrorKind::Unsupported(m) if m.contains(ext)),
            "{e}"
        );
    }
}

// ---------------------------------------------------------------- malformed input

fn assert_malformed(bytes: &[u8], name: &str, line: Option<usize>) {
    match load_bytes(bytes, name) {
        Err(e) => match e.kind {
            MeshErrorKind::Malformed { line: got, .. } => {
                assert_eq!(got, line, "{name}: {e}");
                assert!(
                    e.to_string().contains(name),
                    "error should name the file: {e}"
                );
            }
            k => panic!("{name}: expected Malformed, got {k:?}"),
        },
        Ok(l) => panic!(
            "{name}: expected an error, loaded {} triangles",
            l.mesh.triangle_count()
        ),
    }
}

#[test]
fn malformed_inputs_are_errors_not_panics() {
    let mut stl = binary_stl(&cube_triangles());
    stl.truncate(stl.len() - 20);
    assert_malformed(&stl, "truncated.stl", None);
    assert_malformed(&stl[..60], "header_only.stl", None);
    assert_malformed(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "zero.obj", Some(4));
    assert_malformed(
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n",
        "range.obj",
        Some(4),
    );
    assert_malformed(
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf -4 1 2\n",
        "negative.obj",
        Some(4),
    );
    assert_malformed(b"v 0 0 0\nv 1 0 zero\n", "garbage.obj", Some(2));
    assert_malformed(
        b"<?xml version='1.0'?><COLLADA><unclosed></COLLADA>",
        "broken.dae",
        Some(1),
    );
    assert_malformed(b"solid but not xml", "not_xml.dae", Some(1));
    assert_malformed(b"<html/>", "html.dae", None);
    assert_malformed(b"glTF\x02\0\0\0\x08\0\0\0", "short.glb", None);
    assert_malformed(b"glTF\x07\0\0\0\x40\0\0\0", "version.glb", None);
    let mut cut = glb(&cube_gltf_json("", ""), &cube_bin());
    cut.truncate(cut.len() - 30);
    assert_malformed(&cut, "cut.glb", None);
    for name in [
        "empty.obj",
        "empty.stl",
        "empty.dae",
        "empty.glb",
        "empty.gltf",
    ] {
        assert_malformed(b"", name, None);
    }
}

#[test]
fn fuzzed_bytes_never_panic() {
    let seeds: Vec<Vec<u8>> = vec![
        cube_obj().into_bytes(),
        cube_ascii_stl().into_bytes(),
        binary_stl(&cube_triangles()),
        cube_dae().into_bytes(),
        glb(&cube_gltf_json("", ""), &cube_bin()),
    ];
    let names = ["f.obj", "f.stl", "f.stl", "f.dae", "f.glb"];
    let mut state = 0x9E37_79B9_7F4A_7C15u64;
    for (seed, name) in seeds.iter().zip(names) {
        for _ in 0..300 {
            let mut bytes = seed.clone();
            for _ in 0..4 {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                let at = (state % bytes.len() as u64) as usize;
                match state >> 62 {
                    0 => bytes.truncate(at.max(1)),
                    1 => bytes[at] = (state >> 32) as u8,
                    _ => bytes[at] ^= 1 << ((state >> 40) % 8),
                }
            }
            let _ = load_bytes(&bytes, name);
        }
    }
}

#[test]
fn load_reports_missing_and_unknown_files() {
    let e = mesh::load(Path::new("/nonexistent/dir/x.obj")).unwrap_err();
    assert_eq!(e.kind, MeshErrorKind::NotFound);
    let e = mesh::load(Path::new("x.ply")).unwrap_err();
    assert!(matches!(e.kind, MeshErrorKind::Unsupported(_)));
}

// ---------------------------------------------------------------- real assets

fn mesh_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            mesh_files(&p, out);
        } else if MeshFormat::from_path(&p).is_some() {
            out.push(p);
        }
    }
}

/// Triangle count computed without the loaders, from the file's own declarations.
fn independent_triangle_count(path: &Path) -> usize {
    let bytes = std::fs::read(path).unwrap();
    match MeshFormat::from_path(path).unwrap() {
        MeshFormat::Obj => String::from_utf8_lossy(&bytes)
            .lines()
            .filter_map(|l| l.trim().strip_prefix("f "))
            .map(|f| f.split_whitespace().count().saturating_sub(2))
            .sum(),
        MeshFormat::Stl => {
            let n = u32::from_le_bytes(bytes[80..84].try_into().unwrap()) as usize;
            if 84 + 50 * n == bytes.len() {
                n
            } else {
                String::from_utf8_lossy(&bytes).matches("endloop").count()
            }
        }
        MeshFormat::Collada => collada_declared_triangles(std::str::from_utf8(&bytes).unwrap()),
        MeshFormat::Glb | MeshFormat::Gltf => gltf_declared_triangles(&bytes),
    }
}

/// `<triangles count>` plus Σ(vcount − 2) of polylists, weighted by how often each geometry is instanced.
fn collada_declared_triangles(text: &str) -> usize {
    let doc = roxmltree::Document::parse(text).unwrap();
    let instances = |id: &str| {
        doc.descendants()
            .filter(|n| {
                n.has_tag_name((
                    "http://www.collada.org/2005/11/COLLADASchema",
                    "instance_geometry",
                ))
            })
            .filter(|n| n.attribute("url") == Some(&format!("#{id}")))
            .count()
    };
    doc.descendants()
        .filter(|n| n.tag_name().name() == "geometry")
        .map(|g| {
            let per_geometry: usize = g
                .descendants()
                .map(|p| match p.tag_name().name() {
                    "triangles" => p.attribute("count").unwrap().parse().unwrap(),
                    "polylist" => p
                        .children()
                        .find(|c| c.tag_name().name() == "vcount")
                        .and_then(|v| v.text())
                        .unwrap_or("")
                        .split_whitespace()
                        .map(|c| c.parse::<usize>().unwrap() - 2)
                        .sum(),
                    _ => 0,
                })
                .sum();
            per_geometry * instances(g.attribute("id").unwrap())
        })
        .sum()
}

/// For every node with a mesh, the index (or vertex) count / 3 of its triangle-list primitives.
fn gltf_declared_triangles(bytes: &[u8]) -> usize {
    let json_len = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
    let j: serde_json::Value = serde_json::from_slice(&bytes[20..20 + json_len]).unwrap();
    let nodes = j["nodes"].as_array().unwrap();
    nodes
        .iter()
        .filter_map(|n| n["mesh"].as_u64())
        .flat_map(|m| {
            j["meshes"][m as usize]["primitives"]
                .as_array()
                .unwrap()
                .iter()
        })
        .map(|p| {
            assert_eq!(
                p["mode"].as_u64().unwrap_or(4),
                4,
                "only triangle lists are counted here"
            );
            let accessor = p["indices"]
                .as_u64()
                .or(p["attributes"]["POSITION"].as_u64())
                .unwrap();
            j["accessors"][accessor as usize]["count"].as_u64().unwrap() as usize / 3
        })
        .sum()
}

#[test]
fn every_shared_asset_mesh_loads_with_the_declared_triangle_count() {
    let Some(assets) = common::shared_assets() else {
        return;
    };
    let mut files = Vec::new();
    mesh_files(&assets, &mut files);
    assert!(
        files.len() > 300,
        "expected the whole corpus, found {} mesh files",
        files.len()
    );
    let mut failures = Vec::new();
    for path in &files {
        let rel = path.strip_prefix(&assets).unwrap().display().to_string();
        match mesh::load(path) {
            Ok(l) if l.mesh.is_empty() => failures.push(format!("{rel}: no triangles")),
            Ok(l) => {
                let want = independent_triangle_count(path);
                if l.mesh.triangle_count() != want {
                    failures.push(format!(
                        "{rel}: {} triangles, file declares {want}",
                        l.mesh.triangle_count()
                    ));
                }
                if l.mesh
                    .triangles
                    .iter()
                    .flatten()
                    .any(|&i| i as usize >= l.mesh.vertices.len())
                {
                    failures.push(format!("{rel}: index out of range"));
                }
            }
            Err(e) => failures.push(e.to_string()),
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} files failed:\n{}",
        failures.len(),
        files.len(),
        failures.join("\n")
    );
}

fn floats(s: Option<&str>, default: [f32; 3]) -> Vec3 {
    match s {
        Some(s) => {
            let v: Vec<f32> = s.split_whitespace().map(|w| w.parse().unwrap()).collect();
            Vec3::new(v[0], v[1], v[2])
        }
        None => Vec3::from_array(default),
    }
}

/// URDF `<origin>` as (rotation, translation); rpy is fixed-axis roll, pitch, yaw = Rz·Ry·Rx.
fn origin(element: roxmltree::Node) -> (Mat3, Vec3) {
    let o = element.children().find(|c| c.has_tag_name("origin"));
    let rpy = floats(o.and_then(|o| o.attribute("rpy")), [0.0; 3]);
    let xyz = floats(o.and_then(|o| o.attribute("xyz")), [0.0; 3]);
    (Mat3::from_euler(EulerRot::ZYX, rpy.z, rpy.y, rpy.x), xyz)
}

fn aabb_of(points: impl Iterator<Item = Vec3>) -> (Vec3, Vec3) {
    points.fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), p| {
        (lo.min(p), hi.max(p))
    })
}

/// Largest per-face distance between two boxes.
fn box_gap(a: (Vec3, Vec3), b: (Vec3, Vec3)) -> f32 {
    (a.0 - b.0).abs().max((a.1 - b.1).abs()).max_element()
}

/// The fridge's visuals are GLB and its collisions 60+ boxes: per link, compare the
/// visual mesh bounds (in the link frame, via the visual origin) with the union of the
/// collision boxes (via their origins).
///
/// Finding: the GLBs are authored Z-up, contrary to glTF's Y-up convention (the URDF's
/// `root_rotation` joint of -90° about X exists to stand them up in Habitat's Y-up world).
/// So the loader's spec-mandated Y→Z conversion turns the visuals 90° away from the
/// boxes (by 0.36 to 1.56 m), while the unconverted geometry matches the union of the
/// collision boxes and cylinders to under a millimetre.
#[test]
fn fridge_glb_visuals_against_collision_boxes() {
    let Some(assets) = common::shared_assets() else {
        return;
    };
    let dir = assets.join("genesis/fridge0015_glb");
    let text =
        std::fs::read_to_string(dir.join("d1bb1e76ecd549767fd650aa211e3ce29be75ad6.urdf")).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let mut checked = 0;
    for link in doc.descendants().filter(|n| n.has_tag_name("link")) {
        let Some(visual) = link.children().find(|c| c.has_tag_name("visual")) else {
            continue;
        };
        let file = visual
            .descendants()
            .find(|n| n.has_tag_name("mesh"))
            .unwrap()
            .attribute("filename")
            .unwrap();
        let (vr, vt) = origin(visual);
        let mut corners = Vec::new();
        let mut cylinder_corners = Vec::new();
        for collision in link.children().filter(|c| c.has_tag_name("collision")) {
            let (r, t) = origin(collision);
            let geometry = collision.descendants();
            for g in geometry.filter(|n| n.has_tag_name("box") || n.has_tag_name("cylinder")) {
                // A cylinder (axis local Z) is bounded by its circumscribed box.
                let half = if g.has_tag_name("box") {
                    floats(g.attribute("size"), [0.0; 3]) * 0.5
                } else {
                    let radius: f32 = g.attribute("radius").unwrap().parse().unwrap();
                    let length: f32 = g.attribute("length").unwrap().parse().unwrap();
                    Vec3::new(radius, radius, length / 2.0)
                };
                let placed = (0..8).map(|i| r * (half * (cube_corner(i) * 2.0 - Vec3::ONE)) + t);
                if g.has_tag_name("box") {
                    corners.extend(placed);
                } else {
                    cylinder_corners.extend(placed);
                }
            }
        }
        let boxes_only = aabb_of(corners.iter().copied());
        corners.extend(cylinder_corners);
        let boxes = aabb_of(corners.into_iter());

        let loaded = mesh::load(&dir.join(file)).unwrap().mesh;
        let (lo, hi) = loaded.aabb().unwrap();
        let in_link = |m: &TriMesh| aabb_of(m.vertices.iter().map(|&v| vr * v + vt));
        let raw = in_link(&loaded);
        let converted = in_link(&loaded.transformed(&mesh::y_up_to_z_up()));
        let (converted_gap, raw_gap) = (box_gap(converted, boxes), box_gap(raw, boxes));
        let name = link.attribute("name").unwrap();
        println!(
            "{name}: collision boxes+cylinders {boxes:?} (boxes only differ from unconverted GLB by {:.4} m); \
             Z-up-converted GLB {lo}..{hi} differs by {converted_gap:.4} m; \
             unconverted GLB {raw:?} differs by {raw_gap:.4} m; per face lo {} hi {}",
            box_gap(raw, boxes_only),
            raw.0 - boxes.0,
            raw.1 - boxes.1,
        );
        // Measured: 0.9 mm for the body (its four foot cylinders reach the floor, the boxes
        // stop 13.8 mm above it), 0.1 mm for each door.
        assert!(
            raw_gap < 0.002,
            "{name}: unconverted GLB vs collision shapes {raw_gap} m"
        );
        assert!(
            converted_gap > 0.25,
            "{name}: a Y→Z turn would also agree; the fridge no longer tells the conventions apart"
        );
        checked += 1;
    }
    assert_eq!(checked, 3, "body and two doors");
}
