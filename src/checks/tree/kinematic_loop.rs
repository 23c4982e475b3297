use crate::checks::prelude::*;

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
    // Follow each link's first parent upward; revisiting a link means a cycle.
    let parent_of = |child: &str| {
        robot
            .joints
            .iter()
            .find(|j| j.child.as_deref() == Some(child))
    };
    let mut reported = std::collections::HashSet::new();
    for link in &kin.link_names {
        let mut path: Vec<&str> = vec![link.as_str()];
        let mut cur = link.as_str();
        while let Some(j) = parent_of(cur) {
            let Some(p) = j.parent.as_deref() else { break };
            if let Some(pos) = path.iter().position(|&l| l == p) {
                let mut cycle: Vec<&str> = path[pos..].to_vec();
                cycle.sort();
                if reported.insert(cycle.clone()) {
                    let loop_text = path[pos..]
                        .iter()
                        .rev()
                        .map(|l| format!("`{l}`"))
                        .collect::<Vec<_>>()
                        .join(" -> ");
                    out.emit(
                        &RULE,
                        Subject::Joint(j.name.clone()),
                        Some(j.span),
                        format!("joints form a loop through {loop_text} -> `{p}`"),
                        Some(
                            "these links are left out of forward kinematics and the sweep"
                                .to_string(),
                        ),
                    );
                }
                break;
            }
            path.push(p);
            cur = p;
        }
    }
}
