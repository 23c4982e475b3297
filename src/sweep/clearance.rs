//! Whether two posed triangle meshes are at least some distance apart, for
//! conservative advancement: a pair that is `d` apart cannot touch before some
//! surface point has moved `d`, so its exact test can wait until then.
//!
//! A decision rather than the distance itself: only node pairs whose
//! (conservatively carried) boxes come within `d` are opened, so the cost
//! follows the geometry near the pair's closest approach, not the size of both
//! meshes. Leaf pairs get the exact triangle–triangle distance in f64.

use super::exact::{BoxFrame, TriangleCache, corners, triangles_intersect};
use glam::{DAffine3, DVec3};
use rapier3d::parry::shape::TriMesh;

/// Whether `a` posed at `pa` and `b` at `pb` are at least `d` apart everywhere
/// (same units as the meshes). Never true for meshes that are closer.
pub fn meshes_apart(a: &TriMesh, pa: &DAffine3, b: &TriMesh, pb: &DAffine3, d: f64) -> bool {
    let ab = pa.inverse() * *pb;
    let (b_in_a, a_in_b) = (BoxFrame::new(&ab), BoxFrame::new(&ab.inverse()));
    // The f32 box transforms round; shrinking every box gap by this keeps the
    // pruning conservative (as the slack does in `meshes_intersect`).
    let slack = 1e-3
        + 1e-6 * (a.local_aabb().half_extents().length() + b.local_aabb().half_extents().length());
    let mut cache_a = TriangleCache::default();
    let mut cache_b = TriangleCache::default();
    let bounded = |t: [DVec3; 3]| (t, t[0].min(t[1]).min(t[2]), t[0].max(t[1]).max(t[2]));
    let near = a.bvh().leaf_pairs(b.bvh(), |na, nb| {
        let (ba, bb) = (na.aabb(), nb.aabb());
        let gap = b_in_a.box_gap(&ba, &bb).max(a_in_b.box_gap(&bb, &ba)) - slack;
        (gap as f64) < d
    });
    for (ia, ib) in near {
        let (ta, la, ha) = *cache_a
            .entry(ia)
            .or_insert_with(|| bounded(corners(a, ia, &DAffine3::IDENTITY)));
        let (tb, lb, hb) = *cache_b
            .entry(ib)
            .or_insert_with(|| bounded(corners(b, ib, &ab)));
        let box_gap = (la - hb).max(lb - ha).max(DVec3::ZERO).length();
        if box_gap < d && triangle_distance(&ta, &tb) < d {
            return false;
        }
    }
    true
}

/// Distance between two closed triangles: 0 if they meet, else the least of the
/// six vertex–triangle and nine edge–edge distances (where disjoint triangles
/// attain their minimum).
pub fn triangle_distance(t1: &[DVec3; 3], t2: &[DVec3; 3]) -> f64 {
    if triangles_intersect(t1, t2) {
        return 0.0;
    }
    let mut d2 = f64::INFINITY;
    for p in t1 {
        d2 = d2.min((closest_on_triangle(*p, t2) - *p).length_squared());
    }
    for p in t2 {
        d2 = d2.min((closest_on_triangle(*p, t1) - *p).length_squared());
    }
    for i in 0..3 {
        for j in 0..3 {
            let (p, q) = segment_closest(t1[i], t1[(i + 1) % 3], t2[j], t2[(j + 1) % 3]);
            d2 = d2.min((p - q).length_squared());
        }
    }
    d2.sqrt()
}

/// The point of triangle `t` closest to `p` (by Voronoi regions of its vertices,
/// edges and face; degenerate triangles fall through to their edges).
fn closest_on_triangle(p: DVec3, t: &[DVec3; 3]) -> DVec3 {
    let [a, b, c] = *t;
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = va + vb + vc;
    if denom.abs() <= f64::MIN_POSITIVE || !denom.is_finite() {
        // No face to project on: the nearest of the three edges.
        return [(a, b), (b, c), (c, a)]
            .into_iter()
            .map(|(s, e)| segment_closest(p, p, s, e).1)
            .min_by(|x, y| {
                (*x - p)
                    .length_squared()
                    .total_cmp(&(*y - p).length_squared())
            })
            .unwrap_or(a);
    }
    a + ab * (vb / denom) + ac * (vc / denom)
}

/// Closest points of segments `p1 q1` and `p2 q2` (either may be a point).
fn segment_closest(p1: DVec3, q1: DVec3, p2: DVec3, q2: DVec3) -> (DVec3, DVec3) {
    let (d1, d2, r) = (q1 - p1, q2 - p2, p1 - p2);
    let (a, e, f) = (d1.length_squared(), d2.length_squared(), d2.dot(r));
    let tiny = 1e-300;
    let (s, t) = if a <= tiny && e <= tiny {
        (0.0, 0.0)
    } else if a <= tiny {
        (0.0, (f / e).clamp(0.0, 1.0))
    } else {
        let c = d1.dot(r);
        if e <= tiny {
            ((-c / a).clamp(0.0, 1.0), 0.0)
        } else {
            let b = d1.dot(d2);
            let denom = a * e - b * b;
            let mut s = if denom > 0.0 {
                ((b * f - c * e) / denom).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let mut t = (b * s + f) / e;
            if t < 0.0 {
                t = 0.0;
                s = (-c / a).clamp(0.0, 1.0);
            } else if t > 1.0 {
                t = 1.0;
                s = ((b - c) / a).clamp(0.0, 1.0);
            }
            (s, t)
        }
    };
    (p1 + d1 * s, p2 + d2 * t)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> [DVec3; 3] {
        [DVec3::from(a), DVec3::from(b), DVec3::from(c)]
    }

    #[test]
    fn triangle_distances_match_closed_forms() {
        let base = t([0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 2.0, 0.0]);
        // Vertex above the face.
        let above = t([0.5, 0.5, 1.5], [0.5, 0.5, 3.0], [1.0, 0.2, 3.0]);
        assert!((triangle_distance(&base, &above) - 1.5).abs() < 1e-12);
        // Crossing edges 0.25 apart: x-axis edge vs a skew edge above it.
        let skew = t([1.0, -1.0, 0.25], [1.0, 1.0, 0.25], [1.0, 0.0, 5.0]);
        assert!((triangle_distance(&base, &skew) - 0.25).abs() < 1e-12);
        // Beside the hypotenuse, in plane: distance from (2,2,0) to x+y=2 is √2.
        let side = t([2.0, 2.0, 0.0], [3.0, 2.0, 0.0], [2.0, 3.0, 0.0]);
        assert!((triangle_distance(&base, &side) - 2f64.sqrt()).abs() < 1e-12);
        // Crossing triangles.
        let cross = t([0.5, 0.5, -1.0], [0.5, 0.5, 1.0], [1.0, 0.2, 1.0]);
        assert_eq!(triangle_distance(&base, &cross), 0.0);
    }

    #[test]
    fn boxes_are_apart_by_their_gap_and_no_more() {
        use crate::mesh::primitive::cuboid;
        let make = |half: f32| {
            let m = cuboid(glam::Vec3::splat(2.0 * half));
            TriMesh::new(m.vertices, m.triangles).unwrap()
        };
        let (a, b) = (make(1.0), make(0.5));
        let pa = DAffine3::IDENTITY;
        for gap in [0.01, 0.3, 2.0] {
            let pb = DAffine3::from_translation(DVec3::new(1.5 + gap, 0.2, -0.1));
            assert!(meshes_apart(&a, &pa, &b, &pb, gap * 0.999), "gap {gap}");
            assert!(!meshes_apart(&a, &pa, &b, &pb, gap * 1.001), "gap {gap}");
        }
        let touching = DAffine3::from_translation(DVec3::new(1.5, 0.0, 0.0));
        assert!(!meshes_apart(&a, &pa, &b, &touching, 1e-9));
        // Turned 45° about z, edge towards a: that edge is 0.5·√2 from b's centre.
        let turn = DAffine3::from_translation(DVec3::new(2.0, 0.0, 0.0))
            * DAffine3::from_rotation_z(std::f64::consts::FRAC_PI_4);
        let gap = 1.0 - 0.5 * 2f64.sqrt();
        assert!(meshes_apart(&a, &pa, &b, &turn, gap * 0.999));
        assert!(!meshes_apart(&a, &pa, &b, &turn, gap * 1.001));
    }
}
