//! Checks on the URDF text itself: XML, required elements, numbers.
pub mod malformed_number;
pub mod missing_required;
pub mod missing_robot_name;
pub mod non_finite_number;
pub mod not_a_robot;
pub mod not_text;
pub mod strict_parser_rejects;
pub mod strict_parser_skipped;
pub mod xml_syntax;
