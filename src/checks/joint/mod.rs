//! Checks on joint definitions: limits, axes, mimic.
pub mod continuous_with_limits;
pub mod inverted_limits;
pub mod mimic_loop;
pub mod mimic_unknown_joint;
pub mod missing_effort_velocity;
pub mod missing_limits;
pub mod non_unit_axis;
pub mod reference_outside_limits;
pub mod zero_axis;
pub mod zero_range;
