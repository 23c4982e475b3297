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
use glam::{DAffine3, DVec3, Vec3};
use rapier3d::geometry::{
    ActiveCollisionTypes, ColliderBuilder, ColliderHandle, ColliderSet, SharedShape, TriMesh,
    TriMeshFlags,
};
use rapier3d::parry::bounding_volume::BoundingVolume;
use rapier3d::parry::math::Pose;
use rapier3d::parry::query::{self, PointQuery};
use rapier3d::pipeline::CollisionPipeline;
use rapier3d::prelude::{
    BroadPhaseBvh, IslandManager, NarrowPhase, RigidBodyBuilder, RigidBodyHandle, RigidBodySet,
};
use std::collections::HashMap;

pub const WORLD_SIZE: f64 = 100_000.0;

/// Triangles as vertex indices.
type Triangles = Vec<[u32; 3]>;

/// The `other` index of probe copies made by [`World::add_eroded_probe`].
pub const PROBE: usize = usize::MAX;

/// A link's collision geometry in world units, in the link frame.
#[derive(Clone)]
pub struct LinkShape {
    pub vertices: Vec<Vec3>,
    pub triangles: Vec<[u32; 3]>,
    pub closed: bool,
    pub from_visual: bool,
    pub shape: SharedShape,
    /// Erosion direction per vertex, computed on first use: rest contacts try
    /// several depths on the same link.
    erosion: std::cell::OnceCell<Vec<Vec3>>,
}

/// Which copy of a link a shape is: the mesh itself, or the mesh eroded for
/// testing against one particular link it already overlaps at rest.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Variant {
    Plain,
    ErodedFor(usize),
    /// The triangles of this link that touch `.0` at rest.
    RestPartFor(usize),
    /// The rest of this link's triangles, tested exactly against `.0`.
    OtherPartFor(usize),
}

/// Where each sampled vertex of a vertex-depth pair was, in the other link's
/// frame, when last measured, and how far it must move from there before it can
/// lie deeper than its limit (its rest depth and the tolerance): the limit less
/// its depth inside the mesh; outside, the limit plus its distance to the box,
/// or inside the box to the surface. Until it has moved that far it cannot
/// count, and needs no measuring: the depth grows no faster than the point
/// moves. (This needs the winding-number inside test of [`super::inside`]: with
/// parry's pseudo-normal one, a PR2 arm vertex read 95 units outside, then 280
/// inside after moving 78.)
pub struct DepthMemo {
    /// By vertex index in [`World::each_vertex_depth`]'s order (world units).
    limits: Vec<f32>,
    headroom: Vec<Option<(Vec3, f32)>>,
}

impl DepthMemo {
    /// The f32 points and distances round; this keeps the bound above them.
    const ROUNDING: f32 = 1e-6 * WORLD_SIZE as f32;

    pub fn new(limits: Vec<f32>) -> DepthMemo {
        DepthMemo {
            limits,
            headroom: Vec::new(),
        }
    }

    /// Whether vertex `i`, now at `local`, still cannot be deeper than its limit.
    fn below_limit(&self, i: usize, local: Vec3) -> bool {
        self.headroom
            .get(i)
            .copied()
            .flatten()
            .is_some_and(|(at, room)| at.distance(local) + Self::ROUNDING < room)
    }

    /// Vertex `i` measured at `local`: `depth` deep, or `gap` from getting in.
    fn remember(&mut self, i: usize, local: Vec3, depth: f32, gap: f32) {
        // A vertex without a limit never counts.
        let room = self
            .limits
            .get(i)
            .map_or(f32::INFINITY, |m| m + gap - depth);
        self.keep(i, local, room);
    }

    /// For vertex `i` at distance `d` from the surface, inside or out: how far it
    /// is from exceeding its limit at least (the limit less `d`), when `d` is
    /// within the limit.
    fn room_within(&self, i: usize, d: f32) -> Option<f32> {
        let limit = self.limits.get(i).copied().unwrap_or(f32::INFINITY);
        (d <= limit).then_some(limit - d)
    }

    /// How far vertex `i`, now at `local`, can still move without exceeding its
    /// limit, as last measured; `None` when it was not, or had no room.
    fn room_now(&self, i: usize, local: Vec3) -> Option<f32> {
        let (at, room) = self.headroom.get(i).copied().flatten()?;
        Some(room - at.distance(local) - Self::ROUNDING)
    }

    fn keep(&mut self, i: usize, local: Vec3, room: f32) {
        if self.headroom.len() <= i {
            self.headroom.resize(i + 1, None);
        }
        self.headroom[i] = (room > 0.0).then_some((local, room));
    }
}

/// A sampled vertex of [`World::each_vertex_depth`]: of link `inner`, watched
/// inside link `outer`; `local` in `inner`'s frame, `world` where it is now.
#[derive(Clone, Copy, Debug)]
pub struct VertexAt {
    pub inner: usize,
    pub outer: usize,
    pub local: Vec3,
    pub world: Vec3,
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
    eroded_shapes: HashMap<(usize, usize), SharedShape>,
    part_shapes: HashMap<(usize, Variant), SharedShape>,
    pipeline: CollisionPipeline,
    islands: IslandManager,
    broad: BroadPhaseBvh,
    narrow: NarrowPhase,
    /// Poses of the last query, in world units.
    poses: Vec<Option<Pose>>,
    /// The same in double precision, for the exact triangle tests.
    poses64: Vec<Option<DAffine3>>,
    /// Every link's frame at the last poses (asset units), bodies or not
    /// (where a joint's axis points), and the joint values they were posed at.
    link_poses: crate::model::kinematics::PoseCache,
    pub pose_queries: usize,
    pub pair_tests: usize,
    /// Distance (world units) a vertex must be inside another mesh to count as contained.
    pub contain_margin: f32,
    /// Open-shell rest pairs measured by depth ([`super::depth`]).
    /// Shared by the world's forks: built once, before the sweeps.
    pub sheet_pairs: Vec<std::sync::Arc<super::depth::SheetPair>>,
    /// Sheet pairs added but not yet watching their points
    /// ([`World::watch_sheet_pairs`]).
    pending_sheets: Vec<PendingSheet>,
}

/// An open-shell rest pair whose bands and sides are taken at the reference,
/// waiting to sample and settle its points (most of its cost, and independent
/// of every other pair's).
struct PendingSheet {
    a: usize,
    b: usize,
    bands: [TriMesh; 2],
    a_to_b: DAffine3,
    centroids: [DVec3; 2],
    /// Tolerance, point spacing and reach (world units).
    tol_spacing_reach: [f64; 3],
    rest_values: Vec<f64>,
}

impl PendingSheet {
    /// The two links' whole meshes in `world`, whose solids decide which
    /// crossings are entries.
    fn parts_in<'w>(&self, world: &'w World) -> Option<[&'w TriMesh; 2]> {
        Some([world.part_mesh(self.a)?, world.part_mesh(self.b)?])
    }

    /// Samples the bands and settles every point's depth at rest.
    fn watch(self, parts: [&TriMesh; 2]) -> super::depth::SheetPair {
        let [tol, spacing, reach] = self.tol_spacing_reach;
        let mut pair = super::depth::SheetPair::new(
            self.a,
            self.b,
            self.bands,
            parts,
            self.centroids,
            &self.a_to_b,
            tol,
            spacing,
            reach,
        );
        pair.rest_values = self.rest_values;
        pair
    }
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
        // Each link's mesh and its tree are built on their own (most of the setup of
        // a robot with a dozen meshes), then put in the world in link order.
        let built: Vec<_> = {
            use rayon::prelude::*;
            (0..kin.link_names.len())
                .into_par_iter()
                .map(|link| {
                    let (mesh, from_visual) = asset.collision_mesh(link);
                    // Not welded: separate closed pieces that touch (a carcass's panels)
                    // must keep their own vertices, or erosion and inside tests mix them up.
                    let (v, triangles) = topology::clean(&mesh.vertices, &mesh.triangles);
                    let vertices: Vec<Vec3> = v.iter().map(|p| *p * scale as f32).collect();
                    let closed = topology::is_closed(&triangles);
                    let shape = (!triangles.is_empty())
                        .then(|| trimesh(vertices.clone(), triangles.clone(), closed))
                        .flatten()?;
                    Some((vertices, triangles, closed, from_visual, shape))
                })
                .collect()
        };
        for (link, link_shape) in built.into_iter().enumerate() {
            let Some((vertices, triangles, closed, from_visual, shape)) = link_shape else {
                shapes.push(None);
                body_of.push(None);
                continue;
            };
            let body = bodies.insert(RigidBodyBuilder::kinematic_position_based().build());
            let c = colliders.insert_with_parent(sensor(shape.clone()), body, &mut bodies);
            owner.insert(c, (link, Variant::Plain));
            body_of.push(Some(body));
            shapes.push(Some(LinkShape {
                vertices,
                triangles,
                closed,
                from_visual,
                shape,
                erosion: Default::default(),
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
            eroded_shapes: HashMap::new(),
            part_shapes: HashMap::new(),
            pipeline: CollisionPipeline::new(),
            islands: IslandManager::new(),
            broad: BroadPhaseBvh::new(),
            narrow: NarrowPhase::new(),
            poses: vec![None; n],
            poses64: vec![None; n],
            link_poses: Default::default(),
            pose_queries: 0,
            pair_tests: 0,
            contain_margin: 0.0,
            sheet_pairs: Vec::new(),
            pending_sheets: Vec::new(),
        })
    }

    /// A world of its own for another thread, in the state this one is in:
    /// the meshes and sheet pairs are shared, the collision state is copied.
    pub fn fork(&self) -> World {
        World {
            scale: self.scale,
            kin: self.kin.clone(),
            shapes: self.shapes.clone(),
            bodies: self.bodies.clone(),
            colliders: self.colliders.clone(),
            body_of: self.body_of.clone(),
            owner: self.owner.clone(),
            eroded_shapes: self.eroded_shapes.clone(),
            part_shapes: self.part_shapes.clone(),
            // Only scratch buffers: nothing to carry over.
            pipeline: CollisionPipeline::new(),
            islands: self.islands.clone(),
            broad: self.broad.clone(),
            narrow: self.narrow.clone(),
            poses: self.poses.clone(),
            poses64: self.poses64.clone(),
            link_poses: self.link_poses.clone(),
            pose_queries: self.pose_queries,
            pair_tests: self.pair_tests,
            contain_margin: self.contain_margin,
            sheet_pairs: self.sheet_pairs.clone(),
            pending_sheets: Vec::new(),
        }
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
        if self.eroded_shapes.contains_key(&(link, other)) {
            return true;
        }
        let Some(shape) = self.shapes[link].as_ref().and_then(|s| eroded(s, depth)) else {
            return false;
        };
        self.eroded_shapes.insert((link, other), shape);
        true
    }

    /// Splits `link` into the triangles within `near` (world units) of `other` at
    /// the current poses and the rest, as two shapes used only against `other`
    /// (queried directly; the sweep never runs them through the pipeline).
    pub fn add_split(&mut self, link: usize, other: usize, near: f32) {
        let Some((rest, far)) = self.split(link, other, near) else {
            return;
        };
        let Some(s) = &self.shapes[link] else {
            return;
        };
        for (tris, variant) in [
            (rest, Variant::RestPartFor(other)),
            (far, Variant::OtherPartFor(other)),
        ] {
            if tris.is_empty() || self.part_shapes.contains_key(&(link, variant)) {
                continue;
            }
            if let Some(shape) = trimesh(s.vertices.clone(), tris, false) {
                self.part_shapes.insert((link, variant), shape);
            }
        }
    }

    /// `link`'s triangles within `near` of `other` at the current poses, and the rest.
    fn split(&self, link: usize, other: usize, near: f32) -> Option<(Triangles, Triangles)> {
        let (Some(s), Some(o)) = (&self.shapes[link], &self.shapes[other]) else {
            return None;
        };
        let (Some(pl), Some(po)) = (self.poses[link], self.poses[other]) else {
            return None;
        };
        let other_mesh = o.shape.as_trimesh()?;
        let to_other = po.inv_mul(&pl);
        let mut rest = Vec::new();
        let mut far = Vec::new();
        for t in &s.triangles {
            let tri = rapier3d::parry::shape::Triangle::new(
                to_other * s.vertices[t[0] as usize],
                to_other * s.vertices[t[1] as usize],
                to_other * s.vertices[t[2] as usize],
            );
            let aabb = tri.local_aabb().loosened(near);
            let close = other_mesh.bvh().intersect_aabb(&aabb).any(|i| {
                let ot = other_mesh.triangle(i);
                query::distance(&Pose::IDENTITY, &ot, &Pose::IDENTITY, &tri)
                    .is_ok_and(|d| d.distance <= near)
            });
            if close { rest.push(*t) } else { far.push(*t) }
        }
        Some((rest, far))
    }

    /// A sheet pair (not stored) for the triangles of `a` and `b` near each other
    /// at the current poses: the depth of a contact found by the exact test. Sides
    /// are taken at joint values `sides`, or at the current poses (just before the
    /// contact) without them.
    pub fn sheet_pair_here(
        &mut self,
        a: usize,
        b: usize,
        near: f32,
        tol: f64,
        spacing: f64,
        sides: Option<&[f64]>,
    ) -> Option<super::depth::SheetPair> {
        let band = |l: usize, o: usize| -> Option<TriMesh> {
            let (near_tris, _) = self.split(l, o, near)?;
            let v = self.shapes[l].as_ref()?.vertices.clone();
            (!near_tris.is_empty())
                .then(|| TriMesh::new(v, near_tris).ok())
                .flatten()
        };
        let bands = [band(a, b)?, band(b, a)?];
        let Some(sides) = sides else {
            return self.sheet_pair(a, b, bands, near, tol, spacing);
        };
        let now = self.link_poses.values().to_vec();
        self.pose_links(sides);
        let pair = self.sheet_pair(a, b, bands, near, tol, spacing);
        self.pose_links(&now);
        pair
    }

    /// The sheet pair watching `bands` (`[a's, b's]`, parts of the two links) with sides
    /// taken at the current poses, looking a tolerance past the band width `near`.
    fn sheet_pair(
        &self,
        a: usize,
        b: usize,
        bands: [TriMesh; 2],
        near: f32,
        tol: f64,
        spacing: f64,
    ) -> Option<super::depth::SheetPair> {
        let pending = self.pending_sheet(a, b, bands, near, [tol, spacing])?;
        let parts = pending.parts_in(self)?;
        Some(pending.watch(parts))
    }

    /// What [`World::sheet_pair`] takes from the current poses before its points
    /// are sampled and settled; `None` when either link has no mesh or pose.
    fn pending_sheet(
        &self,
        a: usize,
        b: usize,
        bands: [TriMesh; 2],
        near: f32,
        [tol, spacing]: [f64; 2],
    ) -> Option<PendingSheet> {
        let pending = PendingSheet {
            a,
            b,
            bands,
            a_to_b: self.poses64[b]?.inverse() * self.poses64[a]?,
            centroids: [self.centroid(a)?, self.centroid(b)?],
            tol_spacing_reach: [tol, spacing, tol + near as f64],
            rest_values: self.kin.resolve(self.link_poses.values()),
        };
        pending.parts_in(self)?;
        Some(pending)
    }

    /// How `a` and `b` moved relative to each other since joint values `rest`
    /// (every joint's, mimics resolved):
    /// through the one joint between them that changed, or several.
    fn path_since(&self, a: usize, b: usize, rest: &[f64]) -> super::depth::Path {
        use super::depth::Path;
        // Mimics resolved: a follower between them moves with its leader.
        let now = self.kin.resolve(self.link_poses.values());
        let above = |mut l: usize| {
            let mut joints = Vec::new();
            // Bounded walk: a malformed tree must not loop.
            for _ in 0..=self.kin.joints.len() {
                let Some(j) = self.kin.parent_joint[l] else {
                    break;
                };
                joints.push(j);
                match &self.kin.joints[j] {
                    Some(kj) => l = kj.parent,
                    None => break,
                }
            }
            joints
        };
        let (ja, jb) = (above(a), above(b));
        let mut moved = ja
            .iter()
            .filter(|j| !jb.contains(j))
            .chain(jb.iter().filter(|j| !ja.contains(j)))
            .filter(|&&j| now.get(j) != rest.get(j));
        match (moved.next(), moved.next()) {
            (None, _) => Path::Line,
            (Some(&j), None) => {
                let Some(kj) = self.kin.joints[j].as_ref() else {
                    return Path::Line;
                };
                let frame = self.link_poses.poses().get(kj.child).copied().flatten();
                match (kj.kind.is_rotational(), kj.axis, frame) {
                    // `a`'s side turns by the joint's turn when `a` hangs below it.
                    (true, Some(axis), Some(frame)) => Path::Arc {
                        turn: if ja.contains(&j) { 1.0 } else { -1.0 } * (now[j] - rest[j]),
                        axis: frame.transform_vector3(axis).normalize_or_zero(),
                    },
                    (true, ..) => Path::Chord,
                    _ => Path::Line,
                }
            }
            _ => Path::Chord,
        }
    }

    /// The whole collision mesh of `l`, in its frame.
    fn part_mesh(&self, l: usize) -> Option<&TriMesh> {
        self.shapes[l].as_ref()?.shape.as_trimesh()
    }

    fn centroid(&self, l: usize) -> Option<glam::DVec3> {
        let v = &self.shapes[l].as_ref()?.vertices;
        let sum: glam::DVec3 = v.iter().map(|p| p.as_dvec3()).sum();
        Some(sum / v.len().max(1) as f64)
    }

    /// Sheet pair `sp`'s two links at the last poses, and the path from where
    /// its sides were taken to there.
    fn posed(
        &self,
        sp: &super::depth::SheetPair,
    ) -> Option<(DAffine3, DAffine3, super::depth::Path)> {
        let (pa, pb) = (self.poses64[sp.a]?, self.poses64[sp.b]?);
        Some((pa, pb, self.path_since(sp.a, sp.b, &sp.rest_values)))
    }

    /// The deepest excess crossing of sheet pair `sp` (stored in the world or
    /// not) at the last poses.
    pub fn loose_sheet_depth(
        &self,
        sp: &super::depth::SheetPair,
        [tol, reach]: [f64; 2],
        floor: f64,
        trails: Option<&mut [super::depth::Trail; 2]>,
    ) -> Option<super::depth::Deepest> {
        let (pa, pb, path) = self.posed(sp)?;
        sp.deepest(&pa, &pb, path, [tol, reach], floor, trails)
    }

    /// Measures the open-shell rest pair `a`–`b` by depth at the current poses:
    /// splits each link into its band within `near` of the other and the rest
    /// (tested exactly), and watches the bands' points (spaced `spacing`)
    /// against each other's faces. `None` when either band is empty.
    pub fn add_sheet_pair(
        &mut self,
        a: usize,
        b: usize,
        near: f32,
        tol: f64,
        spacing: f64,
    ) -> Option<usize> {
        self.add_split(b, a, near);
        self.add_split(a, b, near);
        let band = |w: &World, l: usize, o: usize| {
            w.part_shapes
                .get(&(l, Variant::RestPartFor(o)))
                .and_then(|s| s.as_trimesh().cloned())
        };
        let bands = [band(self, a, b)?, band(self, b, a)?];
        let pending = self.pending_sheet(a, b, bands, near, [tol, spacing])?;
        self.pending_sheets.push(pending);
        Some(self.sheet_pairs.len() + self.pending_sheets.len() - 1)
    }

    /// Lets the sheet pairs added since watch their points, in parallel: each
    /// samples its bands and settles every point's depth at rest.
    pub fn watch_sheet_pairs(&mut self) {
        use rayon::prelude::*;
        let pending = std::mem::take(&mut self.pending_sheets);
        let count = pending.len();
        // The world is not shared between threads; the meshes are.
        let jobs: Vec<(PendingSheet, [&TriMesh; 2])> = pending
            .into_iter()
            .filter_map(|p| {
                let parts = p.parts_in(self)?;
                Some((p, parts))
            })
            .collect();
        // Indices were handed out as the pairs were added: none may drop out.
        debug_assert_eq!(jobs.len(), count);
        let built: Vec<super::depth::SheetPair> = jobs
            .into_par_iter()
            .map(|(p, parts)| p.watch(parts))
            .collect();
        self.sheet_pairs
            .extend(built.into_iter().map(std::sync::Arc::new));
    }

    /// The deepest excess crossing of sheet pair `i` at the last poses, in world
    /// units and coordinates, looking `reach` past each point's allowance.
    pub fn sheet_depth(
        &mut self,
        i: usize,
        tol_reach: [f64; 2],
        floor: f64,
        trails: Option<&mut [super::depth::Trail; 2]>,
    ) -> Option<super::depth::Deepest> {
        self.pair_tests += 1;
        self.loose_sheet_depth(self.sheet_pairs.get(i)?, tol_reach, floor, trails)
    }

    /// How far (radians of a turn, world units of a slide) the one joint
    /// moving sheet pair `i` may go on from the current poses with no point
    /// deeper than its allowance plus `tol`, or 0 when less than `need`
    /// ([`super::depth::SheetPair::certified`]).
    pub fn sheet_certified(&self, i: usize, tol: f64, reach: f64, [radius, need]: [f64; 2]) -> f64 {
        let sp = self.sheet_pairs.get(i);
        sp.and_then(|sp| Some((sp, self.posed(sp)?)))
            .map_or(0.0, |(sp, (pa, pb, path))| {
                sp.certified(&pa, &pb, path, tol, reach, [radius, need])
            })
    }

    /// Whether sheet pair `i`, going on from the last poses for `travel`, stays
    /// clear all the way ([`super::depth::SheetPair::clear_along`]).
    pub fn sheet_clear_along(&self, i: usize, tol_reach: [f64; 2], travel: f64) -> bool {
        let sp = self.sheet_pairs.get(i);
        sp.and_then(|sp| Some((sp, self.posed(sp)?)))
            .is_some_and(|(sp, (pa, pb, path))| sp.clear_along(&pa, &pb, path, tol_reach, travel))
    }

    /// How far sheet pair `i`'s bands are from any point being `reach` past
    /// its allowance behind a face: their boxes' gap less both.
    pub fn sheet_clearance(&self, i: usize, reach: f64) -> f64 {
        let allowance = self.sheet_pairs.get(i).map_or(0.0, |sp| sp.max_allowance());
        self.sheet_gap(i) - reach - allowance
    }

    /// Distance between the world boxes of sheet pair `i`'s two bands.
    pub fn sheet_gap(&self, i: usize) -> f64 {
        let Some(sp) = self.sheet_pairs.get(i) else {
            return 0.0;
        };
        let (Some(pa), Some(pb)) = (self.poses[sp.a], self.poses[sp.b]) else {
            return 0.0;
        };
        let [ba, bb] = sp.band_boxes();
        let (x, y) = (ba.transform_by(&pa), bb.transform_by(&pb));
        let d = (x.mins - y.maxs).max(y.mins - x.maxs).max(Vec3::ZERO);
        d.length() as f64
    }

    /// A throw-away eroded copy of `link`, for measuring rest overlaps with direct
    /// queries (`Variant::ErodedFor(PROBE)`).
    pub fn add_eroded_probe(&mut self, link: usize, depth: f32) -> bool {
        match self.shapes[link].as_ref().and_then(|s| eroded(s, depth)) {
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

    /// Poses every body for independent joint values `q` and runs rapier's
    /// collision pipeline (broad phase and sensor narrow phase).
    pub fn set_configuration(&mut self, q: &[f64]) {
        self.pose_links(q);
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
    }

    /// Poses every link for `q` without running the pipeline: inside a sweep the
    /// candidate pairs are known and culled by their boxes, and the narrow phase's
    /// GJK tests on every overlapping pair were most of the cost (measured on PR2).
    /// Only the links below joints whose value changed are posed again.
    pub fn pose_links(&mut self, q: &[f64]) {
        let (poses, changed) = self.link_poses.update(&self.kin, q);
        for &link in changed {
            let (Some(body), Some(Some(p))) = (&self.body_of[link], poses.get(link)) else {
                continue;
            };
            let pose = to_pose(p, self.scale);
            self.poses[link] = Some(pose);
            self.poses64[link] = Some(DAffine3::from_mat3_translation(
                p.matrix3,
                p.translation * self.scale,
            ));
            if let Some(b) = self.bodies.get_mut(*body) {
                b.set_position(pose, true);
            }
        }
        self.pose_queries += 1;
    }

    /// Whether the world boxes of two copies overlap (a necessary condition for
    /// any contact, containment included).
    pub fn boxes_overlap(&self, a: usize, va: Variant, b: usize, vb: Variant) -> bool {
        let bound =
            |l: usize, v: Variant| Some(self.variant_shape(l, v)?.compute_aabb(&self.poses[l]?));
        match (bound(a, va), bound(b, vb)) {
            (Some(x), Some(y)) => x.loosened(1e-3).intersects(&y),
            _ => false,
        }
    }

    /// Pairs of colliders whose bounding volumes overlap after the last
    /// `set_configuration` (rapier's broad phase), in both orders. The narrow
    /// phase's own `intersecting` flag is not used: it was seen to go stale when
    /// bisection jumps back and forth, so callers confirm with [`World::intersects`].
    pub fn candidates(&self) -> std::collections::HashSet<((usize, Variant), (usize, Variant))> {
        self.narrow
            .intersection_pairs()
            .filter_map(|(a, b, _)| Some((*self.owner.get(&a)?, *self.owner.get(&b)?)))
            .flat_map(|(a, b)| [(a, b), (b, a)])
            .collect()
    }

    /// Whether one of the two links' closed meshes holds the other entirely
    /// (surface tests cannot see this).
    pub fn contains(&mut self, a: usize, b: usize) -> bool {
        self.pair_tests += 1;
        let margin = self.contain_margin;
        // Three vertices spread over the inner mesh, each inside and clear of the
        // outer surface: one vertex alone misreads parts that merely touch.
        let inside = |w: &World, outer: usize, inner: usize| -> bool {
            let (Some(so), Some(si), Some(po), Some(pi)) = (
                &w.shapes[outer],
                &w.shapes[inner],
                w.poses[outer],
                w.poses[inner],
            ) else {
                return false;
            };
            let n = si.vertices.len();
            let bounds = so.shape.compute_aabb(&po);
            so.closed
                && n > 0
                && [0, n / 2, n - 1].iter().all(|&k| {
                    let p = pi * si.vertices[k];
                    if !bounds.contains_local_point(p) {
                        return false;
                    }
                    let Some(mesh) = so.shape.as_trimesh() else {
                        return false;
                    };
                    let local = po.inverse_transform_point(p);
                    super::inside::winds_around(mesh, local)
                        && (mesh.project_local_point(local, false).point - local).length() > margin
                })
        };
        inside(self, a, b) || inside(self, b, a)
    }

    /// How deep (world units) sampled vertices of each link lie inside the other's
    /// closed mesh at the last poses (0 outside): up to `samples` vertices of each,
    /// `a`'s first. `None` when neither mesh is closed (no inside to measure).
    pub fn vertex_depths(&mut self, a: usize, b: usize, samples: usize) -> Option<Vec<f32>> {
        let mut out = Vec::new();
        self.each_vertex_depth(a, b, samples, None, |_, d, _| out.push(d))
            .then_some(out)
    }

    /// [`World::vertex_depths`] as one call of `f(index, depth, vertex)` per
    /// sampled vertex, in the same order; false when neither mesh is closed.
    /// With `memo`, a vertex that cannot be deeper than its limit yet
    /// ([`DepthMemo`]) is skipped: `f` is not called for it.
    pub fn each_vertex_depth(
        &mut self,
        a: usize,
        b: usize,
        samples: usize,
        mut memo: Option<&mut DepthMemo>,
        mut f: impl FnMut(usize, f32, VertexAt),
    ) -> bool {
        let mut index = 0;
        let mut depths_in = |w: &World, outer: usize, inner: usize| -> Option<()> {
            let (so, _, sampled) = w.depth_sampled(outer, inner, samples)?;
            let (po, pi) = (w.poses[outer]?, w.poses[inner]?);
            let local_bounds = so.shape.compute_local_aabb();
            for v in sampled {
                let i = index;
                index += 1;
                let p = pi * *v;
                let local = po.inverse_transform_point(p);
                if let Some(memo) = memo.as_deref()
                    && memo.below_limit(i, local)
                {
                    continue;
                }
                // Outside the mesh's own box is outside the mesh: no projection
                // needed. Inside it, the depth is the distance to the surface where
                // the mesh winds around the point ([`super::inside`]), else 0 and
                // that distance is how far the point is from getting in.
                let (depth, gap) = if !local_bounds.contains_local_point(local) {
                    let gap =
                        query::PointQuery::distance_to_local_point(&local_bounds, local, true);
                    (0.0, gap)
                } else {
                    let mesh = so.shape.as_trimesh()?;
                    let d = (mesh.project_local_point(local, false).point - local).length();
                    // No deeper than `d` whichever side it is on: within its limit it
                    // cannot count, and needs no winding number.
                    if let Some(memo) = memo.as_deref_mut()
                        && let Some(room) = memo.room_within(i, d)
                    {
                        memo.keep(i, local, room);
                        continue;
                    }
                    depth_or_gap(mesh, local, d)
                };
                if let Some(memo) = memo.as_deref_mut() {
                    memo.remember(i, local, depth, gap);
                }
                f(
                    i,
                    depth,
                    VertexAt {
                        inner,
                        outer,
                        local: *v,
                        world: p,
                    },
                );
            }
            Some(())
        };
        let [x, y] = depth_sides(a, b).map(|(outer, inner)| depths_in(self, outer, inner));
        self.pair_tests += 1;
        x.is_some() || y.is_some()
    }

    /// The shapes of `outer` and `inner`, and the vertices of `inner` measured
    /// in `outer` (evenly strided down to `samples`): [`World::each_vertex_depth`]
    /// numbers them in this order, side by side as [`depth_sides`] lists them;
    /// `None` when `outer` is not closed.
    #[allow(clippy::type_complexity)]
    fn depth_sampled(
        &self,
        outer: usize,
        inner: usize,
        samples: usize,
    ) -> Option<(
        &LinkShape,
        &LinkShape,
        std::iter::StepBy<std::slice::Iter<'_, Vec3>>,
    )> {
        let (so, si) = (self.shapes[outer].as_ref()?, self.shapes[inner].as_ref()?);
        if !so.closed {
            return None;
        }
        let stride = si.vertices.len().div_ceil(samples.max(1)).max(1);
        Some((so, si, si.vertices.iter().step_by(stride)))
    }

    /// Whether no sampled vertex of rest pair `a`–`b` (the vertices
    /// [`World::each_vertex_depth`] measures, in its order, their limits and
    /// rooms in `memo`) can count while `mover`, the one of the two that moves
    /// (posed `mover_rest` at the reference), goes on from the last poses for
    /// `travel` of its one joint `motion` the way `dir` ([`super::held`]): none
    /// gets deeper than its limit, or stays within `tol` of its own part's rest
    /// volume as the mover sees it (a vertex of a faceted pin turning in its
    /// bore goes deeper as it turns, yet stays on the pin's rest surface).
    #[allow(clippy::too_many_arguments)]
    pub fn depth_holds(
        &self,
        (a, b): (usize, usize),
        samples: usize,
        memo: &mut DepthMemo,
        (mover, motion, dir): (usize, &super::clearance::Motion, f64),
        mover_rest: &DAffine3,
        tol: f64,
        travel: f64,
    ) -> bool {
        // A follower's turn can have either sign: only the swept joint's own motion.
        let [joint] = motion.chain.as_slice() else {
            return false;
        };
        if joint.gain != 1.0 {
            return false;
        }
        let Some(axis) = joint.axis.try_normalize() else {
            return false;
        };
        let (Some(pa), Some(pb)) = (self.poses64[a], self.poses64[b]) else {
            return false;
        };
        let pose = |l: usize| if l == a { pa } else { pb };
        let way = dir.signum();
        let end = travel * if joint.rotational { 1.0 } else { motion.unit };
        let stretch = super::wave::Stretch::new(end);
        let rounding = f64::from(DepthMemo::ROUNDING);
        let mut index = 0;
        let mut held_in = |outer: usize, inner: usize| -> bool {
            // Nothing of these two is measured: nothing can count.
            let Some((so, si, sampled)) = self.depth_sampled(outer, inner, samples) else {
                return true;
            };
            let Some(mesh) = so.shape.as_trimesh() else {
                return true;
            };
            let Some(own_mesh) = si.shape.as_trimesh() else {
                return false;
            };
            let (po, pi) = (pose(outer), pose(inner));
            let inner_to_outer = po.inverse() * pi;
            // How the vertex goes on, seen from `outer` (the mover's own turn or slide
            // carried into the still part's frame, or the reverse in the mover's), and
            // against its own part at rest, as the probe asks it (the mover's vertex
            // against the mover's rest pose, going on as it goes; the still part's
            // vertex carried back by the mover's motion, going the other way). Each
            // as a map from `inner`'s frame, the line turned about, and the way.
            type Seen = (DAffine3, (DVec3, DVec3), f64);
            let (seen, own): (Seen, Seen) = match inner == mover {
                true => (
                    (
                        inner_to_outer,
                        (
                            inner_to_outer.transform_point3(joint.origin),
                            inner_to_outer.transform_vector3(axis),
                        ),
                        way,
                    ),
                    (mover_rest.inverse() * pi, (joint.origin, axis), way),
                ),
                false => {
                    let back = pi.inverse() * *mover_rest;
                    let carried = (
                        back.transform_point3(joint.origin),
                        back.transform_vector3(axis),
                    );
                    (
                        (inner_to_outer, (joint.origin, axis), -way),
                        (back * pose(mover).inverse() * pi, carried, -way),
                    )
                }
            };
            let track_of = |(map, (c, u), sign): &Seen, v: DVec3| {
                let x = map.transform_point3(v);
                match joint.rotational {
                    true => super::wave::Track::turn(x, *u * *sign, *c),
                    false => super::wave::Track::slide(x, *u * *sign),
                }
            };
            for v in sampled {
                let i = index;
                index += 1;
                let Some(limit) = memo.limits.get(i) else {
                    continue;
                };
                let x = inner_to_outer.transform_point3(v.as_dvec3());
                let track = track_of(&seen, v.as_dvec3());
                let limit = f64::from(*limit);
                use super::held::{held_by_a_face, moves_within, stays_out};
                // Cheapest first: the last measure's room, the vertex's own rest
                // surface, and only then a new measure where it is now.
                let room = memo.room_now(i, x.as_vec3()).map(f64::from);
                if room.is_some_and(|r| moves_within(&track, &stretch, r, rounding)) {
                    continue;
                }
                if held_by_a_face(
                    own_mesh,
                    &track_of(&own, v.as_dvec3()),
                    &stretch,
                    tol,
                    rounding,
                ) {
                    continue;
                }
                // Measured again where it is, as the sweep's own measure would, for
                // the next certificate and sample too.
                let local = x.as_vec3();
                let d = (mesh.project_local_point(local, false).point - local).length();
                let (depth, gap) = depth_or_gap(mesh, local, d);
                // Outside, or on the surface, where no face lets it stay out.
                let out = depth == 0.0;
                memo.remember(i, local, depth, gap);
                let room = limit + f64::from(gap - depth) - rounding;
                let held = moves_within(&track, &stretch, room, rounding)
                    || (out && stays_out(mesh, &track, &stretch, rounding))
                    || held_by_a_face(mesh, &track, &stretch, limit, rounding);
                if !held {
                    return false;
                }
            }
            true
        };
        depth_sides(a, b)
            .into_iter()
            .all(|(outer, inner)| held_in(outer, inner))
    }

    /// How far `p` lies outside `link` posed at `frame` (both in world units):
    /// 0 inside a closed mesh, else the distance to its surface.
    pub fn outside(&self, link: usize, frame: &DAffine3, p: Vec3) -> f32 {
        let Some(s) = self.shapes[link].as_ref() else {
            return f32::INFINITY;
        };
        let pose = to_pose(frame, 1.0);
        let local = pose.inverse_transform_point(p);
        let Some(mesh) = s.shape.as_trimesh() else {
            return f32::INFINITY;
        };
        let inside = s.closed
            && mesh.local_aabb().contains_local_point(local)
            && super::inside::winds_around(mesh, local);
        match inside {
            true => 0.0,
            false => (mesh.project_local_point(local, false).point - local).length(),
        }
    }

    /// The f64 pose of `link` at the last configuration (world units).
    pub fn pose64(&self, link: usize) -> Option<DAffine3> {
        self.poses64[link]
    }

    /// Two copies' triangle meshes and their f64 poses at the last configuration;
    /// `None` when either copy does not exist (no triangles on that side).
    fn posed_meshes(
        &self,
        a: (usize, Variant),
        b: (usize, Variant),
    ) -> Option<(&TriMesh, DAffine3, &TriMesh, DAffine3)> {
        let ma = self.variant_shape(a.0, a.1)?.as_trimesh()?;
        let mb = self.variant_shape(b.0, b.1)?.as_trimesh()?;
        Some((ma, self.poses64[a.0]?, mb, self.poses64[b.0]?))
    }

    /// Direct surface test of two copies at the last poses.
    pub fn intersects(&mut self, a: usize, va: Variant, b: usize, vb: Variant) -> bool {
        self.pair_tests += 1;
        // The parts of a rest pair resting on each other touch by design: only
        // passing through counts for them (two doors on one hinge line slide on
        // each other's edges in one plane as either turns).
        let rest_part = |v| matches!(v, Variant::RestPartFor(_) | Variant::OtherPartFor(_));
        let meet = match rest_part(va) || rest_part(vb) {
            true => super::exact::meshes_cross,
            false => super::exact::meshes_intersect,
        };
        self.posed_meshes((a, va), (b, vb))
            .is_some_and(|(ma, pa, mb, pb)| meet(ma, &pa, mb, &pb))
    }

    /// Whether the plain meshes of `a` and `b` come within `d` (world units) of
    /// each other at the last poses.
    pub fn within(&mut self, a: usize, b: usize, d: f64) -> bool {
        self.pair_tests += 1;
        if self.aabb_gap(a, b) > d {
            return false;
        }
        self.posed_meshes((a, Variant::Plain), (b, Variant::Plain))
            .is_some_and(|(ma, pa, mb, pb)| super::clearance::meshes_within(ma, &pa, mb, &pb, d))
    }

    /// Whether two copies certainly stay apart while the swept joint travels
    /// `travel` either way from the last poses (or with `onward`, its sign, that
    /// way only), each moving as its `Motion` says. A copy that does not exist is
    /// never hit.
    pub fn apart(
        &mut self,
        (a, va): (usize, Variant),
        (b, vb): (usize, Variant),
        travel: f64,
        motion: [Option<&super::clearance::Motion>; 2],
        onward: Option<f64>,
    ) -> bool {
        self.posed_meshes((a, va), (b, vb))
            .is_none_or(|(ma, pa, mb, pb)| {
                super::clearance::meshes_apart(ma, &pa, mb, &pb, travel, motion, onward)
            })
    }

    fn variant_shape(&self, link: usize, variant: Variant) -> Option<&SharedShape> {
        match variant {
            Variant::Plain => self.shapes[link].as_ref().map(|s| &s.shape),
            Variant::ErodedFor(o) => self.eroded_shapes.get(&(link, o)),
            Variant::RestPartFor(_) | Variant::OtherPartFor(_) => {
                self.part_shapes.get(&(link, variant))
            }
        }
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
    /// The middle of the overlap of the two links' world bounding boxes (asset
    /// units): where a contained part meets its container, as no surfaces cross.
    pub fn overlap_midpoint(&self, a: usize, b: usize) -> [f64; 3] {
        let bound = |l: usize| Some(self.shapes[l].as_ref()?.shape.compute_aabb(&self.poses[l]?));
        let p = match (bound(a), bound(b)) {
            (Some(x), Some(y)) => (x.mins.max(y.mins) + x.maxs.min(y.maxs)) * 0.5,
            _ => return [f64::NAN; 3],
        };
        let s = self.scale;
        [p.x as f64 / s, p.y as f64 / s, p.z as f64 / s]
    }

    /// `None` when those two copies do not touch.
    pub fn contact_point(&self, a: usize, va: Variant, b: usize, vb: Variant) -> Option<[f64; 3]> {
        let (sa, sb) = (self.variant_shape(a, va)?, self.variant_shape(b, vb)?);
        let (pa, pb) = (self.poses[a]?, self.poses[b]?);
        let p = match query::contact(&pa, sa.as_ref(), &pb, sb.as_ref(), 0.0) {
            Ok(Some(c)) => (c.point1 + c.point2) * 0.5,
            Ok(None) => return None,
            // No contact manifold for this shape pair: the middle of the boxes' overlap.
            Err(_) => {
                let (ba, bb) = (sa.compute_aabb(&pa), sb.compute_aabb(&pb));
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
/// The two sides of a vertex-depth pair, `(outer, inner)`: `a`'s vertices in
/// `b`, then `b`'s in `a`, the order their vertices are numbered in.
fn depth_sides(a: usize, b: usize) -> [(usize, usize); 2] {
    [(b, a), (a, b)]
}

/// A point `d` from `mesh`'s surface (its own frame): `(d, 0)` deep where the
/// mesh winds around it ([`super::inside`]), else `(0, d)`, that far from
/// getting in.
fn depth_or_gap(mesh: &TriMesh, local: Vec3, d: f32) -> (f32, f32) {
    match super::inside::winds_around(mesh, local) {
        true => (d, 0.0),
        false => (0.0, d),
    }
}

fn trimesh(vertices: Vec<Vec3>, triangles: Vec<[u32; 3]>, oriented: bool) -> Option<SharedShape> {
    let flags = if oriented {
        TriMeshFlags::ORIENTED
    } else {
        TriMeshFlags::empty()
    };
    SharedShape::trimesh_with_flags(vertices, triangles, flags).ok()
}

/// A copy of `s` eroded by `depth`. It has the same triangles, so the original's
/// BVH is refitted to the moved vertices rather than built again: building was
/// most of the time of checking small assets, as rest contacts try several depths.
fn eroded(s: &LinkShape, depth: f32) -> Option<SharedShape> {
    let directions = s
        .erosion
        .get_or_init(|| topology::erosion_directions(&s.vertices, &s.triangles));
    let vertices = topology::erode_along(&s.vertices, directions, depth);
    match s.shape.as_trimesh() {
        Some(mesh) if mesh.vertices() == s.vertices.as_slice() => {
            let mut copy = mesh.clone();
            copy.set_vertices(&vertices);
            Some(SharedShape::new(copy))
        }
        _ => trimesh(vertices, s.triangles.clone(), false),
    }
}

fn to_pose(p: &DAffine3, scale: f64) -> Pose {
    let (_, rot, t) = p.to_scale_rotation_translation();
    Pose::from_parts((t * scale).as_vec3(), rot.as_quat().normalize())
}
