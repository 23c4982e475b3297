//! Comparing a directory of predictions against a directory of ground truths, like the
//! papers' tables: one row per asset, then per-category and overall means.
//!
//! URDFs are paired by their path relative to each directory. An asset's category is the
//! `model_cat` of a PartNet-Mobility `meta.json` next to the GT URDF when there is one, else
//! the first component of the relative path (`-` for files at the top level). Files present
//! on one side only are listed as unmatched; an asset that cannot be compared becomes a row
//! with an `error` and is left out of the means.

use crate::compare::protocol::{CompareOptions, compare_assets};
use crate::compare::report::summary_value;
use crate::model::{Asset, LoadOptions};
use serde::Serialize;
use serde_json::{Value, json};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Summary keys averaged in the tables.
pub const TABLE_KEYS: [&str; 7] = [
    "cd",
    "cd_squared_sum",
    "precision",
    "recall",
    "fscore",
    "axis_error_deg_mean",
    "pivot_error_mean",
];

#[derive(Clone, Debug, Serialize)]
pub struct Row {
    pub path: String,
    pub category: String,
    /// The single-asset `summary` object.
    pub summary: Option<Value>,
    pub error: Option<String>,
}

#[derive(Clone, Debug, Serialize)]
pub struct Batch {
    pub rows: Vec<Row>,
    /// Per category: asset count and the mean of each [`TABLE_KEYS`] entry over the assets
    /// that have it.
    pub categories: BTreeMap<String, Value>,
    /// Mean over all compared assets.
    pub overall: Value,
    /// Mean of the category means (each category weighs the same).
    pub category_mean: Value,
    pub unmatched_pred: Vec<String>,
    pub unmatched_gt: Vec<String>,
}

fn urdfs(dir: &Path) -> Result<BTreeMap<String, PathBuf>, String> {
    let files = crate::pipeline::collect_urdfs(&[dir.to_path_buf()])?;
    Ok(files
        .into_iter()
        .filter_map(|f| {
            let rel = f
                .strip_prefix(dir)
                .ok()?
                .to_string_lossy()
                .replace('\\', "/");
            Some((rel, f))
        })
        .collect())
}

fn category(rel: &str, gt: &Path) -> String {
    let meta = gt.parent().map(|d| d.join("meta.json"));
    if let Some(cat) = meta
        .and_then(|m| std::fs::read_to_string(m).ok())
        .and_then(|t| serde_json::from_str::<Value>(&t).ok())
        .and_then(|v| v.get("model_cat")?.as_str().map(str::to_string))
    {
        return cat;
    }
    match rel.split_once('/') {
        Some((first, _)) => first.to_string(),
        None => "-".into(),
    }
}

fn means<'a>(summaries: impl Iterator<Item = &'a Value> + Clone) -> Value {
    let mut out = serde_json::Map::new();
    out.insert("assets".into(), json!(summaries.clone().count()));
    for k in TABLE_KEYS {
        let v: Vec<f64> = summaries
            .clone()
            .filter_map(|s| s.get(k)?.as_f64())
            .collect();
        out.insert(
            k.into(),
            json!((!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)),
        );
    }
    Value::Object(out)
}

/// Compares every URDF pair of `pred_dir` and `gt_dir`. `Err` when a directory cannot be read
/// or the two share no URDF path.
pub fn compare_dirs(
    pred_dir: &Path,
    gt_dir: &Path,
    load: &LoadOptions,
    o: &CompareOptions,
) -> Result<Batch, String> {
    let pred = urdfs(pred_dir)?;
    let gt = urdfs(gt_dir)?;
    let unmatched_pred: Vec<String> = pred
        .keys()
        .filter(|k| !gt.contains_key(*k))
        .cloned()
        .collect();
    let unmatched_gt: Vec<String> = gt
        .keys()
        .filter(|k| !pred.contains_key(*k))
        .cloned()
        .collect();
    let mut rows = Vec::new();
    for (rel, g) in &gt {
        let Some(p) = pred.get(rel) else { continue };
        let cat = category(rel, g);
        let result = (|| -> Result<Value, String> {
            let pa = Asset::load(p, load).map_err(|e| e.to_string())?;
            let ga = Asset::load(g, load).map_err(|e| e.to_string())?;
            let c = compare_assets(&pa, &ga, o).map_err(|e| e.to_string())?;
            Ok(summary_value(&c))
        })();
        rows.push(match result {
            Ok(s) => Row {
                path: rel.clone(),
                category: cat,
                summary: Some(s),
                error: None,
            },
            Err(e) => Row {
                path: rel.clone(),
                category: cat,
                summary: None,
                error: Some(e),
            },
        });
    }
    if rows.is_empty() {
        return Err(format!(
            "no URDF path is present under both {} and {}",
            pred_dir.display(),
            gt_dir.display()
        ));
    }
    let mut cats: BTreeMap<String, Vec<&Value>> = BTreeMap::new();
    for r in &rows {
        if let Some(s) = &r.summary {
            cats.entry(r.category.clone()).or_default().push(s);
        }
    }
    let categories: BTreeMap<String, Value> = cats
        .iter()
        .map(|(k, v)| (k.clone(), means(v.iter().copied())))
        .collect();
    let overall = means(rows.iter().filter_map(|r| r.summary.as_ref()));
    let category_mean = means(categories.values());
    Ok(Batch {
        rows,
        categories,
        overall,
        category_mean,
        unmatched_pred,
        unmatched_gt,
    })
}

pub fn to_json(b: &Batch, o: &CompareOptions) -> Value {
    json!({
        "schema": "articheck.compare-batch/1",
        "options": o,
        "conventions": crate::compare::report::conventions(),
        "rows": b.rows,
        "categories": b.categories,
        "overall": b.overall,
        "category_mean": b.category_mean,
        "unmatched_pred": b.unmatched_pred,
        "unmatched_gt": b.unmatched_gt,
    })
}

fn cell(v: &Value, k: &str) -> String {
    match v.get(k).and_then(Value::as_f64) {
        Some(x) if k == "cd_squared_sum" => format!("{x:.3e}"),
        Some(x) => format!("{x:.4}"),
        None => "n/a".into(),
    }
}

fn line(s: &mut String, name: &str, v: &Value) {
    let _ = write!(s, "{name:<48}");
    for k in TABLE_KEYS {
        let _ = write!(s, " {:>10}", cell(v, k));
    }
    s.push('\n');
}

pub fn to_text(b: &Batch) -> String {
    let mut s = format!("{:<48}", "asset");
    for h in ["CD", "CD2sum", "P", "R", "F", "axis deg", "pivot"] {
        let _ = write!(s, " {h:>10}");
    }
    s.push('\n');
    for r in &b.rows {
        match (&r.summary, &r.error) {
            (Some(v), _) => line(&mut s, &r.path, v),
            (None, e) => {
                let _ = writeln!(s, "{:<48} error: {}", r.path, e.as_deref().unwrap_or("?"));
            }
        }
    }
    s.push_str("per category:\n");
    for (k, v) in &b.categories {
        line(
            &mut s,
            &format!(
                "  {k} ({})",
                v.get("assets").and_then(Value::as_u64).unwrap_or(0)
            ),
            v,
        );
    }
    line(&mut s, "overall (mean over assets)", &b.overall);
    line(&mut s, "mean over categories", &b.category_mean);
    for (side, list) in [("pred", &b.unmatched_pred), ("gt", &b.unmatched_gt)] {
        if !list.is_empty() {
            let _ = writeln!(s, "only in {side}: {}", list.join(", "));
        }
    }
    s
}
