//! Will it simulate? The asset as a rapier multibody under gravity, plus the exact
//! statics and mass properties a simulator will use.
//!
//! A folder per concept: [`mass`] (solids' mass properties), [`inertial`] (what each
//! link gets), [`hold`] (static torques), [`build`] (the rapier multibody),
//! [`settle`] and [`run`] (simulations), [`importers`] (what other simulators do with
//! the file), [`rules`] (the D codes).

pub mod hold;
pub mod inertial;
pub mod mass;
