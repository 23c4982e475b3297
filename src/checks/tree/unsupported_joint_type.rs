use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "T010",
    name: "unsupported-joint-type",
    severity: Severity::Info,
    summary: "A floating or planar joint: valid URDF, but not swept for collisions.",
    why: "These joints have several degrees of freedom and no limits in URDF, so there is no range to sweep; articheck holds them at their origin.",
    example: "<joint name=\"base\" type=\"floating\">...</joint>",
    fix: "Nothing to fix if intended. Check the parts they carry by sweeping the single-axis joints below them.",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    let Some(robot) = &asset.robot else { return };
    for j in &robot.joints {
        if matches!(j.kind, JointType::Floating | JointType::Planar) {
            out.emit(
                &RULE,
                Subject::Joint(j.name.clone()),
                Some(j.span),
                format!(
                    "joint `{}` is {}; it is held at its origin and not swept",
                    j.name,
                    j.kind.name()
                ),
                None,
            );
        }
    }
}
