use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "J001",
    name: "missing-limits",
    severity: Severity::Error,
    summary: "A revolute or prismatic joint has no <limit> element.",
    why: "URDF requires limits for these types. urdfdom and PyBullet refuse the file; urdf-rs silently locks the joint at [0, 0], so the part never moves.",
    example: "<joint name=\"door\" type=\"revolute\"><parent link=\"body\"/><child link=\"door\"/><axis xyz=\"0 0 1\"/></joint>",
    fix: "Add <limit lower=\"...\" upper=\"...\" effort=\"...\" velocity=\"...\"/>, or make the joint `continuous` if it really has no stops. `articheck calibrate` can find the collision-free range.",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    let Some(robot) = &asset.robot else { return };
    for j in robot
        .joints
        .iter()
        .filter(|j| j.kind.needs_limits() && j.limit.is_none())
    {
        out.emit(
            &RULE,
            Subject::Joint(j.name.clone()),
            Some(j.span),
            format!("{} joint `{}` has no <limit>", j.kind.name(), j.name),
            Some(
                "add <limit lower upper effort velocity>; it is not swept until it has one"
                    .to_string(),
            ),
        );
    }
}
