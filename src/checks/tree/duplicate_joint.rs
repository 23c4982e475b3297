use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "T002",
    name: "duplicate-joint",
    severity: Severity::Error,
    summary: "Two <joint> elements share a name.",
    why: "Controllers, mimic elements and joint states address joints by name; with two of them the second is unreachable or overrides the first depending on the tool.",
    example: "<joint name=\"hinge\" type=\"revolute\">...</joint>\n<joint name=\"hinge\" type=\"fixed\">...</joint>",
    fix: "Give every joint a unique name.",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    let Some(robot) = &asset.robot else { return };
    for (name, spans) in duplicates(robot.joints.iter().map(|j| (j.name.as_str(), j.span))) {
        out.emit(
            &RULE,
            Subject::Joint(name.to_string()),
            Some(spans[1]),
            format!("joint `{name}` is defined {} times", spans.len()),
            Some(format!(
                "first defined at line {}; only the first is used",
                asset.location(spans[0]).line
            )),
        );
    }
}
