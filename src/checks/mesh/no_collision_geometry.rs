use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "M011",
    name: "no-collision-geometry",
    severity: Severity::Info,
    summary: "A link has visual geometry but no collision geometry; the sweep uses the visual meshes.",
    why: "Simulators give such a link no collision at all (it falls through the floor, hands pass through it). articheck checks motion with the visual meshes instead and says so.",
    example: "<link name=\"door\"><visual><geometry><mesh filename=\"door.obj\"/></geometry></visual></link>",
    fix: "Add <collision> elements (the visual mesh, or a simplified/convex version of it).",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    let Some(robot) = &asset.robot else { return };
    for (li, link) in robot.links.iter().enumerate() {
        if link.collisions.is_empty() && !link.visuals.is_empty() {
            let has_visual_mesh = asset
                .link_geometry(li, GeometryRole::Visual)
                .any(|g| g.mesh.as_ref().is_some_and(|m| !m.is_empty()));
            if has_visual_mesh {
                out.emit(&RULE, Subject::Link(link.name.clone()), Some(link.span), format!("link `{}` has no <collision>; its visual geometry is used for collision checks", link.name), None);
            }
        }
    }
}
