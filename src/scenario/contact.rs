//! Closed-form first contacts of a flat face sweeping onto a convex corner set.

use glam::DVec2;

/// A face rotating about the origin: in its own frame it is the line y' = `face`
/// for x' ∈ [0, `len`], and a rotation by q maps (x', y') to
/// (x' cos q + y' sin q, −x' sin q + y' cos q) (clockwise for q > 0). Returns the
/// smallest q ∈ (0, π) at which the face meets one of `corners` (fixed points),
/// i.e. the first corner whose face-frame y' rises to `face`.
pub fn rotating_face_hits_corner(face: f64, len: f64, corners: &[DVec2]) -> Option<f64> {
    let mut best: Option<f64> = None;
    for c in corners {
        // Face-frame coordinates of a fixed point: (x cos q − y sin q, x sin q + y cos q).
        // y'(q) = ρ sin(q + φ) with ρ = |c|, φ = atan2(c.y, c.x).
        let (rho, phi) = (c.length(), c.y.atan2(c.x));
        if rho <= face.abs() {
            continue;
        }
        let base = (face / rho).asin();
        for q in [base - phi, std::f64::consts::PI - base - phi] {
            let q = q.rem_euclid(std::f64::consts::TAU);
            if q <= 0.0 || q >= std::f64::consts::PI {
                continue;
            }
            let x = c.x * q.cos() - c.y * q.sin();
            // The face must reach the corner on its way (approaching from y' < face).
            let slope = rho * (q + phi).cos();
            if (0.0..=len).contains(&x) && slope > 0.0 && best.is_none_or(|b| q < b) {
                best = Some(q);
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_face_along_x_meets_a_corner_below_the_axis() {
        // Face y' = 0 along x' ∈ [0, 2]; corner at (1, -1): reached at q = 45°... but the
        // face approaches from y' < 0 only if the corner starts above it in the face frame.
        let q = rotating_face_hits_corner(0.0, 2.0, &[DVec2::new(1.0, 1.0)]);
        assert!(q.is_none());
        let q = rotating_face_hits_corner(0.0, 2.0, &[DVec2::new(1.0, -1.0)]).unwrap();
        assert!((q - std::f64::consts::FRAC_PI_4).abs() < 1e-12, "{q}");
    }
}
