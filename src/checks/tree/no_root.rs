use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "T005",
    name: "no-root",
    severity: Severity::Error,
    summary: "Every link has a parent, so there is no root link.",
    why: "Without a root there is nothing to place the tree against: every link is on a cycle.",
    example: "<joint name=\"a\" type=\"fixed\"><parent link=\"x\"/><child link=\"y\"/></joint>\n<joint name=\"b\" type=\"fixed\"><parent link=\"y\"/><child link=\"x\"/></joint>",
    fix: "Remove the joint that gives the intended base link a parent.",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    let (Some(robot), Some(kin)) = (&asset.robot, &asset.kinematics) else {
        return;
    };
    if !robot.links.is_empty() && kin.roots.is_empty() {
        out.emit(
            &RULE,
            Subject::Robot,
            Some(robot.span),
            "no link is free of a parent joint, so the tree has no root",
            None,
        );
    }
}
