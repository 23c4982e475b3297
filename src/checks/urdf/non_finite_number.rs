use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "U007",
    name: "non-finite-number",
    severity: Severity::Error,
    summary: "A numeric attribute is NaN or infinite.",
    why: "NaN and infinity propagate through forward kinematics and physics and turn every pose that depends on them into NaN; simulators then explode or silently drop the body.",
    example: "<axis xyz=\"nan 0 1\"/>",
    fix: "Replace the value with a finite number; if an exporter produced it, a division by zero upstream is the usual cause.",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    for i in &asset.issues {
        if let IssueKind::NonFinite {
            element,
            attribute,
            value,
        } = &i.kind
        {
            out.emit(
                &RULE,
                i.subject.clone(),
                Some(i.span),
                format!("<{element} {attribute}=\"{value}\"> is not finite"),
                None,
            );
        }
    }
}
