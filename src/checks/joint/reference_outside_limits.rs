use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "J004",
    name: "reference-outside-limits",
    severity: Severity::Warning,
    summary: "Joint value 0 (the pose the meshes are modelled in) is outside the joint's limits.",
    why: "Tools start at q = 0: simulators snap the joint to the nearest limit on the first step (a visible jump), and the modelled pose is one the joint may never take. articheck uses 0 clamped into the limits as the reference pose.",
    example: "<limit lower=\"-0.108\" upper=\"-0.008\"/>   <!-- a bottle cap: q = 0 is outside -->",
    fix: "Usually intended for PartNet parts modelled in a mid pose; otherwise shift the joint origin so that 0 lies inside the range.",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    let Some(robot) = &asset.robot else { return };
    for j in robot
        .joints
        .iter()
        .filter(|j| j.kind.needs_limits() && j.mimic.is_none())
    {
        if let (Some((lo, hi)), Some(l)) = (j.declared_limits(), &j.limit)
            && lo <= hi
            && !(lo..=hi).contains(&0.0)
        {
            let clamp = 0.0f64.clamp(lo, hi);
            out.emit(&RULE, Subject::Joint(j.name.clone()), Some(l.span), format!("joint `{}`: q = 0 is outside its limits [{lo}, {hi}]; the reference pose uses {clamp}", j.name), None);
        }
    }
}
