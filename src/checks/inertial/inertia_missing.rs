use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "I006",
    name: "inertia-missing",
    severity: Severity::Warning,
    summary: "An <inertial> gives a mass but no <inertia> tensor.",
    why: "urdf-rs refuses the file; other readers assume zero inertia, which makes the body spin infinitely fast under any torque.",
    example: "<inertial><mass value=\"2\"/></inertial>",
    fix: "Add <inertia ixx iyy izz ixy ixz iyz>, e.g. of the link's bounding box: ixx = m(y²+z²)/12 ...",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    let Some(robot) = &asset.robot else { return };
    for link in &robot.links {
        let Some(i) = &link.inertial else { continue };
        if i.mass.is_some() && i.inertia.is_none() {
            out.emit(
                &RULE,
                Subject::Link(link.name.clone()),
                Some(i.span),
                format!("link `{}` has a mass but no inertia tensor", link.name),
                None,
            );
        }
    }
}
