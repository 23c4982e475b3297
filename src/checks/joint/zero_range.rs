use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "J003",
    name: "zero-range",
    severity: Severity::Warning,
    summary: "A revolute or prismatic joint has lower == upper, so it cannot move.",
    why: "A movable joint that cannot move is either a fixed joint in disguise or a missing range (urdf-rs writes [0, 0] for a missing <limit>).",
    example: "<limit lower=\"0\" upper=\"0\" effort=\"1\" velocity=\"1\"/>",
    fix: "Give the real range, or make the joint `fixed`.",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    let Some(robot) = &asset.robot else { return };
    for j in robot.joints.iter().filter(|j| j.kind.needs_limits()) {
        if let (Some((lo, hi)), Some(l)) = (j.declared_limits(), &j.limit)
            && lo == hi
        {
            out.emit(
                &RULE,
                Subject::Joint(j.name.clone()),
                Some(l.span),
                format!("joint `{}` has a zero range [{lo}, {hi}]", j.name),
                Some("give the real range or make the joint fixed".to_string()),
            );
        }
    }
}
