//! One asset's result as stored in JSONL: the `articheck.report/1` asset object
//! plus `hash` (content hash) and `config` (settings fingerprint).
//!
//! [`Record`] keeps the raw JSON (so merge writes back exactly what was read)
//! next to the few fields the summary, JUnit and SARIF renderers need.

use crate::report::AssetReport;
use serde::Deserialize;
use serde_json::Value;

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

#[derive(Clone, Debug, PartialEq)]
pub struct Record {
    pub view: View,
    pub json: Value,
}

impl Record {
    pub fn from_report(report: &AssetReport, hash: Option<&str>, config: &str) -> Record {
        let mut json = serde_json::to_value(report).expect("reports serialise");
        if let Value::Object(m) = &mut json {
            m.insert("hash".into(), hash.map_or(Value::Null, |h| h.into()));
            m.insert("config".into(), config.into());
        }
        Record::from_json(json).expect("a report reads back as a record")
    }

    pub fn from_json(json: Value) -> Result<Record, String> {
        let view = View::deserialize(&json).map_err(|e| e.to_string())?;
        Ok(Record { view, json })
    }

    /// One JSONL line (no newline).
    pub fn line(&self) -> String {
        serde_json::to_string(&self.json).expect("values serialise")
    }

    pub fn is(&self, status: &str) -> bool {
        self.view.status == status
    }
}
