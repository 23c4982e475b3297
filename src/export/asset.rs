//! A loaded asset as glTF: the link tree as nodes (visual meshes in the link frames) and one
//! animation clip per movable joint sweeping its range.
//!
//! Node `i` is link `i` (then the writer's Z-up→Y-up root, last). A link's rest transform is
//! its parent joint's origin times the joint's motion at the reference pose. Links not
//! attached to a root (cycles) hang under the root at identity.
//!
//! Clip per independent movable joint (mimic followers are not clips of their own; they move
//! along in their leader's clip). Range: the declared limits, or one full turn for a
//! continuous joint; prismatic joints without usable limits are skipped. Every clip has one
//! track (translation + rotation, so two channels) for the leader's child link and one per
//! follower's child link; the rest of the asset stays at the reference pose.

use super::glb::{AnimationClip, GlbError, GlbNode, NodeTrack, save_glb};
use crate::model::Asset;
use crate::model::kinematics::{KinJoint, Kinematics};
use crate::model::urdf::JointType;
use crate::render::asset::{AssetView, is_movable};
use crate::render::scene::PartStyle;
use glam::{DAffine3, DQuat, Quat, Vec3};
use std::path::Path;

/// Seconds per clip, whatever the number of states.
pub const CLIP_SECONDS: f32 = 2.0;

pub struct AssetGltf {
    pub nodes: Vec<GlbNode>,
    pub clips: Vec<AnimationClip>,
}

fn local(j: &KinJoint, q: f64) -> (Vec3, Quat) {
    let t: DAffine3 = j.origin * Kinematics::motion(j, q);
    let (_, r, tr) = t.to_scale_rotation_translation();
    (tr.as_vec3(), DQuat::normalize(r).as_quat())
}

/// The joint's sweep range for the clip, or `None` when it has none to show.
pub fn clip_range(j: &KinJoint) -> Option<(f64, f64)> {
    match (&j.kind, j.limits) {
        (JointType::Continuous, _) => Some((0.0, std::f64::consts::TAU)),
        (JointType::Revolute | JointType::Prismatic, Some((lo, hi))) if hi > lo => Some((lo, hi)),
        _ => None,
    }
}

/// Nodes and clips for `asset`, each clip with `states` keyframes (at least 2).
pub fn asset_gltf(asset: &Asset, states: usize) -> Result<AssetGltf, String> {
    let view = AssetView::new(asset)?;
    let kin = view.kin;
    let states = states.max(2);
    let q0 = view.reference();
    let values = kin.resolve(&q0);
    let moving: Vec<bool> = {
        let mut m = vec![false; kin.link_names.len()];
        for (ji, j) in kin.joints.iter().enumerate() {
            if j.as_ref().is_some_and(|j| is_movable(&j.kind)) {
                for l in kin.moving_links(ji) {
                    m[l] = true;
                }
            }
        }
        m
    };
    let posed = kin.link_poses(&q0);
    let nodes: Vec<GlbNode> = (0..kin.link_names.len())
        .map(|li| {
            let mut node = GlbNode::new(&kin.link_names[li], None);
            if posed[li].is_some()
                && let Some(ji) = kin.parent_joint[li]
                && let Some(j) = &kin.joints[ji]
            {
                node.parent = Some(j.parent);
                (node.translation, node.rotation) = local(j, values[ji]);
            }
            let mesh = &view.meshes[li];
            if !mesh.is_empty() {
                node.mesh = Some(mesh.clone());
                let style = if moving[li] {
                    PartStyle::Moving
                } else {
                    PartStyle::Static
                };
                node.color = Some(style.base_color().extend(1.0).to_array());
            }
            node
        })
        .collect();
    // Links off the tree (cycles) keep parent None; the writer roots them.
    let mut clips = Vec::new();
    for (ji, j) in kin.joints.iter().enumerate() {
        let Some(j) = j else { continue };
        if j.mimic.is_some() || !is_movable(&j.kind) {
            continue;
        }
        let Some((lo, hi)) = clip_range(j) else {
            continue;
        };
        let qs: Vec<f64> = (0..states)
            .map(|i| lo + (hi - lo) * i as f64 / (states - 1) as f64)
            .collect();
        let times: Vec<f32> = (0..states)
            .map(|i| CLIP_SECONDS * i as f32 / (states - 1) as f32)
            .collect();
        let mut tracks = Vec::new();
        for tj in std::iter::once(ji).chain(kin.followers(ji)) {
            let Some(t) = &kin.joints[tj] else { continue };
            if posed[t.child].is_none() {
                continue;
            }
            let mut translations = Vec::with_capacity(states);
            let mut rotations = Vec::with_capacity(states);
            for &q in &qs {
                let mut full = q0.clone();
                full[ji] = q;
                let v = kin.resolve(&full)[tj];
                let (tr, r) = local(t, v);
                translations.push(tr);
                rotations.push(r);
            }
            tracks.push(NodeTrack {
                node: t.child,
                translations,
                rotations,
            });
        }
        clips.push(AnimationClip {
            name: j.name.clone(),
            times,
            tracks,
        });
    }
    Ok(AssetGltf { nodes, clips })
}

/// Writes `asset` as a GLB to `path` (see [`asset_gltf`]).
pub fn save_asset_glb(asset: &Asset, states: usize, path: &Path) -> Result<AssetGltf, String> {
    let g = asset_gltf(asset, states)?;
    save_glb(path, &g.nodes, &g.clips).map_err(|e: GlbError| e.to_string())?;
    Ok(g)
}
