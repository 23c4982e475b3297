use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "I002",
    name: "mass-non-positive",
    severity: Severity::Error,
    summary: "A link's mass is zero or negative.",
    why: "A moving body needs positive mass: MuJoCo refuses ('mass and inertia of moving bodies must be larger than mjMINVAL'), other engines divide by zero or treat the body as static.",
    example: "<inertial><mass value=\"0\"/><inertia ixx=\"0\" .../></inertial>",
    fix: "Set the real mass in kilograms (> 0).",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    let Some(robot) = &asset.robot else { return };
    for (li, link) in robot.links.iter().enumerate() {
        let Some(m) = link.inertial.as_ref().and_then(|i| i.mass) else {
            continue;
        };
        if m <= 0.0 {
            let severity = if is_moving_link(asset, li) {
                RULE.severity
            } else {
                Severity::Warning
            };
            out.emit_with_severity(
                &RULE,
                severity,
                Subject::Link(link.name.clone()),
                link.inertial.as_ref().map(|i| i.span),
                format!("link `{}` has mass {m}", link.name),
                None,
            );
        }
    }
}
