//! The JSON name of a unit enum variant (`limit-past-contact`, `hinge-boundary`),
//! for text and HTML reports that print what the JSON says.

use serde::Serialize;

/// The name `v` serializes to; empty for a value that is not a plain string.
pub fn label(v: impl Serialize) -> String {
    serde_json::to_value(v)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_default()
}
