use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "M010",
    name: "invalid-geometry-size",
    severity: Severity::Error,
    summary: "A primitive has a zero or negative size, or a mesh scale has a zero component.",
    why: "Zero-size geometry collapses to nothing (no collisions, no inertia from geometry); negative sizes are undefined. A negative mesh scale mirrors the mesh and flips its triangles inside out, which breaks inside/outside tests (warning).",
    example: "<box size=\"0.4 0 0.6\"/>",
    fix: "Give positive dimensions; to mirror a mesh, export the mirrored mesh instead of using a negative scale.",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    let Some(robot) = &asset.robot else { return };
    for link in &robot.links {
        for el in link.visuals.iter().chain(&link.collisions) {
            let Some(g) = &el.geometry else { continue };
            let (bad, mirrored) = match g {
                Geometry::Box { size } => (size.min_element() <= 0.0, false),
                Geometry::Cylinder { radius, length } | Geometry::Capsule { radius, length } => {
                    (*radius <= 0.0 || *length <= 0.0, false)
                }
                Geometry::Sphere { radius } => (*radius <= 0.0, false),
                Geometry::Mesh { scale, .. } => (
                    scale.x * scale.y * scale.z == 0.0,
                    scale.x * scale.y * scale.z < 0.0,
                ),
            };
            let subject = Subject::Link(link.name.clone());
            if bad {
                out.emit(
                    &RULE,
                    subject,
                    Some(el.span),
                    format!(
                        "geometry of link `{}` has a zero or negative size: {g:?}",
                        link.name
                    ),
                    None,
                );
            } else if mirrored {
                out.emit_with_severity(&RULE, Severity::Warning, subject, Some(el.span), format!("mesh of link `{}` has a negative scale: it is mirrored and its triangles face inward", link.name), None);
            }
        }
    }
}
