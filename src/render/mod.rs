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
pub mod asset;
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

/// Traces `scene` once and shades it: the common one-call path (no ambient occlusion).
pub fn render(scene: &Scene, camera: &Camera, width: u32, height: u32) -> RgbImage {
    let bvh = SceneBvh::build(scene);
    let hits = bvh.trace(camera, width, height);
    shade::shade(scene, camera, &hits, &ShadeOptions::default())
}

/// A sensible `ao_samples` for [`render_sheet`] on small assets; pass 0 to turn it off. At 8
/// samples occlusion costs up to ~9× a plain render on dense meshes (rays leaving a surface of
/// a million tiny triangles traverse many leaves before escaping; see `benches/render.rs`),
/// so keep it for small tiles or few-thousand-triangle assets.
pub const SHEET_AO_SAMPLES: u32 = 8;

/// Renders `scene` from each `(caption, view)` into one captioned contact sheet, building the
/// BVH once. Each view is framed to the whole scene (markers included).
pub fn render_sheet(
    scene: &Scene,
    views: &[(String, ViewSpec)],
    tile_width: u32,
    tile_height: u32,
    ao_samples: u32,
) -> RgbImage {
    let bvh = SceneBvh::build(scene);
    let aabb = scene
        .aabb()
        .unwrap_or((glam::Vec3::splat(-1.0), glam::Vec3::splat(1.0)));
    let aspect = tile_width as f32 / tile_height as f32;
    let tiles: Vec<sheet::Tile> = views
        .iter()
        .map(|(caption, view)| {
            let camera = view.camera(aabb, aspect);
            let mut hits = bvh.trace(&camera, tile_width, tile_height);
            if ao_samples > 0 {
                ao::add_occlusion(&bvh, &mut hits, ao_samples, ao::default_radius(aabb));
            }
            let image = shade::shade(scene, &camera, &hits, &ShadeOptions::default());
            sheet::Tile {
                caption: caption.clone(),
                image,
            }
        })
        .collect();
    sheet::contact_sheet(&tiles, &sheet::SheetOptions::default())
}
