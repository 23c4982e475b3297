//! `articheck merge`: shard outputs (JSONL) into one report.
//!
//! Records are deduplicated by asset path (a later file's record replaces an
//! earlier one's) and ordered by path, component by component, the order a
//! directory walk lists them in, so the merge of the shards of
//! `articheck check DIR` lists the assets as the unsharded run does.

use super::output::{Format, Ordered};
use super::record::Record;
use super::summary::Summary;
use std::collections::HashMap;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The merged records, in order; also how many unreadable lines were skipped.
pub fn merge(inputs: &[PathBuf]) -> Result<(Vec<Record>, usize), String> {
    let mut by_asset: HashMap<String, Record> = HashMap::new();
    let mut bad = 0;
    for p in inputs {
        let (records, b) = super::jsonl::read(p).map_err(|e| format!("{}: {e}", p.display()))?;
        bad += b;
        for r in records {
            by_asset.insert(r.view.asset.clone(), r);
        }
    }
    let mut v: Vec<Record> = by_asset.into_values().collect();
    v.sort_by(|a, b| Path::new(&a.view.asset).cmp(Path::new(&b.view.asset)));
    Ok((v, bad))
}

/// Renders merged records in `format`; returns the summary.
pub fn render<W: Write>(records: &[Record], format: Format, out: W) -> std::io::Result<Summary> {
    let mut summary = Summary::default();
    let mut w = Ordered::new(out, format)?;
    for (i, r) in records.iter().enumerate() {
        summary.add(r, false);
        w.push(i, format.asset(r, None, Default::default()))?;
    }
    w.finish(&summary)?;
    Ok(summary)
}
