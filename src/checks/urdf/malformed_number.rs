use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "U005",
    name: "malformed-number",
    severity: Severity::Error,
    summary: "A numeric attribute cannot be read, or has the wrong number of values.",
    why: "Parsers disagree on what to do (some fail, some read 0), so the asset behaves differently in every tool. articheck uses the URDF default for the attribute and says so.",
    example: "<origin xyz=\"0.1 0.2\"/>   <!-- three values expected -->",
    fix: "Write the expected count of decimal numbers separated by spaces.",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    for i in &asset.issues {
        if let IssueKind::BadNumber {
            element,
            attribute,
            value,
            expected,
        } = &i.kind
        {
            let what = if *expected == 1 {
                "a number".to_string()
            } else {
                format!("{expected} numbers")
            };
            out.emit(
                &RULE,
                i.subject.clone(),
                Some(i.span),
                format!("<{element} {attribute}=\"{value}\"> should be {what}; using the URDF default instead"),
                None,
            );
        }
    }
}
