use super::strict_parser_rejects::MAX_ELEMENTS;
use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "U009",
    name: "strict-parser-skipped",
    severity: Severity::Info,
    summary: "The file has too many links and joints for articheck to try it in a strict URDF reader (U008 was not checked).",
    why: "U008 runs urdf-rs on the file, which takes about 0.14 ms per link or joint; on scene-scale trees that would dominate the whole check. Rather than a silent gap, this says the strict-reader question is open.",
    example: "a generated warehouse exported as one robot with 20,000 links",
    fix: "Nothing to fix in the asset. To know whether strict readers accept it, load it once with urdf-rs (`urdf_rs::read_file`) or your simulator's importer.",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    let Some(robot) = &asset.robot else { return };
    let elements = robot.links.len() + robot.joints.len();
    if elements > MAX_ELEMENTS {
        out.emit(
            &RULE,
            Subject::Robot,
            None,
            format!(
                "not tried in urdf-rs: {elements} links and joints, more than the {MAX_ELEMENTS} this check reads"
            ),
            None,
        );
    }
}
