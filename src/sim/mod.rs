//! Will it simulate? The asset as a rapier multibody under gravity, plus the exact
//! statics and mass properties a simulator will use.
//!
//! A folder per concept: [`mass`] (solids' mass properties), [`inertial`] (what each
//! link gets), [`hold`] (static torques), [`build`] (the rapier multibody),
//! [`settle`] and [`run`] (simulations), [`importers`] (what other simulators do with
//! the file), [`rules`] (the D codes).

pub mod build;
pub mod hold;
pub mod inertial;
pub mod mass;
pub mod run;
pub mod settle;

use crate::model::Asset;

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
