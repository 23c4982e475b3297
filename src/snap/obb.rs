//! The moving part's oriented bounding box, for translations and continuous
//! rotations (Sketch2Arti snaps their direction to the nearest OBB face normal).
//!
//! Neither the minimum-volume box nor the PCA box of the points: the box's axes
//! are the principal directions of the area-weighted face normals (the eigenvectors
//! of Σ aᵢ nᵢ nᵢᵀ), its extents the vertices' spans along them. The point PCA tilts
//! on parts that are not symmetric: a drawer, whose front panel sits at one end and
//! whose top is open, has principal axes 6.6° off its own faces; its facets do not
//! tilt. For a part built of flat panels these are the panels' normals, for a disc
//! or a prism its axis and the directions across it, exactly, and without the cost
//! of a minimum-volume search. When two principal weights are nearly equal the box
//! may turn freely in their plane, so a face normal in that plane is not a
//! convincing reference ([`Obb::is_distinct`]) and the symmetry rule or `ambiguous`
//! takes over. The area-weighted surface centroid is kept for the symmetry rule.

use super::eigen::symmetric_eigen;
use super::part::facets;
use crate::mesh::TriMesh;
use glam::{DMat3, DVec3};

/// Principal weights closer than this (relative) make their axes ill-defined ...
pub const DISTINCT_VARIANCE: f64 = 0.02;
/// ... unless this fraction of the area faces the axis within [`FACING_DEG`].
pub const FACING_FRACTION: f64 = 0.1;
pub const FACING_DEG: f64 = 1.0;

#[derive(Clone, Debug)]
pub struct Obb {
    pub centre: DVec3,
    /// Unit axes, the most-faced direction first.
    pub axes: [DVec3; 3],
    pub half_extents: DVec3,
    /// The normal scatter's eigenvalues (fraction of the area facing each axis).
    pub variances: [f64; 3],
    /// Area-weighted centroid of the surface.
    pub centroid: DVec3,
    /// Fraction of the area whose normal lies within 1° of each axis (either sign).
    pub facing: [f64; 3],
}

impl Obb {
    pub fn of(mesh: &TriMesh) -> Option<Obb> {
        let (mut area, mut first, mut scatter) = (0.0, DVec3::ZERO, DMat3::ZERO);
        for f in facets(mesh) {
            area += f.area;
            first += f.area * f.centroid;
            scatter += outer(f.normal) * f.area;
        }
        if area <= 0.0 {
            return None;
        }
        let centroid = first / area;
        let (weights, axes) = symmetric_eigen(scatter * (1.0 / area));
        let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        for v in &mesh.vertices {
            let v = v.as_dvec3();
            if !v.is_finite() {
                continue;
            }
            let p = DVec3::new(v.dot(axes[0]), v.dot(axes[1]), v.dot(axes[2]));
            lo = lo.min(p);
            hi = hi.max(p);
        }
        let mid = (lo + hi) * 0.5;
        let mut facing = [0.0; 3];
        let cos_facing = FACING_DEG.to_radians().cos();
        for f in facets(mesh) {
            for (share, axis) in facing.iter_mut().zip(axes) {
                if f.normal.dot(axis).abs() >= cos_facing {
                    *share += f.area / area;
                }
            }
        }
        Some(Obb {
            centre: axes[0] * mid.x + axes[1] * mid.y + axes[2] * mid.z,
            axes,
            half_extents: (hi - lo) * 0.5,
            variances: weights,
            centroid,
            facing,
        })
    }

    /// The box axis closest to `direction`, signed to agree with it.
    pub fn nearest_axis(&self, direction: DVec3) -> (usize, DVec3) {
        let k = (0..3)
            .max_by(|&i, &j| {
                self.axes[i]
                    .dot(direction)
                    .abs()
                    .total_cmp(&self.axes[j].dot(direction).abs())
            })
            .unwrap_or(0);
        let a = self.axes[k];
        (k, if a.dot(direction) < 0.0 { -a } else { a })
    }

    /// Axis `k` is well defined: faces of the part face it exactly (at least
    /// [`FACING_FRACTION`] of the area within [`FACING_DEG`]: a panel, a cap), or its
    /// weight differs from both others by more than [`DISTINCT_VARIANCE`].
    pub fn is_distinct(&self, k: usize) -> bool {
        if self.facing[k] >= FACING_FRACTION {
            return true;
        }
        let v = self.variances[k];
        (0..3).filter(|&i| i != k).all(|i| {
            let w = self.variances[i];
            (v - w).abs() > DISTINCT_VARIANCE * v.abs().max(w.abs()).max(f64::MIN_POSITIVE)
        })
    }
}

fn outer(v: DVec3) -> DMat3 {
    DMat3::from_cols(v * v.x, v * v.y, v * v.z)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::primitive::cuboid;

    #[test]
    fn a_turned_box_gives_its_own_axes_and_centre() {
        let r = glam::DQuat::from_rotation_z(0.4) * glam::DQuat::from_rotation_x(0.2);
        let t = glam::DAffine3::from_rotation_translation(r, DVec3::new(1.0, 2.0, 3.0));
        let m =
            cuboid(glam::Vec3::new(0.5, 0.3, 0.1)).transformed(&crate::model::asset::to_f32(&t));
        let obb = Obb::of(&m).unwrap();
        assert!((obb.centre - DVec3::new(1.0, 2.0, 3.0)).length() < 1e-6);
        // The largest faces (0.5 × 0.3) face z, the smallest (0.3 × 0.1) x.
        assert!(obb.axes[0].dot(r * DVec3::Z).abs() > 1.0 - 1e-9);
        assert!(obb.axes[2].dot(r * DVec3::X).abs() > 1.0 - 1e-9);
        assert!((obb.half_extents - DVec3::new(0.05, 0.15, 0.25)).length() < 1e-6);
        assert!((0..3).all(|k| obb.is_distinct(k)));
        let (k, a) = obb.nearest_axis(-(r * DVec3::Z) + DVec3::X * 0.1);
        assert_eq!(k, 0);
        assert!(a.dot(r * DVec3::Z) < 0.0);
    }
}
