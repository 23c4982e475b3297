use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "T001",
    name: "duplicate-link",
    severity: Severity::Error,
    summary: "Two <link> elements share a name.",
    why: "Joints refer to links by name, so which of the two a joint attaches to depends on the parser; urdfdom refuses the file.",
    example: "<link name=\"door\"/>\n<link name=\"door\"/>",
    fix: "Rename one of the links and update the joints that should refer to it.",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    let Some(robot) = &asset.robot else { return };
    for (name, spans) in duplicates(robot.links.iter().map(|l| (l.name.as_str(), l.span))) {
        out.emit(
            &RULE,
            Subject::Link(name.to_string()),
            Some(spans[1]),
            format!("link `{name}` is defined {} times", spans.len()),
            Some(format!(
                "first defined at line {}",
                asset.location(spans[0]).line
            )),
        );
    }
}
