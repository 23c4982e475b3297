//! Writing snapped axes and pivots back into the URDF text, keeping every mesh
//! where it was.
//!
//! Moving a joint origin by Δ (parent frame) moves the child link's frame; the
//! rotation is kept, so every pose in the child frame (its `<visual>`, `<collision>`,
//! `<inertial>` and the origins of its child joints) is shifted by −δ, δ = R⁻¹Δ
//! being Δ in the joint frame: the child's world pose at q = 0 times the compensated
//! local pose is the old world pose. A joint both snapped and compensated (a lever
//! on a snapped door) gets its snapped origin minus its parent's δ. The axis is
//! written in the joint frame and changes nothing at q = 0. Values are written with
//! twelve decimals ([`crate::model::edit::format_precise`]); the edits go through
//! the same splicer as `calibrate`, so every other byte stays.

use super::{Alignment, SnapOptions};
use crate::model::Asset;
use crate::model::edit::{self, PatchError, Splices, format_vec3};
use glam::DVec3;
use serde::Serialize;
use std::collections::HashMap;

/// One joint that `snap` rewrites.
#[derive(Clone, Debug, Serialize)]
pub struct SnapEdit {
    pub joint: String,
    pub old_axis: [f64; 3],
    pub new_axis: [f64; 3],
    pub old_xyz: [f64; 3],
    pub new_xyz: [f64; 3],
    pub axis_off_deg: f64,
    pub pivot_off: Option<f64>,
    #[serde(skip)]
    child: String,
    /// The child frame's shift, in the child frame.
    #[serde(skip)]
    delta: DVec3,
}

/// The joints whose offsets call for a rewrite.
pub fn plan(asset: &Asset, alignments: &[Alignment], options: &SnapOptions) -> Vec<SnapEdit> {
    let Some(robot) = &asset.robot else {
        return Vec::new();
    };
    alignments
        .iter()
        .filter(|a| a.needs_write(options))
        .filter_map(|a| {
            let s = a.suggested.as_ref()?;
            let j = &robot.joints[a.joint_index];
            let new_xyz = DVec3::from_array(s.origin_xyz);
            // Translations keep their origin: the line of a slide has no pivot.
            let new_xyz = if a.pivot_off.is_some() {
                new_xyz
            } else {
                j.origin.xyz
            };
            let delta = j.origin.rotation().inverse() * (new_xyz - j.origin.xyz);
            Some(SnapEdit {
                joint: j.name.clone(),
                old_axis: j.axis.to_array(),
                new_axis: s.axis,
                old_xyz: j.origin.xyz.to_array(),
                new_xyz: new_xyz.to_array(),
                axis_off_deg: a.axis_off_deg.unwrap_or(0.0),
                pivot_off: a.pivot_off,
                child: j.child.clone().unwrap_or_default(),
                delta,
            })
        })
        .collect()
}

/// Applies `edits` to `text` (the asset's own URDF text).
pub fn patch(text: &str, edits: &[SnapEdit]) -> Result<String, PatchError> {
    if edits.is_empty() {
        return Ok(text.to_string());
    }
    let doc = edit::parse(text)?;
    let root = doc.root_element();
    let shift: HashMap<&str, DVec3> = edits.iter().map(|e| (e.child.as_str(), e.delta)).collect();
    let snapped: HashMap<&str, &SnapEdit> = edits.iter().map(|e| (e.joint.as_str(), e)).collect();
    let mut splices = Splices::default();
    for joint in root.children().filter(|n| n.has_tag_name("joint")) {
        let name = joint.attribute("name").unwrap_or_default();
        let parent = edit::child(joint, "parent").and_then(|p| p.attribute("link"));
        let inherited = parent.and_then(|p| shift.get(p)).copied();
        let own = snapped.get(name);
        if own.is_none() && inherited.is_none() {
            continue;
        }
        let origin = edit::child(joint, "origin");
        let xyz = match own {
            Some(e) => DVec3::from_array(e.new_xyz),
            None => read_xyz(origin, name)?,
        } - inherited.unwrap_or(DVec3::ZERO);
        set_origin_xyz(&mut splices, text, joint, origin, xyz)?;
        if let Some(e) = own {
            let axis = format_vec3(DVec3::from_array(e.new_axis));
            match edit::child(joint, "axis") {
                Some(a) => splices.set_attribute(a, "xyz", &axis),
                None => {
                    splices.insert_first_child(text, joint, &format!("<axis xyz=\"{axis}\"/>"))?
                }
            }
        }
    }
    for link in root.children().filter(|n| n.has_tag_name("link")) {
        let name = link.attribute("name").unwrap_or_default();
        let Some(delta) = shift.get(name) else {
            continue;
        };
        for element in link.children().filter(|n| {
            n.has_tag_name("visual") || n.has_tag_name("collision") || n.has_tag_name("inertial")
        }) {
            let origin = edit::child(element, "origin");
            let xyz = read_xyz(origin, name)? - *delta;
            set_origin_xyz(&mut splices, text, element, origin, xyz)?;
        }
    }
    Ok(splices.apply(text))
}

fn set_origin_xyz(
    splices: &mut Splices,
    text: &str,
    owner: roxmltree::Node,
    origin: Option<roxmltree::Node>,
    xyz: DVec3,
) -> Result<(), PatchError> {
    let value = format_vec3(xyz);
    match origin {
        Some(o) => splices.set_attribute(o, "xyz", &value),
        None => splices.insert_first_child(text, owner, &format!("<origin xyz=\"{value}\"/>"))?,
    }
    Ok(())
}

/// An `<origin>`'s xyz (URDF default 0); an unreadable one is an error, since
/// compensating it would replace what the user wrote with a guess.
fn read_xyz(origin: Option<roxmltree::Node>, owner: &str) -> Result<DVec3, PatchError> {
    let Some(raw) = origin.and_then(|o| o.attribute("xyz")) else {
        return Ok(DVec3::ZERO);
    };
    let v: Option<Vec<f64>> = raw.split_whitespace().map(|t| t.parse().ok()).collect();
    match v.as_deref() {
        Some(&[x, y, z]) if x.is_finite() && y.is_finite() && z.is_finite() => {
            Ok(DVec3::new(x, y, z))
        }
        _ => Err(PatchError(format!(
            "`{owner}`: origin xyz=\"{raw}\" is unreadable, so it cannot be compensated"
        ))),
    }
}

/// The status line a person reads for one edit.
pub fn describe(e: &SnapEdit) -> String {
    let pivot = e
        .pivot_off
        .map(|p| format!(", pivot moved {p:.6} onto the line"))
        .unwrap_or_default();
    format!(
        "joint `{}`: axis {} -> {} ({:.3}°){pivot}; origin xyz {} -> {}",
        e.joint,
        format_vec3(DVec3::from_array(e.old_axis)),
        format_vec3(DVec3::from_array(e.new_axis)),
        e.axis_off_deg,
        format_vec3(DVec3::from_array(e.old_xyz)),
        format_vec3(DVec3::from_array(e.new_xyz)),
    )
}
