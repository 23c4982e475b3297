//! Stable-Rust companion of the cargo-fuzz targets in `tests/fuzz/`: throws about
//! 20,000 mutated inputs at the URDF entry point (`Asset::from_bytes` + every check)
//! and at every mesh decoder (`mesh::load_bytes`). Deterministic (fixed seeds), so a
//! failure reproduces; the failing input is written to the temp dir and named.

mod common;

use articheck::mesh::{MeshFormat, load_bytes};
use articheck::model::{Asset, LoadOptions};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};

/// xorshift64*: tiny and reproducible.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn below(&mut self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            (self.next() % n as u64) as usize
        }
    }
}

/// Tokens that tend to reach unusual paths in text formats.
const TOKENS: &[&[u8]] = &[
    b"nan",
    b"NaN",
    b"inf",
    b"-inf",
    b"1e309",
    b"-0",
    b"0",
    b"4294967295",
    b"-1",
    b"18446744073709551616",
    b"1e-320",
    b"<",
    b">",
    b"\"",
    b"/>",
    b"</",
    b"&amp;",
    b"&#0;",
    b"&lol;",
    b"<![CDATA[",
    b"]]>",
    b"<!--",
    b"-->",
    b"\n",
    b"\r\n",
    b" ",
    b"\0",
    b"\xff",
    b"\xc3",
    b"f 1 2 3\n",
    b"f -1 -2 -3\n",
    b"f 0 0 0\n",
    b"v 1 2\n",
    b"facet normal",
    b"endsolid",
    b"solid",
    b"package://",
    b"../../../../",
    b"file:///",
    b"<joint",
    b"<link",
    b"<mimic joint=\"",
    b"type=\"revolute\"",
    b"type=\"floating\"",
    b"<limit",
    b"<mesh filename=\"",
    b"scale=\"0 0 0\"",
    b"<inertia",
    b"{",
    b"}",
    b"[",
    b"]",
    b"\"accessors\"",
    b"\"bufferViews\"",
    b"\"byteOffset\":",
    b"\"count\":",
    b"glTF",
    b"<p>",
    b"<float_array",
    b"count=\"",
    b"stride=\"",
    b"<input",
    b"offset=\"",
];

fn mutate(rng: &mut Rng, seed: &[u8]) -> Vec<u8> {
    let mut v = seed.to_vec();
    for _ in 0..1 + rng.below(6) {
        let len = v.len();
        match rng.below(9) {
            0 if len > 0 => {
                let i = rng.below(len);
                v[i] ^= 1 << rng.below(8);
            }
            1 if len > 0 => {
                let i = rng.below(len);
                v[i] = rng.next() as u8;
            }
            2 => {
                let t = TOKENS[rng.below(TOKENS.len())];
                let i = rng.below(len + 1);
                v.splice(i..i, t.iter().copied());
            }
            3 if len > 0 => {
                let i = rng.below(len);
                let n = rng.below((len - i).min(64) + 1);
                v.drain(i..i + n);
            }
            4 if len > 0 => {
                let i = rng.below(len);
                let n = rng.below((len - i).min(256) + 1);
                let chunk: Vec<u8> = v[i..i + n].to_vec();
                let j = rng.below(len + 1);
                v.splice(j..j, chunk);
            }
            5 => v.truncate(rng.below(len + 1)),
            6 if len >= 4 => {
                // binary fields: overwrite a little-endian u32 with an extreme value
                let i = rng.below(len - 3);
                let x: u32 = [0, 1, u32::MAX, 0x7fff_ffff, 0x8000_0000][rng.below(5)];
                v[i..i + 4].copy_from_slice(&x.to_le_bytes());
            }
            7 if len > 0 => {
                // replace a number-looking run with a token
                let i = rng.below(len);
                let mut j = i;
                while j < len && (v[j].is_ascii_digit() || v[j] == b'.' || v[j] == b'-') {
                    j += 1;
                }
                let t = TOKENS[rng.below(12)];
                v.splice(i..j, t.iter().copied());
            }
            _ => {
                let n = rng.below(32);
                for _ in 0..n {
                    v.push(rng.next() as u8);
                }
            }
        }
    }
    v
}

fn failure(kind: &str, input: &[u8]) -> PathBuf {
    let dir = std::env::temp_dir().join("articheck-robustness");
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(format!("{kind}-{:016x}.bin", fnv(input)));
    std::fs::write(&p, input).unwrap();
    p
}

fn fnv(b: &[u8]) -> u64 {
    b.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &x| {
        (h ^ x as u64).wrapping_mul(0x100_0000_01b3)
    })
}

fn quiet_panics<T>(f: impl FnOnce() -> T) -> std::thread::Result<T> {
    catch_unwind(AssertUnwindSafe(f))
}

fn urdf_seeds(tmp: &Path) -> Vec<Vec<u8>> {
    let mut seeds: Vec<Vec<u8>> = Vec::new();
    for u in articheck::scenario::generate("all", tmp, 0).unwrap() {
        let b = std::fs::read(&u).unwrap();
        if b.len() < 64 * 1024 {
            seeds.push(b);
        }
    }
    if let Some(root) = common::shared_assets() {
        for rel in [
            "kitchen-models/11361_trashcan/mobility.urdf",
            "example-robot-data/double_pendulum_continuous/example-robot-data/robots/double_pendulum_description/urdf/double_pendulum_continuous.urdf",
            "urdformer/label13/output/label13.urdf",
            "genesis/fridge0015_glb/d1bb1e76ecd549767fd650aa211e3ce29be75ad6.urdf",
        ] {
            if let Ok(b) = std::fs::read(root.join(rel)) {
                seeds.push(b);
            }
        }
    }
    seeds
}

#[test]
fn urdf_entry_point_survives_mutated_inputs() {
    let tmp = tempfile::tempdir().unwrap();
    let seeds = urdf_seeds(tmp.path());
    assert!(seeds.len() > 20);
    // A folder holding the fixtures' meshes, so mutated references still hit real
    // files sometimes; sandboxed, so nothing outside it is read.
    let valid = tmp.path().join("broken/valid/model.urdf");
    let options = LoadOptions {
        sandbox: true,
        ..Default::default()
    };
    let mut rng = Rng(0x5EED_0001);
    let n = 10_000;
    for i in 0..n {
        let seed = &seeds[i % seeds.len()];
        let input = mutate(&mut rng, seed);
        let r = quiet_panics(|| {
            let a = Asset::from_bytes(&valid, &input, &options);
            articheck::checks::run_all(&a)
        });
        if r.is_err() {
            panic!(
                "URDF input #{i} panicked; saved to {}",
                failure("urdf", &input).display()
            );
        }
    }
}

fn tiny_meshes() -> Vec<(MeshFormat, Vec<u8>)> {
    let obj = b"mtllib missing.mtl\no a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvt 0 0\nvn 0 0 1\nf 1/1/1 2/1/1 3/1/1\nf 1//1 3//1 4//1 2//1\no b\nf -1 -2 -3\n".to_vec();
    let ascii_stl = b"solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n".to_vec();
    let mut bin_stl = vec![0u8; 80];
    bin_stl.extend(2u32.to_le_bytes());
    for t in 0..2 {
        bin_stl.extend([0f32; 3].iter().flat_map(|f| f.to_le_bytes()));
        for v in [[0.0f32, 0.0, t as f32], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
            bin_stl.extend(v.iter().flat_map(|f| f.to_le_bytes()));
        }
        bin_stl.extend([0u8, 0]);
    }
    let dae = br##"<?xml version="1.0"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
<asset><unit meter="0.01"/><up_axis>Y_UP</up_axis></asset>
<library_geometries><geometry id="g"><mesh>
<source id="p"><float_array id="pa" count="9">0 0 0 1 0 0 0 1 0</float_array>
<technique_common><accessor source="#pa" count="3" stride="3"><param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common></source>
<vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
<triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></triangles>
<polylist count="1"><input semantic="VERTEX" source="#v" offset="0"/><vcount>3</vcount><p>0 1 2</p></polylist>
</mesh></geometry></library_geometries>
<library_visual_scenes><visual_scene id="s"><node><matrix>1 0 0 1 0 1 0 0 0 0 1 0 0 0 0 1</matrix><instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>
<scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
"##
    .to_vec();
    // glTF with an embedded base64 buffer: 3 f32 positions + 3 u16 indices.
    let mut buf = Vec::new();
    for v in [[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
        buf.extend(v.iter().flat_map(|f| f.to_le_bytes()));
    }
    buf.extend([0u16, 1, 2].iter().flat_map(|i| i.to_le_bytes()));
    buf.extend([0u8, 0]);
    let b64 = base64(&buf);
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0,"translation":[1,2,3]}}],
"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"indices":1}}]}}],
"buffers":[{{"byteLength":{},"uri":"data:application/octet-stream;base64,{b64}"}}],
"bufferViews":[{{"buffer":0,"byteOffset":0,"byteLength":36}},{{"buffer":0,"byteOffset":36,"byteLength":6}}],
"accessors":[{{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}},{{"bufferView":1,"componentType":5123,"count":3,"type":"SCALAR"}}]}}"#,
        buf.len()
    );
    // The same as GLB: JSON chunk + BIN chunk.
    let json_glb = json.replace(
        &format!(",\"uri\":\"data:application/octet-stream;base64,{b64}\""),
        "",
    );
    let mut jb = json_glb.into_bytes();
    while jb.len() % 4 != 0 {
        jb.push(b' ');
    }
    let mut glb = Vec::new();
    glb.extend(b"glTF");
    glb.extend(2u32.to_le_bytes());
    glb.extend(((12 + 8 + jb.len() + 8 + buf.len()) as u32).to_le_bytes());
    glb.extend((jb.len() as u32).to_le_bytes());
    glb.extend(b"JSON");
    glb.extend(&jb);
    glb.extend((buf.len() as u32).to_le_bytes());
    glb.extend(b"BIN\0");
    glb.extend(&buf);
    vec![
        (MeshFormat::Obj, obj),
        (MeshFormat::Stl, ascii_stl),
        (MeshFormat::Stl, bin_stl),
        (MeshFormat::Collada, dae),
        (MeshFormat::Gltf, json.into_bytes()),
        (MeshFormat::Glb, glb),
    ]
}

fn base64(b: &[u8]) -> String {
    const A: &[u8] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::new();
    for c in b.chunks(3) {
        let n = (c[0] as u32) << 16
            | (*c.get(1).unwrap_or(&0) as u32) << 8
            | *c.get(2).unwrap_or(&0) as u32;
        for k in 0..4 {
            if k <= c.len() {
                s.push(A[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                s.push('=');
            }
        }
    }
    s
}

/// Small real files of each format from the corpus, when present.
fn corpus_meshes() -> Vec<(MeshFormat, Vec<u8>)> {
    let Some(root) = common::shared_assets() else {
        return Vec::new();
    };
    let mut best: std::collections::BTreeMap<&str, Vec<(u64, PathBuf)>> = Default::default();
    fn walk(d: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(d).into_iter().flatten().flatten() {
            let p = e.path();
            if p.is_dir() {
                walk(&p, out);
            } else {
                out.push(p);
            }
        }
    }
    let mut files = Vec::new();
    walk(&root, &mut files);
    for p in files {
        let Some(ext) = p.extension().and_then(|e| e.to_str()) else {
            continue;
        };
        let key = match ext.to_ascii_lowercase().as_str() {
            "obj" => "obj",
            "stl" => "stl",
            "dae" => "dae",
            "glb" => "glb",
            _ => continue,
        };
        let len = std::fs::metadata(&p).unwrap().len();
        if len < 48 * 1024 {
            best.entry(key).or_default().push((len, p));
        }
    }
    let mut out = Vec::new();
    for (_, mut v) in best {
        v.sort();
        for (_, p) in v.into_iter().take(3) {
            let f = MeshFormat::from_path(&p).unwrap();
            out.push((f, std::fs::read(&p).unwrap()));
        }
    }
    out
}

#[test]
fn mesh_decoders_survive_mutated_inputs() {
    let mut seeds = tiny_meshes();
    for (f, b) in &seeds {
        assert!(
            load_bytes(b, *f, Path::new("/nonexistent/seed"))
                .is_ok_and(|m| m.mesh.triangle_count() > 0),
            "seed for {f:?} should load"
        );
    }
    seeds.extend(corpus_meshes());
    let formats = [
        (MeshFormat::Obj, "/nonexistent/m.obj"),
        (MeshFormat::Stl, "/nonexistent/m.stl"),
        (MeshFormat::Collada, "/nonexistent/m.dae"),
        (MeshFormat::Gltf, "/nonexistent/m.gltf"),
        (MeshFormat::Glb, "/nonexistent/m.glb"),
    ];
    let mut rng = Rng(0x5EED_0002);
    let n = 10_000;
    for i in 0..n {
        let (own, seed) = &seeds[i % seeds.len()];
        let input = mutate(&mut rng, seed);
        // Mostly the seed's own decoder; every 8th input goes through all of them.
        let targets: Vec<_> = if i % 8 == 0 {
            formats.to_vec()
        } else {
            formats.iter().copied().filter(|(f, _)| f == own).collect()
        };
        for (f, name) in targets {
            let r = quiet_panics(|| {
                if let Ok(m) = load_bytes(&input, f, Path::new(name)) {
                    let _ = m.mesh.aabb();
                    for t in 0..m.mesh.triangle_count() {
                        let _ = m.mesh.corners(t);
                    }
                }
            });
            if r.is_err() {
                panic!(
                    "{f:?} input #{i} panicked; saved to {}",
                    failure("mesh", &input).display()
                );
            }
        }
    }
}

/// The input the byte mutator found on a fresh clone (a primitive whose POSITION
/// names an accessor the file does not have): gltf-json's validator indexed by it
/// and panicked. It must be an M003 naming the file and the reason, not E000.
#[test]
fn gltf_position_accessor_out_of_range_is_mesh_unreadable() {
    let fixture = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/gltf/position_accessor_out_of_range.gltf");
    let bytes = std::fs::read(&fixture).unwrap();
    let err = quiet_panics(|| load_bytes(&bytes, MeshFormat::Gltf, &fixture))
        .expect("the glTF decoder must not panic")
        .expect_err("the file is invalid");
    let text = err.to_string();
    assert!(
        text.contains("POSITION") && text.contains("accessor"),
        "{text}"
    );

    let tmp = tempfile::tempdir().unwrap();
    std::fs::copy(&fixture, tmp.path().join("part.gltf")).unwrap();
    let urdf = tmp.path().join("m.urdf");
    std::fs::write(
        &urdf,
        r#"<robot name="m"><link name="a"><visual><geometry><mesh filename="part.gltf"/></geometry></visual></link></robot>"#,
    )
    .unwrap();
    let report = articheck::pipeline::check_file(&urdf, &Default::default());
    let m003: Vec<_> = report
        .diagnostics
        .iter()
        .filter(|d| d.code == "M003")
        .collect();
    assert_eq!(m003.len(), 1, "{:#?}", report.diagnostics);
    let message = &m003[0].message;
    assert!(
        message.contains("part.gltf") && message.contains("POSITION"),
        "{message}"
    );
    assert!(
        report
            .diagnostics
            .iter()
            .all(|d| !d.message.contains("panic") && d.code != "E000"),
        "{:#?}",
        report.diagnostics
    );
}

/// Structure-aware glTF mutations: byte flips rarely produce JSON that parses, so the
/// validator's index handling (where gltf-json trusted an index) was never reached.
/// These keep the JSON valid and change what the validator and the reader trust:
/// indices, counts, offsets, lengths, missing or emptied arrays. Runs through
/// `load_bytes` (so `Document::from_json` with validation); `ARTICHECK_MUTATIONS`
/// raises the count (100,000 were run for issue 10).
#[test]
fn gltf_structure_mutations_never_panic() {
    let seed: serde_json::Value = {
        let (_, bytes) = tiny_meshes()
            .into_iter()
            .find(|(f, _)| *f == MeshFormat::Gltf)
            .unwrap();
        serde_json::from_slice(&bytes).unwrap()
    };
    let n: usize = std::env::var("ARTICHECK_MUTATIONS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(20_000);
    let mut rng = Rng(0x5EED_0003);
    for i in 0..n {
        let mut doc = seed.clone();
        for _ in 0..1 + rng.below(3) {
            mutate_json(&mut rng, &mut doc);
        }
        let input = serde_json::to_vec(&doc).unwrap();
        let r = quiet_panics(|| {
            if let Ok(m) = load_bytes(&input, MeshFormat::Gltf, Path::new("/nonexistent/m.gltf")) {
                let _ = m.mesh.aabb();
            }
        });
        if r.is_err() {
            panic!(
                "glTF mutation #{i} panicked; saved to {}",
                failure("gltf", &input).display()
            );
        }
    }
}

/// One structural change at a random place in the tree.
fn mutate_json(rng: &mut Rng, v: &mut serde_json::Value) {
    use serde_json::Value;
    fn count(v: &Value) -> usize {
        1 + match v {
            Value::Array(a) => a.iter().map(count).sum(),
            Value::Object(o) => o.values().map(count).sum(),
            _ => 0,
        }
    }
    /// The k-th node in pre-order.
    fn nth<'a>(v: &'a mut Value, k: &mut usize) -> Option<&'a mut Value> {
        if *k == 0 {
            return Some(v);
        }
        *k -= 1;
        match v {
            Value::Array(a) => a.iter_mut().find_map(|x| nth(x, k)),
            Value::Object(o) => o.values_mut().find_map(|x| nth(x, k)),
            _ => None,
        }
    }
    let mut k = rng.below(count(v));
    let target = nth(v, &mut k).expect("k is below the node count");
    let numbers = [
        0i64,
        1,
        2,
        3,
        4,
        5,
        6,
        7,
        8,
        9,
        35,
        36,
        41,
        42,
        -1,
        65535,
        5123,
        5126,
        1 << 31,
        (1 << 32) + 1,
    ];
    match target {
        Value::Number(_) => *target = numbers[rng.below(numbers.len())].into(),
        Value::Array(a) => match rng.below(3) {
            0 => a.clear(),
            1 if !a.is_empty() => {
                a.remove(rng.below(a.len()));
            }
            _ if !a.is_empty() => {
                let x = a[rng.below(a.len())].clone();
                a.push(x);
            }
            _ => a.push(Value::from(0)),
        },
        Value::Object(o) if !o.is_empty() => {
            let keys: Vec<String> = o.keys().cloned().collect();
            let k = &keys[rng.below(keys.len())];
            match rng.below(3) {
                0 => {
                    o.remove(k);
                }
                1 => {
                    o.insert(k.clone(), numbers[rng.below(numbers.len())].into());
                }
                _ => {
                    o.insert(k.clone(), Value::Array(Vec::new()));
                }
            }
        }
        _ => *target = Value::from(numbers[rng.below(numbers.len())]),
    }
}
