//! Settle: gravity on, every joint held at the reference by a stiff position motor,
//! a few seconds of simulation. A sound asset barely moves; one that interpenetrates
//! at rest, or whose inertia the solver cannot handle, flies apart.

use super::build::SimModel;
use serde::Serialize;
use std::time::Instant;

#[derive(Clone, Debug)]
pub struct SettleOptions {
    pub duration: f64,
    /// Steps per second.
    pub rate: f64,
}

impl Default for SettleOptions {
    fn default() -> SettleOptions {
        SettleOptions {
            duration: 2.0,
            rate: 240.0,
        }
    }
}

/// The explosion threshold. A body that falls freely through the asset's own size D
/// reaches `sqrt(2 g D)`; a held asset that moves faster than that was thrown, not
/// dropped. Angular: a twentieth of the diagonal turning at that surface speed.
/// Energy: motors and damping only dissipate, so kinetic + potential energy rising by
/// more than 0.1 % of `M g D` (lifting the whole asset by its own size) is energy the
/// solver injected, in practice by pushing interpenetrating links apart.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Threshold {
    pub linear: f64,
    pub angular: f64,
    /// J.
    pub energy: f64,
}

impl Threshold {
    pub fn new(diagonal: f64, mass: f64, g: f64) -> Threshold {
        let linear = (2.0 * g * diagonal).sqrt();
        Threshold {
            linear,
            angular: linear / (diagonal / 20.0),
            energy: 1e-3 * mass * g * diagonal,
        }
    }
}

#[derive(Clone, Debug, Serialize)]
pub struct PeakSpeed {
    /// m/s, the fastest centre of mass of any link.
    pub linear: f64,
    /// rad/s.
    pub angular: f64,
    /// The link that moved fastest (linearly), if any moved.
    pub link: Option<String>,
}

#[derive(Clone, Debug, Serialize)]
pub struct Drift {
    /// The joint that drifted most for its allowance.
    pub joint: Option<String>,
    /// rad or m: its largest |q(t) − q(0)|.
    pub value: f64,
}

/// Two links whose colliders interpenetrate at the start.
#[derive(Clone, Debug, Serialize)]
pub struct RestPair {
    pub links: [String; 2],
    /// Deepest penetration of their colliders (m).
    pub depth: f64,
    /// Whether the sweep also found the pair touching or overlapping at rest; `None`
    /// when the sweep did not run.
    pub in_rest_contacts: Option<bool>,
}

#[derive(Clone, Debug, Serialize)]
pub struct Settle {
    pub duration: f64,
    pub dt: f64,
    pub peak_speed: PeakSpeed,
    pub max_drift: Drift,
    /// The drift allowed for that joint: 1 % of its range, at least 0.01 rad (or 1 %
    /// of the asset's diagonal for a prismatic joint).
    pub drift_allowance: f64,
    /// J: the largest rise of kinetic + potential energy over its start value. Held
    /// joints only dissipate, so growth is energy the solver created.
    pub energy_growth: f64,
    pub exploded: bool,
    pub non_finite: bool,
    pub threshold: Threshold,
    pub pairs: Vec<RestPair>,
    /// The link pairs in contact with the fastest link when it reached its peak speed
    /// (deepest first; `depth` < 0 is a gap within rapier's contact prediction): what
    /// threw it, when no pair overlaps deeply at rest (a shallow overlap the solver
    /// amplifies, a link pushed by a neighbour's motor).
    pub peak_contacts: Vec<RestPair>,
    /// Simulated seconds per wall-clock second.
    pub realtime_factor: f64,
    /// Per simulated joint, its drift q(t) − q(0), for the HTML report's plots.
    #[serde(skip)]
    pub drift: Vec<DriftSeries>,
}

/// One joint's drift during the settle.
#[derive(Clone, Debug)]
pub struct DriftSeries {
    pub joint: String,
    pub rotational: bool,
    /// Its drift allowance (rad or m).
    pub allowance: f64,
    pub series: super::series::Series,
}

/// Penetrating collider pairs in the narrow phase, deepest first, one per link pair.
/// Read after the first step: rapier detects contacts at the start of a step, so
/// they are the start pose's. (Running the collision pipeline on its own before the
/// first step consumes rapier's change tracking and leaves the bodies unsimulated.)
pub fn rest_pairs(model: &SimModel, depth_floor: f64) -> Vec<RestPair> {
    contact_pairs(model, depth_floor, |_, _| true)
}

/// Contact pairs deeper than `depth_floor` (negative: a gap within rapier's contact
/// prediction), one per link pair, deepest first; only those between bodies (by
/// index) that `between` accepts.
pub(super) fn contact_pairs(
    model: &SimModel,
    depth_floor: f64,
    between: impl Fn(usize, usize) -> bool,
) -> Vec<RestPair> {
    let mut best: std::collections::BTreeMap<(usize, usize), f64> = Default::default();
    for pair in model.world.narrow_phase.contact_pairs() {
        let (c1, c2) = (pair.collider1, pair.collider2);
        let (Some(&a), Some(&b), Some(&b1), Some(&b2)) = (
            model.collider_link.get(&c1),
            model.collider_link.get(&c2),
            model.collider_body.get(&c1),
            model.collider_body.get(&c2),
        ) else {
            continue;
        };
        if !between(b1, b2) {
            continue;
        }
        let Some((_, c)) = pair.find_deepest_contact() else {
            continue;
        };
        let depth = -(c.dist as f64);
        if depth > depth_floor {
            let key = (a.min(b), a.max(b));
            let e = best.entry(key).or_insert(f64::NEG_INFINITY);
            *e = e.max(depth);
        }
    }
    let mut out: Vec<RestPair> = best
        .into_iter()
        .map(|((a, b), depth)| RestPair {
            links: [model.link_names[a].clone(), model.link_names[b].clone()],
            depth,
            in_rest_contacts: None,
        })
        .collect();
    out.sort_by(|x, y| y.depth.total_cmp(&x.depth));
    out
}

pub fn settle(model: &mut SimModel, options: &SettleOptions) -> Settle {
    let dt = 1.0 / options.rate;
    model.world.integration_parameters.dt = dt as f32;
    let moving_mass: f64 = model
        .bodies
        .iter()
        .filter(|b| {
            model
                .world
                .bodies
                .get(b.handle)
                .is_some_and(|rb| rb.is_dynamic())
        })
        .map(|b| b.mass)
        .sum();
    let threshold = Threshold::new(model.diagonal, moving_mass, model.gravity);
    let steps = (options.duration * options.rate).round().max(1.0) as usize;
    let start = model.joint_values();
    let e0 = model.energy();
    let (mut peak_lin, mut peak_ang, mut peak_link) = (0.0f64, 0.0f64, None);
    let mut drift = Drift {
        joint: None,
        value: 0.0,
    };
    let allowance: Vec<f64> = model
        .joints
        .iter()
        .map(|j| {
            j.as_ref().map_or(f64::INFINITY, |j| {
                let floor = if j.rotational {
                    0.01
                } else {
                    0.01 * model.diagonal
                };
                let range = j.limits.map_or(0.0, |(lo, hi)| hi - lo);
                (0.01 * range).max(floor)
            })
        })
        .collect();
    let mut series: Vec<DriftSeries> = model
        .joints
        .iter()
        .flatten()
        .map(|j| DriftSeries {
            joint: j.name.clone(),
            rotational: j.rotational,
            allowance: allowance[j.joint],
            series: Default::default(),
        })
        .collect();
    let simulated: Vec<usize> = model.joints.iter().flatten().map(|j| j.joint).collect();
    for s in &mut series {
        s.series.push(0.0, 0.0);
    }
    let mut drift_allowance = allowance.iter().copied().fold(f64::INFINITY, f64::min);
    let mut worst = 0.0f64;
    let mut energy_growth = 0.0f64;
    let mut non_finite = false;
    let t0 = Instant::now();
    let mut pairs = Vec::new();
    let mut peak_contacts = Vec::new();
    for step in 1..=steps {
        model.world.step();
        if step == 1 {
            // Deeper than a thousandth of the asset, or a millimetre: not a resting touch.
            pairs = rest_pairs(model, (1e-3 * model.diagonal).max(1e-3));
        }
        let mut new_peak = None;
        for (bi, b) in model.bodies.iter().enumerate() {
            let Some(rb) = model.world.bodies.get(b.handle) else {
                continue;
            };
            let (v, w) = (rb.linvel().length() as f64, rb.angvel().length() as f64);
            if !v.is_finite() || !w.is_finite() || !rb.translation().is_finite() {
                non_finite = true;
                continue;
            }
            if v > peak_lin {
                peak_lin = v;
                peak_link = Some(model.link_names[b.link].clone());
                new_peak = Some(bi);
            }
            peak_ang = peak_ang.max(w);
        }
        if let Some(bi) = new_peak {
            peak_contacts = contact_pairs(model, f64::NEG_INFINITY, |a, b| a == bi || b == bi);
        }
        let q = model.joint_values();
        for (ji, (now, then)) in q.iter().zip(&start).enumerate() {
            let d = (now - then).abs();
            if d.is_nan() && !then.is_nan() {
                non_finite = true;
            } else if d / allowance[ji] > worst {
                worst = d / allowance[ji];
                drift_allowance = allowance[ji];
                drift = Drift {
                    joint: model.joints[ji].as_ref().map(|j| j.name.clone()),
                    value: d,
                };
            }
        }
        let e = model.energy();
        if e.is_finite() {
            energy_growth = energy_growth.max(e - e0);
        } else {
            non_finite = true;
        }
        for (s, &ji) in series.iter_mut().zip(&simulated) {
            s.series.push(step as f64 * dt, q[ji] - start[ji]);
        }
        if non_finite {
            break;
        }
    }
    let wall = t0.elapsed().as_secs_f64();
    let exploded = non_finite
        || peak_lin > threshold.linear
        || peak_ang > threshold.angular
        || energy_growth > threshold.energy;
    Settle {
        duration: options.duration,
        dt,
        peak_speed: PeakSpeed {
            linear: peak_lin,
            angular: peak_ang,
            link: peak_link,
        },
        max_drift: drift,
        drift_allowance: if drift_allowance.is_finite() {
            drift_allowance
        } else {
            0.0
        },
        energy_growth,
        exploded,
        non_finite,
        threshold,
        pairs,
        peak_contacts,
        realtime_factor: if wall > 0.0 {
            options.duration / wall
        } else {
            f64::INFINITY
        },
        drift: series,
    }
}
