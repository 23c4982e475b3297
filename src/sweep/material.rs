//! Which side of a face is its part's material, decided by ray parity.
//!
//! A point leaving a solid through its surface crosses a face just as a point
//! entering it does; only the second is a penetration. PartNet parts carry no
//! usable orientation (every face is doubled, one per side, for two-sided
//! rendering), so the side is decided from the geometry: rays leave the face
//! on each side, and a side is inside the part when every ray from it crosses
//! the part's surface an odd number of times.
//!
//! * A face with one side inside and the other outside on all rays bounds a
//!   solid (closed, or closed up to cracks no ray went through).
//! * A face where neither side is inside (a lone sheet, a double-sided panel
//!   with no thickness), or where the rays disagree, is a sheet: crossing it
//!   either way counts.
//! * The solid side must also be thin: its first crossing within
//!   [`MAX_THICKNESS`] of the part's size on every ray. The single-sheet
//!   walls of a box open on one side look solid from inside (rays across the
//!   cavity hit the far wall) but their "material" is the whole cavity: they
//!   are sheets, so a drawer pushed through the back wall is seen. A bulky
//!   closed part gets sheets too, which only costs the exit rule there.
//!
//! Coincident faces (the doubled ones) and faces sharing the edge a ray passes
//! through are one crossing: hits at the same distance count once.

use glam::DVec3;
use rapier3d::parry::query::Ray;
use rapier3d::parry::shape::TriMesh;

/// The normal points out of the part's material.
pub const OUTWARD: i8 = 1;
/// The normal points into the part's material.
pub const INWARD: i8 = -1;
/// No side is the part's material.
pub const SHEET: i8 = 0;

/// Spread of the rays about the normal (tangent of the half-angle): wide
/// enough that rays into an open cavity reach both its opening and its walls.
const SPREAD: f64 = 0.6;

/// Thickest material a face may bound, as a fraction of its part's size: the
/// walls, panels and rims of real parts are thin; a box open on one side, made
/// of single sheets, has rays from its walls cross the cavity to the far wall
/// (an odd count, as from inside a solid), and this is what tells it apart.
pub const MAX_THICKNESS: f64 = 0.25;

/// The material side of each face of `faces` (a part of `part`, in the same
/// frame), as [`OUTWARD`], [`INWARD`] or [`SHEET`].
pub fn sides(faces: &TriMesh, part: &TriMesh) -> Vec<i8> {
    let aabb = part.local_aabb();
    let size = (aabb.maxs - aabb.mins).length() as f64;
    let eps = 1e-6 * size.max(f64::MIN_POSITIVE);
    (0..faces.num_triangles() as u32)
        .map(|f| side(corners(faces, f), part, eps, MAX_THICKNESS * size))
        .collect()
}

fn corners(m: &TriMesh, f: u32) -> [DVec3; 3] {
    let t = m.triangle(f);
    [t.a, t.b, t.c].map(|p| p.as_dvec3())
}

/// The material side of the face with corners `c`, by rays against `part`;
/// a solid side must end within `thickness`.
fn side(c: [DVec3; 3], part: &TriMesh, eps: f64, thickness: f64) -> i8 {
    let n = (c[1] - c[0]).cross(c[2] - c[0]).normalize_or_zero();
    if n == DVec3::ZERO {
        return SHEET;
    }
    let centre = (c[0] + c[1] + c[2]) / 3.0;
    let inside = |s: f64| -> Option<bool> {
        let hits = directions(n * s).map(|d| crossings(part, centre + n * (s * eps), d, eps));
        let odd = hits.iter().all(|h| h.count % 2 == 1);
        let even = hits.iter().all(|h| h.count % 2 == 0);
        let thin = hits.iter().all(|h| h.first <= thickness);
        (even || (odd && thin)).then_some(odd)
    };
    match (inside(1.0), inside(-1.0)) {
        (Some(false), Some(true)) => OUTWARD,
        (Some(true), Some(false)) => INWARD,
        _ => SHEET,
    }
}

/// Five directions about `n`: `n` and four tilted by [`SPREAD`].
fn directions(n: DVec3) -> [DVec3; 5] {
    let (u, v) = n.any_orthonormal_pair();
    [
        n,
        (n + u * SPREAD).normalize(),
        (n - u * SPREAD).normalize(),
        (n + v * SPREAD).normalize(),
        (n - v * SPREAD).normalize(),
    ]
}

/// What a ray met: how many crossings (hits within `eps` of each other are
/// one) and how far the first was.
struct Hits {
    count: usize,
    first: f64,
}

/// The crossings of `part`'s surface by the ray from `o` along `d`.
fn crossings(part: &TriMesh, o: DVec3, d: DVec3, eps: f64) -> Hits {
    let ray = Ray::new(o.as_vec3(), d.as_vec3());
    let mut ts: Vec<f64> = part
        .bvh()
        .leaves(|node| node.cast_ray(&ray, f32::MAX) < f32::MAX)
        .filter_map(|i| {
            let t = part.triangle(i);
            hit(o, d, [t.a, t.b, t.c].map(|p| p.as_dvec3()))
        })
        .filter(|&t| t > 0.0)
        .collect();
    ts.sort_by(f64::total_cmp);
    let mut count = 0;
    let mut last = f64::NEG_INFINITY;
    for &t in &ts {
        if t - last > eps {
            count += 1;
        }
        last = t;
    }
    Hits {
        count,
        first: ts.first().copied().unwrap_or(f64::INFINITY),
    }
}

/// Ray–triangle intersection distance (Möller–Trumbore), edges included.
fn hit(o: DVec3, d: DVec3, c: [DVec3; 3]) -> Option<f64> {
    let (e1, e2) = (c[1] - c[0], c[2] - c[0]);
    let p = d.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-300 {
        return None;
    }
    let inv = 1.0 / det;
    let s = o - c[0];
    let u = s.dot(p) * inv;
    let q = s.cross(e1);
    let v = d.dot(q) * inv;
    let tol = 1e-12;
    if u < -tol || v < -tol || u + v > 1.0 + tol {
        return None;
    }
    Some(e2.dot(q) * inv)
}

#[cfg(test)]
pub(crate) mod fixtures {
    use glam::Vec3;
    use rapier3d::parry::shape::TriMesh;

    /// The box from `lo` to `hi` (the URDF `<box>` primitive, moved), each face doubled
    /// when `doubled` (both windings, as PartNet ships them), without its +z face when `open`.
    pub(crate) fn cuboid(lo: Vec3, hi: Vec3, doubled: bool, open: bool) -> TriMesh {
        let b = crate::mesh::primitive::cuboid(hi - lo);
        let v: Vec<Vec3> = b.vertices.iter().map(|p| *p + (lo + hi) * 0.5).collect();
        let top = |t: &[u32; 3]| t.iter().all(|&i| b.vertices[i as usize].z > 0.0);
        let mut f: Vec<[u32; 3]> = b
            .triangles
            .iter()
            .filter(|t| !(open && top(t)))
            .copied()
            .collect();
        if doubled {
            let flipped: Vec<[u32; 3]> = f.iter().map(|t| [t[0], t[2], t[1]]).collect();
            f.extend(flipped);
        }
        TriMesh::new(v, f).unwrap()
    }
}

#[cfg(test)]
mod tests {
    use super::fixtures::cuboid;
    use super::*;
    use glam::Vec3;

    #[test]
    fn a_closed_panel_has_its_material_inside_whatever_its_winding() {
        let m = cuboid(Vec3::ZERO, Vec3::new(1.0, 0.5, 0.1), true, false);
        let s = sides(&m, &m);
        for (f, side) in s.iter().enumerate() {
            let t = m.triangle(f as u32);
            let n = (t.b - t.a).cross(t.c - t.a);
            if n.z.abs() < 0.5 * n.length() {
                // The rims: material 1 or 0.5 deep, thicker than a quarter of the part.
                assert_eq!(*side, SHEET, "face {f}");
                continue;
            }
            // Doubled faces: each winding gets the side its own normal gives.
            let centre = (t.a + t.b + t.c) / 3.0;
            let outward = (centre - Vec3::new(0.5, 0.25, 0.05)).dot(n) > 0.0;
            assert_eq!(*side, if outward { OUTWARD } else { INWARD }, "face {f}");
        }
    }

    #[test]
    fn a_box_open_on_one_side_and_a_lone_sheet_are_sheets() {
        let open = cuboid(Vec3::ZERO, Vec3::ONE, true, true);
        assert!(sides(&open, &open).iter().all(|&s| s == SHEET));
        let sheet = TriMesh::new(
            vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y],
            vec![[0, 1, 2], [0, 2, 3]],
        )
        .unwrap();
        assert_eq!(sides(&sheet, &sheet), vec![SHEET, SHEET]);
    }
}
