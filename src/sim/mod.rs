//! Will it simulate? The asset as a rapier multibody under gravity, plus the exact
//! statics and mass properties a simulator will use.
//!
//! A folder per concept: [`mass`] (solids' mass properties), [`inertial`] (what each
//! link gets), [`hold`] (static torques), [`build`] (the rapier multibody),
//! [`settle`], [`reach`] and [`run`] (simulations; [`series`] keeps their q(t) for plots), [`importers`] (what other simulators do with
//! the file), [`rules`] (the D codes).

pub mod build;
pub mod collider;
pub mod hold;
pub mod importers;
pub mod inertial;
pub mod mass;
pub mod reach;
pub mod rules;
pub mod run;
pub mod series;
pub mod settle;

use crate::model::Asset;
use serde::Serialize;
use std::time::Instant;

#[derive(Clone, Debug)]
pub struct SimOptions {
    /// kg/m³ for links whose mass properties come from their geometry.
    pub density: f64,
    pub build: build::BuildOptions,
    pub settle: settle::SettleOptions,
    /// Joint values (name, rad or m) over the reference, for hold and the settle start.
    pub pose: Vec<(String, f64)>,
    /// Run the settle simulation (hold and mass properties are always computed).
    pub run_settle: bool,
    /// Run the reach test after the settle (`None`: skip it).
    pub reach: Option<reach::ReachOptions>,
}

/// What the sweep found, for the dynamics to be tied to.
#[derive(Clone, Debug, Default)]
pub struct SweepFacts {
    /// Link pairs touching or overlapping at rest.
    pub rest_contacts: Vec<[String; 2]>,
    /// Per joint name, the kinematically free interval.
    pub free: Vec<(String, [f64; 2])>,
}

impl Default for SimOptions {
    fn default() -> SimOptions {
        SimOptions {
            density: inertial::DEFAULT_DENSITY,
            build: build::BuildOptions::default(),
            settle: settle::SettleOptions::default(),
            pose: Vec::new(),
            run_settle: true,
            reach: None,
        }
    }
}

/// Two links joined by a movable joint whose masses differ by more than 100:1.
#[derive(Clone, Debug, Serialize)]
pub struct MassRatio {
    pub joint: String,
    pub links: [String; 2],
    pub masses: [f64; 2],
    pub ratio: f64,
}

#[derive(Clone, Debug, Serialize)]
pub struct DynamicsTiming {
    /// Includes `decompose`.
    pub build: f64,
    /// The convex decompositions of the colliders.
    pub decompose: f64,
    pub settle: f64,
    pub reach: f64,
    pub total: f64,
}

/// The `dynamics` section of the report.
#[derive(Clone, Debug, Serialize)]
pub struct Dynamics {
    pub density: f64,
    pub gravity: f64,
    pub floating: bool,
    pub all_pairs: bool,
    pub settle: Option<settle::Settle>,
    /// Each movable joint driven to each limit and back (empty when not run).
    pub reach: Vec<reach::Reach>,
    /// Why the reach test did not run when asked (the settle exploded).
    pub reach_skipped: Option<String>,
    /// Each driven joint's q(t) during the reach test, for the HTML report.
    #[serde(skip)]
    pub reach_traces: Vec<reach::ReachTrace>,
    pub hold: Vec<hold::Hold>,
    pub mass_properties: Vec<inertial::LinkMass>,
    pub colliders: Vec<build::ColliderFit>,
    pub importers: Vec<importers::ImporterNote>,
    pub mass_ratios: Vec<MassRatio>,
    /// Floating/planar joints and joints with a zero axis: welded in the simulation.
    pub welded_unsupported: Vec<String>,
    pub time_ms: DynamicsTiming,
    #[serde(skip)]
    pub rotational: Vec<String>,
    #[serde(skip)]
    pub roots: Vec<String>,
}

/// Mass properties, hold torques, (unless `run_settle` is off) the settle test and
/// (with `reach`) the reach test. `sweep`: what the sweep found, to say whether an
/// exploding pair is a rest contact and whether a joint reaches its free interval.
pub fn simulate(
    asset: &Asset,
    options: &SimOptions,
    sweep: Option<&SweepFacts>,
) -> Option<Dynamics> {
    let rest_contacts = sweep.map(|s| s.rest_contacts.as_slice());
    let t0 = Instant::now();
    let kin = asset.kinematics.as_ref()?;
    let robot = asset.robot.as_ref()?;
    let masses = inertial::link_masses(asset, options.density);
    let q = start_values(kin, &options.pose);
    let props: Vec<mass::MassProperties> = masses.iter().map(|m| m.props).collect();
    let efforts: Vec<Option<f64>> = robot
        .joints
        .iter()
        // `effort="0"` is how many files mark a passive or unactuated joint (the
        // example-robot-data double pendulum): there is no limit to test against.
        .map(|j| {
            j.limit
                .as_ref()
                .and_then(|l| l.effort)
                .filter(|e| e.is_finite() && *e > 0.0)
        })
        .collect();
    let g = glam::DVec3::new(0.0, 0.0, -hold::GRAVITY);
    let hold = hold::static_torques(kin, &props, &q, g, &efforts);
    let mut model = build::build(asset, kin, &masses, &q, &options.build);
    let t_build = t0.elapsed();
    let settle = options.run_settle.then(|| {
        let mut s = settle::settle(&mut model, &options.settle);
        if let Some(rest) = rest_contacts {
            for p in &mut s.pairs {
                p.in_rest_contacts = Some(rest.iter().any(|r| {
                    (r[0] == p.links[0] && r[1] == p.links[1])
                        || (r[0] == p.links[1] && r[1] == p.links[0])
                }));
            }
        }
        s
    });
    let t_settle = t0.elapsed() - t_build;
    let mut reach_skipped = None;
    let (reach, reach_traces) = match (&options.reach, &settle) {
        (Some(_), Some(s)) if s.exploded => {
            // Driving joints in a model that flew apart measures nothing.
            reach_skipped = Some("the settle test exploded".to_string());
            Default::default()
        }
        (Some(r), Some(_)) => {
            let cx = reach::ReachContext {
                kin,
                masses: &props,
                start: &q,
                sweep_free: sweep.map_or(&[][..], |s| s.free.as_slice()),
                motor_hz: options.build.motor_hz,
                motor_damping_ratio: options.build.motor_damping_ratio,
            };
            reach::reach(&mut model, &cx, r)
        }
        (Some(_), None) => {
            reach_skipped = Some("it runs in the settled model; the settle test was off".into());
            Default::default()
        }
        (None, _) => Default::default(),
    };
    let t_reach = t0.elapsed() - t_build - t_settle;
    let mut mass_ratios = Vec::new();
    for j in model.joints.iter().flatten() {
        let (a, b) = (&model.bodies[j.parent_body], &model.bodies[j.child_body]);
        let parent_static = kin.roots.contains(&a.link) && !options.build.floating;
        let (ma, mb) = (a.mass, b.mass);
        if parent_static || ma <= 0.0 || mb <= 0.0 {
            continue;
        }
        let ratio = ma.max(mb) / ma.min(mb);
        if ratio > 100.0 {
            mass_ratios.push(MassRatio {
                joint: j.name.clone(),
                links: [
                    kin.link_names[a.link].clone(),
                    kin.link_names[b.link].clone(),
                ],
                masses: [ma, mb],
                ratio,
            });
        }
    }
    let ms = |d: std::time::Duration| (d.as_secs_f64() * 1e6).round() / 1e3;
    let decompose_ms = (model.fits.iter().map(|f| f.decompose_ms).sum::<f64>() * 1e3).round() / 1e3;
    Some(Dynamics {
        density: options.density,
        gravity: hold::GRAVITY,
        floating: options.build.floating,
        all_pairs: options.build.all_pairs,
        settle,
        reach,
        reach_skipped,
        reach_traces,
        hold,
        importers: importers::notes(&masses, &kin.roots),
        mass_properties: masses,
        colliders: std::mem::take(&mut model.fits),
        mass_ratios,
        welded_unsupported: model.welded_unsupported.clone(),
        time_ms: DynamicsTiming {
            build: ms(t_build),
            decompose: decompose_ms,
            settle: ms(t_settle),
            reach: ms(t_reach),
            total: ms(t0.elapsed()),
        },
        rotational: model
            .joints
            .iter()
            .flatten()
            .filter(|j| j.rotational)
            .map(|j| j.name.clone())
            .collect(),
        roots: kin
            .roots
            .iter()
            .map(|&r| kin.link_names[r].clone())
            .collect(),
    })
}

/// The model built at joint values `q` (independent values; followers resolved),
/// with every joint's motor holding its start value. `None` without a kinematic tree.
pub fn build_at(
    asset: &Asset,
    density: f64,
    overrides: &[(String, f64)],
    options: &build::BuildOptions,
) -> Option<(build::SimModel, Vec<inertial::LinkMass>)> {
    let kin = asset.kinematics.as_ref()?;
    let masses = inertial::link_masses(asset, density);
    let q = start_values(kin, overrides);
    Some((build::build(asset, kin, &masses, &q, options), masses))
}

/// The reference pose with `overrides` (joint name, value) applied, followers resolved.
pub fn start_values(kin: &crate::model::Kinematics, overrides: &[(String, f64)]) -> Vec<f64> {
    let (mut q, _) = kin.reference();
    for (name, v) in overrides {
        if let Some(&ji) = kin.joint_index.get(name) {
            q[ji] = *v;
        }
    }
    kin.resolve(&q)
}
