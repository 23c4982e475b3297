//! From files to a model: URDF reading, package resolution, mesh loading and kinematics.

pub mod asset;
pub mod edit;
pub mod kinematics;
pub mod package;
pub mod source;
pub mod subject;
pub mod urdf;

pub use asset::{Asset, Limits, LinkGeometry, LoadError, LoadOptions, OverLimit, StoppedAt};
pub use kinematics::Kinematics;
pub use source::{Location, Span};
pub use subject::Subject;
