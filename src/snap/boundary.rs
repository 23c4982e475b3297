//! The hinge line of a limited rotation: where the moving part meets the structure
//! it is attached to, near the declared pivot (Sketch2Arti: "the boundary between
//! the movable part and the non-moving structure around the pivot point").
//!
//! A panel that touches its parent can only turn away from it about a line on the
//! rim of the contact, at a corner of the part: about any line inside the contact
//! some of the panel would sweep into the parent. Such a rim is a feature edge of
//! the moving part's mesh (a crease of 30° or more, or an open-shell border). So the
//! boundary is taken from feature edges, not from a band of surface samples, whose
//! centre line would sit half a band width inside the panel:
//!
//! 1. feature edges of the moving part within 15° of the declared axis are cut into
//!    pieces of at most 1 % of the part size;
//! 2. a piece is on the boundary when it lies within the band (1 % of the part size)
//!    of the parent's surface and within 20 % of the part size of the declared axis
//!    line (near the declared pivot);
//! 3. each edge proposes its line (RANSAC with every hypothesis tried); a line
//!    collects the pieces within 0.2 % of the part size of it and within 5° of its
//!    direction, each weighted by its length times its closeness to the parent
//!    (1 touching, 0 at the band's edge);
//! 4. of the lines scoring at least half the best, the one nearest the declared
//!    pivot is the hinge (a door inside its frame touches it along both corners of
//!    its hinge side; a snap corrects a small error, so the declared pivot picks
//!    the corner), refitted to its pieces by total least squares.
//!
//! No piece, or a hinge line shorter than 10 % of the part size: `none` (a floating
//! part, no parent geometry near the pivot). Another line, not collinear with it,
//! scoring 90 % of it or more and about as near the pivot (within half a band):
//! `ambiguous`. Either way the joint is left alone.

use super::eigen::symmetric_eigen;
use super::part::Surface;
use crate::mesh::{TriMesh, weld_vertices};
use glam::{DMat3, DVec3};
use std::collections::HashMap;

pub const CREASE_DEG: f64 = 30.0;
pub const DIRECTION_WINDOW_DEG: f64 = 15.0;
pub const BAND: f64 = 0.01;
pub const NEAR_PIVOT: f64 = 0.2;
pub const INLIER_WIDTH: f64 = 2e-3;
pub const INLIER_ANGLE_DEG: f64 = 5.0;
pub const MIN_LENGTH: f64 = 0.1;
pub const AMBIGUOUS_RATIO: f64 = 0.9;
pub const GOOD_RATIO: f64 = 0.5;

#[derive(Clone, Copy, Debug)]
pub enum Hinge {
    Found {
        point: DVec3,
        axis: DVec3,
        length: f64,
    },
    None,
    Ambiguous,
}

#[derive(Clone, Copy, Debug)]
struct Piece {
    mid: DVec3,
    dir: DVec3,
    length: f64,
    weight: f64,
    edge: usize,
}

/// The hinge line near the declared line (`pivot`, `axis`), asset frame.
pub fn hinge_line(
    moving: &TriMesh,
    parent: &Surface,
    size: f64,
    pivot: DVec3,
    axis: DVec3,
) -> Hinge {
    if size <= 0.0 {
        return Hinge::None;
    }
    let band = BAND * size;
    let pieces = boundary_pieces(moving, parent, size, pivot, axis, band);
    if pieces.is_empty() {
        return Hinge::None;
    }
    let width = INLIER_WIDTH * size;
    let cos_in = INLIER_ANGLE_DEG.to_radians().cos();
    let inliers = |p: DVec3, u: DVec3| -> (f64, Vec<usize>) {
        let mut score = 0.0;
        let mut ids = Vec::new();
        for (i, q) in pieces.iter().enumerate() {
            let d = q.mid - p;
            let off = (d - u * d.dot(u)).length();
            if off <= width && q.dir.dot(u).abs() >= cos_in {
                score += q.length * q.weight;
                ids.push(i);
            }
        }
        (score, ids)
    };
    // One hypothesis per edge: its first piece's line.
    let mut seen = std::collections::HashSet::new();
    let mut scored: Vec<(f64, DVec3, DVec3, Vec<usize>)> = Vec::new();
    for q in &pieces {
        if seen.insert(q.edge) {
            let (s, ids) = inliers(q.mid, q.dir);
            scored.push((s, q.mid, q.dir, ids));
        }
    }
    scored.sort_by(|a, b| b.0.total_cmp(&a.0));
    let best = scored[0].0;
    if best <= 0.0 {
        return Hinge::None;
    }
    // A snap corrects a small error: of the lines that fit well, the one nearest the
    // declared pivot (a door in its frame touches it along both corners of its hinge
    // side; the declared pivot says which one is the hinge).
    let off = |p: DVec3, u: DVec3| {
        let d = pivot - p;
        (d - u * d.dot(u)).length()
    };
    let good: Vec<&(f64, DVec3, DVec3, Vec<usize>)> =
        scored.iter().filter(|c| c.0 >= GOOD_RATIO * best).collect();
    let chosen = good
        .iter()
        .min_by(|a, b| off(a.1, a.2).total_cmp(&off(b.1, b.2)))
        .copied()
        .unwrap_or(&scored[0]);
    let (score, bp, bu, ids) = (chosen.0, chosen.1, chosen.2, &chosen.3);
    let length: f64 = ids.iter().map(|&i| pieces[i].length).sum();
    if length < MIN_LENGTH * size {
        return Hinge::None;
    }
    // Another line as good and about as near the pivot: no single answer.
    let rival = good.iter().find(|(s, p, u, _)| {
        let d = *p - bp;
        let apart = (d - bu * d.dot(bu)).length() > width || u.dot(bu).abs() < cos_in;
        apart && *s >= AMBIGUOUS_RATIO * score && off(*p, *u) <= off(bp, bu) + 0.5 * band
    });
    if rival.is_some() {
        return Hinge::Ambiguous;
    }
    let (point, mut dir) = fit_line(ids.iter().map(|&i| &pieces[i]));
    if dir.dot(axis) < 0.0 {
        dir = -dir;
    }
    Hinge::Found {
        point,
        axis: dir,
        length,
    }
}

fn boundary_pieces(
    moving: &TriMesh,
    parent: &Surface,
    size: f64,
    pivot: DVec3,
    axis: DVec3,
    band: f64,
) -> Vec<Piece> {
    let welded = weld_vertices(moving);
    let cos_window = DIRECTION_WINDOW_DEG.to_radians().cos();
    let cos_crease = CREASE_DEG.to_radians().cos();
    let mut normals: HashMap<(u32, u32), Vec<DVec3>> = HashMap::new();
    for t in &welded.triangles {
        let [a, b, c] = t.map(|i| welded.vertices[i as usize].as_dvec3());
        let Some(n) = (b - a).cross(c - a).try_normalize() else {
            continue;
        };
        for (i, j) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            normals.entry((i.min(j), i.max(j))).or_default().push(n);
        }
    }
    let mut edges: Vec<(u32, u32)> = normals
        .iter()
        .filter(|(_, ns)| ns.len() != 2 || ns[0].dot(ns[1]) <= cos_crease)
        .map(|(&e, _)| e)
        .collect();
    edges.sort_unstable();
    let step = 0.01 * size;
    let mut out = Vec::new();
    for (ei, (i, j)) in edges.into_iter().enumerate() {
        let (a, b) = (
            welded.vertices[i as usize].as_dvec3(),
            welded.vertices[j as usize].as_dvec3(),
        );
        let Some(dir) = (b - a).try_normalize() else {
            continue;
        };
        if dir.dot(axis).abs() < cos_window {
            continue;
        }
        let len = (b - a).length();
        let n = ((len / step).ceil() as usize).clamp(1, 256);
        for k in 0..n {
            let mid = a + (b - a) * ((k as f64 + 0.5) / n as f64);
            let d = mid - pivot;
            if (d - axis * d.dot(axis)).length() > NEAR_PIVOT * size {
                continue;
            }
            let gap = parent.distance(mid);
            if gap <= band {
                out.push(Piece {
                    mid,
                    dir,
                    length: len / n as f64,
                    weight: 1.0 - gap / band,
                    edge: ei,
                });
            }
        }
    }
    out
}

/// Total least squares over segments (each a uniform rod), weighted by length.
fn fit_line<'a>(pieces: impl Iterator<Item = &'a Piece>) -> (DVec3, DVec3) {
    let pieces: Vec<&Piece> = pieces.collect();
    let total: f64 = pieces.iter().map(|p| p.length).sum();
    let mean = pieces.iter().map(|p| p.mid * p.length).sum::<DVec3>() / total;
    let mut scatter = DMat3::ZERO;
    for p in &pieces {
        let d = p.mid - mean;
        let rod = p.length * p.length / 12.0;
        scatter += (outer(d) + outer(p.dir) * rod) * p.length;
    }
    let (_, vectors) = symmetric_eigen(scatter);
    (mean, vectors[0])
}

fn outer(v: DVec3) -> DMat3 {
    DMat3::from_cols(v * v.x, v * v.y, v * v.z)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::primitive::cuboid;

    fn boxed(min: DVec3, max: DVec3) -> TriMesh {
        let t = glam::DAffine3::from_translation((min + max) * 0.5);
        cuboid(((max - min).as_vec3()).abs()).transformed(&crate::model::asset::to_f32(&t))
    }

    #[test]
    fn finds_the_door_edge_that_touches_the_body_and_nothing_for_a_floating_door() {
        let body = boxed(DVec3::ZERO, DVec3::new(0.6, 0.5, 0.8));
        let door = boxed(DVec3::new(0.0, -0.02, 0.0), DVec3::new(0.6, 0.0, 0.8));
        let size = (DVec3::new(0.6, 0.02, 0.8)).length();
        let tilted = (DVec3::Z + DVec3::X * 0.1).normalize();
        let found = hinge_line(
            &door,
            &Surface::new(&body),
            size,
            DVec3::new(0.01, -0.01, 0.4),
            tilted,
        );
        let Hinge::Found { point, axis, .. } = found else {
            panic!("{found:?}")
        };
        assert!(axis.dot(DVec3::Z) > 1.0 - 1e-9, "{axis}");
        assert!(point.x.abs() < 1e-6 && point.y.abs() < 1e-6, "{point}");
        let far = boxed(DVec3::new(0.0, 0.5, 0.0), DVec3::new(0.6, 0.6, 0.8));
        assert!(matches!(
            hinge_line(&door, &Surface::new(&far), size, DVec3::ZERO, DVec3::Z),
            Hinge::None
        ));
    }
}
