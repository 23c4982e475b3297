use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "U008",
    name: "strict-parser-rejects",
    severity: Severity::Info,
    summary: "Strict URDF readers (urdf-rs, and so rapier3d-urdf and bevy_urdf) refuse this file.",
    why: "articheck reads leniently so it can report everything at once, but your downstream tools may not: urdf-rs requires `velocity` on every <limit> and <mass>/<inertia> children in every <inertial>. Knowing this before the simulation run saves a failed job.",
    example: "<limit lower=\"0\" upper=\"1\"/>   <!-- urdf-rs: missing field `velocity` -->",
    fix: "Fix the warnings articheck reports for the same elements (J005, I005, ...); the file then also loads in strict readers.",
};

/// urdf-rs (through serde-xml-rs) reads about 7,000 links and joints a second here:
/// 5.7 of the static checks' 6.0 s on a 20,000-link chain. Past this many it is not
/// run (U009 says so), which keeps the static checks near-linear and fast.
pub const MAX_ELEMENTS: usize = 5_000;

pub fn run(asset: &Asset, out: &mut Sink) {
    let Some(robot) = &asset.robot else {
        return; // the XML/text checks already explain why nothing can read it
    };
    if robot.links.len() + robot.joints.len() > MAX_ELEMENTS {
        return; // strict_parser_skipped reports it
    }
    let text = asset.source.text.clone();
    let verdict = crate::panic::quietly(move || {
        urdf_rs::read_from_string(&text)
            .map(|_| ())
            .map_err(|e| e.to_string())
    });
    let reason = match verdict {
        Ok(Ok(())) => return,
        Ok(Err(e)) => e,
        Err(_) => "urdf-rs panicked while reading it".to_string(),
    };
    out.emit(
        &RULE,
        Subject::Robot,
        None,
        format!(
            "urdf-rs refuses this file: {}",
            reason.lines().next().unwrap_or("")
        ),
        None,
    );
}
