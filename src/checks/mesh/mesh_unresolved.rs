use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "M001",
    name: "mesh-unresolved",
    severity: Severity::Error,
    summary: "A mesh filename cannot be turned into a path (unknown `package://` package, unsupported URI scheme).",
    why: "The geometry is silently missing in tools that skip unresolvable meshes (rapier3d-urdf returns no collider) and fatal in others (urdf-rs panics without ROS).",
    example: "<mesh filename=\"package://my_robot_description/meshes/base.stl\"/>   <!-- no folder my_robot_description found -->",
    fix: "Pass `--package NAME=DIR`, set ROS_PACKAGE_PATH, place the package folder (or its package.xml) above the URDF, or use a relative path.",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    for (g, filename, span, resolved) in mesh_refs(asset) {
        if let Err(e) = resolved {
            out.emit(
                &RULE,
                link_subject(asset, g.link),
                Some(span),
                format!("{} cannot be resolved: {e}", mesh_label(asset, g, filename)),
                Some("pass --package NAME=DIR or set ROS_PACKAGE_PATH".to_string()),
            );
        }
    }
}
