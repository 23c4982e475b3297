//! Writes an animated cabinet GLB: `cargo run --example glb_example [out.glb]`
//! (default `/tmp/articheck-example.glb`). The door swings 0 → 90° over two seconds.

use articheck::export::glb::{AnimationClip, GlbNode, NodeTrack, save_glb};
use articheck::render::demo;
use glam::{Quat, Vec3};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "/tmp/articheck-example.glb".into());
    let hinge = Vec3::new(0.2, 0.3, 0.0);
    let nodes = vec![
        GlbNode {
            mesh: Some(demo::box_mesh(
                Vec3::new(-0.2, -0.3, 0.0),
                Vec3::new(0.2, 0.3, 0.8),
            )),
            color: Some([0.72, 0.72, 0.72, 1.0]),
            ..GlbNode::new("body", None)
        },
        GlbNode {
            mesh: Some(demo::box_mesh(
                Vec3::new(0.0, -0.6, 0.02),
                Vec3::new(0.02, 0.0, 0.78),
            )),
            color: Some([0.30, 0.52, 0.90, 1.0]),
            translation: hinge,
            ..GlbNode::new("door", Some(0))
        },
    ];
    let times: Vec<f32> = (0..=8).map(|i| i as f32 * 0.25).collect();
    let rotations = times
        .iter()
        .map(|t| Quat::from_rotation_z(t / 2.0 * 90f32.to_radians()))
        .collect();
    let clip = AnimationClip {
        name: "door_open".into(),
        tracks: vec![NodeTrack {
            node: 1,
            translations: vec![hinge; times.len()],
            rotations,
        }],
        times,
    };
    save_glb(out.as_ref(), &nodes, &[clip])?;
    println!("wrote {out}");
    Ok(())
}
