//! Static checks: one check per file, grouped by what they look at, each with a
//! stable code. [`REGISTRY`] lists them all; [`crate::rules`] adds the rules of
//! the later stages for `articheck explain CODE`.

pub mod inertial;
pub mod joint;
pub mod mesh;
pub mod tree;
pub mod urdf;

pub use crate::diagnostic::{Diagnostic, Rule, Severity, Sink};

use crate::model::Asset;

/// A check: the rule it reports and the function that looks for it.
pub struct Check {
    pub rule: &'static Rule,
    pub run: fn(&Asset, &mut Sink),
}

macro_rules! registry {
    ($($path:path),* $(,)?) => {
        /// Every static check, in report order.
        pub static REGISTRY: &[Check] = &[$(Check { rule: { use $path as m; &m::RULE }, run: { use $path as m; m::run } }),*];
    };
}

registry!(
    urdf::not_text,
    urdf::xml_syntax,
    urdf::not_a_robot,
    urdf::missing_robot_name,
    urdf::malformed_number,
    urdf::missing_required,
    urdf::non_finite_number,
    urdf::strict_parser_rejects,
    urdf::strict_parser_skipped,
    tree::no_links,
    tree::duplicate_link,
    tree::duplicate_joint,
    tree::unknown_link,
    tree::multiple_roots,
    tree::no_root,
    tree::kinematic_loop,
    tree::multiple_parents,
    tree::unknown_joint_type,
    tree::unsupported_joint_type,
    joint::missing_limits,
    joint::inverted_limits,
    joint::zero_range,
    joint::reference_outside_limits,
    joint::missing_effort_velocity,
    joint::zero_axis,
    joint::non_unit_axis,
    joint::mimic_unknown_joint,
    joint::mimic_loop,
    joint::continuous_with_limits,
    mesh::mesh_unresolved,
    mesh::mesh_missing,
    mesh::mesh_unreadable,
    mesh::mesh_unsupported,
    mesh::mesh_empty,
    mesh::degenerate_triangles,
    mesh::non_finite_vertices,
    mesh::path_escapes_asset,
    mesh::implausible_units,
    mesh::invalid_geometry_size,
    mesh::no_collision_geometry,
    mesh::too_large,
    inertial::mass_missing,
    inertial::mass_non_positive,
    inertial::inertia_missing,
    inertial::inertia_not_positive_definite,
    inertial::inertia_triangle_inequality,
    inertial::mass_as_attribute,
);

/// Runs every static check on `asset`, ordered by source position.
pub fn run_all(asset: &Asset) -> Vec<Diagnostic> {
    let mut sink = Sink::new(asset);
    for check in REGISTRY {
        (check.run)(asset, &mut sink);
    }
    let mut d = sink.diagnostics;
    d.sort_by_key(|d| {
        d.location
            .as_ref()
            .map(|l| (l.line, l.column))
            .unwrap_or((0, 0))
    });
    d
}

/// What every check file needs.
pub(crate) mod prelude {
    pub use super::helpers::*;
    pub use crate::diagnostic::{Rule, Severity, Sink};
    pub use crate::mesh::{MeshError, MeshErrorKind, TriMesh};
    pub use crate::model::asset::{GeometrySource, LinkGeometry};
    pub use crate::model::package;
    pub use crate::model::urdf::{Geometry, GeometryRole, IssueKind, Joint, JointType, Robot};
    pub use crate::model::{Asset, Subject};
}

pub(crate) mod helpers {
    use crate::mesh::{LoadedMesh, MeshError};
    use crate::model::asset::{GeometrySource, LinkGeometry};
    use crate::model::package::ResolveError;
    use crate::model::urdf::{GeometryRole, JointType};
    use crate::model::{Asset, Span, Subject};
    use std::path::PathBuf;
    use std::sync::Arc;

    /// Names that occur more than once, with the spans of every occurrence.
    pub fn duplicates<'a>(
        items: impl Iterator<Item = (&'a str, Span)>,
    ) -> Vec<(&'a str, Vec<Span>)> {
        let mut slot: std::collections::HashMap<&str, usize> = std::collections::HashMap::new();
        let mut seen: Vec<(&str, Vec<Span>)> = Vec::new();
        for (name, span) in items {
            crate::work::steps(1);
            match slot.get(name) {
                Some(&i) => seen[i].1.push(span),
                None => {
                    slot.insert(name, seen.len());
                    seen.push((name, vec![span]));
                }
            }
        }
        seen.into_iter().filter(|(_, s)| s.len() > 1).collect()
    }

    /// "`a` -> `b` -> `c`": how loop diagnostics name the links or joints on a loop.
    pub fn arrow_path<'a>(names: impl Iterator<Item = &'a &'a str>) -> String {
        names
            .map(|n| format!("`{n}`"))
            .collect::<Vec<_>>()
            .join(" -> ")
    }

    /// The candidate closest to `name` by edit distance, if it is close enough to be a typo.
    pub fn closest<'a>(name: &str, candidates: impl Iterator<Item = &'a str>) -> Option<&'a str> {
        candidates
            .map(|c| (levenshtein(name, c), c))
            .filter(|(d, c)| *d <= 2.max(c.len() / 4) && *d > 0)
            .min()
            .map(|(_, c)| c)
    }

    fn levenshtein(a: &str, b: &str) -> usize {
        let b: Vec<char> = b.chars().collect();
        let mut row: Vec<usize> = (0..=b.len()).collect();
        for (i, ca) in a.chars().enumerate() {
            let mut prev = row[0];
            row[0] = i + 1;
            for (j, &cb) in b.iter().enumerate() {
                let cur = row[j + 1];
                row[j + 1] = (prev + usize::from(ca != cb)).min(row[j] + 1).min(cur + 1);
                prev = cur;
            }
        }
        row[b.len()]
    }

    /// Every mesh reference: geometry, filename, span of `<mesh>`, resolution.
    pub fn mesh_refs(
        asset: &Asset,
    ) -> impl Iterator<Item = (&LinkGeometry, &str, Span, &Result<PathBuf, ResolveError>)> {
        asset.geometry.iter().filter_map(|g| match &g.source {
            GeometrySource::Mesh {
                filename,
                span,
                resolved,
                ..
            } => Some((g, filename.as_str(), *span, resolved)),
            GeometrySource::Primitive => None,
        })
    }

    pub fn loaded(g: &LinkGeometry) -> Option<&Result<Arc<LoadedMesh>, MeshError>> {
        match &g.source {
            GeometrySource::Mesh { loaded, .. } => loaded.as_ref(),
            GeometrySource::Primitive => None,
        }
    }

    pub fn link_name(asset: &Asset, link: usize) -> &str {
        asset
            .robot
            .as_ref()
            .and_then(|r| r.links.get(link))
            .map(|l| l.name.as_str())
            .unwrap_or("?")
    }

    pub fn link_subject(asset: &Asset, link: usize) -> Subject {
        Subject::Link(link_name(asset, link).to_string())
    }

    /// "visual mesh `file` of link `name`": how every mesh diagnostic names its subject.
    pub fn mesh_label(asset: &Asset, g: &LinkGeometry, filename: &str) -> String {
        format!(
            "{} mesh `{filename}` of link `{}`",
            role_name(g.role),
            link_name(asset, g.link)
        )
    }

    pub fn role_name(role: GeometryRole) -> &'static str {
        match role {
            GeometryRole::Visual => "visual",
            GeometryRole::Collision => "collision",
        }
    }

    /// Whether the link is the child of a non-fixed joint: the body a joint drives.
    /// A link welded to its parent by a fixed joint is lumped into the parent's body
    /// by simulators (MuJoCo fuses it; Featherstone solvers only use the composite),
    /// so its own inertia tensor never has to be invertible.
    pub fn is_jointed_link(asset: &Asset, link: usize) -> bool {
        asset
            .kinematics
            .as_ref()
            .and_then(|k| k.parent_joint[link].and_then(|ji| k.joints[ji].as_ref()))
            .is_some_and(|j| j.kind != JointType::Fixed)
    }

    /// Whether a non-fixed joint lies between the link and its root.
    pub fn is_moving_link(asset: &Asset, link: usize) -> bool {
        let Some(kin) = &asset.kinematics else {
            return false;
        };
        let mut cur = link;
        let mut steps = 0;
        while let Some(ji) = kin.parent_joint[cur] {
            let Some(j) = &kin.joints[ji] else {
                return false;
            };
            if j.kind != JointType::Fixed {
                return true;
            }
            cur = j.parent;
            steps += 1;
            if steps > kin.link_names.len() {
                return false;
            }
        }
        false
    }
}
