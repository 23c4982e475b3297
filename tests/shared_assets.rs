//! The real-asset corpus (`../shared/assets`, see its MANIFEST.md): every URDF loads
//! with every mesh found, per-link triangle counts match an independent count of the
//! files the raw URDF names, FK matches a hand-rolled reference, and the known
//! defects are reported with the right codes.

mod common;

use articheck::checks::{self, Diagnostic, Severity};
use articheck::model::asset::GeometrySource;
use articheck::model::urdf::GeometryRole;
use articheck::model::{Asset, LoadOptions};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

fn urdfs(root: &Path) -> Vec<PathBuf> {
    fn walk(d: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|x| x == "urdf") {
                out.push(p);
            }
        }
    }
    let mut v = Vec::new();
    walk(root, &mut v);
    v.sort();
    v
}

/// `<source>/<id>` of a URDF under the corpus root.
fn object_id(root: &Path, urdf: &Path) -> String {
    let rel = urdf.strip_prefix(root).unwrap();
    let mut c = rel.components();
    let a = c.next().unwrap().as_os_str().to_string_lossy().into_owned();
    let b = c.next().unwrap().as_os_str().to_string_lossy().into_owned();
    format!("{a}/{b}")
}

fn load(urdf: &Path) -> (Asset, Vec<Diagnostic>) {
    let asset = Asset::load(urdf, &LoadOptions::default()).expect("URDF readable");
    let d = checks::run_all(&asset);
    (asset, d)
}

// ---------------------------------------------------------------- triangle counts

/// Triangles in a mesh file, counted without the crate's loaders for OBJ and STL
/// (faces fan-triangulate; binary STL has a count; ASCII STL has one `facet` per
/// triangle). DAE and GLB go through `articheck::mesh::load` of the single file.
fn file_triangles(path: &Path) -> usize {
    let ext = path
        .extension()
        .unwrap()
        .to_string_lossy()
        .to_ascii_lowercase();
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    match ext.as_str() {
        "obj" => String::from_utf8_lossy(&bytes)
            .lines()
            .filter_map(|l| {
                let mut w = l.split_whitespace();
                (w.next() == Some("f")).then(|| w.count().saturating_sub(2))
            })
            .sum(),
        "stl" => {
            let head = String::from_utf8_lossy(&bytes[..bytes.len().min(512)]).to_string();
            let n = if bytes.len() >= 84 {
                u32::from_le_bytes(bytes[80..84].try_into().unwrap()) as usize
            } else {
                usize::MAX
            };
            if bytes.len() >= 84 && bytes.len() == 84 + 50 * n {
                n
            } else {
                assert!(head.trim_start().starts_with("solid"), "{}", path.display());
                String::from_utf8_lossy(&bytes)
                    .split_whitespace()
                    .filter(|w| *w == "facet")
                    .count()
            }
        }
        _ => articheck::mesh::load(path)
            .unwrap_or_else(|e| panic!("{}: {e:?}", path.display()))
            .mesh
            .triangle_count(),
    }
}

fn attr3(node: roxmltree::Node, name: &str, default: [f64; 3]) -> [f64; 3] {
    match node.attribute(name) {
        None => default,
        Some(s) => {
            let v: Vec<f64> = s.split_whitespace().map(|t| t.parse().unwrap()).collect();
            assert_eq!(v.len(), 3, "{name}=\"{s}\"");
            [v[0], v[1], v[2]]
        }
    }
}

fn elem<'a, 'i>(n: roxmltree::Node<'a, 'i>, name: &str) -> Option<roxmltree::Node<'a, 'i>> {
    n.children().find(|c| c.has_tag_name(name))
}

/// Resolves a mesh filename the way the corpus is laid out (MANIFEST): package://
/// NAME/rest is `<object dir>/NAME/rest`, everything else is relative to the URDF.
fn resolve(object_dir: &Path, urdf_dir: &Path, filename: &str) -> PathBuf {
    if let Some(rest) = filename.strip_prefix("package://") {
        object_dir.join(rest)
    } else if let Some(rest) = filename.strip_prefix("file://") {
        PathBuf::from(rest)
    } else {
        urdf_dir.join(filename)
    }
}

/// Per link name: (visual, collision) triangles, and the corpus-style totals that
/// count mesh files only (the MANIFEST ignores primitives).
struct Counts {
    per_link: HashMap<String, [usize; 2]>,
    mesh_totals: [usize; 2],
}

fn independent_counts(object_dir: &Path, urdf: &Path) -> Counts {
    let text = std::fs::read_to_string(urdf).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let urdf_dir = urdf.parent().unwrap();
    let mut cache: HashMap<PathBuf, usize> = HashMap::new();
    let mut per_link = HashMap::new();
    let mut mesh_totals = [0, 0];
    for link in doc
        .root_element()
        .children()
        .filter(|n| n.has_tag_name("link"))
    {
        let mut c = [0usize; 2];
        for (i, role) in ["visual", "collision"].iter().enumerate() {
            for el in link.children().filter(|n| n.has_tag_name(*role)) {
                let Some(g) = elem(el, "geometry") else {
                    continue;
                };
                let Some(shape) = g.children().find(|n| n.is_element()) else {
                    continue;
                };
                let n = match shape.tag_name().name() {
                    "mesh" => {
                        let p = resolve(object_dir, urdf_dir, shape.attribute("filename").unwrap());
                        let n = *cache.entry(p.clone()).or_insert_with(|| file_triangles(&p));
                        mesh_totals[i] += n;
                        n
                    }
                    "box" => 12,
                    "cylinder" => articheck::mesh::primitive::cylinder(1.0, 1.0).triangle_count(),
                    "sphere" => articheck::mesh::primitive::sphere(1.0).triangle_count(),
                    other => panic!("unexpected geometry <{other}>"),
                };
                c[i] += n;
            }
        }
        per_link.insert(link.attribute("name").unwrap().to_string(), c);
    }
    Counts {
        per_link,
        mesh_totals,
    }
}

/// MANIFEST.md's "triangles visual / collision" column (mesh references only; a
/// mesh used twice counts twice).
fn manifest_totals(root: &Path) -> HashMap<String, [usize; 2]> {
    let text = std::fs::read_to_string(root.join("MANIFEST.md")).unwrap();
    let mut out = HashMap::new();
    for line in text.lines().filter(|l| l.starts_with("| ")) {
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        if cells.len() < 10 || !cells[1].contains('/') {
            continue;
        }
        let Some((v, c)) = cells[8].split_once('/') else {
            continue;
        };
        let num = |s: &str| s.trim().replace(',', "").parse::<usize>();
        if let (Ok(v), Ok(c)) = (num(v), num(c)) {
            out.insert(cells[1].to_string(), [v, c]);
        }
    }
    out
}

#[test]
fn every_asset_loads_every_mesh_with_matching_triangle_counts() {
    let Some(root) = common::shared_assets() else {
        return;
    };
    let files = urdfs(&root);
    assert_eq!(files.len(), 22, "MANIFEST lists 22 objects");
    let manifest = manifest_totals(&root);
    assert_eq!(manifest.len(), 22, "parsed every MANIFEST row");
    let mut failures = Vec::new();
    for urdf in &files {
        let id = object_id(&root, urdf);
        let (asset, diags) = load(urdf);
        assert!(asset.robot.is_some(), "{id}: no robot");
        for d in &diags {
            assert!(
                !matches!(
                    d.code,
                    "M001" | "M002" | "M003" | "M004" | "M005" | "U001" | "U002"
                ),
                "{id}: {} {}",
                d.code,
                d.message
            );
        }
        let mut mesh_refs = 0;
        for g in &asset.geometry {
            if let GeometrySource::Mesh {
                filename,
                resolved,
                loaded,
                ..
            } = &g.source
            {
                mesh_refs += 1;
                assert!(resolved.is_ok(), "{id}: {filename} unresolved");
                assert!(
                    matches!(loaded, Some(Ok(_))),
                    "{id}: {filename} not loaded: {loaded:?}"
                );
                assert!(g.mesh.is_some(), "{id}: {filename} has no mesh");
            }
        }
        assert!(mesh_refs > 0, "{id}: no mesh references");
        let object_dir = root.join(&id);
        let counts = independent_counts(&object_dir, urdf);
        let robot = asset.robot.as_ref().unwrap();
        assert_eq!(counts.per_link.len(), robot.links.len(), "{id}: link count");
        for (li, link) in robot.links.iter().enumerate() {
            let want = counts.per_link[&link.name];
            let got = [
                asset.link_mesh(li, GeometryRole::Visual).triangle_count(),
                asset
                    .link_mesh(li, GeometryRole::Collision)
                    .triangle_count(),
            ];
            if got != want {
                failures.push(format!(
                    "{id}: link `{}` triangles visual/collision {got:?}, files hold {want:?}",
                    link.name
                ));
            }
        }
        let m = manifest[&id];
        if counts.mesh_totals != m {
            failures.push(format!(
                "{id}: mesh triangle totals {:?}, MANIFEST says {m:?}",
                counts.mesh_totals
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn manifest_link_counts() {
    let Some(root) = common::shared_assets() else {
        return;
    };
    let expect: &[(&str, usize)] = &[
        ("example-robot-data/pr2", 82),
        ("example-robot-data/hyq", 19),
        ("example-robot-data/double_pendulum_continuous", 3),
        ("genesis/shadow_hand", 25),
        ("kitchen-models/12428_dishwasher", 7),
        ("urdformer/label13", 9),
    ];
    for urdf in urdfs(&root) {
        let id = object_id(&root, &urdf);
        if let Some((_, n)) = expect.iter().find(|(e, _)| *e == id) {
            let (asset, _) = load(&urdf);
            assert_eq!(asset.robot.unwrap().links.len(), *n, "{id}");
        }
    }
}

// ---------------------------------------------------------------- forward kinematics

type M4 = [[f64; 4]; 4];

fn ident() -> M4 {
    let mut m = [[0.0; 4]; 4];
    for (i, row) in m.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    m
}

fn mul(a: &M4, b: &M4) -> M4 {
    let mut m = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            m[i][j] = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    m
}

fn rot3(r: [[f64; 3]; 3]) -> M4 {
    let mut m = ident();
    for i in 0..3 {
        for j in 0..3 {
            m[i][j] = r[i][j];
        }
    }
    m
}

fn translation(t: [f64; 3]) -> M4 {
    let mut m = ident();
    for i in 0..3 {
        m[i][3] = t[i];
    }
    m
}

/// URDF origin: T(xyz) · Rz(yaw) · Ry(pitch) · Rx(roll).
fn origin(xyz: [f64; 3], rpy: [f64; 3]) -> M4 {
    let (sr, cr) = rpy[0].sin_cos();
    let (sp, cp) = rpy[1].sin_cos();
    let (sy, cy) = rpy[2].sin_cos();
    let rx = rot3([[1.0, 0.0, 0.0], [0.0, cr, -sr], [0.0, sr, cr]]);
    let ry = rot3([[cp, 0.0, sp], [0.0, 1.0, 0.0], [-sp, 0.0, cp]]);
    let rz = rot3([[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]]);
    mul(&translation(xyz), &mul(&rz, &mul(&ry, &rx)))
}

/// Rotation by `angle` about unit axis `k` (Rodrigues).
fn axis_angle(k: [f64; 3], angle: f64) -> M4 {
    let (s, c) = angle.sin_cos();
    let t = 1.0 - c;
    let [x, y, z] = k;
    rot3([
        [t * x * x + c, t * x * y - s * z, t * x * z + s * y],
        [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
        [t * x * z - s * y, t * y * z + s * x, t * z * z + c],
    ])
}

struct RefJoint {
    name: String,
    kind: String,
    parent: String,
    child: String,
    origin: M4,
    axis: [f64; 3],
    mimic: Option<(String, f64, f64)>,
    limits: Option<(f64, f64)>,
}

fn ref_joints(urdf: &Path) -> Vec<RefJoint> {
    let text = std::fs::read_to_string(urdf).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    doc.root_element()
        .children()
        .filter(|n| n.has_tag_name("joint"))
        .map(|j| {
            let (xyz, rpy) = match elem(j, "origin") {
                Some(o) => (attr3(o, "xyz", [0.0; 3]), attr3(o, "rpy", [0.0; 3])),
                None => ([0.0; 3], [0.0; 3]),
            };
            let axis =
                elem(j, "axis").map_or([1.0, 0.0, 0.0], |a| attr3(a, "xyz", [1.0, 0.0, 0.0]));
            let mimic = elem(j, "mimic").map(|m| {
                (
                    m.attribute("joint").unwrap().to_string(),
                    m.attribute("multiplier")
                        .map_or(1.0, |v| v.parse().unwrap()),
                    m.attribute("offset").map_or(0.0, |v| v.parse().unwrap()),
                )
            });
            let limits = elem(j, "limit").and_then(|l| {
                Some((
                    l.attribute("lower")?.parse().ok()?,
                    l.attribute("upper")?.parse().ok()?,
                ))
            });
            RefJoint {
                name: j.attribute("name").unwrap().to_string(),
                kind: j.attribute("type").unwrap().to_string(),
                parent: elem(j, "parent")
                    .unwrap()
                    .attribute("link")
                    .unwrap()
                    .to_string(),
                child: elem(j, "child")
                    .unwrap()
                    .attribute("link")
                    .unwrap()
                    .to_string(),
                origin: origin(xyz, rpy),
                axis,
                mimic,
                limits,
            }
        })
        .collect()
}

/// World pose of `link` by walking up to the root: every joint's
/// origin · motion(q), with a mimic follower at multiplier · q_leader + offset.
fn ref_pose(joints: &[RefJoint], q: &[f64], link: &str) -> M4 {
    let value = |ji: usize| -> f64 {
        match &joints[ji].mimic {
            Some((leader, m, o)) => {
                let li = joints.iter().position(|j| &j.name == leader).unwrap();
                m * q[li] + o
            }
            None => q[ji],
        }
    };
    let mut chain = Vec::new();
    let mut cur = link.to_string();
    while let Some(ji) = joints.iter().position(|j| j.child == cur) {
        chain.push(ji);
        cur = joints[ji].parent.clone();
        assert!(chain.len() <= joints.len(), "cycle");
    }
    let mut m = ident();
    for &ji in chain.iter().rev() {
        let j = &joints[ji];
        let n = (j.axis.iter().map(|a| a * a).sum::<f64>()).sqrt();
        let k = j.axis.map(|a| a / n);
        let motion = match j.kind.as_str() {
            "revolute" | "continuous" => axis_angle(k, value(ji)),
            "prismatic" => translation(k.map(|a| a * value(ji))),
            _ => ident(),
        };
        m = mul(&m, &mul(&j.origin, &motion));
    }
    m
}

fn assert_pose_eq(id: &str, link: &str, got: &glam::DAffine3, want: &M4) {
    let g = glam::DMat4::from(*got);
    for i in 0..4 {
        for j in 0..4 {
            let (a, b) = (g.col(j)[i], want[i][j]);
            assert!(
                (a - b).abs() <= 1e-9,
                "{id}: link `{link}` pose[{i}][{j}] = {a}, reference {b}\n got {g:?}\n want {want:?}"
            );
        }
    }
}

/// Deterministic joint samples: within the limits when there are some, else ±2.
fn samples(joints: &[RefJoint], seed: u64) -> Vec<f64> {
    let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    joints
        .iter()
        .map(|j| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            let u = (s >> 11) as f64 / (1u64 << 53) as f64;
            match j.limits {
                Some((lo, hi)) if j.kind != "continuous" && lo < hi => lo + u * (hi - lo),
                _ => -2.0 + 4.0 * u,
            }
        })
        .collect()
}

fn check_fk(root: &Path, id: &str, links: Option<&[&str]>) {
    let urdf = urdfs(root)
        .into_iter()
        .find(|u| object_id(root, u) == id)
        .unwrap_or_else(|| panic!("{id} not in the corpus"));
    let (asset, _) = load(&urdf);
    let kin = asset.kinematics.as_ref().expect("kinematics");
    let joints = ref_joints(&urdf);
    assert_eq!(kin.joints.len(), joints.len(), "{id}: joint count");
    let names: Vec<&str> = match links {
        Some(l) => l.to_vec(),
        None => kin.link_names.iter().map(String::as_str).collect(),
    };
    for seed in 0..4u64 {
        let q = if seed == 0 {
            vec![0.0; joints.len()]
        } else {
            samples(&joints, seed)
        };
        let poses = kin.link_poses(&q);
        for name in &names {
            let li = kin.link_index[*name];
            let got = poses[li].unwrap_or_else(|| panic!("{id}: `{name}` has no pose"));
            assert_pose_eq(id, name, &got, &ref_pose(&joints, &q, name));
        }
    }
}

#[test]
fn fk_matches_hand_rolled_reference() {
    let Some(root) = common::shared_assets() else {
        return;
    };
    check_fk(
        &root,
        "example-robot-data/pr2",
        Some(&[
            "base_link",
            "head_tilt_link",
            "r_gripper_l_finger_tip_link",
            "l_gripper_r_finger_tip_link",
            "r_gripper_l_finger_link",
            "l_forearm_link",
            "torso_lift_link",
            "fl_caster_r_wheel_link",
        ]),
    );
    check_fk(
        &root,
        "example-robot-data/hyq",
        Some(&["lf_foot", "rh_foot", "trunk"]),
    );
    check_fk(&root, "example-robot-data/double_pendulum_continuous", None);
    check_fk(
        &root,
        "genesis/shadow_hand",
        Some(&[
            "thumb_distal",
            "index_finger_distal",
            "little_finger_distal",
            "palm",
        ]),
    );
    check_fk(&root, "kitchen-models/12428_dishwasher", None);
    check_fk(&root, "kitchen-models/45213_storagefurniture", None);
    check_fk(&root, "kitchen-models/100154_box", None);
    check_fk(&root, "urdformer/label13", None);
}

#[test]
fn fk_every_link_of_every_asset() {
    let Some(root) = common::shared_assets() else {
        return;
    };
    for urdf in urdfs(&root) {
        check_fk(&root, &object_id(&root, &urdf), None);
    }
}

#[test]
fn dishwasher_door_has_rpy_origin() {
    let Some(root) = common::shared_assets() else {
        return;
    };
    let urdf = root.join("kitchen-models/12428_dishwasher/mobility.urdf");
    let joints = ref_joints(&urdf);
    let rpy_joints = joints
        .iter()
        .filter(|j| j.kind == "revolute" && (j.origin[2][2] - 1.0).abs() > 1e-6)
        .count();
    assert_eq!(rpy_joints, 1, "the door joint carries rpy -pi/2");
}

#[test]
fn pr2_mimic_follower_uses_multiplier_and_offset() {
    let Some(root) = common::shared_assets() else {
        return;
    };
    let urdf =
        root.join("example-robot-data/pr2/example-robot-data/robots/pr2_description/urdf/pr2.urdf");
    let (asset, _) = load(&urdf);
    let kin = asset.kinematics.as_ref().unwrap();
    let joints = ref_joints(&urdf);
    assert_eq!(joints.iter().filter(|j| j.mimic.is_some()).count(), 10);
    let leader = kin.joint_index["r_gripper_l_finger_joint"];
    let mut checked = 0;
    for (fi, f) in joints.iter().enumerate() {
        let Some((l, m, o)) = &f.mimic else { continue };
        if l != "r_gripper_l_finger_joint" {
            continue;
        }
        let kj = kin.joints[fi].as_ref().unwrap();
        let (kl, km, ko) = kj.mimic.unwrap();
        assert_eq!((kl, km, ko), (leader, *m, *o), "{}", f.name);
        // The follower's own entry in q is ignored: its value comes from the leader.
        let mut q = vec![0.0; joints.len()];
        q[leader] = 0.3;
        q[fi] = 5.0;
        let pose = kin.link_poses(&q)[kin.link_index[&f.child]].unwrap();
        // Explicitly: parent pose · origin · R(axis, m · 0.3 + o).
        let parent = ref_pose(&joints, &q, &f.parent);
        let n = f.axis.iter().map(|a| a * a).sum::<f64>().sqrt();
        let want = mul(
            &parent,
            &mul(&f.origin, &axis_angle(f.axis.map(|a| a / n), m * 0.3 + o)),
        );
        assert_pose_eq("pr2", &f.child, &pose, &want);
        checked += 1;
    }
    assert!(checked >= 2, "r_gripper_l_finger_joint has followers");
}

// ---------------------------------------------------------------- known defects

fn diags_of(root: &Path, id: &str) -> (Asset, Vec<Diagnostic>) {
    let urdf = urdfs(root)
        .into_iter()
        .find(|u| object_id(root, u) == id)
        .unwrap();
    load(&urdf)
}

fn has(d: &[Diagnostic], code: &str, subject_name: &str) -> Option<Severity> {
    d.iter()
        .find(|x| {
            x.code == code
                && serde_json::to_value(&x.subject).unwrap()["name"].as_str() == Some(subject_name)
        })
        .map(|x| x.severity)
}

fn count(d: &[Diagnostic], code: &str) -> usize {
    d.iter().filter(|x| x.code == code).count()
}

#[test]
fn known_defects_are_reported() {
    let Some(root) = common::shared_assets() else {
        return;
    };
    // 45213: prismatic joint_1 axis (0 0 0.1).
    let (_, d) = diags_of(&root, "kitchen-models/45213_storagefurniture");
    assert_eq!(
        has(&d, "J007", "joint_1"),
        Some(Severity::Warning),
        "{d:#?}"
    );
    assert_eq!(count(&d, "J007"), 1);

    // 100154_box: 4 flap axes of length 0.7071.
    let (_, d) = diags_of(&root, "kitchen-models/100154_box");
    assert_eq!(count(&d, "J007"), 4, "{d:#?}");

    // PartNet: no effort/velocity, no inertials: J005 per limited joint, I001 per moving link.
    for id in [
        "kitchen-models/45213_storagefurniture",
        "kitchen-models/12428_dishwasher",
        "kitchen-models/32052_table",
        "gensim2/10040_laptop",
        "genesis/3763_bottle",
    ] {
        let (asset, d) = diags_of(&root, id);
        let kin = asset.kinematics.as_ref().unwrap();
        let limited = kin
            .joints
            .iter()
            .flatten()
            .filter(|j| {
                matches!(
                    j.kind,
                    articheck::model::urdf::JointType::Revolute
                        | articheck::model::urdf::JointType::Prismatic
                )
            })
            .count();
        assert_eq!(
            count(&d, "J005"),
            limited,
            "{id}: J005 per revolute/prismatic"
        );
        assert!(count(&d, "I001") > 0, "{id}: I001");
        for x in d.iter().filter(|x| x.code == "J005" || x.code == "I001") {
            assert_eq!(x.severity, Severity::Warning, "{id}: {}", x.message);
        }
        // the empty, fixed `base` link is not moving: no I001 on it
        assert_eq!(has(&d, "I001", "base"), None, "{id}");
    }

    // q = 0 outside the limits.
    let (_, d) = diags_of(&root, "genesis/3763_bottle");
    assert!(has(&d, "J004", "joint_2").is_some(), "{d:#?}");
    let (_, d) = diags_of(&root, "example-robot-data/hyq");
    for j in [
        "lf_kfe_joint",
        "rf_kfe_joint",
        "lh_kfe_joint",
        "rh_kfe_joint",
    ] {
        assert!(has(&d, "J004", j).is_some(), "{j}");
    }
    assert_eq!(count(&d, "J004"), 4);

    // hyq feet: rank-1 placeholder tensors (all six entries 1e-6) on links welded to
    // the lower legs by fixed joints: lumped into the leg, so a warning, not an error.
    for foot in ["lf_foot", "rf_foot", "lh_foot", "rh_foot"] {
        assert_eq!(has(&d, "I003", foot), Some(Severity::Warning), "{foot}");
    }
    assert!(
        d.iter().all(|x| x.severity < Severity::Error),
        "hyq: {:#?}",
        d.iter()
            .filter(|x| x.severity == Severity::Error)
            .collect::<Vec<_>>()
    );

    // double pendulum: continuous joints with limit 0/0 (informational).
    let (_, d) = diags_of(&root, "example-robot-data/double_pendulum_continuous");
    assert_eq!(count(&d, "J010"), 2, "{d:#?}");
    assert!(d.iter().all(|x| x.severity == Severity::Info));

    // urdformer: missing .mtl is not an error, nor anything else.
    let (_, d) = diags_of(&root, "urdformer/label13");
    assert!(d.iter().all(|x| x.severity < Severity::Error), "{d:#?}");

    // shadow hand: no <inertial> anywhere: I001 on every moving link (24 revolute).
    let (_, d) = diags_of(&root, "genesis/shadow_hand");
    assert_eq!(count(&d, "I001"), 24, "{d:#?}");

    // PR2: 14 links without inertial, all moving; the sensor links' 1 mm boxes are
    // placeholders, not a units slip.
    let (_, d) = diags_of(&root, "example-robot-data/pr2");
    assert_eq!(count(&d, "I001"), 14, "{d:#?}");
    assert_eq!(count(&d, "M009"), 0, "{d:#?}");
}

#[test]
fn no_real_asset_has_an_error() {
    let Some(root) = common::shared_assets() else {
        return;
    };
    for urdf in urdfs(&root) {
        let (_, d) = load(&urdf);
        let errors: Vec<_> = d.iter().filter(|x| x.severity == Severity::Error).collect();
        assert!(
            errors.is_empty(),
            "{}: {errors:#?}",
            object_id(&root, &urdf)
        );
    }
}

// ---------------------------------------------------------------- report snapshots

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_articheck")
}

/// Runs the CLI from the corpus root (so paths in the output are relative) and
/// blanks the timings.
fn cli_output(root: &Path, args: &[&str]) -> String {
    let out = std::process::Command::new(bin())
        .current_dir(root)
        .env("NO_COLOR", "1")
        .args(args)
        .output()
        .unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    normalise_timing(&text)
}

fn normalise_timing(text: &str) -> String {
    // JSON: "load": 1.234, inside timing_ms; text: "... ms" figures.
    let mut out = String::new();
    let mut in_timing = false;
    for line in text.lines() {
        let t = line.trim_start();
        if t.starts_with("\"timing_ms\"") {
            in_timing = true;
        }
        if in_timing && t.starts_with('"') && t.contains(':') && !t.starts_with("\"timing_ms\"") {
            let key = t.split(':').next().unwrap();
            let indent = &line[..line.len() - t.len()];
            let comma = if t.ends_with(',') { "," } else { "" };
            out.push_str(&format!("{indent}{key}: 0{comma}\n"));
            continue;
        }
        if in_timing && t.starts_with('}') {
            in_timing = false;
        }
        out.push_str(&blank_ms(line));
        out.push('\n');
    }
    out
}

/// `12.3 ms` → `N ms` in the text report.
fn blank_ms(line: &str) -> String {
    let words: Vec<&str> = line.split(' ').collect();
    let mut out = Vec::with_capacity(words.len());
    for (i, w) in words.iter().enumerate() {
        let next_ms = words.get(i + 1).is_some_and(|n| n.starts_with("ms"));
        let num = w.trim_start_matches('(');
        if (next_ms && num.parse::<f64>().is_ok())
            || (w.ends_with("ms")
                && w.trim_end_matches("ms")
                    .trim_start_matches('(')
                    .parse::<f64>()
                    .is_ok())
        {
            // Right-aligned figures are padded to their width: drop the padding too.
            while out.last().is_some_and(|p: &String| p.is_empty()) {
                out.pop();
            }
            let prefix = if w.starts_with('(') { "(" } else { "" };
            let suffix = if w.ends_with("ms") { "Nms" } else { "N" };
            out.push(format!("{prefix}{suffix}"));
        } else {
            out.push((*w).to_string());
        }
    }
    out.join(" ")
}

fn snapshot(name: &str, actual: &str) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/snapshots")
        .join(name);
    if std::env::var_os("UPDATE_SNAPSHOTS").is_some_and(|v| v == "1") {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, actual).unwrap();
        return;
    }
    let expected = std::fs::read_to_string(&path).unwrap_or_else(|_| {
        panic!(
            "missing snapshot {}; run with UPDATE_SNAPSHOTS=1 to create it",
            path.display()
        )
    });
    assert!(
        expected == actual,
        "snapshot {} differs (UPDATE_SNAPSHOTS=1 regenerates it)\n--- expected\n{expected}\n--- actual\n{actual}",
        path.display()
    );
}

const SMALL: &str = "kitchen-models/11361_trashcan/mobility.urdf";

#[test]
fn snapshot_text_and_json_report() {
    let Some(root) = common::shared_assets() else {
        return;
    };
    let text = cli_output(&root, &["check", "--no-sweep", SMALL]);
    assert!(text.contains("11361_trashcan"), "{text}");
    snapshot("trashcan.txt", &text);
    let json = cli_output(&root, &["check", "--no-sweep", "--format", "json", SMALL]);
    snapshot("trashcan.json", &json);
}

#[test]
fn json_schema_shape() {
    let Some(root) = common::shared_assets() else {
        return;
    };
    let out = std::process::Command::new(bin())
        .current_dir(&root)
        .args([
            "check",
            "--no-sweep",
            "--format",
            "json",
            SMALL,
            "example-robot-data/pr2/example-robot-data/robots/pr2_description/urdf/pr2.urdf",
        ])
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["schema"], "articheck.report/1");
    let assets = v["assets"].as_array().unwrap();
    assert_eq!(assets.len(), 2);
    let mut saw_mimic = false;
    let mut saw_location = false;
    for a in assets {
        assert!(a["asset"].is_string());
        assert!(["pass", "fail", "error"].contains(&a["status"].as_str().unwrap()));
        for d in a["diagnostics"].as_array().unwrap() {
            for k in ["code", "severity", "message", "subject", "location", "hint"] {
                assert!(d.get(k).is_some(), "diagnostic lacks `{k}`: {d}");
            }
            assert!(["error", "warning", "info"].contains(&d["severity"].as_str().unwrap()));
            if let Some(l) = d["location"].as_object() {
                assert!(l["file"].is_string() && l["line"].is_u64() && l["column"].is_u64());
                saw_location = true;
            }
        }
        assert!(!a["links"].as_array().unwrap().is_empty());
        for j in a["joints"].as_array().unwrap() {
            for k in ["name", "type", "parent", "child", "axis", "limits", "mimic"] {
                assert!(j.get(k).is_some(), "joint lacks `{k}`: {j}");
            }
            assert_eq!(j["axis"].as_array().unwrap().len(), 3);
            if let Some(m) = j["mimic"].as_object() {
                assert!(m["joint"].is_string() && m["multiplier"].is_f64() && m["offset"].is_f64());
                saw_mimic = true;
            }
            if let Some(l) = j["limits"].as_object() {
                for k in ["lower", "upper", "effort", "velocity"] {
                    assert!(l.contains_key(k));
                }
            }
        }
        assert!(a["timing_ms"].is_object());
        assert!(a["timing_ms"]["total"].is_number());
    }
    assert!(saw_mimic && saw_location);
}
