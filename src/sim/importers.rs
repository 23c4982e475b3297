//! What common simulators' URDF importers do with a link, where it departs from the
//! file's intent. Measured with pybullet 3.2.7 and MuJoCo 4.0.1 (see the README).

use super::inertial::{LinkMass, Source};
use serde::Serialize;

#[derive(Clone, Debug, Serialize)]
pub struct ImporterNote {
    pub simulator: &'static str,
    pub link: String,
    pub note: String,
}

/// Notes for the links a simulator will treat differently from the URDF's intent.
/// Links without an `<inertial>` that a simulator would leave static are skipped
/// when they are roots (fixed to the world, their mass is irrelevant).
pub fn notes(masses: &[LinkMass], roots: &[usize]) -> Vec<ImporterNote> {
    let mut out = Vec::new();
    for (li, m) in masses.iter().enumerate() {
        if roots.contains(&li) || m.source == Source::Declared {
            continue;
        }
        out.push(ImporterNote {
            simulator: "pybullet",
            link: m.link.clone(),
            note: format!(
                "pybullet will give `{}` mass 1 kg and unit inertia diag(1, 1, 1) (no usable <inertial>); articheck computes {:.4} kg from its geometry",
                m.link, m.mass
            ),
        });
        if m.approximate {
            out.push(ImporterNote {
                simulator: "mujoco",
                link: m.link.clone(),
                note: format!(
                    "MuJoCo will compute `{}`'s inertia from an open-shell mesh (it assigned 19.25 kg to an open 0.5 m box at density 1000); articheck's hull estimate is {:.4} kg and also approximate",
                    m.link, m.mass
                ),
            });
        }
    }
    out
}
