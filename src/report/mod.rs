//! What a check run found, per asset, and its renderings for people and machines.

pub mod depth_plot;
pub mod dynamics;
pub mod dynamics_plot;
pub mod html;
pub mod json;
pub mod plot;
pub mod text;

use crate::diagnostic::{Diagnostic, Severity};
use crate::model::Asset;
use crate::model::urdf::GeometryRole;
use serde::Serialize;
use std::path::PathBuf;

pub const SCHEMA: &str = "articheck.report/1";

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    Pass,
    Fail,
    /// The tool could not check the asset (unreadable file, crash, timeout).
    Error,
}

/// Which severities fail an asset (`--deny warnings` lowers the bar).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Gate {
    pub fail_at: Severity,
}

impl Default for Gate {
    fn default() -> Self {
        Gate {
            fail_at: Severity::Error,
        }
    }
}

impl Gate {
    pub fn status(&self, diagnostics: &[Diagnostic]) -> Status {
        if diagnostics.iter().any(|d| d.severity >= self.fail_at) {
            Status::Fail
        } else {
            Status::Pass
        }
    }
}

#[derive(Clone, Debug, Serialize)]
pub struct LinkInfo {
    pub name: String,
    pub parent_joint: Option<String>,
    pub visual_triangles: usize,
    pub collision_triangles: usize,
    pub mass: Option<f64>,
}

#[derive(Clone, Debug, Serialize)]
pub struct LimitInfo {
    pub lower: Option<f64>,
    pub upper: Option<f64>,
    pub effort: Option<f64>,
    pub velocity: Option<f64>,
}

#[derive(Clone, Debug, Serialize)]
pub struct MimicInfo {
    pub joint: String,
    pub multiplier: f64,
    pub offset: f64,
}

#[derive(Clone, Debug, Serialize)]
pub struct JointInfo {
    pub name: String,
    #[serde(rename = "type")]
    pub kind: String,
    pub parent: Option<String>,
    pub child: Option<String>,
    pub axis: [f64; 3],
    pub limits: Option<LimitInfo>,
    pub mimic: Option<MimicInfo>,
    /// How the axis sits on the geometry (movable joints only; `src/snap/`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub alignment: Option<crate::snap::Alignment>,
}

#[derive(Clone, Debug, Default, Serialize)]
pub struct Timing {
    pub load: f64,
    pub checks: f64,
    pub sweep: f64,
    pub total: f64,
}

#[derive(Clone, Debug, Serialize)]
pub struct AssetReport {
    #[serde(serialize_with = "crate::fsutil::serialize_lossy")]
    pub asset: PathBuf,
    pub robot: Option<String>,
    pub status: Status,
    pub diagnostics: Vec<Diagnostic>,
    pub links: Vec<LinkInfo>,
    pub joints: Vec<JointInfo>,
    /// `sweep_setup`, `rest_contacts`, `copies` and `sweeps` (absent with --no-sweep).
    #[serde(flatten)]
    pub sweep: Option<crate::sweep::SweepReport>,
    /// With `--simulate`: settle, hold, mass properties, colliders, importer notes.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dynamics: Option<crate::sim::Dynamics>,
    pub timing_ms: Timing,
    /// The link tree, for the text report.
    #[serde(skip)]
    pub tree: Vec<TreeLine>,
}

/// One line of the check_urdf-style tree: depth, joint into the link, link.
#[derive(Clone, Debug)]
pub struct TreeLine {
    pub depth: usize,
    pub joint: Option<(String, String)>,
    pub link: String,
}

impl AssetReport {
    pub fn new(
        asset: &Asset,
        diagnostics: Vec<Diagnostic>,
        gate: Gate,
        timing: Timing,
    ) -> AssetReport {
        let status = gate.status(&diagnostics);
        let (links, joints) = match &asset.robot {
            None => (Vec::new(), Vec::new()),
            Some(robot) => {
                let links = robot
                    .links
                    .iter()
                    .enumerate()
                    .map(|(li, l)| LinkInfo {
                        name: l.name.clone(),
                        parent_joint: asset
                            .kinematics
                            .as_ref()
                            .and_then(|k| k.parent_joint[li])
                            .map(|j| robot.joints[j].name.clone()),
                        visual_triangles: triangles(asset, li, GeometryRole::Visual),
                        collision_triangles: triangles(asset, li, GeometryRole::Collision),
                        mass: l.inertial.as_ref().and_then(|i| i.mass),
                    })
                    .collect();
                let joints = robot
                    .joints
                    .iter()
                    .map(|j| JointInfo {
                        name: j.name.clone(),
                        kind: j.kind.name().to_string(),
                        parent: j.parent.clone(),
                        child: j.child.clone(),
                        axis: j.axis.to_array(),
                        limits: j.limit.as_ref().map(|l| LimitInfo {
                            lower: l.lower,
                            upper: l.upper,
                            effort: l.effort,
                            velocity: l.velocity,
                        }),
                        mimic: j.mimic.as_ref().map(|m| MimicInfo {
                            joint: m.joint.clone(),
                            multiplier: m.multiplier,
                            offset: m.offset,
                        }),
                        alignment: None,
                    })
                    .collect();
                (links, joints)
            }
        };
        AssetReport {
            asset: asset.path.clone(),
            robot: asset.robot.as_ref().and_then(|r| r.name.clone()),
            status,
            diagnostics,
            links,
            joints,
            sweep: None,
            dynamics: None,
            timing_ms: timing,
            tree: tree_lines(asset),
        }
    }

    /// A report for an asset that could not be checked at all.
    pub fn error(path: PathBuf, reason: String) -> AssetReport {
        AssetReport {
            asset: path.clone(),
            robot: None,
            status: Status::Error,
            diagnostics: vec![Diagnostic {
                code: "E000",
                name: "cannot-check",
                severity: Severity::Error,
                message: reason,
                subject: crate::model::Subject::File(path),
                location: None,
                hint: None,
            }],
            links: Vec::new(),
            joints: Vec::new(),
            sweep: None,
            dynamics: None,
            timing_ms: Timing::default(),
            tree: Vec::new(),
        }
    }

    pub fn count(&self, severity: Severity) -> usize {
        self.diagnostics
            .iter()
            .filter(|d| d.severity == severity)
            .count()
    }
}

/// Triangles of the link's geometry in `role`, counted without merging the meshes.
fn triangles(asset: &Asset, link: usize, role: GeometryRole) -> usize {
    asset
        .link_geometry(link, role)
        .filter_map(|g| g.mesh.as_ref())
        .map(|m| m.triangle_count())
        .sum()
}

fn tree_lines(asset: &Asset) -> Vec<TreeLine> {
    let (Some(robot), Some(kin)) = (&asset.robot, &asset.kinematics) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    let mut stack: Vec<(usize, usize, Option<usize>)> =
        kin.roots.iter().rev().map(|&r| (r, 0, None)).collect();
    while let Some((link, depth, joint)) = stack.pop() {
        out.push(TreeLine {
            depth,
            joint: joint.map(|j| {
                (
                    robot.joints[j].name.clone(),
                    robot.joints[j].kind.name().to_string(),
                )
            }),
            link: kin.link_names[link].clone(),
        });
        for &ji in kin.child_joints[link].iter().rev() {
            if let Some(j) = &kin.joints[ji] {
                stack.push((j.child, depth + 1, Some(ji)));
            }
        }
    }
    out
}
