//! A certificate for a whole stretch of a turn or a slide at once: whether
//! any watched point could count as deeper than its allowance plus the
//! tolerance anywhere along it, decided in closed form per point and face.
//!
//! [`Watch::certified`] bounds how fast each point's depth behind every
//! nearby plane can grow, which cannot tell a face from the plane it lies
//! in: a point of a wheel turning round a faceted axle goes behind the plane
//! of each facet as soon as it passes the facet's end, and so never got
//! further than a fraction of a facet. Here a face counts only where the
//! sampled measure could count it ([`Watch::deepest`] asks the same of one
//! pose): behind its plane, from a crossing of the plane inside the face
//! until the next crossing, with the foot on the plane within the tolerance
//! of some face of the band. Each of those conditions is linear in the
//! point, so along one turn or slide it is a [`Wave`]; where the plane is
//! crossed and whether the rest ever hold together are exact
//! ([`wave::somewhere`]).
//!
//! What else the sampled measure uses to rule a point out (the reach, the
//! part's enclosure, the depth inside a solid) is left out, and every margin
//! is widened by the rounding of the f32 meshes, so the answer errs only
//! towards "not clear": the sweep then samples.

use super::{Onward, Path, Watch, material};
use crate::sweep::wave::{self, Stretch, Track, Wave};
use glam::{DAffine3, DVec3};
use rapier3d::parry::bounding_volume::Aabb;
use rapier3d::parry::shape::TriMesh;

impl Watch {
    /// Whether no point, going on from `x_to_y` along `path` for `travel`
    /// (radians of a turn, world units of a slide), gets deeper than its
    /// allowance plus `tol` behind `y`'s faces (`mesh`, `sheet`) at any point
    /// of the way, as the sampled measure looking `reach` past each point
    /// would find it. `false` also when the motion is not one turn or slide.
    #[allow(clippy::too_many_arguments)]
    pub fn clear_along(
        &self,
        mesh: &TriMesh,
        sheet: &super::Sheet,
        x_to_y: &DAffine3,
        path: Path,
        tol: f64,
        reach: f64,
        travel: f64,
    ) -> bool {
        let arc = self.arc(x_to_y, path);
        let Some(onward) = self.onward(x_to_y, path, arc.as_ref()) else {
            return false;
        };
        // Rounding of the f32 meshes the sampled measure reads.
        let slack = 1e-6
            * (f64::from(mesh.local_aabb().extents().max_element())
                + x_to_y.translation.abs().max_element());
        let mut look = Look {
            watch: self,
            mesh,
            sheet,
            arc: arc.as_ref(),
            tol,
            slack,
            reach,
            faces: Vec::new(),
            edges: Vec::with_capacity(4),
            scratch: Vec::new(),
            crossings: Vec::new(),
            counting: Vec::new(),
        };
        // A long way is looked at in pieces about as long as the faces are looked
        // for around it: one box round a whole turn holds every face of the ring.
        let piece = 8.0 * (reach + tol);
        for i in self.hardest.order(self.points.len()) {
            if self.embedded[i].get() == Some(&true) {
                continue;
            }
            let p = x_to_y.transform_point3(self.points[i]);
            let whole = match onward {
                Onward::Turn { u, c } => Track::turn(p, u, c),
                Onward::Slide(t) => Track::slide(p, t),
            };
            let pieces = (whole.speed() * travel / piece).ceil().clamp(1.0, 64.0);
            let stretch = Stretch::new(travel / pieces);
            for k in 0..pieces as usize {
                if !look.piece_clear(i, p, &whole, k as f64 * stretch.end, &stretch) {
                    self.hardest.remember(i);
                    return false;
                }
            }
        }
        true
    }
}

/// One certificate's view of a watch against a band, and its reused buffers.
struct Look<'a> {
    watch: &'a Watch,
    mesh: &'a TriMesh,
    sheet: &'a super::Sheet,
    arc: Option<&'a super::Arc>,
    tol: f64,
    slack: f64,
    reach: f64,
    faces: Vec<u32>,
    edges: Vec<Wave>,
    scratch: Vec<f64>,
    crossings: Vec<f64>,
    counting: Vec<(f64, f64)>,
}

impl Look<'_> {
    /// Whether point `i` (at `p` now, going on along `whole`) stays clear on
    /// the piece of its way from `start` for `stretch`.
    fn piece_clear(
        &mut self,
        i: usize,
        p: DVec3,
        whole: &Track,
        start: f64,
        stretch: &Stretch,
    ) -> bool {
        let (w, sheet, tol, slack) = (self.watch, self.sheet, self.tol, self.slack);
        let track = whole.from(start);
        let end = stretch.end;
        // A face counted is within `reach` of the point; a face its foot lies
        // on, within a tolerance more.
        let (lo, hi) = track.bounds(stretch);
        let pad = DVec3::splat(self.reach + tol + slack);
        let query = Aabb::new((lo - pad).as_vec3(), (hi + pad).as_vec3());
        self.faces.clear();
        self.faces.extend(self.mesh.bvh().intersect_aabb(&query));
        let threshold = w.allowance[i] + tol - slack;
        for fi in 0..self.faces.len() {
            let f = self.faces[fi] as usize;
            let [n, a] = sheet.planes[f];
            if n == DVec3::ZERO {
                continue;
            }
            let d0 = n.dot(w.rest[i] - a);
            let Some(side0) = w.rest_side(i, n, a, d0, tol) else {
                continue;
            };
            let m = sheet.material[f];
            if m != material::SHEET && side0 != f64::from(m) {
                continue;
            }
            // How far behind the plane, past the threshold.
            let (behind, h) = (-side0 * n, -side0 * n.dot(a));
            let deep = track.wave(behind, h + threshold);
            if deep.max_on(stretch) <= 0.0 {
                continue;
            }
            // Where face `f` can count: from a crossing of its plane inside it to
            // the next crossing. A resting point's crossing is its rest position
            // wherever it goes, so it counts everywhere or nowhere.
            self.counting.clear();
            let resting = d0.abs() <= tol;
            let now = n.dot(p - a);
            let ends = [w.rest[i], p];
            if resting {
                if !sheet.went_through(f, ends, [d0, now], true, self.arc, tol) {
                    continue;
                }
                self.counting.push((0.0, end));
            } else {
                let plane = track.wave(behind, h);
                // Counting at the start of the piece: behind the plane, and the
                // last crossing before it (on the way since now, or before) inside.
                let mut counts = plane.at(0.0) > 0.0 && {
                    self.crossings.clear();
                    whole
                        .wave(behind, h)
                        .zeros((0.0, start), &mut self.crossings);
                    match self.crossings.iter().copied().reduce(f64::max) {
                        Some(z) => self.inside(f, (n, a), whole.at(z)),
                        None => sheet.went_through(f, ends, [d0, now], false, self.arc, tol),
                    }
                };
                // On the plane at the start (within rounding): crossing there, which
                // the zeros inside the piece leave out.
                if plane.at(0.0).abs() <= slack {
                    counts = counts || self.inside(f, (n, a), track.at(0.0));
                }
                let meets = triangle_box_meets(&sheet.tris[f], (lo, hi), tol + slack);
                if !counts && !meets {
                    // Not counting, and no crossing inside the face to start it.
                    continue;
                }
                self.crossings.clear();
                plane.zeros((0.0, end), &mut self.crossings);
                self.crossings.sort_unstable_by(f64::total_cmp);
                self.crossings.push(end);
                if !meets {
                    // This piece of its way never comes near the face: no crossing
                    // inside it, so it counts until it first leaves the plane's far side.
                    self.counting.push((0.0, self.crossings[0]));
                } else {
                    let mut from = 0.0;
                    for c in 0..self.crossings.len() {
                        let z = self.crossings[c];
                        if counts {
                            self.counting.push((from, z));
                        }
                        counts = self.inside(f, (n, a), track.at(z));
                        from = z;
                    }
                }
            }
            if self.counting.is_empty() {
                continue;
            }
            for gi in 0..self.faces.len() {
                let corners = sheet.tris[self.faces[gi] as usize];
                let edges = &mut self.edges;
                if !foot_region(&corners, (n, a), tol + slack, |m, h| {
                    edges.push(track.wave(m, h))
                }) {
                    continue;
                }
                // Mostly some side of the region is never reached.
                let found = self.edges.iter().all(|e| e.min_on(stretch) <= 0.0)
                    && self
                        .counting
                        .iter()
                        .any(|&span| wave::somewhere(span, deep, &self.edges, &mut self.scratch));
                self.edges.clear();
                if found {
                    return false;
                }
            }
        }
        true
    }

    /// Whether a crossing of face `f`'s plane (unit normal `n` through `a`) at
    /// `x` is one through the face, as [`super::Sheet::went_through`] decides it,
    /// with the rounding its own computation of `x` may differ by.
    fn inside(&self, f: usize, (n, a): (DVec3, DVec3), x: DVec3) -> bool {
        let foot = x - n.dot(x - a) * n;
        let loose = super::ROUNDING * foot.abs().max_element() + self.slack;
        self.sheet.within(f, foot, self.tol - self.slack, loose)
    }
}

/// Half-planes `m·x ≤ h` (in the plane through `a` of unit normal `n`)
/// holding every point of that plane within `pad` of a point of triangle `t`
/// that lies within `pad` of the plane: the part of `t` in that slab, laid
/// flat, its edges pushed out by `pad` (for a part seen edge-on, the strip
/// round it). `false` when no part of `t` is that close to the plane.
fn foot_region(
    t: &[DVec3; 3],
    (n, a): (DVec3, DVec3),
    pad: f64,
    mut half_plane: impl FnMut(DVec3, f64),
) -> bool {
    let off = t.map(|c| n.dot(c - a));
    if off.iter().all(|&o| o > pad) || off.iter().all(|&o| o < -pad) {
        return false;
    }
    let mut part: Vec<DVec3> = t.to_vec();
    for side in [1.0, -1.0] {
        part = clip(&part, |x| side * n.dot(x - a) - pad);
    }
    if part.is_empty() {
        return false;
    }
    let flat: Vec<DVec3> = part.iter().map(|&x| x - n.dot(x - a) * n).collect();
    let k = flat.len();
    let twice_area: f64 = (0..k)
        .map(|i| n.dot(flat[i].cross(flat[(i + 1) % k])))
        .sum();
    let (mut far, mut span) = ((flat[0], flat[0]), 0.0);
    for x in &flat {
        for y in &flat {
            if x.distance_squared(*y) > span {
                (far, span) = ((*x, *y), x.distance_squared(*y));
            }
        }
    }
    if twice_area.abs() > 1e-9 * span {
        for i in 0..k {
            let e = flat[(i + 1) % k] - flat[i];
            if let Some(out) = (e.cross(n) * twice_area.signum()).try_normalize() {
                half_plane(out, out.dot(flat[i]) + pad);
            }
        }
        return true;
    }
    let (start, end) = far;
    let along = (end - start)
        .try_normalize()
        .unwrap_or_else(|| n.any_orthonormal_vector());
    let across = n.cross(along);
    half_plane(across, across.dot(start) + pad);
    half_plane(-across, -across.dot(start) + pad);
    half_plane(along, along.dot(end) + pad);
    half_plane(-along, -along.dot(start) + pad);
    true
}

/// Whether triangle `t`'s box comes within `pad` of the box `(lo, hi)`.
fn triangle_box_meets(t: &[DVec3; 3], (lo, hi): (DVec3, DVec3), pad: f64) -> bool {
    let (tlo, thi) = (t[0].min(t[1]).min(t[2]), t[0].max(t[1]).max(t[2]));
    (tlo - pad).cmple(hi).all() && (thi + pad).cmpge(lo).all()
}

/// The convex polygon `p` cut to where `f ≤ 0` (`f` affine).
fn clip(p: &[DVec3], f: impl Fn(DVec3) -> f64) -> Vec<DVec3> {
    let mut out = Vec::with_capacity(p.len() + 1);
    for i in 0..p.len() {
        let (x, y) = (p[i], p[(i + 1) % p.len()]);
        let (fx, fy) = (f(x), f(y));
        if fx <= 0.0 {
            out.push(x);
        }
        if (fx < 0.0 && fy > 0.0) || (fx > 0.0 && fy < 0.0) {
            out.push(x + (y - x) * (fx / (fx - fy)));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::super::{Path, Sheet, Watch};
    use glam::{DAffine3, DVec3, Vec3};
    use rapier3d::parry::shape::TriMesh;
    use std::f64::consts::{PI, TAU};

    const SIDES: usize = 24;

    /// The open side of an axle along z: a prism on the regular `SIDES`-gon of
    /// circumradius 1, z from −½ to ½.
    fn axle() -> TriMesh {
        let corner = |k: usize, z: f32| {
            let t = TAU * k as f64 / SIDES as f64;
            Vec3::new(t.cos() as f32, t.sin() as f32, z)
        };
        let vertices: Vec<Vec3> = (0..SIDES)
            .flat_map(|k| [corner(k, -0.5), corner(k, 0.5)])
            .collect();
        let indices = (0..SIDES as u32)
            .flat_map(|k| {
                let (a, b) = (2 * k, 2 * ((k + 1) % SIDES as u32));
                [[a, b, b + 1], [a, b + 1, a + 1]]
            })
            .collect();
        TriMesh::new(vertices, indices).unwrap()
    }

    /// Points of a wheel's bore over the axle's corners and over the middles of
    /// its faces, at two heights: `gap` off the axle, faceted like it, or `gap`
    /// off its corners all round (`round`).
    fn bore(gap: f64, round: bool) -> Watch {
        let apothem = (PI / SIDES as f64).cos();
        let points = (0..2 * SIDES)
            .flat_map(|k| {
                let t = PI * k as f64 / SIDES as f64;
                let r = if k % 2 == 0 || round { 1.0 } else { apothem } + gap;
                [-0.2, 0.2].map(|z| DVec3::new(r * t.cos(), r * t.sin(), z))
            })
            .collect();
        let bulk = [DVec3::new(1.5, 0.0, 0.0), DVec3::ZERO];
        Watch::new(points, &DAffine3::IDENTITY, bulk)
    }

    fn turned(q: f64) -> (DAffine3, Path) {
        let path = Path::Arc {
            turn: q,
            axis: DVec3::Z,
        };
        (DAffine3::from_rotation_z(q), path)
    }

    /// The first of `n` samples of a whole turn from `from` at which some point
    /// is more than `tol` deeper than at rest.
    fn first_sampled(w: &Watch, faces: (&TriMesh, &Sheet), from: f64, tol: f64) -> Option<f64> {
        (1..=2000)
            .map(|k| from + TAU * k as f64 / 2000.0)
            .find(|&q| {
                let (m, path) = turned(q);
                w.deepest(faces.0, faces.1, &m, path, tol, 5.0 * tol)
                    .is_some_and(|d| d.excess > tol)
            })
    }

    #[test]
    fn a_round_bore_on_a_faceted_axle_is_clear_for_a_whole_turn_where_no_sample_finds_it_deep() {
        // A round bore a tolerance off the axle's corners: every point of it goes
        // behind the plane of each face once past the face's end, and never
        // through a face.
        let (mesh, tol) = (axle(), 0.004);
        let sheet = Sheet::new(&mesh);
        let w = bore(tol, true);
        let from = 0.01;
        assert_eq!(first_sampled(&w, (&mesh, &sheet), from, tol), None);
        let (m, path) = turned(from);
        assert!(w.clear_along(&mesh, &sheet, &m, path, tol, 5.0 * tol, TAU));
        // The speed bound sees the faces' planes, not the faces: a bore point
        // goes behind the plane of each face once past its corner.
        let local = w.certified(&mesh, &sheet, &m, path, tol, 5.0 * tol, [10.0, 0.0]);
        assert!(local < 0.5, "{local}");
    }

    #[test]
    fn a_bore_that_grinds_its_axle_is_not_clear_past_the_first_sample_that_finds_it() {
        // A bore faceted like the axle, half a tolerance off it: its face middles
        // pass 1 − cos(π/24) − ½ tol ≈ 8 tol behind the axle's corners.
        let (mesh, tol) = (axle(), 0.001);
        let sheet = Sheet::new(&mesh);
        let w = bore(0.5 * tol, false);
        let from = 0.01;
        let deep = first_sampled(&w, (&mesh, &sheet), from, tol).expect("grinds");
        let (m, path) = turned(from);
        let clear = |travel: f64| w.clear_along(&mesh, &sheet, &m, path, tol, 5.0 * tol, travel);
        assert!(!clear(deep - from + 1e-6));
        assert!(!clear(TAU));
        // Clear up to where it first could be deep, which no sample finds before.
        let shortest = (1..=400)
            .map(|k| (deep - from) * k as f64 / 400.0)
            .find(|&t| !clear(t))
            .expect("not clear by the first deep sample");
        assert!(from + shortest <= deep + 1e-9);
        // And most of the way there: the faces it grinds are the ones it reaches.
        assert!(from + shortest >= 0.9 * deep, "{shortest} {deep}");
    }
}
