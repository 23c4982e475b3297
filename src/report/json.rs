//! The machine-readable report (`--format json`), schema `articheck.report/1`.

use super::{AssetReport, SCHEMA, Status};
use serde::Serialize;

#[derive(Serialize)]
struct Document<'a> {
    schema: &'static str,
    tool: Tool,
    summary: Summary,
    assets: &'a [AssetReport],
}

#[derive(Serialize)]
struct Tool {
    name: &'static str,
    version: &'static str,
}

#[derive(Serialize)]
struct Summary {
    assets: usize,
    pass: usize,
    fail: usize,
    error: usize,
}

pub fn render(reports: &[AssetReport]) -> String {
    let count = |s: Status| reports.iter().filter(|r| r.status == s).count();
    let doc = Document {
        schema: SCHEMA,
        tool: Tool {
            name: "articheck",
            version: env!("CARGO_PKG_VERSION"),
        },
        summary: Summary {
            assets: reports.len(),
            pass: count(Status::Pass),
            fail: count(Status::Fail),
            error: count(Status::Error),
        },
        assets: reports,
    };
    serde_json::to_string_pretty(&doc).expect("report values are always serialisable") + "\n"
}
