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

/// How two links meet at the reference pose.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum RestKind {
    /// The overlap is within the tolerance (a door on its frame).
    Touching,
    /// They interpenetrate by more than the tolerance, and an erosion separates them.
    Overlapping,
    /// One closed part lies wholly inside the other.
    Contained,
    /// No erosion up to [`MAX_EROSION`] separates them.
    Inseparable,
}

#[derive(Clone, Debug, Serialize)]
pub struct RestContact {
    pub links: [String; 2],
    /// Rest overlap depth in asset units: 0 for surfaces that only touch; `None`
    /// when no erosion up to [`MAX_EROSION`] of the part separates them.
    pub overlap: Option<f64>,
    pub kind: RestKind,
    /// The whole of one link lies inside the other's closed mesh.
    pub contained: bool,
    #[serde(skip)]
    pub index: (usize, usize),
    /// Erosion (world units) of `index.0` used for this pair during sweeps.
    #[serde(skip)]
    pub erosion: Option<f32>,
    /// For pairs no erosion separates: how deep their vertices lie inside each
    /// other's closed meshes at rest (world units); the sweep reports a collision
    /// when that depth grows by more than the tolerance. `None` for open shells,
    /// whose pair then cannot be tracked (`tracked: false`).
    #[serde(skip)]
    pub rest_depths: Option<Vec<f32>>,
    /// Whether the sweep can tell when this overlap grows. When it cannot, only
    /// the other link's triangles away from the rest contact are tested.
    pub tracked: bool,
    /// How the sweep measures it: `erosion`, `vertex-depth` (closed meshes),
    /// `sheet-depth` (open shells, [`super::depth`]) or `none`.
    pub measure: &'static str,
    /// For `sheet-depth`: index into the world's sheet pairs.
    #[serde(skip)]
    pub sheet: Option<usize>,
}

/// Vertices per link used for depth tracking of inseparable pairs.
pub const DEPTH_SAMPLES: usize = 512;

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
        w.add_eroded_probe(a, depth)
            && !w.intersects(a, Variant::ErodedFor(PROBE), b, Variant::Plain)
    };
    // Outward normals shrink the part for a positive depth; open shells with
    // inward normals need the other sign.
    // Grow the erosion geometrically from a fraction of the tolerance: a large
    // first step would turn a thin panel inside out instead of shrinking it.
    let bracket = |w: &mut World, s: f32| -> Option<(f32, f32)> {
        if separated_at(w, 0.0) {
            return Some((0.0, 0.0));
        }
        let mut prev = 0.0f32;
        let mut d = (tolerance_world * 0.25).max(f32::MIN_POSITIVE);
        while d <= max {
            if separated_at(w, s * d) {
                return Some((prev, d));
            }
            prev = d;
            d *= 2.0;
        }
        None
    };
    let found = bracket(world, 1.0)
        .map(|b| (1.0, b))
        .or_else(|| bracket(world, -1.0).map(|b| (-1.0, b)));
    let (overlap, erosion) = match found {
        None => (None, None),
        Some((s, (lo, hi))) => {
            let (mut lo, mut hi) = (lo, hi);
            while hi - lo > tolerance_world * 0.05 && hi > 0.0 {
                let mid = 0.5 * (lo + hi);
                if separated_at(world, s * mid) {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            // The tolerant copy must still clear the other link: an open shell
            // whose normals point inwards grows under a positive erosion.
            let e = [s, -s]
                .into_iter()
                .map(|s| s * (hi + tolerance_world))
                .find(|&e| separated_at(world, e));
            match e {
                Some(e) => (Some(hi as f64 / world.scale), Some(e)),
                None => (None, None),
            }
        }
    };
    world.drop_probe();
    let kind = match overlap {
        _ if contained => RestKind::Contained,
        None => RestKind::Inseparable,
        Some(d) if d * world.scale <= tolerance_world as f64 => RestKind::Touching,
        Some(_) => RestKind::Overlapping,
    };
    let rest_depths = if erosion.is_none() {
        world.vertex_depths(a, b, DEPTH_SAMPLES)
    } else {
        None
    };
    let deepest = rest_depths
        .as_ref()
        .map(|d| d.iter().copied().fold(0.0f32, f32::max));
    if let Some(e) = erosion {
        world.add_eroded(a, b, e);
    }
    if erosion.is_some() || rest_depths.is_some() {
        // Only b's triangles near a keep the tolerant test; the rest of b is tested
        // exactly, so a new contact elsewhere (a door reaching a wall of the body it
        // rests in) is found where the surfaces meet.
        let overlap_w = overlap
            .map(|o| (o * world.scale) as f32)
            .or(deepest)
            .unwrap_or(0.0);
        world.add_split(b, a, tolerance_world + overlap_w);
    }
    // Open shells that no erosion separates: measured by how far points of
    // each cross the other's sheets (the band is twice the tolerance wide, so
    // float noise at distance ≈ tol does not decide which faces are in it).
    let sheet = if erosion.is_none() && rest_depths.is_none() {
        let t = tolerance_world as f64;
        world.add_sheet_pair(a, b, 2.0 * tolerance_world, t, 2.0 * t)
    } else {
        None
    };
    let measure = match (erosion, &rest_depths, sheet) {
        (Some(_), _, _) => "erosion",
        (None, Some(_), _) => "vertex-depth",
        (None, None, Some(_)) => "sheet-depth",
        _ => "none",
    };
    let tracked = erosion.is_some() || rest_depths.is_some() || sheet.is_some();
    RestContact {
        links: names,
        overlap: overlap.or(deepest.map(|d| d as f64 / world.scale)),
        kind,
        contained,
        index: (a, b),
        erosion,
        rest_depths,
        tracked,
        measure,
        sheet,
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
