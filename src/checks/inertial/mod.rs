//! Checks on mass properties.
pub mod inertia_missing;
pub mod inertia_not_positive_definite;
pub mod inertia_triangle_inequality;
pub mod mass_as_attribute;
pub mod mass_missing;
pub mod mass_non_positive;

use crate::checks::Severity;
use crate::model::Asset;
use crate::model::urdf::{Inertial, Link};
use glam::{DMat3, DVec3};

/// Links whose inertia tensor is given with finite values (non-finite ones are
/// U007's), with their principal moments in ascending order.
pub fn finite_tensors(asset: &Asset) -> impl Iterator<Item = (usize, &Link, &Inertial, [f64; 3])> {
    asset
        .robot
        .iter()
        .flat_map(|r| r.links.iter().enumerate())
        .filter_map(|(li, link)| {
            let inertial = link.inertial.as_ref()?;
            let values = inertial
                .inertia
                .filter(|v| v.iter().all(|x| x.is_finite()))?;
            Some((li, link, inertial, principal_moments(&tensor(&values))))
        })
}

/// A physics defect is the rule's severity on the child of a moving joint and a
/// warning on a link welded by a fixed joint (simulators merge those into the parent).
pub fn severity_on(asset: &Asset, link: usize, rule: Severity) -> Severity {
    if crate::checks::helpers::is_jointed_link(asset, link) {
        rule
    } else {
        Severity::Warning
    }
}

/// The symmetric inertia tensor from URDF's `[ixx, ixy, ixz, iyy, iyz, izz]`.
pub fn tensor(i: &[f64; 6]) -> DMat3 {
    DMat3::from_cols(
        DVec3::new(i[0], i[1], i[2]),
        DVec3::new(i[1], i[3], i[4]),
        DVec3::new(i[2], i[4], i[5]),
    )
}

/// Eigenvalues of a symmetric 3×3 matrix, ascending (closed form, Smith 1961).
pub fn principal_moments(m: &DMat3) -> [f64; 3] {
    let (a, b, c) = (m.x_axis, m.y_axis, m.z_axis);
    let p1 = a.y * a.y + a.z * a.z + b.z * b.z;
    let q = (a.x + b.y + c.z) / 3.0;
    if p1 <= f64::EPSILON * (a.x * a.x + b.y * b.y + c.z * c.z) {
        let mut e = [a.x, b.y, c.z];
        e.sort_by(f64::total_cmp);
        return e;
    }
    let p2 = (a.x - q).powi(2) + (b.y - q).powi(2) + (c.z - q).powi(2) + 2.0 * p1;
    let p = (p2 / 6.0).sqrt();
    let bm = (*m - DMat3::from_diagonal(DVec3::splat(q))) * (1.0 / p);
    let r = (bm.determinant() / 2.0).clamp(-1.0, 1.0);
    let phi = r.acos() / 3.0;
    let e1 = q + 2.0 * p * phi.cos();
    let e3 = q + 2.0 * p * (phi + 2.0 * std::f64::consts::PI / 3.0).cos();
    let e2 = 3.0 * q - e1 - e3;
    let mut e = [e1, e2, e3];
    e.sort_by(f64::total_cmp);
    e
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn principal_moments_of_a_rotated_diagonal_tensor() {
        let r = DMat3::from_euler(glam::EulerRot::XYZ, 0.3, -0.7, 1.1);
        let m = r * DMat3::from_diagonal(DVec3::new(1.0, 2.0, 3.5)) * r.transpose();
        let e = principal_moments(&m);
        for (got, want) in e.iter().zip([1.0, 2.0, 3.5]) {
            assert!((got - want).abs() < 1e-9, "{e:?}");
        }
    }
}
