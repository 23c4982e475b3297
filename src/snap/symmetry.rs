//! Rotational symmetry of the moving part: the better pivot for hubs, discs and
//! columns, whose bounding box need not be centred on the axis (a three-blade
//! fan's box is off its hub by a quarter of the blade length).
//!
//! A line is a symmetry axis when the part's surface samples, rotated about it,
//! land back on the surface: k-fold for a rotation by 2π/k (k = 2..=8), continuous
//! when two unrelated angles (1 and 2.2 rad) both do. Only the line through the
//! surface centroid along the box axis nearest the declared one is tried: a
//! rotational symmetry keeps the centroid, and its axis is an eigenvector of every
//! tensor it preserves (the normal scatter the box is built from included), so a
//! symmetric part is found unless its scatter is isotropic about that axis.

use super::part::Surface;
use crate::mesh::TriMesh;
use glam::{DQuat, DVec3};

/// A rotated sample counts as landing on the surface within this fraction of the
/// part size.
pub const LANDING_TOLERANCE: f64 = 2e-3;
/// Fraction of the samples that must land for the rotation to be a symmetry.
pub const LANDING_FRACTION: f64 = 0.97;
const SAMPLES: usize = 1500;

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Order {
    Fold(u32),
    Continuous,
}

impl Order {
    pub fn label(self) -> String {
        match self {
            Order::Fold(k) => format!("{k}-fold"),
            Order::Continuous => "continuous".to_string(),
        }
    }
}

#[derive(Clone, Copy, Debug)]
pub struct Symmetry {
    pub point: DVec3,
    pub axis: DVec3,
    pub order: Order,
}

/// The symmetry of `mesh` about the line through `point` along `axis`, if any.
pub fn about(
    mesh: &TriMesh,
    surface: &Surface,
    size: f64,
    point: DVec3,
    axis: DVec3,
) -> Option<Symmetry> {
    let samples = crate::compare::sampling::sample_surface(mesh, SAMPLES, 0x5_1A9);
    if samples.is_empty() || size <= 0.0 {
        return None;
    }
    let tolerance = LANDING_TOLERANCE * size;
    // Most parts have no symmetry: stop at the first miss too many.
    let allowed_misses = ((1.0 - LANDING_FRACTION) * samples.len() as f64).floor() as usize;
    let lands = |angle: f64| {
        let r = DQuat::from_axis_angle(axis, angle);
        let mut misses = 0;
        for s in &samples {
            if !surface.within(point + r * (s.as_dvec3() - point), tolerance) {
                misses += 1;
                if misses > allowed_misses {
                    return false;
                }
            }
        }
        true
    };
    let order = if lands(1.0) && lands(2.2) {
        Order::Continuous
    } else {
        let k = (2..=8u32)
            .rev()
            .find(|&k| lands(std::f64::consts::TAU / k as f64))?;
        Order::Fold(k)
    };
    Some(Symmetry { point, axis, order })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::primitive::{cuboid, cylinder};

    #[test]
    fn a_disc_is_continuous_a_box_two_fold_and_a_shifted_line_nothing() {
        let disc = cylinder(0.2, 0.05);
        let s = Surface::new(&disc);
        let size = 0.57;
        let o = about(&disc, &s, size, DVec3::ZERO, DVec3::Z).unwrap();
        assert_eq!(o.order, Order::Continuous);
        let bar = cuboid(glam::Vec3::new(0.4, 0.1, 0.05));
        let s = Surface::new(&bar);
        assert_eq!(
            about(&bar, &s, 0.42, DVec3::ZERO, DVec3::Z).unwrap().order,
            Order::Fold(2)
        );
        assert!(about(&bar, &s, 0.42, DVec3::new(0.05, 0.0, 0.0), DVec3::Z).is_none());
    }
}
