//! Predicted-vs-ground-truth metrics used in articulated-object papers.
//!
//! Conventions shared by every file here:
//!
//! * **Roles.** The first argument is the *prediction*, the second the *ground truth* (GT).
//!   "Accuracy" is the mean distance from predicted points to the GT, "completeness" the mean
//!   distance from GT points to the prediction (the Occupancy-Networks / NeuralRecon / FreeArt3D
//!   vocabulary).
//! * **Precision.** Geometry arrives in `f32` (meshes are `f32`); every distance, mean and angle
//!   is computed and returned in `f64`, so sums over 10^5 points do not lose digits.
//! * **Units.** Metrics are in the units of the frame they are given. Put both assets through
//!   the same [`normalize::Similarity`] first to get the papers' "fraction of the largest GT bbox
//!   extent" units; the F-score threshold is expressed in that same frame.
//! * **Determinism.** Surface sampling is a pure function of (surface, N, seed), never of thread
//!   scheduling, so an asset compared with itself yields CD = 0 and F = 1 exactly.
//! * **Missing values.** A metric that does not exist for an input (pivot error of a prismatic
//!   joint, axis error of a zero axis, Chamfer against an empty set) is `None`, never NaN and
//!   never a made-up 0.
//!
//! Files: [`sampling`] (surface points), [`nearest`] (exact nearest-neighbour distances),
//! [`chamfer`] (CD / F-score from those distances), [`joint_error`] (axis, pivot, range, type),
//! [`hungarian`] (optimal part/joint matching), [`normalize`] (normalising similarities and
//! rigid ICP alignment), [`shapes`] (analytic test surfaces for tests and benches).
//!
//! The asset-level protocol on top: [`articulated`] (posing an asset), [`frame`] (the
//! comparison frame), [`matching`] (joint matching), [`states`] (the K states),
//! [`correspondence`] (physical correspondence of two joint conventions), [`protocol`] (the
//! whole comparison), [`report`] (JSON / text), [`batch`] (directory pairs).
//!
//! Typical use (the URDF layer supplies posed meshes and joints in one frame):
//! `let s = Similarity::from_gt_bbox(&gt)?;` then
//! `compare_surfaces(&s.mesh(&pred), &s.mesh(&gt), 100_000, seed, 0.05)` and
//! `joint_errors(&s.joint(&pred_joint), &s.joint(&gt_joint))`, with [`assign`] pairing parts or
//! joints first when there are several.

pub mod articulated;
pub mod batch;
pub mod chamfer;
pub mod correspondence;
pub mod frame;
pub mod hungarian;
pub mod joint_error;
pub mod matching;
pub mod nearest;
pub mod normalize;
pub mod protocol;
pub mod report;
pub mod sampling;
pub mod shapes;
pub mod states;

pub use chamfer::{PointMetrics, compare_point_sets, compare_surfaces, point_metrics};
pub use hungarian::{Assignment, assign};
pub use joint_error::{JointKind, JointLine};
pub use nearest::{NearestError, NearestIndex, brute_force_distances, nearest_distances};
pub use normalize::{RigidAlignment, Similarity, rigid_align};
pub use protocol::{Align, CompareOptions, Comparison, Normalize, compare_assets};
pub use sampling::sample_surface;
