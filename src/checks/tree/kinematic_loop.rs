use crate::checks::prelude::*;
use std::collections::{HashMap, HashSet};

pub static RULE: Rule = Rule {
    code: "T006",
    name: "kinematic-loop",
    severity: Severity::Error,
    summary: "Joints form a cycle (including a joint whose parent is its own child).",
    why: "A cycle has no root to start forward kinematics from; the links on it cannot be placed, and most parsers reject the file.",
    example: "<joint name=\"a\" type=\"fixed\"><parent link=\"x\"/><child link=\"y\"/></joint>\n<joint name=\"b\" type=\"fixed\"><parent link=\"y\"/><child link=\"x\"/></joint>",
    fix: "Break the cycle: decide which link is the parent and remove or reverse the joint that closes the loop.",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    let (Some(robot), Some(kin)) = (&asset.robot, &asset.kinematics) else {
        return;
    };
    // Follow each link's first parent joint upward. Each link has at most one such
    // edge, so every walk ends at a root, at a link an earlier walk settled, or on a
    // cycle it is the first to enter: each link is visited once and each cycle is
    // reported once, by the first link (in document order) that reaches it.
    let mut first_parent: HashMap<&str, &Joint> = HashMap::new();
    for j in &robot.joints {
        if let Some(c) = j.child.as_deref() {
            first_parent.entry(c).or_insert(j);
        }
    }
    let mut settled: HashSet<&str> = HashSet::new();
    for link in &kin.link_names {
        let mut path: Vec<&str> = vec![link.as_str()];
        let mut on_path: HashMap<&str, usize> = HashMap::from([(link.as_str(), 0)]);
        let mut cur = link.as_str();
        while !settled.contains(cur) {
            crate::work::steps(1);
            let Some(j) = first_parent.get(cur) else {
                break;
            };
            let Some(p) = j.parent.as_deref() else { break };
            if let Some(&pos) = on_path.get(p) {
                let loop_text = arrow_path(path[pos..].iter().rev());
                out.emit(
                    &RULE,
                    Subject::Joint(j.name.clone()),
                    Some(j.span),
                    format!("joints form a loop through {loop_text} -> `{p}`"),
                    Some(
                        "these links are left out of forward kinematics and the sweep".to_string(),
                    ),
                );
                break;
            }
            on_path.insert(p, path.len());
            path.push(p);
            cur = p;
        }
        settled.extend(path);
    }
}
