//! Deliberately broken URDFs: one per diagnostic, plus hostile inputs (truncated,
//! binary, non-UTF-8, deeply nested, entity bombs). Each comes with a truth.json
//! listing the codes it must produce.

use super::builder::{Cuboid, boxes_obj};
use glam::DVec3;
use serde_json::json;
use std::path::{Path, PathBuf};

/// A URDF that passes every static check; fixtures change one thing in it.
pub const VALID: &str = r#"<?xml version="1.0"?>
<robot name="fixture">
  <link name="base">
    <inertial><mass value="2"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
    <visual><geometry><mesh filename="meshes/base.obj"/></geometry></visual>
    <collision><geometry><mesh filename="meshes/base.obj"/></geometry></collision>
  </link>
  <link name="lid">
    <inertial><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <visual><geometry><mesh filename="meshes/lid.obj"/></geometry></visual>
    <collision><geometry><mesh filename="meshes/lid.obj"/></geometry></collision>
  </link>
  <joint name="hinge" type="revolute">
    <parent link="base"/>
    <child link="lid"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
</robot>
"#;

const LID_INERTIAL: &str = r#"<inertial><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>"#;
const LIMIT: &str = r#"<limit lower="-1" upper="1" effort="10" velocity="1"/>"#;
const LID_COLLISION: &str =
    r#"<collision><geometry><mesh filename="meshes/lid.obj"/></geometry></collision>"#;
const JOINT_END: &str = "  </joint>\n</robot>";

enum Body {
    /// Replace the first occurrence of `.0` with `.1` in [`VALID`] (several pairs allowed).
    Edit(&'static [(&'static str, &'static str)]),
    Bytes(Vec<u8>),
}

/// `links` geometry-less links on fixed joints: the smallest text with that many.
fn bare_chain(links: usize) -> String {
    let mut s = String::from("<robot name=\"bare\">\n<link name=\"l0\"/>\n");
    for i in 1..links {
        s.push_str(&format!(
            "<link name=\"l{i}\"/><joint name=\"j{i}\" type=\"fixed\"><parent link=\"l{}\"/><child link=\"l{i}\"/></joint>\n",
            i - 1
        ));
    }
    s.push_str("</robot>\n");
    s
}

struct Fixture {
    code: &'static str,
    name: &'static str,
    body: Body,
    /// Extra files: (relative path, contents).
    files: Vec<(&'static str, Vec<u8>)>,
    /// Codes that must appear (the first is the fixture's own).
    codes: Vec<&'static str>,
}

fn fx(
    code: &'static str,
    name: &'static str,
    edits: &'static [(&'static str, &'static str)],
) -> Fixture {
    Fixture {
        code,
        name,
        body: Body::Edit(edits),
        files: Vec::new(),
        codes: vec![code],
    }
}

fn fixtures() -> Vec<Fixture> {
    let deep = format!(
        "<robot name=\"deep\">{}{}</robot>",
        "<a>".repeat(100_000),
        "</a>".repeat(100_000)
    );
    let bomb = r#"<?xml version="1.0"?>
<!DOCTYPE lolz [<!ENTITY lol "lol"><!ENTITY lol1 "&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;">
<!ENTITY lol2 "&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;"><!ENTITY lol3 "&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;">
<!ENTITY lol4 "&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;"><!ENTITY lol5 "&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;">
<!ENTITY lol6 "&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;"><!ENTITY lol7 "&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;">
<!ENTITY lol8 "&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;"><!ENTITY lol9 "&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;">]>
<robot name="&lol9;"><link name="base"/></robot>
"#;
    let mut non_utf8 = VALID.replace("fixture", "fixture_\u{0}").into_bytes();
    let nul = non_utf8.iter().position(|&b| b == 0).unwrap_or(0);
    non_utf8[nul] = 0xC3; // a lone UTF-8 lead byte followed by '"'
    let mut binary = vec![0u8; 84];
    binary[80] = 1;
    binary.extend_from_slice(&[0u8; 50]);
    let big = boxes_obj(&[Cuboid::new(DVec3::splat(-500.0), DVec3::splat(500.0))]).into_bytes();
    let mut v = vec![
        fx("U001", "xml_syntax", &[("</robot>", "")]),
        Fixture {
            code: "U001",
            name: "truncated",
            body: Body::Bytes(VALID.as_bytes()[..VALID.len() / 2].to_vec()),
            files: vec![],
            codes: vec!["U001"],
        },
        Fixture {
            code: "U001",
            name: "deep_nesting",
            body: Body::Bytes(deep.into_bytes()),
            files: vec![],
            codes: vec!["U001"],
        },
        Fixture {
            code: "U001",
            name: "entity_bomb",
            body: Body::Bytes(bomb.as_bytes().to_vec()),
            files: vec![],
            codes: vec!["U001"],
        },
        Fixture {
            code: "U009",
            name: "strict_parser_skipped",
            body: Body::Bytes(bare_chain(2_600).into_bytes()),
            files: vec![],
            codes: vec!["U009"],
        },
        Fixture {
            code: "U002",
            name: "binary",
            body: Body::Bytes(binary),
            files: vec![],
            codes: vec!["U002"],
        },
        Fixture {
            code: "U002",
            name: "non_utf8",
            body: Body::Bytes(non_utf8),
            files: vec![],
            codes: vec!["U002"],
        },
        fx(
            "U003",
            "not_a_robot",
            &[
                ("<robot name=\"fixture\">", "<sdf version=\"1.6\">"),
                ("</robot>", "</sdf>"),
            ],
        ),
        fx(
            "U004",
            "missing_robot_name",
            &[("<robot name=\"fixture\">", "<robot>")],
        ),
        fx(
            "U005",
            "malformed_number",
            &[("xyz=\"0 0 0.5\"", "xyz=\"0 0.5\"")],
        ),
        fx(
            "U006",
            "missing_required",
            &[("    <child link=\"lid\"/>\n", "")],
        ),
        fx(
            "U007",
            "non_finite_number",
            &[("xyz=\"0 0 0.5\"", "xyz=\"0 0 inf\"")],
        ),
        fx(
            "U008",
            "strict_parser_rejects",
            &[(LIMIT, r#"<limit lower="-1" upper="1" effort="10"/>"#)],
        ),
        fx(
            "T001",
            "duplicate_link",
            &[(
                "  <joint name=\"hinge\"",
                "  <link name=\"lid\"/>\n  <joint name=\"hinge\"",
            )],
        ),
        fx(
            "T002",
            "duplicate_joint",
            &[(
                JOINT_END,
                "  </joint>\n  <joint name=\"hinge\" type=\"fixed\"><parent link=\"base\"/><child link=\"extra\"/></joint>\n  <link name=\"extra\"/>\n</robot>",
            )],
        ),
        fx(
            "T003",
            "unknown_link",
            &[("<child link=\"lid\"/>", "<child link=\"lidd\"/>")],
        ),
        fx(
            "T004",
            "multiple_roots",
            &[(
                "  <joint name=\"hinge\"",
                "  <link name=\"floating_part\"/>\n  <joint name=\"hinge\"",
            )],
        ),
        fx(
            "T005",
            "no_root",
            &[(
                JOINT_END,
                "  </joint>\n  <joint name=\"back\" type=\"fixed\"><parent link=\"lid\"/><child link=\"base\"/></joint>\n</robot>",
            )],
        ),
        fx(
            "T006",
            "kinematic_loop",
            &[(
                JOINT_END,
                "  </joint>\n  <link name=\"x\"/><link name=\"y\"/>\n  <joint name=\"xy\" type=\"fixed\"><parent link=\"x\"/><child link=\"y\"/></joint>\n  <joint name=\"yx\" type=\"fixed\"><parent link=\"y\"/><child link=\"x\"/></joint>\n</robot>",
            )],
        ),
        fx(
            "T007",
            "multiple_parents",
            &[(
                JOINT_END,
                "  </joint>\n  <link name=\"frame\"/>\n  <joint name=\"base_frame\" type=\"fixed\"><parent link=\"base\"/><child link=\"frame\"/></joint>\n  <joint name=\"second\" type=\"fixed\"><parent link=\"frame\"/><child link=\"lid\"/></joint>\n</robot>",
            )],
        ),
        fx("T008", "no_links", &[]),
        fx(
            "T009",
            "unknown_joint_type",
            &[("type=\"revolute\"", "type=\"hinge\"")],
        ),
        fx(
            "T010",
            "unsupported_joint_type",
            &[("type=\"revolute\"", "type=\"floating\"")],
        ),
        fx("J001", "missing_limits", &[(LIMIT, "")]),
        fx(
            "J002",
            "inverted_limits",
            &[(
                LIMIT,
                r#"<limit lower="1" upper="-1" effort="10" velocity="1"/>"#,
            )],
        ),
        fx(
            "J003",
            "zero_range",
            &[(
                LIMIT,
                r#"<limit lower="0.3" upper="0.3" effort="10" velocity="1"/>"#,
            )],
        ),
        fx(
            "J004",
            "reference_outside_limits",
            &[(
                LIMIT,
                r#"<limit lower="0.2" upper="1" effort="10" velocity="1"/>"#,
            )],
        ),
        fx(
            "J005",
            "missing_effort_velocity",
            &[(LIMIT, r#"<limit lower="-1" upper="1"/>"#)],
        ),
        fx(
            "J006",
            "zero_axis",
            &[("<axis xyz=\"0 1 0\"/>", "<axis xyz=\"0 0 0\"/>")],
        ),
        fx(
            "J007",
            "non_unit_axis",
            &[("<axis xyz=\"0 1 0\"/>", "<axis xyz=\"0 0.1 0\"/>")],
        ),
        fx(
            "J008",
            "mimic_unknown_joint",
            &[(
                LIMIT,
                r#"<limit lower="-1" upper="1" effort="10" velocity="1"/><mimic joint="hinj"/>"#,
            )],
        ),
        fx(
            "J009",
            "mimic_loop",
            &[(
                JOINT_END,
                "    <mimic joint=\"hinge2\"/>\n  </joint>\n  <link name=\"lid2\"/>\n  <joint name=\"hinge2\" type=\"revolute\"><parent link=\"base\"/><child link=\"lid2\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/><mimic joint=\"hinge\"/></joint>\n</robot>",
            )],
        ),
        fx(
            "J010",
            "continuous_with_limits",
            &[("type=\"revolute\"", "type=\"continuous\"")],
        ),
        fx(
            "M001",
            "mesh_unresolved",
            &[(
                "meshes/lid.obj\"/></geometry></visual>",
                "package://no_such_package/meshes/lid.obj\"/></geometry></visual>",
            )],
        ),
        fx(
            "M002",
            "mesh_missing",
            &[(
                "meshes/lid.obj\"/></geometry></visual>",
                "meshes/lid_missing.obj\"/></geometry></visual>",
            )],
        ),
        Fixture {
            code: "M003",
            name: "mesh_unreadable",
            body: Body::Edit(&[(
                "meshes/lid.obj\"/></geometry></visual>",
                "meshes/broken.obj\"/></geometry></visual>",
            )]),
            files: vec![(
                "meshes/broken.obj",
                b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99\n".to_vec(),
            )],
            codes: vec!["M003"],
        },
        Fixture {
            code: "M004",
            name: "mesh_unsupported",
            body: Body::Edit(&[(
                "meshes/lid.obj\"/></geometry></visual>",
                "meshes/lid.fbx\"/></geometry></visual>",
            )]),
            files: vec![("meshes/lid.fbx", b"Kaydara FBX Binary".to_vec())],
            codes: vec!["M004"],
        },
        Fixture {
            code: "M005",
            name: "mesh_empty",
            body: Body::Edit(&[(
                "meshes/lid.obj\"/></geometry></visual>",
                "meshes/empty.obj\"/></geometry></visual>",
            )]),
            files: vec![("meshes/empty.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\n".to_vec())],
            codes: vec!["M005"],
        },
        Fixture {
            code: "M006",
            name: "degenerate_triangles",
            body: Body::Edit(&[(
                "meshes/lid.obj\"/></geometry></visual>",
                "meshes/degenerate.obj\"/></geometry></visual>",
            )]),
            files: vec![(
                "meshes/degenerate.obj",
                b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nf 1 2 3\nf 1 2 4\nf 1 1 3\n".to_vec(),
            )],
            codes: vec!["M006"],
        },
        Fixture {
            code: "M007",
            name: "non_finite_vertices",
            body: Body::Edit(&[(
                "meshes/lid.obj\"/></geometry></visual>",
                "meshes/nan.obj\"/></geometry></visual>",
            )]),
            files: vec![(
                "meshes/nan.obj",
                b"v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n".to_vec(),
            )],
            codes: vec!["M007"],
        },
        fx(
            "M008",
            "path_escapes_asset",
            &[(
                "meshes/lid.obj\"/></geometry></visual>",
                "../../../../../../../../etc/passwd\"/></geometry></visual>",
            )],
        ),
        Fixture {
            code: "M009",
            name: "implausible_units",
            body: Body::Edit(&[(
                "meshes/lid.obj\"/></geometry></visual>",
                "meshes/lid_mm.obj\"/></geometry></visual>",
            )]),
            files: vec![("meshes/lid_mm.obj", big)],
            codes: vec!["M009"],
        },
        fx(
            "M010",
            "invalid_geometry_size",
            &[(
                "<mesh filename=\"meshes/lid.obj\"/></geometry></visual>",
                "<box size=\"0.2 0 0.2\"/></geometry></visual>",
            )],
        ),
        fx("M011", "no_collision_geometry", &[(LID_COLLISION, "")]),
        fx("I001", "mass_missing", &[(LID_INERTIAL, "")]),
        fx(
            "I002",
            "mass_non_positive",
            &[("<mass value=\"0.5\"/>", "<mass value=\"0\"/>")],
        ),
        fx(
            "I003",
            "inertia_not_positive_definite",
            &[(
                "ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"",
                "ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"",
            )],
        ),
        fx(
            "I004",
            "inertia_triangle_inequality",
            &[(
                "ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"",
                "ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.03\"",
            )],
        ),
        fx(
            "I005",
            "mass_as_attribute",
            &[(LID_INERTIAL, r#"<inertial mass="0.5"/>"#)],
        ),
        fx(
            "I006",
            "inertia_missing",
            &[(LID_INERTIAL, r#"<inertial><mass value="0.5"/></inertial>"#)],
        ),
    ];
    // T008 needs a robot with no links at all, which no edit of VALID gives.
    if let Some(f) = v.iter_mut().find(|f| f.code == "T008") {
        f.body = Body::Bytes(b"<?xml version=\"1.0\"?>\n<robot name=\"empty\"/>\n".to_vec());
    }
    v
}

pub fn write_all(out: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut written = Vec::new();
    let base = boxes_obj(&[Cuboid::new(
        DVec3::new(-0.3, -0.3, 0.0),
        DVec3::new(0.3, 0.3, 0.48),
    )]);
    let lid = boxes_obj(&[Cuboid::new(
        DVec3::new(-0.3, -0.3, 0.0),
        DVec3::new(0.3, 0.3, 0.02),
    )]);
    for f in fixtures() {
        let dir = out.join(format!("{}_{}", f.code, f.name));
        std::fs::create_dir_all(dir.join("meshes"))?;
        std::fs::write(dir.join("meshes/base.obj"), &base)?;
        std::fs::write(dir.join("meshes/lid.obj"), &lid)?;
        for (rel, bytes) in &f.files {
            std::fs::write(dir.join(rel), bytes)?;
        }
        let bytes = match &f.body {
            Body::Bytes(b) => b.clone(),
            Body::Edit(edits) => {
                let mut text = VALID.to_string();
                for (from, to) in edits.iter() {
                    assert!(
                        text.contains(from),
                        "fixture {} edits text that is not in VALID: {from}",
                        f.name
                    );
                    text = text.replacen(from, to, 1);
                }
                text.into_bytes()
            }
        };
        let urdf = dir.join("model.urdf");
        std::fs::write(&urdf, bytes)?;
        let truth = json!({
            "schema": "articheck.truth/1",
            "kind": "broken",
            "fixture": f.name,
            "expect_codes": f.codes,
        });
        std::fs::write(
            dir.join("truth.json"),
            serde_json::to_string_pretty(&truth)? + "\n",
        )?;
        written.push(urdf);
    }
    // The valid base itself: it must produce no warnings or errors.
    let dir = out.join("valid");
    std::fs::create_dir_all(dir.join("meshes"))?;
    std::fs::write(dir.join("meshes/base.obj"), &base)?;
    std::fs::write(dir.join("meshes/lid.obj"), &lid)?;
    std::fs::write(dir.join("model.urdf"), VALID)?;
    let truth = json!({"schema": "articheck.truth/1", "kind": "broken", "fixture": "valid", "expect_codes": []});
    std::fs::write(
        dir.join("truth.json"),
        serde_json::to_string_pretty(&truth)? + "\n",
    )?;
    written.push(dir.join("model.urdf"));
    Ok(written)
}
