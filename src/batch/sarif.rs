//! `--format sarif`: SARIF 2.1.0 for GitHub code scanning.
//!
//! `runs[0].tool.driver.rules` lists every rule of `articheck explain` (plus
//! `E000 cannot-check`), `id` = diagnostic code. Each diagnostic is a result
//! at its URDF file/line/column; paths under the working directory are made
//! relative to it (GitHub resolves them against the repository root).

use super::record::{Diag, Record};
use super::summary::Summary;
use serde_json::{Value, json};

pub const SCHEMA_URI: &str = "https://json.schemastore.org/sarif-2.1.0.json";

fn rule_ids() -> Vec<&'static str> {
    let mut v: Vec<&str> = crate::rules::all_rules().iter().map(|r| r.code).collect();
    v.push("E000");
    v
}

fn level(severity: &str) -> &'static str {
    match severity {
        "error" => "error",
        "warning" => "warning",
        _ => "note",
    }
}

fn rules() -> Vec<Value> {
    let mut v: Vec<Value> = crate::rules::all_rules()
        .iter()
        .map(|r| {
            json!({
                "id": r.code,
                "name": r.name,
                "shortDescription": {"text": r.summary},
                "fullDescription": {"text": r.why},
                "help": {
                    "text": format!("{}\n\nExample:\n{}", r.fix, r.example),
                    "markdown": format!("{}\n\nExample:\n\n```xml\n{}\n```", r.fix, r.example),
                },
                "defaultConfiguration": {"level": level(r.severity.name())},
            })
        })
        .collect();
    v.push(json!({
        "id": "E000",
        "name": "cannot-check",
        "shortDescription": {"text": "the asset could not be checked"},
        "fullDescription": {"text": "The URDF could not be read, or checking it panicked or timed out."},
        "help": {"text": "Read the message: fix the file or report the crash."},
        "defaultConfiguration": {"level": "error"},
    }));
    v
}

/// A relative URI for `path`: relative to the working directory when inside it.
pub fn uri(path: &str) -> String {
    let p = std::path::Path::new(path);
    let rel = std::env::current_dir()
        .ok()
        .and_then(|cwd| p.strip_prefix(&cwd).ok().map(|r| r.to_path_buf()))
        .unwrap_or_else(|| p.to_path_buf());
    let (prefix, s) = if rel.is_absolute() {
        ("file://", rel.to_string_lossy().replace('\\', "/"))
    } else {
        ("", super::shard::key(&rel, None))
    };
    let mut o = prefix.to_string();
    for b in s.bytes() {
        match b {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'-' | b'.' | b'_' | b'~' | b'/' => {
                o.push(b as char)
            }
            _ => o.push_str(&format!("%{b:02X}")),
        }
    }
    o
}

pub fn begin() -> String {
    let tool = json!({"driver": {
        "name": "articheck",
        "version": env!("CARGO_PKG_VERSION"),
        "informationUri": "https://crates.io/crates/articheck",
        "rules": rules(),
    }});
    // Written by hand to open the results array for streaming.
    format!(
        "{{\"$schema\":{},\"version\":\"2.1.0\",\"runs\":[{{\"tool\":{},\"results\":[\n",
        serde_json::to_string(SCHEMA_URI).expect("serialisable"),
        serde_json::to_string(&tool).expect("serialisable")
    )
}

pub fn end(_summary: &Summary) -> String {
    "\n]}]}\n".to_string()
}

fn result(asset: &str, d: &Diag, ids: &[&str]) -> Value {
    let mut text = d.message.clone();
    if let Some(h) = &d.hint {
        text.push_str(&format!(" (hint: {h})"));
    }
    let mut physical = json!({
        "artifactLocation": {"uri": uri(d.location.as_ref().map_or(asset, |l| l.file.as_str()))},
    });
    if let Some(l) = &d.location {
        physical["region"] = json!({"startLine": l.line.max(1), "startColumn": l.column.max(1)});
    }
    let mut r = json!({
        "ruleId": d.code,
        "level": level(&d.severity),
        "message": {"text": text},
        "locations": [{"physicalLocation": physical}],
    });
    if let Some(i) = ids.iter().position(|c| *c == d.code) {
        r["ruleIndex"] = json!(i);
    }
    r
}

/// The results of one asset, comma-separated (empty when it has none).
pub fn asset(r: &Record) -> String {
    let ids = rule_ids();
    r.view
        .diagnostics
        .iter()
        .map(|d| serde_json::to_string(&result(&r.view.asset, d, &ids)).expect("serialisable"))
        .collect::<Vec<_>>()
        .join(",\n")
}
