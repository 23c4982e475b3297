//! Reach: each movable joint in turn driven by its position motor from the reference
//! to each limit and back, the others held, in the settled model. What stops a joint
//! short is told apart: a contact (the pair named), the effort limit (gravity's static
//! torque at the stopping pose takes the capped motor's whole effort), or the velocity
//! limit (the motor's target, ramped at the declared velocity, had not arrived yet).

use super::build::SimModel;
use super::mass::MassProperties;
use crate::model::Kinematics;
use serde::Serialize;

#[derive(Clone, Debug)]
pub struct ReachOptions {
    /// Seconds allowed for each leg (to a limit, and back).
    pub seconds: f64,
}

impl Default for ReachOptions {
    fn default() -> ReachOptions {
        ReachOptions { seconds: 2.0 }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum StoppedBy {
    Contact,
    Effort,
    Velocity,
    /// Short of the target for none of the above (slow convergence, friction).
    Unknown,
}

#[derive(Clone, Debug, Serialize)]
pub struct Reach {
    pub joint: String,
    /// `lower` or `upper`.
    pub direction: &'static str,
    /// The limit driven to (rad or m).
    pub target: f64,
    /// The farthest the joint got toward the target during the leg. (Its value when
    /// the time ran out would be arbitrary: a motor capped at its effort does not damp,
    /// so a stalled arm swings about its stall angle.)
    pub reached: f64,
    /// Seconds from the start of the leg to within `tolerance` of the target; null
    /// when it never got there.
    pub time: Option<f64>,
    /// Null when the target was reached.
    pub stopped_by: Option<StoppedBy>,
    /// With `contact`: the pair touching when it stopped.
    pub pair: Option<[String; 2]>,
    /// The value after driving back to the reference.
    pub back: f64,
    /// 1 % of the range, at least 0.01 rad (or 0.2 % of the asset's diagonal).
    pub tolerance: f64,
    /// The sweep's free bound in this direction, when the sweep ran.
    pub sweep_free: Option<f64>,
    /// The dynamics stopped more than `tolerance` short of the sweep's free bound: a
    /// kinematically free direction the simulator cannot reach.
    pub short_of_free: bool,
}

/// One driven joint's q(t) through its legs (to the lower limit and back, to the
/// upper and back), for the HTML report's plots.
#[derive(Clone, Debug)]
pub struct ReachTrace {
    pub joint: String,
    pub rotational: bool,
    /// The limits driven to.
    pub limits: (f64, f64),
    /// The sweep's free interval, when the sweep ran.
    pub sweep_free: Option<[f64; 2]>,
    pub series: super::series::Series,
    /// Seconds since the joint's first leg began.
    t: f64,
}

impl ReachTrace {
    fn record(&mut self, dt: f64, q: f64) {
        self.t += dt;
        self.series.push(self.t, q);
    }
}

/// What the reach test needs of the asset besides the model.
pub struct ReachContext<'a> {
    pub kin: &'a Kinematics,
    /// Per link, in the link frame.
    pub masses: &'a [MassProperties],
    /// Per joint index, the start values (followers resolved).
    pub start: &'a [f64],
    /// The sweep's free interval per joint name.
    pub sweep_free: &'a [(String, [f64; 2])],
    pub motor_hz: f64,
    pub motor_damping_ratio: f64,
}

/// Runs every leg; stops early (returning what it has) if the state goes non-finite.
/// Also returns each driven joint's q(t).
pub fn reach(
    model: &mut SimModel,
    cx: &ReachContext,
    options: &ReachOptions,
) -> (Vec<Reach>, Vec<ReachTrace>) {
    let legs: Vec<usize> = model
        .joints
        .iter()
        .flatten()
        .filter(|j| !j.follower && j.limits.is_some())
        .map(|j| j.joint)
        .collect();
    let mut out = Vec::new();
    let mut traces = Vec::new();
    for ji in legs {
        let j = model.joints[ji].as_ref().expect("listed above");
        let (name, rotational, reference) = (j.name.clone(), j.rotational, j.reference);
        let (lo, hi) = j.limits.expect("filtered");
        let (velocity, effort, child_body) = (j.velocity, j.effort, j.child_body);
        let floor = if rotational {
            0.01
        } else {
            0.002 * model.diagonal
        };
        let tolerance = (0.01 * (hi - lo)).max(floor);
        let moving = moving_bodies(model, cx.kin, child_body);
        let free = cx
            .sweep_free
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, f)| *f);
        traces.push(ReachTrace {
            joint: name.clone(),
            rotational,
            limits: (lo, hi),
            sweep_free: free,
            series: Default::default(),
            t: 0.0,
        });
        let trace = traces.last_mut().expect("just pushed");
        trace.series.push(0.0, model.joint_values()[ji]);
        for (direction, target) in [("lower", lo), ("upper", hi)] {
            let there = drive(
                model, ji, target, velocity, tolerance, &moving, options, cx, trace,
            );
            let Some(there) = there else {
                return (out, traces);
            };
            let contact = if there.time.is_none() {
                // What it touched where it got farthest (a part pushed back by a
                // contact may have left it by the end of the leg).
                there.contact.clone().or_else(|| touching(model, &moving))
            } else {
                None
            };
            let stopped_by = if there.time.is_some() {
                None
            } else if there.ramping {
                Some(StoppedBy::Velocity)
            } else if contact.is_some() {
                Some(StoppedBy::Contact)
            } else if effort.is_some_and(|e| {
                // A capped motor stuck against gravity carries its whole effort.
                // At the farthest point it turned back with the motor still pushing.
                static_load(model, cx, ji, there.farthest).is_some_and(|t| t.abs() >= 0.9 * e)
            }) {
                Some(StoppedBy::Effort)
            } else {
                Some(StoppedBy::Unknown)
            };
            let pair = contact.filter(|_| stopped_by == Some(StoppedBy::Contact));
            let back = drive(
                model, ji, reference, velocity, tolerance, &moving, options, cx, trace,
            );
            let Some(back) = back else {
                return (out, traces);
            };
            let sweep_free = free.map(|f| if direction == "lower" { f[0] } else { f[1] });
            // Short of the sweep's free bound (or of the limit, when that is nearer).
            let short_of_free = sweep_free.is_some_and(|f| {
                let goal = if direction == "lower" {
                    f.max(target)
                } else {
                    f.min(target)
                };
                (there.farthest - goal).abs() > tolerance
                    && if direction == "lower" {
                        there.farthest > goal
                    } else {
                        there.farthest < goal
                    }
            });
            out.push(Reach {
                joint: name.clone(),
                direction,
                target,
                reached: there.farthest,
                time: there.time,
                stopped_by,
                pair,
                back: back.q,
                tolerance,
                sweep_free,
                short_of_free,
            });
        }
        // Hold the joint at its reference again for the next one.
        model.set_motor(ji, Some(reference), cx.motor_hz, cx.motor_damping_ratio);
    }
    (out, traces)
}

struct Leg {
    /// At the end of the leg.
    q: f64,
    /// The farthest toward the goal.
    farthest: f64,
    /// The pair touching when it was farthest.
    contact: Option<[String; 2]>,
    time: Option<f64>,
    /// The ramped target had not reached the goal when the leg ended.
    ramping: bool,
}

/// Drives joint `ji` to `goal` for at most the leg's time: the motor's target moves
/// toward it at the declared velocity (at once without one). Ends early once the
/// joint is within `tolerance` and at rest, or has stood still for 0.1 s after the
/// target arrived (stuck). `None` on a non-finite state. Each step's value goes to
/// `trace`.
#[allow(clippy::too_many_arguments)]
fn drive(
    model: &mut SimModel,
    ji: usize,
    goal: f64,
    velocity: Option<f64>,
    tolerance: f64,
    moving: &[usize],
    options: &ReachOptions,
    cx: &ReachContext,
    trace: &mut ReachTrace,
) -> Option<Leg> {
    let dt = model.world.integration_parameters.dt as f64;
    let steps = (options.seconds / dt).round().max(1.0) as usize;
    let start = model.joint_values()[ji];
    let mut q_prev = start;
    let mut farthest = start;
    let mut contact = None;
    let mut time = None;
    let mut still = 0usize;
    let window = (0.1 / dt).round().max(1.0) as usize;
    let mut ramping = true;
    for step in 1..=steps {
        let t = step as f64 * dt;
        let target = match velocity {
            Some(v) => {
                let d = goal - start;
                start + d.signum() * (v * t).min(d.abs())
            }
            None => goal,
        };
        ramping = (target - goal).abs() > 1e-12;
        model.set_motor(ji, Some(target), cx.motor_hz, cx.motor_damping_ratio);
        model.world.step();
        let q = model.joint_values()[ji];
        if !q.is_finite() {
            return None;
        }
        trace.record(dt, q);
        if (q - farthest) * (goal - start) > 0.0 {
            farthest = q;
            // Cheap beside the step: one pass over the narrow phase's pairs.
            contact = touching(model, moving);
        }
        let within = (q - goal).abs() <= tolerance;
        if within && time.is_none() {
            time = Some(t);
        }
        // At rest: moving less than a tenth of the tolerance per 0.1 s.
        if (q - q_prev).abs() * window as f64 <= 0.1 * tolerance {
            still += 1;
        } else {
            still = 0;
        }
        q_prev = q;
        if !ramping && still >= window && (within || time.is_none()) {
            break;
        }
    }
    let q = model.joint_values()[ji];
    let within = (q - goal).abs() <= tolerance;
    Some(Leg {
        q,
        farthest,
        contact,
        time: if within { time } else { None },
        ramping: ramping && !within,
    })
}

/// Bodies carrying the links downstream of body `child`'s link.
fn moving_bodies(model: &SimModel, kin: &Kinematics, child: usize) -> Vec<usize> {
    let mut inside = vec![false; kin.link_names.len()];
    inside[model.bodies[child].link] = true;
    for &ji in &kin.order {
        if let Some(j) = &kin.joints[ji]
            && inside[j.parent]
        {
            inside[j.child] = true;
        }
    }
    (0..model.bodies.len())
        .filter(|&b| model.bodies[b].links.iter().any(|&l| inside[l]))
        .collect()
}

/// The deepest pair touching (within 1 mm) between a moving body and one that is not.
fn touching(model: &SimModel, moving: &[usize]) -> Option<[String; 2]> {
    let across = |a, b| moving.contains(&a) != moving.contains(&b);
    super::settle::contact_pairs(model, -1e-3, across)
        .into_iter()
        .next()
        .map(|p| p.links)
}

/// Gravity's static load on joint `ji` with it at `q` and every other joint where it
/// stands in the simulation (start values where the simulation has none).
fn static_load(model: &SimModel, cx: &ReachContext, ji: usize, q: f64) -> Option<f64> {
    let now = model.joint_values();
    let mut values: Vec<f64> = cx
        .start
        .iter()
        .zip(&now)
        .map(|(&s, &n)| if n.is_finite() { n } else { s })
        .collect();
    values[ji] = q;
    let g = glam::DVec3::new(0.0, 0.0, -model.gravity);
    let efforts = vec![None; values.len()];
    let name = &model.joints[ji].as_ref()?.name;
    super::hold::static_torques(cx.kin, cx.masses, &values, g, &efforts)
        .into_iter()
        .find(|h| &h.joint == name)
        .map(|h| h.required)
}
