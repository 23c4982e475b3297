//! Penetration depth of open shells: how far points of one link have crossed
//! to the far side of the other link's sheets, relative to the side they were
//! on at the reference pose, within the sheets' extent.
//!
//! PartNet parts are open shells, double-sided sheets and cracked soups with
//! no inside, so "how deep is this point inside that part" has no answer for
//! them; "has this point gone through that panel" does. Each watched point is
//! judged against every face near it: it has crossed face `f` when it now lies
//! on the other side of `f`'s plane than at rest, the last time its path met
//! that plane was inside `f` ([`Path`]: the arc of the one joint that moved,
//! so a point that went round a sheet's rim is not taken for one that went
//! through it), and it now projects into `f`. The depth is its distance to `f`.
//!
//! * The side at rest of a point lying on the plane (within the tolerance: a
//!   door resting on its frame) is the side its own face's material is on,
//!   when that face is part of a closed patch facing the plane; otherwise
//!   the side of its own part's bulk (the centroid misleads for a door whose
//!   inner plug sits behind the frame, which is why it comes second); a point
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

mod swept;

use super::material;
use super::wave::pseudo_angle;
use crate::fxhash::FxHashMap;
use glam::{DAffine3, DVec3, Vec3};
use rapier3d::parry::bounding_volume::{Aabb, BoundingVolume};
use rapier3d::parry::shape::TriMesh;

/// Faces meeting at more than this angle make a fold: crossings next to it
/// do not count (the point went round the edge, not through the face).
pub const FOLD_ANGLE_DEG: f64 = 20.0;

/// Rays from a point that may miss a part which still encloses it (cracks
/// between the panels of a soup).
pub const ENCLOSURE_MISSES: usize = 2;

/// Relative rounding of f32 mesh coordinates carried in f64: how far past a
/// smooth edge a point on it may seem to lie.
const ROUNDING: f64 = 1e-6;

/// Most watched points per side of a pair; denser sampling is spread evenly.
pub const MAX_POINTS: usize = 1024;

/// The faces of one link's part, in the link frame (world units), with which
/// of their edges are rims or folds.
pub struct Sheet {
    tris: Vec<[DVec3; 3]>,
    normals: Vec<DVec3>,
    /// Per face its unit normal and first corner side by side: the plane
    /// every watched point is measured against, in one cache line.
    planes: Vec<[DVec3; 2]>,
    /// Per edge `k` (corner `k` to corner `k + 1`): the unit direction in the
    /// face's plane pointing from the edge into the face.
    edge_in: Vec<[DVec3; 3]>,
    /// Per edge `k` (corner `k` to corner `k + 1`): a rim or a fold.
    fold: Vec<[bool; 3]>,
    /// Per corner: on a rim or a fold through some other face's edge.
    fold_corner: Vec<[bool; 3]>,
    /// Per face: which side is the part's material ([`material`]).
    material: Vec<i8>,
    /// The whole part the faces belong to, for [`Sheet::encloses`] and the
    /// distance to its surface.
    part: Option<TriMesh>,
    /// The surface of the part's solids, wound outwards, with the
    /// pseudo-normals that tell inside from outside.
    solids: Option<TriMesh>,
}

impl Sheet {
    /// The faces of `mesh`, a part of `part` whose solids decide which
    /// crossings are entries ([`material::sides`]).
    pub fn of_part(mesh: &TriMesh, part: &TriMesh) -> Sheet {
        let (material, solids) = material::sides_and_solids(mesh, part);
        Sheet {
            material,
            part: Some(part.clone()),
            solids: solid_mesh(&solids),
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
                    let t = &tris[i];
                    let inward = normals[i].cross(t[(k + 1) % 3] - t[k]);
                    let continued = edges[&(a.min(b), a.max(b))].iter().any(|&j| {
                        let j = j as usize;
                        // Beyond the edge: a soup face lying over this one on the
                        // same side continues nothing past it.
                        let far = (0..3).any(|m| {
                            corner_ids[j][m] != a
                                && corner_ids[j][m] != b
                                && inward.dot(tris[j][m] - t[k]) < 0.0
                        });
                        // The face's own twin (a double-sided sheet) continues nothing.
                        j != i
                            && far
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
        let edge_in = tris
            .iter()
            .zip(&normals)
            .map(|(t, n)| {
                std::array::from_fn(|k| n.cross(t[(k + 1) % 3] - t[k]).normalize_or_zero())
            })
            .collect();
        let planes = tris.iter().zip(&normals).map(|(t, n)| [*n, t[0]]).collect();
        Sheet {
            material: vec![material::SHEET; tris.len()],
            part: None,
            solids: None,
            planes,
            edge_in,
            tris,
            normals,
            fold,
            fold_corner,
        }
    }

    /// Whether the whole part surrounds `p` on every side (all but
    /// [`ENCLOSURE_MISSES`] of 26 rays from it meet the part): inside one of
    /// its closed pieces, such as the frame of a door whose glass pane leaves
    /// the door's surface open as a whole. A point of another part there at
    /// rest sits inside it, and can only come out.
    fn encloses(&self, p: DVec3) -> bool {
        use rapier3d::parry::query::{Ray, RayCast};
        let Some(part) = &self.part else {
            return false;
        };
        let reach = 2.0 * part.local_aabb().extents().length();
        let mut misses = 0;
        for i in 0..27 {
            let d = DVec3::new(
                (i % 3) as f64 - 1.0,
                ((i / 3) % 3) as f64 - 1.0,
                (i / 9) as f64 - 1.0,
            );
            if d == DVec3::ZERO {
                continue;
            }
            let ray = Ray::new(p.as_vec3(), d.normalize().as_vec3());
            if part.cast_local_ray(&ray, reach, false).is_none() {
                misses += 1;
                if misses > ENCLOSURE_MISSES {
                    return false;
                }
            }
        }
        true
    }

    /// The depth of a point gone `past` deep behind one of the solids' faces:
    /// its distance to the part's surface while inside a solid, `past` once
    /// out of it again.
    fn solid_depth(&self, p: DVec3, past: f64) -> f64 {
        use rapier3d::parry::query::PointQuery;
        let Some(solids) = &self.solids else {
            return past;
        };
        let foot = solids.project_local_point(p.as_vec3(), false);
        if foot.is_inside {
            past.min(foot.point.as_dvec3().distance(p))
        } else {
            past
        }
    }

    /// Whether a point that went from `p0` to `p` (signed distances `d0`, `d`
    /// from face `f`'s plane, on opposite sides) went through `f`: where its
    /// path met the plane (at rest for a point resting on it, else the last
    /// meeting of its path with the plane) lies on the sheet. Along one slide
    /// or one turn that meeting stays put as the point goes on.
    fn went_through(
        &self,
        f: usize,
        [p0, p]: [DVec3; 2],
        [d0, d]: [f64; 2],
        resting: bool,
        arc: Option<&Arc>,
        tol: f64,
    ) -> bool {
        let (n, a) = (self.normals[f], self.tris[f][0]);
        let through = if resting {
            p0
        } else {
            arc.and_then(|arc| arc.last_crossing(p0, n, a))
                .unwrap_or_else(|| p0 + (p - p0) * (d0 / (d0 - d)))
        };
        // Past a smooth edge only by rounding: the face beyond takes over, and
        // its own rims hold there (a tolerance of slack let a point on the rim
        // of a split rectangle count as through the half next to it).
        let foot = through - n.dot(through - a) * n;
        self.within(f, foot, tol, ROUNDING * foot.abs().max_element())
    }

    /// Whether `p`, a point on face `f`'s plane, lies on the face itself.
    fn covers(&self, f: usize, p: DVec3) -> bool {
        let t = &self.tris[f];
        (0..3).all(|k| self.edge_in[f][k].dot(p - t[k]) >= 0.0)
    }

    /// Whether the projection of `p` onto face `f`'s plane lies in the face, at
    /// least `margin` from its rims and folds and at most `slack` past its
    /// smooth edges (where the neighbouring face takes over).
    fn within(&self, f: usize, p: DVec3, margin: f64, slack: f64) -> bool {
        let t = &self.tris[f];
        let n = self.normals[f];
        let mut outside = false;
        for ((corner, edge_in), fold) in t.iter().zip(&self.edge_in[f]).zip(&self.fold[f]) {
            let e = edge_in.dot(p - *corner);
            let need = if *fold { margin } else { -slack };
            if e < need {
                return false;
            }
            outside |= e < 0.0;
        }
        // Past an edge, within `slack` of the face itself: each edge's strip
        // alone would reach far beyond the sharp corner of a sliver.
        let p = p - n * n.dot(p - t[0]);
        let near = || {
            (0..3).any(|k| {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                let s = ((p - a).dot(b - a) / (b - a).length_squared().max(1e-300)).clamp(0.0, 1.0);
                p.distance(a + (b - a) * s) <= slack
            })
        };
        (!outside || near())
            && (0..3).all(|k| !self.fold_corner[f][k] || (p - t[k]).length() >= margin)
    }
}

/// How the watched points got from their rest positions to where they are:
/// the one joint between the two links that moved, or several.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Path {
    /// A slide, or no motion: the straight segment is the path.
    Line,
    /// A turn of the watched points by `turn` radians about `axis` (a unit
    /// direction, in the frame of the faces they are watched against), the
    /// right-hand way for a positive turn: more than π goes the long way
    /// round, and a half turn has a side.
    Arc { turn: f64, axis: DVec3 },
    /// Several joints moved: the straight segment stands in for the path.
    Chord,
}

impl Path {
    /// The same path seen from the other part: the turn reversed, the axis
    /// carried by `to_frame` (a rotation) into that part's frame.
    pub fn seen_by(self, turn_sign: f64, to_frame: &DAffine3) -> Path {
        match self {
            Path::Arc { turn, axis } => Path::Arc {
                turn: turn_sign * turn,
                axis: to_frame.transform_vector3(axis).normalize_or_zero(),
            },
            other => other,
        }
    }
}

/// The motion of the watched points from where they are, per unit of the
/// path's parameter, in `y`'s frame.
#[derive(Clone, Copy)]
enum Onward {
    /// Turning the right-hand way about unit `u` through `c`.
    Turn { u: DVec3, c: DVec3 },
    /// Sliding along unit `t`.
    Slide(DVec3),
}

/// The arc a rest point follows in `y`'s frame: about the line through `c`
/// along unit `u`, by `psi` radians.
struct Arc {
    u: DVec3,
    c: DVec3,
    psi: f64,
    /// `(cos psi, sin psi)`: where every point's arc ends, without a sine per point.
    end: (f64, f64),
}

impl Arc {
    fn new(u: DVec3, c: DVec3, psi: f64) -> Arc {
        Arc {
            u,
            c,
            psi,
            end: (psi.cos(), psi.sin()),
        }
    }

    /// The line about which `m` (a rotation about a fixed line: one revolute
    /// joint) turns points by `turn` about unit `axis`. `None` for a turn
    /// too small to tell from a segment, or when `m` is not that turn (the
    /// segment then stands in).
    fn of(m: &DAffine3, turn: f64, axis: DVec3) -> Option<Arc> {
        let u = axis;
        let phi = turn.rem_euclid(std::f64::consts::TAU);
        let near_whole = phi.min(std::f64::consts::TAU - phi);
        if near_whole < 1e-7 || !u.is_normalized() {
            return None;
        }
        let rotation = glam::DMat3::from_axis_angle(u, turn);
        if (rotation - m.matrix3)
            .abs()
            .to_cols_array()
            .iter()
            .any(|e| *e > 1e-6)
        {
            return None;
        }
        let t = m.translation;
        let v = t - u * u.dot(t);
        // The point c on the axis with (I − R)c = v: ½(v + cot(φ/2) u × v).
        let c = 0.5 * (v + u.cross(v) / (0.5 * phi).tan());
        Some(Arc::new(u, c, turn))
    }

    /// Where the arc from `p0` last meets the plane through `a` with unit
    /// normal `n`, if it does. Asked per point and face: within a turn no
    /// trigonometry, the roots compared by a pseudo-angle.
    fn last_crossing(&self, p0: DVec3, n: DVec3, a: DVec3) -> Option<DVec3> {
        let (centre, perp, side) = self.circle(p0);
        // n·(r(t) − a) = A cos t + B sin t + C.
        let (big_a, big_b, big_c) = (n.dot(perp), n.dot(side), n.dot(centre - a));
        let r2 = big_a * big_a + big_b * big_b;
        if r2 < 1e-24 || big_c * big_c > r2 {
            return None;
        }
        if self.psi.abs() >= std::f64::consts::TAU {
            return self.last_crossing_of_turns(centre, perp, side, [big_a, big_b, big_c]);
        }
        // (cos t, sin t) = −C/r · h ± √(1 − C²/r²) · h⊥, h = (A, B)/r.
        let r = r2.sqrt();
        let (hx, hy) = (big_a / r, big_b / r);
        let along = -big_c / r;
        let across = (1.0 - along * along).max(0.0).sqrt();
        // Angles measured the way the joint turned, 0 at rest.
        let flip = self.psi.signum();
        let end = pseudo_angle(self.end.0, flip * self.end.1);
        let mut last: Option<(f64, f64, f64)> = None;
        for sign in [1.0, -1.0] {
            let (c, s) = (
                along * hx - sign * across * hy,
                along * hy + sign * across * hx,
            );
            let at = pseudo_angle(c, flip * s);
            if at <= end && last.is_none_or(|(l, ..)| at > l) {
                last = Some((at, c, s));
            }
        }
        let (_, c, s) = last?;
        Some(centre + perp * c + side * s)
    }

    /// [`Arc::last_crossing`] for a turn of a whole revolution or more, where
    /// a root can be met more than once.
    fn last_crossing_of_turns(
        &self,
        centre: DVec3,
        perp: DVec3,
        side: DVec3,
        [big_a, big_b, big_c]: [f64; 3],
    ) -> Option<DVec3> {
        let r = big_a.hypot(big_b);
        let base = big_b.atan2(big_a);
        let spread = (-big_c / r).clamp(-1.0, 1.0).acos();
        let (lo, hi) = (self.psi.min(0.0), self.psi.max(0.0));
        let tau = std::f64::consts::TAU;
        let mut last: Option<f64> = None;
        for root in [base + spread, base - spread] {
            let first = ((lo - root) / tau).floor() as i64;
            for k in first..=first + 2 + (hi - lo) as i64 {
                let t = root + tau * k as f64;
                if t >= lo && t <= hi && last.is_none_or(|l| t * self.psi > l * self.psi) {
                    last = Some(t);
                }
            }
        }
        let t = last?;
        Some(centre + perp * t.cos() + side * t.sin())
    }

    /// The circle `p0` turns on, `(centre, perp, side)`: at angle t it is at
    /// centre + perp cos t + side sin t.
    fn circle(&self, p0: DVec3) -> (DVec3, DVec3, DVec3) {
        let w = p0 - self.c;
        let along = self.u * self.u.dot(w);
        let perp = w - along;
        (self.c + along, perp, self.u.cross(perp))
    }

    /// The box of the arc from `p0`, `(min, max)`: its ends and, per
    /// coordinate, the extremes of x(t) = X + P cos t + S sin t, X ± |(P, S)|
    /// at the angles t where (cos t, sin t) is ±(P, S)/|(P, S)|, when the arc
    /// passes them. Called per point and sample: no trigonometry per point.
    fn bounds(&self, p0: DVec3) -> (DVec3, DVec3) {
        let (centre, perp, side) = self.circle(p0);
        let (start, end) = (
            centre + perp,
            centre + perp * self.end.0 + side * self.end.1,
        );
        let (mut min, mut max) = (start.min(end), start.max(end));
        let whole = self.psi.abs() >= std::f64::consts::TAU;
        // Seen as a turn from angle 0 the positive way by |psi|: the unit
        // vector (c, s) is passed when its angle is at most |psi|.
        let flip = self.psi.signum();
        let (span_cos, span_sin) = (self.end.0, flip * self.end.1);
        let passes = |c: f64, s: f64| {
            let s = flip * s;
            let before_end = c * span_sin - s * span_cos >= 0.0;
            whole
                || if self.psi.abs() <= std::f64::consts::PI {
                    s >= 0.0 && before_end
                } else {
                    s >= 0.0 || before_end
                }
        };
        for k in 0..3 {
            let (pk, sk) = (perp[k], side[k]);
            let radius = (pk * pk + sk * sk).sqrt();
            if radius == 0.0 {
                continue;
            }
            if passes(pk, sk) {
                max[k] = max[k].max(centre[k] + radius);
            }
            if passes(-pk, -sk) {
                min[k] = min[k].min(centre[k] - radius);
            }
        }
        (min, max)
    }
}

/// Points of link `x` watched against the faces of link `y`.
pub struct Watch {
    /// In `x`'s frame (world units).
    points: Vec<DVec3>,
    /// The same points at the reference, in `y`'s frame.
    rest: Vec<DVec3>,
    /// `x`'s frame to `y`'s at the reference.
    rest_map: DAffine3,
    /// Per point, in `y`'s frame at rest: the directions into its own part's
    /// material of the faces it lies on that are parts of closed patches.
    inward: Vec<Vec<DVec3>>,
    /// The centroids of the whole of `x` and of `y` at the reference, in `y`'s
    /// frame: the side of a point that rests on a face.
    bulk: [DVec3; 2],
    /// Depth of each point at the reference (world units).
    allowance: Vec<f64>,
    /// Per point, once asked: enclosed by the other part at the reference
    /// ([`Sheet::encloses`]), so that every face it crosses is a way out.
    embedded: Vec<std::sync::OnceLock<bool>>,
    /// The point that last kept [`Watch::certified`] short: tried first next
    /// time, so that a certificate that cannot be had costs one point.
    hardest: FirstTry,
    /// The point [`Watch::deepest_above`] last found deepest: tried first.
    deepest_last: FirstTry,
}

/// A point to try first next time: the walk over `0..count` starts there and
/// wraps round. Shared by the threads sweeping one pair; only the order depends
/// on it, never the answer.
#[derive(Default)]
struct FirstTry(std::sync::atomic::AtomicUsize);

impl FirstTry {
    fn order(&self, count: usize) -> impl Iterator<Item = usize> {
        let first = self.0.load(std::sync::atomic::Ordering::Relaxed) % count.max(1);
        (first..count).chain(0..first)
    }

    fn remember(&self, i: usize) {
        self.0.store(i, std::sync::atomic::Ordering::Relaxed);
    }
}

/// The deepest crossing found: excess depth over the allowance (world units)
/// and where, in `y`'s frame.
#[derive(Clone, Copy, Debug)]
pub struct Deepest {
    pub excess: f64,
    pub at: DVec3,
}

/// What a run of samples along one direction knows of each watched point from
/// the sample before: where it was (in the watched faces' frame) and a bound
/// on how far it then was behind any face it had gone through, counted or not
/// (its foot may be off the sheet). Behind a face it went through before, a
/// point gets no deeper than it moves; through a face it crossed since, no
/// deeper than its chord since (on a slide, or a turn of less than half a
/// turn). So each point is looked for only that far past the faces, and one
/// going deeper behind a face keeps being found, where one reach for all
/// points had to grow with the fastest of them.
#[derive(Default)]
pub struct Trail(Vec<Option<(DVec3, f64)>>);

impl Watch {
    /// `points` in `x`'s frame; `x_to_y` carries them into `y`'s frame at rest;
    /// `bulk`: the centroids of all of `x` and all of `y` in their own frames.
    pub fn new(points: Vec<DVec3>, x_to_y: &DAffine3, bulk: [DVec3; 2]) -> Watch {
        let rest: Vec<DVec3> = points.iter().map(|p| x_to_y.transform_point3(*p)).collect();
        let bulk = [x_to_y.transform_point3(bulk[0]), bulk[1]];
        let allowance = vec![0.0; points.len()];
        Watch {
            inward: vec![Vec::new(); points.len()],
            embedded: (0..points.len())
                .map(|_| std::sync::OnceLock::new())
                .collect(),
            points,
            rest,
            rest_map: *x_to_y,
            bulk,
            allowance,
            hardest: FirstTry::default(),
            deepest_last: FirstTry::default(),
        }
    }

    /// The same, each point knowing the faces `faces[i]` of `own` (`x`'s faces
    /// with their material sides) it lies on.
    pub fn with_faces(mut self, faces: &[Vec<u32>], own: &Sheet) -> Watch {
        self.inward = faces
            .iter()
            .map(|fs| {
                fs.iter()
                    .filter_map(|&f| {
                        let f = f as usize;
                        let m = f64::from(*own.material.get(f)?);
                        let n = *own.normals.get(f)?;
                        // OUTWARD (+1): the material lies behind the normal.
                        (m != 0.0 && n != DVec3::ZERO)
                            .then(|| self.rest_map.transform_vector3(-m * n))
                    })
                    .collect()
            })
            .collect();
        self
    }

    /// The side of the plane with unit normal `n` that point `i`'s own
    /// material lies on, from the faces it lies on that face that plane
    /// (`None` when none does, or they disagree: an edge of a thin solid).
    fn material_side(&self, i: usize, n: DVec3) -> Option<f64> {
        let mut side = None;
        for v in &self.inward[i] {
            let c = v.dot(n);
            if c.abs() < 0.5 {
                continue;
            }
            match side {
                None => side = Some(c.signum()),
                Some(s) if s != c.signum() => return None,
                _ => {}
            }
        }
        side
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
            .map(|i| self.point_depth(i, (mesh, sheet), x_to_y, None, [tol, reach, 0.0], None))
            .collect();
    }

    /// The largest allowance (world units).
    pub fn max_allowance(&self) -> f64 {
        self.allowance.iter().copied().fold(0.0, f64::max)
    }

    /// The deepest excess crossing of the points carried by `x_to_y` along
    /// `path` against `y`'s faces (`mesh`, `sheet`), looking `reach` past each
    /// point.
    #[allow(clippy::too_many_arguments)]
    pub fn deepest(
        &self,
        mesh: &TriMesh,
        sheet: &Sheet,
        x_to_y: &DAffine3,
        path: Path,
        tol: f64,
        reach: f64,
    ) -> Option<Deepest> {
        self.deepest_above(mesh, sheet, x_to_y, path, [tol, reach], 0.0, None)
    }

    /// The same, counting only excesses over `floor`: points that cannot
    /// beat it are not looked at. With a `trail` of the last sample (a slide,
    /// or a turn of less than half a turn since), each point is looked for
    /// only as far as it can have got: see [`Trail`].
    #[allow(clippy::too_many_arguments)]
    pub fn deepest_above(
        &self,
        mesh: &TriMesh,
        sheet: &Sheet,
        x_to_y: &DAffine3,
        path: Path,
        [tol, reach]: [f64; 2],
        floor: f64,
        mut trail: Option<&mut Trail>,
    ) -> Option<Deepest> {
        let arc = self.arc(x_to_y, path);
        if matches!(path, Path::Chord) {
            trail = None;
        }
        if let Some(t) = trail.as_deref_mut() {
            t.0.resize(self.points.len(), None);
        }
        let bounds = mesh.local_aabb();
        // The deepest point last time is likely the deepest again: asked first,
        // it lets more points and faces be skipped. Ties go to the lowest index,
        // so the order does not change the answer.
        let mut best: Option<(Deepest, usize)> = None;
        let beats = |excess: f64, i: usize, best: &Option<(Deepest, usize)>| match best {
            None => excess > floor,
            Some((b, j)) => excess > b.excess || (excess == b.excess && i < *j),
        };
        for i in self.deepest_last.order(self.points.len()) {
            let p = x_to_y.transform_point3(self.points[i]);
            // A point on the far side of a face got there by moving: its depth
            // is at most how far it moved since rest (and a tolerance, when it
            // rested on the face). Points that cannot beat the deepest so far are
            // skipped, and no face farther than that bound is looked at.
            let moved = p.distance(self.rest[i]) + tol;
            let last = trail.as_deref().and_then(|t| t.0[i]);
            let outer = last.map_or(reach, |(q, crossed)| crossed + p.distance(q) + tol);
            let reach = outer.min(moved + tol);
            let mut crossed = 0.0;
            let above = self.allowance[i] + best.map_or(floor, |(b, _)| b.excess);
            let looked = bounds
                .loosened(outer as f32)
                .contains_local_point(p.as_vec3())
                && beats(moved - self.allowance[i], i, &best);
            if looked {
                let follow = trail.is_some().then_some(&mut crossed);
                let d = self.point_depth(
                    i,
                    (mesh, sheet),
                    x_to_y,
                    arc.as_ref(),
                    [tol, reach, above],
                    follow,
                ) - self.allowance[i];
                if beats(d, i, &best) {
                    best = Some((Deepest { excess: d, at: p }, i));
                }
            }
            if let Some(t) = trail.as_deref_mut() {
                // Not looked at: no deeper than it could have got.
                t.0[i] = Some((
                    p,
                    if looked {
                        f64::max(crossed, above)
                    } else {
                        reach
                    },
                ));
            }
        }
        if let Some((_, i)) = best {
            self.deepest_last.remember(i);
        }
        best.map(|(b, _)| b)
    }

    /// The side of the plane of a face (unit normal `n` through `a`) that point
    /// `i` was on at rest, `d0` its signed distance then; `None` when the face
    /// never counts against it.
    fn rest_side(&self, i: usize, n: DVec3, a: DVec3, d0: f64, tol: f64) -> Option<f64> {
        if d0.abs() > tol {
            return Some(d0.signum());
        }
        if let Some(side) = self.material_side(i, n) {
            // Resting on the face, its own material on one side of it; when
            // the other part lies on that side too (two door fronts flush
            // in one plane, a drawer along the inside of its carcass), the
            // point leaves both moving off it, and enters both moving in.
            let dy = n.dot(self.bulk[1] - a);
            return (dy.abs() <= tol || dy.signum() != side).then_some(side);
        }
        // Resting on the face: its side is its own part's, when the two
        // parts lie on opposite sides of the face (a door on its frame)
        // or the face's part is flat in its plane (a door that is one
        // sheet has no side of its own there). Both on one side (a
        // drawer along the inside of its carcass, two coplanar drawer
        // fronts) or its own part flat in it: no side to keep.
        let (dx, dy) = (n.dot(self.bulk[0] - a), n.dot(self.bulk[1] - a));
        (dx.abs() > tol && (dy.abs() <= tol || dx.signum() != dy.signum())).then_some(dx.signum())
    }

    /// The arc the points followed from rest to `x_to_y`, when `path` is one turn.
    fn arc(&self, x_to_y: &DAffine3, path: Path) -> Option<Arc> {
        match path {
            Path::Arc { turn, axis } => Arc::of(&(*x_to_y * self.rest_map.inverse()), turn, axis),
            Path::Line | Path::Chord => None,
        }
    }

    /// How the points go on from `x_to_y` along `path` (`arc` when it is one
    /// turn), per unit of the path's own parameter; `None` at rest or when
    /// several joints moved.
    fn onward(&self, x_to_y: &DAffine3, path: Path, arc: Option<&Arc>) -> Option<Onward> {
        match path {
            Path::Arc { .. } => arc.map(|arc| Onward::Turn {
                u: arc.u * arc.psi.signum(),
                c: arc.c,
            }),
            Path::Line => {
                let m = *x_to_y * self.rest_map.inverse();
                let identity = (m.matrix3 - glam::DMat3::IDENTITY)
                    .abs()
                    .to_cols_array()
                    .iter()
                    .all(|e| *e <= 1e-9);
                let t = m.translation.try_normalize()?;
                identity.then_some(Onward::Slide(t))
            }
            Path::Chord => None,
        }
    }

    /// How far the points may go on along `path` from `x_to_y` (radians of a
    /// turn, world units of a slide) with none deeper than its allowance plus
    /// `tol` past `y`'s faces. A point's depth behind a face grows no faster
    /// than it moves along that face's normal, so a point sliding along the
    /// face it rests on (a drawer in its carcass, a knob turning on its panel)
    /// keeps its depth however far it goes; faces farther than `radius` need
    /// the point to move that far first. `reach` as in [`Watch::deepest`].
    /// 0 when less than `need` can be certified.
    #[allow(clippy::too_many_arguments)]
    pub fn certified(
        &self,
        mesh: &TriMesh,
        sheet: &Sheet,
        x_to_y: &DAffine3,
        path: Path,
        tol: f64,
        reach: f64,
        [radius, need]: [f64; 2],
    ) -> f64 {
        let arc = self.arc(x_to_y, path);
        let Some(onward) = self.onward(x_to_y, path, arc.as_ref()) else {
            return 0.0;
        };
        // Rounding of the depths compared (f32 meshes in large units).
        let slack = 1e-6
            * (f64::from(mesh.local_aabb().extents().max_element())
                + x_to_y.translation.abs().max_element());
        // A face counts only once the point is within `reach` of it, and its
        // foot within a tolerance.
        let free = radius - reach - tol - slack;
        if free <= 0.0 {
            return 0.0;
        }
        let mut best = f64::INFINITY;
        for i in self.hardest.order(self.points.len()) {
            if self.embedded[i].get() == Some(&true) {
                continue;
            }
            let short = || {
                self.hardest.remember(i);
                0.0
            };
            let p = x_to_y.transform_point3(self.points[i]);
            // Per unit of the path: the point's velocity and a bound on how
            // its direction turns (|p''| for a turn, 0 for a slide).
            let (v, curve) = match onward {
                Onward::Turn { u, c } => {
                    let w = u.cross(p - c);
                    (w, w.length())
                }
                Onward::Slide(t) => (t, 0.0),
            };
            let speed = v.length();
            // Faces beyond `radius` only count once it moved past `free`; the
            // gain bound below holds for half a radian of a turn.
            let mut limit = if speed > 0.0 {
                free / speed
            } else {
                f64::INFINITY
            };
            if matches!(onward, Onward::Turn { .. }) {
                limit = limit.min(0.5);
            }
            if limit < need {
                return short();
            }
            let lo = (p - radius).as_vec3();
            let hi = (p + radius).as_vec3();
            let threshold = self.allowance[i] + tol;
            for f in mesh.bvh().intersect_aabb(&Aabb::new(lo, hi)) {
                let f = f as usize;
                let [n, a] = sheet.planes[f];
                if n == DVec3::ZERO {
                    continue;
                }
                let Some(side0) = self.rest_side(i, n, a, n.dot(self.rest[i] - a), tol) else {
                    continue;
                };
                let m = sheet.material[f];
                if m != material::SHEET && side0 != f64::from(m) {
                    continue;
                }
                // How far behind the face's plane it is now (negative: on its
                // rest side), and what it may gain: it counts only past the
                // threshold, and then at most as deep as it is behind.
                let d = n.dot(p - a);
                let behind = -side0 * d;
                let margin = threshold - behind - slack;
                if margin <= 0.0 {
                    // Behind a face it went round, not through: it cannot count
                    // while the point goes on (see `went_through`), nor once
                    // back on its rest side.
                    let d0 = n.dot(self.rest[i] - a);
                    let (ends, resting) = ([self.rest[i], p], d0.abs() <= tol);
                    if !sheet.went_through(f, ends, [d0, d], resting, arc.as_ref(), tol) {
                        continue;
                    }
                    return short();
                }
                // Gain after δ: g·sin δ + (1 − cos δ)·curve ≤ g·δ + 7/12·curve·δ²
                // for δ ≤ ½ (|g| ≤ curve on a turn).
                let g = -side0 * n.dot(v);
                let k = 7.0 / 6.0 * curve;
                let delta = if k > 0.0 {
                    (-g + (g * g + 2.0 * k * margin).sqrt()) / k
                } else if g > 0.0 {
                    margin / g
                } else {
                    f64::INFINITY
                };
                limit = limit.min(delta);
                if limit < need {
                    return short();
                }
            }
            best = best.min(limit);
        }
        if best.is_finite() { best } else { 0.0 }
    }

    /// The depth of point `i` carried by `x_to_y` past `y`'s faces, looking
    /// `reach` past it; exact when deeper than `above`, and otherwise at most
    /// `above` (faces it is no deeper behind are not looked at). `crossed`, when
    /// given, is raised to the farthest it is behind any face it went through,
    /// within the faces looked at, counted or not.
    fn point_depth(
        &self,
        i: usize,
        (mesh, sheet): (&TriMesh, &Sheet),
        x_to_y: &DAffine3,
        arc: Option<&Arc>,
        [tol, reach, above]: [f64; 3],
        mut crossed: Option<&mut f64>,
    ) -> f64 {
        let p = x_to_y.transform_point3(self.points[i]);
        let p0 = self.rest[i];
        // A face it went through holds the point where its path met the face's
        // plane (within a tolerance): only faces near the path are looked at.
        let (lo, hi) = match arc {
            Some(arc) => arc.bounds(p0),
            None => (p0.min(p), p0.max(p)),
        };
        let slack = DVec3::splat(2.0 * tol + 1e-6 * p.abs().max_element());
        let (lo, hi) = ((lo - slack).max(p - reach), (hi + slack).min(p + reach));
        if lo.cmpgt(hi).any() {
            return 0.0;
        }
        let query = Aabb::new(lo.as_vec3(), hi.as_vec3());
        let mut depth: f64 = 0.0;
        let mut past_solid: f64 = 0.0;
        for f in mesh.bvh().intersect_aabb(&query) {
            let f = f as usize;
            let [n, a] = sheet.planes[f];
            if n == DVec3::ZERO {
                continue;
            }
            let d = n.dot(p - a);
            // Beyond the reach it cannot count, but the deepest crossing
            // there is still worth knowing to whoever follows the point.
            let far = d.abs() > reach;
            if d.abs() <= depth
                || d.abs() < above
                || (far && crossed.as_deref().is_none_or(|c| d.abs() <= *c))
            {
                continue;
            }
            let d0 = n.dot(p0 - a);
            let resting = d0.abs() <= tol;
            let Some(side0) = self.rest_side(i, n, a, d0, tol) else {
                continue;
            };
            // Into the material of a solid, or through a sheet; a point
            // leaving a solid (a door's lip embedded in its frame at rest)
            // crosses faces as well and is not a penetration.
            let m = sheet.material[f];
            if d.signum() == side0 || (m != material::SHEET && side0 != f64::from(m)) {
                continue;
            }
            // Gone through `f`, and still behind the sheet: its foot on `f`'s
            // plane lies on the sheet (on `f` or a coplanar neighbour), not
            // past its rim.
            // The foot on `f` itself is on the surface; only a foot past `f`'s
            // edges needs the search for a coplanar neighbour.
            if !sheet.went_through(f, [p0, p], [d0, d], resting, arc, tol) {
                continue;
            }
            if let Some(c) = crossed.as_deref_mut() {
                *c = c.max(d.abs());
            }
            let foot = p - d * n;
            if !far && (sheet.covers(f, foot) || on_surface(mesh, foot, tol)) {
                if *self.embedded[i].get_or_init(|| sheet.encloses(p0)) {
                    if let Some(c) = crossed {
                        *c = 0.0;
                    }
                    return 0.0;
                }
                // Past a sheet, as far as it went behind it; past a solid's face,
                // see `solid_depth`.
                if m == material::SHEET {
                    depth = depth.max(d.abs());
                } else {
                    past_solid = past_solid.max(d.abs());
                }
            }
        }
        // Inside a solid, no deeper than its distance to the solid's surface (a
        // drawer's side sliding along a flush neighbour it overlaps by a hair is
        // that hair deep, however far it slides); but a point behind a solid's
        // face and no longer inside it went through the solid and out, and is as
        // deep as it went past the face.
        if past_solid > depth {
            depth = depth.max(sheet.solid_depth(p, past_solid));
        }
        depth
    }
}

/// The closed, outward-wound `faces` as a mesh that tells inside from
/// outside; `None` when there are none.
fn solid_mesh(faces: &[[DVec3; 3]]) -> Option<TriMesh> {
    use rapier3d::parry::shape::TriMeshFlags;
    if faces.is_empty() {
        return None;
    }
    let vertices: Vec<Vec3> = faces.iter().flatten().map(|p| p.as_vec3()).collect();
    let indices: Vec<[u32; 3]> = (0..faces.len() as u32)
        .map(|i| [3 * i, 3 * i + 1, 3 * i + 2])
        .collect();
    let flags = TriMeshFlags::ORIENTED | TriMeshFlags::MERGE_DUPLICATE_VERTICES;
    TriMesh::with_flags(vertices, indices, flags).ok()
}

/// Whether `p` lies within `tol` of `mesh`'s surface.
fn on_surface(mesh: &TriMesh, p: DVec3, tol: f64) -> bool {
    use rapier3d::parry::query::PointQuery;
    let foot = mesh.project_local_point(p.as_vec3(), false).point;
    foot.as_dvec3().distance(p) <= tol
}

/// A rest pair of open shells measured by depth: the triangles of each link
/// near the other at rest (its band) watched both ways, `a`'s points against
/// `b`'s band faces and `b`'s points against `a`'s.
pub struct SheetPair {
    pub a: usize,
    pub b: usize,
    /// Every joint's value when the sides were taken (mimics resolved).
    pub rest_values: Vec<f64>,
    /// `[a's points in b, b's points in a]`.
    watches: [Watch; 2],
    /// `[b's band, a's band]`, with the meshes whose BVHs find the faces.
    sheets: [(TriMesh, Sheet); 2],
}

/// One way of watching a sheet pair: one link's points against the other's
/// band, in the band's frame (`frame`: that link's pose).
struct Side<'a> {
    watch: &'a Watch,
    faces: (&'a TriMesh, &'a Sheet),
    x_to_y: DAffine3,
    frame: DAffine3,
    path: Path,
    reach: f64,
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
        let sheets = [
            (band_b.clone(), Sheet::of_part(&band_b, parts[1])),
            (band_a.clone(), Sheet::of_part(&band_a, parts[0])),
        ];
        let watch = |band: &TriMesh, own: &Sheet, map: &DAffine3, bulk: [DVec3; 2]| {
            let (points, faces): (Vec<DVec3>, Vec<Vec<u32>>) =
                sample_points(band, &all(band), spacing).into_iter().unzip();
            Watch::new(points, map, bulk).with_faces(&faces, own)
        };
        let mut watches = [
            watch(&band_a, &sheets[1].1, a_to_b, centroids),
            watch(&band_b, &sheets[0].1, &b_to_a, [centroids[1], centroids[0]]),
        ];
        watches[0].settle(&sheets[0].0, &sheets[0].1, a_to_b, tol, reach);
        watches[1].settle(&sheets[1].0, &sheets[1].1, &b_to_a, tol, reach);
        SheetPair {
            a,
            b,
            rest_values: Vec::new(),
            watches,
            sheets,
        }
    }

    /// Watched points on both sides.
    pub fn points(&self) -> usize {
        self.watches[0].len() + self.watches[1].len()
    }

    /// The deepest excess crossing either way with `a` and `b` at `pa`, `pb`
    /// (world units), `a` having moved along `path` relative to `b` (an arc's
    /// axis in world coordinates), looking `reach` past the deepest allowance;
    /// the point in world coordinates. Only excesses over `floor` count.
    /// `trails`: each side's [`Trail`] from the last sample, kept up to date.
    pub fn deepest(
        &self,
        pa: &DAffine3,
        pb: &DAffine3,
        path: Path,
        [tol, reach]: [f64; 2],
        floor: f64,
        mut trails: Option<&mut [Trail; 2]>,
    ) -> Option<Deepest> {
        let mut best: Option<Deepest> = None;
        for (k, side) in self.sides(pa, pb, path, reach).into_iter().enumerate() {
            let above = best.map_or(floor, |b| b.excess);
            let (mesh, sheet) = side.faces;
            if let Some(d) = side.watch.deepest_above(
                mesh,
                sheet,
                &side.x_to_y,
                side.path,
                [tol, side.reach],
                above,
                trails.as_deref_mut().map(|t| &mut t[k]),
            ) && d.excess > above
            {
                best = Some(Deepest {
                    excess: d.excess,
                    at: side.frame.transform_point3(d.at),
                });
            }
        }
        best
    }

    /// How far (radians of a turn, world units of a slide) `a` may go on
    /// along `path` from `pa`, `pb` with no point either way deeper than its
    /// allowance plus `tol` ([`Watch::certified`]); 0 when less than `need`.
    pub fn certified(
        &self,
        pa: &DAffine3,
        pb: &DAffine3,
        path: Path,
        tol: f64,
        reach: f64,
        [radius, need]: [f64; 2],
    ) -> f64 {
        let mut best = f64::INFINITY;
        for side in self.sides(pa, pb, path, reach) {
            let (mesh, sheet) = side.faces;
            let (x_to_y, r) = (&side.x_to_y, side.reach);
            best = best.min(side.watch.certified(
                mesh,
                sheet,
                x_to_y,
                side.path,
                tol,
                r,
                [radius + r, need],
            ));
            if best <= 0.0 {
                return 0.0;
            }
        }
        best
    }

    /// Whether `a` may go on along `path` from `pa`, `pb` for `travel` (radians
    /// of a turn, world units of a slide) with no point either way deeper than
    /// its allowance plus `tol` anywhere on the way ([`Watch::clear_along`]).
    pub fn clear_along(
        &self,
        pa: &DAffine3,
        pb: &DAffine3,
        path: Path,
        [tol, reach]: [f64; 2],
        travel: f64,
    ) -> bool {
        self.sides(pa, pb, path, reach).iter().all(|side| {
            let (mesh, sheet) = side.faces;
            let (x_to_y, r) = (&side.x_to_y, side.reach);
            side.watch
                .clear_along(mesh, sheet, x_to_y, side.path, tol, r, travel)
        })
    }

    /// Both ways of watching the pair with `a` and `b` at `pa`, `pb`: `a`'s
    /// points against `b`'s band, then `b`'s against `a`'s, each with the path
    /// as its watched part moved and `reach` past its deepest allowance.
    fn sides(&self, pa: &DAffine3, pb: &DAffine3, path: Path, reach: f64) -> [Side<'_>; 2] {
        let a_to_b = pb.inverse() * *pa;
        let ends = [(a_to_b, *pb), (a_to_b.inverse(), *pa)];
        std::array::from_fn(|k| {
            let (x_to_y, frame) = ends[k];
            let watch = &self.watches[k];
            let (mesh, sheet) = &self.sheets[k];
            Side {
                watch,
                faces: (mesh, sheet),
                x_to_y,
                frame,
                path: path.seen_by([1.0, -1.0][k], &frame.inverse()),
                reach: reach + watch.max_allowance(),
            }
        })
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

/// Points spread over the triangles `tris` of `mesh` (in its frame), each
/// with the triangle it was taken from: the corners plus a barycentric grid
/// no coarser than `spacing`, or coarser when that would exceed [`MAX_POINTS`].
pub fn sample_points(mesh: &TriMesh, tris: &[u32], spacing: f64) -> Vec<(DVec3, Vec<u32>)> {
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
    let mut seen: FxHashMap<(u64, u64, u64), usize> = FxHashMap::default();
    let mut out: Vec<(DVec3, Vec<u32>)> = Vec::new();
    let mut push = |p: DVec3, face: u32, out: &mut Vec<(DVec3, Vec<u32>)>| match seen.get(&key(p)) {
        Some(&k) => out[k].1.push(face),
        None => {
            seen.insert(key(p), out.len());
            out.push((p, vec![face]));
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
                push(c[0] + (c[1] - c[0]) * a + (c[2] - c[0]) * b, i, &mut out);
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

    /// A turn by `q` about the line along y through `hinge`.
    fn about_y(hinge: DVec3, q: f64) -> DAffine3 {
        DAffine3::from_translation(hinge)
            * DAffine3::from_axis_angle(DVec3::Y, q)
            * DAffine3::from_translation(-hinge)
    }

    /// The 1 × 1 sheet in z = 0, x and y from 0 to 1.
    fn unit_sheet() -> TriMesh {
        quad([
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
        ])
    }

    /// The unit sheet, and `p0` above it watched against it (its part's bulk
    /// above the sheet, the sheet's below).
    fn point_over_unit_sheet(p0: DVec3) -> (TriMesh, Sheet, Watch) {
        let mesh = unit_sheet();
        let sheet = Sheet::new(&mesh);
        let bulk = [DVec3::new(0.5, 0.5, 0.3), DVec3::new(0.5, 0.5, -0.1)];
        let w = Watch::new(vec![p0], &DAffine3::IDENTITY, bulk);
        (mesh, sheet, w)
    }

    /// A point followed from sample to sample is looked for as far behind the
    /// sheet as it got: pushed 0.3 through in steps of 0.05, it reads 0.3 deep,
    /// where looked for afresh, 0.06 past the faces, it is not found at all.
    #[test]
    fn a_followed_point_is_as_deep_as_it_went_past_any_first_reach() {
        let (mesh, sheet, w) = point_over_unit_sheet(DVec3::new(0.5, 0.5, 0.1));
        let (tol, reach) = (1e-3, 0.06);
        let at = |z: f64| DAffine3::from_translation(DVec3::new(0.0, 0.0, z - 0.1));
        let mut trail = Trail::default();
        let mut followed = 0.0;
        for k in 1..=8 {
            let z = 0.1 - 0.05 * k as f64;
            followed = w
                .deepest_above(
                    &mesh,
                    &sheet,
                    &at(z),
                    Path::Line,
                    [tol, reach],
                    0.0,
                    Some(&mut trail),
                )
                .map_or(0.0, |d| d.excess);
        }
        assert!((followed - 0.3).abs() < 1e-9, "{followed}");
        let afresh = w.deepest(&mesh, &sheet, &at(-0.3), Path::Line, tol, reach);
        assert!(afresh.is_none(), "{afresh:?}");
    }

    #[test]
    fn a_point_pushed_through_a_sheet_is_as_deep_as_it_went() {
        // A 1 × 1 sheet in z = 0; a point 0.1 above it pushed down to z = -0.3.
        let sheet_mesh = unit_sheet();
        let sheet = Sheet::new(&sheet_mesh);
        let w = Watch::new(
            vec![DVec3::new(0.5, 0.5, 0.1)],
            &DAffine3::IDENTITY,
            [DVec3::new(0.5, 0.5, 0.2), DVec3::new(0.5, 0.5, -0.1)],
        );
        let at = |z: f64| DAffine3::from_translation(DVec3::new(0.0, 0.0, z - 0.1));
        let depth = |z: f64| {
            w.deepest(&sheet_mesh, &sheet, &at(z), Path::Line, 1e-3, 1.0)
                .map_or(0.0, |d| d.excess)
        };
        assert_eq!(depth(0.05), 0.0);
        assert_eq!(depth(0.0), 0.0);
        assert!((depth(-0.3) - 0.3).abs() < 1e-9);
        // Past the rim instead of through the sheet: its path meets the plane
        // beside the sheet, at x = 1.2.
        let beside = DAffine3::from_translation(DVec3::new(1.4, 0.0, -0.2));
        assert!(
            w.deepest(&sheet_mesh, &sheet, &beside, Path::Line, 1e-3, 1.0)
                .is_none()
        );
    }

    /// Points on the 0.6 × 0.3 flap standing on the unit sheet along y = 0.5,
    /// hinged on its bottom edge (the x axis through (0, 0.5, 0)).
    fn flap_on_the_unit_sheet() -> (Watch, DAffine3) {
        let mut points = Vec::new();
        for i in 0..=12 {
            for k in 0..=6 {
                points.push(DVec3::new(0.2 + 0.05 * i as f64, 0.5, 0.05 * k as f64));
            }
        }
        let bulk = [DVec3::new(0.5, 0.5, 0.15), DVec3::new(0.5, 0.5, 0.0)];
        let w = Watch::new(points, &DAffine3::IDENTITY, bulk);
        let hinge = DAffine3::from_translation(DVec3::new(0.0, 0.5, 0.0));
        (w, hinge)
    }

    #[test]
    fn a_certified_turn_never_crosses_and_a_slide_along_the_sheet_goes_as_far_as_it_looks() {
        let sheet_mesh = unit_sheet();
        let sheet = Sheet::new(&sheet_mesh);
        let (w, hinge) = flap_on_the_unit_sheet();
        let (tol, reach) = (1e-3, 5e-3);
        let about_x = |q: f64| hinge * DAffine3::from_rotation_x(q) * hinge.inverse();
        let excess = |q: f64| {
            let path = Path::Arc {
                turn: q,
                axis: DVec3::X,
            };
            w.deepest(&sheet_mesh, &sheet, &about_x(q), path, tol, reach)
                .map_or(0.0, |d| d.excess)
        };
        // Folding down onto the sheet: the top edge (0.3 from the hinge) lies in
        // it at π/2 and is a tolerance through it at π/2 + asin(tol / 0.3).
        let through = std::f64::consts::FRAC_PI_2 + (tol / 0.3).asin();
        let mut certified_far = 0;
        for i in 0..60 {
            let q = 0.02 + 1.5 * i as f64 / 60.0;
            let path = Path::Arc {
                turn: q,
                axis: DVec3::X,
            };
            let delta = w.certified(
                &sheet_mesh,
                &sheet,
                &about_x(q),
                path,
                tol,
                reach,
                [0.2, 0.0],
            );
            assert!(
                q + delta <= through + 1e-9,
                "certified past the crossing from {q}: {delta}"
            );
            for k in 1..=40 {
                let at = q + delta * k as f64 / 40.0;
                assert!(
                    excess(at) <= tol,
                    "certified from {q} by {delta}, {} at {at}",
                    excess(at)
                );
            }
            if q + delta >= 1.2 && q < 1.0 {
                certified_far += 1;
            }
        }
        assert!(
            certified_far > 0,
            "no certificate reached far from the sheet"
        );
        assert!(excess(through + 1e-3) > tol);
        // Sliding along the sheet the flap's bottom edge rests on: nothing deeper
        // however far, so the certificate is what the radius allows; tilted into
        // the sheet by 1 %, a tolerance of sinking is 0.1 of sliding.
        let slide = |t: DVec3| DAffine3::from_translation(t);
        let along = w.certified(
            &sheet_mesh,
            &sheet,
            &slide(DVec3::new(0.01, 0.0, 0.0)),
            Path::Line,
            tol,
            reach,
            [0.3, 0.0],
        );
        assert!((along - (0.3 - reach - tol)).abs() < 1e-5, "{along}");
        let down = DVec3::new(1.0, 0.0, -0.01).normalize();
        let tilted = w.certified(
            &sheet_mesh,
            &sheet,
            &slide(0.01 * down),
            Path::Line,
            tol,
            reach,
            [0.3, 0.0],
        );
        let sunk = 0.01 * 0.01 / down.length();
        assert!(
            (tilted * 0.01 / down.length() - (tol - sunk)).abs() < 1e-5,
            "{tilted}"
        );
        // Asking for more than can be had gives nothing.
        let short = w.certified(
            &sheet_mesh,
            &sheet,
            &slide(0.01 * down),
            Path::Line,
            tol,
            reach,
            [0.3, 0.2],
        );
        assert_eq!(short, 0.0);
    }

    #[test]
    fn only_a_face_beyond_an_edge_makes_it_smooth_not_one_lying_over_the_same_side() {
        // Face 0 above the x axis; a second face shares that edge either on the
        // same side (a soup face lying over it) or beyond it (a continuation).
        let sheet_with = |third: [f64; 3]| {
            let v: Vec<Vec3> = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], third]
                .iter()
                .map(|p| DVec3::from(*p).as_vec3())
                .collect();
            Sheet::new(&TriMesh::new(v, vec![[0, 1, 2], [1, 0, 3]]).unwrap())
        };
        let just_past = DVec3::new(0.5, -5e-4, 0.0);
        let over = sheet_with([0.5, 0.5, 0.0]);
        assert!(!over.within(0, just_past, 1e-3, 1e-3), "a rim, not smooth");
        let beyond = sheet_with([0.5, -0.5, 0.0]);
        assert!(
            beyond.within(0, just_past, 1e-3, 1e-3),
            "smooth into the next face"
        );
    }

    #[test]
    fn a_point_going_down_the_rim_of_a_split_rectangle_has_not_gone_through_either_half() {
        // The 2 × 1 rectangle in z = 0 split along its diagonal (0, 0)–(2, 1); a
        // point goes straight down its top rim y = 1, a tolerance's tenth from
        // the diagonal and twice a tolerance from the corner.
        let v: Vec<Vec3> = [[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]]
            .map(|[x, y]| Vec3::new(x, y, 0.0))
            .to_vec();
        let mesh = TriMesh::new(v, vec![[0, 1, 2], [0, 2, 3]]).unwrap();
        let sheet = Sheet::new(&mesh);
        let tol = 1e-3;
        let depth = |x: f64, y: f64| {
            let bulk = [DVec3::new(x, y, 0.2), DVec3::new(1.0, 0.5, -0.1)];
            let w = Watch::new(vec![DVec3::new(x, y, 0.1)], &DAffine3::IDENTITY, bulk);
            let down = DAffine3::from_translation(DVec3::new(0.0, 0.0, -0.4));
            w.deepest(&mesh, &sheet, &down, Path::Line, tol, 1.0)
                .map_or(0.0, |d| d.excess)
        };
        assert_eq!(depth(1.998, 1.0), 0.0);
        // Through the middle of either half, and across the diagonal itself.
        assert!((depth(1.5, 0.25) - 0.3).abs() < 1e-9);
        assert!((depth(0.5, 0.75) - 0.3).abs() < 1e-9);
        assert!((depth(1.0, 0.5) - 0.3).abs() < 1e-9);
    }

    #[test]
    fn a_point_leaving_a_solid_panel_is_not_a_penetration_but_one_entering_it_is() {
        let slab = material::fixtures::cuboid(Vec3::ZERO, Vec3::new(1.0, 1.0, 0.1), true, false);
        let bulk = [DVec3::new(0.5, 0.5, 0.5), DVec3::new(0.5, 0.5, 0.05)];
        let up = |z: f64| DAffine3::from_translation(DVec3::new(0.0, 0.0, z));
        let depth = |sheet: &Sheet, from: f64, to: f64| {
            let w = Watch::new(vec![DVec3::new(0.5, 0.5, from)], &DAffine3::IDENTITY, bulk);
            w.deepest(&slab, sheet, &up(to - from), Path::Line, 1e-3, 1.0)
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
        assert!(
            w.deepest(&mesh, &sheet, &out, Path::Line, 1e-3, 0.5)
                .is_none()
        );
    }

    #[test]
    fn a_point_that_went_round_a_rim_has_not_gone_through_the_sheet() {
        // A 1 × 1 sheet in z = 0 (x, y in [0, 1]); a hinge along y through
        // x = 0.9, z = 0, near its rim x = 1 (a laptop screen folding round
        // the edge of its base).
        let (hinge, p0) = (DVec3::new(0.9, 0.0, 0.0), DVec3::new(0.5, 0.5, 0.1));
        let (sheet_mesh, sheet, w) = point_over_unit_sheet(p0);
        let turn = |q: f64| about_y(hinge, q);
        let r = (p0 - hinge).with_y(0.0).length();
        // From 166° round over the rim (x = 0.9 + r > 1) to just below the
        // hinge: 256°, the long way, ending under the sheet.
        let round = 256.0f64.to_radians();
        let below = turn(round).transform_point3(p0);
        assert!(below.z < -0.3 && below.x > 0.0 && below.x < 1.0, "{below}");
        let depth = |q: f64, path: Path| {
            w.deepest(&sheet_mesh, &sheet, &turn(q), path, 1e-3, 1.0)
                .map_or(0.0, |d| d.excess)
        };
        let arc = |turn: f64| Path::Arc {
            turn,
            axis: DVec3::Y,
        };
        assert_eq!(depth(round, arc(round)), 0.0);
        // The straight segment from rest would have cut through the sheet.
        assert!((depth(round, Path::Chord) - (-below.z)).abs() < 1e-9);
        // The short way round goes through the sheet at x = 0.9 − r.
        let through = round - std::f64::consts::TAU;
        assert!(0.9 - r > 0.0);
        let d = depth(through, arc(through));
        assert!((d - (-below.z)).abs() < 1e-9, "{d}");
    }

    #[test]
    fn a_point_resting_on_a_face_takes_its_side_from_its_own_material_before_its_bulk() {
        // A frame panel in z = 0; a door slab resting on it from above, whose
        // centroid sits below the panel (an inner plug reaching into the
        // cavity): the bulk would put the door under the panel.
        let panel = unit_sheet();
        let sheet = Sheet::new(&panel);
        let door = material::fixtures::cuboid(
            Vec3::new(0.2, 0.2, 0.0),
            Vec3::new(0.8, 0.8, 0.1),
            false,
            false,
        );
        let own = Sheet::of_part(&door, &door);
        // The slab's bottom face centre, on the panel.
        let (p, faces): (Vec<DVec3>, Vec<Vec<u32>>) =
            sample_points(&door, &[0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11], 0.3)
                .into_iter()
                .filter(|(p, _)| p.z == 0.0 && p.x > 0.3 && p.x < 0.7 && p.y > 0.3 && p.y < 0.7)
                .unzip();
        assert!(!p.is_empty());
        let plug_bulk = [DVec3::new(0.5, 0.5, -0.2), DVec3::new(0.5, 0.5, -0.5)];
        let w = Watch::new(p, &DAffine3::IDENTITY, plug_bulk).with_faces(&faces, &own);
        let lift = DAffine3::from_translation(DVec3::new(0.0, 0.0, 0.05));
        let push = DAffine3::from_translation(DVec3::new(0.0, 0.0, -0.05));
        let depth = |t: &DAffine3| {
            w.deepest(&panel, &sheet, t, Path::Line, 1e-3, 1.0)
                .map_or(0.0, |d| d.excess)
        };
        // Lifted off the panel: no penetration; pushed into it: 0.05 deep.
        assert_eq!(depth(&lift), 0.0);
        assert!((depth(&push) - 0.05).abs() < 1e-6);
        // Without its faces' material the bulk decides: both parts' centroids
        // lie below the panel, so it sees no side and misses the push.
        let blind = Watch::new(w.points.clone(), &DAffine3::IDENTITY, plug_bulk);
        let blind_depth = |t: &DAffine3| {
            blind
                .deepest(&panel, &sheet, t, Path::Line, 1e-3, 1.0)
                .map_or(0.0, |d| d.excess)
        };
        assert_eq!(blind_depth(&push), 0.0);
    }

    #[test]
    fn a_point_inside_a_closed_piece_of_an_open_part_at_rest_only_comes_out() {
        // A door whose closed frame rail (0.4 × 1 × 0.1) carries a glass pane,
        // a lone sheet: as a whole the door is open, so every face reads as a
        // sheet. A point of the body sunk in the rail at rest leaves through
        // the rail's bottom face when the door opens.
        let rail = material::fixtures::cuboid(Vec3::ZERO, Vec3::new(0.4, 1.0, 0.1), false, false);
        let mut v = rail.vertices().to_vec();
        let mut f = rail.indices().to_vec();
        let k = v.len() as u32;
        v.extend([
            Vec3::new(0.4, 0.0, 0.08),
            Vec3::new(1.4, 0.0, 0.08),
            Vec3::new(1.4, 1.0, 0.08),
            Vec3::new(0.4, 1.0, 0.08),
        ]);
        f.extend([[k, k + 1, k + 2], [k, k + 2, k + 3]]);
        let door = TriMesh::new(v, f).unwrap();
        // Every face a sheet, as PartNet's doors read when the pane's rim
        // joins the rail's faces into one open patch.
        let sheet = Sheet {
            part: Some(door.clone()),
            ..Sheet::new(&door)
        };
        let bulk = [DVec3::new(0.2, 0.5, -0.5), DVec3::new(0.7, 0.5, 0.05)];
        let out_of_rail = DAffine3::from_translation(DVec3::new(0.0, 0.0, -0.2));
        let depth = |p: DVec3| {
            Watch::new(vec![p], &DAffine3::IDENTITY, bulk)
                .deepest(&door, &sheet, &out_of_rail, Path::Line, 1e-3, 1.0)
                .map_or(0.0, |d| d.excess)
        };
        // Sunk 2 cm into the rail: it comes out, no penetration.
        assert_eq!(depth(DVec3::new(0.2, 0.5, 0.02)), 0.0);
        // Above the pane (outside every closed piece) and pushed down through
        // it: as deep as it went past the pane.
        let through_pane = depth(DVec3::new(0.9, 0.5, 0.09));
        assert!((through_pane - 0.19).abs() < 1e-6, "{through_pane}");
    }

    #[test]
    fn through_a_thin_solid_wall_is_as_deep_as_it_went_and_along_inside_one_as_deep_as_it_is() {
        // A closed wall 0.02 thick (z from 0 to 0.02).
        let wall = material::fixtures::cuboid(Vec3::ZERO, Vec3::new(1.0, 1.0, 0.02), true, false);
        let sheet = Sheet::of_part(&wall, &wall);
        let bulk = [DVec3::new(0.5, 0.5, 0.5), DVec3::new(0.5, 0.5, 0.01)];
        let depth = |p0: DVec3, by: DVec3| {
            Watch::new(vec![p0], &DAffine3::IDENTITY, bulk)
                .deepest(
                    &wall,
                    &sheet,
                    &DAffine3::from_translation(by),
                    Path::Line,
                    1e-3,
                    1.0,
                )
                .map_or(0.0, |d| d.excess)
        };
        // In from above and out below, to 0.3 under the wall: 0.32 past the
        // face it went in through.
        let through = depth(DVec3::new(0.5, 0.5, 0.1), DVec3::new(0.0, 0.0, -0.4));
        assert!((through - 0.32).abs() < 1e-6, "{through}");
        // In through the top near the wall's edge and on towards it: 15 mm
        // below the top face, but 5 mm from the side and the bottom.
        let along = depth(DVec3::new(0.95, 0.5, 0.025), DVec3::new(0.045, 0.0, -0.02));
        assert!((along - 0.005).abs() < 1e-6, "{along}");
    }

    #[test]
    fn an_arcs_box_holds_every_point_of_it_and_touches_its_extremes() {
        let mut seed = 7_u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for _ in 0..200 {
            let u = DVec3::new(rnd(), rnd(), rnd()).normalize();
            let arc = Arc::new(u, DVec3::new(rnd(), rnd(), rnd()), 8.0 * rnd());
            let p0 = DVec3::new(rnd(), rnd(), rnd()) * 2.0;
            let (lo, hi) = arc.bounds(p0);
            let w = p0 - arc.c;
            let along = u * u.dot(w);
            let perp = w - along;
            let (mut slo, mut shi) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
            for k in 0..=4000 {
                let t = arc.psi * k as f64 / 4000.0;
                let x = arc.c + along + perp * t.cos() + u.cross(perp) * t.sin();
                assert!(x.cmpge(lo - 1e-9).all() && x.cmple(hi + 1e-9).all());
                (slo, shi) = (slo.min(x), shi.max(x));
            }
            assert!((slo - lo).abs().max_element() < 1e-4 && (shi - hi).abs().max_element() < 1e-4);
        }
    }

    #[test]
    fn the_slack_past_a_smooth_edge_ends_a_slack_away_from_a_sliver() {
        // A sliver (1 long, 0.01 wide at its end) between two coplanar faces
        // on its long edges, so both are smooth; its short end is a rim.
        let v = [
            [0.0, 0.0],
            [1.0, -0.005],
            [1.0, 0.005],
            [0.5, 1.0],
            [0.5, -1.0],
        ]
        .map(|[x, y]| Vec3::new(x, y, 0.0));
        let mesh = TriMesh::new(v.to_vec(), vec![[0, 1, 2], [0, 2, 3], [0, 4, 1]]).unwrap();
        let sheet = Sheet::new(&mesh);
        // Just past a long edge: within the slack, the neighbour takes over.
        assert!(sheet.within(0, DVec3::new(0.5, 0.006, 0.0), 0.01, 0.01));
        // Half a unit beyond the sharp corner, yet within 0.01 of both long
        // edges' lines: not on the face.
        assert!(!sheet.within(0, DVec3::new(-0.5, 0.0, 0.0), 0.01, 0.01));
    }

    #[test]
    fn the_crossing_found_without_trigonometry_is_the_one_the_angles_give() {
        // Arcs of every extent below a revolution, both ways, against planes
        // cut at random through their circles: the last crossing by pseudo-angle
        // is where the angle-solving version, used for whole turns, puts it.
        let mut seed = 0x2545_f491_4f6c_dd1d_u64;
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut met = 0;
        for _ in 0..2000 {
            let u = DVec3::new(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5).normalize();
            let psi = (rnd() * 2.0 - 1.0) * 0.999 * std::f64::consts::TAU;
            let arc = Arc::new(u, DVec3::new(rnd(), rnd(), rnd()), psi);
            let p0 = DVec3::new(rnd(), rnd(), rnd()) * 2.0;
            let n = DVec3::new(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5).normalize();
            let (centre, perp, side) = arc.circle(p0);
            let a = centre + (perp + side) * (rnd() - 0.5);
            let coefficients = [n.dot(perp), n.dot(side), n.dot(centre - a)];
            let by_angles = arc.last_crossing_of_turns(centre, perp, side, coefficients);
            let fast = arc.last_crossing(p0, n, a);
            match (fast, by_angles) {
                (Some(x), Some(y)) => {
                    met += 1;
                    assert!(x.distance(y) < 1e-9, "{x} against {y}, psi {psi}");
                }
                (None, None) => {}
                other => panic!("{other:?}, psi {psi}"),
            }
        }
        assert!(met > 500, "{met} arcs met their planes");
    }

    #[test]
    fn a_half_turn_goes_the_way_the_joint_turned() {
        // A point 0.1 above the unit sheet near its rim, turned half round a
        // hinge line along y at x = 0.9: both ways end 0.1 under the sheet;
        // the right-hand way passes over the rim (x = 1.012), the other way
        // through the sheet (x = 0.788).
        let (hinge, p0) = (DVec3::new(0.9, 0.0, 0.0), DVec3::new(0.85, 0.5, 0.1));
        let (sheet_mesh, sheet, w) = point_over_unit_sheet(p0);
        let half = about_y(hinge, std::f64::consts::PI);
        let depth = |turn: f64| {
            w.deepest(
                &sheet_mesh,
                &sheet,
                &half,
                Path::Arc {
                    turn,
                    axis: DVec3::Y,
                },
                1e-3,
                1.0,
            )
            .map_or(0.0, |d| d.excess)
        };
        assert_eq!(depth(std::f64::consts::PI), 0.0);
        assert!((depth(-std::f64::consts::PI) - 0.1).abs() < 1e-9);
    }
}
