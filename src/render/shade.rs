//! Turning a [`HitBuffer`] into a picture: headlight Lambert, style tints, outlines, markers.

use super::camera::Camera;
use super::image::RgbImage;
use super::raycast::{Hit, HitBuffer};
use super::scene::{Marker, Scene};
use glam::{Vec2, Vec3};
use rayon::prelude::*;

pub const MARKER_RGB: [u8; 3] = [220, 0, 0];
/// Ring around markers so they stay distinct on a red (highlighted) part.
pub const MARKER_RING_RGB: [u8; 3] = [255, 255, 255];

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadeOptions {
    pub background: [u8; 3],
    /// Light reaching faces seen edge-on, so they stay readable rather than black.
    pub ambient: f32,
    /// Darken pixels where the part changes or the surface creases: cheap, and it makes
    /// flat-shaded boxes legible without ambient occlusion.
    pub outlines: bool,
    /// On-screen marker radius floor in pixels, so a distant contact never disappears.
    pub min_marker_px: f32,
}

impl Default for ShadeOptions {
    fn default() -> ShadeOptions {
        ShadeOptions {
            background: [255, 255, 255],
            ambient: 0.3,
            outlines: true,
            min_marker_px: 3.0,
        }
    }
}

/// Normals closer than this (cosine) across neighbouring pixels count as a crease.
const CREASE_COS: f32 = 0.8;
const OUTLINE_FACTOR: f32 = 0.45;
/// How dark a fully occluded pixel gets (when occlusion was computed): not black, so
/// crevices stay readable.
const AO_STRENGTH: f32 = 0.6;

pub fn shade(scene: &Scene, camera: &Camera, hits: &HitBuffer, opts: &ShadeOptions) -> RgbImage {
    let (w, h) = (hits.width, hits.height);
    let mut img = RgbImage::new(w, h, opts.background);
    img.data
        .par_chunks_mut(3 * w.max(1) as usize)
        .enumerate()
        .for_each(|(y, row)| {
            for x in 0..w {
                let Some(hit) = hits.get(x, y as u32) else {
                    continue;
                };
                let (_, dir) = camera.ray(x as f32 + 0.5, y as f32 + 0.5, w, h);
                let mut c = shade_hit(scene, hit, dir, opts.ambient);
                if let Some(occ) = &hits.occlusion {
                    c *= 1.0 - AO_STRENGTH * (1.0 - occ[y * w as usize + x as usize]);
                }
                if opts.outlines && is_edge(hits, x, y as u32, hit) {
                    c *= OUTLINE_FACTOR;
                }
                row[3 * x as usize..3 * x as usize + 3].copy_from_slice(&to_rgb8(c));
            }
        });
    for m in &scene.markers {
        draw_marker(&mut img, camera, m, opts.min_marker_px);
    }
    img
}

/// Headlight Lambert, two-sided: real-world meshes often have inconsistent winding, and a
/// back face turned black would read as a hole.
fn shade_hit(scene: &Scene, hit: &Hit, dir: Vec3, ambient: f32) -> Vec3 {
    let base = scene.parts[hit.part as usize].style.base_color();
    let lambert = hit.normal.dot(-dir).abs();
    base * (ambient + (1.0 - ambient) * lambert)
}

fn is_edge(hits: &HitBuffer, x: u32, y: u32, hit: &Hit) -> bool {
    let neighbours = [
        (x.wrapping_sub(1), y),
        (x + 1, y),
        (x, y.wrapping_sub(1)),
        (x, y + 1),
    ];
    neighbours
        .into_iter()
        .filter(|&(nx, ny)| nx < hits.width && ny < hits.height)
        .any(|(nx, ny)| match hits.get(nx, ny) {
            None => true,
            // |cos|: a flipped neighbour (inconsistent winding) is the same flat surface.
            Some(n) => n.part != hit.part || n.normal.dot(hit.normal).abs() < CREASE_COS,
        })
}

fn to_rgb8(c: Vec3) -> [u8; 3] {
    let q = |v: f32| (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8;
    [q(c.x), q(c.y), q(c.z)]
}

/// A screen-space disc with the marker's projected radius, drawn without a depth test (see
/// [`Marker`]). Pixels whose centre lies within the radius are filled.
fn draw_marker(img: &mut RgbImage, camera: &Camera, m: &Marker, min_px: f32) {
    let Some((c, z)) = camera.project(m.position, img.width, img.height) else {
        return;
    };
    let r = (m.radius * camera.pixels_per_unit(z, img.height)).max(min_px);
    let ring = r + 1.5;
    let (x0, x1) = (
        (c.x - ring).floor().max(0.0),
        (c.x + ring).ceil().min(img.width as f32),
    );
    let (y0, y1) = (
        (c.y - ring).floor().max(0.0),
        (c.y + ring).ceil().min(img.height as f32),
    );
    for y in y0 as u32..y1.max(y0) as u32 {
        for x in x0 as u32..x1.max(x0) as u32 {
            let d = (Vec2::new(x as f32 + 0.5, y as f32 + 0.5) - c).length();
            if d <= r {
                img.put(x, y, MARKER_RGB);
            } else if d <= ring {
                img.put(x, y, MARKER_RING_RGB);
            }
        }
    }
}
