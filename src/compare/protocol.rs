//! The whole comparison of a predicted articulated asset against its ground truth.
//!
//! 1. Both assets are posed at their reference (every independent joint at 0 clamped into its
//!    limits) and put into the comparison frame ([`Normalize`]): `gt` (default) maps *both* by
//!    one similarity from the GT's reference bounding box (scale 1/largest side, box centre to
//!    the origin), so distances are fractions of the GT's largest side and a misplaced
//!    prediction stays misplaced; `per-asset` reproduces FreeArt3D (every state of every asset
//!    centred on its own surface centroid and scaled by its own largest bbox side; joints use
//!    state 0's frame), which hides translation and scale errors; `none` keeps asset units.
//! 2. `--align rigid` fits the prediction onto the GT at state 0 by ICP (centroids, then
//!    point-to-point ICP with Horn's closed form on 10,000 points) and applies that one rigid
//!    transform to every state and to the predicted joints. It assumes state 0 shows the same
//!    physical pose on both sides, which [`crate::compare::correspondence`] can refute.
//! 3. Movable joints are matched by [`crate::compare::matching`].
//! 4. K states ([`crate::compare::states`]): per state, CD / F on the whole posed surfaces
//!    (N points per side, same seed on both sides), and on each matched pair's moving parts.
//! 5. Joint metrics per matched pair ([`crate::compare::joint_error`]), in the comparison frame
//!    and converted to GT asset units (÷ the GT's scale).
//! 6. The physical correspondence of each pair's conventions; when the protocol's states are
//!    not the same physical poses on both sides, the K states are evaluated a second time with
//!    the prediction at the values that reproduce the GT's poses (`physical`).
//!
//! Means over states are plain means of the per-state numbers (the papers average per state).

use crate::compare::articulated::{Articulated, ArticulatedError, MovableJoint};
use crate::compare::chamfer::{PointMetrics, compare_point_sets, compare_surfaces, sample_pair};
use crate::compare::correspondence::{Correspondence, angle_difference, correspond};
use crate::compare::frame::Frame;
use crate::compare::joint_error::{JointKind, RangeError, joint_errors};
use crate::compare::matching::{Matching, match_joints};
use crate::compare::nearest::NearestError;
use crate::compare::normalize::{Similarity, rigid_align};
use crate::compare::sampling::sample_surface;
use crate::compare::states::{joint_vectors, protocol_values};
use crate::mesh::TriMesh;
use crate::model::Asset;
use glam::DVec3;
use serde::Serialize;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Normalize {
    Gt,
    PerAsset,
    None,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Align {
    None,
    Rigid,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct CompareOptions {
    pub states: usize,
    pub points: usize,
    /// Points per side for each moving part's own CD / F (its own, smaller surface).
    pub part_points: usize,
    pub threshold: f64,
    pub align: Align,
    pub normalize: Normalize,
    pub seed: u64,
    /// Keep each protocol state's sampled whole-asset point clouds
    /// ([`StateResult::points`]; the Python package returns them as arrays).
    /// Not an option of the measurement, so not in the report.
    #[serde(skip)]
    pub keep_points: bool,
}

impl Default for CompareOptions {
    fn default() -> Self {
        CompareOptions {
            states: 6,
            points: 100_000,
            part_points: 20_000,
            threshold: 0.05,
            align: Align::None,
            normalize: Normalize::Gt,
            seed: 0,
            keep_points: false,
        }
    }
}

/// ICP points for `--align rigid`.
const ALIGN_POINTS: usize = 10_000;
const ALIGN_ITERATIONS: usize = 100;

#[derive(Debug)]
pub enum CompareError {
    Options(String),
    Pred(ArticulatedError),
    Gt(ArticulatedError),
    /// A posed surface with no area (state index, `true` for the GT).
    EmptySurface {
        state: usize,
        gt: bool,
    },
    Nearest(NearestError),
}

impl std::fmt::Display for CompareError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CompareError::Options(s) => write!(f, "{s}"),
            CompareError::Pred(e) => write!(f, "prediction: {e}"),
            CompareError::Gt(e) => write!(f, "ground truth: {e}"),
            CompareError::EmptySurface { state, gt } => write!(
                f,
                "{} has no surface at state {state}",
                if *gt {
                    "the ground truth"
                } else {
                    "the prediction"
                }
            ),
            CompareError::Nearest(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for CompareError {}

/// One matched pair's metrics in one state.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PartState {
    pub pred: String,
    pub gt: String,
    /// `None` when a side's moving part has no surface.
    pub metrics: Option<PointMetrics>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StateResult {
    pub index: usize,
    /// Values of the matched joints: (joint name, value) per side, in each asset's convention.
    pub pred_values: Vec<(String, f64)>,
    pub gt_values: Vec<(String, f64)>,
    pub whole: PointMetrics,
    pub parts: Vec<PartState>,
    /// `[pred, gt]` points the whole-asset metrics were computed on, in the
    /// comparison frame (after normalisation and alignment), when
    /// [`CompareOptions::keep_points`] asks for them.
    #[serde(skip)]
    pub points: Option<[Vec<glam::Vec3>; 2]>,
}

/// Means over states of the per-state point metrics.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct MeanMetrics {
    pub cd: f64,
    pub cd_squared_sum: f64,
    pub accuracy: f64,
    pub completeness: f64,
    pub accuracy_squared: f64,
    pub completeness_squared: f64,
    pub precision: f64,
    pub recall: f64,
    pub fscore: f64,
    /// How many states entered the mean.
    pub states: usize,
}

impl MeanMetrics {
    pub fn of<'a>(m: impl Iterator<Item = &'a PointMetrics>) -> Option<MeanMetrics> {
        let all: Vec<&PointMetrics> = m.collect();
        if all.is_empty() {
            return None;
        }
        let mean =
            |f: fn(&PointMetrics) -> f64| all.iter().map(|m| f(m)).sum::<f64>() / all.len() as f64;
        Some(MeanMetrics {
            cd: mean(|m| m.cd),
            cd_squared_sum: mean(|m| m.cd_squared_sum),
            accuracy: mean(|m| m.accuracy),
            completeness: mean(|m| m.completeness),
            accuracy_squared: mean(|m| m.accuracy_squared),
            completeness_squared: mean(|m| m.completeness_squared),
            precision: mean(|m| m.precision),
            recall: mean(|m| m.recall),
            fscore: mean(|m| m.fscore),
            states: all.len(),
        })
    }
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PartSummary {
    pub pred: String,
    pub gt: String,
    /// Means over the states where both parts had a surface.
    pub mean: Option<MeanMetrics>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct JointResult {
    pub pred: String,
    pub gt: String,
    pub pred_type: JointKind,
    pub gt_type: JointKind,
    pub type_match: bool,
    pub axis_error_rad: Option<f64>,
    pub axis_error_deg: Option<f64>,
    /// Distance between the two axis lines in the comparison frame (rotational pairs only).
    pub pivot_error: Option<f64>,
    /// The same in GT asset units.
    pub pivot_error_asset: Option<f64>,
    /// Declared-range error (rad for rotational pairs, comparison-frame units for prismatic).
    pub range_error: Option<RangeError>,
    /// Prismatic pairs: the range error in GT asset units (rotational: same as `range_error`).
    pub range_error_asset: Option<RangeError>,
    pub pred_range: Option<(f64, f64)>,
    pub gt_range: Option<(f64, f64)>,
    /// Matching cost (swept-centroid distance, comparison frame).
    pub matching_cost: f64,
    pub correspondence: Option<Correspondence>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AlignmentReport {
    pub mode: Align,
    /// Rotation as a unit quaternion [x, y, z, w], then translation, both applied after the
    /// prediction's normalisation: p ↦ R·p + t.
    pub rotation_xyzw: Option<[f64; 4]>,
    pub rotation_deg: Option<f64>,
    pub translation: Option<DVec3>,
    pub rms: Option<f64>,
    pub iterations: Option<usize>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NormalizationReport {
    pub mode: Normalize,
    /// State-0 similarity of each side (p ↦ scale·p + translation). Per-asset mode
    /// recomputes them at every state.
    pub pred: Similarity,
    pub gt: Similarity,
    /// Factor from comparison-frame lengths to GT asset units (1 / GT scale).
    pub to_gt_asset_units: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PhysicalStates {
    /// `true` when the protocol's states already show the same physical poses on both sides
    /// (then `states` is empty and the protocol's numbers are the physical ones).
    pub same_as_protocol: bool,
    /// GT protocol states the prediction cannot reach within its limits (clamped there).
    pub unreachable_states: Vec<usize>,
    pub states: Vec<StateResult>,
    pub summary: Option<MeanMetrics>,
    pub parts: Vec<PartSummary>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Comparison {
    pub options: CompareOptions,
    pub normalization: NormalizationReport,
    pub alignment: AlignmentReport,
    pub matching: MatchingReport,
    pub states: Vec<StateResult>,
    pub joints: Vec<JointResult>,
    pub parts: Vec<PartSummary>,
    pub summary: MeanMetrics,
    pub physical: PhysicalStates,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PairReport {
    pub pred: String,
    pub gt: String,
    /// Swept-centroid distance (comparison frame).
    pub cost: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MatchingReport {
    pub method: &'static str,
    pub pairs: Vec<PairReport>,
    pub unmatched_pred: Vec<String>,
    pub unmatched_gt: Vec<String>,
    pub pred_movable: usize,
    pub gt_movable: usize,
}

fn similarity(mode: Normalize, own: &TriMesh, gt: &TriMesh) -> Option<Similarity> {
    match mode {
        Normalize::Gt => Similarity::from_gt_bbox(gt),
        Normalize::PerAsset => Similarity::per_asset(own),
        Normalize::None => Some(Similarity::none()),
    }
}

/// Compares `pred` against `gt` (see the module docs).
pub fn compare_assets(
    pred: &Asset,
    gt: &Asset,
    o: &CompareOptions,
) -> Result<Comparison, CompareError> {
    if o.states == 0 {
        return Err(CompareError::Options("--states must be at least 1".into()));
    }
    if o.points == 0 || o.part_points == 0 {
        return Err(CompareError::Options(
            "--points and --part-points must be at least 1".into(),
        ));
    }
    if !(o.threshold.is_finite() && o.threshold > 0.0) {
        return Err(CompareError::Options(
            "--threshold must be a positive number".into(),
        ));
    }
    let p = Articulated::new(pred).map_err(CompareError::Pred)?;
    let g = Articulated::new(gt).map_err(CompareError::Gt)?;
    let (p, g) = (&p, &g);
    let p_ref_mesh = p.whole_mesh(&p.reference);
    let g_ref_mesh = g.whole_mesh(&g.reference);
    let empty = |state, gt| CompareError::EmptySurface { state, gt };
    let g_sim = similarity(o.normalize, &g_ref_mesh, &g_ref_mesh).ok_or(empty(0, true))?;
    let p_sim = similarity(o.normalize, &p_ref_mesh, &g_ref_mesh).ok_or(empty(0, false))?;
    let g_frame = Frame::new(g_sim);
    let mut p_frame = Frame::new(p_sim);

    // Alignment at the reference state.
    let mut alignment = AlignmentReport {
        mode: o.align,
        rotation_xyzw: None,
        rotation_deg: None,
        translation: None,
        rms: None,
        iterations: None,
    };
    if o.align == Align::Rigid {
        let src = sample_surface(&p_frame.mesh(&p_ref_mesh), ALIGN_POINTS, o.seed);
        let dst = sample_surface(&g_frame.mesh(&g_ref_mesh), ALIGN_POINTS, o.seed);
        let r = rigid_align(&src, &dst, ALIGN_ITERATIONS).map_err(CompareError::Nearest)?;
        alignment.rotation_xyzw = Some(r.rotation.to_array());
        alignment.rotation_deg = Some(r.rotation.to_axis_angle().1.to_degrees());
        alignment.translation = Some(r.translation);
        alignment.rms = Some(r.rms);
        alignment.iterations = Some(r.iterations);
        p_frame.rigid = Some(r);
    }

    let matching = match_joints(p, &p_frame, g, &g_frame);
    let pairs: Vec<(&MovableJoint, &MovableJoint, f64)> = matching
        .pairs
        .iter()
        .map(|x| (&p.movable[x.pred], &g.movable[x.gt], x.cost))
        .collect();

    // Protocol states, each asset in its own convention.
    let k = o.states;
    let p_sched: Vec<(usize, Vec<f64>)> = pairs
        .iter()
        .map(|(pj, _, _)| (pj.index, protocol_values(pj, p.reference[pj.index], k)))
        .collect();
    let g_sched: Vec<(usize, Vec<f64>)> = pairs
        .iter()
        .map(|(_, gj, _)| (gj.index, protocol_values(gj, g.reference[gj.index], k)))
        .collect();
    let ctx = Ctx {
        p,
        g,
        p_frame,
        g_frame,
        o,
        pairs: &pairs,
    };
    let states = ctx.evaluate(&p_sched, &g_sched)?;

    // Joints.
    let to_asset = 1.0 / g_sim.scale;
    let mut joints = Vec::new();
    let mut correspondences = Vec::new();
    for (pj, gj, cost) in &pairs {
        let pl = p
            .joint_line(&p.reference, pj.index)
            .map(|l| p_frame.joint(&l));
        let gl = g
            .joint_line(&g.reference, gj.index)
            .map(|l| g_frame.joint(&l));
        let (Some(pl), Some(gl)) = (pl, gl) else {
            continue;
        };
        let e = joint_errors(&pl, &gl);
        let corr = correspond(p, &p_frame, pj, g, &g_frame, gj, o.seed);
        correspondences.push(corr.clone());
        let asset_range = e.range.map(|r| {
            if gl.kind.is_rotational() {
                r
            } else {
                RangeError {
                    lower: r.lower * to_asset,
                    upper: r.upper * to_asset,
                    sum: r.sum * to_asset,
                    max: r.max * to_asset,
                    flipped: r.flipped,
                }
            }
        });
        joints.push(JointResult {
            pred: pj.name.clone(),
            gt: gj.name.clone(),
            pred_type: pj.kind,
            gt_type: gj.kind,
            type_match: e.type_match,
            axis_error_rad: e.axis_rad,
            axis_error_deg: e.axis_deg,
            pivot_error: e.pivot,
            pivot_error_asset: e.pivot.map(|d| d * to_asset),
            range_error: e.range,
            range_error_asset: asset_range,
            pred_range: pj.limits,
            gt_range: gj.limits,
            matching_cost: *cost,
            correspondence: corr,
        });
    }

    // Physical states: the prediction at the values reproducing the GT's poses.
    let mut unreachable = Vec::new();
    let mut same = true;
    let mut phys_sched = Vec::new();
    for (i, (pj, gj, _)) in pairs.iter().enumerate() {
        let protocol = &p_sched[i].1;
        let Some(Some(c)) = correspondences.get(i) else {
            phys_sched.push((pj.index, protocol.clone()));
            continue;
        };
        let ratio = if pj.kind.is_rotational() {
            1.0
        } else {
            g_sim.scale / p_sim.scale
        };
        let g_ref = g.reference[gj.index];
        let mut values = Vec::with_capacity(k);
        for (s, &gv) in g_sched[i].1.iter().enumerate() {
            let mut v = c.map(gv, g_ref, ratio);
            if let Some((lo, hi)) = pj.limits.filter(|_| pj.kind != JointKind::Continuous) {
                if (v < lo - c.tolerance || v > hi + c.tolerance) && !unreachable.contains(&s) {
                    unreachable.push(s);
                }
                v = v.clamp(lo, hi);
            }
            let differs = if pj.kind == JointKind::Continuous {
                angle_difference(v, protocol[s]).abs() > c.tolerance
            } else {
                (v - protocol[s]).abs() > c.tolerance
            };
            same &= !differs;
            values.push(v);
        }
        phys_sched.push((pj.index, values));
    }
    unreachable.sort_unstable();
    let physical = if same {
        PhysicalStates {
            same_as_protocol: true,
            unreachable_states: unreachable,
            states: Vec::new(),
            summary: None,
            parts: Vec::new(),
        }
    } else {
        let st = ctx.evaluate(&phys_sched, &g_sched)?;
        PhysicalStates {
            same_as_protocol: false,
            unreachable_states: unreachable,
            summary: MeanMetrics::of(st.iter().map(|s| &s.whole)),
            parts: part_summaries(&st, pairs.len()),
            states: st,
        }
    };

    let summary = MeanMetrics::of(states.iter().map(|s| &s.whole)).ok_or(empty(0, true))?;
    Ok(Comparison {
        options: *o,
        normalization: NormalizationReport {
            mode: o.normalize,
            pred: p_sim,
            gt: g_sim,
            to_gt_asset_units: to_asset,
        },
        alignment,
        matching: matching_report(&matching, p, g),
        parts: part_summaries(&states, pairs.len()),
        states,
        joints,
        summary,
        physical,
    })
}

fn matching_report(m: &Matching, p: &Articulated, g: &Articulated) -> MatchingReport {
    MatchingReport {
        method: "hungarian on swept moving-part centroid distance (comparison frame)",
        pairs: m
            .pairs
            .iter()
            .map(|x| PairReport {
                pred: p.movable[x.pred].name.clone(),
                gt: g.movable[x.gt].name.clone(),
                cost: x.cost,
            })
            .collect(),
        unmatched_pred: m
            .unmatched_pred
            .iter()
            .map(|&i| p.movable[i].name.clone())
            .collect(),
        unmatched_gt: m
            .unmatched_gt
            .iter()
            .map(|&i| g.movable[i].name.clone())
            .collect(),
        pred_movable: p.movable.len(),
        gt_movable: g.movable.len(),
    }
}

fn part_summaries(states: &[StateResult], n: usize) -> Vec<PartSummary> {
    (0..n)
        .filter_map(|i| {
            let first = states.first()?.parts.get(i)?;
            Some(PartSummary {
                pred: first.pred.clone(),
                gt: first.gt.clone(),
                mean: MeanMetrics::of(
                    states
                        .iter()
                        .filter_map(|s| s.parts.get(i)?.metrics.as_ref()),
                ),
            })
        })
        .collect()
}

struct Ctx<'a, 'b> {
    p: &'b Articulated<'a>,
    g: &'b Articulated<'a>,
    p_frame: Frame,
    g_frame: Frame,
    o: &'b CompareOptions,
    pairs: &'b [(&'b MovableJoint, &'b MovableJoint, f64)],
}

impl Ctx<'_, '_> {
    /// State frames: fixed, except per-asset normalisation, which is recomputed per state
    /// (keeping the rigid alignment found at state 0).
    fn frames(&self, p_mesh: &TriMesh, g_mesh: &TriMesh) -> (Frame, Frame) {
        if self.o.normalize != Normalize::PerAsset {
            return (self.p_frame, self.g_frame);
        }
        let mut pf = self.p_frame;
        let mut gf = self.g_frame;
        if let Some(s) = Similarity::per_asset(p_mesh) {
            pf.similarity = s;
        }
        if let Some(s) = Similarity::per_asset(g_mesh) {
            gf.similarity = s;
        }
        (pf, gf)
    }

    fn evaluate(
        &self,
        p_sched: &[(usize, Vec<f64>)],
        g_sched: &[(usize, Vec<f64>)],
    ) -> Result<Vec<StateResult>, CompareError> {
        let k = self.o.states;
        let pq = joint_vectors(&self.p.reference, p_sched, k);
        let gq = joint_vectors(&self.g.reference, g_sched, k);
        let mut out = Vec::with_capacity(k);
        for s in 0..k {
            let p_raw = self.p.whole_mesh(&pq[s]);
            let g_raw = self.g.whole_mesh(&gq[s]);
            let (pf, gf) = self.frames(&p_raw, &g_raw);
            let clouds = sample_pair(
                &pf.mesh(&p_raw),
                &gf.mesh(&g_raw),
                self.o.points,
                self.o.seed,
            );
            let whole = compare_point_sets(&clouds[0], &clouds[1], self.o.threshold).map_err(
                |e| match e {
                    NearestError::EmptyTargets => CompareError::EmptySurface {
                        state: s,
                        gt: g_raw.area() <= 0.0,
                    },
                    e => CompareError::Nearest(e),
                },
            )?;
            let parts = self
                .pairs
                .iter()
                .map(|(pj, gj, _)| {
                    let pm = pf.mesh(&self.p.links_mesh(&pq[s], &pj.moving_links));
                    let gm = gf.mesh(&self.g.links_mesh(&gq[s], &gj.moving_links));
                    PartState {
                        pred: pj.name.clone(),
                        gt: gj.name.clone(),
                        metrics: compare_surfaces(
                            &pm,
                            &gm,
                            self.o.part_points,
                            self.o.seed,
                            self.o.threshold,
                        )
                        .ok(),
                    }
                })
                .collect();
            let values = |sched: &[(usize, Vec<f64>)], a: &Articulated| -> Vec<(String, f64)> {
                sched
                    .iter()
                    .map(|(ji, v)| {
                        let name = a
                            .movable
                            .iter()
                            .find(|m| m.index == *ji)
                            .map(|m| m.name.clone())
                            .unwrap_or_default();
                        (name, v[s])
                    })
                    .collect()
            };
            out.push(StateResult {
                index: s,
                pred_values: values(p_sched, self.p),
                gt_values: values(g_sched, self.g),
                whole,
                parts,
                points: self.o.keep_points.then_some(clouds),
            });
        }
        Ok(out)
    }
}
