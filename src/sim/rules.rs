//! Rules reported by the dynamics stage (`check --simulate`, `simulate`).

use super::Dynamics;
use super::inertial::{self, Source};
use crate::diagnostic::{Diagnostic, Rule, Severity, Sink};
use crate::model::{Asset, Subject};

pub static SETTLE_EXPLODED: Rule = Rule {
    code: "D001",
    name: "settle-exploded",
    severity: Severity::Error,
    summary: "Held at the reference pose under gravity, the asset flies apart in the simulator: a link exceeds the explosion speed, the solver injects energy, or the state becomes non-finite.",
    why: "Interpenetrating links are pushed apart on the first step, and non-physical inertias make the solver diverge; either ruins a simulation before it starts. Thresholds: the speed of a free fall through the asset's own size, sqrt(2 g D) (D the bounding-box diagonal), or a twentieth of D turning at that surface speed; or kinetic + potential energy rising by more than 0.1 % of M g D (held joints only dissipate, so that energy came from the contact solver).",
    example: "two drawer fronts overlapping by 4 cm at rest are thrown apart at 6 m/s",
    fix: "Separate the named pair (see C005 rest overlaps from the sweep) or fix the link's inertia; rerun `articheck simulate`.",
};

pub static SETTLE_DRIFT: Rule = Rule {
    code: "D002",
    name: "settle-drift",
    severity: Severity::Warning,
    summary: "A joint held by its position motor drifts from the reference pose by more than 1 % of its range (or 0.01 rad / 1 % of the asset size) during the settle test.",
    why: "Stiff position motors capped at the declared effort should hold a sound asset still. A sag means the effort cannot carry the load, or contacts push the part.",
    example: "`elbow` sags 0.3 rad in 2 s with effort 2 N·m",
    fix: "Raise the effort limit to what the hold test reports, or fix the contact that pushes.",
};

pub static HOLD_EFFORT: Rule = Rule {
    code: "D003",
    name: "effort-below-hold",
    severity: Severity::Error,
    summary: "A joint needs more torque (or force) than its declared effort to hold the reference pose (or --pose) against gravity.",
    why: "Simulators and controllers cap the actuator at `effort`, so the arm sags under its own weight. The required value is exact (recursive Newton–Euler statics over the tree), not simulated.",
    example: "`elbow` needs 12.4 N·m to hold its own weight; its effort limit is 5",
    fix: "Raise `<limit effort>` to the actuator's real rating, or check the link masses.",
};

pub static COMPUTED_INERTIA: Rule = Rule {
    code: "D004",
    name: "computed-inertia",
    severity: Severity::Info,
    summary: "A link has no usable <inertial>; articheck computed mass, centre of mass and inertia from its geometry at the density (`--density`, default 1000 kg/m³), exactly for closed meshes and primitives, from the convex hull for open shells (flagged approximate).",
    why: "Every PartNet-Mobility link lacks an <inertial>. Simulators fill the gap each their own way (pybullet: 1 kg and unit inertia; MuJoCo: from the mesh), so the same file moves differently in each.",
    example: "link_1: 3.214 kg computed (exact, closed mesh)",
    fix: "Write the computed values into the URDF: `articheck calibrate --inertia --no-limits model.urdf -o fixed.urdf` (only the <inertial> elements change; without `--no-limits` the limits are calibrated too).",
};

pub static IMPLAUSIBLE_MASS: Rule = Rule {
    code: "D005",
    name: "implausible-mass",
    severity: Severity::Warning,
    summary: "A declared mass implies a density no material has (below 5 or above 25,000 kg/m³) for the link's geometry.",
    why: "A mass 100× off (grams written as kilograms, a placeholder of 1) makes the dynamics of the whole chain wrong, and adjacent mass ratios stiff for the solver.",
    example: "a 0.5 m cabinet door declared 500 kg (implied density 100,000 kg/m³)",
    fix: "Correct the <mass>, or recompute it from the geometry (`--density`).",
};

pub static COM_OUTSIDE: Rule = Rule {
    code: "D006",
    name: "com-outside-geometry",
    severity: Severity::Warning,
    summary: "A declared centre of mass lies outside the bounds of the link's own geometry.",
    why: "No distribution of matter inside the geometry has such a centre of mass: the inertial frame is usually in the wrong frame (the parent's, or the mesh's origin), so a door swings wrongly.",
    example: "<inertial><origin xyz=\"0.8 0 0\"/> on a 0.4 m wide door",
    fix: "Express the <inertial> origin in the link frame, or recompute it.",
};

pub static IMPORTER_NOTE: Rule = Rule {
    code: "D007",
    name: "importer-departs",
    severity: Severity::Info,
    summary: "A common simulator's URDF importer will treat this link differently from the file's intent.",
    why: "pybullet 3.2.7 gives a link without <inertial> mass 1 and inertia diag(1, 1, 1), and without URDF_USE_INERTIA_FROM_FILE recomputes inertia from the collision shapes (a compound pendulum's period came out 9 % short); MuJoCo 4.0.1 computes inertia from meshes (4.475 kg for a 4.32 kg L-prism; 19.25 kg for an open-shell box).",
    example: "pybullet will give `link_3` mass 1 kg and unit inertia (no <inertial>)",
    fix: "Write explicit <inertial> elements, and load with URDF_USE_INERTIA_FROM_FILE in pybullet.",
};

pub static MASS_RATIO: Rule = Rule {
    code: "D008",
    name: "adjacent-mass-ratio",
    severity: Severity::Warning,
    summary: "Two links joined by a movable joint differ in mass by more than 100:1.",
    why: "Iterative solvers (PGS in PyBullet, rapier and PhysX; MuJoCo's too) converge slowly on large mass ratios across a constraint: chains jitter, stretch or explode. PhysX and MuJoCo documentation both advise keeping ratios small.",
    example: "a 20 kg base carrying a 0.05 kg knob on a revolute joint (400:1)",
    fix: "Give light links a realistic mass or weld them (fixed joint) to their parent.",
};

pub static INERTIA_RATIO: Rule = Rule {
    code: "D009",
    name: "inertia-eigen-ratio",
    severity: Severity::Warning,
    summary: "A link's principal moments of inertia differ by more than 1000:1.",
    why: "Such a tensor (a needle or a sheet) makes the rotational dynamics stiff: explicit integrators in Bullet and MuJoCo need tiny time steps or blow up, and MuJoCo warns about it. Usually a units mistake or a placeholder tensor.",
    example: "ixx=1 iyy=1 izz=0.0001",
    fix: "Recompute the inertia from the geometry; add thickness to sheet-like parts.",
};

pub static REACH_SHORT: Rule = Rule {
    code: "D010",
    name: "reach-short",
    severity: Severity::Warning,
    summary: "Driven by its position motor toward a limit (the others held), a joint stops short of it: stopped by a contact (the pair named), its effort limit, or its velocity limit. Reported when the sweep did not run (with the sweep, D011 says whether the stop is geometry's).",
    why: "A controller or a benchmark that commands the joint to its limit in a simulator will not get there: a gripper that cannot close, a door that opens only half way. The cause decides the fix. Effort: gravity's static torque at the stopping pose takes the motor's whole effort (the motor is capped at `effort`, as simulators cap actuators). Velocity: the target, ramped at `velocity` as position controllers do, had not arrived when the leg's time (2 s, `--reach-seconds`) ran out.",
    example: "`shoulder` stops at 0.52 rad of 1.57 (upper): effort limit 2.45 N·m",
    fix: "Raise `effort` or `velocity` to the actuator's rating, or move the part in contact; `articheck check --simulate` also compares with the sweep.",
};

pub static REACH_SHORT_OF_FREE: Rule = Rule {
    code: "D011",
    name: "reach-short-of-free",
    severity: Severity::Warning,
    summary: "The kinematic sweep finds a direction free up to a value the dynamics cannot reach: driven by its motor, the joint stops short of the sweep's free bound (or its limit, when nearer).",
    why: "The sweep moves one joint through geometry with nothing else moving; the simulator has gravity, capped actuators and convex colliders. A direction free in the sweep but unreachable in simulation is stopped by the effort or velocity limit, or by a contact only the simulator's colliders have (a hull or decomposition part larger than the mesh; see `dynamics.colliders`).",
    example: "`joint_1` is free to 1.57 rad (upper) but stops at 0.90: contact `link_1`–`link_0`",
    fix: "As the cause says: raise `effort`/`velocity`, or check the colliders' fit of the pair named (`--decompose-resolution`).",
};

pub static ALL: &[&Rule] = &[
    &SETTLE_EXPLODED,
    &SETTLE_DRIFT,
    &HOLD_EFFORT,
    &COMPUTED_INERTIA,
    &IMPLAUSIBLE_MASS,
    &COM_OUTSIDE,
    &IMPORTER_NOTE,
    &MASS_RATIO,
    &INERTIA_RATIO,
    &REACH_SHORT,
    &REACH_SHORT_OF_FREE,
];

fn unit(rotational: bool) -> &'static str {
    if rotational { "N·m" } else { "N" }
}

pub fn diagnostics(asset: &Asset, d: &Dynamics) -> Vec<Diagnostic> {
    let mut sink = Sink::new(asset);
    let robot = asset.robot.as_ref();
    let link_span =
        |name: &str| robot.and_then(|r| r.links.iter().find(|l| l.name == name).map(|l| l.span));
    let joint_span =
        |name: &str| robot.and_then(|r| r.joints.iter().find(|j| j.name == name).map(|j| j.span));
    if let Some(s) = &d.settle {
        if s.exploded {
            let cause = match s.pairs.first() {
                Some(p) => format!(
                    "; links `{}` and `{}` interpenetrate by {:.4} m at rest{}",
                    p.links[0],
                    p.links[1],
                    p.depth,
                    match p.in_rest_contacts {
                        Some(true) => " (also a sweep rest contact)",
                        Some(false) => " (not among the sweep's rest contacts)",
                        None => "",
                    }
                ),
                None if s.non_finite => "; the state became non-finite".to_string(),
                None => match s.peak_contacts.first() {
                    // No deep overlap at rest: name what the fastest link was touching
                    // when it peaked, the likeliest thrower.
                    Some(p) => format!(
                        "; no pair overlaps deeply at rest; at its peak it touched: `{}`–`{}` ({:.4} m deep)",
                        p.links[0], p.links[1], p.depth
                    ),
                    None => String::new(),
                },
            };
            let subject = match s.pairs.first() {
                Some(p) => Subject::LinkPair(p.links[0].clone(), p.links[1].clone()),
                None => Subject::Robot,
            };
            sink.emit(
                &SETTLE_EXPLODED,
                subject,
                None,
                format!(
                    "the asset explodes in the settle test: peak speed {:.3} m/s{} (threshold {:.3} m/s), {:.3} rad/s (threshold {:.3}), energy growth {:.4} J (threshold {:.4}){cause}",
                    s.peak_speed.linear,
                    s.peak_speed.link.as_ref().map(|l| format!(" on `{l}`")).unwrap_or_default(),
                    s.threshold.linear,
                    s.peak_speed.angular,
                    s.threshold.angular,
                    s.energy_growth,
                    s.threshold.energy,
                ),
                None,
            );
        } else if let Some(j) = &s.max_drift.joint
            && s.max_drift.value > s.drift_allowance
        {
            sink.emit(
                &SETTLE_DRIFT,
                Subject::Joint(j.clone()),
                joint_span(j),
                format!(
                    "`{j}` drifts {:.4} from the reference while held for {} s (allowed {:.4})",
                    s.max_drift.value, s.duration, s.drift_allowance
                ),
                None,
            );
        }
    }
    for r in &d.reach {
        let Some(by) = r.stopped_by else { continue };
        let rule = if r.short_of_free {
            &REACH_SHORT_OF_FREE
        } else if r.sweep_free.is_some() {
            // Short of the limit but not of the free bound: the sweep's own C codes
            // already say what the geometry stops.
            continue;
        } else {
            &REACH_SHORT
        };
        let cause = match (by, &r.pair) {
            (super::reach::StoppedBy::Contact, Some(p)) => {
                format!("contact `{}`–`{}`", p[0], p[1])
            }
            (super::reach::StoppedBy::Contact, None) => "a contact".to_string(),
            (super::reach::StoppedBy::Effort, _) => "its effort limit".to_string(),
            (super::reach::StoppedBy::Velocity, _) => "its velocity limit".to_string(),
            (super::reach::StoppedBy::Unknown, _) => {
                "no contact, effort or velocity limit (slow or held by friction)".to_string()
            }
        };
        let free = match r.sweep_free {
            Some(f) if r.short_of_free => format!(" although the sweep finds it free to {f:.4}"),
            _ => String::new(),
        };
        sink.emit(
            rule,
            Subject::Joint(r.joint.clone()),
            joint_span(&r.joint),
            format!(
                "`{}` driven to its {} limit {:.4} stops at {:.4}{free}: stopped by {cause}",
                r.joint, r.direction, r.target, r.reached
            ),
            None,
        );
    }
    for h in &d.hold {
        if h.ok == Some(false) {
            let rot = d.rotational.contains(&h.joint);
            sink.emit(
                &HOLD_EFFORT,
                Subject::Joint(h.joint.clone()),
                joint_span(&h.joint),
                format!(
                    "`{}` needs {:.4} {u} to hold the pose against gravity; its effort limit is {}",
                    h.joint,
                    h.required.abs(),
                    h.effort.unwrap_or(0.0),
                    u = unit(rot)
                ),
                None,
            );
        }
    }
    for m in &d.mass_properties {
        if m.source == Source::Computed && !d.roots.contains(&m.link) {
            let how = if m.approximate {
                format!(
                    "approximate: {} open mesh(es) replaced by their convex hull",
                    m.hulled_meshes
                )
            } else {
                "exact".to_string()
            };
            sink.emit(
                &COMPUTED_INERTIA,
                Subject::Link(m.link.clone()),
                link_span(&m.link),
                format!(
                    "`{}` has no usable <inertial>: computed {:.4} kg at {} kg/m³ from its geometry ({how})",
                    m.link, m.mass, d.density
                ),
                None,
            );
        }
        if let Some(rho) = inertial::implausible_density(m) {
            sink.emit(
                &IMPLAUSIBLE_MASS,
                Subject::Link(m.link.clone()),
                link_span(&m.link),
                format!(
                    "`{}` declares {} kg for {:.4e} m³ of geometry: {:.1} kg/m³",
                    m.link,
                    m.mass,
                    m.geometry.as_ref().map_or(0.0, |g| g.volume),
                    rho
                ),
                None,
            );
        }
        if let Some(out) = inertial::com_outside_geometry(m) {
            sink.emit(
                &COM_OUTSIDE,
                Subject::Link(m.link.clone()),
                link_span(&m.link),
                format!(
                    "`{}`'s declared centre of mass ({:.4}, {:.4}, {:.4}) lies {:.4} m outside its geometry's bounds",
                    m.link, m.com[0], m.com[1], m.com[2], out
                ),
                None,
            );
        }
        if m.mass > 0.0 {
            let p = m.props.principal_moments();
            if p[0] > 0.0 && p[2] / p[0] > 1000.0 {
                sink.emit(
                    &INERTIA_RATIO,
                    Subject::Link(m.link.clone()),
                    link_span(&m.link),
                    format!(
                        "`{}`'s principal moments {:.3e}, {:.3e}, {:.3e} span {:.0}:1 (> 1000:1)",
                        m.link,
                        p[0],
                        p[1],
                        p[2],
                        p[2] / p[0]
                    ),
                    None,
                );
            }
        }
    }
    for r in &d.mass_ratios {
        sink.emit(
            &MASS_RATIO,
            Subject::LinkPair(r.links[0].clone(), r.links[1].clone()),
            joint_span(&r.joint),
            format!(
                "`{}` ({:.4} kg) and `{}` ({:.4} kg), joined by `{}`, differ {:.0}:1 (> 100:1)",
                r.links[0], r.masses[0], r.links[1], r.masses[1], r.joint, r.ratio
            ),
            None,
        );
    }
    for n in &d.importers {
        sink.emit(
            &IMPORTER_NOTE,
            Subject::Link(n.link.clone()),
            link_span(&n.link),
            n.note.clone(),
            None,
        );
    }
    sink.diagnostics
}
