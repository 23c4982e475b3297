//! One asset's result as stored in JSONL: the `articheck.report/1` asset object
//! plus `hash` (content hash) and `config` (settings fingerprint).
//!
//! [`Record`] keeps the raw JSON (so merge writes back exactly what was read)
//! next to the few fields the summary, JUnit and SARIF renderers need.

use crate::report::AssetReport;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::sync::{Arc, OnceLock};

#[derive(Clone, Debug, Deserialize, PartialEq)]
pub struct Loc {
    pub file: String,
    pub line: usize,
    pub column: usize,
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
pub struct Diag {
    pub code: String,
    pub name: String,
    pub severity: String,
    pub message: String,
    #[serde(default)]
    pub location: Option<Loc>,
    #[serde(default)]
    pub hint: Option<String>,
}

#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
pub struct TimingView {
    #[serde(default)]
    pub total: f64,
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
pub struct View {
    pub asset: String,
    #[serde(default)]
    pub robot: Option<String>,
    pub status: String,
    #[serde(default)]
    pub diagnostics: Vec<Diag>,
    #[serde(default)]
    pub timing_ms: TimingView,
    #[serde(default)]
    pub hash: Option<String>,
    #[serde(default)]
    pub config: Option<String>,
}

/// One asset's result. A checked asset's JSON tree is built the first time it is
/// asked for (JSON and JSONL output): the text report needs only the [`View`], and
/// on a 100,000-link chain the tree took a sixth of `check --no-sweep`.
#[derive(Clone, Debug)]
pub struct Record {
    pub view: View,
    json: OnceLock<Value>,
    /// The JSONL line, written from the report or from `json`.
    line: OnceLock<String>,
    /// What the JSON is made from, until it is.
    report: Option<Arc<Checked>>,
}

#[derive(Debug)]
struct Checked {
    report: AssetReport,
    hash: Option<String>,
    config: String,
}

/// A report as a record holds it: the asset object plus `hash` and `config`.
#[derive(Serialize)]
struct WithKeys<'a> {
    #[serde(flatten)]
    report: &'a AssetReport,
    hash: Option<&'a str>,
    config: &'a str,
}

/// The fields of a report that [`View`] reads, serialised as in the whole report.
#[derive(Serialize)]
struct ViewFields<'a> {
    #[serde(serialize_with = "crate::fsutil::serialize_lossy")]
    asset: &'a std::path::Path,
    robot: &'a Option<String>,
    status: crate::report::Status,
    diagnostics: &'a [crate::diagnostic::Diagnostic],
    timing_ms: &'a crate::report::Timing,
    hash: Option<&'a str>,
    config: &'a str,
}

impl PartialEq for Record {
    fn eq(&self, other: &Record) -> bool {
        self.view == other.view && self.json() == other.json()
    }
}

impl Record {
    pub fn from_report(report: AssetReport, hash: Option<&str>, config: &str) -> Record {
        let fields = ViewFields {
            asset: &report.asset,
            robot: &report.robot,
            status: report.status,
            diagnostics: &report.diagnostics,
            timing_ms: &report.timing_ms,
            hash,
            config,
        };
        let view = serde_json::to_value(&fields)
            .ok()
            .and_then(|v| View::deserialize(&v).ok())
            .expect("a report reads back as a record");
        Record {
            view,
            json: OnceLock::new(),
            line: OnceLock::new(),
            report: Some(Arc::new(Checked {
                report,
                hash: hash.map(str::to_string),
                config: config.to_string(),
            })),
        }
    }

    pub fn from_json(json: Value) -> Result<Record, String> {
        let view = View::deserialize(&json).map_err(|e| e.to_string())?;
        Ok(Record {
            view,
            json: OnceLock::from(json),
            line: OnceLock::new(),
            report: None,
        })
    }

    /// The report this record was made from (checked assets, not read-back ones).
    pub fn report(&self) -> Option<&AssetReport> {
        self.report.as_deref().map(|c| &c.report)
    }

    /// The `articheck.report/1` asset object, with `hash` and `config`.
    pub fn json(&self) -> &Value {
        self.json.get_or_init(|| {
            let checked = self
                .report
                .as_ref()
                .expect("a record holds its JSON or the report it is made from");
            let mut json = serde_json::to_value(&checked.report).expect("reports serialise");
            if let Value::Object(m) = &mut json {
                m.insert(
                    "hash".into(),
                    checked.hash.as_deref().map_or(Value::Null, |h| h.into()),
                );
                m.insert("config".into(), checked.config.as_str().into());
            }
            json
        })
    }

    /// One JSONL line (no newline): keys sorted, as `json` prints.
    pub fn line(&self) -> String {
        self.compact().to_string()
    }

    /// The asset object, pretty-printed as serde_json prints `json`, with
    /// `margin` before every line.
    pub fn pretty(&self, margin: &str) -> String {
        super::sorted_json::pretty_with_margin(self.compact(), margin)
    }

    fn compact(&self) -> &str {
        self.line
            .get_or_init(|| match (self.json.get(), &self.report) {
                (None, Some(checked)) => super::sorted_json::to_string(&WithKeys {
                    report: &checked.report,
                    hash: checked.hash.as_deref(),
                    config: &checked.config,
                })
                .expect("reports serialise"),
                _ => serde_json::to_string(self.json()).expect("values serialise"),
            })
    }

    pub fn is(&self, status: &str) -> bool {
        self.view.status == status
    }
}
