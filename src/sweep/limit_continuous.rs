//! `calibrate --limit-continuous`: a continuous joint that collides becomes a
//! revolute joint limited at its first contacts.
//!
//! A continuous joint has no limits, so `calibrate` alone cannot stop it. The
//! smallest edit is the `type` attribute and a `<limit>` (its `lower`/`upper` set,
//! or the element added when absent). `effort` and `velocity` are not invented:
//! URDF requires them on revolute joints and J005 says so when they are missing.

use super::{Status, SweepReport};
use crate::model::edit::{self, PatchError, Splices, format_value};
use serde::Serialize;

#[derive(Clone, Debug, Serialize)]
pub struct ContinuousEdit {
    pub joint: String,
    pub lower: f64,
    pub upper: f64,
}

/// Limits for every swept continuous joint whose turn meets geometry: the free
/// interval around the reference, backed off by `margin` (default twice the
/// joint's tolerance travel) on each side that meets something.
pub fn plan(report: &SweepReport, margin: Option<f64>) -> Vec<ContinuousEdit> {
    report
        .sweeps
        .iter()
        .filter(|s| s.kind == "continuous")
        .filter(|s| {
            s.status.upper == Status::LimitPastContact || s.status.lower == Status::LimitPastContact
        })
        .filter_map(|s| {
            let free = s.free?;
            let searched = s.searched.unwrap_or(free);
            let m = margin.unwrap_or(2.0 * s.tolerance_q);
            let bound = |contact: bool, end: f64, fallback: f64, dir: f64| {
                if contact {
                    let backed = end - dir * m;
                    if (backed - s.reference) * dir < 0.0 {
                        s.reference
                    } else {
                        backed
                    }
                } else {
                    fallback
                }
            };
            Some(ContinuousEdit {
                joint: s.joint.clone(),
                upper: bound(s.first_contact.upper.is_some(), free[1], searched[1], 1.0),
                lower: bound(s.first_contact.lower.is_some(), free[0], searched[0], -1.0),
            })
        })
        .collect()
}

/// Applies `edits`: `type="revolute"` and the limits, nothing else.
pub fn patch(text: &str, edits: &[ContinuousEdit]) -> Result<String, PatchError> {
    let doc = edit::parse(text)?;
    let mut splices = Splices::default();
    for e in edits {
        let joint = edit::joint(&doc, &e.joint)?;
        splices.set_attribute(joint, "type", "revolute");
        let (lower, upper) = (format_value(e.lower), format_value(e.upper));
        match edit::child(joint, "limit") {
            Some(limit) => {
                splices.set_attribute(limit, "lower", &lower);
                splices.set_attribute(limit, "upper", &upper);
            }
            None => splices.insert_first_child(
                text,
                joint,
                &format!("<limit lower=\"{lower}\" upper=\"{upper}\"/>"),
            )?,
        }
    }
    Ok(splices.apply(text))
}

pub fn describe(e: &ContinuousEdit) -> String {
    format!(
        "joint `{}`: continuous -> revolute, limits [{}, {}]",
        e.joint,
        format_value(e.lower),
        format_value(e.upper)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn changes_the_type_and_adds_or_sets_the_limit() {
        let text = "<robot name=\"r\">\n  <joint name=\"a\" type=\"continuous\">\n    <parent link=\"p\"/>\n  </joint>\n  <joint name=\"b\" type=\"continuous\">\n    <limit lower=\"0\" upper=\"0\" effort=\"1\"/>\n  </joint>\n</robot>\n";
        let edits = [
            ContinuousEdit {
                joint: "a".into(),
                lower: -1.0,
                upper: 2.5,
            },
            ContinuousEdit {
                joint: "b".into(),
                lower: -0.5,
                upper: 0.25,
            },
        ];
        let out = patch(text, &edits).unwrap();
        assert_eq!(
            out,
            "<robot name=\"r\">\n  <joint name=\"a\" type=\"revolute\">\n    <limit lower=\"-1\" upper=\"2.5\"/>\n    <parent link=\"p\"/>\n  </joint>\n  <joint name=\"b\" type=\"revolute\">\n    <limit lower=\"-0.5\" upper=\"0.25\" effort=\"1\"/>\n  </joint>\n</robot>\n"
        );
    }
}
