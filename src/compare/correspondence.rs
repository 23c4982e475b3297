//! Which predicted joint value shows the same *physical* pose as a given GT joint value.
//!
//! The protocol ([`crate::compare::states`]) samples each asset in its own convention. Two
//! files of the same object can disagree on the zero of a joint (a joint-origin rotation
//! moved into the limits) or on its direction (axis negated, limits mirrored), and then the
//! protocol's state k shows different poses in the two files. This module measures the
//! mapping between the two conventions, per matched joint, from geometry:
//!
//! * direction `s` = sign of (predicted axis · GT axis) in the comparison frame (+1 when
//!   perpendicular: then nothing lines up anyway and the axis error says so);
//! * units: rotational joints in radians on both sides; prismatic values are converted
//!   through the two normalisation scales (`r = scale_gt / scale_pred`, 1 unless
//!   `--normalize per-asset`);
//! * offset: the predicted value `p0` whose moving part best matches the GT's moving part at
//!   the GT reference value `g0`, by a 1-D search. The predicted part's points are sampled
//!   once at its reference and moved rigidly about (along) the predicted axis line, so the
//!   objective is smooth: mean of the two directional mean nearest distances to the GT part's
//!   points (2,000 points each). The search covers a full turn for rotational joints and the
//!   travel extended by its own length on both sides for prismatic ones (a 5° / 1/40-span
//!   grid, the reference value itself, then golden-section refinement around the best).
//!
//! The physical map is `p(g) = p0 + s · r · (g − g0)`. It reports the GT travel expressed in
//! the prediction's convention, whether that equals the prediction's declared travel (the
//! same physical range even if the declared numbers differ), and the predicted values that
//! reproduce each GT protocol state (flagging the ones outside the prediction's limits).
//! Mimic followers of the joint are moved with it rigidly during the search (an
//! approximation; the states themselves are always posed by full forward kinematics).
//!
//! **Worked case: PartNet dishwasher 12428** (tests/compare.rs), kitchen-models as prediction
//! (door origin rpy −π/2, limits [0, π/2]) against gensim2 as GT (no origin rpy, limits
//! [−π/2, 0]). Door pose = Rx(q − π/2) in the first and Rx(q) in the second, so
//! `pred = gt + π/2`: same direction, zero offset π/2, GT travel [−π/2, 0] ↦ [0, π/2], the
//! prediction's own travel. The references differ physically (kitchen q = 0 is closed,
//! gensim2 q = 0 is open), so the protocol's "reference → far limit" states run closed→open in
//! one file and open→closed in the other: protocol state k is physical state K−1−k, and only
//! a middle state would coincide (none does for K = 6). Sampling each asset over its own
//! range *lower → upper* instead would line up here, but only by accident of equal axis
//! directions (a negated axis reverses it again), so the states are kept as published and
//! the mismatch is measured and reported. Measured at 100k points, `--normalize gt`:
//! protocol mean CD 0.0112, F 0.936 (moving part CD 0.120, F 0.33); at the physically
//! matching states CD 0 and F 1 exactly (the posed vertices round to the same f32 values);
//! axis error 0, pivot error 0, declared-range error π/2 at both ends. `--align rigid` is
//! misled by the different state-0 poses (ICP turns the prediction 0.49°, pivot error
//! becomes 0.0028), and `--normalize per-asset` normalises the closed and the open pose
//! differently (pivot error 0.055): both are properties of those protocols, not of the
//! assets.

use crate::compare::articulated::{Articulated, MovableJoint};
use crate::compare::frame::Frame;
use crate::compare::joint_error::{JointKind, JointLine};
use crate::compare::nearest::NearestIndex;
use crate::compare::sampling::sample_surface;
use glam::{DQuat, DVec3, Vec3};
use serde::Serialize;
use std::f64::consts::{PI, TAU};

const SEARCH_POINTS: usize = 2_000;
/// Points for the final choice between the search optimum and the declared-number candidates.
const REFINE_POINTS: usize = 20_000;
const GOLDEN_STEPS: usize = 40;

/// The mapping between one matched pair's conventions.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Correspondence {
    /// +1: the predicted value increases with the GT's; −1: it decreases (reversed convention).
    pub direction: f64,
    /// Predicted value showing the GT reference pose (`p0`).
    pub pred_value_at_gt_reference: f64,
    /// Predicted value showing the pose the GT has at GT value 0: `p0 − s·r·g0`. 0 when the
    /// zeros agree; the difference of the two zeros otherwise.
    pub zero_offset: f64,
    /// The residual part distance at `p0` (comparison frame, 20,000 points per side): near the
    /// sampling noise floor when the parts coincide there, large when no predicted value
    /// reproduces the GT pose.
    pub residual: f64,
    /// The GT's travel mapped into the prediction's convention, sorted (`None` without travel).
    pub gt_travel_in_pred_convention: Option<(f64, f64)>,
    /// The prediction's own declared travel.
    pub pred_travel: Option<(f64, f64)>,
    /// Both travels exist and their ends agree within `tolerance`.
    pub same_physical_travel: bool,
    /// The tolerance used for that and for "same as the protocol's states" (joint units).
    pub tolerance: f64,
}

fn unit(v: DVec3) -> DVec3 {
    v.normalize_or_zero()
}

/// Moves `points` (comparison frame) as joint `line` (comparison frame) moving by `delta`
/// (joint units; prismatic deltas are scaled by `scale` into the frame).
fn moved(points: &[Vec3], line: &JointLine, delta: f64, scale: f64) -> Vec<Vec3> {
    let a = unit(line.axis);
    if line.kind.is_rotational() {
        let r = DQuat::from_axis_angle(a, delta);
        points
            .iter()
            .map(|p| (line.origin + r * (p.as_dvec3() - line.origin)).as_vec3())
            .collect()
    } else {
        let t = a * delta * scale;
        points
            .iter()
            .map(|p| (p.as_dvec3() + t).as_vec3())
            .collect()
    }
}

/// Mean of the two directional mean nearest distances between `a` and the indexed set `b`.
fn objective(a: &[Vec3], b: &NearestIndex) -> f64 {
    let Ok(ia) = NearestIndex::new(a) else {
        return f64::INFINITY;
    };
    let mean = |d: Vec<f64>| d.iter().sum::<f64>() / d.len().max(1) as f64;
    0.5 * (mean(b.distances_from(&ia)) + mean(ia.distances_from(b)))
}

/// Minimises `f` over `[lo, hi]`: a grid of `n` values plus `extra`, then golden-section
/// refinement in the bracket around the best grid value.
fn minimise(f: &dyn Fn(f64) -> f64, lo: f64, hi: f64, n: usize, extra: f64) -> (f64, f64) {
    let step = (hi - lo) / (n - 1) as f64;
    let mut best = (extra, f(extra));
    let mut best_grid = (lo, f64::INFINITY);
    for i in 0..n {
        let x = lo + step * i as f64;
        let v = f(x);
        if v < best_grid.1 {
            best_grid = (x, v);
        }
    }
    if best_grid.1 < best.1 {
        best = best_grid;
    }
    let (mut a, mut b) = (best.0 - step, best.0 + step);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..GOLDEN_STEPS {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = f(d);
        }
    }
    for cand in [(c, fc), (d, fd)] {
        if cand.1 < best.1 {
            best = cand;
        }
    }
    best
}

/// The travel interval used for the physical map (continuous: a full turn from the reference).
fn travel(j: &MovableJoint, reference: f64) -> Option<(f64, f64)> {
    j.travel(reference)
}

#[allow(clippy::too_many_arguments)]
pub fn correspond(
    pred: &Articulated,
    pred_frame: &Frame,
    pj: &MovableJoint,
    gt: &Articulated,
    gt_frame: &Frame,
    gj: &MovableJoint,
    seed: u64,
) -> Option<Correspondence> {
    let p_line = pred_frame.joint(&pred.joint_line(&pred.reference, pj.index)?);
    let g_line = gt_frame.joint(&gt.joint_line(&gt.reference, gj.index)?);
    if p_line.kind.is_rotational() != g_line.kind.is_rotational() {
        return None;
    }
    let direction = if unit(p_line.axis).dot(unit(g_line.axis)) < 0.0 {
        -1.0
    } else {
        1.0
    };
    let (sp, sg) = (pred_frame.similarity.scale, gt_frame.similarity.scale);
    let ratio = if p_line.kind.is_rotational() {
        1.0
    } else {
        sg / sp
    };
    let p_ref = pred.reference.get(pj.index).copied()?;
    let g_ref = gt.reference.get(gj.index).copied()?;
    let gt_points = sample_surface(
        &gt_frame.mesh(&gt.links_mesh(&gt.reference, &gj.moving_links)),
        SEARCH_POINTS,
        seed,
    );
    let pred_points = sample_surface(
        &pred_frame.mesh(&pred.links_mesh(&pred.reference, &pj.moving_links)),
        SEARCH_POINTS,
        seed,
    );
    if gt_points.is_empty() || pred_points.is_empty() {
        return None;
    }
    let gt_index = NearestIndex::new(&gt_points).ok()?;
    let f = |q: f64| objective(&moved(&pred_points, &p_line, q - p_ref, sp), &gt_index);
    let pred_travel = travel(pj, p_ref);
    let (lo, hi, n) = if p_line.kind.is_rotational() {
        (p_ref - PI, p_ref + PI, 73)
    } else {
        let (l, h) = pred_travel.unwrap_or((p_ref, p_ref));
        let span = (h - l).max(0.05 / sp);
        (l - span, h + span, 41)
    };
    // Same pose at the two references (identical conventions): nothing can beat 0.
    let (searched, _) = if f(p_ref) == 0.0 {
        (p_ref, 0.0)
    } else {
        minimise(&f, lo, hi, n, p_ref)
    };
    let tolerance = if p_line.kind.is_rotational() {
        1e-2
    } else {
        1e-2 * 0.05 / sp
    };
    // The search is only as precise as 2,000 points allow (~1e-3 rad). Candidates from the
    // declared numbers (same zero; a GT travel end on a predicted travel end) within the
    // tolerance of the optimum are scored against it with 10× the points, and the best wins:
    // when the geometry cannot tell them apart, the exact convention offset is preferred.
    let mut candidates = vec![searched, p_ref];
    if let (Some((gl, gh)), Some((pl, ph))) = (travel(gj, g_ref), travel(pj, p_ref)) {
        for ge in [gl, gh] {
            for pe in [pl, ph] {
                candidates.push(pe - direction * ratio * (ge - g_ref));
            }
        }
    }
    let fine_gt = sample_surface(
        &gt_frame.mesh(&gt.links_mesh(&gt.reference, &gj.moving_links)),
        REFINE_POINTS,
        seed,
    );
    let fine_pred = sample_surface(
        &pred_frame.mesh(&pred.links_mesh(&pred.reference, &pj.moving_links)),
        REFINE_POINTS,
        seed,
    );
    let fine_index = NearestIndex::new(&fine_gt).ok()?;
    let fine = |q: f64| objective(&moved(&fine_pred, &p_line, q - p_ref, sp), &fine_index);
    let (mut p0, mut residual) = (searched, fine(searched));
    for c in candidates.into_iter().skip(1) {
        if (c - searched).abs() <= tolerance {
            let v = fine(c);
            if v <= residual {
                (p0, residual) = (c, v);
            }
        }
    }
    let map = |g: f64| p0 + direction * ratio * (g - g_ref);
    let gt_travel_in_pred = travel(gj, g_ref).map(|(a, b)| {
        let (x, y) = (map(a), map(b));
        (x.min(y), x.max(y))
    });
    let same = match (gt_travel_in_pred, pred_travel) {
        (Some((a, b)), Some((c, d))) => {
            if pj.kind == JointKind::Continuous {
                true
            } else {
                (a - c).abs() <= tolerance && (b - d).abs() <= tolerance
            }
        }
        _ => false,
    };
    Some(Correspondence {
        direction,
        pred_value_at_gt_reference: p0,
        zero_offset: p0 - direction * ratio * g_ref,
        residual,
        gt_travel_in_pred_convention: gt_travel_in_pred,
        pred_travel,
        same_physical_travel: same,
        tolerance,
    })
}

impl Correspondence {
    /// The predicted value showing the GT's pose at GT value `g`, given the GT reference `g_ref`
    /// and the unit ratio (see the module docs).
    pub fn map(&self, g: f64, g_ref: f64, ratio: f64) -> f64 {
        self.pred_value_at_gt_reference + self.direction * ratio * (g - g_ref)
    }
}

/// Wraps an angle difference into (−π, π] (for comparing rotational values modulo a turn).
pub fn angle_difference(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(TAU);
    if d > PI { d - TAU } else { d }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn golden_search_finds_a_parabola_minimum() {
        let f = |x: f64| (x - 0.3).powi(2) + 1.0;
        let (x, v) = minimise(&f, -1.0, 1.0, 21, 0.0);
        assert!((x - 0.3).abs() < 1e-6 && (v - 1.0).abs() < 1e-10);
        assert_eq!(minimise(&|x: f64| x.abs(), -1.0, 1.0, 4, 0.0), (0.0, 0.0));
    }

    #[test]
    fn angle_difference_wraps() {
        assert!((angle_difference(0.1, TAU - 0.1) - 0.2).abs() < 1e-12);
        assert!((angle_difference(-0.1, 0.1) + 0.2).abs() < 1e-12);
    }
}
