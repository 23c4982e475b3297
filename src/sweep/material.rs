//! Which side of a face is its part's material.
//!
//! A point leaving a solid through its surface crosses a face just as a point
//! entering it does; only the second is a penetration. PartNet parts carry no
//! usable orientation (every face is doubled, one per side, for two-sided
//! rendering, and the kept side's winding is arbitrary), so it is rebuilt:
//!
//! 1. Corners are welded by position and coincident faces are one face.
//! 2. Windings are made consistent across every edge that exactly two faces
//!    share, face to face; an edge with one face (a rim or a crack) or three
//!    and more (a T-junction, an internal panel) stops it. What one
//!    propagation reaches is a patch.
//! 3. A patch is *closed* when its vector area (the sum of its faces' area
//!    vectors, zero for a closed surface) is under [`OPEN_SHARE`] of its
//!    area: closed up to cracks and small holes. Its signed volume then says
//!    which winding points out. PartNet bodies and panels come out closed
//!    (the shared microwave's body: 93 % of its area in one patch with a
//!    vector area of 0.3 % of it); internal panels and lone sheets do not.
//! 4. The faces of closed patches bound a solid ([`OUTWARD`] or [`INWARD`]
//!    for a face's own winding); every other face is a [`SHEET`], crossed
//!    either way. A box of single sheets open on one side (a cabinet body
//!    with no thickness) has a vector area of one side in five: sheets, so a
//!    drawer pushed through its back is seen, and its cavity is not solid.
//!
//! Unlike ray parity, this does not depend on what lies inside the part:
//! internal panels, which make rays cross an even number of times from
//! inside (28 % of the shared microwave body's faces), are their own patches.

use crate::fxhash::FxHashMap;
use glam::{DVec3, Vec3};
use rapier3d::parry::shape::TriMesh;

/// The normal points out of the part's material.
pub const OUTWARD: i8 = 1;
/// The normal points into the part's material.
pub const INWARD: i8 = -1;
/// No side is the part's material.
pub const SHEET: i8 = 0;

/// Largest vector area of a closed patch, as a share of its area: a box
/// missing one of its six faces scores 0.2, a long tube with open ends 0.
pub const OPEN_SHARE: f64 = 0.05;

/// The material side of each face of `faces` (a part of `part`: the same
/// corner positions, in the same frame), as [`OUTWARD`], [`INWARD`] or
/// [`SHEET`].
pub fn sides(faces: &TriMesh, part: &TriMesh) -> Vec<i8> {
    sides_and_solids(faces, part).0
}

/// [`sides`] and [`closed_faces`] together, reading `part` once.
pub fn sides_and_solids(faces: &TriMesh, part: &TriMesh) -> (Vec<i8>, Vec<[DVec3; 3]>) {
    let solids = Solids::new(part);
    let sides = (0..faces.num_triangles() as u32)
        .map(|f| {
            let t = faces.triangle(f);
            solids.side([t.a, t.b, t.c])
        })
        .collect();
    (sides, solids.closed())
}

type Key = (u32, u32, u32);

fn key(p: Vec3) -> Key {
    (p.x.to_bits(), p.y.to_bits(), p.z.to_bits())
}

/// The faces of `part`'s closed patches, once each and wound outwards: the
/// surface of its solids.
pub fn closed_faces(part: &TriMesh) -> Vec<[DVec3; 3]> {
    Solids::new(part).closed()
}

/// A part's faces, welded, deduplicated and wound outwards where they close.
struct Solids {
    points: Vec<DVec3>,
    ids: FxHashMap<Key, u32>,
    /// Sorted corner ids to the unique face.
    face: FxHashMap<[u32; 3], usize>,
    /// Each unique face's corners, wound outwards when `solid`.
    wound: Vec<[u32; 3]>,
    solid: Vec<bool>,
}

impl Solids {
    fn new(part: &TriMesh) -> Solids {
        let mut ids: FxHashMap<Key, u32> = FxHashMap::default();
        let mut points: Vec<DVec3> = Vec::new();
        let mut face: FxHashMap<[u32; 3], usize> = FxHashMap::default();
        let mut wound: Vec<[u32; 3]> = Vec::new();
        for f in 0..part.num_triangles() as u32 {
            let t = part.triangle(f);
            let c = [t.a, t.b, t.c].map(|p| {
                *ids.entry(key(p)).or_insert_with(|| {
                    points.push(p.as_dvec3());
                    points.len() as u32 - 1
                })
            });
            if c[0] == c[1] || c[1] == c[2] || c[0] == c[2] {
                continue;
            }
            let next = wound.len();
            face.entry(sorted(c)).or_insert_with(|| {
                wound.push(c);
                next
            });
        }
        let mut edges: FxHashMap<(u32, u32), Vec<usize>> = FxHashMap::default();
        for (i, c) in wound.iter().enumerate() {
            for k in 0..3 {
                let (a, b) = (c[k], c[(k + 1) % 3]);
                edges.entry((a.min(b), a.max(b))).or_default().push(i);
            }
        }
        // Propagate windings patch by patch.
        let mut patch = vec![usize::MAX; wound.len()];
        let mut patches: Vec<Vec<usize>> = Vec::new();
        for seed in 0..wound.len() {
            if patch[seed] != usize::MAX {
                continue;
            }
            let id = patches.len();
            patch[seed] = id;
            let mut members = vec![seed];
            let mut next = 0;
            while next < members.len() {
                let i = members[next];
                next += 1;
                let c = wound[i];
                for k in 0..3 {
                    let (a, b) = (c[k], c[(k + 1) % 3]);
                    let shared = &edges[&(a.min(b), a.max(b))];
                    if shared.len() != 2 {
                        continue;
                    }
                    let j = if shared[0] == i { shared[1] } else { shared[0] };
                    if patch[j] != usize::MAX {
                        continue;
                    }
                    // A consistent neighbour runs the shared edge the other way.
                    if runs(wound[j], a, b) {
                        wound[j].swap(1, 2);
                    }
                    patch[j] = id;
                    members.push(j);
                }
            }
            patches.push(members);
        }
        let mut solid = vec![false; wound.len()];
        for members in &patches {
            let tri = |i: usize| wound[i].map(|v| points[v as usize]);
            let cross = |t: [DVec3; 3]| (t[1] - t[0]).cross(t[2] - t[0]);
            let (mut vector, mut area, mut centre) = (DVec3::ZERO, 0.0, DVec3::ZERO);
            for &i in members {
                let t = tri(i);
                let n = cross(t);
                vector += n * 0.5;
                area += 0.5 * n.length();
                centre += (t[0] + t[1] + t[2]) / 3.0 * (0.5 * n.length());
            }
            if area <= 0.0 || vector.length() > OPEN_SHARE * area {
                continue;
            }
            let centre = centre / area;
            let volume: f64 = members
                .iter()
                .map(|&i| {
                    let t = tri(i);
                    (t[0] - centre).dot(cross(t)) / 6.0
                })
                .sum();
            if volume == 0.0 {
                continue;
            }
            for &i in members {
                if volume < 0.0 {
                    wound[i].swap(1, 2);
                }
                solid[i] = true;
            }
        }
        Solids {
            points,
            ids,
            face,
            wound,
            solid,
        }
    }

    /// The faces of the closed patches, wound outwards.
    fn closed(&self) -> Vec<[DVec3; 3]> {
        self.wound
            .iter()
            .zip(&self.solid)
            .filter(|(_, s)| **s)
            .map(|(c, _)| c.map(|v| self.points[v as usize]))
            .collect()
    }

    /// The material side of the face with these corners, for its winding.
    fn side(&self, corners: [Vec3; 3]) -> i8 {
        let Some(c) = corners
            .iter()
            .map(|p| self.ids.get(&key(*p)).copied())
            .collect::<Option<Vec<u32>>>()
        else {
            return SHEET;
        };
        let c = [c[0], c[1], c[2]];
        match self.face.get(&sorted(c)) {
            Some(&u) if self.solid[u] => {
                if runs(self.wound[u], c[0], c[1]) {
                    OUTWARD
                } else {
                    INWARD
                }
            }
            _ => SHEET,
        }
    }
}

fn sorted(mut c: [u32; 3]) -> [u32; 3] {
    c.sort_unstable();
    c
}

/// Whether the face with corners `c` (in winding order) runs from `a` to `b`.
fn runs(c: [u32; 3], a: u32, b: u32) -> bool {
    (0..3).any(|k| c[k] == a && c[(k + 1) % 3] == b)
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
            // Doubled faces: each winding gets the side its own normal gives.
            let centre = (t.a + t.b + t.c) / 3.0;
            let outward = (centre - Vec3::new(0.5, 0.25, 0.05)).dot(n) > 0.0;
            assert_eq!(*side, if outward { OUTWARD } else { INWARD }, "face {f}");
        }
    }

    #[test]
    fn a_doubled_closed_box_has_twelve_faces_wound_outwards_and_an_open_one_none() {
        // Doubled faces (both windings, as PartNet ships them) would cancel each
        // other in any inside test; the closed faces keep one of each.
        let m = cuboid(Vec3::ZERO, Vec3::new(1.0, 0.5, 0.1), true, false);
        let faces = closed_faces(&m);
        assert_eq!(faces.len(), 12);
        let centre = DVec3::new(0.5, 0.25, 0.05);
        for t in &faces {
            let n = (t[1] - t[0]).cross(t[2] - t[0]);
            assert!(n.dot((t[0] + t[1] + t[2]) / 3.0 - centre) > 0.0, "{t:?}");
        }
        assert!(closed_faces(&cuboid(Vec3::ZERO, Vec3::ONE, true, true)).is_empty());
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
