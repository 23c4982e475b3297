use super::{principal_moments, tensor};
use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "I003",
    name: "inertia-not-positive-definite",
    severity: Severity::Error,
    summary: "A link's inertia tensor is not positive definite (a principal moment is zero or negative); an error on the child of a moving joint, a warning on a link welded by a fixed joint (lumped into its parent).",
    why: "No physical body has it. MuJoCo refuses ('inertia must have positive eigenvalues'), PyBullet silently zeroes negative entries, and integrators blow up. Zero-inertia placeholder links (feet, sensors) are the usual cause.",
    example: "<inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/>",
    fix: "Use the tensor of the link's real shape; for a tiny helper link, merge it into its parent with a fixed joint or give it a small but valid tensor.",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    let Some(robot) = &asset.robot else { return };
    for (li, link) in robot.links.iter().enumerate() {
        let Some((inertial, values)) = link
            .inertial
            .as_ref()
            .and_then(|i| i.inertia.map(|v| (i, v)))
        else {
            continue;
        };
        if !values.iter().all(|v| v.is_finite()) {
            continue; // U007
        }
        let e = principal_moments(&tensor(&values));
        let scale = e[2].abs().max(f64::MIN_POSITIVE);
        if e[0] <= scale * 1e-12 {
            let severity = if is_jointed_link(asset, li) {
                RULE.severity
            } else {
                Severity::Warning
            };
            out.emit_with_severity(&RULE, severity, Subject::Link(link.name.clone()), Some(inertial.span), format!("inertia of link `{}` is not positive definite: principal moments {:.3e}, {:.3e}, {:.3e}", link.name, e[0], e[1], e[2]), None);
        }
    }
}
