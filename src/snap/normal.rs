//! Continuous or limited rotation, from a representative surface normal.
//!
//! Sketch2Arti takes the area-weighted average of the view-facing triangle normals
//! of the moving part and calls a rotation continuous when that normal is within
//! 30° of the axis (a wheel turns about its face normal), limited otherwise (a door
//! turns about a line in its panel). There is no sketch view here, so the default
//! normal is view-free: the dominant eigenvector of the area-weighted normal scatter
//! S = Σ aᵢ nᵢ nᵢᵀ. It is the direction the surface faces most, counting both sides of
//! a panel alike (an average of normals would cancel on a closed mesh), so it is
//! independent of triangle winding and of where the camera would be. For a disc of
//! radius r and thickness h it is the disc's axis when 2r > h; for a door panel it is
//! the panel's normal. `--view X,Y,Z` gives the paper's variant: the normalised
//! area-weighted mean of the normals facing that direction.

use super::eigen::symmetric_eigen;
use crate::mesh::TriMesh;
use glam::{DMat3, DVec3};
use serde::Serialize;

/// Below this angle between the representative normal and the axis a rotation is
/// continuous (Sketch2Arti's threshold).
pub const CONTINUOUS_BELOW_DEG: f64 = 30.0;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Class {
    Continuous,
    Limited,
    Translation,
}

/// The representative normal of `mesh` (unit, sign arbitrary in the view-free
/// variant); `None` for a surface without area or no triangle facing `view`.
pub fn representative_normal(mesh: &TriMesh, view: Option<DVec3>) -> Option<DVec3> {
    let mut scatter = DMat3::ZERO;
    let mut facing = DVec3::ZERO;
    for f in super::part::facets(mesh) {
        let n = f.normal;
        match view {
            Some(v) if n.dot(v) > 0.0 => facing += f.area * n,
            Some(_) => {}
            None => scatter += DMat3::from_cols(n * n.x, n * n.y, n * n.z) * f.area,
        }
    }
    match view {
        Some(_) => facing.try_normalize(),
        None => {
            let (values, vectors) = symmetric_eigen(scatter);
            (values[0] > 0.0).then_some(vectors[0])
        }
    }
}

/// Angle in degrees between a normal and an axis, sign-free (0..=90).
pub fn angle_deg(normal: DVec3, axis: DVec3) -> f64 {
    normal.dot(axis).abs().clamp(0.0, 1.0).acos().to_degrees()
}

pub fn classify_rotation(normal_angle_deg: f64) -> Class {
    if normal_angle_deg < CONTINUOUS_BELOW_DEG {
        Class::Continuous
    } else {
        Class::Limited
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::primitive::{cuboid, cylinder};

    #[test]
    fn a_disc_faces_along_its_axis_and_a_panel_along_its_normal() {
        let wheel = cylinder(0.3, 0.05);
        let n = representative_normal(&wheel, None).unwrap();
        assert!(angle_deg(n, DVec3::Z) < 1e-6, "{n}");
        // A door panel 0.6 wide, 0.02 thick, 0.8 tall turns about z: limited.
        let door = cuboid(glam::Vec3::new(0.6, 0.02, 0.8));
        let n = representative_normal(&door, None).unwrap();
        assert!((angle_deg(n, DVec3::Z) - 90.0).abs() < 1e-6);
        assert_eq!(classify_rotation(angle_deg(n, DVec3::Z)), Class::Limited);
        // A tall column (h > 2r) faces sideways: the known limit of the rule.
        let column = cylinder(0.02, 0.2);
        let n = representative_normal(&column, None).unwrap();
        assert!(angle_deg(n, DVec3::Z) > 80.0);
    }

    #[test]
    fn the_view_variant_averages_only_the_facing_normals() {
        let panel = cuboid(glam::Vec3::new(0.6, 0.02, 0.8));
        let n = representative_normal(&panel, Some(DVec3::new(0.1, -1.0, 0.0))).unwrap();
        assert!(n.dot(-DVec3::Y) > 0.99, "{n}");
        assert!(representative_normal(&TriMesh::default(), Some(DVec3::X)).is_none());
    }
}
