//! The asset as a rapier multibody: one rigid body per group of links welded by fixed
//! joints, a reduced-coordinate joint per revolute/prismatic/continuous joint, convex
//! colliders (see [`super::collider`]).
//!
//! Choices a simulator user needs to know, because they change what the dynamics see:
//! * Fixed joints are welded: the child's mass and colliders join its parent's body
//!   (MuJoCo and PyBullet do the same with fixed links).
//! * Colliders are convex: each collision element's hull when the hull stays close
//!   to the element's matter (1 % of the element's size, or 0.5 % of the asset's),
//!   else a VHACD convex decomposition ([`super::collider`]). `ColliderFit` says
//!   which, and how well it fits.
//! * Links with no mass at all get 1e-6 of the asset's mass (at least 1 g), because a
//!   massless body in a reduced-coordinate chain makes the mass matrix singular.
//! * rapier gives every angular DoF a default damping of 0.1; it is replaced by the
//!   URDF's `<dynamics damping>` (0 when absent), so an undamped pendulum stays undamped.

use super::inertial::LinkMass;
use super::mass::MassProperties;
use crate::model::urdf::{GeometryRole, JointType};
use crate::model::{Asset, Kinematics};
use glam::{DAffine3, DQuat, DVec3, Mat3, Vec3};
use rapier3d::prelude::*;
use serde::Serialize;
use std::collections::HashMap;

#[derive(Clone, Debug)]
pub struct BuildOptions {
    /// Leave the root free (a floating base) instead of fixed to the world.
    pub floating: bool,
    /// Let links joined by a joint collide (simulators turn these pairs off by default).
    pub all_pairs: bool,
    /// Natural frequency (Hz) and damping ratio of the holding position motors.
    pub motor_hz: f64,
    pub motor_damping_ratio: f64,
    pub decompose: super::collider::DecomposeOptions,
}

impl Default for BuildOptions {
    fn default() -> BuildOptions {
        BuildOptions {
            floating: false,
            all_pairs: false,
            motor_hz: 10.0,
            motor_damping_ratio: 1.0,
            decompose: Default::default(),
        }
    }
}

/// What the simulator sees of a link's collision geometry, and how well it fits.
#[derive(Clone, Debug, Serialize)]
pub struct ColliderFit {
    pub link: String,
    /// Convex colliders (parts) in all.
    pub colliders: usize,
    /// Collision elements (or visual ones, for a link without collision geometry).
    pub elements: usize,
    /// `convex-hull` when every element kept its single hull, `convex-decomposition`
    /// when at least one was decomposed (VHACD).
    pub method: &'static str,
    pub decomposed_elements: usize,
    /// Elements VHACD could not decompose (it panicked on them): they keep their hull.
    pub decompose_failed: usize,
    /// Solid volume / collider volume over the link's closed elements (1 for convex
    /// parts; 0.5 means the simulator sees twice the volume); null when no element
    /// is closed.
    pub volume_ratio: Option<f64>,
    /// m: the farthest sample of the colliders' surface from the geometry's matter
    /// (the inside of a closed element, the sheet of an open one): where the
    /// simulator sees matter that is not there.
    pub excess: Option<f64>,
    /// m: the farthest geometry vertex outside every collider (detail it does not see).
    pub missed: Option<f64>,
    /// max(excess, missed): a sampled two-sided Hausdorff distance.
    pub hausdorff: Option<f64>,
    /// Wall time of the link's decompositions (ms).
    pub decompose_ms: f64,
}

pub struct SimJoint {
    pub joint: usize,
    pub name: String,
    pub handle: MultibodyJointHandle,
    pub rotational: bool,
    pub axis: JointAxis,
    /// Index into the joint's spatial coordinates (3: angle about x; 0: travel along x).
    pub coord: usize,
    pub reference: f64,
    pub limits: Option<(f64, f64)>,
    pub effort: Option<f64>,
    pub velocity: Option<f64>,
    /// Follows another joint through a rapier DoF coupling (mimic).
    pub follower: bool,
    pub parent_body: usize,
    pub child_body: usize,
}

pub struct SimBody {
    pub handle: RigidBodyHandle,
    /// The link whose frame is the body frame; welded links ride along.
    pub link: usize,
    pub links: Vec<usize>,
    pub mass: f64,
    /// Centre of mass in the body frame.
    pub com: DVec3,
}

pub struct SimModel {
    pub world: PhysicsWorld,
    pub bodies: Vec<SimBody>,
    /// Per URDF joint index; `None` for fixed (welded) and unsupported joints.
    pub joints: Vec<Option<SimJoint>>,
    pub collider_body: HashMap<ColliderHandle, usize>,
    /// The link whose geometry a collider is.
    pub collider_link: HashMap<ColliderHandle, usize>,
    pub fits: Vec<ColliderFit>,
    /// Joints that could not become multibody joints (floating, planar, zero axis), welded.
    pub welded_unsupported: Vec<String>,
    pub link_names: Vec<String>,
    /// Bounding-box diagonal of the asset at the reference pose (m).
    pub diagonal: f64,
    pub gravity: f64,
}

/// Builds the multibody with every joint at `q` (per joint index, followers resolved).
pub fn build(
    asset: &Asset,
    kin: &Kinematics,
    masses: &[LinkMass],
    q: &[f64],
    options: &BuildOptions,
) -> SimModel {
    let robot = asset
        .robot
        .as_ref()
        .expect("a kinematic tree implies a robot");
    let poses = kin.link_poses(q);
    let n = kin.link_names.len();
    // carrier[l] = (body index, pose of link l in that body's frame).
    let mut carrier: Vec<Option<(usize, DAffine3)>> = vec![None; n];
    let mut body_links: Vec<usize> = Vec::new();
    let mut welded_unsupported = Vec::new();
    for &r in &kin.roots {
        carrier[r] = Some((body_links.len(), DAffine3::IDENTITY));
        body_links.push(r);
    }
    for &ji in &kin.order {
        let Some(j) = &kin.joints[ji] else { continue };
        let Some((pb, pp)) = carrier[j.parent] else {
            continue;
        };
        let movable = j.kind.is_single_dof() && j.axis.is_some();
        if movable {
            carrier[j.child] = Some((body_links.len(), DAffine3::IDENTITY));
            body_links.push(j.child);
        } else {
            if j.kind != JointType::Fixed {
                welded_unsupported.push(j.name.clone());
            }
            carrier[j.child] = Some((pb, pp * j.origin * Kinematics::motion(j, q[ji])));
        }
    }
    let total_mass: f64 = masses.iter().map(|m| m.props.mass).sum();
    let floor_mass = (total_mass * 1e-6).max(1e-3);
    let diagonal = asset_diagonal(asset, &poses, masses).max(1e-3);

    let mut world = PhysicsWorld::new();
    let mut bodies = Vec::new();
    for (bi, &link) in body_links.iter().enumerate() {
        let links: Vec<usize> = (0..n)
            .filter(|&l| carrier[l].is_some_and(|(b, _)| b == bi))
            .collect();
        let parts: Vec<MassProperties> = links
            .iter()
            .map(|&l| masses[l].props.transformed(&carrier[l].unwrap().1))
            .collect();
        let mut mp = MassProperties::combine(&parts);
        if mp.mass <= 0.0 || mp.principal_moments()[0] <= 0.0 {
            // Mass-less (or with a degenerate tensor): a small sphere of the floor mass
            // at the body origin, so the chain stays solvable.
            let r = 0.01 * diagonal;
            mp = MassProperties::combine(&[
                mp,
                MassProperties {
                    mass: floor_mass,
                    com: mp.com,
                    inertia: glam::DMat3::from_diagonal(DVec3::splat(0.4 * floor_mass * r * r)),
                },
            ]);
        }
        let is_root = kin.roots.contains(&link);
        let builder = if is_root && !options.floating {
            RigidBodyBuilder::fixed()
        } else {
            RigidBodyBuilder::dynamic()
        };
        let pose = poses[link].unwrap_or(DAffine3::IDENTITY);
        let handle = world.insert_body(
            builder
                .pose(to_pose(&pose))
                .additional_mass_properties(
                    rapier3d::parry::mass_properties::MassProperties::with_inertia_matrix(
                        mp.com.as_vec3(),
                        mp.mass as f32,
                        Mat3::from_cols(
                            mp.inertia.x_axis.as_vec3(),
                            mp.inertia.y_axis.as_vec3(),
                            mp.inertia.z_axis.as_vec3(),
                        ),
                    ),
                )
                .can_sleep(false),
        );
        bodies.push(SimBody {
            handle,
            link,
            links,
            mass: mp.mass,
            com: mp.com,
        });
    }

    let mut collider_body = HashMap::new();
    let mut collider_link = HashMap::new();
    let mut fits = Vec::new();
    for (bi, b) in bodies.iter().enumerate() {
        for &l in &b.links {
            let pose_in_body = carrier[l].unwrap().1;
            let (mut count, mut elements, mut decomposed, mut failed) = (0, 0, 0, 0);
            let (mut solid, mut closed_collider_volume) = (0.0, 0.0);
            let (mut excess, mut missed): (Option<f64>, Option<f64>) = (None, None);
            let mut decompose_seconds = 0.0;
            let role = if asset
                .link_geometry(l, GeometryRole::Collision)
                .next()
                .is_some()
            {
                GeometryRole::Collision
            } else {
                GeometryRole::Visual
            };
            for g in asset.link_geometry(l, role) {
                let Some(m) = &g.mesh else { continue };
                let points: Vec<Vec3> = m
                    .vertices
                    .iter()
                    .map(|v| pose_in_body.transform_point3(v.as_dvec3()).as_vec3())
                    .collect();
                let Some(fit) =
                    super::collider::fit(&points, &m.triangles, diagonal, &options.decompose)
                else {
                    continue;
                };
                elements += 1;
                decomposed += usize::from(fit.decomposed);
                failed += usize::from(fit.decompose_failed);
                decompose_seconds += fit.decompose_seconds;
                if let Some(v) = fit.solid_volume {
                    solid += v;
                    closed_collider_volume += fit.volume;
                }
                let max = |a: Option<f64>, b: Option<f64>| match (a, b) {
                    (Some(x), Some(y)) => Some(x.max(y)),
                    (x, y) => x.or(y),
                };
                excess = max(excess, fit.excess);
                missed = max(missed, fit.missed);
                for shape in fit.shapes {
                    let h = world.insert_collider(
                        ColliderBuilder::new(shape).density(0.0).friction(0.5),
                        Some(b.handle),
                    );
                    collider_body.insert(h, bi);
                    collider_link.insert(h, l);
                    count += 1;
                }
            }
            if count > 0 {
                fits.push(ColliderFit {
                    link: kin.link_names[l].clone(),
                    colliders: count,
                    elements,
                    method: if decomposed > 0 {
                        "convex-decomposition"
                    } else {
                        "convex-hull"
                    },
                    decomposed_elements: decomposed,
                    decompose_failed: failed,
                    volume_ratio: (closed_collider_volume > 0.0)
                        .then(|| solid / closed_collider_volume),
                    excess,
                    missed,
                    hausdorff: match (excess, missed) {
                        (Some(e), Some(m)) => Some(e.max(m)),
                        (e, m) => e.or(m),
                    },
                    decompose_ms: (decompose_seconds * 1e6).round() / 1e3,
                });
            }
        }
    }

    let body_of_link = |l: usize| carrier[l].map(|(b, _)| b);
    let mut joints: Vec<Option<SimJoint>> = (0..kin.joints.len()).map(|_| None).collect();
    let omega = std::f64::consts::TAU * options.motor_hz;
    let (stiffness, damping) = (omega * omega, 2.0 * options.motor_damping_ratio * omega);
    for &ji in &kin.order {
        let Some(j) = &kin.joints[ji] else { continue };
        let (Some(axis), true) = (j.axis, j.kind.is_single_dof()) else {
            continue;
        };
        let (Some(pb), Some(cb)) = (body_of_link(j.parent), body_of_link(j.child)) else {
            continue;
        };
        let rotational = j.kind.is_rotational();
        let along = DQuat::from_rotation_arc(DVec3::X, axis);
        let frame1 = carrier[j.parent].unwrap().1 * j.origin * DAffine3::from_quat(along);
        let frame2 = DAffine3::from_quat(along);
        let (locked, jaxis, coord) = if rotational {
            (JointAxesMask::LOCKED_REVOLUTE_AXES, JointAxis::AngX, 3)
        } else {
            (JointAxesMask::LOCKED_PRISMATIC_AXES, JointAxis::LinX, 0)
        };
        let urdf_joint = &robot.joints[ji];
        let limit = urdf_joint.limit.as_ref();
        let effort = limit
            .and_then(|l| l.effort)
            .filter(|e| e.is_finite() && *e > 0.0);
        let follower = j.mimic.is_some();
        let mut builder = GenericJointBuilder::new(locked)
            .local_frame1(to_pose(&frame1))
            .local_frame2(to_pose(&frame2))
            .contacts_enabled(options.all_pairs);
        let limits = j.limits.filter(|_| j.kind != JointType::Continuous);
        if let Some((lo, hi)) = limits {
            builder = builder.limits(jaxis, [lo as f32, hi as f32]);
        }
        if !follower {
            builder = builder
                .motor_position(jaxis, q[ji] as f32, stiffness as f32, damping as f32)
                .motor_max_force(jaxis, effort.map_or(f32::MAX, |e| e as f32));
        }
        let Some(handle) =
            world.insert_multibody_joint(bodies[pb].handle, bodies[cb].handle, builder.build())
        else {
            continue;
        };
        joints[ji] = Some(SimJoint {
            joint: ji,
            name: j.name.clone(),
            handle,
            rotational,
            axis: jaxis,
            coord,
            reference: q[ji],
            limits,
            effort,
            velocity: limit
                .and_then(|l| l.velocity)
                .filter(|v| v.is_finite() && *v > 0.0),
            follower,
            parent_body: pb,
            child_body: cb,
        });
    }
    let mut model = SimModel {
        world,
        bodies,
        joints,
        collider_body,
        collider_link,
        fits,
        welded_unsupported,
        link_names: kin.link_names.clone(),
        diagonal,
        gravity: super::hold::GRAVITY,
    };
    model.world.gravity = Vec3::new(0.0, 0.0, -super::hold::GRAVITY as f32);
    model.world.integration_parameters.dt = 1.0 / 240.0;
    model.initialise(robot, kin);
    model
}

impl SimModel {
    /// Collapses fixed roots to zero DoFs, moves every joint to its start value, sets
    /// the URDF's damping and dry friction, and couples mimic followers.
    fn initialise(&mut self, robot: &crate::model::urdf::Robot, kin: &Kinematics) {
        let w = &mut self.world;
        let handles: Vec<MultibodyJointHandle> =
            self.joints.iter().flatten().map(|j| j.handle).collect();
        for &h in &handles {
            if let Some((mb, _)) = w.multibody_joints.get_mut(h) {
                mb.forward_kinematics(&w.bodies, true);
            }
        }
        for j in self.joints.iter().flatten() {
            let Some((mb, link_id)) = w.multibody_joints.get_mut(j.handle) else {
                continue;
            };
            let dof = mb.link(link_id).map(|l| l.assembly_id()).unwrap_or(0);
            let mut disp = vec![0.0f32; mb.ndofs()];
            if let Some(d) = disp.get_mut(dof) {
                *d = j.reference as f32;
            }
            mb.apply_displacements(&disp);
            let dynamics = robot.joints[j.joint].dynamics.unwrap_or_default();
            if let Some(d) = mb.damping_mut().get_mut(dof) {
                *d = dynamics.damping.max(0.0) as f32;
            }
            if let Some(f) = mb.frictions_mut().get_mut(dof) {
                *f = dynamics.friction.max(0.0) as f32;
            }
        }
        for j in self.joints.iter().flatten().filter(|j| j.follower) {
            let Some((leader, m, o)) = kin.joints[j.joint].as_ref().and_then(|k| k.mimic) else {
                continue;
            };
            let Some(lead) = self.joints[leader].as_ref() else {
                continue;
            };
            let (Some((_, l1)), Some((_, l2))) = (
                w.multibody_joints.get(lead.handle),
                w.multibody_joints.get(j.handle),
            ) else {
                continue;
            };
            let coupling = rapier3d::dynamics::MultibodyDofCoupling {
                link1: l1,
                dof1: 0,
                axis1: lead.coord,
                link2: l2,
                dof2: 0,
                axis2: j.coord,
                coeff: m as f32,
                offset: o as f32,
            };
            if let Some((mb, _)) = w.multibody_joints.get_mut(j.handle) {
                mb.add_dof_coupling(coupling);
            }
        }
        for &h in &handles {
            if let Some((mb, _)) = w.multibody_joints.get_mut(h) {
                mb.forward_kinematics(&w.bodies, false);
                mb.update_rigid_bodies(&mut w.bodies, true);
            }
        }
        // Bodies posed by hand start asleep in rapier's islands: a held asset would
        // then never be stepped at all.
        w.wake_up_all(true);
    }

    /// Every simulated joint's value (rad or m), by joint index (NaN elsewhere).
    pub fn joint_values(&self) -> Vec<f64> {
        self.joints
            .iter()
            .map(|j| {
                j.as_ref()
                    .and_then(|j| {
                        let (mb, id) = self.world.multibody_joints.get(j.handle)?;
                        Some(mb.link(id)?.joint().coords()[j.coord] as f64)
                    })
                    .unwrap_or(f64::NAN)
            })
            .collect()
    }

    /// Turns the holding motor of joint `ji` on (at `target`) or off.
    pub fn set_motor(&mut self, ji: usize, target: Option<f64>, hz: f64, ratio: f64) {
        let Some(j) = self.joints.get(ji).and_then(|j| j.as_ref()) else {
            return;
        };
        let Some((mb, id)) = self.world.multibody_joints.get_mut(j.handle) else {
            return;
        };
        let Some(link) = mb.link_mut(id) else { return };
        let omega = std::f64::consts::TAU * hz;
        let data = &mut link.joint.data;
        match target {
            Some(t) => {
                data.set_motor_position(
                    j.axis,
                    t as f32,
                    (omega * omega) as f32,
                    (2.0 * ratio * omega) as f32,
                );
                data.set_motor_max_force(j.axis, j.effort.map_or(f32::MAX, |e| e as f32));
            }
            None => {
                data.set_motor_position(j.axis, 0.0, 0.0, 0.0);
                data.set_motor_max_force(j.axis, 0.0);
            }
        }
    }

    /// Kinetic plus gravitational potential energy (J), z = 0 as the datum. The
    /// centre of mass comes from the body pose and our own mass properties: rapier
    /// fills in its world-frame centre of mass only during a step, so before the first
    /// step it would read the body origin.
    pub fn energy(&self) -> f64 {
        self.bodies
            .iter()
            .filter_map(|b| Some((b, self.world.bodies.get(b.handle)?)))
            .filter(|(_, rb)| rb.is_dynamic())
            .map(|(b, rb)| {
                let com = rb.position().transform_point(b.com.as_vec3());
                rb.kinetic_energy() as f64 + b.mass * self.gravity * com.z as f64
            })
            .sum()
    }
}

fn to_pose(t: &DAffine3) -> Pose {
    let (_, r, tr) = t.to_scale_rotation_translation();
    Pose::from_parts(tr.as_vec3(), r.normalize().as_quat())
}

/// Over the geometry, the link origins and the centres of mass (an arm described by
/// inertials alone still has a size).
fn asset_diagonal(asset: &Asset, poses: &[Option<DAffine3>], masses: &[LinkMass]) -> f64 {
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    for (l, p) in poses.iter().enumerate() {
        let Some(p) = p else { continue };
        for c in [
            DVec3::ZERO,
            masses.get(l).map_or(DVec3::ZERO, |m| m.props.com),
        ] {
            let w = p.transform_point3(c);
            lo = lo.min(w);
            hi = hi.max(w);
        }
    }
    if let Some((a, b)) = asset.posed_bounds(poses) {
        lo = lo.min(a);
        hi = hi.max(b);
    }
    if lo.x.is_finite() {
        (hi - lo).length()
    } else {
        0.0
    }
}
