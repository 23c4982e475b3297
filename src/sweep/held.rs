//! Whether a vertex of a rest pair measured by vertex depth ([`super::rest`])
//! stays within its depth limit all along one turn or slide, decided in
//! closed form, so that such a pair (a hip turning on its trunk, a pin in its
//! knuckles, a drawer along its rails) need not be measured at every sample.
//!
//! The probe counts a vertex that is deeper than its limit (its depth at
//! rest plus the tolerance) and has left its own part's rest volume by more
//! than the tolerance ([`super::JointContext`]'s `depth_grew`). A vertex's
//! depth is its distance to the other mesh's surface while inside it, 0
//! outside. Along the stretch, a vertex cannot count when
//!
//! * **it moves less than its room**: depth changes no faster than the point
//!   moves, so a vertex `room` short of its limit is within it while its way
//!   is shorter;
//! * **it stays out**: outside the other mesh, it comes within rounding of no
//!   face of it, so it cannot get in;
//! * **it stays near one face**, of the other mesh within its limit, or of its
//!   own part's rest surface within the tolerance (a vertex of a faceted pin
//!   turning in its bore goes deeper as it turns, yet stays on the pin's rest
//!   surface). Its distance to a face is at most its distance to the face's
//!   plane plus how far its foot gets past the face's edges, scaled through
//!   the face's sharpest corner. Both are linear in the point, so along the
//!   turn or slide they are [`Wave`]s with exact extremes: a vertex turning
//!   flush along a face (a hip's side on its trunk) keeps its distance to it
//!   however fast it goes, until its foot leaves the face.
//!
//! Each way errs only towards "cannot tell": the sweep then samples.

use super::wave::{Stretch, Track};
use glam::DVec3;
use rapier3d::parry::bounding_volume::Aabb;
use rapier3d::parry::shape::TriMesh;

/// Whether a point going on along `track` for `stretch` moves less than
/// `room` (how far it was measured from its depth limit, less how far it has
/// moved since), by more than `rounding`: depth changes no faster than that.
pub fn moves_within(track: &Track, stretch: &Stretch, room: f64, rounding: f64) -> bool {
    track.speed() * stretch.end + rounding < room
}

/// Whether some face of `mesh` (in its frame) keeps a point going on along
/// `track` for `stretch` within `limit` of it all the way ([`keeps_over`]): its
/// depth in `mesh`, and how far outside `mesh` it is, are then at most `limit`.
/// `rounding` widens every margin by the f32 rounding of the mesh.
pub fn held_by_a_face(
    mesh: &TriMesh,
    track: &Track,
    stretch: &Stretch,
    limit: f64,
    rounding: f64,
) -> bool {
    any_face_near(mesh, (track, stretch), limit + rounding, |t| {
        keeps_over(t, track, stretch, limit - rounding, rounding)
    })
}

/// Whether `f` holds for some face of `mesh` whose box comes within `pad` of
/// the point's way.
fn any_face_near(
    mesh: &TriMesh,
    (track, stretch): (&Track, &Stretch),
    pad: f64,
    mut f: impl FnMut(&[DVec3; 3]) -> bool,
) -> bool {
    let (lo, hi) = track.bounds(stretch);
    let pad = DVec3::splat(pad);
    let query = Aabb::new((lo - pad).as_vec3(), (hi + pad).as_vec3());
    mesh.bvh()
        .intersect_aabb(&query)
        .any(|i| f(&mesh.triangle(i).vertices().map(|c| c.as_dvec3())))
}

/// Whether a point outside `mesh` (a closed mesh, in its frame), going on along
/// `track` for `stretch`, never comes within `rounding` of any of its faces: it
/// cannot get in without crossing one, so it stays outside, 0 deep. A point
/// passing a part's side, or turning past a face it crosses the plane of only
/// beyond the face's edges, is outside all the way however close it passes.
pub fn stays_out(mesh: &TriMesh, track: &Track, stretch: &Stretch, rounding: f64) -> bool {
    let mut scratch = Vec::new();
    !any_face_near(mesh, (track, stretch), 2.0 * rounding, |t| {
        touches(t, track, stretch, rounding, &mut scratch)
    })
}

/// Whether the point comes within `rounding` of face `t` somewhere on the
/// stretch: within that of its plane, with its foot within that of the face.
fn touches(
    t: &[DVec3; 3],
    track: &Track,
    stretch: &Stretch,
    rounding: f64,
    scratch: &mut Vec<f64>,
) -> bool {
    let Some(n) = (t[1] - t[0]).cross(t[2] - t[0]).try_normalize() else {
        // A face with no plane: only its box can tell.
        return true;
    };
    let plane = track.wave(n, n.dot(t[0]));
    if plane.min_on(stretch) > rounding || plane.max_on(stretch) < -rounding {
        return false;
    }
    let mut inside = vec![track.wave(n, n.dot(t[0]) + rounding)];
    for (out, h) in edges_out(t, n) {
        let edge = track.wave(out, h + rounding);
        if edge.min_on(stretch) > 0.0 {
            return false;
        }
        inside.push(edge);
    }
    super::wave::somewhere(
        (0.0, stretch.end),
        track.wave(n, n.dot(t[0]) - rounding),
        &inside,
        scratch,
    )
}

/// Per edge of `t` (unit normal `n`) its outward normal in the plane and that
/// dotted with the edge's start: the face is where every `out·x ≤ h`.
fn edges_out(t: &[DVec3; 3], n: DVec3) -> impl Iterator<Item = (DVec3, f64)> + '_ {
    (0..3).filter_map(move |k| {
        let (c, d, e) = (t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
        let mut out = (d - c).cross(n).try_normalize()?;
        if out.dot(e - c) > 0.0 {
            out = -out;
        }
        Some((out, out.dot(c)))
    })
}

/// Whether the point stays within `limit` of face `t` all along the stretch:
/// its distance to the face's plane, plus how far its foot gets past the face's
/// edges (a vertex of the mesh itself sits on them), scaled through the face's
/// sharpest corner (past two edges at once the foot is at most
/// `max(e) / sin(α/2)` from that corner). `rounding` widens the margin.
fn keeps_over(t: &[DVec3; 3], track: &Track, stretch: &Stretch, limit: f64, rounding: f64) -> bool {
    let Some(n) = (t[1] - t[0]).cross(t[2] - t[0]).try_normalize() else {
        return false;
    };
    let plane = track.wave(n, n.dot(t[0]));
    let off = plane.max_on(stretch).max(-plane.min_on(stretch));
    if off >= limit {
        return false;
    }
    let edges: Vec<(DVec3, f64)> = edges_out(t, n).collect();
    if edges.len() < 3 {
        return false;
    }
    let past = edges
        .iter()
        .map(|&(out, h)| track.wave(out, h).max_on(stretch))
        .fold(f64::NEG_INFINITY, f64::max);
    // Inside the face all along: its distance to the face is to the plane.
    if past < -rounding {
        return true;
    }
    let sharpest = (0..3)
        .map(|k| {
            let (u, v) = (t[(k + 1) % 3] - t[k], t[(k + 2) % 3] - t[k]);
            u.angle_between(v)
        })
        .fold(f64::INFINITY, f64::min);
    let half = (0.5 * sharpest).sin();
    half > 0.0 && off + (past.max(0.0) + rounding) / half < limit
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 2 × 2 square in the plane z = 0 (two triangles), about the origin.
    fn square() -> TriMesh {
        let v = [
            [-1.0, -1.0, 0.0],
            [1.0, -1.0, 0.0],
            [1.0, 1.0, 0.0],
            [-1.0, 1.0, 0.0],
        ]
        .map(glam::Vec3::from_array);
        TriMesh::new(v.to_vec(), vec![[0, 1, 2], [0, 2, 3]]).unwrap()
    }

    /// A point 0.01 below the square turning about the z axis stays 0.01 from
    /// it for as long as its foot stays on one triangle, whatever its speed; one
    /// turning about the x axis leaves the plane at once. Where its foot would
    /// cross the diagonal shared by the two triangles, neither triangle holds it
    /// alone (the sweep then takes a sample and starts again from there).
    #[test]
    fn a_point_turning_flush_under_a_face_is_held_until_its_foot_reaches_an_edge() {
        let mesh = square();
        let x = DVec3::new(0.5, 0.1, -0.01);
        let flush = Track::turn(x, DVec3::Z, DVec3::ZERO);
        // Foot at angle 0.197 rad; the diagonal y = x is at π/4.
        let to_diagonal = std::f64::consts::FRAC_PI_4 - (0.1f64).atan2(0.5);
        let held = |track: &Track, end: f64, limit: f64, room: Option<f64>| {
            let stretch = Stretch::new(end);
            room.is_some_and(|r| moves_within(track, &stretch, r, 1e-9))
                || held_by_a_face(&mesh, track, &stretch, limit, 1e-9)
        };
        assert!(held(&flush, to_diagonal - 1e-3, 0.0101, None));
        // A point whose foot runs along the square's outer edge (a mesh's own
        // vertex sits on its faces' edges): held, its foot never past the edge.
        let along = Track::slide(DVec3::new(0.5, -1.0, -0.01), DVec3::X);
        assert!(held(&along, 0.2, 0.0101, None));
        // Past that edge by 0.001: 0.01 + 0.001 / sin(22.5°) = 0.0126 from the face.
        let beyond = Track::slide(DVec3::new(0.5, -1.001, -0.01), DVec3::X);
        assert!(held(&beyond, 0.2, 0.0127, None));
        assert!(!held(&beyond, 0.2, 0.0125, None));
        assert!(!held(&flush, to_diagonal + 1e-3, 0.0101, None));
        // Deeper than its limit all along: not held.
        assert!(!held(&flush, 0.1, 0.0099, None));
        // Turned about -x, it moves away from the plane by about 0.1·sin: held
        // only while that stays within the limit's margin (0.0001 / 0.1 ≈ 1 mrad).
        // The other way round it comes nearer the plane first, and is held.
        let across = Track::turn(x, -DVec3::X, DVec3::ZERO);
        assert!(held(
            &Track::turn(x, DVec3::X, DVec3::ZERO),
            0.01,
            0.0101,
            None
        ));
        assert!(!held(&across, 0.01, 0.0101, None));
        assert!(held(&across, 0.0005, 0.0101, None));
        // Room to move: held as long as its way is shorter than the room.
        let far = Track::turn(DVec3::new(0.5, 0.1, -3.0), DVec3::X, DVec3::ZERO);
        let way = 0.1f64.hypot(3.0) * 0.1;
        assert!(held(&far, 0.1, 0.01, Some(way * 1.01 + 1.0)));
        assert!(!held(&far, 0.1, 0.01, Some(way * 0.5)));
    }

    /// A point turning about the axis of a 2 × 2 × 2 box: 3 from the axis it
    /// clears the box's corners (1.41 out) all the way round; 1.2 out it clears
    /// the faces (1 out) but not the corners, which it meets within 1/8 turn.
    #[test]
    fn a_point_outside_a_box_stays_out_while_it_clears_every_face() {
        let m = crate::mesh::primitive::cuboid(glam::Vec3::splat(2.0));
        let cube = TriMesh::new(m.vertices, m.triangles).unwrap();
        let out = |r: f64, end: f64| {
            let track = Track::turn(DVec3::new(0.0, r, 0.0), DVec3::Z, DVec3::ZERO);
            stays_out(&cube, &track, &Stretch::new(end), 1e-9)
        };
        assert!(out(3.0, std::f64::consts::TAU));
        assert!(out(1.2, 0.1));
        assert!(!out(1.2, std::f64::consts::FRAC_PI_4));
        // Level with a face's plane past the edge: never on the face itself.
        let beside = Track::slide(DVec3::new(1.5, 1.0, 0.0), DVec3::Z);
        assert!(stays_out(&cube, &beside, &Stretch::new(5.0), 1e-9));
        let onto = Track::slide(DVec3::new(1.5, 0.5, 0.0), -DVec3::X);
        assert!(!stays_out(&cube, &onto, &Stretch::new(1.0), 1e-9));
    }
}
