//! Pairs that already touch or overlap at the reference pose.
//!
//! Real assets are not clean: doors touch at rest, drawers ride on rails, hinge
//! pins sit inside frames. Such a pair is not ignored; its rest overlap is
//! measured as the smallest erosion of the first link that separates the two
//! surfaces, and during the sweep the pair only counts as colliding when the
//! surfaces of that copy, eroded a further tolerance, intersect: the overlap has
//! grown beyond the rest overlap by more than the tolerance.

use super::world::{PROBE, Variant, World};
use serde::Serialize;

#[derive(Clone, Debug, Serialize)]
pub struct RestContact {
    pub links: [String; 2],
    /// Rest overlap depth in asset units: 0 for surfaces that only touch; `None`
    /// when no erosion up to [`MAX_EROSION`] of the part separates them.
    pub overlap: Option<f64>,
    /// `touching` (overlap within tolerance), `overlapping`, `contained` (one
    /// closed part wholly inside the other), or `inseparable`.
    pub kind: &'static str,
    /// The whole of one link lies inside the other's closed mesh.
    pub contained: bool,
    #[serde(skip)]
    pub index: (usize, usize),
    /// Erosion (world units) of `index.0` used for this pair during sweeps.
    #[serde(skip)]
    pub erosion: Option<f32>,
}

/// Largest erosion tried, as a fraction of the eroded part's own size.
pub const MAX_EROSION: f64 = 0.1;

/// Measures the rest overlap of `a` against `b` (both already posed at the
/// reference) and installs the eroded copy used for the sweep.
pub fn measure(
    world: &mut World,
    a: usize,
    b: usize,
    tolerance_world: f32,
    contained: bool,
) -> RestContact {
    let names = [
        world.kin.link_names[a].clone(),
        world.kin.link_names[b].clone(),
    ];
    let size = part_size(world, a);
    let max = (MAX_EROSION * size) as f32;
    let separated_at = |w: &mut World, depth: f32| -> bool {
        w.add_eroded_probe(a, depth) && !w.surfaces_intersect(a, Variant::ErodedFor(PROBE), b)
    };
    // Outward normals shrink the part for a positive depth; open shells with
    // inward normals need the other sign.
    let sign = if separated_at(world, max) {
        Some(1.0)
    } else if separated_at(world, -max) {
        Some(-1.0)
    } else {
        None
    };
    let (overlap, erosion) = match sign {
        None => (None, None),
        Some(s) => {
            let (mut lo, mut hi) = (0.0f32, max);
            if separated_at(world, 0.0) {
                hi = 0.0;
            }
            while hi - lo > tolerance_world * 0.05 && hi > 0.0 {
                let mid = 0.5 * (lo + hi);
                if separated_at(world, s * mid) {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            (
                Some(hi as f64 / world.scale),
                Some(s * (hi + tolerance_world)),
            )
        }
    };
    world.drop_probe();
    let kind = match overlap {
        _ if contained => "contained",
        None => "inseparable",
        Some(d) if d * world.scale <= tolerance_world as f64 => "touching",
        Some(_) => "overlapping",
    };
    if let Some(e) = erosion {
        world.add_eroded(a, b, e);
    }
    RestContact {
        links: names,
        overlap,
        kind,
        contained,
        index: (a, b),
        erosion,
    }
}

fn part_size(world: &World, link: usize) -> f64 {
    let Some(s) = &world.shapes[link] else {
        return 0.0;
    };
    let lo = s
        .vertices
        .iter()
        .fold(glam::Vec3::splat(f32::INFINITY), |a, v| a.min(*v));
    let hi = s
        .vertices
        .iter()
        .fold(glam::Vec3::splat(f32::NEG_INFINITY), |a, v| a.max(*v));
    (hi - lo).length() as f64
}

/// Fraction (by area) of `a`'s surface lying within `tol` (world units) of `b`'s
/// surface at the current poses, estimated on up to `samples` triangle centroids.
pub fn coverage(world: &World, a: usize, b: usize, tol: f32, samples: usize) -> f64 {
    let (Some(sa), Some(sb)) = (&world.shapes[a], &world.shapes[b]) else {
        return 0.0;
    };
    let (Some(pa), Some(pb)) = (world.pose(a), world.pose(b)) else {
        return 0.0;
    };
    let stride = sa.triangles.len().div_ceil(samples.max(1)).max(1);
    let (mut near, mut total) = (0.0f64, 0.0f64);
    for t in sa.triangles.iter().step_by(stride) {
        let [x, y, z] = t.map(|i| sa.vertices[i as usize]);
        let area = 0.5 * (y - x).cross(z - x).length() as f64;
        let centroid = pa * ((x + y + z) / 3.0);
        let proj = sb.shape.project_point(&pb, centroid, false);
        total += area;
        if (proj.point - centroid).length() <= tol {
            near += area;
        }
    }
    if total > 0.0 { near / total } else { 0.0 }
}
