//! Putting a prediction and its ground truth in one frame before measuring.
//!
//! * [`Similarity::from_gt_bbox`]: the GT's bbox centre goes to the origin and its largest bbox
//!   extent becomes 1. Apply the *same* similarity to both assets: the prediction is then
//!   measured in units of the GT's size, which is how the F-score threshold 0.05 is meant
//!   ("τ = 0.05 in the normalized frame (5% of the largest GT side)", anchors.md §1b).
//! * [`Similarity::per_asset`]: FreeArt3D's normalization, applied to each mesh separately:
//!   "scaled by 1/(largest bbox extent) and translated so the trimesh centroid is at the
//!   origin" (anchors.md §1a). trimesh's `Trimesh.centroid` is the *area-weighted mean of the
//!   triangle centroids* (the surface centroid), neither the vertex mean nor the volume centre
//!   of mass; that is what we compute.
//! * [`Similarity::none`]: the identity, for assets already in metres and registered.
//! * [`rigid_align`]: point-to-point ICP from a centroid-aligned start, each step solved in
//!   closed form with Horn's unit-quaternion method (the rotation is the eigenvector of the
//!   largest eigenvalue of a symmetric 4×4 matrix; no SVD, no reflections possible). Unlike
//!   FreeArt3D's grid search over 12 z-rotations × 10 scales it is a local method: it finds the
//!   nearest rigid optimum, which suits predictions already roughly in place.

use crate::compare::joint_error::JointLine;
use crate::compare::nearest::{NearestError, NearestIndex};
use crate::mesh::TriMesh;
use glam::{DMat3, DQuat, DVec3, Vec3};

/// x ↦ scale·x + translation (uniform scale, no rotation).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Similarity {
    pub scale: f64,
    pub translation: DVec3,
}

impl Similarity {
    pub fn none() -> Similarity {
        Similarity {
            scale: 1.0,
            translation: DVec3::ZERO,
        }
    }

    /// Maps `centre` to the origin and scales by 1/`extent`; `None` for a flat-to-a-point or
    /// non-finite extent.
    fn centre_and_extent(centre: DVec3, extent: f64) -> Option<Similarity> {
        (extent.is_finite() && extent > 0.0 && centre.is_finite()).then(|| Similarity {
            scale: 1.0 / extent,
            translation: -centre / extent,
        })
    }

    /// GT bbox centre → origin, largest GT bbox extent → 1. `None` for an empty or point-like
    /// mesh.
    pub fn from_gt_bbox(gt: &TriMesh) -> Option<Similarity> {
        let (lo, hi) = gt.aabb()?;
        let (lo, hi) = (lo.as_dvec3(), hi.as_dvec3());
        Similarity::centre_and_extent(0.5 * (lo + hi), (hi - lo).max_element())
    }

    /// FreeArt3D: this mesh's surface centroid → origin, its largest bbox extent → 1.
    pub fn per_asset(mesh: &TriMesh) -> Option<Similarity> {
        let (lo, hi) = mesh.aabb()?;
        Similarity::centre_and_extent(surface_centroid(mesh)?, (hi - lo).as_dvec3().max_element())
    }

    pub fn point(&self, p: DVec3) -> DVec3 {
        self.scale * p + self.translation
    }

    pub fn mesh(&self, m: &TriMesh) -> TriMesh {
        m.mapped(|p| self.point(p))
    }

    /// The joint in the new frame: the origin moves, the axis is a direction and does not (the
    /// FreeArt3D code translates it like a point; anchors.md calls that out), a prismatic range
    /// is a length and scales, a rotational range is an angle and does not.
    pub fn joint(&self, j: &JointLine) -> JointLine {
        let scale = if j.kind.is_rotational() {
            1.0
        } else {
            self.scale
        };
        JointLine {
            origin: self.point(j.origin),
            range: j.range.map(|(l, u)| (l * scale, u * scale)),
            ..*j
        }
    }
}

/// Area-weighted mean of the triangle centroids (trimesh's `centroid`), over finite, in-range
/// triangles; `None` when they have no area.
pub fn surface_centroid(mesh: &TriMesh) -> Option<DVec3> {
    let (mut sum, mut area) = (DVec3::ZERO, 0.0);
    for [a, b, c] in (0..mesh.triangles.len()).filter_map(|i| mesh.corners(i)) {
        let [a, b, c] = [a.as_dvec3(), b.as_dvec3(), c.as_dvec3()];
        let w = 0.5 * (b - a).cross(c - a).length();
        if w.is_finite() && w > 0.0 {
            sum += w * (a + b + c) / 3.0;
            area += w;
        }
    }
    (area > 0.0).then(|| sum / area)
}

/// x ↦ rotation·x + translation, found by [`rigid_align`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidAlignment {
    pub rotation: DQuat,
    pub translation: DVec3,
    /// Root-mean-square distance from each moved source point to its nearest target point.
    pub rms: f64,
    pub iterations: usize,
}

impl RigidAlignment {
    pub fn point(&self, p: DVec3) -> DVec3 {
        self.rotation * p + self.translation
    }

    pub fn mesh(&self, m: &TriMesh) -> TriMesh {
        m.mapped(|p| self.point(p))
    }

    /// The joint in the aligned frame: origin and axis both rotate, only the origin translates.
    pub fn joint(&self, j: &JointLine) -> JointLine {
        JointLine {
            origin: self.point(j.origin),
            axis: self.rotation * j.axis,
            ..*j
        }
    }
}

/// Rigid transform moving `source` onto `target` by point-to-point ICP: start with the source
/// centroid on the target centroid, then alternate exact nearest-neighbour correspondences and
/// Horn's closed-form fit, until the RMS improves by less than 1e-9 (relative) or after
/// `max_iterations`.
pub fn rigid_align(
    source: &[Vec3],
    target: &[Vec3],
    max_iterations: usize,
) -> Result<RigidAlignment, NearestError> {
    let index = NearestIndex::new(target)?;
    if source.is_empty() {
        return Err(NearestError::EmptyTargets);
    }
    let src: Vec<DVec3> = source.iter().map(|p| p.as_dvec3()).collect();
    let tgt_centroid = mean(target.iter().map(|p| p.as_dvec3()));
    let mut current = RigidAlignment {
        rotation: DQuat::IDENTITY,
        translation: tgt_centroid - mean(src.iter().copied()),
        rms: f64::INFINITY,
        iterations: 0,
    };
    let mut moved: Vec<Vec3> = src.iter().map(|&p| current.point(p).as_vec3()).collect();
    let mut matches = index.nearest_all(&moved)?;
    current.rms = rms(&matches);
    while current.iterations < max_iterations {
        let pairs: Vec<(DVec3, DVec3)> = src
            .iter()
            .zip(&matches)
            .map(|(&s, &(t, _))| (s, target[t as usize].as_dvec3()))
            .collect();
        let (rotation, translation) = horn_fit(&pairs);
        moved = src
            .iter()
            .map(|&p| (rotation * p + translation).as_vec3())
            .collect();
        let next = index.nearest_all(&moved)?;
        let next_rms = rms(&next);
        current.iterations += 1;
        if next_rms > current.rms {
            break; // Keep the better previous estimate (cannot happen in exact arithmetic).
        }
        let converged = current.rms - next_rms <= 1e-9 * current.rms.max(f64::MIN_POSITIVE);
        current = RigidAlignment {
            rotation,
            translation,
            rms: next_rms,
            ..current
        };
        matches = next;
        if converged {
            break;
        }
    }
    Ok(current)
}

fn mean(points: impl Iterator<Item = DVec3>) -> DVec3 {
    let (sum, n) = points.fold((DVec3::ZERO, 0usize), |(s, n), p| (s + p, n + 1));
    sum / n.max(1) as f64
}

fn rms(matches: &[(u32, f64)]) -> f64 {
    (matches.iter().map(|(_, d)| d * d).sum::<f64>() / matches.len().max(1) as f64).sqrt()
}

/// The rotation and translation minimising Σ|R·s + t − d|² over the pairs (s, d), by Horn
/// (1987): R is the unit quaternion that is the top eigenvector of the 4×4 matrix built from
/// the cross-covariance of the centred pairs.
pub fn horn_fit(pairs: &[(DVec3, DVec3)]) -> (DQuat, DVec3) {
    let cs = mean(pairs.iter().map(|p| p.0));
    let cd = mean(pairs.iter().map(|p| p.1));
    // m = Σ (s − cs)(d − cd)ᵀ, as columns.
    let mut m = DMat3::ZERO;
    for (s, d) in pairs {
        let (a, b) = (*s - cs, *d - cd);
        m += DMat3::from_cols(a * b.x, a * b.y, a * b.z);
    }
    // s_xy = Σ a_x b_y = m.col(y)[x].
    let s = |x: usize, y: usize| m.col(y)[x];
    let n = [
        [
            s(0, 0) + s(1, 1) + s(2, 2),
            s(1, 2) - s(2, 1),
            s(2, 0) - s(0, 2),
            s(0, 1) - s(1, 0),
        ],
        [
            s(1, 2) - s(2, 1),
            s(0, 0) - s(1, 1) - s(2, 2),
            s(0, 1) + s(1, 0),
            s(2, 0) + s(0, 2),
        ],
        [
            s(2, 0) - s(0, 2),
            s(0, 1) + s(1, 0),
            -s(0, 0) + s(1, 1) - s(2, 2),
            s(1, 2) + s(2, 1),
        ],
        [
            s(0, 1) - s(1, 0),
            s(2, 0) + s(0, 2),
            s(1, 2) + s(2, 1),
            -s(0, 0) - s(1, 1) + s(2, 2),
        ],
    ];
    let q = top_eigenvector(n);
    let rotation = DQuat::from_xyzw(q[1], q[2], q[3], q[0]).normalize();
    (rotation, cd - rotation * cs)
}

/// Eigenvector of the largest eigenvalue of a symmetric 4×4 matrix.
fn top_eigenvector(a: [[f64; 4]; 4]) -> [f64; 4] {
    let (values, v) = crate::eigen::jacobi(a);
    let top = (0..4)
        .max_by(|&i, &j| values[i].total_cmp(&values[j]))
        .unwrap_or(0);
    [v[0][top], v[1][top], v[2][top], v[3][top]]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compare::joint_error::JointKind;
    use crate::compare::sampling::sample_surface;
    use crate::compare::shapes;

    #[test]
    fn gt_bbox_normalization_centres_and_scales() {
        let m = shapes::cuboid(Vec3::new(2.0, 4.0, 1.0), 1).transformed(
            &glam::Affine3A::from_translation(Vec3::new(10.0, -3.0, 1.0)),
        );
        let s = Similarity::from_gt_bbox(&m).unwrap();
        assert_eq!(s.scale, 0.25);
        let (lo, hi) = s.mesh(&m).aabb().unwrap();
        assert!((lo - Vec3::new(-0.25, -0.5, -0.125)).abs().max_element() < 1e-6);
        assert!((hi - Vec3::new(0.25, 0.5, 0.125)).abs().max_element() < 1e-6);
        assert!(Similarity::from_gt_bbox(&TriMesh::default()).is_none());
    }

    #[test]
    fn per_asset_uses_the_area_weighted_surface_centroid() {
        // An open box: unit plate at z = 0 (area 1) and a 4×-subdivided copy at z = 1 scaled to
        // 2×2 (area 4): the area-weighted centroid is at z = 4/5, the vertex mean elsewhere.
        let mut m = shapes::unit_square_plate(0.0);
        m.append(
            &shapes::subdivided_square_plate(1.0, 4)
                .transformed(&glam::Affine3A::from_scale(Vec3::new(2.0, 2.0, 1.0))),
        );
        let c = surface_centroid(&m).unwrap();
        assert!((c - DVec3::new(0.9, 0.9, 0.8)).length() < 1e-6, "{c}");
        let s = Similarity::per_asset(&m).unwrap();
        assert_eq!(s.scale, 0.5);
        assert!(s.point(c).length() < 1e-12);
    }

    #[test]
    fn joints_follow_the_frame() {
        let s = Similarity {
            scale: 0.5,
            translation: DVec3::new(1.0, 0.0, 0.0),
        };
        let j = JointLine {
            kind: JointKind::Prismatic,
            origin: DVec3::new(2.0, 2.0, 2.0),
            axis: DVec3::X,
            range: Some((0.0, 0.4)),
        };
        let t = s.joint(&j);
        assert_eq!(
            (t.origin, t.axis, t.range),
            (DVec3::new(2.0, 1.0, 1.0), DVec3::X, Some((0.0, 0.2)))
        );
        let r = JointLine {
            kind: JointKind::Revolute,
            range: Some((0.0, 1.5)),
            ..j
        };
        assert_eq!(s.joint(&r).range, Some((0.0, 1.5)));
    }

    #[test]
    fn horn_recovers_a_known_rigid_motion_exactly() {
        let rot = DQuat::from_axis_angle(DVec3::new(1.0, 2.0, -0.5).normalize(), 2.3);
        let t = DVec3::new(0.3, -1.0, 4.0);
        let src: Vec<DVec3> = (0..50)
            .map(|i| {
                DVec3::new(
                    (i as f64 * 0.37).sin(),
                    (i as f64 * 1.3).cos(),
                    i as f64 * 0.01,
                )
            })
            .collect();
        let pairs: Vec<(DVec3, DVec3)> = src.iter().map(|&p| (p, rot * p + t)).collect();
        let (r, tr) = horn_fit(&pairs);
        assert!(r.angle_between(rot) < 1e-10, "{}", r.angle_between(rot));
        assert!((tr - t).length() < 1e-10);
    }

    #[test]
    fn icp_undoes_a_small_rigid_motion() {
        // An asymmetric box, so the optimum is unique; the moved copy uses the same samples.
        let m = shapes::cuboid(Vec3::new(1.0, 2.0, 3.0), 2);
        let target = sample_surface(&m, 5000, 4);
        let rot = DQuat::from_axis_angle(DVec3::new(0.2, 1.0, 0.3).normalize(), 8f64.to_radians());
        let shift = DVec3::new(0.05, -0.1, 0.2);
        let source: Vec<Vec3> = target
            .iter()
            .map(|p| (rot * p.as_dvec3() + shift).as_vec3())
            .collect();
        let a = rigid_align(&source, &target, 100).unwrap();
        assert!(a.rms < 1e-5, "rms {}", a.rms);
        assert!((a.rotation * rot).angle_between(DQuat::IDENTITY) < 1e-5);
        for (s, t) in source.iter().zip(&target).step_by(97) {
            assert!((a.point(s.as_dvec3()) - t.as_dvec3()).length() < 1e-5);
        }
        // Joints ride along: axis rotated back, origin moved back.
        let j = JointLine {
            kind: JointKind::Revolute,
            origin: rot * DVec3::ONE + shift,
            axis: rot * DVec3::Z,
            range: None,
        };
        let back = a.joint(&j);
        assert!(
            (back.origin - DVec3::ONE).length() < 1e-4 && (back.axis - DVec3::Z).length() < 1e-5
        );
    }
}
