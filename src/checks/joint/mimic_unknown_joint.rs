use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "J008",
    name: "mimic-unknown-joint",
    severity: Severity::Error,
    summary: "A <mimic> names a joint that does not exist (or itself).",
    why: "The follower has no leader: simulators either crash (several do on mimic) or leave the joint free, so a gripper finger flops instead of following its partner.",
    example: "<mimic joint=\"finger_joint_typo\" multiplier=\"1\"/>",
    fix: "Name an existing joint in <mimic joint=\"...\">.",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    let Some(robot) = &asset.robot else { return };
    for j in &robot.joints {
        let Some(m) = &j.mimic else { continue };
        if m.joint == j.name {
            out.emit(
                &RULE,
                Subject::Joint(j.name.clone()),
                Some(m.span),
                format!("joint `{}` mimics itself", j.name),
                None,
            );
        } else if !robot.joints.iter().any(|o| o.name == m.joint) {
            let hint = closest(&m.joint, robot.joints.iter().map(|o| o.name.as_str()))
                .map(|c| format!("did you mean `{c}`?"));
            out.emit(
                &RULE,
                Subject::Joint(j.name.clone()),
                Some(m.span),
                format!(
                    "joint `{}` mimics `{}`, which is not defined",
                    j.name, m.joint
                ),
                hint,
            );
        }
    }
}
