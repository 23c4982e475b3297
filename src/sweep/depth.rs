//! Penetration depth of open shells: how far points of one link have crossed
//! to the far side of the other link's sheets, relative to the side they were
//! on at the reference pose, within the sheets' extent.
//!
//! PartNet parts are open shells, double-sided sheets and cracked soups with
//! no inside, so "how deep is this point inside that part" has no answer for
//! them; "has this point gone through that panel" does. Each watched point is
//! judged against every face near it: it has crossed face `f` when it now lies
//! on the other side of `f`'s plane than at rest, and both its rest and its
//! current positions project into `f`. The depth is its distance to `f`.
//!
//! * The side at rest of a point lying on the plane (within the tolerance: a
//!   door resting on its frame) is the side of its own part's bulk; a point
//!   whose part is itself flat in that plane (two coplanar sheets) has no
//!   side and is not judged against that face (the exact surface test of the
//!   rest of the pair still runs).
//! * A crossing within the tolerance of a face's rim or fold edge (where the
//!   next face turns by more than [`FOLD_ANGLE_DEG`]) does not count: a vertex
//!   on the shared edge of two flush drawers would otherwise "cross" the
//!   neighbour's front face as soon as it slides (the failure of issue #3's
//!   vertex watch). Across smooth edges the neighbouring face takes over.
//! * Coincident opposite faces (double-sided sheets) give the same answer
//!   each, as the test never asks which way a face points.
//! * Inside closed parts the depth is the distance to the face crossed, so
//!   it stops growing at half the part's thickness.
//!
//! Each point's depth at the reference is its allowance: a contact is a point
//! deeper than its allowance plus the tolerance.

use super::material;
use crate::fxhash::FxHashMap;
use glam::{DAffine3, DVec3, Vec3};
use rapier3d::parry::bounding_volume::{Aabb, BoundingVolume};
use rapier3d::parry::shape::TriMesh;

/// Faces meeting at more than this angle make a fold: crossings next to it
/// do not count (the point went round the edge, not through the face).
pub const FOLD_ANGLE_DEG: f64 = 20.0;

/// Most watched points per side of a pair; denser sampling is spread evenly.
pub const MAX_POINTS: usize = 1024;

/// The faces of one link's part, in the link frame (world units), with which
/// of their edges are rims or folds.
pub struct Sheet {
    tris: Vec<[DVec3; 3]>,
    normals: Vec<DVec3>,
    /// Per edge `k` (corner `k` to corner `k + 1`): a rim or a fold.
    fold: Vec<[bool; 3]>,
    /// Per corner: on a rim or a fold through some other face's edge.
    fold_corner: Vec<[bool; 3]>,
    /// Per face: which side is the part's material ([`material`]).
    material: Vec<i8>,
}

impl Sheet {
    /// The faces of `mesh`, a part of `part` whose solids decide which
    /// crossings are entries ([`material::sides`]).
    pub fn of_part(mesh: &TriMesh, part: &TriMesh) -> Sheet {
        Sheet {
            material: material::sides(mesh, part),
            ..Sheet::new(mesh)
        }
    }

    /// The faces of `mesh`, every one a sheet (crossed either way counts).
    pub fn new(mesh: &TriMesh) -> Sheet {
        let n = mesh.num_triangles();
        let mut tris = Vec::with_capacity(n);
        let mut normals = Vec::with_capacity(n);
        for i in 0..n as u32 {
            let t = mesh.triangle(i);
            let c = [t.a, t.b, t.c].map(|p| p.as_dvec3());
            normals.push((c[1] - c[0]).cross(c[2] - c[0]).normalize_or_zero());
            tris.push(c);
        }
        // Edges keyed by welded corner positions: PartNet soups repeat vertices.
        let key = |p: DVec3| (p.x.to_bits(), p.y.to_bits(), p.z.to_bits());
        let mut ids: FxHashMap<(u64, u64, u64), u32> = FxHashMap::default();
        let corner_ids: Vec<[u32; 3]> = tris
            .iter()
            .map(|t| {
                t.map(|p| {
                    let next = ids.len() as u32;
                    *ids.entry(key(p)).or_insert(next)
                })
            })
            .collect();
        let mut edges: FxHashMap<(u32, u32), Vec<u32>> = FxHashMap::default();
        for (i, c) in corner_ids.iter().enumerate() {
            for k in 0..3 {
                let (a, b) = (c[k], c[(k + 1) % 3]);
                edges
                    .entry((a.min(b), a.max(b)))
                    .or_default()
                    .push(i as u32);
            }
        }
        let cos_fold = FOLD_ANGLE_DEG.to_radians().cos();
        let sorted = |c: &[u32; 3]| {
            let mut s = *c;
            s.sort_unstable();
            s
        };
        let fold: Vec<[bool; 3]> = corner_ids
            .iter()
            .enumerate()
            .map(|(i, c)| {
                std::array::from_fn(|k| {
                    let (a, b) = (c[k], c[(k + 1) % 3]);
                    let continued = edges[&(a.min(b), a.max(b))].iter().any(|&j| {
                        let j = j as usize;
                        // The face's own twin (a double-sided sheet) continues nothing.
                        j != i
                            && sorted(&corner_ids[j]) != sorted(c)
                            && normals[j].dot(normals[i]).abs() >= cos_fold
                    });
                    !continued
                })
            })
            .collect();
        // A corner where a rim passes (through another face's edge) bounds
        // the face as much as its own rim edges do.
        let mut on_rim = vec![false; ids.len()];
        for (c, f) in corner_ids.iter().zip(&fold) {
            for k in 0..3 {
                if f[k] {
                    on_rim[c[k] as usize] = true;
                    on_rim[c[(k + 1) % 3] as usize] = true;
                }
            }
        }
        let fold_corner = corner_ids
            .iter()
            .map(|c| c.map(|v| on_rim[v as usize]))
            .collect();
        Sheet {
            material: vec![material::SHEET; tris.len()],
            tris,
            normals,
            fold,
            fold_corner,
        }
    }

    /// Whether the projection of `p` onto face `f`'s plane lies in the face, at
    /// least `margin` from its rims and folds (`rest`: smooth edges do not bound
    /// it, as the neighbouring face may have been the one in front of it).
    fn within(&self, f: usize, p: DVec3, margin: f64, rest: bool) -> bool {
        let t = &self.tris[f];
        let n = self.normals[f];
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            let inward = n.cross(b - a).normalize_or_zero();
            let e = inward.dot(p - a);
            let need = if self.fold[f][k] {
                margin
            } else if rest {
                f64::NEG_INFINITY
            } else {
                -1e-9 * (b - a).length()
            };
            if e < need {
                return false;
            }
        }
        (0..3).all(|k| !self.fold_corner[f][k] || (p - t[k]).length() >= margin)
    }
}

/// Points of link `x` watched against the faces of link `y`.
pub struct Watch {
    /// In `x`'s frame (world units).
    points: Vec<DVec3>,
    /// The same points at the reference, in `y`'s frame.
    rest: Vec<DVec3>,
    /// The centroids of the whole of `x` and of `y` at the reference, in `y`'s
    /// frame: the side of a point that rests on a face.
    bulk: [DVec3; 2],
    /// Depth of each point at the reference (world units).
    allowance: Vec<f64>,
}

/// The deepest crossing found: excess depth over the allowance (world units)
/// and where, in `y`'s frame.
#[derive(Clone, Copy, Debug)]
pub struct Deepest {
    pub excess: f64,
    pub at: DVec3,
}

impl Watch {
    /// `points` in `x`'s frame; `x_to_y` carries them into `y`'s frame at rest;
    /// `bulk`: the centroids of all of `x` and all of `y` in their own frames.
    pub fn new(points: Vec<DVec3>, x_to_y: &DAffine3, bulk: [DVec3; 2]) -> Watch {
        let rest: Vec<DVec3> = points.iter().map(|p| x_to_y.transform_point3(*p)).collect();
        let bulk = [x_to_y.transform_point3(bulk[0]), bulk[1]];
        let allowance = vec![0.0; points.len()];
        Watch {
            points,
            rest,
            bulk,
            allowance,
        }
    }

    pub fn len(&self) -> usize {
        self.points.len()
    }

    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// Records the depths at the reference as allowances.
    pub fn settle(
        &mut self,
        mesh: &TriMesh,
        sheet: &Sheet,
        x_to_y: &DAffine3,
        tol: f64,
        reach: f64,
    ) {
        self.allowance = (0..self.points.len())
            .map(|i| self.point_depth(i, mesh, sheet, x_to_y, tol, reach))
            .collect();
    }

    /// The largest allowance (world units).
    pub fn max_allowance(&self) -> f64 {
        self.allowance.iter().copied().fold(0.0, f64::max)
    }

    /// The deepest excess crossing of the points carried by `x_to_y` against
    /// `y`'s faces (`mesh`, `sheet`), looking `reach` past each point.
    pub fn deepest(
        &self,
        mesh: &TriMesh,
        sheet: &Sheet,
        x_to_y: &DAffine3,
        tol: f64,
        reach: f64,
    ) -> Option<Deepest> {
        let bound = mesh.local_aabb().loosened(reach as f32);
        let mut best: Option<Deepest> = None;
        for i in 0..self.points.len() {
            let p = x_to_y.transform_point3(self.points[i]);
            if !bound.contains_local_point(p.as_vec3()) {
                continue;
            }
            let d = self.point_depth(i, mesh, sheet, x_to_y, tol, reach) - self.allowance[i];
            if d > best.map_or(0.0, |b| b.excess) {
                best = Some(Deepest { excess: d, at: p });
            }
        }
        best
    }

    fn point_depth(
        &self,
        i: usize,
        mesh: &TriMesh,
        sheet: &Sheet,
        x_to_y: &DAffine3,
        tol: f64,
        reach: f64,
    ) -> f64 {
        let p = x_to_y.transform_point3(self.points[i]);
        let p0 = self.rest[i];
        let r = reach as f32;
        let query = Aabb::new(p.as_vec3() - Vec3::splat(r), p.as_vec3() + Vec3::splat(r));
        let mut depth: f64 = 0.0;
        for f in mesh.bvh().intersect_aabb(&query) {
            let f = f as usize;
            let (n, a) = (sheet.normals[f], sheet.tris[f][0]);
            if n == DVec3::ZERO {
                continue;
            }
            let d = n.dot(p - a);
            if d.abs() <= depth || d.abs() > reach {
                continue;
            }
            let d0 = n.dot(p0 - a);
            let side0 = if d0.abs() > tol {
                d0.signum()
            } else {
                // Resting on the face: its side is its own part's, when the two
                // parts lie on opposite sides of the face (a door on its frame).
                // Both on one side (a drawer along the inside of its carcass,
                // two coplanar drawer fronts) or flat in it: no side to keep.
                let (dx, dy) = (n.dot(self.bulk[0] - a), n.dot(self.bulk[1] - a));
                if dx.abs() <= tol || dy.abs() <= tol || dx.signum() == dy.signum() {
                    continue;
                }
                dx.signum()
            };
            // Into the material of a solid, or through a sheet; a point
            // leaving a solid (a door's lip embedded in its frame at rest)
            // crosses faces as well and is not a penetration.
            let m = sheet.material[f];
            if d.signum() == side0 || (m != material::SHEET && side0 != f64::from(m)) {
                continue;
            }
            if sheet.within(f, p - d * n, tol, false) && sheet.within(f, p0 - d0 * n, tol, true) {
                depth = d.abs();
            }
        }
        depth
    }
}

/// A rest pair of open shells measured by depth: the triangles of each link
/// near the other at rest (its band) watched both ways, `a`'s points against
/// `b`'s band faces and `b`'s points against `a`'s.
pub struct SheetPair {
    pub a: usize,
    pub b: usize,
    /// `[a's points in b, b's points in a]`.
    watches: [Watch; 2],
    /// `[b's band, a's band]`, with the meshes whose BVHs find the faces.
    sheets: [(TriMesh, Sheet); 2],
}

impl SheetPair {
    /// `bands`: `[a's band, b's band]` in their links' frames, parts of the
    /// whole links `parts`; `a_to_b` at rest;
    /// `centroids` of all of `a` and all of `b`, in their frames.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        a: usize,
        b: usize,
        bands: [TriMesh; 2],
        parts: [&TriMesh; 2],
        centroids: [DVec3; 2],
        a_to_b: &DAffine3,
        tol: f64,
        spacing: f64,
        reach: f64,
    ) -> SheetPair {
        let [band_a, band_b] = bands;
        let all = |m: &TriMesh| (0..m.num_triangles() as u32).collect::<Vec<u32>>();
        let b_to_a = a_to_b.inverse();
        let mut watches = [
            Watch::new(
                sample_points(&band_a, &all(&band_a), spacing),
                a_to_b,
                centroids,
            ),
            Watch::new(
                sample_points(&band_b, &all(&band_b), spacing),
                &b_to_a,
                [centroids[1], centroids[0]],
            ),
        ];
        let sheets = [
            (band_b.clone(), Sheet::of_part(&band_b, parts[1])),
            (band_a.clone(), Sheet::of_part(&band_a, parts[0])),
        ];
        watches[0].settle(&sheets[0].0, &sheets[0].1, a_to_b, tol, reach);
        watches[1].settle(&sheets[1].0, &sheets[1].1, &b_to_a, tol, reach);
        SheetPair {
            a,
            b,
            watches,
            sheets,
        }
    }

    /// Watched points on both sides.
    pub fn points(&self) -> usize {
        self.watches[0].len() + self.watches[1].len()
    }

    /// The deepest excess crossing either way with `a` and `b` at `pa`, `pb`
    /// (world units), looking `reach` past the deepest allowance; the point in
    /// world coordinates.
    pub fn deepest(&self, pa: &DAffine3, pb: &DAffine3, tol: f64, reach: f64) -> Option<Deepest> {
        let a_to_b = pb.inverse() * *pa;
        let b_to_a = a_to_b.inverse();
        let mut best: Option<Deepest> = None;
        for (k, (t, frame)) in [(a_to_b, pb), (b_to_a, pa)].iter().enumerate() {
            let w = &self.watches[k];
            let (mesh, sheet) = &self.sheets[k];
            let r = reach + w.max_allowance();
            if let Some(d) = w.deepest(mesh, sheet, t, tol, r)
                && d.excess > best.map_or(0.0, |b| b.excess)
            {
                best = Some(Deepest {
                    excess: d.excess,
                    at: frame.transform_point3(d.at),
                });
            }
        }
        best
    }

    /// The two bands' local boxes, `[a's, b's]`, for clearance certificates.
    pub fn band_boxes(&self) -> [Aabb; 2] {
        [self.sheets[1].0.local_aabb(), self.sheets[0].0.local_aabb()]
    }

    /// The largest allowance either way (world units).
    pub fn max_allowance(&self) -> f64 {
        self.watches[0]
            .max_allowance()
            .max(self.watches[1].max_allowance())
    }
}

/// Points spread over the triangles `tris` of `mesh` (in its frame): the
/// corners plus a barycentric grid no coarser than `spacing`, or coarser when
/// that would exceed [`MAX_POINTS`].
pub fn sample_points(mesh: &TriMesh, tris: &[u32], spacing: f64) -> Vec<DVec3> {
    let corners = |i: u32| {
        let t = mesh.triangle(i);
        [t.a, t.b, t.c].map(|p| p.as_dvec3())
    };
    let area: f64 = tris
        .iter()
        .map(|&i| {
            let c = corners(i);
            0.5 * (c[1] - c[0]).cross(c[2] - c[0]).length()
        })
        .sum();
    // A grid of spacing h puts about 2·area/h² points on a triangle.
    let h = spacing
        .max((2.0 * area / MAX_POINTS as f64).sqrt())
        .max(1e-9);
    let key = |p: DVec3| (p.x.to_bits(), p.y.to_bits(), p.z.to_bits());
    let mut seen: FxHashMap<(u64, u64, u64), ()> = FxHashMap::default();
    let mut out = Vec::new();
    let mut push = |p: DVec3, out: &mut Vec<DVec3>| {
        if seen.insert(key(p), ()).is_none() {
            out.push(p);
        }
    };
    for &i in tris {
        let c = corners(i);
        let longest = (c[1] - c[0])
            .length()
            .max((c[2] - c[1]).length())
            .max((c[0] - c[2]).length());
        let n = ((longest / h).ceil() as usize).clamp(1, 256);
        for u in 0..=n {
            for v in 0..=(n - u) {
                let (a, b) = (u as f64 / n as f64, v as f64 / n as f64);
                push(c[0] + (c[1] - c[0]) * a + (c[2] - c[0]) * b, &mut out);
            }
        }
    }
    if out.len() > 2 * MAX_POINTS {
        let stride = out.len().div_ceil(2 * MAX_POINTS);
        out = out.into_iter().step_by(stride).collect();
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quad(c: [[f64; 3]; 4]) -> TriMesh {
        let v: Vec<Vec3> = c.iter().map(|p| DVec3::from(*p).as_vec3()).collect();
        TriMesh::new(v, vec![[0, 1, 2], [0, 2, 3]]).unwrap()
    }

    #[test]
    fn a_point_pushed_through_a_sheet_is_as_deep_as_it_went() {
        // A 1 × 1 sheet in z = 0; a point 0.1 above it pushed down to z = -0.3.
        let sheet_mesh = quad([
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
        ]);
        let sheet = Sheet::new(&sheet_mesh);
        let w = Watch::new(
            vec![DVec3::new(0.5, 0.5, 0.1)],
            &DAffine3::IDENTITY,
            [DVec3::new(0.5, 0.5, 0.2), DVec3::new(0.5, 0.5, -0.1)],
        );
        let at = |z: f64| DAffine3::from_translation(DVec3::new(0.0, 0.0, z - 0.1));
        let depth = |z: f64| {
            w.deepest(&sheet_mesh, &sheet, &at(z), 1e-3, 1.0)
                .map_or(0.0, |d| d.excess)
        };
        assert_eq!(depth(0.05), 0.0);
        assert_eq!(depth(0.0), 0.0);
        assert!((depth(-0.3) - 0.3).abs() < 1e-9);
        // Round the rim instead of through the sheet: beside it, not under it.
        let beside = DAffine3::from_translation(DVec3::new(0.7, 0.0, -0.4));
        assert!(w.deepest(&sheet_mesh, &sheet, &beside, 1e-3, 1.0).is_none());
    }

    #[test]
    fn a_point_leaving_a_solid_panel_is_not_a_penetration_but_one_entering_it_is() {
        let slab = material::fixtures::cuboid(Vec3::ZERO, Vec3::new(1.0, 1.0, 0.1), true, false);
        let bulk = [DVec3::new(0.5, 0.5, 0.5), DVec3::new(0.5, 0.5, 0.05)];
        let up = |z: f64| DAffine3::from_translation(DVec3::new(0.0, 0.0, z));
        let depth = |sheet: &Sheet, from: f64, to: f64| {
            let w = Watch::new(vec![DVec3::new(0.5, 0.5, from)], &DAffine3::IDENTITY, bulk);
            w.deepest(&slab, sheet, &up(to - from), 1e-3, 1.0)
                .map_or(0.0, |d| d.excess)
        };
        let solid = Sheet::of_part(&slab, &slab);
        // Sunk into the panel at rest and pulled out through its top face.
        assert_eq!(depth(&solid, 0.05, 0.3), 0.0);
        // The same faces read as sheets count the way out as a crossing (0.1
        // is an f32 corner).
        let as_sheets = depth(&Sheet::new(&slab), 0.05, 0.3);
        assert!((as_sheets - 0.2).abs() < 1e-6, "{as_sheets}");
        // From above into the panel: as deep as it went.
        assert!((depth(&solid, 0.3, 0.07) - 0.03).abs() < 1e-6);
    }

    #[test]
    fn a_point_on_a_shared_fold_edge_does_not_cross_the_neighbour_face() {
        // The neighbour drawer's front (y = 0 plane) folds into its side (x = 1).
        let v: Vec<Vec3> = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 0.0, 1.0],
            [0.0, 0.0, 1.0],
            [1.0, 1.0, 0.0],
            [1.0, 1.0, 1.0],
        ]
        .iter()
        .map(|p| DVec3::from(*p).as_vec3())
        .collect();
        let mesh = TriMesh::new(v, vec![[0, 1, 2], [0, 2, 3], [1, 4, 5], [1, 5, 2]]).unwrap();
        let sheet = Sheet::new(&mesh);
        // A vertex of the sliding drawer on the shared edge, its part's bulk at
        // y > 0 beside the side panel; pulled out along -y.
        let mut w = Watch::new(
            vec![DVec3::new(1.0, 0.0, 0.5), DVec3::new(1.5, 1.0, 0.5)],
            &DAffine3::IDENTITY,
            [DVec3::new(1.5, 0.5, 0.5), DVec3::new(0.5, 0.5, 0.5)],
        );
        w.settle(&mesh, &sheet, &DAffine3::IDENTITY, 1e-3, 0.5);
        let out = DAffine3::from_translation(DVec3::new(0.0, -0.2, 0.0));
        assert!(w.deepest(&mesh, &sheet, &out, 1e-3, 0.5).is_none());
    }
}
