use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "T003",
    name: "unknown-link",
    severity: Severity::Error,
    summary: "A joint's parent or child names a link that is not defined.",
    why: "The joint cannot be built; urdfdom fails with 'child link not found' and rapier3d-urdf panics on a missing map entry.",
    example: "<joint name=\"j\" type=\"fixed\"><parent link=\"base\"/><child link=\"doro\"/></joint>",
    fix: "Correct the link name (a typo is the usual cause) or add the missing <link>.",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    let Some(robot) = &asset.robot else { return };
    let known: std::collections::HashSet<&str> =
        robot.links.iter().map(|l| l.name.as_str()).collect();
    for j in &robot.joints {
        for (role, link) in [("parent", &j.parent), ("child", &j.child)] {
            if let Some(l) = link.as_deref().filter(|l| !known.contains(l)) {
                let hint =
                    closest(l, known.iter().copied()).map(|c| format!("did you mean `{c}`?"));
                out.emit(
                    &RULE,
                    Subject::Joint(j.name.clone()),
                    Some(j.span),
                    format!(
                        "joint `{}` names {role} link `{l}`, which is not defined",
                        j.name
                    ),
                    hint,
                );
            }
        }
    }
}
