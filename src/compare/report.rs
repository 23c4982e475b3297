//! Rendering a [`Comparison`]: JSON under the `articheck.compare/1` schema, and a compact text
//! table.
//!
//! JSON top level: `schema`, `pred`, `gt` (paths), `options`, `conventions` (what every number
//! means, below), `normalization`, `alignment`, `matching`, `states` (per state: joint values,
//! `whole` point metrics, `parts`), `joints`, `parts` (means over states per matched part),
//! `summary` (means over states of the whole-surface metrics, plus joint means), `physical`
//! (the states re-evaluated at physically matching poses when the conventions differ). Missing
//! values are `null`, never NaN.

use crate::compare::protocol::{Comparison, JointResult, MeanMetrics, StateResult};
use serde_json::{Value, json};
use std::fmt::Write as _;
use std::path::Path;

pub const SCHEMA: &str = "articheck.compare/1";

/// What each number means; emitted verbatim in every JSON report.
pub fn conventions() -> Value {
    json!({
        "frame": "all lengths are in the comparison frame set by `normalization.mode`: `gt` = both assets mapped by one similarity from the GT reference-state bbox (largest side = 1, box centre at the origin); `per-asset` = FreeArt3D (each asset and each state centred on its own surface centroid, largest side = 1); `none` = asset units. `*_asset` fields are in GT asset units (comparison length / GT scale).",
        "accuracy": "mean over predicted points of the unsquared distance to the nearest GT point (FreeArt3D dist1)",
        "completeness": "mean over GT points of the unsquared distance to the nearest predicted point (FreeArt3D dist2)",
        "accuracy_squared": "mean of squared pred->GT distances",
        "completeness_squared": "mean of squared GT->pred distances",
        "cd": "(accuracy + completeness) / 2, unsquared: Chamfer-L1 as in the FreeArt3D / Sketch2Arti lineage",
        "cd_squared_sum": "accuracy_squared + completeness_squared: pytorch3d chamfer_distance default (SINGAPO, NAP/ArtFormer)",
        "precision": "fraction of predicted points with distance < threshold to the GT points",
        "recall": "fraction of GT points with distance < threshold to the predicted points",
        "fscore": "2PR/(P+R), 0 when P+R = 0; threshold in the comparison frame (0.05 = 5% of the GT's largest side under `gt`)",
        "sampling": "N area-uniform points per surface and per state, a deterministic function of (triangle set, N, seed), the same seed on both sides: identical surfaces give exactly 0 / 1. Independent samplings of one surface triangulated differently show a noise floor of about 0.5*sqrt(area/N) per direction.",
        "nearest": "exact nearest neighbours (kd-tree, bit-identical to brute force)",
        "states": "K states from each asset's reference (0 clamped into limits) to its farther declared limit, evenly spaced, all matched joints together, each asset in its own convention (FreeArt3D protocol); continuous joints: reference + 2*pi*k/K; unmatched joints stay at reference",
        "summary": "plain means over states of the per-state whole-surface metrics",
        "parts": "CD/F on the surface each matched joint moves (its child subtree), with `options.part_points` points per side, per state and mean over states",
        "axis_error_rad": "angle between the axis lines, sign-invariant (min over +-axis), atan2 form, in [0, pi/2]",
        "axis_error_deg": "axis_error_rad in degrees",
        "pivot_error": "true distance between the two axis lines (parallel case: perpendicular component of the offset), comparison frame; null unless both joints are revolute/continuous",
        "pivot_error_asset": "pivot_error in GT asset units",
        "range_error": "declared limits compared as |dlower|, |dupper|, sum, max; prediction mirrored (flipped = true) when its axis is anti-parallel to the GT's; radians for rotational joints, comparison-frame units for prismatic; null for continuous or mixed rotational/prismatic pairs",
        "matching": "movable joints paired by the Hungarian method on the distance between the centroids of the surfaces they move, averaged over their travel",
        "correspondence": "per pair, the map from GT joint values to the predicted values showing the same physical pose, found from geometry: direction (+1/-1), zero_offset, the GT travel in the prediction's convention and whether it equals the prediction's travel",
        "physical": "when the protocol's states are not the same physical poses on both sides (different zero or direction conventions), the K GT states re-evaluated with the prediction posed at the physically corresponding values",
    })
}

fn joint_means(joints: &[JointResult]) -> (Option<f64>, Option<f64>, Option<f64>) {
    let mean = |v: Vec<f64>| (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64);
    (
        mean(joints.iter().filter_map(|j| j.axis_error_deg).collect()),
        mean(joints.iter().filter_map(|j| j.pivot_error).collect()),
        mean(joints.iter().filter_map(|j| j.pivot_error_asset).collect()),
    )
}

/// The `summary` object: the mean metrics plus joint means.
pub fn summary_value(c: &Comparison) -> Value {
    let mut v = serde_json::to_value(c.summary).unwrap_or(Value::Null);
    let (axis, pivot, pivot_asset) = joint_means(&c.joints);
    if let Some(o) = v.as_object_mut() {
        o.insert("axis_error_deg_mean".into(), json!(axis));
        o.insert("pivot_error_mean".into(), json!(pivot));
        o.insert("pivot_error_asset_mean".into(), json!(pivot_asset));
        o.insert("matched_joints".into(), json!(c.joints.len()));
        o.insert(
            "physical_cd".into(),
            json!(c.physical.summary.map(|m| m.cd)),
        );
        o.insert(
            "physical_fscore".into(),
            json!(c.physical.summary.map(|m| m.fscore)),
        );
    }
    v
}

pub fn to_json(c: &Comparison, pred: &Path, gt: &Path) -> Value {
    json!({
        "schema": SCHEMA,
        "pred": pred.display().to_string(),
        "gt": gt.display().to_string(),
        "options": c.options,
        "conventions": conventions(),
        "normalization": c.normalization,
        "alignment": c.alignment,
        "matching": c.matching,
        "states": c.states,
        "joints": c.joints,
        "parts": c.parts,
        "summary": summary_value(c),
        "physical": c.physical,
    })
}

fn opt(v: Option<f64>, prec: usize) -> String {
    match v {
        Some(x) => format!("{x:.prec$}"),
        None => "n/a".into(),
    }
}

fn values(v: &[(String, f64)]) -> String {
    if v.is_empty() {
        return "-".into();
    }
    v.iter()
        .map(|(n, x)| format!("{n}={x:.4}"))
        .collect::<Vec<_>>()
        .join(",")
}

fn state_rows(s: &mut String, states: &[StateResult], mean: Option<&MeanMetrics>) {
    let _ = writeln!(
        s,
        "  {:<5} {:>10} {:>11} {:>10} {:>10} {:>7} {:>7} {:>7}  pred / gt joint values",
        "state", "CD", "CD2sum", "acc", "comp", "P", "R", "F"
    );
    for st in states {
        let m = &st.whole;
        let _ = writeln!(
            s,
            "  {:<5} {:>10.6} {:>11.3e} {:>10.6} {:>10.6} {:>7.4} {:>7.4} {:>7.4}  {} / {}",
            st.index,
            m.cd,
            m.cd_squared_sum,
            m.accuracy,
            m.completeness,
            m.precision,
            m.recall,
            m.fscore,
            values(&st.pred_values),
            values(&st.gt_values)
        );
    }
    if let Some(m) = mean {
        let _ = writeln!(
            s,
            "  {:<5} {:>10.6} {:>11.3e} {:>10.6} {:>10.6} {:>7.4} {:>7.4} {:>7.4}",
            "mean",
            m.cd,
            m.cd_squared_sum,
            m.accuracy,
            m.completeness,
            m.precision,
            m.recall,
            m.fscore
        );
    }
}

pub fn to_text(c: &Comparison, pred: &Path, gt: &Path) -> String {
    let mut s = String::new();
    let o = &c.options;
    let _ = writeln!(
        s,
        "compare {} (pred) vs {} (gt)",
        pred.display(),
        gt.display()
    );
    let _ = writeln!(
        s,
        "  normalize {} (1 unit = {:.6} GT asset units), align {}, {} states, {} points, F@{}",
        serde_json::to_value(o.normalize)
            .unwrap_or_default()
            .as_str()
            .unwrap_or("?"),
        c.normalization.to_gt_asset_units,
        serde_json::to_value(o.align)
            .unwrap_or_default()
            .as_str()
            .unwrap_or("?"),
        o.states,
        o.points,
        o.threshold
    );
    if let (Some(deg), Some(t), Some(rms)) = (
        c.alignment.rotation_deg,
        c.alignment.translation,
        c.alignment.rms,
    ) {
        let _ = writeln!(
            s,
            "  rigid alignment: rotation {deg:.3} deg, translation [{:.5}, {:.5}, {:.5}], ICP rms {rms:.6}",
            t.x, t.y, t.z
        );
    }
    let m = &c.matching;
    let _ = writeln!(
        s,
        "  movable joints: pred {}, gt {}; matched {}; unmatched pred [{}], gt [{}]",
        m.pred_movable,
        m.gt_movable,
        m.pairs.len(),
        m.unmatched_pred.join(", "),
        m.unmatched_gt.join(", ")
    );
    s.push_str("whole surface (protocol states, each asset in its own convention):\n");
    state_rows(&mut s, &c.states, Some(&c.summary));
    if !c.joints.is_empty() {
        s.push_str("joints:\n");
        let _ = writeln!(
            s,
            "  {:<28} {:<22} {:>8} {:>10} {:>12} {:>10}  ranges pred / gt",
            "pred -> gt", "types", "axis deg", "pivot", "pivot asset", "range sum"
        );
        for j in &c.joints {
            let _ = writeln!(
                s,
                "  {:<28} {:<22} {:>8} {:>10} {:>12} {:>10}  {} / {}",
                format!("{} -> {}", j.pred, j.gt),
                format!(
                    "{:?}/{:?}{}",
                    j.pred_type,
                    j.gt_type,
                    if j.type_match { "" } else { " MISMATCH" }
                )
                .to_lowercase(),
                opt(j.axis_error_deg, 3),
                opt(j.pivot_error, 5),
                opt(j.pivot_error_asset, 5),
                opt(j.range_error.map(|r| r.sum), 4),
                range(j.pred_range),
                range(j.gt_range)
            );
            if let Some(k) = &j.correspondence {
                let travel = if k.same_physical_travel {
                    "the same physical travel".to_string()
                } else {
                    format!(
                        "GT travel in pred convention {}",
                        range(k.gt_travel_in_pred_convention)
                    )
                };
                let _ = writeln!(
                    s,
                    "    convention: pred = {}gt {:+.4} (direction {}, zero offset {:+.4}); {travel}; residual {:.5}",
                    if k.direction < 0.0 { "-" } else { "" },
                    k.zero_offset,
                    if k.direction < 0.0 {
                        "reversed"
                    } else {
                        "same"
                    },
                    k.zero_offset,
                    k.residual
                );
            }
        }
    }
    if !c.parts.is_empty() {
        s.push_str("moving parts (mean over states):\n");
        for p in &c.parts {
            let _ = writeln!(
                s,
                "  {:<28} CD {}  F {}",
                format!("{} -> {}", p.pred, p.gt),
                opt(p.mean.map(|m| m.cd), 6),
                opt(p.mean.map(|m| m.fscore), 4)
            );
        }
    }
    let ph = &c.physical;
    if ph.same_as_protocol {
        s.push_str("physical states: the protocol's states show the same poses on both sides\n");
    } else {
        s.push_str(
            "physical states (the protocol's states are NOT the same poses on both sides; pred posed to reproduce each GT state):\n",
        );
        state_rows(&mut s, &ph.states, ph.summary.as_ref());
        for p in &ph.parts {
            let _ = writeln!(
                s,
                "  part {:<23} CD {}  F {}",
                format!("{} -> {}", p.pred, p.gt),
                opt(p.mean.map(|m| m.cd), 6),
                opt(p.mean.map(|m| m.fscore), 4)
            );
        }
        if !ph.unreachable_states.is_empty() {
            let _ = writeln!(
                s,
                "  GT states {:?} are outside the prediction's limits (clamped)",
                ph.unreachable_states
            );
        }
    }
    s
}

fn range(r: Option<(f64, f64)>) -> String {
    match r {
        Some((a, b)) => format!("[{a:.4}, {b:.4}]"),
        None => "none".into(),
    }
}
