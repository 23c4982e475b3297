use super::{finite_tensors, severity_on};
use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "I004",
    name: "inertia-triangle-inequality",
    severity: Severity::Error,
    summary: "The principal moments violate the triangle inequality (A + B < C); an error on the child of a moving joint, a warning on a link welded by a fixed joint.",
    why: "Every real mass distribution satisfies A + B ≥ C; a tensor that does not is physically impossible. MuJoCo refuses it ('inertia must satisfy A + B >= C'), Drake warns and substitutes.",
    example: "<inertia ixx=\"1\" iyy=\"1\" izz=\"3\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/>",
    fix: "Recompute the tensor from the link's geometry; a typo in one diagonal entry is common.",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    for (li, link, inertial, e) in finite_tensors(asset) {
        if e[0] <= 0.0 {
            continue; // I003 explains it
        }
        // Relative slack: exporters round, and thin plates sit exactly on A + B = C.
        if e[0] + e[1] < e[2] * (1.0 - 1e-6) {
            let severity = severity_on(asset, li, RULE.severity);
            out.emit_with_severity(&RULE, severity, Subject::Link(link.name.clone()), Some(inertial.span), format!("inertia of link `{}` violates A + B ≥ C: principal moments {:.4e} + {:.4e} < {:.4e}", link.name, e[0], e[1], e[2]), None);
        }
    }
}
