use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "U003",
    name: "not-a-robot",
    severity: Severity::Error,
    summary: "The root element is not <robot>.",
    why: "A URDF's root must be <robot>; other roots (an SDF <sdf>, a xacro wrapper) are not URDF and loaders reject them.",
    example: "<sdf version=\"1.6\"><model name=\"m\"/></sdf>",
    fix: "Convert the file to URDF (expand xacro first: `xacro model.urdf.xacro > model.urdf`).",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    for i in &asset.issues {
        if let IssueKind::NotRobot(root) = &i.kind {
            out.emit(
                &RULE,
                Subject::Robot,
                Some(i.span),
                format!("the root element is <{root}>, not <robot>"),
                None,
            );
        }
    }
}
