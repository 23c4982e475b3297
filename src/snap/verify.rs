//! A snap must not make things worse: each rewritten joint is swept before and
//! after, and an edit whose first contact comes earlier (by more than the joint's
//! tolerance travel) in either direction, or whose contact before a limit goes
//! from a graze (or none) to passing through, is dropped.
//!
//! The geometric rules can be fooled (a knob whose symmetric shape is centred a
//! few millimetres off its shaft, a cabinet door whose nearest touching edge is
//! not its hinge); the sweep is the physical check of the answer. This is also the
//! report the issue asks for: per joint, what changed and the contacts before and
//! after.

use super::write::{self, SnapEdit};
use super::{Alignment, SnapOptions};
use crate::model::edit::PatchError;
use crate::model::{Asset, LoadOptions};
use crate::sweep::{self, JointSweep, SweepOptions};
use serde::Serialize;

#[derive(Clone, Debug, Serialize)]
pub struct Verdict {
    pub joint: String,
    pub kept: bool,
    /// First contact distance from the reference, `[upper, lower]` (null: none).
    pub before: [Option<f64>; 2],
    pub after: [Option<f64>; 2],
    /// Dropped because a contact before a limit now passes through.
    #[serde(skip)]
    pub deeper: bool,
}

pub struct Verified {
    pub text: String,
    pub edits: Vec<SnapEdit>,
    pub alignments: Vec<Alignment>,
    pub verdicts: Vec<Verdict>,
}

/// Snaps `asset`, sweeps the candidate, and keeps the edits that make no contact
/// come earlier. Without a collision world (no geometry) the edits are kept.
pub fn snap_verified(
    asset: &Asset,
    load: &LoadOptions,
    options: &SnapOptions,
    sweep_options: &SweepOptions,
) -> Result<Verified, PatchError> {
    let alignments = super::align_asset(asset, options);
    let mut edits = write::plan(asset, &alignments, options);
    if edits.is_empty() {
        return Ok(Verified {
            text: asset.source.text.clone(),
            edits,
            alignments,
            verdicts: Vec::new(),
        });
    }
    let candidate = write::patch(&asset.source.text, &edits)?;
    let reloaded = Asset::from_bytes(&asset.path, candidate.as_bytes(), load);
    let before = sweep::sweep_asset(asset, sweep_options);
    let after = sweep::sweep_asset(&reloaded, sweep_options);
    let find = |r: &Option<sweep::SweepReport>, j: &str| -> Option<JointSweep> {
        r.as_ref()?.sweeps.iter().find(|s| s.joint == j).cloned()
    };
    let mut verdicts = Vec::new();
    for e in &edits {
        let (b, a) = (find(&before, &e.joint), find(&after, &e.joint));
        let (bd, ad) = (distances(b.as_ref()), distances(a.as_ref()));
        let slack = a.as_ref().map(|s| 2.0 * s.tolerance_q).unwrap_or(0.0);
        let earlier = |before: Option<f64>, after: Option<f64>| match (before, after) {
            (_, None) => false,
            (None, Some(_)) => true,
            (Some(b), Some(a)) => a < b - slack,
        };
        let (bc, ac) = (classes(b.as_ref()), classes(a.as_ref()));
        let through = sweep::ContactClass::PassesThrough;
        let deeper = (0..2).any(|k| bc[k] != through && ac[k] == through);
        let kept = !(earlier(bd[0], ad[0]) || earlier(bd[1], ad[1]) || deeper);
        verdicts.push(Verdict {
            joint: e.joint.clone(),
            kept,
            before: bd,
            after: ad,
            deeper,
        });
    }
    edits.retain(|e| verdicts.iter().any(|v| v.joint == e.joint && v.kept));
    let text = write::patch(&asset.source.text, &edits)?;
    Ok(Verified {
        text,
        edits,
        alignments,
        verdicts,
    })
}

fn distances(s: Option<&JointSweep>) -> [Option<f64>; 2] {
    let Some(s) = s else {
        return [None, None];
    };
    let d = |c: &Option<sweep::Contact>| c.as_ref().map(|c| (c.q - s.reference).abs());
    [d(&s.first_contact.upper), d(&s.first_contact.lower)]
}

/// The contact classes `[upper, lower]` (none without a sweep).
fn classes(s: Option<&JointSweep>) -> [sweep::ContactClass; 2] {
    s.and_then(|s| s.contact_class.as_ref())
        .map_or([sweep::ContactClass::None; 2], |c| [c.upper, c.lower])
}

/// The line a person reads for one verdict.
pub fn describe(v: &Verdict) -> String {
    let side = |d: Option<f64>| {
        d.map(|d| format!("{d:.6}"))
            .unwrap_or_else(|| "none".into())
    };
    format!(
        "joint `{}`: first contact upper {} / lower {} -> upper {} / lower {}{}",
        v.joint,
        side(v.before[0]),
        side(v.before[1]),
        side(v.after[0]),
        side(v.after[1]),
        match (v.kept, v.deeper) {
            (true, _) => "",
            (false, true) => "; a contact now passes through, snap dropped",
            (false, false) => "; contact comes earlier, snap dropped",
        }
    )
}
