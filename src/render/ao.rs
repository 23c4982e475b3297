//! Cheap ambient occlusion: a few short cosine-distributed rays per hit pixel.
//!
//! Deterministic (the sample pattern depends only on the pixel), so renders are reproducible
//! and identical whatever the thread count. Off unless asked for: it multiplies the ray
//! count, and on the 1M-triangle bench 8 samples cost ~9× the primary render
//! (`benches/render.rs`).

use super::raycast::{HitBuffer, SceneBvh};
use glam::Vec3;
use rayon::prelude::*;

/// A radius that reads well for a whole asset in view: a tenth of its bounding-box diagonal.
pub fn default_radius(aabb: (Vec3, Vec3)) -> f32 {
    0.1 * (aabb.1 - aabb.0).length()
}

/// Fills `hits.occlusion` with the unoccluded fraction of `samples` rays of length `radius`
/// over the hemisphere facing the viewer. Background pixels get 1.
pub fn add_occlusion(bvh: &SceneBvh, hits: &mut HitBuffer, samples: u32, radius: f32) {
    let (w, h, camera) = (hits.width, hits.height, hits.camera);
    let samples = samples.max(1);
    // Far enough off the surface to miss the triangle the ray leaves, scaled with the radius
    // so the offset is meaningful for millimetre parts and room-sized assets alike.
    let eps = radius * 1e-3;
    let mut occ = vec![1.0f32; hits.hits.len()];
    occ.par_chunks_mut(w.max(1) as usize)
        .enumerate()
        .for_each(|(y, row)| {
            for (x, v) in row.iter_mut().enumerate() {
                let Some(hit) = hits.hits[y * w as usize + x] else {
                    continue;
                };
                let (o, d) = camera.ray(x as f32 + 0.5, y as f32 + 0.5, w, h);
                let n = if hit.normal.dot(d) > 0.0 {
                    -hit.normal
                } else {
                    hit.normal
                };
                let p = o + d * hit.t + n * eps;
                let seed = pixel_hash(x as u32, y as u32);
                let open = (0..samples)
                    .filter(|&i| !bvh.occluded(p, sample_dir(n, i, samples, seed), radius))
                    .count();
                *v = open as f32 / samples as f32;
            }
        });
    hits.occlusion = Some(occ);
}

/// Cosine-weighted direction `i` of `n`: stratified in elevation, golden-ratio spaced and
/// per-pixel rotated in azimuth, so neighbouring pixels average out each other's banding.
fn sample_dir(n: Vec3, i: u32, count: u32, seed: f32) -> Vec3 {
    let u1 = (i as f32 + 0.5) / count as f32;
    let u2 = (i as f32 * 0.618_034 + seed).fract();
    let (r, phi) = (u1.sqrt(), std::f32::consts::TAU * u2);
    let (t, b) = n.any_orthonormal_pair();
    (t * (r * phi.cos()) + b * (r * phi.sin()) + n * (1.0 - u1).sqrt()).normalize()
}

/// A 0..1 value per pixel with no visible structure (integer hash, then scaled).
fn pixel_hash(x: u32, y: u32) -> f32 {
    let mut v = x.wrapping_mul(0x9E37_79B1) ^ y.wrapping_mul(0x85EB_CA77);
    v ^= v >> 15;
    v = v.wrapping_mul(0x2C1B_3C6D);
    v ^= v >> 12;
    (v >> 8) as f32 / (1u32 << 24) as f32
}
