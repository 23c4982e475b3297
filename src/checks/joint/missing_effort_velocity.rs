use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "J005",
    name: "missing-effort-velocity",
    severity: Severity::Warning,
    summary: "A <limit> lacks the `effort` or `velocity` attribute.",
    why: "URDF requires both for revolute and prismatic joints. urdfdom, yourdfpy's validate() and urdf-rs refuse the file; every PartNet-Mobility URDF omits them.",
    example: "<limit lower=\"0\" upper=\"1.57\"/>",
    fix: "Add effort (N or N·m) and velocity (m/s or rad/s), e.g. effort=\"100\" velocity=\"1\".",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    let Some(robot) = &asset.robot else { return };
    for j in robot.joints.iter().filter(|j| j.kind.needs_limits()) {
        let Some(l) = &j.limit else { continue };
        let missing: Vec<&str> = [("effort", l.effort), ("velocity", l.velocity)]
            .iter()
            .filter(|(_, v)| v.is_none())
            .map(|(n, _)| *n)
            .collect();
        if !missing.is_empty() {
            out.emit(
                &RULE,
                Subject::Joint(j.name.clone()),
                Some(l.span),
                format!(
                    "<limit> of joint `{}` has no {}",
                    j.name,
                    missing.join(" or ")
                ),
                Some("strict parsers (urdfdom, urdf-rs) refuse the file without them".to_string()),
            );
        }
    }
}
