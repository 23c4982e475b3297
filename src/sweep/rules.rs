//! Rules reported by the sweep.
use crate::checks::Rule;

pub static ALL: &[&Rule] = &[];
