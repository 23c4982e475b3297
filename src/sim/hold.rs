//! Hold: the static joint torques (forces, for prismatic joints) that keep a pose
//! against gravity, by the backward pass of recursive Newton–Euler with every
//! velocity and acceleration zero. Exact, not simulated.

use super::mass::MassProperties;
use crate::model::Kinematics;
use crate::model::urdf::JointType;
use glam::DVec3;
use serde::Serialize;

/// m/s², along −z (URDF is z-up).
pub const GRAVITY: f64 = 9.81;

#[derive(Clone, Debug, Serialize)]
pub struct Hold {
    pub joint: String,
    /// The torque (N·m) or force (N) the actuator must apply along the joint axis;
    /// signed, in the joint's positive sense.
    pub required: f64,
    /// The declared `effort`, when there is one.
    pub effort: Option<f64>,
    /// `None` when no effort is declared.
    pub ok: Option<bool>,
}

/// Static torques at joint values `q` (per joint index, followers resolved) for
/// links with mass properties `masses` (link frame), gravity `g` (world frame).
/// Fixed joints carry load but need no actuator, so they are left out.
pub fn static_torques(
    kin: &Kinematics,
    masses: &[MassProperties],
    q: &[f64],
    g: DVec3,
    efforts: &[Option<f64>],
) -> Vec<Hold> {
    let poses = kin.link_poses(q);
    let n = kin.link_names.len();
    // Backward pass: subtree mass and first moment (Σ m·c, world frame) per link.
    let mut mass = vec![0.0; n];
    let mut moment = vec![DVec3::ZERO; n];
    for l in 0..n {
        if let (Some(p), Some(mp)) = (poses[l], masses.get(l)) {
            mass[l] = mp.mass;
            moment[l] = p.transform_point3(mp.com) * mp.mass;
        }
    }
    for &ji in kin.order.iter().rev() {
        let Some(j) = &kin.joints[ji] else { continue };
        mass[j.parent] += mass[j.child];
        moment[j.parent] = moment[j.parent] + moment[j.child];
    }
    let mut out = Vec::new();
    for &ji in &kin.order {
        let Some(j) = &kin.joints[ji] else { continue };
        let (Some(axis), Some(parent)) = (j.axis, poses[j.parent]) else {
            continue;
        };
        if !j.kind.is_single_dof() {
            continue;
        }
        let frame = parent * j.origin;
        let a = frame.matrix3 * axis;
        let p = frame.translation;
        // Gravity's wrench on the child's subtree about the joint point.
        let force = g * mass[j.child];
        let torque = (moment[j.child] - p * mass[j.child]).cross(g);
        let load = match j.kind {
            JointType::Prismatic => a.dot(force),
            _ => a.dot(torque),
        };
        let required = -load;
        let effort = efforts.get(ji).copied().flatten();
        let ok = effort.map(|e| required.abs() <= e.abs() * (1.0 + 1e-9) + 1e-12);
        out.push(Hold {
            joint: j.name.clone(),
            required,
            effort,
            ok,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::urdf::parse;
    use glam::DMat3;

    /// A two-link planar arm in the x–z plane: shoulder and elbow about −y so that
    /// positive angles lift the arm. Link i has length L_i and its centre of mass at r_i
    /// along it. Closed form: τ2 = m2 g r2 cos(q1 + q2),
    /// τ1 = m1 g r1 cos q1 + m2 g (L1 cos q1 + r2 cos(q1 + q2)).
    #[test]
    fn two_link_arm_matches_the_closed_form_at_three_poses() {
        let (l1, r1, m1, r2, m2) = (0.7, 0.3, 2.5, 0.25, 1.2);
        let text = format!(
            r#"<robot name="arm"><link name="base"/><link name="upper"/><link name="fore"/>
            <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
              <axis xyz="0 -1 0"/><limit lower="-3" upper="3" effort="100" velocity="1"/></joint>
            <joint name="elbow" type="revolute"><parent link="upper"/><child link="fore"/>
              <origin xyz="{l1} 0 0"/><axis xyz="0 -1 0"/><limit lower="-3" upper="3" effort="3" velocity="1"/></joint></robot>"#
        );
        let kin = Kinematics::build(&parse(&text).0.unwrap());
        let point = |m: f64, x: f64| MassProperties {
            mass: m,
            com: DVec3::new(x, 0.0, 0.0),
            inertia: DMat3::from_diagonal(DVec3::splat(0.01)),
        };
        let masses = [MassProperties::ZERO, point(m1, r1), point(m2, r2)];
        let g = DVec3::new(0.0, 0.0, -GRAVITY);
        for (q1, q2) in [(0.0, 0.0), (0.6, -1.1), (-2.2, 0.4)] {
            let h = static_torques(&kin, &masses, &[q1, q2], g, &[Some(100.0), Some(3.0)]);
            let t2 = m2 * GRAVITY * r2 * (q1 + q2).cos();
            let t1 = m1 * GRAVITY * r1 * q1.cos()
                + m2 * GRAVITY * (l1 * q1.cos() + r2 * (q1 + q2).cos());
            assert!(
                (h[0].required - t1).abs() <= 1e-9 * t1.abs().max(1.0),
                "{h:?} vs {t1}"
            );
            assert!(
                (h[1].required - t2).abs() <= 1e-9 * t2.abs().max(1.0),
                "{h:?} vs {t2}"
            );
            assert_eq!(h[1].ok, Some(t2.abs() <= 3.0));
        }
    }

    #[test]
    fn a_prismatic_lift_holds_the_weight_it_carries() {
        let text = r#"<robot name="lift"><link name="base"/><link name="carriage"/>
            <joint name="lift" type="prismatic"><parent link="base"/><child link="carriage"/>
              <origin rpy="0 0.5235987755982988 0"/><axis xyz="0 0 1"/>
              <limit lower="0" upper="1" effort="10" velocity="1"/></joint></robot>"#;
        let kin = Kinematics::build(&parse(text).0.unwrap());
        let m = MassProperties {
            mass: 4.0,
            com: DVec3::new(0.1, 0.2, 0.3),
            inertia: DMat3::IDENTITY,
        };
        let h = static_torques(
            &kin,
            &[MassProperties::ZERO, m],
            &[0.5],
            DVec3::new(0.0, 0.0, -GRAVITY),
            &[Some(10.0)],
        );
        // The axis is tilted 30° from vertical: the actuator carries m g cos 30°.
        let want = 4.0 * GRAVITY * (std::f64::consts::PI / 6.0).cos();
        assert!((h[0].required - want).abs() < 1e-9, "{h:?}");
        assert_eq!(h[0].ok, Some(false));
    }
}
