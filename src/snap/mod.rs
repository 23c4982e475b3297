//! Snapping joint axes and pivots to the geometry, as Sketch2Arti's post-processing
//! does, and deciding whether a rotation is continuous or limited.
//!
//! Per movable joint, at the reference pose and in the asset frame:
//! * [`normal`]: the representative normal of the moving part and the class of the
//!   rotation (continuous below 30° to the axis, limited otherwise);
//! * translations and continuous rotations: [`symmetry`] (a rotational symmetry axis
//!   near the declared one, through the surface centroid) when there is one, else the
//!   nearest face normal of the [`obb`] (axes from the face normals) through the box's centre line; neither
//!   convincing: `ambiguous`;
//! * limited rotations: the [`boundary`] line between the part and its parent;
//! * [`mod@write`] turns the suggestions into byte-preserving URDF edits that keep every
//!   element where it was at q = 0; [`rules`] reports the measured offsets.

pub mod boundary;
pub mod eigen;
pub mod normal;
pub mod obb;
pub mod part;
pub mod rules;
pub mod symmetry;
pub mod verify;
pub mod write;

use crate::label::label;
use crate::model::Asset;
use crate::model::urdf::JointType;
use glam::{DAffine3, DVec3};
use normal::Class;
use serde::Serialize;

/// A suggestion further than this from the declared axis is not a snap of it.
pub const MAX_SNAP_DEG: f64 = 15.0;
/// A continuous rotation's box centre line (no symmetry) further than this fraction
/// of the part size from the declared pivot is not a correction of it.
pub const MAX_BOX_PIVOT_MOVE: f64 = 0.02;

#[derive(Clone, Debug)]
pub struct SnapOptions {
    /// The paper's view direction for the representative normal (asset frame).
    pub view: Option<DVec3>,
    /// Diagnostics fire above this axis offset (degrees) ...
    pub warn_axis_deg: f64,
    /// ... or this pivot offset, as a fraction of the part size.
    pub warn_pivot_fraction: f64,
    /// `snap` rewrites a joint whose offsets exceed these (numerical noise of
    /// single-precision meshes stays orders of magnitude below).
    pub write_axis_deg: f64,
    pub write_pivot_fraction: f64,
}

impl Default for SnapOptions {
    fn default() -> Self {
        SnapOptions {
            view: None,
            warn_axis_deg: 0.5,
            warn_pivot_fraction: 0.005,
            write_axis_deg: 0.05,
            write_pivot_fraction: 0.001,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Boundary {
    Found,
    None,
    Ambiguous,
}

/// Which geometric reference gave the suggestion.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Rule {
    HingeBoundary,
    Symmetry,
    Obb,
    None,
}

#[derive(Clone, Debug, Serialize)]
pub struct Suggested {
    /// In the joint frame, as `<axis xyz>`.
    pub axis: [f64; 3],
    /// In the parent link frame, as `<origin xyz rpy>`.
    pub origin_xyz: [f64; 3],
    pub origin_rpy: [f64; 3],
}

/// `joints[].alignment` in the JSON report.
#[derive(Clone, Debug, Serialize)]
pub struct Alignment {
    #[serde(skip)]
    pub joint: String,
    #[serde(skip)]
    pub joint_index: usize,
    #[serde(skip)]
    pub declared_type: JointType,
    pub class: Class,
    /// Representative normal to the declared axis (null for translations and parts
    /// without surface).
    pub normal_angle_deg: Option<f64>,
    /// Declared axis to the suggested one (null when nothing was found).
    pub axis_off_deg: Option<f64>,
    /// Declared pivot (the joint origin) to the suggested line, asset units (null
    /// for translations and when nothing was found).
    pub pivot_off: Option<f64>,
    pub boundary: Boundary,
    pub rule: Rule,
    /// `2-fold` ... `8-fold` or `continuous` when the symmetry rule applied.
    pub symmetry: Option<String>,
    /// Diagonal of the moving part's bounding box.
    pub part_size: f64,
    /// The links the boundary was sought against (the parent's rigid body).
    #[serde(skip)]
    pub parent_link: String,
    pub suggested: Option<Suggested>,
}

impl Alignment {
    /// Whether the thresholds call for a diagnostic.
    pub fn is_off(&self, o: &SnapOptions) -> bool {
        self.axis_off_deg.is_some_and(|a| a > o.warn_axis_deg)
            || self
                .pivot_off
                .is_some_and(|p| p > o.warn_pivot_fraction * self.part_size)
    }

    /// Whether `snap` rewrites the joint.
    pub fn needs_write(&self, o: &SnapOptions) -> bool {
        self.suggested.is_some()
            && (self.axis_off_deg.is_some_and(|a| a > o.write_axis_deg)
                || self
                    .pivot_off
                    .is_some_and(|p| p > o.write_pivot_fraction * self.part_size))
    }
}

/// The alignment of every movable single-DOF joint of the asset, in robot order.
pub fn align_asset(asset: &Asset, options: &SnapOptions) -> Vec<Alignment> {
    let (Some(robot), Some(kin)) = (&asset.robot, &asset.kinematics) else {
        return Vec::new();
    };
    let (q, _) = kin.reference();
    let poses = kin.link_poses(&q);
    (0..robot.joints.len())
        .filter_map(|ji| align_joint(asset, ji, &poses, options))
        .collect()
}

fn align_joint(
    asset: &Asset,
    ji: usize,
    poses: &[Option<DAffine3>],
    options: &SnapOptions,
) -> Option<Alignment> {
    let robot = asset.robot.as_ref()?;
    let kin = asset.kinematics.as_ref()?;
    let j = kin.joints[ji].as_ref()?;
    if !j.kind.is_single_dof() {
        return None;
    }
    let declared = &robot.joints[ji];
    let local_axis = j.axis?;
    let parent_pose = poses[j.parent]?;
    let frame = parent_pose * j.origin;
    let axis = frame.matrix3 * local_axis;
    let pivot = frame.translation;
    let part = part::Part::gather(asset, kin, ji, poses);
    let rotational = j.kind.is_rotational();
    let normal_angle = rotational
        .then(|| normal::representative_normal(&part.moving, options.view))
        .flatten()
        .map(|n| normal::angle_deg(n, axis));
    let class = match (rotational, normal_angle) {
        (false, _) => Class::Translation,
        (true, Some(a)) => normal::classify_rotation(a),
        // No surface: call it by its declaration; nothing will be snapped anyway.
        (true, None) if j.kind == JointType::Continuous => Class::Continuous,
        (true, None) => Class::Limited,
    };
    let mut found = Found::nothing();
    if !part.moving.is_empty() {
        found = match class {
            Class::Limited => {
                let parent = part::Surface::new(&part.parent);
                match boundary::hinge_line(&part.moving, &parent, part.size, pivot, axis) {
                    boundary::Hinge::Found { point, axis: a, .. } => {
                        Found::line(Rule::HingeBoundary, point, a, None)
                    }
                    boundary::Hinge::None => Found::nothing(),
                    boundary::Hinge::Ambiguous => Found::ambiguous(),
                }
            }
            Class::Continuous | Class::Translation => box_or_symmetry(&part, pivot, axis, class),
        };
    }
    // A reference far from the declared axis is another axis, not a correction.
    if let Some((_, a)) = found.line
        && a.dot(axis).abs().min(1.0).acos().to_degrees() > MAX_SNAP_DEG
    {
        found = Found::nothing();
    }
    let parent_name = kin.link_names[j.parent].clone();
    let mut alignment = Alignment {
        joint: declared.name.clone(),
        joint_index: ji,
        declared_type: declared.kind.clone(),
        class,
        normal_angle_deg: normal_angle,
        axis_off_deg: None,
        pivot_off: None,
        boundary: found.boundary,
        rule: found.rule,
        symmetry: found.symmetry,
        part_size: part.size,
        parent_link: parent_name,
        suggested: None,
    };
    if let Some((point, mut a)) = found.line {
        if a.dot(axis) < 0.0 {
            a = -a;
        }
        alignment.axis_off_deg = Some(a.dot(axis).clamp(-1.0, 1.0).acos().to_degrees());
        // The new pivot: the point of the line closest to the old joint origin.
        let new_pivot = if class == Class::Translation {
            pivot
        } else {
            let d = pivot - point;
            let p = point + a * d.dot(a);
            alignment.pivot_off = Some((pivot - p).length());
            p
        };
        let parent_inv = parent_pose.inverse();
        let rotation = frame.matrix3.transpose();
        let local = (rotation * a).normalize();
        alignment.suggested = Some(Suggested {
            axis: local.to_array(),
            origin_xyz: parent_inv.transform_point3(new_pivot).to_array(),
            origin_rpy: declared.origin.rpy.to_array(),
        });
    }
    Some(alignment)
}

struct Found {
    line: Option<(DVec3, DVec3)>,
    boundary: Boundary,
    rule: Rule,
    symmetry: Option<String>,
}

impl Found {
    fn nothing() -> Found {
        Found {
            line: None,
            boundary: Boundary::None,
            rule: Rule::None,
            symmetry: None,
        }
    }
    fn ambiguous() -> Found {
        Found {
            boundary: Boundary::Ambiguous,
            ..Found::nothing()
        }
    }
    fn line(rule: Rule, point: DVec3, axis: DVec3, symmetry: Option<String>) -> Found {
        Found {
            line: Some((point, axis)),
            boundary: Boundary::Found,
            rule,
            symmetry,
        }
    }
}

/// Translations and continuous rotations: a symmetry axis when the part has one
/// (rotations only), else the OBB face normal nearest the declared axis when the
/// box is well defined about it.
fn box_or_symmetry(part: &part::Part, pivot: DVec3, axis: DVec3, class: Class) -> Found {
    let Some(obb) = obb::Obb::of(&part.moving) else {
        return Found::nothing();
    };
    let (k, a) = obb.nearest_axis(axis);
    if class == Class::Continuous {
        let surface = part::Surface::new(&part.moving);
        if let Some(s) = symmetry::about(&part.moving, &surface, part.size, obb.centroid, a) {
            // A declared line that is itself a symmetry axis needs no correction (a
            // knob with a pointer has its centroid a little off its axis).
            if let Some(d) = symmetry::about(&part.moving, &surface, part.size, pivot, axis) {
                return Found::line(Rule::Symmetry, pivot, axis, Some(d.order.label()));
            }
            return Found::line(Rule::Symmetry, s.point, s.axis, Some(s.order.label()));
        }
    }
    if !obb.is_distinct(k) {
        return Found::ambiguous();
    }
    // The box's centre line is the paper's pivot, and wrong for a part turning about
    // one end (a pendulum arm, a stapler's top): without a symmetry to confirm it, a
    // centre line far from the declared pivot is another answer, not a correction.
    if class == Class::Continuous {
        let d = pivot - obb.centre;
        if (d - a * d.dot(a)).length() > MAX_BOX_PIVOT_MOVE * part.size {
            return Found::ambiguous();
        }
    }
    Found::line(Rule::Obb, obb.centre, a, None)
}

/// Snaps `asset` (its own URDF text): the new text, the joints rewritten and every
/// joint's alignment.
pub fn snap_asset(
    asset: &Asset,
    options: &SnapOptions,
) -> Result<(String, Vec<write::SnapEdit>, Vec<Alignment>), crate::model::edit::PatchError> {
    let alignments = align_asset(asset, options);
    let edits = write::plan(asset, &alignments, options);
    let text = write::patch(&asset.source.text, &edits)?;
    Ok((text, edits, alignments))
}

/// One line per joint for people: the class, the rule and the offsets.
pub fn describe_alignment(a: &Alignment) -> String {
    let class = label(a.class);
    let normal = a
        .normal_angle_deg
        .map(|n| format!(" (normal {n:.1}° from the axis)"))
        .unwrap_or_default();
    let found = match (a.boundary, a.axis_off_deg) {
        (Boundary::Found, Some(axis)) => {
            let rule = label(a.rule);
            let pivot = a
                .pivot_off
                .map(|p| format!(", pivot {p:.6} off"))
                .unwrap_or_default();
            format!("{rule}: axis {axis:.3}° off{pivot}")
        }
        (Boundary::Ambiguous, _) => "ambiguous reference: left as written".to_string(),
        _ => "no geometric reference: left as written".to_string(),
    };
    format!("joint `{}`: {class}{normal}; {found}", a.joint)
}
