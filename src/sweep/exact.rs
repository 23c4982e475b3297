//! Exact mesh–mesh intersection: parry's BVHs pick candidate triangle pairs, and
//! each pair is decided in double precision.
//!
//! parry's own TriMesh–TriMesh `intersection_test` reports sporadic false hits
//! for long, thin triangles a fraction of a millimetre apart (seen on a 1 mm
//! post 0.3 mm from a door face, on and off from one angle to the next), which
//! would move a first contact by a whole step. Touching counts as intersecting.

use crate::fxhash::FxHashMap;
use glam::{DAffine3, DVec3, Mat3, Vec3};
use rapier3d::parry::bounding_volume::Aabb;
use rapier3d::parry::shape::TriMesh;

/// A rigid transform with its rotation as a matrix and that matrix's absolute
/// value, so a box can be carried into another frame in 30 flops: the culling
/// test runs on every visited node pair, and converting a quaternion there was
/// most of the time of a sweep.
#[derive(Clone, Copy)]
pub(super) struct BoxFrame {
    rotation: Mat3,
    abs_rotation: Mat3,
    translation: Vec3,
}

impl BoxFrame {
    pub(super) fn new(t: &DAffine3) -> BoxFrame {
        let (_, rot, trans) = t.to_scale_rotation_translation();
        let rotation = Mat3::from_quat(rot.as_quat().normalize());
        BoxFrame {
            rotation,
            abs_rotation: Mat3::from_cols(
                rotation.x_axis.abs(),
                rotation.y_axis.abs(),
                rotation.z_axis.abs(),
            ),
            translation: trans.as_vec3(),
        }
    }

    /// Centre and half extents of the box bounding `inner` carried into this frame.
    #[inline]
    fn carry(&self, inner: &Aabb) -> (Vec3, Vec3) {
        let centre = self.rotation * ((inner.mins + inner.maxs) * 0.5) + self.translation;
        let half = self.abs_rotation * ((inner.maxs - inner.mins) * 0.5);
        (centre, half)
    }

    /// Whether `inner`, carried into this frame, overlaps `outer` grown by `slack`.
    #[inline]
    fn overlaps(&self, outer: &Aabb, inner: &Aabb, slack: f32) -> bool {
        let (centre, half) = self.carry(inner);
        let half = half + Vec3::splat(slack);
        (centre - half).cmple(outer.maxs).all() && outer.mins.cmple(centre + half).all()
    }

    /// Distance between `outer` and `inner` carried into this frame: a lower bound
    /// of the distance between anything the two boxes hold.
    #[inline]
    pub(super) fn box_gap(&self, outer: &Aabb, inner: &Aabb) -> f32 {
        self.axis_gaps(outer, inner).length()
    }

    /// The gaps between `outer` and `inner` carried into this frame along each
    /// axis of the frame (0 where they overlap).
    #[inline]
    pub(super) fn axis_gaps(&self, outer: &Aabb, inner: &Aabb) -> Vec3 {
        let (below, above) = self.signed_gaps(outer, inner);
        below.max(above).max(Vec3::ZERO)
    }

    /// Along each axis of this frame, how far `inner` carried into it lies below
    /// `outer` and how far above (one at most is positive).
    #[inline]
    pub(super) fn signed_gaps(&self, outer: &Aabb, inner: &Aabb) -> (Vec3, Vec3) {
        let (centre, half) = self.carry(inner);
        (outer.mins - (centre + half), (centre - half) - outer.maxs)
    }

    /// Whether `inner`, carried into this frame, reaches the plane of triangle `i`
    /// of `mesh` (within `slack`). Large flat triangles (a panel in two triangles)
    /// have boxes that overlap a whole dense mesh; the plane prunes all of it but
    /// the band the panel actually cuts.
    #[inline]
    fn crosses_plane(&self, inner: &Aabb, mesh: &TriMesh, i: u32, slack: f32) -> bool {
        self.near_plane(inner, mesh, i, slack, 0.0)
    }

    /// Whether `inner` comes within `margin` of the plane of triangle `i`
    /// of `mesh`: farther, nothing in it is that near the triangle.
    #[inline]
    pub(super) fn near_plane(
        &self,
        inner: &Aabb,
        mesh: &TriMesh,
        i: u32,
        slack: f32,
        margin: f32,
    ) -> bool {
        let t = mesh.triangle(i);
        let n = (t.b - t.a).cross(t.c - t.a);
        let (centre, half) = self.carry(inner);
        n.dot(centre - t.a).abs() <= n.abs().dot(half + Vec3::splat(slack)) + n.length() * margin
    }
}

/// A triangle's corners in double precision with its bounding box.
pub(super) type Bounded = ([DVec3; 3], DVec3, DVec3);

/// The triangles of a leaf pair in `a`'s frame, each converted (and `b`'s
/// carried over) once per query, not once per candidate pair: touching parts
/// give thousands of pairs.
pub(super) struct LeafTriangles<'m> {
    a: &'m TriMesh,
    b: &'m TriMesh,
    ab: DAffine3,
    cache_a: FxHashMap<u32, Bounded>,
    cache_b: FxHashMap<u32, Bounded>,
}

impl<'m> LeafTriangles<'m> {
    /// `ab`: `b`'s frame seen from `a`'s.
    pub(super) fn new(a: &'m TriMesh, b: &'m TriMesh, ab: DAffine3) -> Self {
        LeafTriangles {
            a,
            b,
            ab,
            cache_a: Default::default(),
            cache_b: Default::default(),
        }
    }

    pub(super) fn get(&mut self, ia: u32, ib: u32) -> (Bounded, Bounded) {
        let bounded = |t: [DVec3; 3]| (t, t[0].min(t[1]).min(t[2]), t[0].max(t[1]).max(t[2]));
        let (a, b, ab) = (self.a, self.b, self.ab);
        let ta = *self
            .cache_a
            .entry(ia)
            .or_insert_with(|| bounded(corners(a, ia, &DAffine3::IDENTITY)));
        let tb = *self
            .cache_b
            .entry(ib)
            .or_insert_with(|| bounded(corners(b, ib, &ab)));
        (ta, tb)
    }
}

/// Whether mesh `a` posed at `pa` and mesh `b` at `pb` share a point (f64 poses
/// in the same units as the meshes).
pub fn meshes_intersect(a: &TriMesh, pa: &DAffine3, b: &TriMesh, pb: &DAffine3) -> bool {
    meshes_meet(a, pa, b, pb, triangles_intersect)
}

/// Whether some triangle of mesh `a` posed at `pa` passes through one of mesh
/// `b` at `pb` ([`triangles_cross`]): more than touching it.
pub fn meshes_cross(a: &TriMesh, pa: &DAffine3, b: &TriMesh, pb: &DAffine3) -> bool {
    meshes_meet(a, pa, b, pb, triangles_cross)
}

fn meshes_meet(
    a: &TriMesh,
    pa: &DAffine3,
    b: &TriMesh,
    pb: &DAffine3,
    meet: fn(&[DVec3; 3], &[DVec3; 3]) -> bool,
) -> bool {
    let ab = pa.inverse() * *pb;
    let (b_in_a, a_in_b) = (BoxFrame::new(&ab), BoxFrame::new(&ab.inverse()));
    // Loosen boxes so f32 rounding of the relative pose cannot drop a true pair.
    let slack = 1e-3
        + 1e-6 * (a.local_aabb().half_extents().length() + b.local_aabb().half_extents().length());
    let mut leaves = LeafTriangles::new(a, b, ab);
    // A box turned into the other frame is loose by up to √3; testing both ways
    // (each conservative) prunes far more candidate pairs under rotation.
    for (ia, ib) in a.bvh().leaf_pairs(b.bvh(), |na, nb| {
        let (ba, bb) = (na.aabb(), nb.aabb());
        let (sa, sb) = (ba.extents().length_squared(), bb.extents().length_squared());
        // The plane only pays where a triangle dwarfs the box it is tested against.
        b_in_a.overlaps(&ba, &bb, slack)
            && a_in_b.overlaps(&bb, &ba, slack)
            && na
                .leaf_data()
                .filter(|_| sa > 4.0 * sb)
                .is_none_or(|ia| b_in_a.crosses_plane(&bb, a, ia, slack))
            && nb
                .leaf_data()
                .filter(|_| sb > 4.0 * sa)
                .is_none_or(|ib| a_in_b.crosses_plane(&ba, b, ib, slack))
    }) {
        let ((ta, la, ha), (tb, lb, hb)) = leaves.get(ia, ib);
        if la.cmple(hb).all() && lb.cmple(ha).all() && meet(&ta, &tb) {
            return true;
        }
    }
    false
}

fn corners(m: &TriMesh, i: u32, t: &DAffine3) -> [DVec3; 3] {
    let tri = m.triangle(i);
    [tri.a, tri.b, tri.c].map(|p| t.transform_point3(p.as_dvec3()))
}

/// Closed-triangle intersection (Möller's interval test, with the coplanar case
/// done in 2D).
pub fn triangles_intersect(t1: &[DVec3; 3], t2: &[DVec3; 3]) -> bool {
    let n1 = (t1[1] - t1[0]).cross(t1[2] - t1[0]);
    let n2 = (t2[1] - t2[0]).cross(t2[2] - t2[0]);
    if n1.length_squared() == 0.0 || n2.length_squared() == 0.0 {
        return false; // degenerate: no area to touch
    }
    let e2 = rounding(n1, t2);
    let d2 = t2.map(|p| snap(n1.dot(p - t1[0]), e2));
    if same_side(&d2) {
        return false;
    }
    let e1 = rounding(n2, t1);
    let d1 = t1.map(|p| snap(n2.dot(p - t2[0]), e1));
    if same_side(&d1) {
        return false;
    }
    if d1.iter().all(|&d| d == 0.0) {
        return coplanar_intersect(t1, t2, n1);
    }
    let dir = n1.cross(n2);
    let axis = dir.abs().max_position();
    let (a0, a1) = interval(t1, &d1, axis);
    let (b0, b1) = interval(t2, &d2, axis);
    a0 <= b1 && b0 <= a1
}

/// Whether each triangle has corners strictly on both sides of the other's
/// plane (beyond rounding) and the two overlap along the line the planes
/// meet in: one passes through the other. Lying in one plane, or touching
/// along an edge or at a corner, is not:
/// flush parts sliding on each other (two doors on one hinge line, their
/// edges in one plane) touch all the way and never pass through.
pub fn triangles_cross(t1: &[DVec3; 3], t2: &[DVec3; 3]) -> bool {
    let n1 = (t1[1] - t1[0]).cross(t1[2] - t1[0]);
    let n2 = (t2[1] - t2[0]).cross(t2[2] - t2[0]);
    if n1.length_squared() == 0.0 || n2.length_squared() == 0.0 {
        return false;
    }
    let d2 = t2.map(|p| snap(n1.dot(p - t1[0]), rounding(n1, t2)));
    let d1 = t1.map(|p| snap(n2.dot(p - t2[0]), rounding(n2, t1)));
    let both_sides = |d: &[f64; 3]| d.iter().any(|&x| x > 0.0) && d.iter().any(|&x| x < 0.0);
    if !both_sides(&d1) || !both_sides(&d2) {
        return false;
    }
    let axis = n1.cross(n2).abs().max_position();
    let (a0, a1) = interval(t1, &d1, axis);
    let (b0, b1) = interval(t2, &d2, axis);
    // Overlapping by more than rounding: meeting end to end is touching.
    let rounding = 1e-9 * (a0.abs() + a1.abs() + b0.abs() + b1.abs());
    a0.max(b0) + rounding < a1.min(b1)
}

/// How close to zero a distance of a corner of `t` along `n` (unscaled) can be
/// and still be rounding, not separation: relative to the triangle's size.
fn rounding(n: DVec3, t: &[DVec3; 3]) -> f64 {
    let size = (t[1] - t[0])
        .length()
        .max((t[2] - t[0]).length())
        .max((t[2] - t[1]).length());
    1e-12 * n.length() * size
}

/// `d`, or 0 when it is within `rounding` of it.
fn snap(d: f64, rounding: f64) -> f64 {
    if d.abs() <= rounding { 0.0 } else { d }
}

fn same_side(d: &[f64; 3]) -> bool {
    (d[0] > 0.0 && d[1] > 0.0 && d[2] > 0.0) || (d[0] < 0.0 && d[1] < 0.0 && d[2] < 0.0)
}

/// The interval a triangle covers on the planes' intersection line, projected
/// onto coordinate `axis` (monotone along the line, so intervals compare).
fn interval(t: &[DVec3; 3], d: &[f64; 3], axis: usize) -> (f64, f64) {
    let p = t.map(|v| v[axis]);
    let mut points = Vec::with_capacity(3);
    for i in 0..3 {
        let j = (i + 1) % 3;
        if d[i] == 0.0 {
            points.push(p[i]);
        }
        if (d[i] > 0.0 && d[j] < 0.0) || (d[i] < 0.0 && d[j] > 0.0) {
            points.push(p[i] + (p[j] - p[i]) * d[i] / (d[i] - d[j]));
        }
    }
    let lo = points.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = points.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (lo, hi)
}

fn coplanar_intersect(t1: &[DVec3; 3], t2: &[DVec3; 3], n: DVec3) -> bool {
    // Drop the normal's dominant axis and work in the remaining two.
    let drop = n.abs().max_position();
    let (u, v) = match drop {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    };
    let a: Vec<(f64, f64)> = t1.iter().map(|p| (p[u], p[v])).collect();
    let b: Vec<(f64, f64)> = t2.iter().map(|p| (p[u], p[v])).collect();
    for i in 0..3 {
        for j in 0..3 {
            if segments_intersect(a[i], a[(i + 1) % 3], b[j], b[(j + 1) % 3]) {
                return true;
            }
        }
    }
    point_in_triangle(a[0], &b) || point_in_triangle(b[0], &a)
}

fn orient(a: (f64, f64), b: (f64, f64), c: (f64, f64)) -> f64 {
    (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0)
}

fn segments_intersect(p1: (f64, f64), p2: (f64, f64), q1: (f64, f64), q2: (f64, f64)) -> bool {
    let (d1, d2) = (orient(q1, q2, p1), orient(q1, q2, p2));
    let (d3, d4) = (orient(p1, p2, q1), orient(p1, p2, q2));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    let on = |a: (f64, f64), b: (f64, f64), c: (f64, f64), d: f64| {
        d == 0.0
            && c.0 >= a.0.min(b.0)
            && c.0 <= a.0.max(b.0)
            && c.1 >= a.1.min(b.1)
            && c.1 <= a.1.max(b.1)
    };
    on(q1, q2, p1, d1) || on(q1, q2, p2, d2) || on(p1, p2, q1, d3) || on(p1, p2, q2, d4)
}

fn point_in_triangle(p: (f64, f64), t: &[(f64, f64)]) -> bool {
    let (a, b, c) = (
        orient(t[0], t[1], p),
        orient(t[1], t[2], p),
        orient(t[2], t[0], p),
    );
    (a >= 0.0 && b >= 0.0 && c >= 0.0) || (a <= 0.0 && b <= 0.0 && c <= 0.0)
}

/// A triangle from three corners, for tests.
#[cfg(test)]
pub(super) fn t(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> [DVec3; 3] {
    [DVec3::from(a), DVec3::from(b), DVec3::from(c)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crossing_touching_separated_and_coplanar_triangles() {
        let base = t([0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 2.0, 0.0]);
        assert!(triangles_intersect(
            &base,
            &t([0.5, 0.5, -1.0], [0.5, 0.5, 1.0], [1.0, 0.2, 1.0])
        ));
        assert!(
            triangles_intersect(&base, &t([0.5, 0.5, 0.0], [0.5, 0.5, 1.0], [1.0, 0.2, 1.0])),
            "touching at a vertex"
        );
        assert!(!triangles_intersect(
            &base,
            &t([0.5, 0.5, 1e-9], [0.5, 0.5, 1.0], [1.0, 0.2, 1.0])
        ));
        assert!(
            !triangles_intersect(
                &base,
                &t([3.0, 3.0, -1.0], [3.0, 3.0, 1.0], [4.0, 3.0, 1.0])
            ),
            "planes cross, triangles do not"
        );
        assert!(
            triangles_intersect(&base, &t([1.0, 1.0, 0.0], [3.0, 1.0, 0.0], [1.0, 3.0, 0.0])),
            "coplanar overlap"
        );
        assert!(
            !triangles_intersect(&base, &t([3.0, 3.0, 0.0], [4.0, 3.0, 0.0], [3.0, 4.0, 0.0])),
            "coplanar apart"
        );
    }

    /// Passing through is more than touching: the parts of a rest pair away from
    /// their contact slide on each other in one plane or along an edge.
    #[test]
    fn only_triangles_passing_through_each_other_cross() {
        let base = t([0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 2.0, 0.0]);
        let pierce = t([0.5, 0.5, -1.0], [0.5, 0.5, 1.0], [1.0, 0.2, 1.0]);
        assert!(triangles_cross(&base, &pierce) && triangles_cross(&pierce, &base));
        let cases = [
            (
                t([1.0, 1.0, 0.0], [3.0, 1.0, 0.0], [1.0, 3.0, 0.0]),
                "coplanar overlap",
            ),
            (
                t([0.5, 0.5, 0.0], [0.5, 0.5, 1.0], [1.0, 0.2, 1.0]),
                "a corner on the face",
            ),
            (
                t([0.2, 0.2, 0.0], [1.0, 0.2, 0.0], [0.6, 0.2, 1.0]),
                "an edge on the face",
            ),
            // Two walls standing on one floor line, end to end: their planes meet
            // in the line x = 1, which each only reaches at its end.
            (
                t([1.0, 0.0, 0.0], [1.0, 0.0, 1.0], [1.0, 1.0, 1.0]),
                "meeting at the end",
            ),
        ];
        for (other, what) in cases {
            assert!(!triangles_cross(&base, &other), "{what}");
            assert!(!triangles_cross(&other, &base), "{what}");
        }
        // Each through the other's plane, their stretches on the line the planes
        // meet in end to end at the origin: touching at a point.
        let flat = t([0.0, -1.0, 0.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]);
        let upright = t([0.0, 0.0, -1.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]);
        assert!(triangles_intersect(&flat, &upright));
        assert!(!triangles_cross(&flat, &upright));
        let past = t([-0.1, 0.0, -1.0], [-0.1, 0.0, 1.0], [1.0, 0.0, 0.0]);
        assert!(triangles_cross(&flat, &past));
        // Just through: a corner 1e-6 past the plane.
        let dip = t([0.5, 0.5, -1e-6], [0.5, 0.5, 1.0], [1.0, 0.2, 1.0]);
        assert!(triangles_cross(&base, &dip));
    }
}
