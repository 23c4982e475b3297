use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "J009",
    name: "mimic-loop",
    severity: Severity::Error,
    summary: "Mimic joints follow each other in a cycle.",
    why: "No joint in the cycle is free to drive the others, so the values are undefined; solvers that resolve mimic chains recursively can hang.",
    example: "<joint name=\"a\" ...><mimic joint=\"b\"/></joint>\n<joint name=\"b\" ...><mimic joint=\"a\"/></joint>",
    fix: "Remove <mimic> from the joint that should drive the others.",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    let Some(robot) = &asset.robot else { return };
    let leader = |name: &str| {
        robot
            .joints
            .iter()
            .find(|j| j.name == name)
            .and_then(|j| j.mimic.as_ref())
            .map(|m| m.joint.as_str())
    };
    let mut reported: Vec<Vec<String>> = Vec::new();
    for j in robot
        .joints
        .iter()
        .filter(|j| j.mimic.as_ref().is_some_and(|m| m.joint != j.name))
    {
        let mut chain = vec![j.name.as_str()];
        let mut cur = j.name.as_str();
        while let Some(next) = leader(cur) {
            if let Some(pos) = chain.iter().position(|&c| c == next) {
                let mut key: Vec<String> = chain[pos..].iter().map(|s| s.to_string()).collect();
                key.sort();
                if !reported.contains(&key) {
                    let text = chain[pos..]
                        .iter()
                        .map(|c| format!("`{c}`"))
                        .collect::<Vec<_>>()
                        .join(" -> ");
                    out.emit(
                        &RULE,
                        Subject::Joint(j.name.clone()),
                        j.mimic.as_ref().map(|m| m.span),
                        format!("mimic joints form a loop: {text} -> `{next}`"),
                        Some(
                            "the joints on the loop are held at their reference value".to_string(),
                        ),
                    );
                    reported.push(key);
                }
                break;
            }
            chain.push(next);
            cur = next;
        }
    }
}
