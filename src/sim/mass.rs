//! Mass properties of solids: exact for closed polyhedra and for the URDF primitives.
//!
//! The polyhedral formulas come from the divergence theorem applied to the signed
//! tetrahedra a closed, consistently oriented surface spans with a reference point
//! (the same integrals Mirtich 1996 evaluates face by face). They are exact in real
//! arithmetic, so a box, an L-shaped prism or an N-gon prism matches its closed form to
//! rounding. Everything is in double precision about a reference point near the
//! mesh, because second moments about a far origin cancel catastrophically.

use glam::{DAffine3, DMat3, DVec3};

/// Mass, centre of mass and inertia tensor about the centre of mass, all in the frame
/// the geometry was given in (the link frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassProperties {
    pub mass: f64,
    pub com: DVec3,
    pub inertia: DMat3,
}

impl MassProperties {
    pub const ZERO: MassProperties = MassProperties {
        mass: 0.0,
        com: DVec3::ZERO,
        inertia: DMat3::ZERO,
    };

    /// The solid bounded by a closed, consistently oriented triangle surface, at
    /// `density`. Inward-facing surfaces (negative volume) are accepted; `None` when
    /// the enclosed volume is zero or not finite.
    pub fn of_closed_surface(
        vertices: &[DVec3],
        triangles: &[[u32; 3]],
        density: f64,
    ) -> Option<MassProperties> {
        let origin = *vertices.first()?;
        let mut volume = 0.0;
        let mut first = DVec3::ZERO;
        // ∫ x xᵀ dV about `origin`, accumulated as a symmetric matrix.
        let mut second = DMat3::ZERO;
        for t in triangles {
            let [a, b, c] = t.map(|i| vertices[i as usize] - origin);
            let v = a.dot(b.cross(c)) / 6.0;
            let s = a + b + c;
            volume += v;
            first += v * s / 4.0;
            second += (outer(a, a) + outer(b, b) + outer(c, c) + outer(s, s)) * (v / 20.0);
        }
        if !volume.is_finite() || volume.abs() < f64::MIN_POSITIVE {
            return None;
        }
        let com_local = first / volume;
        let mass = (density * volume).abs();
        // Second moments about the centre of mass; the sign of `volume` cancels here.
        let c = (second - outer(com_local, com_local) * volume) * (density * volume.signum());
        Some(MassProperties {
            mass,
            com: com_local + origin,
            inertia: inertia_from_second_moment(c),
        })
    }

    /// A solid box of `size`, centred at the origin.
    pub fn solid_box(size: DVec3, density: f64) -> MassProperties {
        let m = density * size.x * size.y * size.z;
        let s = size * size;
        MassProperties {
            mass: m,
            com: DVec3::ZERO,
            inertia: DMat3::from_diagonal(DVec3::new(s.y + s.z, s.x + s.z, s.x + s.y) * (m / 12.0)),
        }
    }

    /// A solid cylinder along z, centred at the origin (the URDF convention).
    pub fn solid_cylinder(radius: f64, length: f64, density: f64) -> MassProperties {
        let m = density * std::f64::consts::PI * radius * radius * length;
        let side = m * (3.0 * radius * radius + length * length) / 12.0;
        MassProperties {
            mass: m,
            com: DVec3::ZERO,
            inertia: DMat3::from_diagonal(DVec3::new(side, side, m * radius * radius / 2.0)),
        }
    }

    pub fn solid_sphere(radius: f64, density: f64) -> MassProperties {
        let m = density * 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3);
        MassProperties {
            mass: m,
            com: DVec3::ZERO,
            inertia: DMat3::from_diagonal(DVec3::splat(0.4 * m * radius * radius)),
        }
    }

    /// A capsule along z: a cylinder of `length` with two hemispherical caps.
    pub fn solid_capsule(radius: f64, length: f64, density: f64) -> MassProperties {
        let pi = std::f64::consts::PI;
        let (r, h) = (radius, length);
        let mc = density * pi * r * r * h;
        let ms = density * 4.0 / 3.0 * pi * r.powi(3);
        let izz = mc * r * r / 2.0 + 0.4 * ms * r * r;
        // Each hemisphere's centroid sits 3r/8 past the cylinder's end.
        let ixx = mc * (3.0 * r * r + h * h) / 12.0
            + ms * (0.4 * r * r + h * h / 4.0 + 3.0 * h * r / 8.0);
        MassProperties {
            mass: mc + ms,
            com: DVec3::ZERO,
            inertia: DMat3::from_diagonal(DVec3::new(ixx, ixx, izz)),
        }
    }

    /// The same body seen from a frame in which its own frame sits at `pose` (rigid).
    pub fn transformed(&self, pose: &DAffine3) -> MassProperties {
        let r = pose.matrix3;
        MassProperties {
            mass: self.mass,
            com: pose.transform_point3(self.com),
            inertia: r * self.inertia * r.transpose(),
        }
    }

    /// The union of bodies that do not overlap (parallel-axis theorem).
    pub fn combine(parts: &[MassProperties]) -> MassProperties {
        let mass: f64 = parts.iter().map(|p| p.mass).sum();
        if mass <= 0.0 {
            return MassProperties::ZERO;
        }
        let com = parts.iter().map(|p| p.com * p.mass).sum::<DVec3>() / mass;
        let inertia = parts
            .iter()
            .map(|p| p.inertia + steiner(p.mass, p.com - com))
            .fold(DMat3::ZERO, |a, b| a + b);
        MassProperties { mass, com, inertia }
    }

    /// Principal moments, ascending.
    pub fn principal_moments(&self) -> [f64; 3] {
        crate::checks::inertial::principal_moments(&self.inertia)
    }
}

/// Inertia of a point mass `m` at offset `d`: m (|d|² 1 − d dᵀ).
pub fn steiner(m: f64, d: DVec3) -> DMat3 {
    (DMat3::from_diagonal(DVec3::splat(d.length_squared())) - outer(d, d)) * m
}

fn outer(a: DVec3, b: DVec3) -> DMat3 {
    DMat3::from_cols(a * b.x, a * b.y, a * b.z)
}

fn inertia_from_second_moment(c: DMat3) -> DMat3 {
    let trace = c.x_axis.x + c.y_axis.y + c.z_axis.z;
    DMat3::from_diagonal(DVec3::splat(trace)) - c
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs().max(1e-300)
    }

    fn assert_mat(a: DMat3, b: DMat3, tol: f64) {
        let scale = b.to_cols_array().iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for (x, y) in a.to_cols_array().iter().zip(b.to_cols_array()) {
            assert!((x - y).abs() <= tol * scale, "{a} vs {b}");
        }
    }

    /// A closed prism over a convex polygon (counter-clockwise), from z = 0 to h.
    fn prism(polygon: &[(f64, f64)], h: f64) -> (Vec<DVec3>, Vec<[u32; 3]>) {
        let n = polygon.len() as u32;
        let mut v: Vec<DVec3> = polygon
            .iter()
            .map(|&(x, y)| DVec3::new(x, y, 0.0))
            .collect();
        v.extend(polygon.iter().map(|&(x, y)| DVec3::new(x, y, h)));
        let mut t = Vec::new();
        for i in 1..n - 1 {
            t.push([0, i + 1, i]); // bottom, facing -z
            t.push([n, n + i, n + i + 1]); // top, facing +z
        }
        for i in 0..n {
            let j = (i + 1) % n;
            t.push([i, j, n + j]);
            t.push([i, n + j, n + i]);
        }
        (v, t)
    }

    fn box_mesh(size: DVec3, centre: DVec3) -> (Vec<DVec3>, Vec<[u32; 3]>) {
        let h = size / 2.0;
        let (mut v, t) = prism(
            &[(-h.x, -h.y), (h.x, -h.y), (h.x, h.y), (-h.x, h.y)],
            size.z,
        );
        for p in &mut v {
            *p += centre - DVec3::new(0.0, 0.0, h.z);
        }
        (v, t)
    }

    #[test]
    fn box_mesh_matches_closed_form_and_primitive() {
        let size = DVec3::new(0.3, 0.7, 1.1);
        let (v, t) = box_mesh(size, DVec3::new(2.0, -1.0, 5.0));
        let got = MassProperties::of_closed_surface(&v, &t, 640.0).unwrap();
        let want = MassProperties::solid_box(size, 640.0);
        assert!(rel(got.mass, 640.0 * 0.3 * 0.7 * 1.1) < 1e-12);
        assert!((got.com - DVec3::new(2.0, -1.0, 5.0)).length() < 1e-12);
        assert_mat(got.inertia, want.inertia, 1e-9);
        // Reversed winding (inward normals) gives the same solid.
        let flipped: Vec<[u32; 3]> = t.iter().map(|&[a, b, c]| [a, c, b]).collect();
        let again = MassProperties::of_closed_surface(&v, &flipped, 640.0).unwrap();
        assert!(rel(again.mass, got.mass) < 1e-12);
        assert_mat(again.inertia, got.inertia, 1e-12);
    }

    #[test]
    fn regular_prism_matches_its_closed_form_and_tends_to_the_cylinder() {
        // A regular N-gon of circumradius R: polar moment per unit area about the
        // centre is R² (2 + cos θ) / 6 with θ = 2π / N, and Ixx = Iyy by symmetry.
        let (r, h, rho) = (0.2, 0.9, 1000.0);
        for n in [6usize, 64, 1024] {
            let theta = std::f64::consts::TAU / n as f64;
            let poly: Vec<(f64, f64)> = (0..n)
                .map(|i| (r * (i as f64 * theta).cos(), r * (i as f64 * theta).sin()))
                .collect();
            let (v, t) = prism(&poly, h);
            let got = MassProperties::of_closed_surface(&v, &t, rho).unwrap();
            let area = n as f64 / 2.0 * r * r * theta.sin();
            let m = rho * area * h;
            let izz = m * r * r * (2.0 + theta.cos()) / 6.0;
            let ixx = izz / 2.0 + m * h * h / 12.0;
            assert!(rel(got.mass, m) < 1e-9, "n={n}");
            assert!((got.com - DVec3::new(0.0, 0.0, h / 2.0)).length() < 1e-12);
            assert_mat(
                got.inertia,
                DMat3::from_diagonal(DVec3::new(ixx, ixx, izz)),
                1e-9,
            );
            let cyl = MassProperties::solid_cylinder(r, h, rho);
            // The inscribed polygon loses area ∝ θ²: 1024 sides are within 1e-5.
            let gap = rel(got.mass, cyl.mass);
            assert!(gap < 1.1 * theta * theta / 6.0, "n={n}: {gap}");
        }
    }

    #[test]
    fn l_prism_matches_the_sum_of_its_two_boxes() {
        // An L: a 0.6 × 0.2 foot and a 0.2 × 0.4 upright above its left end, 0.3 deep.
        let poly = [
            (0.0, 0.0),
            (0.6, 0.0),
            (0.6, 0.2),
            (0.2, 0.2),
            (0.2, 0.6),
            (0.0, 0.6),
        ];
        // The L is not convex: fan it from a vertex whose fan stays inside (0.2, 0.2).
        let (mut v, _) = prism(&poly, 0.3);
        let n = poly.len() as u32;
        let mut t = Vec::new();
        let pivot = 3u32; // (0.2, 0.2) sees every edge of the L
        for i in 0..n {
            let j = (i + 1) % n;
            if i == pivot || j == pivot {
                continue;
            }
            t.push([pivot, j, i]);
            t.push([n + pivot, n + i, n + j]);
        }
        for i in 0..n {
            let j = (i + 1) % n;
            t.push([i, j, n + j]);
            t.push([i, n + j, n + i]);
        }
        for p in &mut v {
            *p -= DVec3::new(0.1, 0.1, 0.0);
        }
        let got = MassProperties::of_closed_surface(&v, &t, 2700.0).unwrap();
        let foot = MassProperties::solid_box(DVec3::new(0.6, 0.2, 0.3), 2700.0)
            .transformed(&DAffine3::from_translation(DVec3::new(0.2, 0.0, 0.15)));
        let upright = MassProperties::solid_box(DVec3::new(0.2, 0.4, 0.3), 2700.0)
            .transformed(&DAffine3::from_translation(DVec3::new(0.0, 0.3, 0.15)));
        let want = MassProperties::combine(&[foot, upright]);
        assert!(rel(got.mass, 2700.0 * 0.2 * 0.3) < 1e-9);
        assert!((got.com - want.com).length() < 1e-12);
        assert_mat(got.inertia, want.inertia, 1e-9);
        // The L has a product of inertia: it is not diagonal.
        assert!(want.inertia.y_axis.x.abs() > 1e-3);
    }

    #[test]
    fn capsule_and_rotation() {
        // A capsule of zero length is a sphere.
        let c = MassProperties::solid_capsule(0.3, 0.0, 10.0);
        let s = MassProperties::solid_sphere(0.3, 10.0);
        assert!(rel(c.mass, s.mass) < 1e-12);
        assert_mat(c.inertia, s.inertia, 1e-12);
        // Rotating a box 90° about z swaps its x and y moments.
        let b = MassProperties::solid_box(DVec3::new(1.0, 2.0, 3.0), 1.0);
        let r = b.transformed(&DAffine3::from_rotation_z(std::f64::consts::FRAC_PI_2));
        assert!(rel(r.inertia.x_axis.x, b.inertia.y_axis.y) < 1e-12);
        let vals = b
            .transformed(&DAffine3::from_quat(glam::DQuat::from_euler(
                glam::EulerRot::ZYX,
                0.3,
                -0.7,
                1.1,
            )))
            .principal_moments();
        let mut want = [b.inertia.x_axis.x, b.inertia.y_axis.y, b.inertia.z_axis.z];
        want.sort_by(f64::total_cmp);
        for k in 0..3 {
            assert!(rel(vals[k], want[k]) < 1e-9);
        }
    }
}
