use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "U002",
    name: "not-text",
    severity: Severity::Error,
    summary: "The .urdf file is binary or not UTF-8 text.",
    why: "URDF is UTF-8 XML. A binary file under a .urdf name is usually a mesh or archive saved with the wrong name, and non-UTF-8 bytes make parsers fail or silently mangle names.",
    example: "(a file whose bytes contain NUL or invalid UTF-8 sequences)",
    fix: "Re-export the URDF as UTF-8 text, or rename the file if it is not a URDF.",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    for i in &asset.issues {
        if let IssueKind::NotText(reason) = &i.kind {
            out.emit(
                &RULE,
                Subject::File(asset.path.clone()),
                None,
                format!("cannot read as text: {reason}"),
                None,
            );
        }
    }
}
