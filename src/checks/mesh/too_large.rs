use crate::checks::prelude::*;
use crate::model::StoppedAt;

pub static RULE: Rule = Rule {
    code: "M012",
    name: "too-large",
    severity: Severity::Error,
    summary: "The asset has more links or triangles than `--max-links` / `--max-triangles` allow; its geometry was not checked.",
    why: "A gate that takes untrusted uploads needs a bound on what one asset may cost in time and memory. Over the limit, articheck stops before reading (more) meshes and skips the sweep, rather than spending minutes or gigabytes on one file.",
    example: "a 60 M triangle scan exported as one collision mesh (default --max-triangles 20000000)",
    fix: "Decimate the meshes (collision meshes rarely need more than 10^4–10^5 triangles a link), or raise the limit: `--max-triangles N`, `--max-links N`.",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    let Some(over) = &asset.over_limit else {
        return;
    };
    let counted = match &over.stopped_at {
        Some(at) => format!(
            "over {} {} (reading stopped at {})",
            over.max,
            over.what,
            stopped_at(asset, at)
        ),
        None => format!("{} {}", over.count, over.what),
    };
    let (subject, span) = match &over.stopped_at {
        Some(at) => (link_subject(asset, at.link), Some(at.span)),
        None => (Subject::Robot, None),
    };
    out.emit(
        &RULE,
        subject,
        span,
        format!(
            "{counted}, more than the {} that {} allows: meshes and the sweep were skipped",
            over.max, over.flag
        ),
        Some(format!(
            "raise the limit with `{} N` if this size is expected",
            over.flag
        )),
    );
}

/// "collision mesh `big.stl` of link `base`", or "a visual primitive of link `l7`".
fn stopped_at(asset: &Asset, at: &StoppedAt) -> String {
    let link = link_name(asset, at.link);
    let role = role_name(at.role);
    match &at.filename {
        Some(f) => format!("{role} mesh `{f}` of link `{link}`"),
        None => format!("a {role} primitive of link `{link}`"),
    }
}
