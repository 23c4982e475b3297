//! Matching the prediction's movable joints to the GT's by the geometry of the parts they move.
//!
//! Each movable joint is represented by the **swept centroid** of the surface it moves: the
//! area-weighted centroid of its moving links' surface, averaged over 5 values evenly spread
//! over the joint's travel (a full turn for continuous joints; the reference alone when the
//! joint has no travel), with every other joint at its reference, all in the comparison frame.
//! The cost of a pair is the distance between the two swept centroids, and the optimal
//! assignment (Hungarian, [`assign`]) minimises the summed cost.
//!
//! Why swept and not the centroid at the reference pose: the reference pose is a convention.
//! The same dishwasher door is closed at q = 0 in one file and open at q = 0 in another; its
//! reference centroids are far apart, while the centroids averaged over the travel coincide
//! whenever the two files describe the same physical motion.
//!
//! Every pair of the optimum is reported with its cost; joints left over on either side (the
//! two assets have different numbers of movable joints) are listed as unmatched.

use crate::compare::articulated::{Articulated, MovableJoint};
use crate::compare::frame::Frame;
use crate::compare::hungarian::assign;
use crate::compare::normalize::surface_centroid;
use glam::DVec3;
use serde::Serialize;

/// Values per joint used for the swept centroid.
const SWEEP_SAMPLES: usize = 5;

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct JointPair {
    /// Index into the prediction's [`Articulated::movable`].
    pub pred: usize,
    /// Index into the GT's [`Articulated::movable`].
    pub gt: usize,
    /// Distance between the swept centroids, in the comparison frame.
    pub cost: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Matching {
    pub pairs: Vec<JointPair>,
    pub unmatched_pred: Vec<usize>,
    pub unmatched_gt: Vec<usize>,
}

/// Swept centroid of the part `joint` moves (`None` when that part has no surface).
pub fn swept_centroid(asset: &Articulated, joint: &MovableJoint, frame: &Frame) -> Option<DVec3> {
    let reference = asset.reference.get(joint.index).copied().unwrap_or(0.0);
    let values: Vec<f64> = match joint.travel(reference) {
        Some((lo, hi)) => (0..SWEEP_SAMPLES)
            .map(|i| lo + (hi - lo) * i as f64 / (SWEEP_SAMPLES - 1) as f64)
            .collect(),
        None => vec![reference],
    };
    let mut sum = DVec3::ZERO;
    for v in &values {
        let mut q = asset.reference.clone();
        if let Some(slot) = q.get_mut(joint.index) {
            *slot = *v;
        }
        let mesh = frame.mesh(&asset.links_mesh(&q, &joint.moving_links));
        sum += surface_centroid(&mesh)?;
    }
    Some(sum / values.len() as f64)
}

/// The optimal matching of `pred`'s movable joints to `gt`'s. A joint whose part has no
/// surface is never matched (it is listed as unmatched).
pub fn match_joints(
    pred: &Articulated,
    pred_frame: &Frame,
    gt: &Articulated,
    gt_frame: &Frame,
) -> Matching {
    let centroids = |a: &Articulated, f: &Frame| -> Vec<(usize, DVec3)> {
        a.movable
            .iter()
            .enumerate()
            .filter_map(|(i, j)| Some((i, swept_centroid(a, j, f)?)))
            .collect()
    };
    let (p, g) = (centroids(pred, pred_frame), centroids(gt, gt_frame));
    let cost: Vec<Vec<f64>> = p
        .iter()
        .map(|(_, a)| g.iter().map(|(_, b)| a.distance(*b)).collect())
        .collect();
    let mut pairs = Vec::new();
    if !p.is_empty()
        && !g.is_empty()
        && let Some(a) = assign(&cost)
    {
        pairs = a
            .pairs
            .iter()
            .map(|&(r, c)| JointPair {
                pred: p[r].0,
                gt: g[c].0,
                cost: cost[r][c],
            })
            .collect();
    }
    let unmatched = |n: usize, used: &dyn Fn(usize) -> bool| -> Vec<usize> {
        (0..n).filter(|&i| !used(i)).collect()
    };
    Matching {
        unmatched_pred: unmatched(pred.movable.len(), &|i| pairs.iter().any(|x| x.pred == i)),
        unmatched_gt: unmatched(gt.movable.len(), &|i| pairs.iter().any(|x| x.gt == i)),
        pairs,
    }
}
