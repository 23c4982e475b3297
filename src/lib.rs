//! articheck: tells whether an articulated 3D asset (a URDF and its meshes) really works.
//!
//! Data flows one way: [`model`] loads a URDF and its meshes into an [`model::Asset`],
//! [`checks`] diagnose it, [`sweep`] moves it, [`pipeline`] orders the stages, [`report`]
//! renders the findings for people and machines. [`diagnostic`] is what every stage
//! reports in; [`rules`] lists every stage's rules.

pub mod batch;
pub mod checks;
pub mod cli;
pub mod compare;
pub mod diagnostic;
pub mod eigen;
pub mod export;
pub mod fsutil;
pub mod fxhash;
pub mod label;
pub mod mesh;
pub mod model;
pub mod panic;
pub mod pipeline;
pub mod render;
pub mod report;
pub mod rules;
pub mod scenario;
pub mod sim;
pub mod snap;
pub mod sweep;
pub mod work;
