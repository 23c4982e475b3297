//! Writing corrected limits back into the URDF text.
//!
//! urdf-rs's writer drops comments, `<gazebo>` and `<transmission>`, adds
//! zero-mass inertials and reorders elements, so it is not used: the new values
//! are spliced into the original text, and every other byte stays as it was.

use super::{ContactClass, Status, SweepReport};
use serde::Serialize;

/// One limit attribute to change.
#[derive(Clone, Debug, Serialize)]
pub struct LimitEdit {
    pub joint: String,
    /// `lower` or `upper`.
    pub bound: &'static str,
    pub old: f64,
    pub new: f64,
    /// Why: the status that called for it.
    pub status: Status,
}

/// New limits: the free interval shrunk by `margin` (joint units; default twice
/// each joint's tolerance travel) wherever the declared limit passes through
/// geometry, and the reference itself where the joint is blocked there. Limits
/// are only ever narrowed.
pub fn plan(report: &SweepReport, margin: Option<f64>) -> Vec<LimitEdit> {
    let mut edits = Vec::new();
    for s in &report.sweeps {
        // URDF ignores continuous joints' bounds: nothing to narrow.
        let (Some(declared), Some(free)) = (s.limits(), s.free) else {
            continue;
        };
        let m = margin.unwrap_or(2.0 * s.tolerance_q);
        let class = |up: bool| {
            s.contact_class
                .as_ref()
                .map_or(ContactClass::PassesThrough, |c| {
                    if up { c.upper } else { c.lower }
                })
        };
        for (bound, status, old, free_end, dir, class, deep) in [
            (
                "upper",
                s.status.upper,
                declared[1],
                free[1],
                1.0,
                class(true),
                s.deeper_than_graze_at(true),
            ),
            (
                "lower",
                s.status.lower,
                declared[0],
                free[0],
                -1.0,
                class(false),
                s.deeper_than_graze_at(false),
            ),
        ] {
            // A graze (never deeper than `--graze` up to the limit) keeps its
            // limit; otherwise the limit stops where the contact gets deeper
            // than the graze depth (the first contact itself with `--graze 0`).
            if class == ContactClass::Graze {
                continue;
            }
            let stop = deep.unwrap_or(free_end);
            let new = match status {
                Status::LimitPastContact | Status::BlockedAtReference => {
                    let backed = stop - dir * m;
                    // Never back off past the reference: that would flip the range.
                    if (backed - s.reference) * dir < 0.0 {
                        s.reference
                    } else {
                        backed
                    }
                }
                _ => continue,
            };
            if (new - old) * dir < 0.0 {
                edits.push(LimitEdit {
                    joint: s.joint.clone(),
                    bound,
                    old,
                    new,
                    status,
                });
            }
        }
    }
    edits
}

pub use crate::model::edit::PatchError;
use crate::model::edit::{self, Splices, format_value};

/// Applies `edits` to the URDF `text`, touching only the attribute values.
pub fn patch(text: &str, edits: &[LimitEdit]) -> Result<String, PatchError> {
    let doc = edit::parse(text)?;
    let mut splices = Splices::default();
    for e in edits {
        let joint = edit::joint(&doc, &e.joint)?;
        let limit = edit::child(joint, "limit")
            .ok_or_else(|| PatchError(format!("joint `{}` has no <limit>", e.joint)))?;
        splices.set_attribute(limit, e.bound, &format_value(e.new));
    }
    Ok(splices.apply(text))
}

/// The status line a person reads for one edit.
pub fn describe(e: &LimitEdit) -> String {
    format!(
        "joint `{}`: {} {} -> {} ({})",
        e.joint,
        e.bound,
        format_value(e.old),
        format_value(e.new),
        crate::label::label(e.status)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn patch_changes_only_the_values() {
        let text = "<?xml version=\"1.0\"?>\n<!-- keep me -->\n<robot name=\"r\">\n  <joint name=\"j\" type=\"revolute\">\n    <limit upper=\"2.0\"  effort=\"1\" velocity=\"1\"/>\n  </joint>\n  <gazebo/>\n</robot>\n";
        let edits = vec![
            LimitEdit {
                joint: "j".into(),
                bound: "upper",
                old: 2.0,
                new: 1.25,
                status: Status::LimitPastContact,
            },
            LimitEdit {
                joint: "j".into(),
                bound: "lower",
                old: 0.0,
                new: -0.5,
                status: Status::LimitPastContact,
            },
        ];
        let out = patch(text, &edits).unwrap();
        assert_eq!(
            out,
            text.replace(
                "<limit upper=\"2.0\"",
                "<limit lower=\"-0.5\" upper=\"1.25\""
            )
        );
    }
}

/// What `calibrate` makes of one URDF: the new text and the edits in it.
pub struct Calibrated {
    pub text: String,
    pub edits: Vec<LimitEdit>,
    /// Limits given to continuous joints (`--limit-continuous`).
    pub continuous: Vec<super::limit_continuous::ContinuousEdit>,
}

/// Why `calibrate` wrote nothing.
#[derive(Debug)]
pub enum CalibrateError {
    /// No kinematic tree or no geometry.
    NothingToSweep,
    Patch(PatchError),
}

impl std::fmt::Display for CalibrateError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CalibrateError::NothingToSweep => {
                f.write_str("nothing to sweep (no kinematic tree or no geometry)")
            }
            CalibrateError::Patch(e) => e.fmt(f),
        }
    }
}

/// Sweeps `asset` (loaded from `text`) and narrows each limit to its collision-free range
/// ([`plan`], `margin` inside the contact), and with `limit_continuous` bounds the continuous
/// joints that meet something; every other byte of `text` stays as it was. The CLI's
/// `calibrate` and the Python package's both run this.
pub fn calibrate_text(
    asset: &crate::model::Asset,
    text: &str,
    options: &super::SweepOptions,
    margin: Option<f64>,
    limit_continuous: bool,
) -> Result<Calibrated, CalibrateError> {
    use super::limit_continuous as lc;
    let report = super::sweep_asset(asset, options).ok_or(CalibrateError::NothingToSweep)?;
    let edits = plan(&report, margin);
    let continuous = if limit_continuous {
        lc::plan(&report, margin)
    } else {
        Vec::new()
    };
    let text = patch(text, &edits)
        .and_then(|p| lc::patch(&p, &continuous))
        .map_err(CalibrateError::Patch)?;
    Ok(Calibrated {
        text,
        edits,
        continuous,
    })
}
