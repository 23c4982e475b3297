//! The collision world: one kinematic rapier body per link with geometry, posed by
//! forward kinematics and queried through rapier's collision pipeline.
//!
//! parry's GJK uses absolute epsilons (about 1e-6), so metre-scale meshes with
//! millimetre gaps can read as touching. The world is therefore rescaled so the
//! asset's diagonal is [`WORLD_SIZE`] units, whatever its real size (a 5 cm
//! stapler and a 5 m wardrobe get the same numerical treatment).

use super::topology;
use crate::model::Asset;
use crate::model::Kinematics;
use glam::{DAffine3, Vec3};
use rapier3d::geometry::{
    ActiveCollisionTypes, ColliderBuilder, ColliderHandle, ColliderSet, SharedShape, TriMeshFlags,
};
use rapier3d::parry::math::Pose;
use rapier3d::parry::query;
use rapier3d::pipeline::CollisionPipeline;
use rapier3d::prelude::{
    BroadPhaseBvh, IslandManager, NarrowPhase, RigidBodyBuilder, RigidBodyHandle, RigidBodySet,
};
use std::collections::HashMap;

pub const WORLD_SIZE: f64 = 1000.0;

/// The `other` index of probe copies made by [`World::add_eroded_probe`].
pub const PROBE: usize = usize::MAX;

/// A link's collision geometry in world units, in the link frame.
pub struct LinkShape {
    pub vertices: Vec<Vec3>,
    pub triangles: Vec<[u32; 3]>,
    pub closed: bool,
    pub from_visual: bool,
    pub shape: SharedShape,
}

/// Which copy of a link a collider is: the mesh itself, or the mesh eroded for
/// testing against one particular link it already overlaps at rest.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Variant {
    Plain,
    ErodedFor(usize),
}

pub struct World {
    /// World units per asset unit.
    pub scale: f64,
    pub kin: Kinematics,
    pub shapes: Vec<Option<LinkShape>>,
    bodies: RigidBodySet,
    colliders: ColliderSet,
    body_of: Vec<Option<RigidBodyHandle>>,
    owner: HashMap<ColliderHandle, (usize, Variant)>,
    handle: HashMap<(usize, Variant), ColliderHandle>,
    eroded_shapes: HashMap<(usize, usize), SharedShape>,
    pipeline: CollisionPipeline,
    islands: IslandManager,
    broad: BroadPhaseBvh,
    narrow: NarrowPhase,
    /// Poses of the last query, in world units.
    poses: Vec<Option<Pose>>,
    pub pose_queries: usize,
    pub pair_tests: usize,
}

impl World {
    /// `None` when the asset has no kinematic tree.
    pub fn build(asset: &Asset, diagonal: f64) -> Option<World> {
        let kin = asset.kinematics.clone()?;
        let scale = WORLD_SIZE / diagonal.max(1e-12);
        let mut bodies = RigidBodySet::new();
        let mut colliders = ColliderSet::new();
        let mut shapes = Vec::new();
        let mut body_of = Vec::new();
        let mut owner = HashMap::new();
        let mut handle = HashMap::new();
        for link in 0..kin.link_names.len() {
            let (mesh, from_visual) = asset.collision_mesh(link);
            let (v, t) = topology::clean(&mesh.vertices, &mesh.triangles);
            let welded = crate::mesh::weld_vertices(&crate::mesh::TriMesh {
                vertices: v,
                triangles: t,
            });
            let vertices: Vec<Vec3> = welded.vertices.iter().map(|p| *p * scale as f32).collect();
            let triangles = welded.triangles;
            let closed = topology::is_closed(&triangles);
            let shape = if triangles.is_empty() {
                None
            } else {
                trimesh(vertices.clone(), triangles.clone(), closed)
            };
            let Some(shape) = shape else {
                shapes.push(None);
                body_of.push(None);
                continue;
            };
            let body = bodies.insert(RigidBodyBuilder::kinematic_position_based().build());
            let c = colliders.insert_with_parent(sensor(shape.clone()), body, &mut bodies);
            owner.insert(c, (link, Variant::Plain));
            handle.insert((link, Variant::Plain), c);
            body_of.push(Some(body));
            shapes.push(Some(LinkShape {
                vertices,
                triangles,
                closed,
                from_visual,
                shape,
            }));
        }
        let n = shapes.len();
        Some(World {
            scale,
            kin,
            shapes,
            bodies,
            colliders,
            body_of,
            owner,
            handle,
            eroded_shapes: HashMap::new(),
            pipeline: CollisionPipeline::new(),
            islands: IslandManager::new(),
            broad: BroadPhaseBvh::new(),
            narrow: NarrowPhase::new(),
            poses: vec![None; n],
            pose_queries: 0,
            pair_tests: 0,
        })
    }

    /// The link's pose at the last configuration, in world units.
    pub fn pose(&self, link: usize) -> Option<Pose> {
        self.poses.get(link).copied().flatten()
    }

    pub fn has_shape(&self, link: usize) -> bool {
        self.shapes.get(link).is_some_and(|s| s.is_some())
    }

    /// Adds (once) a copy of `link` eroded by `depth` world units, used only
    /// against `other`.
    pub fn add_eroded(&mut self, link: usize, other: usize, depth: f32) -> bool {
        if self.handle.contains_key(&(link, Variant::ErodedFor(other))) {
            return true;
        }
        let Some(s) = &self.shapes[link] else {
            return false;
        };
        let Some(shape) = trimesh(
            topology::erode(&s.vertices, &s.triangles, depth),
            s.triangles.clone(),
            false,
        ) else {
            return false;
        };
        let Some(body) = self.body_of[link] else {
            return false;
        };
        let c = self
            .colliders
            .insert_with_parent(sensor(shape.clone()), body, &mut self.bodies);
        self.owner.insert(c, (link, Variant::ErodedFor(other)));
        self.handle.insert((link, Variant::ErodedFor(other)), c);
        self.eroded_shapes.insert((link, other), shape);
        true
    }

    /// A throw-away eroded copy of `link`, for measuring rest overlaps with direct
    /// queries (`Variant::ErodedFor(PROBE)`); no collider is created.
    pub fn add_eroded_probe(&mut self, link: usize, depth: f32) -> bool {
        let Some(s) = &self.shapes[link] else {
            return false;
        };
        match trimesh(
            topology::erode(&s.vertices, &s.triangles, depth),
            s.triangles.clone(),
            false,
        ) {
            Some(shape) => {
                self.eroded_shapes.insert((link, PROBE), shape);
                true
            }
            None => false,
        }
    }

    pub fn drop_probe(&mut self) {
        self.eroded_shapes.retain(|k, _| k.1 != PROBE);
    }

    /// Poses every body for independent joint values `q` and updates the pipeline.
    pub fn set_configuration(&mut self, q: &[f64]) {
        let poses = self.kin.link_poses(q);
        for (link, body) in self.body_of.iter().enumerate() {
            let (Some(body), Some(Some(p))) = (body, poses.get(link)) else {
                continue;
            };
            let pose = to_pose(p, self.scale);
            self.poses[link] = Some(pose);
            if let Some(b) = self.bodies.get_mut(*body) {
                b.set_position(pose, true);
            }
        }
        self.pipeline.step(
            0.0,
            &mut self.islands,
            &mut self.broad,
            &mut self.narrow,
            &mut self.bodies,
            &mut self.colliders,
            &(),
            &(),
        );
        self.pose_queries += 1;
    }

    /// Pairs of colliders whose surfaces intersect after the last `set_configuration`.
    pub fn intersecting(&self) -> Vec<((usize, Variant), (usize, Variant))> {
        self.narrow
            .intersection_pairs()
            .filter(|(_, _, hit)| *hit)
            .filter_map(|(a, b, _)| Some((*self.owner.get(&a)?, *self.owner.get(&b)?)))
            .collect()
    }

    /// Whether one of the two links' closed meshes holds the other entirely
    /// (surface tests cannot see this).
    pub fn contains(&mut self, a: usize, b: usize) -> bool {
        self.pair_tests += 1;
        let inside = |w: &World, outer: usize, inner: usize| -> bool {
            let (Some(so), Some(si), Some(po), Some(pi)) = (
                &w.shapes[outer],
                &w.shapes[inner],
                w.poses[outer],
                w.poses[inner],
            ) else {
                return false;
            };
            so.closed
                && si
                    .vertices
                    .first()
                    .is_some_and(|v| so.shape.contains_point(&po, pi * *v))
        };
        inside(self, a, b) || inside(self, b, a)
    }

    /// Direct surface test of `a` (plain or eroded for `b`) against `b` at the last poses.
    pub fn surfaces_intersect(&mut self, a: usize, variant: Variant, b: usize) -> bool {
        self.pair_tests += 1;
        let shape_a = match variant {
            Variant::Plain => self.shapes[a].as_ref().map(|s| &s.shape),
            Variant::ErodedFor(o) => self.eroded_shapes.get(&(a, o)),
        };
        let (Some(sa), Some(sb), Some(pa), Some(pb)) = (
            shape_a,
            self.shapes[b].as_ref().map(|s| &s.shape),
            self.poses[a],
            self.poses[b],
        ) else {
            return false;
        };
        query::intersection_test(&pa, sa.as_ref(), &pb, sb.as_ref()).is_ok_and(|r| r.intersecting)
    }

    /// Distance between the world bounding boxes of `a` and `b` at the last poses:
    /// a lower bound of the distance between their surfaces.
    pub fn aabb_gap(&self, a: usize, b: usize) -> f64 {
        let bound = |l: usize| Some(self.shapes[l].as_ref()?.shape.compute_aabb(&self.poses[l]?));
        let (Some(x), Some(y)) = (bound(a), bound(b)) else {
            return 0.0;
        };
        let d = (x.mins - y.maxs).max(y.mins - x.maxs).max(Vec3::ZERO);
        d.length() as f64
    }

    /// A point where `a` and `b` touch or cross, in asset units, at the last poses.
    pub fn contact_point(&self, a: usize, variant: Variant, b: usize) -> Option<[f64; 3]> {
        let shape_a = match variant {
            Variant::Plain => self.shapes[a].as_ref().map(|s| &s.shape),
            Variant::ErodedFor(o) => self.eroded_shapes.get(&(a, o)),
        }?;
        let sb = &self.shapes[b].as_ref()?.shape;
        let (pa, pb) = (self.poses[a]?, self.poses[b]?);
        let p = match query::contact(&pa, shape_a.as_ref(), &pb, sb.as_ref(), 0.0) {
            Ok(Some(c)) => (c.point1 + c.point2) * 0.5,
            _ => {
                let (ba, bb) = (shape_a.compute_aabb(&pa), sb.compute_aabb(&pb));
                (ba.mins.max(bb.mins) + ba.maxs.min(bb.maxs)) * 0.5
            }
        };
        let s = self.scale;
        Some([p.x as f64 / s, p.y as f64 / s, p.z as f64 / s])
    }
}

fn sensor(shape: SharedShape) -> ColliderBuilder {
    ColliderBuilder::new(shape)
        .sensor(true)
        .density(0.0)
        .active_collision_types(ActiveCollisionTypes::all())
}

/// Pseudo-normals (ORIENTED) only for closed meshes: on open shells they would
/// claim an inside that does not exist.
fn trimesh(vertices: Vec<Vec3>, triangles: Vec<[u32; 3]>, oriented: bool) -> Option<SharedShape> {
    let flags = if oriented {
        TriMeshFlags::ORIENTED
    } else {
        TriMeshFlags::empty()
    };
    SharedShape::trimesh_with_flags(vertices, triangles, flags).ok()
}

fn to_pose(p: &DAffine3, scale: f64) -> Pose {
    let (_, rot, t) = p.to_scale_rotation_translation();
    Pose::from_parts((t * scale).as_vec3(), rot.as_quat().normalize())
}
