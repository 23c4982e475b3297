//! The comparison frame of one asset: its normalising similarity, then (prediction only) the
//! rigid alignment onto the GT. Every mesh and joint line of a comparison passes through one.

use crate::compare::joint_error::JointLine;
use crate::compare::normalize::{RigidAlignment, Similarity};
use crate::mesh::TriMesh;
use glam::DVec3;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    pub similarity: Similarity,
    pub rigid: Option<RigidAlignment>,
}

impl Frame {
    pub fn new(similarity: Similarity) -> Frame {
        Frame {
            similarity,
            rigid: None,
        }
    }

    pub fn point(&self, p: DVec3) -> DVec3 {
        let p = self.similarity.point(p);
        match &self.rigid {
            Some(r) => r.point(p),
            None => p,
        }
    }

    pub fn mesh(&self, m: &TriMesh) -> TriMesh {
        m.mapped(|p| self.point(p))
    }

    /// The joint line in this frame: origin mapped as a point, axis only rotated (never
    /// translated, unlike FreeArt3D's `apply_transform`), prismatic ranges scaled.
    pub fn joint(&self, j: &JointLine) -> JointLine {
        let j = self.similarity.joint(j);
        match &self.rigid {
            Some(r) => r.joint(&j),
            None => j,
        }
    }
}
