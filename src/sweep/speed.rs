//! How fast a surface point can move per unit of the swept joint: the bound
//! that turns a clearance (or a sampling step) into joint travel.
//!
//! A point below several joints that all follow the swept one (a mimic finger
//! on a mimic finger, a leader with a follower further down its chain) moves
//! with the sum of their motions, so the leader's own lever arm is not enough.

use glam::DVec3;

/// One joint on a point's path from the root that moves with the swept joint,
/// at the reference pose (world units).
#[derive(Clone, Copy, Debug)]
pub struct ChainJoint {
    /// A point on the joint axis (the joint frame's origin).
    pub origin: DVec3,
    /// Unit axis.
    pub axis: DVec3,
    pub rotational: bool,
    /// |mimic multiplier|: 1 for the swept joint itself.
    pub gain: f64,
}

/// Upper bound on the speed of point `p` (world units per unit of the swept
/// joint) anywhere in a sweep, for `chain` listed from the root down; `unit` is
/// one asset unit in world units and `span` bounds the swept joint's travel.
///
/// A revolute joint moves `p` at its distance from the joint's axis. Only the
/// lowest joint's distance is fixed for the whole sweep; for the others the
/// distance is bounded by the next joint origin's distance from the axis (fixed:
/// nothing between them moves) plus how far `p` can be from that origin, which
/// rotations about axes through the origins below do not change and prismatic
/// ones change by at most their travel.
pub fn point_speed(chain: &[ChainJoint], p: DVec3, unit: f64, span: f64) -> f64 {
    let mut speed = 0.0;
    // Bound on |p − origin of the joint below the current one| over the sweep.
    let mut below: Option<(DVec3, f64)> = None;
    for j in chain.iter().rev() {
        let travel = if j.rotational {
            0.0
        } else {
            j.gain * span * unit
        };
        let (arm, from_origin) = match below {
            None => (off_axis(p, j), (p - j.origin).length() + travel),
            Some((next, reach)) => (
                off_axis(next, j) + reach,
                (next - j.origin).length() + reach + travel,
            ),
        };
        speed += j.gain * if j.rotational { arm } else { unit };
        below = Some((j.origin, from_origin));
    }
    speed
}

fn off_axis(p: DVec3, j: &ChainJoint) -> f64 {
    let w = p - j.origin;
    (w - j.axis * w.dot(j.axis)).length()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn revolute(origin: [f64; 3], gain: f64) -> ChainJoint {
        ChainJoint {
            origin: DVec3::from(origin),
            axis: DVec3::Z,
            rotational: true,
            gain,
        }
    }

    #[test]
    fn one_hinge_moves_a_point_at_its_lever_arm() {
        let chain = [revolute([0.0, 0.0, 5.0], 1.0)];
        let p = DVec3::new(3.0, 4.0, -2.0);
        assert!((point_speed(&chain, p, 1.0, 1.0) - 5.0).abs() < 1e-12);
        let prismatic = ChainJoint {
            rotational: false,
            ..chain[0]
        };
        assert_eq!(point_speed(&[prismatic], p, 100.0, 1.0), 100.0);
    }

    #[test]
    fn chained_followers_add_their_motions() {
        // Two hinges along x, both following the sweep: a point at x = 2 moves at
        // up to 2 (about the first) + 1 (about the second), and a follower with
        // multiplier 2 counts twice.
        let p = DVec3::new(2.0, 0.0, 0.0);
        let chain = [revolute([0.0; 3], 1.0), revolute([1.0, 0.0, 0.0], 1.0)];
        assert!((point_speed(&chain, p, 1.0, 1.0) - 3.0).abs() < 1e-12);
        let doubled = [revolute([0.0; 3], 1.0), revolute([1.0, 0.0, 0.0], 2.0)];
        assert!((point_speed(&doubled, p, 1.0, 1.0) - 4.0).abs() < 1e-12);
        // The bound holds at every configuration: check it numerically.
        let pos = |q: f64| {
            let elbow = DVec3::new(q.cos(), q.sin(), 0.0);
            let a = q + 2.0 * q;
            elbow + DVec3::new(a.cos(), a.sin(), 0.0)
        };
        let bound = point_speed(&doubled, p, 1.0, 1.0);
        for i in 0..100 {
            let q = i as f64 * 0.06;
            let v = (pos(q + 1e-6) - pos(q)).length() / 1e-6;
            assert!(v <= bound + 1e-6, "speed {v} above bound {bound} at {q}");
        }
    }
}
