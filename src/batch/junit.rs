//! `--format junit`: JUnit XML as GitLab and Jenkins read it.
//!
//! One `<testsuite>` per asset (named by its path), one `<testcase>` per rule
//! of `articheck explain`. A rule that found something at error severity (or at
//! warning severity when `--deny warnings` failed the asset) carries a
//! `<failure>` with the diagnostic text; lesser findings go to the testcase's
//! `<system-out>`. Sweep rules are `<skipped/>` when the sweep did not run. An
//! asset that could not be checked (unreadable, panic, timeout) is one
//! testcase `check` with an `<error>`.

use super::record::{Diag, Record};
use super::summary::Summary;
use std::fmt::Write;

pub fn begin() -> String {
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"articheck\">\n".to_string()
}

pub fn end(_summary: &Summary) -> String {
    "</testsuites>\n".to_string()
}

pub fn escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            '\n' => o.push_str("&#10;"),
            '\t' => o.push_str("&#9;"),
            c if (c as u32) < 0x20 && c != '\r' => o.push('\u{FFFD}'),
            c => o.push(c),
        }
    }
    o
}

/// Element text: like [`escape`] but keeps newlines readable.
fn text(s: &str) -> String {
    escape(s).replace("&#10;", "\n")
}

fn describe(d: &Diag) -> String {
    let mut s = format!("{}[{}] {}: {}", d.severity, d.code, d.name, d.message);
    if let Some(l) = &d.location {
        let _ = write!(s, "\n  --> {}:{}:{}", l.file, l.line, l.column);
    }
    if let Some(h) = &d.hint {
        let _ = write!(s, "\n  hint: {h}");
    }
    s
}

pub fn asset(r: &Record) -> String {
    let v = &r.view;
    let name = escape(&v.asset);
    let secs = v.timing_ms.total / 1000.0;
    let mut s = String::new();
    let props = |s: &mut String| {
        if v.robot.is_none() && v.hash.is_none() {
            return;
        }
        let _ = writeln!(s, "    <properties>");
        if let Some(robot) = &v.robot {
            let _ = writeln!(
                s,
                "      <property name=\"robot\" value=\"{}\"/>",
                escape(robot)
            );
        }
        if let Some(h) = &v.hash {
            let _ = writeln!(s, "      <property name=\"hash\" value=\"{h}\"/>");
        }
        let _ = writeln!(s, "    </properties>");
    };
    if v.status == "error" {
        let reason = v
            .diagnostics
            .iter()
            .map(describe)
            .collect::<Vec<_>>()
            .join("\n");
        let _ = writeln!(
            s,
            "  <testsuite name=\"{name}\" tests=\"1\" failures=\"0\" errors=\"1\" skipped=\"0\" time=\"{secs:.3}\">"
        );
        props(&mut s);
        let first = v.diagnostics.first();
        let _ = writeln!(
            s,
            "    <testcase name=\"check\" classname=\"{name}\" time=\"{secs:.3}\">\n      <error message=\"{}\" type=\"{}\">{}</error>\n    </testcase>",
            escape(first.map_or("cannot check", |d| d.message.as_str())),
            escape(first.map_or("E000", |d| d.code.as_str())),
            text(&reason)
        );
        s.push_str("  </testsuite>\n");
        return s;
    }
    // A checked asset answers from its report, without building its JSON.
    let swept = match r.report() {
        Some(report) => report.sweep.is_some(),
        None => r.json().get("sweeps").is_some(),
    };
    let sweep_codes: Vec<&str> = crate::sweep::rules::ALL.iter().map(|r| r.code).collect();
    let has_errors = v.diagnostics.iter().any(|d| d.severity == "error");
    let fails = |d: &Diag| {
        d.severity == "error" || (d.severity == "warning" && v.status == "fail" && !has_errors)
    };
    let mut rules: Vec<(String, String)> = crate::rules::all_rules()
        .iter()
        .map(|r| (r.code.to_string(), r.name.to_string()))
        .collect();
    for d in &v.diagnostics {
        if !rules.iter().any(|(c, _)| *c == d.code) {
            rules.push((d.code.clone(), d.name.clone()));
        }
    }
    let mut cases = String::new();
    let (mut failures, mut skipped) = (0, 0);
    for (code, rname) in &rules {
        let found: Vec<&Diag> = v.diagnostics.iter().filter(|d| d.code == *code).collect();
        let _ = write!(
            cases,
            "    <testcase name=\"{code} {rname}\" classname=\"{name}\" time=\"0\""
        );
        let failing: Vec<&Diag> = found.iter().copied().filter(|d| fails(d)).collect();
        let other: Vec<&Diag> = found.iter().copied().filter(|d| !fails(d)).collect();
        if found.is_empty() && !swept && sweep_codes.contains(&code.as_str()) {
            skipped += 1;
            cases.push_str(">\n      <skipped message=\"sweep not run\"/>\n    </testcase>\n");
        } else if found.is_empty() {
            cases.push_str("/>\n");
        } else {
            cases.push_str(">\n");
            if !failing.is_empty() {
                failures += 1;
                let body: Vec<String> = failing.iter().map(|d| describe(d)).collect();
                let _ = writeln!(
                    cases,
                    "      <failure message=\"{}\" type=\"{code}\">{}</failure>",
                    escape(&failing[0].message),
                    text(&body.join("\n"))
                );
            }
            if !other.is_empty() {
                let body: Vec<String> = other.iter().map(|d| describe(d)).collect();
                let _ = writeln!(
                    cases,
                    "      <system-out>{}</system-out>",
                    text(&body.join("\n"))
                );
            }
            cases.push_str("    </testcase>\n");
        }
    }
    let _ = writeln!(
        s,
        "  <testsuite name=\"{name}\" tests=\"{}\" failures=\"{failures}\" errors=\"0\" skipped=\"{skipped}\" time=\"{secs:.3}\">",
        rules.len()
    );
    props(&mut s);
    s.push_str(&cases);
    s.push_str("  </testsuite>\n");
    s
}
