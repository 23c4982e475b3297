//! Broad phase of the sweep: which links a joint's moving part can reach at all
//! over its searched travel, so that only those pairs are tested.
//!
//! Without it every moving link was paired with every static link, and each pair
//! cost a box test per sample: cubic on a long chain (every joint moves the rest of
//! the chain past all the links above it), quadratic on a wide star.
//!
//! The bound is conservative by construction. A point's speed per unit of the swept
//! joint never exceeds [`speed::point_speed`], so over a travel `t` it moves at most
//! `speed × t` from where it was at the reference; under a single hinge it also stays
//! on a circle, within twice its lever arm. The speed bound is convex in the point
//! (a sum of distances to axes and origins), so over a link's box it is largest at
//! a corner. A link's swept volume therefore lies in its reference box grown by the
//! largest corner displacement, and a pair whose boxes stay apart cannot touch.
//! Pairs that already touch at rest are kept whatever their boxes say: the rest-pair
//! tests use eroded and split copies, and belong to the rest logic.

use super::speed::{self, ChainJoint};
use super::world::World;
use glam::{DAffine3, DVec3, Vec3};
use rapier3d::parry::bounding_volume::{Aabb, BoundingVolume};
use rapier3d::parry::partitioning::{Bvh, BvhBuildStrategy};

/// Slack (world units) added to every swept box: f32 rounding of boxes 100,000
/// units wide is about 0.01.
const SLACK: f32 = 1.0;

/// Every shaped link's world box at the reference pose, in a BVH.
pub struct RestBoxes {
    boxes: Vec<Option<Aabb>>,
    /// Each link's local box corners, for the speed bound.
    corners: Vec<Option<[DVec3; 8]>>,
    /// Over the links that have a box, leaf `i` being link `linked[i]`: parry's
    /// `Bvh::from_iter` panics on one or two leaves whose indices do not start at 0.
    bvh: Bvh,
    linked: Vec<usize>,
}

impl RestBoxes {
    /// `reference` are the link poses at the reference (asset units).
    pub fn new(world: &World, reference: &[Option<DAffine3>]) -> RestBoxes {
        let n = world.shapes.len();
        let mut boxes = vec![None; n];
        let mut corners = vec![None; n];
        for (l, s) in world.shapes.iter().enumerate() {
            let (Some(s), Some(Some(p))) = (s, reference.get(l)) else {
                continue;
            };
            let local = s.shape.compute_local_aabb();
            let p = DAffine3::from_mat3_translation(p.matrix3, p.translation * world.scale);
            let c = local.vertices().map(|v| p.transform_point3(v.as_dvec3()));
            boxes[l] = Some(bounds(&c));
            corners[l] = Some(c);
        }
        let linked: Vec<usize> = (0..n).filter(|&l| boxes[l].is_some()).collect();
        let leaves: Vec<Aabb> = linked.iter().filter_map(|&l| boxes[l]).collect();
        RestBoxes {
            bvh: Bvh::from_leaves(BvhBuildStrategy::Binned, &leaves),
            boxes,
            corners,
            linked,
        }
    }

    /// Links whose reference box meets `query`, in no particular order.
    pub fn meeting<'a>(&'a self, query: &'a Aabb) -> impl Iterator<Item = usize> + 'a {
        self.bvh
            .intersect_aabb(query)
            .map(|i| self.linked[i as usize])
    }

    /// The box around the reference boxes of `links`; `None` when none has one.
    pub fn union(&self, links: impl Iterator<Item = usize>) -> Option<Aabb> {
        links
            .filter_map(|l| self.boxes[l])
            .reduce(|a, b| a.merged(&b))
    }

    /// Links whose reference boxes come within `d` (world units) of each other,
    /// each pair once as `(a, b)` with `a < b`, sorted: every pair whose box gap
    /// ([`World::aabb_gap`]) can be `d` or less.
    pub fn pairs_within(&self, d: f32) -> Vec<(usize, usize)> {
        let mut out = Vec::new();
        for (a, b) in self.boxes.iter().enumerate() {
            let Some(b) = b else { continue };
            let query = b.loosened(d + SLACK);
            out.extend(self.meeting(&query).filter(|&o| o > a).map(|o| (a, o)));
        }
        out.sort_unstable();
        out
    }

    /// A box holding every place link `l` can reach while the joints of `chain`
    /// (root first, world units at the reference, as [`speed::point_speed`] takes
    /// them) move the swept joint up to `travel` either way from the reference;
    /// `span` bounds the joint's whole travel (prismatic followers). `None` for a
    /// link without geometry.
    pub fn swept(
        &self,
        l: usize,
        chain: &[ChainJoint],
        unit: f64,
        span: f64,
        travel: f64,
    ) -> Option<Aabb> {
        let (b, corners) = (self.boxes.get(l).copied()??, self.corners[l]?);
        let reach = corners
            .iter()
            .map(|&p| displacement(chain, p, unit, span, travel))
            .fold(0.0, f64::max);
        Some(b.loosened(reach as f32 + SLACK))
    }
}

/// How far point `p` can get from its reference position over `travel`.
fn displacement(chain: &[ChainJoint], p: DVec3, unit: f64, span: f64, travel: f64) -> f64 {
    let along = speed::point_speed(chain, p, unit, span) * travel;
    match chain {
        // A point turning about one axis stays on its circle.
        [j] if j.rotational => {
            let w = p - j.origin;
            along.min(2.0 * (w - j.axis * w.dot(j.axis)).length())
        }
        _ => along,
    }
}

fn bounds(points: &[DVec3]) -> Aabb {
    let (lo, hi) = points.iter().fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    );
    Aabb::new(as_f32_down(lo), as_f32_up(hi))
}

/// Rounded outward, so the f32 box still holds the f64 points.
fn as_f32_down(v: DVec3) -> Vec3 {
    let f = v.as_vec3();
    Vec3::select(f.as_dvec3().cmpgt(v), f - f.abs() * f32::EPSILON, f)
}

fn as_f32_up(v: DVec3) -> Vec3 {
    let f = v.as_vec3();
    Vec3::select(f.as_dvec3().cmplt(v), f + f.abs() * f32::EPSILON, f)
}

#[cfg(test)]
mod tests {
    use super::super::world::{Variant, World};
    use super::super::{SweepOptions, asset_diagonal, sweep_asset};
    use crate::model::{Asset, LoadOptions};
    use std::collections::HashSet;
    use std::fmt::Write;

    /// A small deterministic generator (no dependency for a test).
    struct Lcg(u64);

    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
        fn range(&mut self, lo: f64, hi: f64) -> f64 {
            lo + (hi - lo) * self.next()
        }
    }

    /// A random tree of boxes on revolute, continuous and prismatic joints with
    /// random axes, offsets and limits: some parts collide, some rest on others.
    fn fixture(seed: u64) -> String {
        let mut r = Lcg(seed);
        let links = 3 + (r.next() * 6.0) as usize;
        let mut s = String::from("<robot name=\"random\">\n");
        for i in 0..links {
            let size: Vec<f64> = (0..3).map(|_| r.range(0.03, 0.3)).collect();
            let at: Vec<f64> = (0..3).map(|_| r.range(-0.15, 0.15)).collect();
            let _ = writeln!(
                s,
                "<link name=\"l{i}\"><collision><origin xyz=\"{} {} {}\"/><geometry><box size=\"{} {} {}\"/></geometry></collision></link>",
                at[0], at[1], at[2], size[0], size[1], size[2]
            );
            if i == 0 {
                continue;
            }
            let parent = (r.next() * i as f64) as usize;
            let kind = ["revolute", "continuous", "prismatic"][(r.next() * 3.0) as usize];
            let origin: Vec<f64> = (0..3).map(|_| r.range(-0.25, 0.25)).collect();
            let axis: Vec<f64> = (0..3).map(|_| r.range(-1.0, 1.0)).collect();
            let (lo, hi) = match kind {
                "prismatic" => (r.range(-0.3, 0.0), r.range(0.0, 0.3)),
                _ => (r.range(-2.5, 0.0), r.range(0.0, 2.5)),
            };
            let _ = writeln!(
                s,
                "<joint name=\"j{i}\" type=\"{kind}\"><parent link=\"l{parent}\"/><child link=\"l{i}\"/><origin xyz=\"{} {} {}\"/><axis xyz=\"{} {} {}\"/><limit lower=\"{lo}\" upper=\"{hi}\" effort=\"1\" velocity=\"1\"/></joint>",
                origin[0], origin[1], origin[2], axis[0], axis[1], axis[2]
            );
        }
        s.push_str("</robot>\n");
        s
    }

    /// On random trees, every pair that a brute-force scan of each joint's searched
    /// range sees touching (apart from rest pairs, which the rest logic tests) is
    /// among the pairs the broad phase lets through; and the sweep's results are the
    /// ones it gives testing every pair.
    #[test]
    fn broad_phase_keeps_every_pair_that_touches() {
        let mut touching_seen = 0;
        for seed in 0..40 {
            let text = fixture(seed);
            let asset = Asset::from_bytes(
                std::path::Path::new("random.urdf"),
                text.as_bytes(),
                &LoadOptions::default(),
            );
            let options = SweepOptions::default();
            let report = sweep_asset(&asset, &options).expect("a tree with geometry");
            let every = sweep_asset(
                &asset,
                &SweepOptions {
                    every_pair: true,
                    ..options
                },
            )
            .unwrap();
            let kin = asset.kinematics.as_ref().unwrap();
            let (reference, _) = kin.reference();
            let poses = kin.link_poses(&reference);
            let mut world = World::build(&asset, asset_diagonal(&asset, &poses).unwrap()).unwrap();
            let rest: HashSet<(usize, usize)> = report
                .rest_contacts
                .iter()
                .flat_map(|r| [r.index, (r.index.1, r.index.0)])
                .collect();
            for (s, e) in report.sweeps.iter().zip(&every.sweeps) {
                assert_eq!(s.status.upper, e.status.upper, "seed {seed} {}", s.joint);
                assert_eq!(s.status.lower, e.status.lower, "seed {seed} {}", s.joint);
                for (a, b) in [
                    (&s.first_contact.upper, &e.first_contact.upper),
                    (&s.first_contact.lower, &e.first_contact.lower),
                ] {
                    assert_eq!(a.is_some(), b.is_some(), "seed {seed} {}", s.joint);
                    if let (Some(a), Some(b)) = (a, b) {
                        assert_eq!(a.links, b.links, "seed {seed} {}", s.joint);
                        assert!((a.q - b.q).abs() < 1e-8, "seed {seed} {}", s.joint);
                    }
                }
                let Some([lo, hi]) = s.searched else { continue };
                let ji = kin.joint_index[&s.joint];
                let moving: Vec<usize> = kin.moving_links(ji);
                let tested: HashSet<[usize; 2]> = s.tested.iter().copied().collect();
                let shaped: Vec<usize> = moving
                    .iter()
                    .copied()
                    .filter(|&m| world.has_shape(m))
                    .collect();
                let mut q = reference.clone();
                for k in 0..=400 {
                    q[ji] = lo + (hi - lo) * k as f64 / 400.0;
                    world.pose_links(&q);
                    for &m in &shaped {
                        for o in (0..kin.link_names.len()).filter(|o| !moving.contains(o)) {
                            if !world.has_shape(o) || rest.contains(&(m, o)) {
                                continue;
                            }
                            let touch = world.intersects(m, Variant::Plain, o, Variant::Plain)
                                || world.contains(m, o);
                            if touch {
                                touching_seen += 1;
                                assert!(
                                    tested.contains(&[m, o]),
                                    "seed {seed}: joint {} at {} brings l{m} onto l{o}, which the broad phase left out",
                                    s.joint,
                                    q[ji]
                                );
                            }
                        }
                    }
                }
            }
        }
        assert!(
            touching_seen > 100,
            "the fixtures collide too little ({touching_seen})"
        );
    }
}
