use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "T008",
    name: "no-links",
    severity: Severity::Error,
    summary: "The robot has no <link>.",
    why: "An empty robot loads as nothing; urdfdom refuses it. It usually means an exporter failed or the file is a xacro macro file.",
    example: "<robot name=\"r\"/>",
    fix: "Export the model again, or expand xacro macros first.",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    let Some(robot) = &asset.robot else { return };
    if robot.links.is_empty() {
        out.emit(
            &RULE,
            Subject::Robot,
            Some(robot.span),
            "the robot has no links",
            None,
        );
    }
}
