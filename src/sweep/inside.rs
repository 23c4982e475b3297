//! Inside a closed mesh, by its winding number.
//!
//! parry's `is_inside` reads the side of the nearest face (its pseudo-normal).
//! That is exact for one non-intersecting closed surface, but robot meshes are
//! often several closed pieces overlapping in one file (PR2's arm links): a point
//! inside one piece lies nearest a face of another piece that is itself inside the
//! first, and reads outside, or the reverse. A PR2 vertex read 95 units outside an
//! elbow mesh, then 280 inside it after moving 78. The winding number counts every
//! piece: a point is inside when some piece winds around it.

use glam::{DVec3, Vec3};
use rapier3d::parry::query::Ray;
use rapier3d::parry::shape::TriMesh;

/// Rays in general position (no axis, no face diagonal of a box), so that one
/// rarely runs along a face or through an edge of an axis-aligned part.
const DIRECTIONS: [[f32; 3]; 3] = [
    [0.5773, 0.6172, 0.5345],
    [-0.6325, 0.2673, 0.7272],
    [0.3015, -0.8017, -0.5164],
];

/// Whether `p` (in the mesh's frame) lies inside `mesh`, which is closed and
/// consistently wound (either way round): its winding number, counted as signed
/// crossings of a ray, is not 0. Three rays vote, so that one passing through
/// an edge (counted by both faces, or neither) does not decide alone.
pub fn winds_around(mesh: &TriMesh, p: Vec3) -> bool {
    let votes = DIRECTIONS
        .iter()
        .filter(|d| winding_along(mesh, p, Vec3::from_array(**d)) != 0)
        .count();
    votes >= 2
}

/// Faces crossed leaving along `dir` minus faces crossed entering, by their
/// winding.
fn winding_along(mesh: &TriMesh, p: Vec3, dir: Vec3) -> i32 {
    let ray = Ray::new(p, dir);
    let (o, d) = (p.as_dvec3(), dir.as_dvec3());
    mesh.bvh()
        .leaves(|node| node.cast_ray(&ray, f32::MAX) < f32::MAX)
        .filter_map(|i| {
            let t = mesh.triangle(i);
            crossing([t.a, t.b, t.c].map(|v| v.as_dvec3()), o, d)
        })
        .sum()
}

/// +1 when the ray from `o` along `d` leaves through triangle `t` (its normal
/// along `d`), −1 when it enters, `None` when it misses (Möller–Trumbore, in
/// f64).
fn crossing(t: [DVec3; 3], o: DVec3, d: DVec3) -> Option<i32> {
    let (e1, e2) = (t[1] - t[0], t[2] - t[0]);
    let pv = d.cross(e2);
    let det = e1.dot(pv);
    if det.abs() < 1e-18 * e1.length_squared().max(e2.length_squared()) {
        return None;
    }
    let s = o - t[0];
    let u = s.dot(pv) / det;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let qv = s.cross(e1);
    let v = d.dot(qv) / det;
    if v < 0.0 || u + v > 1.0 || e2.dot(qv) / det <= 0.0 {
        return None;
    }
    // det = e1·(d×e2) = −d·(e1×e2): negative when the ray leaves.
    Some(if det < 0.0 { 1 } else { -1 })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A closed box `[lo, hi]`, outward-wound unless `inward`; `offset` shifts
    /// the vertex indices (to put several boxes in one mesh).
    fn cube(lo: Vec3, hi: Vec3, offset: u32, inward: bool) -> (Vec<Vec3>, Vec<[u32; 3]>) {
        let m = crate::mesh::primitive::cuboid(hi - lo);
        let centre = (lo + hi) * 0.5;
        let v = m.vertices.iter().map(|p| *p + centre).collect();
        let t = m
            .triangles
            .iter()
            .map(|t| {
                let t = t.map(|i| i + offset);
                if inward { [t[0], t[2], t[1]] } else { t }
            })
            .collect();
        (v, t)
    }

    fn mesh(parts: &[(Vec<Vec3>, Vec<[u32; 3]>)]) -> TriMesh {
        let (mut v, mut t) = (Vec::new(), Vec::new());
        for (pv, pt) in parts {
            v.extend(pv);
            t.extend(pt);
        }
        TriMesh::new(v, t).unwrap()
    }

    #[test]
    fn a_box_winds_around_its_inside_only_either_way_round() {
        for inward in [false, true] {
            let m = mesh(&[cube(Vec3::ZERO, Vec3::ONE, 0, inward)]);
            assert!(winds_around(&m, Vec3::splat(0.5)));
            assert!(winds_around(&m, Vec3::new(0.01, 0.99, 0.5)));
            assert!(!winds_around(&m, Vec3::new(1.5, 0.5, 0.5)));
            assert!(!winds_around(&m, Vec3::new(-0.01, 0.5, 0.5)));
            // Level with a face and an edge: rays start on their planes.
            assert!(!winds_around(&m, Vec3::new(2.0, 1.0, 1.0)));
        }
    }

    /// Two boxes overlapping in one mesh, x in [0, 2] and [1, 3]: every point of
    /// either is inside. At x = 0.98 the nearest face is the second box's x = 1,
    /// facing away from the point: parry's pseudo-normal test reads outside.
    #[test]
    fn overlapping_closed_pieces_are_inside_wherever_one_is() {
        let a = cube(Vec3::ZERO, Vec3::new(2.0, 1.0, 1.0), 0, false);
        let b = cube(Vec3::new(1.0, 0.0, 0.0), Vec3::new(3.0, 1.0, 1.0), 8, false);
        let m = mesh(&[a, b]);
        for x in [0.5, 0.98, 1.02, 1.5, 1.98, 2.02, 2.5] {
            assert!(winds_around(&m, Vec3::new(x, 0.5, 0.5)), "x = {x}");
        }
        use rapier3d::parry::query::PointQuery;
        assert!(
            !m.project_local_point(Vec3::new(0.98, 0.5, 0.5), false)
                .is_inside
        );
        assert!(!winds_around(&m, Vec3::new(3.2, 0.5, 0.5)));
    }
}
