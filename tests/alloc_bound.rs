//! Small meshes that claim huge counts, checked with every allocation counted.
//!
//! A gate that takes untrusted uploads needs two things from a file that lies
//! about its size: a coded error naming the file, and no allocation sized by the
//! lie. A header, an accessor or an instancing loop can claim billions of elements
//! in a few hundred bytes; the check of such a file must cost about what the file
//! holds, not what it claims. This binary's global allocator records the peak of
//! live heap bytes, so each case asserts a bound on the memory the whole check
//! (URDF, mesh decoding, diagnostics) took.

use articheck::model::{Limits, LoadOptions};
use articheck::pipeline::{CheckOptions, check_file};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

fn grew(bytes: usize) {
    let live = LIVE.fetch_add(bytes, Ordering::Relaxed) + bytes;
    PEAK.fetch_max(live, Ordering::Relaxed);
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            grew(layout.size());
        }
        p
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc_zeroed(layout) };
        if !p.is_null() {
            grew(layout.size());
        }
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) };
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        if !p.is_null() {
            LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
            grew(new_size);
        }
        p
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// The counters are process-wide, so the tests of this binary run one at a time,
/// whole: another test building its input meanwhile would count in the peak (in
/// debug builds a 5 MB STL did).
static SERIAL: Mutex<()> = Mutex::new(());

fn serial() -> std::sync::MutexGuard<'static, ()> {
    SERIAL.lock().unwrap_or_else(|e| e.into_inner())
}

/// Peak live heap bytes above what was live when `f` started, and `f`'s result.
/// Callers hold [`serial`].
fn peak_of<T>(f: impl FnOnce() -> T) -> (T, usize) {
    let base = LIVE.load(Ordering::Relaxed);
    PEAK.store(base, Ordering::Relaxed);
    let out = f();
    let peak = PEAK.load(Ordering::Relaxed).saturating_sub(base);
    (out, peak)
}

/// What one URDF check costs without any mesh: parsing, the static checks, the
/// report. Measured at 30-60 kB; the allowance leaves room for that to grow.
const ALLOWANCE: usize = 512 << 10;

/// One link whose collision is `name`, written with `bytes` into a fresh folder;
/// checked without the sweep under `max_triangles`. Returns the diagnostics and
/// the peak heap bytes the check took.
fn check_mesh(
    name: &str,
    bytes: &[u8],
    max_triangles: usize,
) -> (Vec<articheck::diagnostic::Diagnostic>, usize) {
    check_files(&[(name, bytes)], name, max_triangles)
}

/// [`check_mesh`] of `mesh`, with every file of `files` written beside it.
fn check_files(
    files: &[(&str, &[u8])],
    mesh: &str,
    max_triangles: usize,
) -> (Vec<articheck::diagnostic::Diagnostic>, usize) {
    let dir = tempfile::tempdir().unwrap();
    for (name, bytes) in files {
        std::fs::write(dir.path().join(name), bytes).unwrap();
    }
    let urdf = dir.path().join("r.urdf");
    std::fs::write(
        &urdf,
        format!(
            r#"<robot name="r"><link name="base"><collision><geometry><mesh filename="{mesh}"/></geometry></collision></link></robot>"#
        ),
    )
    .unwrap();
    let options = CheckOptions {
        load: LoadOptions {
            limits: Limits {
                max_triangles,
                ..Limits::default()
            },
            ..Default::default()
        },
        sweep: None,
        ..Default::default()
    };
    let (report, peak) = peak_of(|| check_file(&urdf, &options));
    (report.diagnostics, peak)
}

/// Asserts that exactly the diagnostic `code` names the mesh `name`, and that the
/// check took at most `per_byte` times the file's size plus [`ALLOWANCE`].
fn assert_refused(case: &str, name: &str, bytes: &[u8], max_triangles: usize, code: &str) {
    let (diagnostics, peak) = check_mesh(name, bytes, max_triangles);
    let hit: Vec<_> = diagnostics.iter().filter(|d| d.code == code).collect();
    assert_eq!(
        hit.len(),
        1,
        "{case}: one {code} expected: {diagnostics:#?}"
    );
    assert!(
        hit[0].message.contains(name),
        "{case}: the {code} message should name {name}: {}",
        hit[0].message
    );
    assert!(
        !hit[0].message.contains("panic"),
        "{case}: {}",
        hit[0].message
    );
    let bound = 4 * bytes.len() + ALLOWANCE;
    eprintln!("{case}: {peak} bytes at the peak: {}", hit[0].message);
    assert!(
        peak <= bound,
        "{case}: the check of a {} byte file took {peak} bytes at its peak (bound {bound})",
        bytes.len()
    );
}

/// The counter itself: a check that could not see a large allocation would pass
/// every case below whatever the decoders did.
#[test]
fn the_counter_sees_an_allocation() {
    let _serial = serial();
    let (v, peak) = peak_of(|| vec![1u8; 8 << 20]);
    assert_eq!(v.len(), 8 << 20);
    assert!(peak >= 8 << 20, "{peak}");
    let ((), small) = peak_of(|| ());
    assert!(small < 1 << 10, "{small}");
}

fn binary_stl(count_claim: u32, records: usize) -> Vec<u8> {
    let mut out = vec![0u8; 80];
    out.extend_from_slice(&count_claim.to_le_bytes());
    for i in 0..records {
        out.extend_from_slice(&[0u8; 12]);
        let x = i as f32;
        for c in [[x, 0.0, 0.0], [x + 1.0, 0.0, 0.0], [x, 1.0, 0.0]] {
            for v in c {
                out.extend_from_slice(&v.to_le_bytes());
            }
        }
        out.extend_from_slice(&[0, 0]);
    }
    out
}

#[test]
fn stl_claiming_billions_of_triangles() {
    let _serial = serial();
    for claim in [1u32 << 31, u32::MAX] {
        assert_refused(
            &format!("claims {claim}"),
            "claim.stl",
            &binary_stl(claim, 2),
            Limits::default().max_triangles,
            "M003",
        );
    }
}

/// A real 100,000-triangle STL over a budget of 10 is refused from its header: its
/// 5 MB are neither decoded nor read (the bound is 4 bytes per file byte, so
/// reading alone would pass it; the decoded and welded mesh would not).
#[test]
fn stl_over_the_budget_is_refused_from_its_header() {
    let _serial = serial();
    let bytes = binary_stl(100_000, 100_000);
    let (diagnostics, peak) = check_mesh("big.stl", &bytes, 10);
    let m012: Vec<_> = diagnostics.iter().filter(|d| d.code == "M012").collect();
    assert_eq!(m012.len(), 1, "{diagnostics:#?}");
    assert!(m012[0].message.contains("big.stl"), "{}", m012[0].message);
    eprintln!("refused STL: {peak} bytes at the peak: {}", m012[0].message);
    assert!(
        peak <= ALLOWANCE,
        "the refused STL took {peak} bytes at its peak"
    );
}

/// OBJ has no count to claim, but one face line can fan out into as many
/// triangles as it has indices: 150,000 of them in 300 kB here.
#[test]
fn obj_face_fanning_past_the_budget() {
    let _serial = serial();
    let mut obj = String::from("v 0 0 0\nv 1 0 0\nv 0 1 0\nf");
    for i in 0..150_000 {
        obj.push_str([" 1", " 2", " 3"][i % 3]);
    }
    obj.push('\n');
    assert_refused("fan", "fan.obj", obj.as_bytes(), 1_000, "M012");
    // Indices past anything a file could define are an error, not a reservation.
    let huge = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4000000000\n";
    assert_refused(
        "index",
        "index.obj",
        huge.as_bytes(),
        Limits::default().max_triangles,
        "M003",
    );
}

fn dae(library: &str, scene: &str) -> String {
    format!(
        r##"<?xml version="1.0"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
<asset><up_axis>Z_UP</up_axis></asset>
<library_geometries><geometry id="g"><mesh>
<source id="pos"><float_array id="pa" count="4000000000">0 0 0 1 0 0 0 1 0</float_array>
<technique_common><accessor source="#pa" count="{count}" stride="3"/></technique_common></source>
<vertices id="v"><input semantic="POSITION" source="#pos"/></vertices>
{library}
</mesh></geometry></library_geometries>
{scene}
</COLLADA>"##,
        count = if scene.is_empty() { "2147483648" } else { "3" }
    )
}

#[test]
fn dae_claiming_billions_of_elements() {
    let _serial = serial();
    // The accessor says 2^31 positions, the float array holds 3.
    let triangles = ONE_TRIANGLE.replace(r#"count="1""#, r#"count="4000000000""#);
    assert_refused(
        "accessor count",
        "accessor.dae",
        dae(&triangles, "").as_bytes(),
        Limits::default().max_triangles,
        "M003",
    );
    // A polygon list whose single polygon claims 4e9 corners.
    let polylist = r##"<polylist count="1"><input semantic="VERTEX" source="#v" offset="0"/><vcount>4000000000</vcount><p>0 1 2</p></polylist>"##;
    let scene = r##"<library_visual_scenes><visual_scene id="s"><node><instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>"##;
    assert_refused(
        "vcount",
        "vcount.dae",
        dae(polylist, scene).as_bytes(),
        Limits::default().max_triangles,
        "M003",
    );
}

/// A scene whose library node `n{i}` instances `n{i+1}` twice, `levels` deep:
/// 2^(levels-1) placements of what the last node holds (`leaf`).
fn doubling_dae_scene(levels: usize, leaf: &str) -> String {
    let mut nodes = String::from("<library_nodes>");
    for i in 0..levels {
        let inner = if i + 1 == levels {
            leaf.to_string()
        } else {
            format!(
                r##"<instance_node url="#n{0}"/><instance_node url="#n{0}"/>"##,
                i + 1
            )
        };
        nodes.push_str(&format!(r#"<node id="n{i}">{inner}</node>"#));
    }
    nodes.push_str("</library_nodes>");
    format!(
        r##"{nodes}<library_visual_scenes><visual_scene id="s"><node><instance_node url="#n0"/></node></visual_scene></library_visual_scenes>"##
    )
}

const ONE_TRIANGLE: &str = r##"<triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></triangles>"##;

/// Each library node instances the next one twice: 2^17 placements of one
/// triangle from a 2 kB file. Reading stops at the budget, not after the last.
#[test]
fn dae_instancing_past_the_budget() {
    let _serial = serial();
    let scene = doubling_dae_scene(18, r##"<instance_geometry url="#g"/>"##);
    assert_refused(
        "instancing",
        "nested.dae",
        dae(ONE_TRIANGLE, &scene).as_bytes(),
        1_000,
        "M012",
    );
}

/// A glTF JSON with an external `x.bin` of one triangle (3 positions, 3 u16
/// indices); `accessors`, `nodes` and `buffers` are spliced in.
fn gltf(accessors: &str, nodes: &str, buffer_length: u64) -> String {
    format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{nodes}],
"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"indices":1}}]}}],
"accessors":[{accessors}],
"bufferViews":[{{"buffer":0,"byteOffset":0,"byteLength":36}},{{"buffer":0,"byteOffset":36,"byteLength":6}}],
"buffers":[{{"uri":"x.bin","byteLength":{buffer_length}}}]}}"#
    )
}

fn triangle_bin() -> Vec<u8> {
    let mut bin = Vec::new();
    for v in [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0] {
        bin.extend_from_slice(&v.to_le_bytes());
    }
    for i in [0u16, 1, 2] {
        bin.extend_from_slice(&i.to_le_bytes());
    }
    bin
}

fn accessors(positions: u64, indices: u64) -> String {
    format!(
        r#"{{"bufferView":0,"componentType":5126,"count":{positions},"type":"VEC3","min":[0,0,0],"max":[1,1,0]}},
{{"bufferView":1,"componentType":5123,"count":{indices},"type":"SCALAR"}}"#
    )
}

/// Checks the glTF with its buffer `x.bin` beside it (read through the glTF's
/// own URI); the bound counts both files.
fn check_gltf(case: &str, json: &str, max_triangles: usize, code: &str) {
    let name = "claim.gltf";
    let bin = triangle_bin();
    let files: [(&str, &[u8]); 2] = [("x.bin", &bin), (name, json.as_bytes())];
    let (diagnostics, peak) = check_files(&files, name, max_triangles);
    let hit: Vec<_> = diagnostics.iter().filter(|d| d.code == code).collect();
    assert_eq!(hit.len(), 1, "{case}: {diagnostics:#?}");
    assert!(hit[0].message.contains(name), "{case}: {}", hit[0].message);
    let bound = 4 * (json.len() + bin.len()) + ALLOWANCE;
    eprintln!("{case}: {peak} bytes at the peak: {}", hit[0].message);
    assert!(
        peak <= bound,
        "{case}: {peak} bytes at the peak (bound {bound})"
    );
}

#[test]
fn gltf_claiming_billions_of_elements() {
    let _serial = serial();
    let node = r#"{"mesh":0}"#;
    check_gltf(
        "positions",
        &gltf(&accessors(1 << 31, 3), node, 42),
        Limits::default().max_triangles,
        "M003",
    );
    check_gltf(
        "indices",
        &gltf(&accessors(3, 4_000_000_000), node, 42),
        Limits::default().max_triangles,
        "M003",
    );
    check_gltf(
        "buffer length",
        &gltf(&accessors(3, 3), node, 4_000_000_000),
        Limits::default().max_triangles,
        "M003",
    );
    // The file itself is fine: one triangle.
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("x.bin"), triangle_bin()).unwrap();
    let ok = dir.path().join("ok.gltf");
    std::fs::write(&ok, gltf(&accessors(3, 3), node, 42)).unwrap();
    assert_eq!(articheck::mesh::load(&ok).unwrap().mesh.triangle_count(), 1);
}

/// Nodes of which `n{i}` lists `n{i+1}` as its child twice, `levels` deep; the
/// last is `leaf`.
fn doubling_gltf_nodes(levels: usize, leaf: &str) -> String {
    let nodes: Vec<String> = (0..levels)
        .map(|i| {
            if i + 1 == levels {
                leaf.to_string()
            } else {
                format!(r#"{{"children":[{0},{0}]}}"#, i + 1)
            }
        })
        .collect();
    nodes.join(",")
}

/// Each node lists the next as its child twice: 2^17 placements of one triangle.
#[test]
fn gltf_instancing_past_the_budget() {
    let _serial = serial();
    let nodes = doubling_gltf_nodes(18, r#"{"mesh":0}"#);
    check_gltf(
        "instancing",
        &gltf(&accessors(3, 3), &nodes, 42),
        1_000,
        "M012",
    );
}

/// 2^39 placements of no triangle at all: no triangle budget stops that, and
/// before the placement cap it would have run for days. It must end, coded, at once.
#[test]
fn placing_nothing_two_to_the_thirty_nine_times() {
    let _serial = serial();
    let nodes = doubling_gltf_nodes(40, "{}");
    check_gltf(
        "glTF",
        &gltf(&accessors(3, 3), &nodes, 42),
        Limits::default().max_triangles,
        "M003",
    );
    assert_refused(
        "COLLADA",
        "nothing.dae",
        dae(ONE_TRIANGLE, &doubling_dae_scene(40, "")).as_bytes(),
        Limits::default().max_triangles,
        "M003",
    );
}

/// The GLB container's own lengths: a JSON chunk that claims 4 GB.
#[test]
fn glb_chunk_claiming_gigabytes() {
    let _serial = serial();
    let json = gltf(&accessors(3, 3), r#"{"mesh":0}"#, 42);
    let mut out = b"glTF".to_vec();
    let total = 12 + 8 + json.len();
    for w in [2, total as u32, u32::MAX, 0x4E4F_534A] {
        out.extend_from_slice(&w.to_le_bytes());
    }
    out.extend_from_slice(json.as_bytes());
    assert_refused(
        "chunk",
        "chunk.glb",
        &out,
        Limits::default().max_triangles,
        "M003",
    );
}
