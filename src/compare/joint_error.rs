//! Joint errors between a predicted and a ground-truth joint, both expressed as lines in one
//! common frame (typically the normalized world frame of the GT asset).
//!
//! * **Axis error**: the angle between the axes ignoring sign, in [0, π/2], as in
//!   Articulate-Anything, Real2Code and FreeArt3D (anchors.md §1a: "the sign of the axis is
//!   ignored"). Computed as atan2(|a×b|, |a·b|), which is accurate for tiny angles (arccos of a
//!   clamped dot is not) and cannot produce NaN. A zero or non-finite axis gives `None`.
//! * **Pivot error** (rotational joints only): the true distance between the two infinite axis
//!   lines. For skew lines that is |r·(a×b)|/|a×b|; for parallel lines it is the length of the
//!   offset's component perpendicular to the axis. Both published codes get the parallel case
//!   wrong (Articulate-Anything projects on one arbitrary perpendicular, FreeArt3D divides 0/0);
//!   we do not copy either. Prismatic joints have no pivot: `None`, never 0.
//! * **Range error**: |Δlower|, |Δupper|, their sum and their max, in the joint's own unit
//!   (rad or m). When the predicted axis points against the GT axis (a·b < 0) the same motion
//!   is described by the negated, swapped range, so the predicted range (l, u) is compared as
//!   (−u, −l); `flipped` says so.
//! * **Type match**: exact kind equality, plus `rotational_match` that treats revolute and
//!   continuous as one class (both rotate about the axis).

use glam::DVec3;
use serde::Serialize;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum JointKind {
    Revolute,
    Continuous,
    Prismatic,
}

impl JointKind {
    pub fn is_rotational(self) -> bool {
        matches!(self, JointKind::Revolute | JointKind::Continuous)
    }
}

/// A joint as a line in space: a point on the axis, the axis direction (any length, any sign),
/// and the motion range in rad (rotational) or m (prismatic) when it has one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLine {
    pub kind: JointKind,
    pub origin: DVec3,
    pub axis: DVec3,
    pub range: Option<(f64, f64)>,
}

/// Below this sine of the angle between two axes they are treated as parallel. Axes read from
/// 6-digit URDF text or f32 carry direction noise around 1e-7..1e-6; below that level the
/// common perpendicular of the two lines is decided by rounding noise and the skew-line
/// distance jumps anywhere in [0, parallel offset], so the parallel formula is the stable answer.
pub const PARALLEL_SIN: f64 = 1e-6;

/// The unit vector along `v`, or `None` for a zero or non-finite vector.
fn unit(v: DVec3) -> Option<DVec3> {
    let len = v.length();
    (len.is_finite() && len > f64::MIN_POSITIVE).then(|| v / len)
}

/// Sign-invariant angle between two axes, in radians in [0, π/2].
pub fn axis_error_rad(pred: DVec3, gt: DVec3) -> Option<f64> {
    let (a, b) = (unit(pred)?, unit(gt)?);
    Some(a.cross(b).length().atan2(a.dot(b).abs()))
}

/// [`axis_error_rad`] in degrees.
pub fn axis_error_deg(pred: DVec3, gt: DVec3) -> Option<f64> {
    axis_error_rad(pred, gt).map(f64::to_degrees)
}

/// Distance between the infinite lines p1 + t·a1 and p2 + s·a2 (see [`PARALLEL_SIN`] for the
/// parallel case, where the offset is measured perpendicular to a2). `None` for a zero axis or
/// non-finite input.
pub fn line_distance(p1: DVec3, a1: DVec3, p2: DVec3, a2: DVec3) -> Option<f64> {
    let (a, b) = (unit(a1)?, unit(a2)?);
    let r = p2 - p1;
    if !r.is_finite() {
        return None;
    }
    let w = a.cross(b);
    let sin = w.length();
    Some(if sin < PARALLEL_SIN {
        (r - r.dot(b) * b).length()
    } else {
        r.dot(w).abs() / sin
    })
}

/// Line-to-line distance between two rotational joints' axes; `None` if either joint is
/// prismatic or has a zero axis.
pub fn pivot_error(pred: &JointLine, gt: &JointLine) -> Option<f64> {
    if !(pred.kind.is_rotational() && gt.kind.is_rotational()) {
        return None;
    }
    line_distance(pred.origin, pred.axis, gt.origin, gt.axis)
}

/// Differences between two motion ranges.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct RangeError {
    /// |pred lower − GT lower|, after the flip below.
    pub lower: f64,
    /// |pred upper − GT upper|, after the flip below.
    pub upper: f64,
    /// lower + upper.
    pub sum: f64,
    /// max(lower, upper).
    pub max: f64,
    /// The predicted range was compared as (−upper, −lower) because its axis is anti-parallel.
    pub flipped: bool,
}

/// Range error of two ranges given as-is (no axis information).
pub fn range_error(pred: (f64, f64), gt: (f64, f64)) -> RangeError {
    let lower = (pred.0 - gt.0).abs();
    let upper = (pred.1 - gt.1).abs();
    RangeError {
        lower,
        upper,
        sum: lower + upper,
        max: lower.max(upper),
        flipped: false,
    }
}

/// Sign-aware range error of two joints of the same motion class (both rotational or both
/// prismatic) that both have a range; `None` otherwise.
pub fn joint_range_error(pred: &JointLine, gt: &JointLine) -> Option<RangeError> {
    if pred.kind.is_rotational() != gt.kind.is_rotational() {
        return None;
    }
    let (p, g) = (pred.range?, gt.range?);
    let flipped = unit(pred.axis)?.dot(unit(gt.axis)?) < 0.0;
    let p = if flipped { (-p.1, -p.0) } else { p };
    Some(RangeError {
        flipped,
        ..range_error(p, g)
    })
}

/// Every joint error of one matched pair.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct JointErrors {
    pub type_match: bool,
    pub rotational_match: bool,
    pub axis_rad: Option<f64>,
    pub axis_deg: Option<f64>,
    pub pivot: Option<f64>,
    pub range: Option<RangeError>,
}

pub fn joint_errors(pred: &JointLine, gt: &JointLine) -> JointErrors {
    let axis_rad = axis_error_rad(pred.axis, gt.axis);
    JointErrors {
        type_match: pred.kind == gt.kind,
        rotational_match: pred.kind.is_rotational() == gt.kind.is_rotational(),
        axis_rad,
        axis_deg: axis_rad.map(f64::to_degrees),
        pivot: pivot_error(pred, gt),
        range: joint_range_error(pred, gt),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn revolute(origin: DVec3, axis: DVec3) -> JointLine {
        JointLine {
            kind: JointKind::Revolute,
            origin,
            axis,
            range: Some((0.0, 1.5)),
        }
    }

    #[test]
    fn axis_rotated_five_degrees_is_five_degrees_either_sign() {
        let gt = DVec3::Z;
        let t = 5f64.to_radians();
        let pred = DVec3::new(t.sin(), 0.0, t.cos()) * 3.0; // length must not matter
        assert!((axis_error_deg(pred, gt).unwrap() - 5.0).abs() < 1e-12);
        assert!((axis_error_deg(-pred, gt).unwrap() - 5.0).abs() < 1e-12);
        assert!((axis_error_rad(pred, gt).unwrap() - t).abs() < 1e-14);
        assert_eq!(axis_error_rad(gt, gt), Some(0.0));
        assert_eq!(axis_error_rad(-gt, gt), Some(0.0));
        assert!((axis_error_deg(DVec3::X, DVec3::Y).unwrap() - 90.0).abs() < 1e-12);
        // Tiny angles keep their digits (arccos of a dot would return 0 here).
        assert!((axis_error_rad(DVec3::new(1e-9, 0.0, 1.0), gt).unwrap() - 1e-9).abs() < 1e-20);
    }

    #[test]
    fn zero_or_non_finite_axis_has_no_error() {
        assert_eq!(axis_error_rad(DVec3::ZERO, DVec3::Z), None);
        assert_eq!(
            axis_error_rad(DVec3::Z, DVec3::new(f64::NAN, 0.0, 1.0)),
            None
        );
        assert_eq!(
            line_distance(DVec3::ZERO, DVec3::ZERO, DVec3::X, DVec3::Z),
            None
        );
    }

    #[test]
    fn parallel_axes_shifted_perpendicular_give_the_shift() {
        let d = 0.37;
        let gt = revolute(DVec3::new(1.0, 2.0, 3.0), DVec3::Z);
        let shifted = revolute(gt.origin + DVec3::new(d * 0.6, d * 0.8, 0.0), DVec3::Z);
        assert!((pivot_error(&shifted, &gt).unwrap() - d).abs() < 1e-15);
        let flipped = revolute(shifted.origin, -DVec3::Z);
        assert!((pivot_error(&flipped, &gt).unwrap() - d).abs() < 1e-15);
        // Moving along the axis changes nothing.
        let along = revolute(gt.origin + DVec3::new(0.0, 0.0, 5.0), DVec3::Z * 2.0);
        assert!(pivot_error(&along, &gt).unwrap() < 1e-15);
        // Parallel up to input rounding: still the parallel offset, not a noise-driven value.
        let noisy = revolute(shifted.origin, DVec3::new(3e-8, -2e-8, 1.0));
        assert!((pivot_error(&noisy, &gt).unwrap() - d).abs() < 1e-6);
    }

    #[test]
    fn skew_lines_known_distance() {
        // x-axis line and a line along y through (0, 0, h): distance h.
        let h = 0.25;
        assert!(
            (line_distance(DVec3::ZERO, DVec3::X, DVec3::new(7.0, -3.0, h), DVec3::Y).unwrap() - h)
                .abs()
                < 1e-15
        );
        // Intersecting, non-parallel lines: 0.
        let p = DVec3::new(0.3, 0.4, 0.5);
        assert!(
            line_distance(
                p,
                DVec3::new(1.0, 1.0, 0.0),
                p + DVec3::new(0.0, 0.0, 2.0) * 0.0,
                DVec3::Z
            )
            .unwrap()
                < 1e-15
        );
        // A 45° skew pair: z-axis vs a line through (d, 0, 0) along (0, 1, 1): common
        // perpendicular along x, distance d.
        let d = 1.5;
        let r = line_distance(
            DVec3::ZERO,
            DVec3::Z,
            DVec3::new(d, 4.0, 4.0),
            DVec3::new(0.0, 1.0, 1.0),
        );
        assert!((r.unwrap() - d).abs() < 1e-14);
    }

    #[test]
    fn prismatic_has_no_pivot_error() {
        let gt = revolute(DVec3::ZERO, DVec3::Z);
        let slide = JointLine {
            kind: JointKind::Prismatic,
            ..gt
        };
        assert_eq!(pivot_error(&slide, &gt), None);
        assert_eq!(pivot_error(&slide, &slide), None);
        assert_eq!(joint_range_error(&slide, &gt), None);
        let e = joint_errors(&slide, &gt);
        assert!(!e.type_match && !e.rotational_match && e.pivot.is_none());
        assert_eq!(e.axis_rad, Some(0.0));
        let cont = JointLine {
            kind: JointKind::Continuous,
            range: None,
            ..gt
        };
        let e = joint_errors(&cont, &gt);
        assert!(!e.type_match && e.rotational_match && e.range.is_none());
        assert_eq!(e.pivot, Some(0.0));
    }

    #[test]
    fn range_error_flips_with_an_anti_parallel_axis() {
        let gt = revolute(DVec3::ZERO, DVec3::Z);
        let mut pred = revolute(DVec3::ZERO, DVec3::Z);
        pred.range = Some((0.1, 1.2));
        let e = joint_range_error(&pred, &gt).unwrap();
        assert!(!e.flipped);
        assert!((e.lower - 0.1).abs() < 1e-15 && (e.upper - 0.3).abs() < 1e-15);
        assert!((e.sum - 0.4).abs() < 1e-15 && (e.max - 0.3).abs() < 1e-15);
        // The same door described with the axis negated: range (−1.5, 0) is the same motion.
        let mirrored = JointLine {
            axis: -DVec3::Z,
            range: Some((-1.5, 0.0)),
            ..gt
        };
        let e = joint_range_error(&mirrored, &gt).unwrap();
        assert!(e.flipped && e.sum == 0.0);
        assert_eq!(range_error((-1.5, 0.0), (0.0, 1.5)).sum, 3.0);
    }
}
