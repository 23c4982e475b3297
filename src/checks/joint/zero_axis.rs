use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "J006",
    name: "zero-axis",
    severity: Severity::Error,
    summary: "A movable joint's axis is zero or not finite.",
    why: "There is no direction to move along; normalising it divides by zero and produces NaN poses. The joint is not swept.",
    example: "<axis xyz=\"0 0 0\"/>",
    fix: "Set the unit direction of motion, e.g. <axis xyz=\"0 0 1\"/>.",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    let Some(robot) = &asset.robot else { return };
    for j in robot
        .joints
        .iter()
        .filter(|j| j.kind.is_single_dof() && j.unit_axis().is_none())
    {
        let a = j.axis;
        out.emit(
            &RULE,
            Subject::Joint(j.name.clone()),
            j.axis_span.or(Some(j.span)),
            format!(
                "joint `{}` has axis ({} {} {}), which has no direction",
                j.name, a.x, a.y, a.z
            ),
            None,
        );
    }
}
