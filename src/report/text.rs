//! The human report: a link tree like check_urdf's, then rustc-style diagnostics.

use super::{AssetReport, Status};
use crate::diagnostic::{Diagnostic, Severity};
use crate::sweep::ContactClass;
use std::fmt::Write;

#[derive(Clone, Copy, Debug, Default)]
pub struct Style {
    pub color: bool,
    /// Source lines under each diagnostic.
    pub snippets: bool,
}

impl Style {
    fn paint(&self, code: &str, s: &str) -> String {
        if self.color {
            format!("\x1b[{code}m{s}\x1b[0m")
        } else {
            s.to_string()
        }
    }
}

fn severity_style(s: Severity) -> &'static str {
    match s {
        Severity::Error => "1;31",
        Severity::Warning => "1;33",
        Severity::Info => "1;36",
    }
}

/// `sources` gives the text of a line of a file, for snippets.
pub fn render(
    report: &AssetReport,
    style: Style,
    source_line: &dyn Fn(&std::path::Path, usize) -> Option<String>,
) -> String {
    let mut out = String::new();
    let status = match report.status {
        Status::Pass => style.paint("1;32", "PASS"),
        Status::Fail => style.paint("1;31", "FAIL"),
        Status::Error => style.paint("1;31", "ERROR"),
    };
    let _ = writeln!(out, "{} {}", status, report.asset.display());
    if !report.tree.is_empty() {
        let movable = report.joints.iter().filter(|j| j.kind != "fixed").count();
        let tris: usize = report
            .links
            .iter()
            .map(|l| l.collision_triangles.max(l.visual_triangles))
            .sum();
        let _ = writeln!(
            out,
            "  robot `{}`: {} links, {} joints ({} movable), {} triangles",
            report.robot.as_deref().unwrap_or(""),
            report.links.len(),
            report.joints.len(),
            movable,
            tris
        );
        let depths: Vec<usize> = report.tree.iter().map(|l| l.depth).collect();
        let shown = report.tree.len().min(TREE_LINES);
        for (line, guide) in report.tree[..shown].iter().zip(tree_guides(&depths, shown)) {
            match &line.joint {
                None => {
                    let _ = writeln!(out, "    {guide}{}", line.link);
                }
                Some((j, kind)) => {
                    let _ = writeln!(out, "    {guide}{} [{j}: {kind}]", line.link);
                }
            }
        }
        if report.tree.len() > shown {
            let _ = writeln!(
                out,
                "    … {} more links (`--format json` lists every link)",
                report.tree.len() - shown
            );
        }
    }
    if let Some(sweep) = &report.sweep {
        out.push_str(&sweep_table(sweep, style));
    }
    if let Some(d) = &report.dynamics {
        out.push_str(&super::dynamics::table(d));
    }
    for d in &report.diagnostics {
        out.push_str(&diagnostic(d, style, source_line));
    }
    let _ = writeln!(
        out,
        "  {} error(s), {} warning(s), {} info; {:.1} ms\n",
        report.count(Severity::Error),
        report.count(Severity::Warning),
        report.count(Severity::Info),
        report.timing_ms.total
    );
    out
}

/// Lines of the link tree printed; scene-scale trees are summarised after them.
const TREE_LINES: usize = 200;

/// Guide columns drawn; deeper lines show their depth instead of more columns, so
/// a 100,000-link chain does not print gigabytes of indentation.
const TREE_COLUMNS: usize = 24;

/// The branch drawing before each of the first `shown` lines of a tree listed
/// depth-first with its depths: `├─` for a link with a later sibling, `└─` for the
/// last one, and a `│` column under every ancestor that still has siblings to come.
fn tree_guides(depths: &[usize], shown: usize) -> Vec<String> {
    // Walking backwards, a line is the last of its siblings unless a line at its
    // depth came after it before anything shallower did.
    let mut last = vec![false; depths.len()];
    let mut seen: Vec<bool> = Vec::new();
    for (i, &d) in depths.iter().enumerate().rev() {
        seen.resize(d + 1, false);
        last[i] = !seen[d];
        seen[d] = true;
    }
    let mut open: Vec<bool> = Vec::new();
    depths[..shown]
        .iter()
        .zip(last)
        .map(|(&d, last)| {
            if d == 0 {
                return String::new();
            }
            open.resize(d + 1, false);
            crate::work::steps(d.min(TREE_COLUMNS));
            let mut guide: String = (1..d.min(TREE_COLUMNS))
                .map(|k| if open[k] { "│  " } else { "   " })
                .collect();
            if d > TREE_COLUMNS {
                let _ = write!(guide, "┄{d}┄ ");
            }
            guide.push_str(if last { "└─ " } else { "├─ " });
            open[d] = !last;
            guide
        })
        .collect()
}

pub fn diagnostic(
    d: &Diagnostic,
    style: Style,
    source_line: &dyn Fn(&std::path::Path, usize) -> Option<String>,
) -> String {
    let mut out = String::new();
    let head = format!("{}[{}]", d.severity.name(), d.code);
    let _ = writeln!(
        out,
        "{} {}: {}",
        style.paint(severity_style(d.severity), &head),
        d.name,
        d.message
    );
    if let Some(loc) = &d.location {
        let _ = writeln!(out, "  --> {loc}");
        if style.snippets
            && let Some(text) = source_line(&loc.file, loc.line)
        {
            let n = loc.line.to_string();
            let pad = " ".repeat(n.len());
            let shown: String = text.trim_end().chars().take(160).collect();
            let _ = writeln!(out, "  {pad} |\n  {n} | {shown}\n  {pad} |");
        }
    }
    if let Some(h) = &d.hint {
        let _ = writeln!(out, "  = hint: {h}");
    }
    out
}

/// One line per asset and the totals, for batches.
pub fn summary(reports: &[AssetReport]) -> String {
    let count = |s: Status| reports.iter().filter(|r| r.status == s).count();
    format!(
        "{} asset(s): {} pass, {} fail, {} error\n",
        reports.len(),
        count(Status::Pass),
        count(Status::Fail),
        count(Status::Error)
    )
}

fn status_text(s: crate::sweep::Status) -> &'static str {
    use crate::sweep::Status::*;
    match s {
        Ok => "ok",
        LimitPastContact => "limit-past-contact",
        FreePastLimit => "free-past-limit",
        BlockedAtReference => "blocked-at-reference",
        NotSwept => "not-swept",
    }
}

fn range(r: Option<[f64; 2]>) -> String {
    r.map(|[a, b]| format!("[{a:.4}, {b:.4}]"))
        .unwrap_or_else(|| "-".into())
}

/// One line per swept joint: declared range, free range, status each way.
pub fn sweep_table(sweep: &crate::sweep::SweepReport, style: Style) -> String {
    let mut out = String::new();
    let setup = &sweep.sweep_setup;
    let swept: Vec<bool> = sweep
        .sweeps
        .iter()
        .filter(|s| s.reason.is_none())
        .flat_map(|s| [s.certified.upper, s.certified.lower])
        .collect();
    let _ = writeln!(
        out,
        "  sweep: tolerance {:.3e}, {} rest contact(s), {}/{} directions certified, {:.1} ms (setup {:.1} ms)",
        setup.tolerance,
        sweep.rest_contacts.len(),
        swept.iter().filter(|c| **c).count(),
        swept.len(),
        setup.time_ms + sweep.sweeps.iter().map(|s| s.time_ms).sum::<f64>(),
        setup.time_ms
    );
    if sweep.sweeps.is_empty() {
        return out;
    }
    let _ = writeln!(
        out,
        "    {:<28} {:<10} {:<22} {:<22} {:<20} lower",
        "joint", "type", "declared", "free", "upper"
    );
    for s in &sweep.sweeps {
        let paint = |st: crate::sweep::Status| {
            let t = status_text(st);
            match st {
                crate::sweep::Status::LimitPastContact
                | crate::sweep::Status::BlockedAtReference => style.paint("31", t),
                _ => t.to_string(),
            }
        };
        let _ = writeln!(
            out,
            "    {:<28} {:<10} {:<22} {:<22} {:<20} {}",
            s.joint,
            s.kind,
            range(s.declared),
            range(s.free),
            paint(s.status.upper),
            paint(s.status.lower)
        );
        let class = |c: ContactClass| crate::label::label(c);
        match (&s.penetration, &s.contact_class) {
            (Some(p), Some(c)) => {
                let _ = writeln!(
                    out,
                    "    {:<28} depth up to limit: upper {:.3e} ({}), lower {:.3e} ({}); graze {:.3e}",
                    "",
                    p.upper.max_depth,
                    class(c.upper),
                    p.lower.max_depth,
                    class(c.lower),
                    s.graze.unwrap_or(0.0)
                );
            }
            // Without `--depth` only the class is known; worth a line when there is one.
            (None, Some(c)) if (c.upper, c.lower) != (ContactClass::None, ContactClass::None) => {
                let _ = writeln!(
                    out,
                    "    {:<28} contact before limit: upper {}, lower {}; graze {:.3e}",
                    "",
                    class(c.upper),
                    class(c.lower),
                    s.graze.unwrap_or(0.0)
                );
            }
            _ => {}
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::tree_guides;

    #[test]
    fn siblings_branch_and_the_last_one_closes() {
        // base ─ a ─ {b, c ─ d}, then e under base.
        let guides = tree_guides(&[0, 1, 2, 2, 3, 1], 6);
        assert_eq!(
            guides,
            ["", "├─ ", "│  ├─ ", "│  └─ ", "│     └─ ", "└─ "].map(String::from)
        );
        // Cousins are not siblings: a's only child and c's only child both close.
        assert_eq!(
            tree_guides(&[0, 1, 2, 1, 2], 5),
            ["", "├─ ", "│  └─ ", "└─ ", "   └─ "].map(String::from)
        );
    }

    #[test]
    fn deep_chains_show_their_depth_not_their_indentation() {
        let depths: Vec<usize> = (0..100_000).collect();
        let guides = tree_guides(&depths, 30);
        assert_eq!(guides.len(), 30);
        assert_eq!(guides[24], format!("{}└─ ", "   ".repeat(23)));
        assert_eq!(guides[29], format!("{}┄29┄ └─ ", "   ".repeat(23)));
    }
}
