use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "U004",
    name: "missing-robot-name",
    severity: Severity::Error,
    summary: "The <robot> element has no name (or an empty one).",
    why: "urdfdom (check_urdf, ROS, Gazebo) refuses a robot without a name.",
    example: "<robot><link name=\"base\"/></robot>",
    fix: "Add a name: <robot name=\"my_robot\">.",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    let Some(robot) = &asset.robot else { return };
    if robot.name.as_deref().is_none_or(|n| n.trim().is_empty()) {
        out.emit(
            &RULE,
            Subject::Robot,
            Some(robot.span),
            "the <robot> element has no name",
            Some("add name=\"...\" to <robot>".to_string()),
        );
    }
}
