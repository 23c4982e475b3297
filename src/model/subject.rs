//! What a diagnostic is about.

use serde::ser::{Serialize, SerializeMap, Serializer};
use std::fmt;
use std::path::PathBuf;

#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Subject {
    Robot,
    Link(String),
    Joint(String),
    File(PathBuf),
    LinkPair(String, String),
}

impl fmt::Display for Subject {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Subject::Robot => write!(f, "robot"),
            Subject::Link(n) => write!(f, "link `{n}`"),
            Subject::Joint(n) => write!(f, "joint `{n}`"),
            Subject::File(p) => write!(f, "file `{}`", p.display()),
            Subject::LinkPair(a, b) => write!(f, "links `{a}` and `{b}`"),
        }
    }
}

/// Serialised as `{"kind": "joint", "name": "door"}` so tools can filter by kind.
impl Serialize for Subject {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(2))?;
        match self {
            Subject::Robot => {
                m.serialize_entry("kind", "robot")?;
            }
            Subject::Link(n) => {
                m.serialize_entry("kind", "link")?;
                m.serialize_entry("name", n)?;
            }
            Subject::Joint(n) => {
                m.serialize_entry("kind", "joint")?;
                m.serialize_entry("name", n)?;
            }
            Subject::File(p) => {
                m.serialize_entry("kind", "file")?;
                m.serialize_entry("name", &p.display().to_string())?;
            }
            Subject::LinkPair(a, b) => {
                m.serialize_entry("kind", "link-pair")?;
                m.serialize_entry("name", &[a, b])?;
            }
        }
        m.end()
    }
}
