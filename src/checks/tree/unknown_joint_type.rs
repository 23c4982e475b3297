use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "T009",
    name: "unknown-joint-type",
    severity: Severity::Error,
    summary: "A joint's type is not one of fixed, revolute, continuous, prismatic, floating, planar.",
    why: "Parsers refuse unknown types or treat them as fixed; the part then does not move as intended.",
    example: "<joint name=\"hinge\" type=\"hinge\">...</joint>",
    fix: "Use a URDF joint type: a door hinge is `revolute` (or `continuous` without limits), a drawer `prismatic`.",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    for i in &asset.issues {
        if let IssueKind::UnknownJointType(t) = &i.kind {
            out.emit(
                &RULE,
                i.subject.clone(),
                Some(i.span),
                format!("joint type `{t}` is not a URDF joint type; the joint is treated as fixed"),
                Some("use fixed, revolute, continuous, prismatic, floating or planar".to_string()),
            );
        }
    }
}
