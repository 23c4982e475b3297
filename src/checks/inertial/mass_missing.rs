use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "I001",
    name: "mass-missing",
    severity: Severity::Warning,
    summary: "A moving link has no <inertial> (or no mass).",
    why: "Simulators substitute something: PyBullet mass 1 kg with unit inertia, Isaac identity inertia, MuJoCo refuses a massless moving body. Dynamics then have nothing to do with the object. Every PartNet-Mobility URDF omits inertials.",
    example: "<link name=\"door\"><visual>...</visual></link>   <!-- moves, but no <inertial> -->",
    fix: "Add <inertial> with <mass> and <inertia>, e.g. computed from the collision mesh with a material density.",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    let Some(robot) = &asset.robot else { return };
    for (li, link) in robot.links.iter().enumerate() {
        if is_moving_link(asset, li) && link.inertial.as_ref().is_none_or(|i| i.mass.is_none()) {
            out.emit(
                &RULE,
                Subject::Link(link.name.clone()),
                Some(link.span),
                format!("moving link `{}` has no mass", link.name),
                Some("simulators will substitute a default mass and inertia".to_string()),
            );
        }
    }
}
