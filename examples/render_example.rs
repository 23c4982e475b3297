//! Renders the generated cabinet scene: `cargo run --release --example render_example [out.png]`.
//! Writes the iso view to the given path (default `/tmp/render-example.png`) and a contact
//! sheet of all presets next to it (`<stem>-sheet.png`).

use articheck::render::sheet::{SheetOptions, Tile, contact_sheet};
use articheck::render::{Preset, SceneBvh, ShadeOptions, ViewSpec, ao, demo, shade};
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "/tmp/render-example.png".into()),
    );
    let scene = demo::cabinet_scene(35.0);
    let aabb = scene.aabb().ok_or("empty scene")?;
    let bvh = SceneBvh::build(&scene);
    let render = |spec: ViewSpec, w: u32, h: u32| {
        let camera = spec.camera(aabb, w as f32 / h as f32);
        let mut hits = bvh.trace(&camera, w, h);
        ao::add_occlusion(&bvh, &mut hits, 16, ao::default_radius(aabb));
        shade::shade(&scene, &camera, &hits, &ShadeOptions::default())
    };
    render("iso".parse()?, 800, 600).save_png(&out)?;
    let tiles: Vec<Tile> = Preset::ALL
        .iter()
        .map(|&p| Tile {
            caption: p.name().to_string(),
            image: render(ViewSpec::preset(p), 320, 240),
        })
        .collect();
    let sheet_path = out.with_file_name(format!(
        "{}-sheet.png",
        out.file_stem().and_then(|s| s.to_str()).unwrap_or("render")
    ));
    contact_sheet(&tiles, &SheetOptions::default()).save_png(&sheet_path)?;
    println!("wrote {} and {}", out.display(), sheet_path.display());
    Ok(())
}
