use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "U001",
    name: "xml-syntax",
    severity: Severity::Error,
    summary: "The URDF is not well-formed XML (or declares a DTD, which is refused).",
    why: "Nothing else can be checked, and every simulator refuses the file. DTDs are refused because entity expansion can blow up memory (the 'billion laughs' attack) and URDF never needs them.",
    example: "<robot name=\"r\"><link name=\"a\"></robot>",
    fix: "Fix the XML at the reported line; if an exporter produced it, the file was probably truncated.",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    for i in &asset.issues {
        if let IssueKind::Xml(reason) = &i.kind {
            out.emit(
                &RULE,
                Subject::Robot,
                Some(i.span),
                format!("the file is not valid XML: {reason}"),
                None,
            );
        }
    }
}
