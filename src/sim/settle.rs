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

/// The explosion threshold. A body that falls freely through the asset's own size
/// reaches `sqrt(2 g D)`; a held asset that moves faster than that was thrown, not
/// dropped. Angular: a twentieth of the diagonal turning at that surface speed.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Threshold {
    pub linear: f64,
    pub angular: f64,
}

impl Threshold {
    pub fn for_diagonal(diagonal: f64, g: f64) -> Threshold {
        let linear = (2.0 * g * diagonal).sqrt();
        Threshold {
            linear,
            angular: linear / (diagonal / 20.0),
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
    pub joint: Option<String>,
    /// rad or m: the largest |q(t) − q(0)| of a held joint.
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
    /// J: the largest rise of kinetic + potential energy over its start value. Held
    /// joints only dissipate, so growth is energy the solver created.
    pub energy_growth: f64,
    pub exploded: bool,
    pub non_finite: bool,
    pub threshold: Threshold,
    pub pairs: Vec<RestPair>,
    /// Simulated seconds per wall-clock second.
    pub realtime_factor: f64,
    /// q(t) of every simulated joint, for the HTML plot.
    #[serde(skip)]
    pub trace: super::run::Trace,
}

/// Penetrating collider pairs before the first step, deepest first, one per link pair.
pub fn rest_pairs(model: &mut SimModel, depth_floor: f64) -> Vec<RestPair> {
    model.world.detect_collisions(&(), &());
    let mut best: std::collections::BTreeMap<(usize, usize), f64> = Default::default();
    for pair in model.world.narrow_phase.contact_pairs() {
        let (Some(&a), Some(&b)) = (
            model.collider_link.get(&pair.collider1),
            model.collider_link.get(&pair.collider2),
        ) else {
            continue;
        };
        let Some((_, c)) = pair.find_deepest_contact() else {
            continue;
        };
        let depth = -(c.dist as f64);
        if depth > depth_floor {
            let key = (a.min(b), a.max(b));
            let e = best.entry(key).or_insert(0.0);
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
    let threshold = Threshold::for_diagonal(model.diagonal, model.gravity);
    // Deeper than a thousandth of the asset, or a millimetre: not a resting touch.
    let pairs = rest_pairs(model, (1e-3 * model.diagonal).max(1e-3));
    let steps = (options.duration * options.rate).round().max(1.0) as usize;
    let start = model.joint_values();
    let e0 = model.energy();
    let mut trace = super::run::Trace::new(model);
    trace.push(0.0, &start);
    let (mut peak_lin, mut peak_ang, mut peak_link) = (0.0f64, 0.0f64, None);
    let mut drift = Drift {
        joint: None,
        value: 0.0,
    };
    let mut energy_growth = 0.0f64;
    let mut non_finite = false;
    let t0 = Instant::now();
    for step in 1..=steps {
        model.world.step();
        for b in &model.bodies {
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
            }
            peak_ang = peak_ang.max(w);
        }
        let q = model.joint_values();
        for (ji, (now, then)) in q.iter().zip(&start).enumerate() {
            let d = (now - then).abs();
            if d.is_nan() && !then.is_nan() {
                non_finite = true;
            } else if d > drift.value {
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
        trace.push(step as f64 * dt, &q);
        if non_finite {
            break;
        }
    }
    let wall = t0.elapsed().as_secs_f64();
    let exploded = non_finite || peak_lin > threshold.linear || peak_ang > threshold.angular;
    Settle {
        duration: options.duration,
        dt,
        peak_speed: PeakSpeed {
            linear: peak_lin,
            angular: peak_ang,
            link: peak_link,
        },
        max_drift: drift,
        energy_growth,
        exploded,
        non_finite,
        threshold,
        pairs,
        realtime_factor: if wall > 0.0 {
            options.duration / wall
        } else {
            f64::INFINITY
        },
        trace,
    }
}
