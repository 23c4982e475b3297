use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "U006",
    name: "missing-required",
    severity: Severity::Error,
    summary: "A required element or attribute is missing (a name, a joint type, parent/child, geometry, a mesh filename, ...).",
    why: "Strict parsers reject the file; lenient ones invent defaults (an unnamed link, a joint with no child), so the asset means different things in different tools.",
    example: "<joint name=\"j\" type=\"fixed\"><parent link=\"a\"/></joint>   <!-- no <child> -->",
    fix: "Add the missing element or attribute named in the message.",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    for i in &asset.issues {
        let message = match &i.kind {
            IssueKind::MissingAttribute { element, attribute } => {
                format!("<{element}> has no `{attribute}` attribute")
            }
            IssueKind::MissingChild { element, child } => {
                format!("<{element}> has no <{child}> element")
            }
            IssueKind::EmptyGeometry => {
                "<geometry> holds none of box, cylinder, sphere, capsule or mesh".to_string()
            }
            _ => continue,
        };
        out.emit(&RULE, i.subject.clone(), Some(i.span), message, None);
    }
}
