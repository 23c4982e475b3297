use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "I005",
    name: "mass-as-attribute",
    severity: Severity::Warning,
    summary: "The mass is written as an attribute, <inertial mass=\"...\"/>, instead of a <mass value> child.",
    why: "That is not URDF (Infinigen's exporter writes it). urdfdom and urdf-rs ignore or refuse it, so the link becomes massless in them. articheck reads the value anyway.",
    example: "<inertial mass=\"1.25\"/>",
    fix: "Write <inertial><mass value=\"1.25\"/><inertia .../></inertial>.",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    for i in &asset.issues {
        if i.kind == IssueKind::MassAsAttribute {
            out.emit(
                &RULE,
                i.subject.clone(),
                Some(i.span),
                format!(
                    "{}: the mass is an attribute of <inertial>, which URDF readers ignore",
                    i.subject
                ),
                Some("use a <mass value=\"...\"/> child element".to_string()),
            );
        }
    }
}
