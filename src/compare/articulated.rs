//! An asset posed at a joint vector: its whole world-frame visual surface, the surface of any
//! set of links, and its movable joints as world-frame [`JointLine`]s.
//!
//! Geometry is the links' `<visual>` meshes (a link without visual elements contributes its
//! `<collision>` meshes instead, so collision-only assets can still be compared). Link-frame
//! meshes are gathered once; posing maps them through the forward-kinematics link poses in
//! f64 and rounds to f32 once.

use crate::compare::joint_error::{JointKind, JointLine};
use crate::mesh::TriMesh;
use crate::model::Asset;
use crate::model::Kinematics;
use crate::model::kinematics::KinJoint;
use crate::model::urdf::{GeometryRole, JointType};
use glam::DAffine3;
use std::f64::consts::TAU;

/// Why an asset cannot be compared at all.
#[derive(Clone, Debug, PartialEq)]
pub enum ArticulatedError {
    /// The URDF did not parse into a kinematic tree.
    NoKinematics,
    /// No link has any triangle with area.
    NoGeometry,
}

impl std::fmt::Display for ArticulatedError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ArticulatedError::NoKinematics => write!(f, "the URDF has no usable kinematic tree"),
            ArticulatedError::NoGeometry => write!(
                f,
                "no link has visual or collision geometry that loaded (nothing to compare)"
            ),
        }
    }
}

impl std::error::Error for ArticulatedError {}

/// A movable, independent joint (not fixed, not a mimic follower, with a usable axis).
#[derive(Clone, Debug, PartialEq)]
pub struct MovableJoint {
    /// Index into [`Kinematics::joints`].
    pub index: usize,
    pub name: String,
    pub kind: JointKind,
    /// Declared limits when usable (continuous joints: `None`, they turn freely).
    pub limits: Option<(f64, f64)>,
    /// Links that move with this joint (its child's subtree and its mimic followers').
    pub moving_links: Vec<usize>,
}

impl MovableJoint {
    /// The interval the joint travels in this asset's own convention: the declared limits, a
    /// full turn for continuous joints (from the reference), `None` when not movable.
    pub fn travel(&self, reference: f64) -> Option<(f64, f64)> {
        match self.kind {
            JointKind::Continuous => Some((reference, reference + TAU)),
            _ => self.limits.filter(|(l, u)| u > l),
        }
    }
}

/// An asset ready to be posed.
pub struct Articulated<'a> {
    pub asset: &'a Asset,
    pub kinematics: &'a Kinematics,
    /// Link-frame mesh of every link (possibly empty).
    link_meshes: Vec<TriMesh>,
    /// Reference joint vector (every independent joint at 0 clamped into its limits).
    pub reference: Vec<f64>,
    pub movable: Vec<MovableJoint>,
}

fn joint_kind(j: &KinJoint) -> Option<JointKind> {
    match j.kind {
        JointType::Revolute => Some(JointKind::Revolute),
        JointType::Continuous => Some(JointKind::Continuous),
        JointType::Prismatic => Some(JointKind::Prismatic),
        _ => None,
    }
}

impl<'a> Articulated<'a> {
    pub fn new(asset: &'a Asset) -> Result<Articulated<'a>, ArticulatedError> {
        let kinematics = asset
            .kinematics
            .as_ref()
            .ok_or(ArticulatedError::NoKinematics)?;
        let link_meshes: Vec<TriMesh> = (0..kinematics.link_names.len())
            .map(|l| {
                let visual = asset.link_mesh(l, GeometryRole::Visual);
                if visual.is_empty() {
                    asset.link_mesh(l, GeometryRole::Collision)
                } else {
                    visual
                }
            })
            .collect();
        if link_meshes.iter().all(|m| m.area() <= 0.0) {
            return Err(ArticulatedError::NoGeometry);
        }
        let movable = kinematics
            .joints
            .iter()
            .enumerate()
            .filter_map(|(index, j)| {
                let j = j.as_ref()?;
                let kind = joint_kind(j)?;
                if j.mimic.is_some() || j.axis.is_none() {
                    return None;
                }
                Some(MovableJoint {
                    index,
                    name: j.name.clone(),
                    kind,
                    limits: if kind == JointKind::Continuous {
                        None
                    } else {
                        j.limits
                    },
                    moving_links: kinematics.moving_links(index),
                })
            })
            .collect();
        Ok(Articulated {
            asset,
            kinematics,
            link_meshes,
            reference: kinematics.reference().0,
            movable,
        })
    }

    /// World poses at joint vector `q` (independent values; followers resolved).
    pub fn poses(&self, q: &[f64]) -> Vec<Option<DAffine3>> {
        self.kinematics.link_poses(q)
    }

    /// World-frame surface of `links` at `q` (links that FK cannot place are left out).
    pub fn links_mesh(&self, q: &[f64], links: &[usize]) -> TriMesh {
        let poses = self.poses(q);
        let mut out = TriMesh::default();
        for &l in links {
            let (Some(Some(pose)), Some(mesh)) = (poses.get(l), self.link_meshes.get(l)) else {
                continue;
            };
            let base = out.vertices.len() as u32;
            out.vertices.extend(
                mesh.vertices
                    .iter()
                    .map(|v| pose.transform_point3(v.as_dvec3()).as_vec3()),
            );
            out.triangles
                .extend(mesh.triangles.iter().map(|t| t.map(|i| i + base)));
        }
        out
    }

    /// The whole world-frame surface at `q`.
    pub fn whole_mesh(&self, q: &[f64]) -> TriMesh {
        let all: Vec<usize> = (0..self.link_meshes.len()).collect();
        self.links_mesh(q, &all)
    }

    /// World-frame axis line of joint `index` at `q` (the line through the joint origin along
    /// the axis, both mapped by the parent pose and the joint origin), with its declared range.
    pub fn joint_line(&self, q: &[f64], index: usize) -> Option<JointLine> {
        let j = self.kinematics.joints.get(index)?.as_ref()?;
        let kind = joint_kind(j)?;
        let parent = (*self.poses(q).get(j.parent)?)?;
        let frame = parent * j.origin;
        Some(JointLine {
            kind,
            origin: frame.translation,
            axis: frame.matrix3 * j.axis?,
            range: if kind == JointKind::Continuous {
                None
            } else {
                j.limits
            },
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::LoadOptions;
    use crate::scenario::builder::{AssetSpec, Cuboid, JointSpec};
    use glam::DVec3;

    #[test]
    fn poses_a_hinged_plate_and_reports_its_axis_line() {
        let dir = tempfile::tempdir().unwrap();
        let mut spec = AssetSpec {
            name: "hinge".into(),
            ..Default::default()
        };
        spec.link("base", vec![Cuboid::new(DVec3::ZERO, DVec3::ONE)])
            .link(
                "door",
                vec![Cuboid::new(DVec3::ZERO, DVec3::new(1.0, 0.1, 1.0))],
            )
            .joint(
                JointSpec::new("hinge", "revolute", "base", "door")
                    .at(DVec3::new(0.0, -0.2, 0.0))
                    .axis(DVec3::Z)
                    .limits(0.0, 1.5),
            );
        let path = spec.write(dir.path(), &serde_json::json!({})).unwrap();
        let asset = Asset::load(&path, &LoadOptions::default()).unwrap();
        let a = Articulated::new(&asset).unwrap();
        assert_eq!(a.movable.len(), 1);
        assert_eq!(a.movable[0].moving_links, vec![1]);
        let whole = a.whole_mesh(&a.reference);
        assert_eq!(whole.triangle_count(), 24);
        let q = [std::f64::consts::FRAC_PI_2];
        let (lo, hi) = a.links_mesh(&q, &[1]).aabb().unwrap();
        // The door (x in [0,1], y in [0,0.1]) turned 90° about z through (0,-0.2,0).
        assert!((lo.as_dvec3() - DVec3::new(-0.1, -0.2, 0.0)).length() < 1e-6);
        assert!((hi.as_dvec3() - DVec3::new(0.0, 0.8, 1.0)).length() < 1e-6);
        let line = a.joint_line(&a.reference, 0).unwrap();
        assert_eq!(line.origin, DVec3::new(0.0, -0.2, 0.0));
        assert_eq!(line.axis, DVec3::Z);
        assert_eq!(line.range, Some((0.0, 1.5)));
    }
}
