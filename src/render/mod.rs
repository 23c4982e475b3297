//! A small CPU ray-caster for looking at articulated assets.
//!
//! One primary ray per pixel is traced once into a [`HitBuffer`]; every output (the shaded
//! picture, the depth and normal maps) is derived from that buffer, so they agree pixel for
//! pixel and the expensive part is paid once.
//!
//! Conventions shared by every module here: world coordinates are the URDF's (metres, Z up);
//! pixel `(0, 0)` is the top-left corner and pixel `(x, y)` covers `[x, x+1) × [y, y+1)`, so a
//! pixel's centre is at `(x + 0.5, y + 0.5)`.

pub mod ao;
pub mod camera;
pub mod demo;
pub mod image;
pub mod maps;
pub mod raycast;
pub mod scene;
pub mod shade;
pub mod sheet;

pub use camera::{Camera, Preset, Projection, ViewSpec};
pub use image::RgbImage;
pub use raycast::{Hit, HitBuffer, SceneBvh};
pub use scene::{Marker, PartStyle, Scene, ScenePart};
pub use shade::ShadeOptions;

/// Traces `scene` once and shades it: the common one-call path.
pub fn render(scene: &Scene, camera: &Camera, width: u32, height: u32) -> RgbImage {
    let bvh = SceneBvh::build(scene);
    let hits = bvh.trace(camera, width, height);
    shade::shade(scene, camera, &hits, &ShadeOptions::default())
}
