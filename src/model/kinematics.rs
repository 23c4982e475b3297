//! The kinematic tree and forward kinematics.
//!
//! Built leniently: joints that name unknown links, second parents and cycles are
//! left out (the structure checks report them), so FK still poses every link that
//! hangs off a root. Values are per joint index; fixed joints ignore theirs and
//! mimic followers take `multiplier * leader + offset`.

use super::urdf::{JointType, Robot};
use glam::{DAffine3, DVec3};
use std::collections::HashMap;

#[derive(Clone, Debug)]
pub struct KinJoint {
    pub name: String,
    pub kind: JointType,
    pub parent: usize,
    pub child: usize,
    pub origin: DAffine3,
    /// Unit axis; `None` when the declared axis is zero or non-finite (the joint
    /// then does not move).
    pub axis: Option<DVec3>,
    /// Declared limits when usable for motion (finite and lower <= upper).
    pub limits: Option<(f64, f64)>,
    /// `(leader joint, multiplier, offset)` after following mimic chains to a joint
    /// that is not itself a follower.
    pub mimic: Option<(usize, f64, f64)>,
}

#[derive(Clone, Debug)]
pub struct Kinematics {
    pub link_names: Vec<String>,
    pub link_index: HashMap<String, usize>,
    pub joint_index: HashMap<String, usize>,
    /// Joints in robot order; `None` where the joint could not join the tree.
    pub joints: Vec<Option<KinJoint>>,
    pub parent_joint: Vec<Option<usize>>,
    pub child_joints: Vec<Vec<usize>>,
    pub roots: Vec<usize>,
    /// Tree joints, parents before children.
    pub order: Vec<usize>,
    /// Per joint, the joints that mimic it ([`Kinematics::followers`]).
    followers: Vec<Vec<usize>>,
}

impl Kinematics {
    pub fn build(robot: &Robot) -> Kinematics {
        let mut link_index = HashMap::new();
        for (i, l) in robot.links.iter().enumerate() {
            link_index.entry(l.name.clone()).or_insert(i);
        }
        let mut joint_index = HashMap::new();
        for (i, j) in robot.joints.iter().enumerate() {
            joint_index.entry(j.name.clone()).or_insert(i);
        }
        let n = robot.links.len();
        let mut parent_joint: Vec<Option<usize>> = vec![None; n];
        let mut child_joints = vec![Vec::new(); n];
        let mut joints: Vec<Option<KinJoint>> = Vec::with_capacity(robot.joints.len());
        for (ji, j) in robot.joints.iter().enumerate() {
            let ends = j
                .parent
                .as_ref()
                .and_then(|p| link_index.get(p))
                .zip(j.child.as_ref().and_then(|c| link_index.get(c)));
            let Some((&p, &c)) = ends else {
                joints.push(None);
                continue;
            };
            let first_index = joint_index.get(&j.name) == Some(&ji);
            if p == c || parent_joint[c].is_some() || !first_index {
                joints.push(None);
                continue;
            }
            parent_joint[c] = Some(ji);
            child_joints[p].push(ji);
            let limits = j
                .declared_limits()
                .filter(|(l, u)| l.is_finite() && u.is_finite() && l <= u);
            joints.push(Some(KinJoint {
                name: j.name.clone(),
                kind: j.kind.clone(),
                parent: p,
                child: c,
                origin: j.origin.to_affine(),
                axis: j.unit_axis(),
                limits,
                mimic: None,
            }));
        }
        let roots: Vec<usize> = (0..n).filter(|&l| parent_joint[l].is_none()).collect();
        let mut order = Vec::new();
        let mut stack: Vec<usize> = roots.iter().rev().copied().collect();
        while let Some(l) = stack.pop() {
            for &ji in child_joints[l].iter().rev() {
                order.push(ji);
                if let Some(j) = &joints[ji] {
                    stack.push(j.child);
                }
            }
        }
        // Joints on a cycle are never reached from a root: drop them from the tree.
        let mut reached = vec![false; joints.len()];
        for &ji in &order {
            reached[ji] = true;
        }
        for (ji, j) in joints.iter_mut().enumerate() {
            if j.is_some() && !reached[ji] {
                *j = None;
            }
        }
        // The traversal above pushed children in reverse; restore parent-first order
        // within siblings for readable output while keeping parents first.
        let mut kin = Kinematics {
            link_names: robot.links.iter().map(|l| l.name.clone()).collect(),
            link_index,
            joint_index,
            joints,
            parent_joint,
            child_joints,
            roots,
            order,
            followers: Vec::new(),
        };
        kin.resolve_mimics(robot);
        // Asked once per joint by every sweep: a scan of all joints each time made a
        // wide tree's sweep quadratic.
        kin.followers = vec![Vec::new(); kin.joints.len()];
        for ji in 0..kin.joints.len() {
            if let Some((leader, ..)) = kin.joints[ji].as_ref().and_then(|j| j.mimic)
                && let Some(f) = kin.followers.get_mut(leader)
            {
                f.push(ji);
            }
        }
        kin
    }

    fn resolve_mimics(&mut self, robot: &Robot) {
        let direct: Vec<Option<(usize, f64, f64)>> = robot
            .joints
            .iter()
            .map(|j| {
                let m = j.mimic.as_ref()?;
                let leader = *self.joint_index.get(&m.joint)?;
                Some((leader, m.multiplier, m.offset))
            })
            .collect();
        // What each follower finally follows, composed along its chain
        // (q_j = m1 * (m2 * q_l + o2) + o1). Each joint is resolved once, from its
        // leader's resolution, so long mimic chains cost linear time; a chain that
        // runs into a loop leaves every joint on it where it is.
        #[derive(Clone, Copy)]
        enum Final {
            Pending,
            Walking,
            Follows(Option<(usize, f64, f64)>),
        }
        /// What the joint just below on the stack follows through its leader.
        enum Leader {
            Independent(usize),
            Follows((usize, f64, f64)),
            Broken,
        }
        let n = robot.joints.len();
        let mut fin = vec![Final::Pending; n];
        let mut stack = Vec::new();
        for start in 0..n {
            let mut cur = start;
            let mut leader = loop {
                match (fin[cur], direct[cur]) {
                    (Final::Follows(Some(r)), _) => break Leader::Follows(r),
                    (Final::Follows(None), _) | (Final::Walking, _) => break Leader::Broken,
                    (Final::Pending, None) => break Leader::Independent(cur),
                    (Final::Pending, Some((next, ..))) => {
                        crate::work::steps(1);
                        fin[cur] = Final::Walking;
                        stack.push(cur);
                        cur = next;
                    }
                }
            };
            while let Some(j) = stack.pop() {
                let (_, m, o) = direct[j].expect("only followers are stacked");
                let resolved = match leader {
                    Leader::Broken => None, // on or behind a loop
                    Leader::Independent(l) => Some((l, m, o)),
                    Leader::Follows((root, m2, o2)) => Some((root, m * m2, m * o2 + o)),
                };
                fin[j] = Final::Follows(resolved);
                leader = resolved.map_or(Leader::Broken, Leader::Follows);
            }
        }
        for (ji, f) in fin.into_iter().enumerate() {
            let resolved = match f {
                Final::Follows(r) => r,
                _ => None,
            };
            if let Some(Some(j)) = self.joints.get_mut(ji) {
                j.mimic = resolved.filter(|&(l, ..)| l != ji);
            }
        }
    }

    pub fn joint(&self, name: &str) -> Option<&KinJoint> {
        self.joints.get(*self.joint_index.get(name)?)?.as_ref()
    }

    /// The value every joint takes when the independent joints take `q`
    /// (followers are overwritten from their leaders).
    pub fn resolve(&self, q: &[f64]) -> Vec<f64> {
        let mut out = q.to_vec();
        out.resize(self.joints.len(), 0.0);
        for (ji, j) in self.joints.iter().enumerate() {
            if let Some((leader, m, o)) = j.as_ref().and_then(|j| j.mimic) {
                out[ji] = m * q.get(leader).copied().unwrap_or(0.0) + o;
            }
        }
        out
    }

    /// The motion a joint applies at value `q`, in its own frame.
    pub fn motion(joint: &KinJoint, q: f64) -> DAffine3 {
        match (&joint.kind, joint.axis) {
            (JointType::Revolute | JointType::Continuous, Some(a)) => {
                DAffine3::from_axis_angle(a, q)
            }
            (JointType::Prismatic, Some(a)) => DAffine3::from_translation(a * q),
            _ => DAffine3::IDENTITY,
        }
    }

    /// World pose of every link for independent joint values `q` (mimics applied);
    /// `None` for links not attached to a root (cycles).
    pub fn link_poses(&self, q: &[f64]) -> Vec<Option<DAffine3>> {
        let values = self.resolve(q);
        let mut poses = vec![None; self.link_names.len()];
        for &r in &self.roots {
            poses[r] = Some(DAffine3::IDENTITY);
        }
        for &ji in &self.order {
            let Some(j) = &self.joints[ji] else { continue };
            if let Some(parent) = poses[j.parent] {
                poses[j.child] = Some(parent * j.origin * Self::motion(j, values[ji]));
            }
        }
        poses
    }

    /// The reference pose: every independent joint at 0, clamped into its limits.
    /// Returns the values and the indices of the joints that had to be clamped.
    pub fn reference(&self) -> (Vec<f64>, Vec<usize>) {
        let mut q = vec![0.0; self.joints.len()];
        let mut clamped = Vec::new();
        for (ji, j) in self.joints.iter().enumerate() {
            let Some(j) = j else { continue };
            if j.mimic.is_some() || !matches!(j.kind, JointType::Revolute | JointType::Prismatic) {
                continue;
            }
            if let Some((lo, hi)) = j.limits
                && !(lo..=hi).contains(&0.0)
            {
                q[ji] = 0.0f64.clamp(lo, hi);
                clamped.push(ji);
            }
        }
        (self.resolve(&q), clamped)
    }

    /// Every link below (and including) `link`.
    pub fn subtree(&self, link: usize) -> Vec<usize> {
        let mut out = vec![link];
        let mut i = 0;
        while i < out.len() {
            for &ji in &self.child_joints[out[i]] {
                if let Some(j) = &self.joints[ji] {
                    out.push(j.child);
                }
            }
            i += 1;
        }
        out
    }

    /// Joints whose value follows `leader` (directly or through a chain).
    pub fn followers(&self, leader: usize) -> Vec<usize> {
        self.followers.get(leader).cloned().unwrap_or_default()
    }

    /// Links that move when independent joint `ji` moves: its child's subtree plus
    /// the subtrees of its mimic followers.
    pub fn moving_links(&self, ji: usize) -> Vec<usize> {
        let followers = self.followers(ji);
        if followers.is_empty() {
            return self.joints[ji]
                .as_ref()
                .map_or_else(Vec::new, |kj| self.subtree(kj.child));
        }
        let mut links = Vec::new();
        let mut seen = vec![false; self.link_names.len()];
        for j in std::iter::once(ji).chain(followers) {
            if let Some(kj) = &self.joints[j] {
                for l in self.subtree(kj.child) {
                    if !std::mem::replace(&mut seen[l], true) {
                        links.push(l);
                    }
                }
            }
        }
        links
    }
}

/// Link poses carried from one configuration to the next. A sweep changes one
/// joint (and its followers) at a time, and posing every link for each sample made
/// the sweep of a wide tree quadratic. The poses are [`Kinematics::link_poses`]'s
/// bit for bit: each link is still its parent's pose times its own joint's motion.
#[derive(Clone, Default)]
pub struct PoseCache {
    q: Vec<f64>,
    poses: Vec<Option<DAffine3>>,
    changed: Vec<usize>,
    stack: Vec<usize>,
}

impl PoseCache {
    /// The poses of the last update.
    pub fn poses(&self) -> &[Option<DAffine3>] {
        &self.poses
    }

    /// The independent joint values of the last update.
    pub fn values(&self) -> &[f64] {
        &self.q
    }

    /// Poses for independent joint values `q`, and the links whose pose was
    /// computed anew (possibly more than once).
    pub fn update(&mut self, kin: &Kinematics, q: &[f64]) -> (&[Option<DAffine3>], &[usize]) {
        self.changed.clear();
        if self.poses.len() != kin.link_names.len() || self.q.len() != q.len() {
            self.poses = kin.link_poses(q);
            self.q = q.to_vec();
            self.changed.extend(0..kin.link_names.len());
            return (&self.poses, &self.changed);
        }
        const BLOCK: usize = 16;
        for (b, (new, old)) in q.chunks(BLOCK).zip(self.q.chunks_mut(BLOCK)).enumerate() {
            // Branch-free over a block: a wide tree's values are compared every sample.
            let differ = new
                .iter()
                .zip(old.iter())
                .fold(0, |d, (x, y)| d | (x.to_bits() ^ y.to_bits()));
            if differ == 0 {
                continue;
            }
            for (i, (x, y)) in new.iter().zip(old.iter_mut()).enumerate() {
                if x.to_bits() != y.to_bits() {
                    *y = *x;
                    let ji = b * BLOCK + i;
                    // Any order: a subtree posed again below one posed later is posed again.
                    self.stack.push(ji);
                    if let Some(f) = kin.followers.get(ji) {
                        self.stack.extend(f);
                    }
                }
            }
        }
        self.drain(kin, q);
        (&self.poses, &self.changed)
    }

    /// Poses the subtrees below the joints stacked.
    fn drain(&mut self, kin: &Kinematics, q: &[f64]) {
        while let Some(j) = self.stack.pop() {
            let Some(kj) = kin.joints.get(j).and_then(Option::as_ref) else {
                continue;
            };
            let Some(parent) = self.poses[kj.parent] else {
                continue;
            };
            let value = match kj.mimic {
                Some((leader, m, o)) => m * q.get(leader).copied().unwrap_or(0.0) + o,
                None => q.get(j).copied().unwrap_or(0.0),
            };
            self.poses[kj.child] = Some(parent * kj.origin * Kinematics::motion(kj, value));
            self.changed.push(kj.child);
            self.stack.extend(&kin.child_joints[kj.child]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::urdf::parse;

    fn kin(text: &str) -> Kinematics {
        Kinematics::build(&parse(text).0.unwrap())
    }

    #[test]
    fn poses_a_chain_with_origin_then_motion() {
        let k = kin(
            r#"<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
            <joint name="j1" type="revolute"><parent link="a"/><child link="b"/>
              <origin xyz="1 0 0" rpy="0 0 0"/><axis xyz="0 0 2"/><limit lower="-1" upper="1"/></joint>
            <joint name="j2" type="prismatic"><parent link="b"/><child link="c"/>
              <origin xyz="0 1 0"/><axis xyz="1 0 0"/><limit lower="0" upper="1"/></joint></robot>"#,
        );
        let q = [std::f64::consts::FRAC_PI_2, 0.5];
        let poses = k.link_poses(&q);
        let c = poses[2].unwrap().translation;
        // b sits at (1,0,0) rotated 90° about z; c is 1 along b's y and 0.5 along b's x.
        assert!((c - DVec3::new(0.0, 0.5, 0.0)).length() < 1e-12, "{c}");
    }

    #[test]
    fn mimic_followers_take_leader_values_and_loops_do_not_hang() {
        let k = kin(
            r#"<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
            <joint name="l" type="revolute"><parent link="a"/><child link="b"/><limit lower="0" upper="1"/></joint>
            <joint name="f" type="revolute"><parent link="a"/><child link="c"/><limit lower="0" upper="1"/>
              <mimic joint="l" multiplier="-2" offset="0.1"/></joint></robot>"#,
        );
        let v = k.resolve(&[0.25, 9.0]);
        assert!((v[1] - (-0.4)).abs() < 1e-12);
        assert_eq!(k.moving_links(0), vec![1, 2]);
        let looped = kin(
            r#"<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
            <joint name="x" type="revolute"><parent link="a"/><child link="b"/><mimic joint="y"/></joint>
            <joint name="y" type="revolute"><parent link="a"/><child link="c"/><mimic joint="x"/></joint></robot>"#,
        );
        assert!(
            looped
                .joints
                .iter()
                .all(|j| j.as_ref().unwrap().mimic.is_none())
        );
    }

    #[test]
    fn reference_clamps_zero_into_limits() {
        let k = kin(r#"<robot name="r"><link name="a"/><link name="b"/>
            <joint name="cap" type="prismatic"><parent link="a"/><child link="b"/><limit lower="-0.108" upper="-0.008"/></joint></robot>"#);
        let (q, clamped) = k.reference();
        assert_eq!(q, vec![-0.008]);
        assert_eq!(clamped, vec![0]);
    }

    #[test]
    fn cycles_and_second_parents_leave_the_rest_posed() {
        let k = kin(
            r#"<robot name="r"><link name="a"/><link name="b"/><link name="c"/><link name="d"/>
            <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>
            <joint name="cb" type="fixed"><parent link="c"/><child link="b"/></joint>
            <joint name="cd" type="fixed"><parent link="c"/><child link="d"/></joint>
            <joint name="dc" type="fixed"><parent link="d"/><child link="c"/></joint></robot>"#,
        );
        let poses = k.link_poses(&[]);
        assert!(poses[0].is_some() && poses[1].is_some());
        assert!(poses[2].is_none() && poses[3].is_none());
    }
}
