//! Convex colliders for the dynamics: dynamic contact in rapier (as in every
//! simulator) needs convex parts, so each collision element becomes either its convex
//! hull or, when the hull would add matter where there is none, a convex decomposition
//! (parry's VHACD).
//!
//! Why not always one hull: the hull of a concave part fills its hollows (a box's
//! inside, a stapler's jaw), so links that rest in or beside each other overlap at
//! rest and the solver throws them apart. Why not always VHACD: it voxelises the
//! element, which costs milliseconds to seconds, and a convex part gains nothing.
//!
//! The test is how far the hull's surface strays from the element's surface (sampled
//! over the hull's faces): within [`DecomposeOptions::tolerance`] of the element's size
//! the hull is kept. The fit of what is kept is measured both ways, from samples:
//! `excess`, the farthest collider-surface sample from the element's matter (the
//! simulator sees matter there), and `missed`, the farthest element vertex outside
//! every collider (detail the simulator does not see).

use glam::Vec3;
use rapier3d::parry::query::PointQuery;
use rapier3d::parry::shape::{SharedShape, TriMesh as ParryMesh, TriMeshFlags};
use rapier3d::parry::transformation::try_convex_hull;
use rapier3d::parry::transformation::vhacd::{VHACD, VHACDParameters};
use rapier3d::parry::transformation::voxelization::FillMode;
use std::time::Instant;

#[derive(Clone, Debug)]
pub struct DecomposeOptions {
    /// Decompose non-convex elements; `false` keeps one hull per element (faster, and
    /// what a simulator given the hull sees).
    pub enabled: bool,
    /// Keep the hull when its surface strays at most this fraction of the element's
    /// bounding-box diagonal from the element's surface…
    pub tolerance: f64,
    /// … or at most this fraction of the whole asset's diagonal: a handle's hull that
    /// fills its 2 mm grip cannot make a 1 m cabinet explode, and VHACD on each of a
    /// laptop's keys cost 19 s (measured, resolution 64).
    pub asset_tolerance: f64,
    /// VHACD voxel grid resolution along the longest side. 32 left the shared stapler's
    /// base 1.7 cm into its arm (it explodes); 64 fits it.
    pub resolution: u32,
    /// At most this many convex parts per element.
    pub max_parts: u32,
    /// VHACD concavity threshold (a fraction of the part's size).
    pub concavity: f32,
}

impl Default for DecomposeOptions {
    fn default() -> DecomposeOptions {
        DecomposeOptions {
            enabled: true,
            tolerance: 0.01,
            asset_tolerance: 0.005,
            resolution: 64,
            max_parts: 32,
            concavity: 0.01,
        }
    }
}

/// What one collision element became.
pub struct ElementColliders {
    pub shapes: Vec<SharedShape>,
    pub decomposed: bool,
    /// Sum of the colliders' volumes (m³): an upper bound of their union's.
    pub volume: f64,
    /// The element's enclosed volume when it is closed.
    pub solid_volume: Option<f64>,
    /// m; `None` when the element has no usable triangles to measure against.
    pub excess: Option<f64>,
    /// m; 0 for a hull, which contains every vertex.
    pub missed: Option<f64>,
    /// Seconds spent in the decomposition (0 when the hull was kept).
    pub decompose_seconds: f64,
    /// VHACD panicked on the element, which kept its hull.
    pub decompose_failed: bool,
}

/// The element's surface, for distances and (closed elements) inside tests.
struct Surface {
    mesh: ParryMesh,
    closed: bool,
}

/// Colliders for one element given as `vertices` and `triangles` in the body frame,
/// in an asset whose bounding-box diagonal is `asset_diagonal`. `None` when not even
/// a hull can be made (no four points in general position).
pub fn fit(
    vertices: &[Vec3],
    triangles: &[[u32; 3]],
    asset_diagonal: f64,
    options: &DecomposeOptions,
) -> Option<ElementColliders> {
    let n = vertices.len() as u32;
    let usable = |t: &&[u32; 3]| t.iter().all(|&i| i < n && vertices[i as usize].is_finite());
    let tris: Vec<[u32; 3]> = triangles.iter().filter(usable).copied().collect();
    let points: Vec<Vec3> = vertices.iter().copied().filter(|v| v.is_finite()).collect();
    let size = aabb_diagonal(&points);
    let (hv, hi, hull) = solid_hull(&points, size)?;
    let hull_volume = hull.mass_properties(1.0).mass() as f64;
    let surface = surface(vertices, &tris);
    let solid_volume = surface
        .as_ref()
        .and_then(|s| s.closed.then(|| closed_volume(vertices, &tris)));
    let hull_excess = surface.as_ref().map(|s| {
        face_samples(&hv, &hi)
            .map(|p| s.distance_outside(p))
            .fold(0.0, f64::max)
    });
    let convex_enough = match hull_excess {
        Some(e) => e <= (options.tolerance * size).max(options.asset_tolerance * asset_diagonal),
        // Nothing to measure the hull against: keep it.
        None => true,
    };
    let keep_hull = ElementColliders {
        shapes: vec![hull],
        decomposed: false,
        volume: hull_volume,
        solid_volume,
        excess: hull_excess,
        missed: surface.as_ref().map(|_| 0.0),
        decompose_seconds: 0.0,
        decompose_failed: false,
    };
    if convex_enough || !options.enabled || tris.len() < 4 || size <= 0.0 {
        return Some(keep_hull);
    }
    let Some(surface) = surface else {
        return Some(keep_hull);
    };
    let t0 = Instant::now();
    let parts = decompose(vertices, &tris, size, options);
    let decompose_seconds = t0.elapsed().as_secs_f64();
    let failed = parts.is_none();
    let Some(parts) = parts.filter(|p| p.len() >= 2) else {
        // One part is the hull again, or VHACD failed: keep the hull, but say the
        // time went (and whether it failed).
        return Some(ElementColliders {
            decompose_seconds,
            decompose_failed: failed,
            ..keep_hull
        });
    };
    let mut shapes = Vec::new();
    let mut volume = 0.0;
    let mut excess = 0.0f64;
    for (pv, pi, shape) in &parts {
        volume += shape.mass_properties(1.0).mass() as f64;
        for p in face_samples(pv, pi) {
            excess = excess.max(surface.distance_outside(p));
        }
        shapes.push(shape.clone());
    }
    let compound = SharedShape::compound(
        shapes
            .iter()
            .map(|s| (rapier3d::parry::math::Pose::IDENTITY, s.clone()))
            .collect(),
    );
    // Every vertex (at most 4096, evenly strided: the measure is a sample anyway).
    let stride = (points.len() / 4096).max(1);
    let missed = points
        .iter()
        .step_by(stride)
        .map(|&p| {
            let proj = compound.project_local_point(p, true);
            if proj.is_inside {
                0.0
            } else {
                (proj.point - p).length() as f64
            }
        })
        .fold(0.0, f64::max);
    Some(ElementColliders {
        shapes,
        decomposed: true,
        volume,
        solid_volume,
        excess: Some(excess),
        missed: Some(missed),
        decompose_seconds,
        decompose_failed: false,
    })
}

/// A convex part: its hull's vertices and triangles, and the collider.
type Part = (Vec<Vec3>, Vec<[u32; 3]>, SharedShape);

/// VHACD parts as hulls of the element's surface clipped to each part's voxels.
/// parry's own `compute_exact_convex_hulls` unwraps its hull computation (a panic on
/// a degenerate part) and its flat parts (a slab of a sheet) make no solid, so the
/// clipped points are taken and hulled here by [`solid_hull`]. `None` when VHACD
/// panicked.
fn decompose(
    vertices: &[Vec3],
    tris: &[[u32; 3]],
    size: f64,
    options: &DecomposeOptions,
) -> Option<Vec<Part>> {
    let params = VHACDParameters {
        resolution: options.resolution,
        concavity: options.concavity,
        max_convex_hulls: options.max_parts,
        fill_mode: FillMode::FloodFill {
            detect_cavities: false,
        },
        ..VHACDParameters::default()
    };
    // parry asserts on inputs it cannot voxelise; none is expected after the checks
    // in `fit` (finite vertices, valid indices, a hull with volume), but a panic here
    // must not take the whole report down, nor print to stderr: the element keeps its
    // hull and `decompose_failed` says so.
    let clouds = crate::panic::quietly(|| {
        let d = VHACD::decompose(&params, vertices, tris, true);
        d.compute_primitive_intersections(vertices, tris)
    })
    .ok()?;
    Some(clouds.iter().filter_map(|c| solid_hull(c, size)).collect())
}

/// The convex hull of `points` as a collider with volume. A flat set (a sheet, or a
/// slab of one) has a hull without volume, which parry either refuses or keeps as a
/// polyhedron without thickness; it is thickened by 0.1 % of `size` across its plane,
/// so a flat panel still collides as a solid.
fn solid_hull(points: &[Vec3], size: f64) -> Option<(Vec<Vec3>, Vec<[u32; 3]>, SharedShape)> {
    let (v, i) = try_convex_hull(points).ok()?;
    if let Some(shape) = SharedShape::convex_mesh(v.clone(), &i)
        // parry accepts a flat hull as a polyhedron without volume.
        && shape.mass_properties(1.0).mass() as f64 > 1e-9 * size.powi(3)
    {
        return Some((v, i, shape));
    }
    let normal = i
        .iter()
        .map(|t| (v[t[1] as usize] - v[t[0] as usize]).cross(v[t[2] as usize] - v[t[0] as usize]))
        .max_by(|a, b| a.length_squared().total_cmp(&b.length_squared()))?
        .try_normalize()?;
    let half = (0.0005 * size) as f32;
    if !half.is_finite() || half <= 0.0 {
        return None;
    }
    let thick: Vec<Vec3> = v
        .iter()
        .flat_map(|&p| [p + normal * half, p - normal * half])
        .collect();
    let (v, i) = try_convex_hull(&thick).ok()?;
    let shape = SharedShape::convex_mesh(v.clone(), &i)?;
    Some((v, i, shape))
}

fn surface(vertices: &[Vec3], tris: &[[u32; 3]]) -> Option<Surface> {
    if tris.is_empty() {
        return None;
    }
    let welded = crate::mesh::weld_vertices(&crate::mesh::TriMesh {
        vertices: vertices.to_vec(),
        triangles: tris.to_vec(),
    });
    let closed = crate::sweep::topology::is_closed(&welded.triangles)
        && closed_volume(&welded.vertices, &welded.triangles).abs() > 0.0;
    let mut triangles = welded.triangles;
    if closed && signed_volume(&welded.vertices, &triangles) < 0.0 {
        // Inward-facing: parry's pseudo-normal inside test expects outward faces.
        for t in &mut triangles {
            t.swap(1, 2);
        }
    }
    let flags = if closed {
        TriMeshFlags::ORIENTED
    } else {
        TriMeshFlags::empty()
    };
    let mesh = ParryMesh::with_flags(welded.vertices, triangles, flags).ok()?;
    Some(Surface { mesh, closed })
}

impl Surface {
    /// Distance from `p` to the element's matter: 0 inside a closed element,
    /// else to its surface (an open shell has no inside: its matter is the sheet).
    fn distance_outside(&self, p: Vec3) -> f64 {
        if self.closed && self.mesh.contains_local_point(p) {
            return 0.0;
        }
        let proj = self.mesh.project_local_point(p, false);
        (proj.point - p).length() as f64
    }
}

/// Points on a hull's faces: vertices, edge midpoints, the centroid and three inner
/// points of every triangle. A large face spanning a hollow (a box's open top)
/// is where the hull strays, and its inner points find it.
fn face_samples<'a>(v: &'a [Vec3], tris: &'a [[u32; 3]]) -> impl Iterator<Item = Vec3> + 'a {
    const W: [[f32; 3]; 7] = [
        [1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0],
        [2.0 / 3.0, 1.0 / 6.0, 1.0 / 6.0],
        [1.0 / 6.0, 2.0 / 3.0, 1.0 / 6.0],
        [1.0 / 6.0, 1.0 / 6.0, 2.0 / 3.0],
        [0.5, 0.5, 0.0],
        [0.0, 0.5, 0.5],
        [0.5, 0.0, 0.5],
    ];
    tris.iter().flat_map(move |t| {
        let [a, b, c] = t.map(|i| v[i as usize]);
        W.iter().map(move |w| a * w[0] + b * w[1] + c * w[2])
    })
}

fn signed_volume(v: &[Vec3], tris: &[[u32; 3]]) -> f64 {
    // About a vertex of the surface (not the list's first, which may be an unused NaN):
    // far from the origin the tetrahedra's volumes cancel catastrophically.
    let o = tris
        .first()
        .map_or(Vec3::ZERO, |t| v[t[0] as usize])
        .as_dvec3();
    tris.iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| v[i as usize].as_dvec3() - o);
            a.dot(b.cross(c)) / 6.0
        })
        .sum()
}

fn closed_volume(v: &[Vec3], tris: &[[u32; 3]]) -> f64 {
    signed_volume(v, tris).abs()
}

fn aabb_diagonal(points: &[Vec3]) -> f64 {
    let (lo, hi) = points.iter().fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(lo, hi), &p| (lo.min(p), hi.max(p)),
    );
    if lo.x.is_finite() {
        (hi - lo).length() as f64
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A closed, outward-facing box as a triangle mesh.
    fn cuboid(lo: Vec3, hi: Vec3) -> (Vec<Vec3>, Vec<[u32; 3]>) {
        let v: Vec<Vec3> = (0..8)
            .map(|k| {
                Vec3::new(
                    if k & 1 == 0 { lo.x } else { hi.x },
                    if k & 2 == 0 { lo.y } else { hi.y },
                    if k & 4 == 0 { lo.z } else { hi.z },
                )
            })
            .collect();
        let t = vec![
            [0, 2, 1],
            [1, 2, 3],
            [4, 5, 6],
            [5, 7, 6],
            [0, 1, 4],
            [1, 5, 4],
            [2, 6, 3],
            [3, 6, 7],
            [0, 4, 2],
            [2, 4, 6],
            [1, 3, 5],
            [3, 7, 5],
        ];
        (v, t)
    }

    #[test]
    fn a_box_keeps_its_hull_exactly() {
        let (v, t) = cuboid(Vec3::ZERO, Vec3::new(0.4, 0.2, 0.1));
        let f = fit(&v, &t, 1.0, &DecomposeOptions::default()).unwrap();
        assert!(!f.decomposed);
        assert_eq!(f.shapes.len(), 1);
        assert!(f.excess.unwrap() < 1e-6, "{:?}", f.excess);
        let ratio = f.solid_volume.unwrap() / f.volume;
        assert!((ratio - 1.0).abs() < 1e-4, "{ratio}");
    }

    #[test]
    fn a_flat_panel_gets_a_thin_collider() {
        let v = vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];
        let t = vec![[0, 1, 2], [0, 2, 3]];
        let f = fit(&v, &t, 1.0, &DecomposeOptions::default()).unwrap();
        assert_eq!(f.shapes.len(), 1);
        // 0.1 % of the diagonal √2 thick.
        assert!((f.volume - 1e-3 * 2f64.sqrt()).abs() < 1e-6, "{}", f.volume);
        assert!(f.excess.unwrap() < 1e-3, "{:?}", f.excess);
    }

    #[test]
    fn non_finite_and_out_of_range_input_gives_no_panic() {
        let v = vec![Vec3::NAN, Vec3::ZERO, Vec3::X, Vec3::Y];
        let t = vec![[0, 1, 2], [1, 2, 9], [1, 2, 3]];
        // Four points, one NaN: three left, coplanar — no solid hull.
        let _ = fit(&v, &t, 1.0, &DecomposeOptions::default());
        assert!(fit(&[], &[], 1.0, &DecomposeOptions::default()).is_none());
    }
}
