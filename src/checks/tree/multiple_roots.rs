use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "T004",
    name: "multiple-roots",
    severity: Severity::Error,
    summary: "More than one link has no parent joint.",
    why: "A URDF has exactly one root. With several, the extra trees float unattached: urdfdom refuses the file ('Two root links found'), and simulators drop or misplace the extra parts.",
    example: "<link name=\"cabinet\"/><link name=\"door\"/>   <!-- no joint connects them -->",
    fix: "Connect each extra root to the tree with a joint (fixed if it should not move).",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    let (Some(robot), Some(kin)) = (&asset.robot, &asset.kinematics) else {
        return;
    };
    // Links whose only parent joints name unknown links count as roots here too.
    let roots: Vec<usize> = kin
        .roots
        .iter()
        .copied()
        .filter(|&l| !has_declared_parent(robot, &kin.link_names[l]))
        .collect();
    if roots.len() > 1 {
        let names: Vec<String> = roots
            .iter()
            .map(|&l| format!("`{}`", kin.link_names[l]))
            .collect();
        let extra = roots[1];
        out.emit(
            &RULE,
            Subject::Link(kin.link_names[extra].clone()),
            Some(robot.links[extra].span),
            format!(
                "{} links have no parent joint: {}",
                roots.len(),
                names.join(", ")
            ),
            Some(format!(
                "attach them below `{}` with joints",
                kin.link_names[roots[0]]
            )),
        );
    }
}

fn has_declared_parent(robot: &Robot, link: &str) -> bool {
    robot
        .joints
        .iter()
        .any(|j| j.child.as_deref() == Some(link))
}
