//! Rules reported by the axis snap, and the diagnostics it produces.

use super::normal::Class;
use super::{Alignment, Boundary, Rule as SnapRule, SnapOptions};
use crate::diagnostic::{Diagnostic, Rule, Severity};
use crate::model::urdf::JointType;
use crate::model::{Asset, Subject};
use crate::sweep::SweepReport;

pub static AXIS_OFF_HINGE: Rule = Rule {
    code: "A001",
    name: "axis-off-hinge",
    severity: Severity::Warning,
    summary: "A limited rotation's axis or pivot is off the hinge line between the part and its parent (defaults: more than 0.5° or 0.5 % of the part size).",
    why: "Generated and hand-made articulations carry small axis and pivot errors. A door turning about a line 2° off its hinge edge digs into its frame a fraction of a millimetre after it starts to open, and its far edge wobbles; moving the limits cannot fix that. The hinge line is taken from the geometry: the crease or border of the moving part that touches (within 1 % of the part size) the parent's surface near the declared pivot, fitted robustly.",
    example: "<axis xyz=\"0.035 0 0.999\"/> on a door whose hinge edge is vertical",
    fix: "`articheck snap model.urdf -o snapped.urdf` aligns the axis with the hinge line and puts the pivot on it, compensating the child's origins so nothing moves at q = 0.",
};

pub static AXIS_OFF_BOX: Rule = Rule {
    code: "A002",
    name: "axis-off-box",
    severity: Severity::Warning,
    summary: "A translation's or continuous rotation's axis is off the part's symmetry axis or bounding-box face normal (defaults: more than 0.5°, or a pivot 0.5 % of the part size off).",
    why: "A wheel that turns about a line tilted off its own axis wobbles and its rim sweeps through the fork; a drawer sliding 1° off its rails rubs its frame. For a part with a rotational symmetry (a hub, a disc, a column) the symmetry axis is the reference, otherwise the nearest face normal of the part's oriented bounding box (axes from the area-weighted face normals) and the box's centre line.",
    example: "<axis xyz=\"0.02 0.999 0\"/> on a wheel whose face normal is y",
    fix: "`articheck snap model.urdf -o snapped.urdf` sets the axis (and a continuous rotation's pivot) from the geometry.",
};

pub static CONTINUOUS_DOOR_LIKE: Rule = Rule {
    code: "A003",
    name: "continuous-door-like",
    severity: Severity::Warning,
    summary: "A joint is declared continuous, but the moving part is door-like (its representative normal is 30° or more from the axis) and the sweep finds it colliding within a turn.",
    why: "Sketch2Arti's rule: a part turning about its own face normal (a wheel, a knob) can turn for ever; a panel turning about a line in its plane (a door, a lid) sweeps through what is around it. A continuous door has no limits to stop it, so simulation lets it pass through its cabinet. The shape alone does not decide it (a gooseneck spout or a robot forearm is door-like by the rule and turns freely), so the rule fires only when the sweep also finds a contact.",
    example: "<joint name=\"lid\" type=\"continuous\"> on a box lid",
    fix: "Declare it revolute with limits: `articheck calibrate --limit-continuous model.urdf -o fixed.urdf` does it with limits at the first contacts.",
};

pub static REVOLUTE_WHEEL: Rule = Rule {
    code: "A004",
    name: "revolute-wheel",
    severity: Severity::Info,
    summary: "A joint is declared revolute over a full turn or more, but the moving part is wheel-like (representative normal within 30° of the axis).",
    why: "A full-turn revolute joint is a continuous joint with a seam at its limits: controllers and samplers treat the two ends as far apart, so a wheel stops at ±π.",
    example: "<limit lower=\"-3.14159\" upper=\"3.14159\"/> on a cart wheel",
    fix: "Declare the joint continuous (and drop the limits) if it really turns for ever.",
};

pub static SNAP_AMBIGUOUS: Rule = Rule {
    code: "A005",
    name: "snap-ambiguous",
    severity: Severity::Info,
    summary: "The geometry gives no single reference for a joint's axis: two hinge lines fit equally well, or the part has no symmetry and its bounding box can turn freely about the axis.",
    why: "Snapping to one of two equally good references would be a guess, so `snap` leaves the joint as written and says so.",
    example: "a square drawer front (two equal box variances) sliding along its normal",
    fix: "Nothing to do if the axis is right; otherwise set it by hand.",
};

pub static NO_HINGE_BOUNDARY: Rule = Rule {
    code: "A006",
    name: "no-hinge-boundary",
    severity: Severity::Info,
    summary: "A limited rotation's part does not touch or nearly touch its parent near the declared pivot, so there is no hinge line to check the axis against.",
    why: "The hinge of a door or a lid is where it meets the body. A floating part, or a pivot far from any parent geometry, leaves nothing to snap to; `snap` leaves the joint alone.",
    example: "a lid modelled 5 cm above its box",
    fix: "Check the pivot; if the part floats on purpose (a hinge the mesh does not show) nothing needs doing.",
};

pub static ALL: &[&Rule] = &[
    &AXIS_OFF_HINGE,
    &AXIS_OFF_BOX,
    &CONTINUOUS_DOOR_LIKE,
    &REVOLUTE_WHEEL,
    &SNAP_AMBIGUOUS,
    &NO_HINGE_BOUNDARY,
];

pub fn diagnostics(
    asset: &Asset,
    alignments: &[Alignment],
    sweep: Option<&SweepReport>,
    options: &SnapOptions,
) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    let Some(robot) = &asset.robot else {
        return out;
    };
    for a in alignments {
        let joint = &robot.joints[a.joint_index];
        let span = Some(joint.axis_span.unwrap_or(joint.span));
        let mut push = |rule: &'static Rule, message: String, hint: Option<String>| {
            out.push(Diagnostic {
                code: rule.code,
                name: rule.name,
                severity: rule.severity,
                message,
                subject: Subject::Joint(a.joint.clone()),
                location: span.map(|s| asset.location(s)),
                hint,
            });
        };
        let angle = a.normal_angle_deg.unwrap_or(f64::NAN);
        // The shape alone is a weak cue (a gooseneck spout or a robot's forearm is
        // "door-like" and turns freely): only a contact found by the sweep makes it a
        // finding.
        if a.declared_type == JointType::Continuous && a.class == Class::Limited {
            let contact = sweep
                .and_then(|s| s.sweeps.iter().find(|s| s.joint == a.joint))
                .and_then(|s| {
                    [&s.first_contact.upper, &s.first_contact.lower]
                        .into_iter()
                        .flatten()
                        .map(|c| (c.q - s.reference).abs())
                        .min_by(f64::total_cmp)
                });
            if let Some(q) = contact {
                let collides = format!(" and collides after {q:.2} rad");
                push(
                    &CONTINUOUS_DOOR_LIKE,
                    format!(
                        "joint `{}` is declared continuous, but the part is door-like (its representative normal is {angle:.1}° from the axis){collides}",
                        a.joint
                    ),
                    Some(
                        "make it revolute with limits: `articheck calibrate --limit-continuous`"
                            .into(),
                    ),
                );
            }
        }
        if a.declared_type == JointType::Revolute
            && a.class == Class::Continuous
            && joint
                .declared_limits()
                .is_some_and(|(l, u)| u - l >= std::f64::consts::TAU - 0.01)
        {
            let (l, u) = joint.declared_limits().unwrap_or_default();
            push(
                &REVOLUTE_WHEEL,
                format!(
                    "joint `{}` is declared revolute over [{l:.4}, {u:.4}], but the part is a wheel (its representative normal is {angle:.1}° from the axis)",
                    a.joint
                ),
                Some("declare it continuous if it turns for ever".into()),
            );
        }
        match a.boundary {
            Boundary::Ambiguous => push(
                &SNAP_AMBIGUOUS,
                format!(
                    "joint `{}`: the geometry gives no single {} reference for the axis; left as written",
                    a.joint,
                    if a.class == Class::Limited {
                        "hinge-line"
                    } else {
                        "symmetry or box"
                    }
                ),
                None,
            ),
            Boundary::None if a.class == Class::Limited && a.part_size > 0.0 => push(
                &NO_HINGE_BOUNDARY,
                format!(
                    "joint `{}`: `{}`'s part does not touch `{}` near the declared pivot, so there is no hinge line to check the axis against",
                    a.joint,
                    joint.child.as_deref().unwrap_or("?"),
                    a.parent_link
                ),
                None,
            ),
            _ => {}
        }
        if a.is_off(options) {
            let axis = a.axis_off_deg.unwrap_or(0.0);
            let pivot = a
                .pivot_off
                .map(|p| {
                    format!(
                        "; pivot {p:.6} from it ({:.2} % of the part)",
                        100.0 * p / a.part_size
                    )
                })
                .unwrap_or_default();
            let (rule, what) = match a.rule {
                SnapRule::HingeBoundary => (
                    &AXIS_OFF_HINGE,
                    format!(
                        "the hinge line between `{}` and `{}`",
                        joint.child.as_deref().unwrap_or("?"),
                        a.parent_link
                    ),
                ),
                SnapRule::Symmetry => (
                    &AXIS_OFF_BOX,
                    format!(
                        "the {} symmetry axis of `{}`",
                        a.symmetry.as_deref().unwrap_or(""),
                        joint.child.as_deref().unwrap_or("?")
                    ),
                ),
                _ => (
                    &AXIS_OFF_BOX,
                    format!(
                        "the nearest bounding-box face normal of `{}`",
                        joint.child.as_deref().unwrap_or("?")
                    ),
                ),
            };
            push(
                rule,
                format!("axis of `{}` is {axis:.2}° off {what}{pivot}", a.joint),
                Some("`articheck snap MODEL -o OUT` aligns it".into()),
            );
        }
    }
    out
}
