use super::{finite_tensors, severity_on};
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
    for (li, link, inertial, e) in finite_tensors(asset) {
        let scale = e[2].abs().max(f64::MIN_POSITIVE);
        if e[0] <= scale * 1e-12 {
            let severity = severity_on(asset, li, RULE.severity);
            out.emit_with_severity(&RULE, severity, Subject::Link(link.name.clone()), Some(inertial.span), format!("inertia of link `{}` is not positive definite: principal moments {:.3e}, {:.3e}, {:.3e}", link.name, e[0], e[1], e[2]), None);
        }
    }
}
