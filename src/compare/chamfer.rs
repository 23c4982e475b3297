//! Chamfer distance and F-score from the two directional nearest-neighbour distance arrays.
//!
//! Conventions differ between papers (anchors.md §1b), so every variant is reported:
//!
//! * `accuracy` = mean over predicted points of the distance to the GT point set, and
//!   `completeness` = mean over GT points of the distance to the predicted set, both
//!   **unsquared**. These are FreeArt3D's `dist1` / `dist2` ("reports two directional means
//!   separately", anchors.md §1b), inherited from NeuralRecon's evaluation.
//! * `cd` = (accuracy + completeness) / 2, the "Chamfer-L1" of that same Occupancy-Networks /
//!   NeuralRecon evaluation lineage and of our scipy peer (`CD = (mean(d_ab) + mean(d_ba)) / 2`).
//!   Sketch2Arti does not define the aggregation: its §7 says only "CD is computed by sampling
//!   100k surface points, and F-Score is evaluated with a threshold of 0.05" and "Following
//!   \[FreeArt3D\] ... All metrics are computed for each joint state and averaged across states",
//!   citing Fan et al. 2017 for CD. Since it follows FreeArt3D, whose code keeps two unsquared
//!   means, the mean of the two is the reading that keeps the paper's units; report `accuracy`
//!   and `completeness` alongside when quoting it.
//! * `cd_squared_sum` = mean d² (pred→GT) + mean d² (GT→pred): pytorch3d's
//!   `chamfer_distance` default, used by SINGAPO and NAP/ArtFormer ("pytorch3d returns
//!   mean_x(min d²) + mean_y(min d²), the sum of the two directional means").
//! * `precision` = fraction of predicted points with distance `< threshold` to the GT,
//!   `recall` = the same for GT points, `fscore` = 2PR/(P+R), defined as 0 when P + R = 0.
//!   The comparison is strict, as in the peer (`d < tau`) and the NeuralRecon-style
//!   evaluation code FreeArt3D's `neucon_eval_utils` comes from (not re-checked in
//!   FreeArt3D's own file).

use crate::compare::nearest::{NearestError, NearestIndex};
use crate::compare::sampling::SurfaceSampler;
use crate::mesh::TriMesh;
use glam::Vec3;
use serde::Serialize;

/// Point-set metrics of a prediction against a ground truth (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PointMetrics {
    pub accuracy: f64,
    pub completeness: f64,
    pub accuracy_squared: f64,
    pub completeness_squared: f64,
    pub cd: f64,
    pub cd_squared_sum: f64,
    pub precision: f64,
    pub recall: f64,
    pub fscore: f64,
    pub threshold: f64,
    /// Number of points on each side: [prediction, ground truth].
    pub points: [usize; 2],
}

/// Metrics from `pred_to_gt` (per predicted point, distance to the GT set) and `gt_to_pred`.
/// `None` if either side has no points, since a mean over nothing is not a distance.
pub fn point_metrics(
    pred_to_gt: &[f64],
    gt_to_pred: &[f64],
    threshold: f64,
) -> Option<PointMetrics> {
    let pred = Directional::of(pred_to_gt, threshold)?;
    let gt = Directional::of(gt_to_pred, threshold)?;
    let (precision, recall) = (pred.within, gt.within);
    let fscore = if precision + recall > 0.0 {
        2.0 * precision * recall / (precision + recall)
    } else {
        0.0
    };
    Some(PointMetrics {
        accuracy: pred.mean,
        completeness: gt.mean,
        accuracy_squared: pred.mean_squared,
        completeness_squared: gt.mean_squared,
        cd: 0.5 * (pred.mean + gt.mean),
        cd_squared_sum: pred.mean_squared + gt.mean_squared,
        precision,
        recall,
        fscore,
        threshold,
        points: [pred_to_gt.len(), gt_to_pred.len()],
    })
}

/// The statistics of one direction.
struct Directional {
    mean: f64,
    mean_squared: f64,
    /// Fraction of distances strictly below the threshold.
    within: f64,
}

impl Directional {
    fn of(d: &[f64], threshold: f64) -> Option<Directional> {
        if d.is_empty() {
            return None;
        }
        let n = d.len() as f64;
        Some(Directional {
            mean: d.iter().sum::<f64>() / n,
            mean_squared: d.iter().map(|x| x * x).sum::<f64>() / n,
            within: d.iter().filter(|&&x| x < threshold).count() as f64 / n,
        })
    }
}

/// Both directional nearest-neighbour searches (exact), then [`point_metrics`].
pub fn compare_point_sets(
    pred: &[Vec3],
    gt: &[Vec3],
    threshold: f64,
) -> Result<PointMetrics, NearestError> {
    let (pred_to_gt, gt_to_pred) = directional_distances(pred, gt)?;
    point_metrics(&pred_to_gt, &gt_to_pred, threshold).ok_or(NearestError::EmptyTargets)
}

/// (pred→GT, GT→pred) distances. Both trees are needed anyway, so each set is queried in the
/// other tree's (spatially coherent) order; builds and queries run in parallel.
pub fn directional_distances(
    pred: &[Vec3],
    gt: &[Vec3],
) -> Result<(Vec<f64>, Vec<f64>), NearestError> {
    let (gt_index, pred_index) = rayon::join(|| NearestIndex::new(gt), || NearestIndex::new(pred));
    let (gt_index, pred_index) = (gt_index?, pred_index?);
    Ok(rayon::join(
        || gt_index.distances_from(&pred_index),
        || pred_index.distances_from(&gt_index),
    ))
}

/// Samples `n` points on each surface with the *same* `seed` and compares them. Using one seed
/// for both sides is what makes a surface compared with itself score CD = 0 and F = 1 exactly
/// (the peer uses seeds s and s+1 and so reports the sampling noise floor, ~0.0056 on the unit
/// sphere at 100k points, for identical inputs). An empty surface is an error
/// ([`NearestError::EmptyTargets`]).
pub fn compare_surfaces(
    pred: &TriMesh,
    gt: &TriMesh,
    n: usize,
    seed: u64,
    threshold: f64,
) -> Result<PointMetrics, NearestError> {
    let [p, g] = sample_pair(pred, gt, n, seed);
    compare_point_sets(&p, &g, threshold)
}

/// The `[pred, gt]` point sets [`compare_surfaces`] compares.
pub fn sample_pair(pred: &TriMesh, gt: &TriMesh, n: usize, seed: u64) -> [Vec<Vec3>; 2] {
    let (p, g) = rayon::join(
        || SurfaceSampler::new(pred).sample(n, seed),
        || SurfaceSampler::new(gt).sample(n, seed),
    );
    [p, g]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compare::sampling::sample_surface;
    use crate::compare::shapes;
    use glam::Affine3A;

    #[test]
    fn identical_surfaces_score_zero_and_one_exactly() {
        let m = shapes::uv_sphere(1.0, 32, 64);
        let r = compare_surfaces(&m, &m, 20_000, 5, 0.05).unwrap();
        assert_eq!(
            (r.accuracy, r.completeness, r.cd, r.cd_squared_sum),
            (0.0, 0.0, 0.0, 0.0)
        );
        assert_eq!((r.precision, r.recall, r.fscore), (1.0, 1.0, 1.0));
        assert_eq!(r.points, [20_000, 20_000]);
        // Reordered faces are the same surface.
        let mut shuffled = m.clone();
        shuffled.triangles.rotate_left(17);
        assert_eq!(
            compare_surfaces(&shuffled, &m, 20_000, 5, 0.05).unwrap().cd,
            0.0
        );
    }

    #[test]
    fn formulas_on_a_hand_made_example() {
        let r = point_metrics(&[0.0, 0.1, 0.3], &[0.2, 0.2], 0.15).unwrap();
        assert!((r.accuracy - 0.4 / 3.0).abs() < 1e-15);
        assert!((r.completeness - 0.2).abs() < 1e-15);
        assert!((r.accuracy_squared - 0.1 / 3.0).abs() < 1e-15);
        assert!((r.completeness_squared - 0.04).abs() < 1e-15);
        assert!((r.cd - (0.4 / 3.0 + 0.2) / 2.0).abs() < 1e-15);
        assert!((r.cd_squared_sum - (0.1 / 3.0 + 0.04)).abs() < 1e-15);
        assert_eq!((r.precision, r.recall, r.fscore), (2.0 / 3.0, 0.0, 0.0));
        // Threshold is strict.
        assert_eq!(point_metrics(&[0.15], &[0.15], 0.15).unwrap().fscore, 0.0);
        assert!(point_metrics(&[], &[0.1], 0.1).is_none());
    }

    #[test]
    fn json_field_names() {
        let r = point_metrics(&[0.0], &[0.0], 0.05).unwrap();
        let v = serde_json::to_value(r).unwrap();
        let mut keys: Vec<&str> = v.as_object().unwrap().keys().map(|k| k.as_str()).collect();
        keys.sort_unstable();
        assert_eq!(
            keys,
            [
                "accuracy",
                "accuracy_squared",
                "cd",
                "cd_squared_sum",
                "completeness",
                "completeness_squared",
                "fscore",
                "points",
                "precision",
                "recall",
                "threshold"
            ]
        );
    }

    /// A plate's samples and the same samples moved by d along the plate normal: for a sample
    /// p every moved sample q' is at sqrt(d² + |p − q|²) ≥ d, with equality for p's own copy,
    /// so every nearest distance is d up to the f32 rounding of the moved points (≤ 1 ulp of
    /// 1.0 per coordinate, 1.2e-7): we assert 1e-6.
    #[test]
    fn plate_points_moved_along_the_normal() {
        let d = 0.03f32;
        let pa = sample_surface(&shapes::subdivided_square_plate(0.0, 8), 20_000, 9);
        let pb: Vec<Vec3> = pa.iter().map(|p| *p + Vec3::new(0.0, 0.0, d)).collect();
        let (ab, ba) = directional_distances(&pa, &pb).unwrap();
        for x in ab.iter().chain(&ba) {
            assert!((x - d as f64).abs() < 1e-6, "{x}");
        }
        let r = point_metrics(&ab, &ba, 0.05).unwrap();
        assert!((r.accuracy - d as f64).abs() < 1e-6 && (r.completeness - d as f64).abs() < 1e-6);
        assert!((r.cd_squared_sum - 2.0 * (d as f64).powi(2)).abs() < 1e-7);
        assert_eq!(r.fscore, 1.0);
        assert_eq!(point_metrics(&ab, &ba, 0.02).unwrap().fscore, 0.0);
    }

    /// The plate *mesh* moved by d along its normal and sampled independently. Each nearest
    /// distance is sqrt(d² + r²), r the in-plane distance to the nearest other-side sample, so
    /// it is ≥ d exactly; and by Jensen the mean is ≤ sqrt(d² + E r²). For N uniform points on
    /// area A (2D Poisson) E r² = A/(πN); we allow twice that for the plate's border, where
    /// neighbours are missing on one side.
    #[test]
    fn plate_mesh_moved_along_its_normal() {
        let (d, n) = (0.03f64, 20_000usize);
        let a = shapes::subdivided_square_plate(0.0, 8);
        let b = a.transformed(&Affine3A::from_translation(Vec3::new(0.0, 0.0, d as f32)));
        let (pa, pb) = (sample_surface(&a, n, 9), sample_surface(&b, n, 9));
        let (ab, ba) = directional_distances(&pa, &pb).unwrap();
        assert!(ab.iter().chain(&ba).all(|&x| x > d - 1e-6));
        let upper = (d * d + 2.0 / (std::f64::consts::PI * n as f64)).sqrt();
        let r = point_metrics(&ab, &ba, 0.05).unwrap();
        for m in [r.accuracy, r.completeness] {
            assert!(m >= d - 1e-6 && m <= upper, "{m} not in [{d}, {upper}]");
        }
    }

    /// Unit cube vs the same cube moved by d (< 1/2) along x. Distance from a point of the
    /// first cube's surface to the second cube's *surface*, by face:
    /// * x = 0: outside, distance d;
    /// * y = 0, y = 1, z = 0, z = 1: 0 where x ≥ d (the faces overlap), d − x where x < d; face
    ///   mean d²/2;
    /// * x = 1: inside, distance min(d, distance to the square's border u); P(u > s) = (1−2s)²,
    ///   so the mean is ∫₀ᵈ (1−2s)² ds = (1 − (1−2d)³)/6.
    ///
    /// The continuum mean is L = (d + 4·d²/2 + (1 − (1−2d)³)/6) / 6 (both directions, by
    /// symmetry). Distances to a finite *sample* of a surface are never below the distance to
    /// the surface, and exceed it by at most the distance from the foot point to the nearest
    /// sample, whose mean for N uniform points on area A is ≈ 0.5·sqrt(A/N) (0.0039 here). So we
    /// assert L − 5σ ≤ mean ≤ L + 0.5·sqrt(6/N) + 5σ, with σ the Monte-Carlo standard error of a
    /// mean of N values of sd ≤ d (σ ≤ d/sqrt(N) = 3.2e-4).
    #[test]
    fn cube_moved_along_x_matches_the_closed_form() {
        let (d, n) = (0.1f64, 100_000usize);
        let a = shapes::cuboid(Vec3::ONE, 4);
        let b = a.transformed(&Affine3A::from_translation(Vec3::new(d as f32, 0.0, 0.0)));
        let r = compare_surfaces(&a, &b, n, 21, 0.05).unwrap();
        let continuum = (d + 2.0 * d * d + (1.0 - (1.0 - 2.0 * d).powi(3)) / 6.0) / 6.0;
        let sigma = d / (n as f64).sqrt();
        let upper = continuum + 0.5 * (6.0 / n as f64).sqrt() + 5.0 * sigma;
        eprintln!(
            "cube d={d}: accuracy {} completeness {} continuum {continuum}",
            r.accuracy, r.completeness
        );
        for m in [r.accuracy, r.completeness] {
            assert!(
                m >= continuum - 5.0 * sigma && m <= upper,
                "{m} not in [{continuum}, {upper}]"
            );
        }
    }
}
