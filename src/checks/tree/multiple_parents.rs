use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "T007",
    name: "multiple-parents",
    severity: Severity::Error,
    summary: "A link is the child of more than one joint.",
    why: "URDF describes a tree: each link has at most one parent. A second parent is a closed chain URDF cannot express; parsers keep one joint arbitrarily.",
    example: "<joint name=\"a\" type=\"fixed\"><parent link=\"base\"/><child link=\"door\"/></joint>\n<joint name=\"b\" type=\"fixed\"><parent link=\"frame\"/><child link=\"door\"/></joint>",
    fix: "Keep one joint per child link; model the closed chain another way (e.g. a mimic joint or an SDF).",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    let Some(robot) = &asset.robot else { return };
    let mut parents: std::collections::BTreeMap<&str, Vec<&Joint>> = Default::default();
    for j in &robot.joints {
        if let Some(c) = j.child.as_deref() {
            parents.entry(c).or_default().push(j);
        }
    }
    for (child, joints) in parents.into_iter().filter(|(_, js)| js.len() > 1) {
        let names: Vec<String> = joints.iter().map(|j| format!("`{}`", j.name)).collect();
        out.emit(
            &RULE,
            Subject::Link(child.to_string()),
            Some(joints[1].span),
            format!(
                "link `{child}` is the child of {} joints: {}",
                joints.len(),
                names.join(", ")
            ),
            Some(format!("only `{}` is used for kinematics", joints[0].name)),
        );
    }
}
