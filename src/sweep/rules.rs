//! Rules reported by the sweep, and the diagnostics it produces.

use super::rest::RestKind;
use super::{Status, SweepReport};
use crate::diagnostic::{Diagnostic, Rule, Severity};
use crate::model::{Asset, Subject};

pub static LIMIT_PAST_CONTACT: Rule = Rule {
    code: "C001",
    name: "limit-past-contact",
    severity: Severity::Error,
    summary: "A joint limit lets the part move through other geometry: the first contact comes before the limit.",
    why: "This is the defect articheck exists to catch: a door whose limit swings it through the wall, a drawer pushed through its back panel. Simulators either explode on the interpenetration or, with self-collision off (the default in PyBullet, Isaac and Genesis), show the impossible motion.",
    example: "<limit lower=\"0\" upper=\"2.0\"/>   <!-- the door meets the side wall at 1.653 rad -->",
    fix: "Set the limit to the first contact minus a margin: `articheck calibrate model.urdf -o fixed.urdf` does this and changes nothing else. A continuous joint has no limits: `articheck calibrate --limit-continuous` makes it revolute with limits at the contacts.",
};

pub static BLOCKED_AT_REFERENCE: Rule = Rule {
    code: "C002",
    name: "blocked-at-reference",
    severity: Severity::Error,
    summary: "A joint cannot move at all in a direction its limits allow: it collides right away.",
    why: "The declared range is unusable on that side. Usually an axis sign flipped by the exporter (the door opens into the cabinet), or a part modelled in contact and limits that start there.",
    example: "<axis xyz=\"0 0 1\"/> with <limit lower=\"-1.57\" upper=\"0\"/> where the door opens towards +z rotation",
    fix: "Check the axis direction and the sign of the limits; if the range on that side is wrong, set that limit to the reference (0).",
};

pub static GHOST_DUPLICATE: Rule = Rule {
    code: "C003",
    name: "ghost-duplicate",
    severity: Severity::Error,
    summary: "A moving part's geometry also exists in another link at the same place (a 'ghost' copy).",
    why: "When the part moves, its copy stays behind: renders show a door still closed while the real one opens, and the copy collides with everything that moves through it. Segmentation-based pipelines leave the part in the static mesh.",
    example: "base.obj contains the door's triangles as well as door.obj",
    fix: "Remove the part's triangles from the other link's mesh.",
};

pub static FUSED_PART: Rule = Rule {
    code: "C004",
    name: "fused-part",
    severity: Severity::Error,
    summary: "A moving part is fused with another link: their meshes overlap so much that no erosion separates them, or the moving link's mesh also carries the other link's geometry.",
    why: "The part cannot move without cutting through its body; generation pipelines that extract moving and static parts together weld them into one component.",
    example: "door.obj holds the door and the cabinet frame around it",
    fix: "Split the meshes so that each link holds only its own geometry.",
};

pub static REST_OVERLAP: Rule = Rule {
    code: "C005",
    name: "rest-overlap",
    severity: Severity::Warning,
    summary: "Two links interpenetrate at the reference pose by more than the tolerance.",
    why: "Physics engines push interpenetrating bodies apart on the first step, so the asset jumps or jitters at rest. articheck still sweeps the pair, counting a collision only when the overlap grows beyond the rest overlap.",
    example: "two neighbouring drawer fronts overlapping by 3 mm",
    fix: "Shrink or move one of the parts; touching (within the tolerance) is fine.",
};

pub static REST_PAIR_UNCHECKED: Rule = Rule {
    code: "C008",
    name: "rest-pair-unchecked",
    severity: Severity::Warning,
    summary: "Two links touch or overlap at rest in a way none of the sweep's measures covers, so they are not tested against each other.",
    why: "A rest pair is swept by erosion (closed parts that a thin shave separates), by vertex depth (closed parts whose vertices lie inside the other), or, for open shells, by how far each one's points cross the other's sheets. When none applies (for example a link whose triangles near the other are all degenerate, so there is no sheet to cross), articheck cannot tell a growing overlap from the rest one, and leaves the pair out rather than guess: a collision between these two links goes unreported.",
    example: "a link whose only triangles near its neighbour have zero area",
    fix: "Clean the mesh (drop degenerate triangles, give the part real faces near the contact), or move the part so it only touches the other link at rest.",
};

pub static CONTACT_GRAZE: Rule = Rule {
    code: "C009",
    name: "contact-graze",
    severity: Severity::Warning,
    summary: "A part touches other geometry before its limit, but stays shallower than the graze depth (`--graze`) all the way to the limit.",
    why: "A hinge axis or pivot a little off (typical of generated and reconstructed assets) makes a door edge dig a fraction of a millimetre into its frame as it turns: a small axis error, not a part swinging through a wall (C001). Simulators push such contacts apart with small forces; the asset works, but its joint is not quite where the geometry says.",
    example: "joint `door`: upper: `door` grazes `body` from q = 0.0021, at most 0.4 mm deep up to the limit (graze 8 mm)",
    fix: "Move the joint origin or axis so the part clears its body (the contact point shows where), or accept the graze; `--graze 0` counts every contact as passing through.",
};

pub static FREE_PAST_LIMIT: Rule = Rule {
    code: "C006",
    name: "free-past-limit",
    severity: Severity::Info,
    summary: "A part could move further than its declared limit before touching anything.",
    why: "Often intended (a door limited to 90° by a hinge that the mesh does not show), sometimes a range left too narrow by an exporter.",
    example: "<limit upper=\"1.57\"/> on a door that is free up to 2.6 rad",
    fix: "Nothing if intended; otherwise widen the limit up to the reported free value.",
};

pub static NOT_SWEPT: Rule = Rule {
    code: "C007",
    name: "not-swept",
    severity: Severity::Info,
    summary: "A movable joint was not swept (no usable limits or axis, a mimic follower, a multi-DOF type, or nothing to collide with).",
    why: "Its collisions are not checked, so a clean report says nothing about it. Mimic followers are covered by their leader's sweep.",
    example: "<joint name=\"finger_r\" type=\"revolute\"><mimic joint=\"finger_l\"/>...</joint>",
    fix: "See the reason in the message; usually another diagnostic (J001, J006) names the cause.",
};

pub static SWEEP_GAVE_UP: Rule = Rule {
    code: "C010",
    name: "sweep-gave-up",
    severity: Severity::Warning,
    summary: "A direction of a joint's sweep ran out of samples before the end of its range, so nothing past where it stopped is checked.",
    why: "The sweep steps no farther than the step (twice the tolerance) while parts stay near each other, so a tolerance a thousand times tighter than the default needs a thousand times the samples along a sliding rest contact, and a direction gives up at 200,000. What lies past that point is untested: reading it as free would pass a door that swings through its wall.",
    example: "joint `door_hinge`: upper: the sweep ran out of samples at q = 0.744942 (200017 samples of the joint in all), short of its upper limit 1.4: nothing past it is checked",
    fix: "Loosen `--tolerance` (or `--step`) to what the asset needs; the default, 5e-4 of the diagonal, finds the same contacts on every bundled scenario.",
};

pub static ALL: &[&Rule] = &[
    &LIMIT_PAST_CONTACT,
    &BLOCKED_AT_REFERENCE,
    &GHOST_DUPLICATE,
    &FUSED_PART,
    &REST_OVERLAP,
    &REST_PAIR_UNCHECKED,
    &CONTACT_GRAZE,
    &FREE_PAST_LIMIT,
    &NOT_SWEPT,
    &SWEEP_GAVE_UP,
];

/// Fraction of a part's surface that must lie on the other link's surface to call
/// it a copy (a door flush in its frame touches on well under a tenth of it).
pub const COPY_COVERAGE: f64 = 0.9;

/// What to do about a limit past a contact: every hint names a command that does it.
/// A continuous joint has no limit to move, so `calibrate` alone leaves it; the hint
/// says so, and warns when the contact also depends on other joints' reference values
/// (a folded arm), where limits calibrated at the reference hold only there.
/// `q` is where the limit should stop: the first contact, or with `--depth` the
/// first value deeper than the graze depth.
fn limit_hint(
    asset: &Asset,
    s: &super::JointSweep,
    (c, blocker): (&super::Contact, Option<&super::BlockedBy>),
    q: f64,
    dir: &str,
) -> String {
    let at = q - (q - s.reference).signum() * s.tolerance_q;
    if s.kind != "continuous" {
        let set = format!("set the {dir} limit to about {at:.6} (`articheck calibrate`)");
        // A drawer behind a closed door: its limit may be right, and the narrowed
        // one would stop it there with the door open too.
        return match blocker {
            Some(super::BlockedBy {
                joint,
                clear_from: Some(_),
            }) => format!(
                "if `{joint}` is meant to be moved out of the way first, the limit is right as it is; otherwise {set}, which stops the part there whatever `{joint}` is"
            ),
            _ => set,
        };
    }
    let others = joints_between(asset, &c.links[0], &c.links[1], &s.joint);
    let depends = if others.is_empty() {
        String::new()
    } else {
        format!(
            "; the contact also depends on {} at {} reference value, so the limit holds only in that pose",
            others
                .iter()
                .map(|j| format!("`{j}`"))
                .collect::<Vec<_>>()
                .join(", "),
            if others.len() == 1 { "its" } else { "their" }
        )
    };
    format!(
        "a continuous joint has no limit to set: `articheck calibrate --limit-continuous` makes it revolute with its {dir} limit at about {at:.6}{depends}"
    )
}

/// Movable joints other than `swept` on the chain between links `a` and `b`.
fn joints_between(asset: &Asset, a: &str, b: &str, swept: &str) -> Vec<String> {
    let Some(kin) = &asset.kinematics else {
        return Vec::new();
    };
    let chain = |link: &str| {
        let mut out = Vec::new();
        let mut l = kin.link_index.get(link).copied();
        while let Some(li) = l {
            let Some(ji) = kin.parent_joint[li] else {
                break;
            };
            out.push(ji);
            l = kin.joints[ji].as_ref().map(|j| j.parent);
            if out.len() > kin.joints.len() {
                break;
            }
        }
        out
    };
    let (ca, cb) = (chain(a), chain(b));
    let leader = kin.joint_index.get(swept).copied();
    ca.iter()
        .filter(|j| !cb.contains(j))
        .chain(cb.iter().filter(|j| !ca.contains(j)))
        .filter_map(|&ji| kin.joints[ji].as_ref())
        .filter(|j| j.kind.is_single_dof() && j.name != swept)
        .filter(|j| j.mimic.map(|(l, ..)| Some(l)) != Some(leader))
        .map(|j| j.name.clone())
        .collect()
}

pub fn diagnostics(asset: &Asset, report: &SweepReport) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    let joint_span = |name: &str| {
        asset
            .robot
            .as_ref()
            .and_then(|r| r.joints.iter().find(|j| j.name == name))
            .map(|j| (j.span, j.limit.as_ref().map(|l| l.span)))
    };
    let mut push = |rule: &'static Rule,
                    subject: Subject,
                    span: Option<crate::model::Span>,
                    message: String,
                    hint: Option<String>| {
        out.push(Diagnostic {
            code: rule.code,
            name: rule.name,
            severity: rule.severity,
            message,
            subject,
            location: span.map(|s| asset.location(s)),
            hint,
        });
    };
    for s in &report.sweeps {
        let spans = joint_span(&s.joint);
        let joint_span = spans.map(|s| s.0);
        let limit_span = spans.and_then(|s| s.1).or(joint_span);
        let subject = Subject::Joint(s.joint.clone());
        if s.status.upper == Status::NotSwept && s.status.lower == Status::NotSwept {
            push(
                &NOT_SWEPT,
                subject,
                joint_span,
                format!(
                    "joint `{}` was not swept: {}",
                    s.joint,
                    s.reason.as_deref().unwrap_or("")
                ),
                None,
            );
            continue;
        }
        let none = super::Directions {
            upper: super::ContactClass::None,
            lower: super::ContactClass::None,
        };
        let classes = s.contact_class.as_ref().unwrap_or(&none);
        let flat = super::Directions {
            upper: super::Penetration::default(),
            lower: super::Penetration::default(),
        };
        let depths = s.penetration.as_ref().unwrap_or(&flat);
        let limits = s.limits();
        for (dir, status, (contact, deeper), declared, class, depth, blocker) in [
            (
                "upper",
                s.status.upper,
                (&s.first_contact.upper, &s.deep_contact.upper),
                limits.map(|d| d[1]),
                classes.upper,
                &depths.upper,
                &s.blocked_by.upper,
            ),
            (
                "lower",
                s.status.lower,
                (&s.first_contact.lower, &s.deep_contact.lower),
                limits.map(|d| d[0]),
                classes.lower,
                &depths.lower,
                &s.blocked_by.lower,
            ),
        ] {
            let opens = blocker
                .as_ref()
                .map(|b| opens_once(report, b))
                .unwrap_or_default();
            let declared_text = declared
                .map(|d| format!("{dir} limit {d}"))
                .unwrap_or_else(|| format!("{dir} full turn"));
            match (status, contact) {
                (Status::LimitPastContact | Status::BlockedAtReference, Some(c))
                    if class == super::ContactClass::Graze =>
                {
                    push(
                        &CONTACT_GRAZE,
                        subject.clone(),
                        limit_span,
                        format!(
                            "joint `{}`: {dir}: `{}` grazes `{}` from q = {:.6} (point {:.4} {:.4} {:.4}), {} up to the {declared_text} (graze depth {:.3e})",
                            s.joint, c.links[0], c.links[1], c.q, c.point[0], c.point[1], c.point[2],
                            match s.penetration {
                                Some(_) => format!("at most {:.3e} deep", depth.max_depth),
                                None => "never deeper than the graze depth".to_string(),
                            },
                            s.graze.unwrap_or(0.0)
                        ),
                        Some("the joint axis or pivot is probably slightly off; `--graze 0` counts every contact".to_string()),
                    )
                }
                (Status::LimitPastContact, Some(c)) => push(
                    &LIMIT_PAST_CONTACT,
                    subject.clone(),
                    limit_span,
                    format!(
                        "joint `{}`: {declared_text} passes through geometry; `{}` first touches `{}` at q = {:.6} (point {:.4} {:.4} {:.4}){}{}{opens}",
                        s.joint, c.links[0], c.links[1], c.q, c.point[0], c.point[1], c.point[2],
                        if s.penetration.is_some() {
                            let before = if limits.is_some() { "before the limit" } else { "within the turn" };
                            format!(", {:.3e} deep at most {before}", depth.max_depth)
                        } else {
                            String::new()
                        },
                        deeper.as_ref().map_or(String::new(), |d| format!(
                            ", a graze; then `{}` meets `{}` at q = {:.6} (point {:.4} {:.4} {:.4}) and gets deeper than the graze depth",
                            d.links[0], d.links[1], d.q, d.point[0], d.point[1], d.point[2]
                        ))
                    ),
                    Some(limit_hint(
                        asset,
                        s,
                        (c, blocker.as_ref()),
                        s.deeper_than_graze_at(dir == "upper").unwrap_or(c.q),
                        dir,
                    )),
                ),
                (Status::BlockedAtReference, Some(c)) => push(
                    &BLOCKED_AT_REFERENCE,
                    subject.clone(),
                    limit_span,
                    format!(
                        "joint `{}` cannot move towards its {declared_text}: `{}` hits `{}` right away (q = {:.6}, reference {}){opens}",
                        s.joint, c.links[0], c.links[1], c.q, s.reference
                    ),
                    Some("check the axis sign and the sign of the limits".to_string()),
                ),
                (Status::NotSwept, _) => push(
                    &SWEEP_GAVE_UP,
                    subject.clone(),
                    joint_span,
                    format!(
                        "joint `{}`: {dir}: the sweep ran out of samples at q = {:.6} ({} samples of the joint in all), short of its {declared_text}: nothing past it is checked",
                        s.joint,
                        s.free.map_or(s.reference, |f| if dir == "upper" { f[1] } else { f[0] }),
                        s.samples
                    ),
                    Some("a tolerance this tight needs more samples than the limit allows; loosen `--tolerance` or `--step`".to_string()),
                ),
                (Status::FreePastLimit, _) => push(
                    &FREE_PAST_LIMIT,
                    subject.clone(),
                    limit_span,
                    match contact {
                        Some(c) => format!(
                            "joint `{}` could move past its {declared_text} up to q = {:.6}, where `{}` touches `{}`",
                            s.joint, c.q, c.links[0], c.links[1]
                        ),
                        None => format!(
                            "joint `{}` could move past its {declared_text} without touching anything",
                            s.joint
                        ),
                    },
                    None,
                ),
                _ => {}
            }
        }
    }
    for r in &report.rest_contacts {
        let subject = Subject::LinkPair(r.links[0].clone(), r.links[1].clone());
        match r.kind {
            RestKind::Overlapping => push(
                &REST_OVERLAP,
                subject,
                None,
                format!(
                    "links `{}` and `{}` interpenetrate at rest by about {:.6} (tolerance {:.6})",
                    r.links[0],
                    r.links[1],
                    r.overlap.unwrap_or(0.0),
                    report.sweep_setup.tolerance
                ),
                None,
            ),
            RestKind::Contained => push(
                &REST_OVERLAP,
                subject,
                None,
                format!(
                    "link `{}` lies inside `{}` at rest (or the other way round)",
                    r.links[0], r.links[1]
                ),
                None,
            ),
            _ => {}
        }
        if !r.tracked && !r.contained {
            push(
                &REST_PAIR_UNCHECKED,
                Subject::LinkPair(r.links[0].clone(), r.links[1].clone()),
                None,
                format!(
                    "links `{}` and `{}` overlap at rest as open shells; the overlap cannot be measured, so no sweep tests this pair",
                    r.links[0], r.links[1]
                ),
                Some(
                    "statuses of the joints that move one of them say nothing about the other"
                        .into(),
                ),
            );
        }
    }
    for c in &report.copies {
        let [part, other] = &c.links;
        let subject = Subject::LinkPair(part.clone(), other.clone());
        if c.kind == "ghost" {
            push(
                &GHOST_DUPLICATE,
                subject,
                None,
                format!(
                    "{:.0}% of moving link `{part}`'s surface is also in `{other}` at the same place: {}; the copy stays behind when the part moves",
                    c.coverage[0] * 100.0,
                    c.reason
                ),
                Some(format!("remove the part's triangles from `{other}`")),
            );
        } else {
            push(
                &FUSED_PART,
                subject,
                None,
                format!("moving link `{part}` is fused with `{other}`: {}", c.reason),
                Some("split the meshes so each link holds only its own geometry".to_string()),
            );
        }
    }
    out
}

/// "; it opens once `door` ≥ 1.05" for a direction stopped by a part another joint moves.
fn opens_once(report: &SweepReport, b: &super::BlockedBy) -> String {
    let reference = report
        .sweeps
        .iter()
        .find(|s| s.joint == b.joint)
        .map_or(0.0, |s| s.reference);
    match b.clear_from {
        Some(v) => {
            let op = if v >= reference { "≥" } else { "≤" };
            format!(
                "; the part it meets is moved by `{}`, and it reaches its limit once `{}` {op} {v:.4}",
                b.joint, b.joint
            )
        }
        None => format!(
            "; the part it meets is moved by `{}`, but no value of `{}` in its range clears it",
            b.joint, b.joint
        ),
    }
}
