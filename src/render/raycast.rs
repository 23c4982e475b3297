//! Closest-hit ray casting over every triangle of a [`Scene`].
//!
//! One BVH over all parts (a few parts of up to ~1M triangles do not need a two-level
//! TLAS/BLAS). obvhs reorders primitives while building; we reorder our triangle copy and
//! id table the same way once, so traversal never needs the `primitive_indices` indirection.

use super::camera::Camera;
use super::scene::Scene;
use glam::{Vec3, Vec3A};
use obvhs::BvhBuildParams;
use obvhs::bvh2::Bvh2;
use obvhs::cwbvh::CwBvh;
use obvhs::ray::{Ray, RayHit};
use obvhs::triangle::Triangle;
use rayon::prelude::*;
use std::time::Duration;

/// Which obvhs hierarchy to build. [`BvhKind::Bvh2`] is the default: on the 1M-triangle
/// bench it both builds and traverses faster than the compressed wide BVH on this CPU
/// (see `benches/render.rs`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum BvhKind {
    #[default]
    Bvh2,
    CwBvh,
}

enum Accel {
    Empty,
    Bvh2(Bvh2),
    CwBvh(CwBvh),
}

/// Where a primary ray first meets the scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Distance from the ray origin along the (unit) ray direction.
    pub t: f32,
    /// Distance along the camera's view axis (z-depth), what depth maps store.
    pub depth: f32,
    /// Index into `Scene::parts`.
    pub part: u32,
    /// Index into that part's `mesh.triangles`.
    pub triangle: u32,
    /// Unit geometric normal of the triangle as wound (`(b − a) × (c − a)`), in world
    /// coordinates. Not flipped towards the viewer: a map of these shows inverted winding.
    pub normal: Vec3,
}

/// A BVH over a scene's triangles, ready for ray queries.
pub struct SceneBvh {
    accel: Accel,
    /// Triangles in BVH primitive order.
    tris: Vec<Triangle>,
    /// `(part, triangle)` per BVH primitive.
    ids: Vec<(u32, u32)>,
}

/// All primary hits of one image, row-major, `None` where the ray saw background.
pub struct HitBuffer {
    pub width: u32,
    pub height: u32,
    pub camera: Camera,
    pub hits: Vec<Option<Hit>>,
    /// Per-pixel ambient visibility in 0..1 (1 = open), when [`super::ao::add_occlusion`]
    /// has been run; shading darkens by it.
    pub occlusion: Option<Vec<f32>>,
}

impl HitBuffer {
    pub fn get(&self, x: u32, y: u32) -> Option<&Hit> {
        self.hits[(y * self.width + x) as usize].as_ref()
    }
}

impl SceneBvh {
    pub fn build(scene: &Scene) -> SceneBvh {
        SceneBvh::build_with(scene, BvhKind::default(), BvhBuildParams::fast_build())
    }

    /// Non-finite and zero-area triangles are left out: a ray cannot meaningfully hit them
    /// and non-finite bounds would poison the hierarchy.
    pub fn build_with(scene: &Scene, kind: BvhKind, params: BvhBuildParams) -> SceneBvh {
        let (tris, ids) = collect_triangles(scene);
        if tris.is_empty() {
            return SceneBvh {
                accel: Accel::Empty,
                tris,
                ids,
            };
        }
        let mut t = Duration::default();
        let (accel, order) = match kind {
            BvhKind::Bvh2 => {
                let bvh = obvhs::bvh2::builder::build_bvh2_from_tris(&tris, params, &mut t);
                let order = bvh.primitive_indices.clone();
                (Accel::Bvh2(bvh), order)
            }
            BvhKind::CwBvh => {
                let bvh = obvhs::cwbvh::builder::build_cwbvh_from_tris(&tris, params, &mut t);
                let order = bvh.primitive_indices.clone();
                (Accel::CwBvh(bvh), order)
            }
        };
        let tris = order.iter().map(|&i| tris[i as usize]).collect();
        let ids = order.iter().map(|&i| ids[i as usize]).collect();
        SceneBvh { accel, tris, ids }
    }

    /// Number of primitives in the hierarchy (can exceed the input when the build splits).
    pub fn primitive_count(&self) -> usize {
        self.tris.len()
    }

    /// Closest hit along `origin + t·dir` for `t` in `[0, ∞)`, `dir` of unit length.
    /// `depth` of the returned hit is left equal to `t`; [`SceneBvh::trace`] fills it in.
    pub fn closest_hit(&self, origin: Vec3, dir: Vec3) -> Option<Hit> {
        let ray = Ray::new_inf(Vec3A::from(origin), Vec3A::from(dir));
        let mut hit = RayHit::none();
        let intersect = |r: &Ray, id: usize| self.tris[id].intersect(r);
        let found = match &self.accel {
            Accel::Empty => false,
            Accel::Bvh2(b) => b.ray_traverse(ray, &mut hit, intersect),
            Accel::CwBvh(b) => b.ray_traverse(ray, &mut hit, intersect),
        };
        if !found || !hit.t.is_finite() {
            return None;
        }
        let id = hit.primitive_id as usize;
        let (part, triangle) = self.ids[id];
        let normal = Vec3::from(self.tris[id].compute_normal());
        Some(Hit {
            t: hit.t,
            depth: hit.t,
            part,
            triangle,
            normal,
        })
    }

    /// Whether anything lies along `origin + t·dir` for `t` in `[0, max_t)`. Stops at the first
    /// hit found, so it is much cheaper than [`SceneBvh::closest_hit`] for shadow-like rays.
    pub fn occluded(&self, origin: Vec3, dir: Vec3, max_t: f32) -> bool {
        let ray = Ray::new(Vec3A::from(origin), Vec3A::from(dir), 0.0, max_t);
        let intersect = |r: &Ray, id: usize| self.tris[id].intersect(r);
        match &self.accel {
            Accel::Empty => false,
            Accel::Bvh2(b) => !b.ray_traverse_miss(ray, intersect),
            Accel::CwBvh(b) => !b.ray_traverse_miss(ray, intersect),
        }
    }

    /// One ray through each pixel centre, rows in parallel on the current rayon pool (so a
    /// caller's `ThreadPool::install` decides the thread count).
    pub fn trace(&self, camera: &Camera, width: u32, height: u32) -> HitBuffer {
        let forward = camera.basis().forward;
        let mut hits = vec![None; width as usize * height as usize];
        hits.par_chunks_mut(width.max(1) as usize)
            .enumerate()
            .for_each(|(y, row)| {
                for (x, px) in row.iter_mut().enumerate() {
                    let (o, d) = camera.ray(x as f32 + 0.5, y as f32 + 0.5, width, height);
                    *px = self.closest_hit(o, d).map(|h| Hit {
                        depth: h.t * d.dot(forward),
                        ..h
                    });
                }
            });
        HitBuffer {
            width,
            height,
            camera: *camera,
            hits,
            occlusion: None,
        }
    }
}

fn collect_triangles(scene: &Scene) -> (Vec<Triangle>, Vec<(u32, u32)>) {
    let mut tris = Vec::with_capacity(scene.triangle_count());
    let mut ids = Vec::with_capacity(scene.triangle_count());
    for (p, part) in scene.parts.iter().enumerate() {
        for i in 0..part.mesh.triangles.len() {
            let Some([a, b, c]) = part.mesh.corners(i) else {
                continue;
            };
            let usable = a.is_finite()
                && b.is_finite()
                && c.is_finite()
                && (b - a).cross(c - a) != Vec3::ZERO;
            if usable {
                tris.push(Triangle {
                    v0: a.into(),
                    v1: b.into(),
                    v2: c.into(),
                });
                ids.push((p as u32, i as u32));
            }
        }
    }
    (tris, ids)
}
