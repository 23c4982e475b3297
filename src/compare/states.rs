//! The joint states a comparison is evaluated at.
//!
//! The protocol (FreeArt3D, followed by Sketch2Arti §7: "six joint configurations uniformly
//! sampled between the rest pose and the maximum articulation"): K states, state k puts every
//! matched joint at `reference + (far − reference) · k/(K−1)`, where `reference` is the
//! joint's reference value (0 clamped into its limits) and `far` is the declared limit
//! farther from it. All matched joints move together; every other joint stays at its
//! reference. Each asset is sampled **in its own convention** (its own reference and limits),
//! which is what "generate the articulated meshes using the predicted joint parameters" means.
//!
//! * Continuous joints turn a full turn: `reference + 2π · k/K` (K distinct states; k = K
//!   would repeat state 0).
//! * A joint without usable limits (revolute or prismatic with no `<limit>`, or lower = upper)
//!   stays at its reference in every state.
//! * K = 1 is the reference state alone.
//!
//! Consequence worth knowing: two assets whose conventions differ (a different zero, or a
//! range traversed the other way) are sampled at *different physical poses* by this
//! protocol even when they are the same object. [`crate::compare::correspondence`] measures
//! that and evaluates the physically matching states as well.

use crate::compare::articulated::MovableJoint;
use crate::compare::joint_error::JointKind;
use std::f64::consts::TAU;

/// The values one joint takes over the K states.
pub fn protocol_values(joint: &MovableJoint, reference: f64, k: usize) -> Vec<f64> {
    let k = k.max(1);
    if joint.kind == JointKind::Continuous {
        return (0..k)
            .map(|i| reference + TAU * i as f64 / k as f64)
            .collect();
    }
    let Some((lo, hi)) = joint.travel(reference) else {
        return vec![reference; k];
    };
    let far = if hi - reference >= reference - lo {
        hi
    } else {
        lo
    };
    if k == 1 {
        return vec![reference];
    }
    (0..k)
        .map(|i| {
            if i == k - 1 {
                far // exactly the limit, not a rounded approach to it
            } else {
                reference + (far - reference) * (i as f64 / (k - 1) as f64)
            }
        })
        .collect()
}

/// Full joint vectors for K states: `base` with `schedule[(joint index, values)]` applied.
pub fn joint_vectors(base: &[f64], schedule: &[(usize, Vec<f64>)], k: usize) -> Vec<Vec<f64>> {
    (0..k.max(1))
        .map(|s| {
            let mut q = base.to_vec();
            for (ji, values) in schedule {
                if let (Some(slot), Some(v)) = (q.get_mut(*ji), values.get(s)) {
                    *slot = *v;
                }
            }
            q
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn joint(kind: JointKind, limits: Option<(f64, f64)>) -> MovableJoint {
        MovableJoint {
            index: 0,
            name: "j".into(),
            kind,
            limits,
            moving_links: vec![1],
        }
    }

    #[test]
    fn from_reference_to_the_far_limit() {
        let j = joint(JointKind::Revolute, Some((0.0, 1.0)));
        assert_eq!(
            protocol_values(&j, 0.0, 6),
            vec![0.0, 0.2, 0.4, 0.6, 0.8, 1.0]
        );
        // A range below zero: the reference is the upper limit, states run downwards.
        let j = joint(JointKind::Revolute, Some((-1.5, 0.0)));
        assert_eq!(protocol_values(&j, 0.0, 4), vec![0.0, -0.5, -1.0, -1.5]);
        assert_eq!(protocol_values(&j, 0.0, 1), vec![0.0]);
        let fixed = joint(JointKind::Prismatic, Some((0.3, 0.3)));
        assert_eq!(protocol_values(&fixed, 0.3, 3), vec![0.3; 3]);
        let free = joint(JointKind::Prismatic, None);
        assert_eq!(protocol_values(&free, 0.0, 2), vec![0.0; 2]);
    }

    #[test]
    fn continuous_turns_a_full_turn_without_repeating() {
        let j = joint(JointKind::Continuous, None);
        let v = protocol_values(&j, 0.5, 4);
        assert_eq!(v.len(), 4);
        assert!((v[1] - 0.5 - TAU / 4.0).abs() < 1e-15 && (v[3] - 0.5 - 0.75 * TAU).abs() < 1e-15);
    }

    #[test]
    fn vectors_apply_the_schedule() {
        let q = joint_vectors(&[9.0, 9.0, 9.0], &[(2, vec![0.0, 1.0])], 2);
        assert_eq!(q, vec![vec![9.0, 9.0, 0.0], vec![9.0, 9.0, 1.0]]);
    }
}
