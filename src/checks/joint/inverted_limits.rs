use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "J002",
    name: "inverted-limits",
    severity: Severity::Error,
    summary: "A joint's lower limit is greater than its upper limit.",
    why: "There is no valid joint value. Simulators clamp to one end or reject the joint; exporters that flip an axis without flipping the limits produce this.",
    example: "<limit lower=\"1.57\" upper=\"0\" effort=\"10\" velocity=\"1\"/>",
    fix: "Swap the values, and check whether the axis was flipped (then negate both and swap).",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    let Some(robot) = &asset.robot else { return };
    for j in robot.joints.iter().filter(|j| j.kind.needs_limits()) {
        if let (Some((lo, hi)), Some(l)) = (j.declared_limits(), &j.limit)
            && lo > hi
        {
            out.emit(
                &RULE,
                Subject::Joint(j.name.clone()),
                Some(l.span),
                format!(
                    "joint `{}` has lower limit {lo} above upper limit {hi}",
                    j.name
                ),
                Some(format!("swap them: lower=\"{hi}\" upper=\"{lo}\"")),
            );
        }
    }
}
