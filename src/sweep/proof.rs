//! Whether a direction's sweep skipped nothing between its samples.
//!
//! Samples alone see a contact only when it lasts longer than the step, so a
//! thin pin can cross a thin bar between two of them. A probe's clearance
//! certificate ([`super::clearance`]) covers the stretch it was measured for;
//! with `certify`, a stretch that no certificate covered is proven afterwards:
//! a probe clear at both ends of `[a, b]` cannot have fired inside it if its
//! measure at `b` bounds it for the whole travel `b - a`, or, failing that, its
//! measure at each midpoint for half its interval, splitting down to
//! [`PROOF_LEVELS`] halvings. The measures: surface distance against each
//! part's point speeds (plain pairs, eroded copies), vertex depths against
//! their allowance (a depth grows no faster than its point moves), a sheet
//! pair's certificate (onward only). A midpoint that fires is a contact the
//! samples stepped over. What cannot be proven (parts as good as touching,
//! motions a bound does not cover, pairs nothing tests) is recorded, so a
//! direction reports `certified: false` with the first stretch left to
//! samples and why.

use super::clearance::Motion;
use super::{JointContext, Probe, ProbeKind};
use serde::Serialize;
use std::collections::HashMap;

/// Halvings of an unproven sampling interval before it is left to samples:
/// surfaces that stay closer than 1/256 of a step to each other touch, for
/// every purpose of the sweep, and splitting further would not separate them.
pub const PROOF_LEVELS: u32 = 8;

/// Midpoints posed to prove one interval of one probe: two surfaces sliding
/// past each other for the whole interval would otherwise cost 2^levels.
const PROOF_POSES: usize = 16;

/// Why a stretch of a sweep rests on samples alone.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum GapKind {
    /// No certificate covered it and no proof was asked for (`--certify`).
    Sampled,
    /// A rest pair left out where the two links touch (C008): nothing tests it.
    UntestedRestPair,
    /// A closed rest pair no erosion separates, watched by vertex depths:
    /// some watched vertex came closer to its allowance than the last split
    /// could prove, or both links of the pair move, or a chain of joints
    /// moves one (the speed bound assumes one turn or one slide).
    VertexDepth,
    /// An open-shell rest pair (`--depth`) whose crossing depth no
    /// certificate bounds here: a point closer to its allowance than the last
    /// split could prove, or a motion the onward bound does not cover (a chain
    /// of joints, a mimic follower, the way back to the reference).
    SheetDepth,
    /// Surfaces closer than the last split of the interval could separate:
    /// touching, or as good as.
    NearContact,
    /// The direction ran out of samples (`max_samples`) before its end.
    SampleLimit,
    /// The joint was not swept (see the sweep's reason).
    NotSwept,
}

/// A direction that is not certified: the first stretch left to samples.
#[derive(Clone, Debug, Serialize)]
pub struct Uncertified {
    pub reason: GapKind,
    /// `[moving link, other link]` of the probe left to samples, if one.
    pub links: Option<[String; 2]>,
    /// The first stretch left to samples, `[from, to]` in joint values from
    /// the reference outward (null for a joint not swept).
    pub stretch: Option<[f64; 2]>,
    /// How many sampling intervals of the direction rest on samples alone.
    pub intervals: usize,
}

/// A stretch `[from, to]` of a search left to samples, why, and for which
/// link pair (indices).
#[derive(Clone, Copy, Debug)]
pub struct Gap {
    pub kind: GapKind,
    pub links: Option<(usize, usize)>,
    pub from: f64,
    pub to: f64,
}

/// The stretches of one search that no certificate or proof covers.
#[derive(Clone, Debug, Default)]
pub struct Gaps {
    pub first: Option<Gap>,
    pub intervals: usize,
    open: bool,
}

impl Gaps {
    /// Some probe rests on samples alone over `[from, to]`.
    pub fn note(&mut self, kind: GapKind, links: Option<(usize, usize)>, from: f64, to: f64) {
        self.open = true;
        self.first.get_or_insert(Gap {
            kind,
            links,
            from,
            to,
        });
    }

    /// The sampling interval being proven is done: count it if some probe
    /// was left to samples in it.
    pub fn end_interval(&mut self) {
        self.intervals += usize::from(std::mem::take(&mut self.open));
    }
}

/// How proving one probe over one interval ended.
pub(super) enum Proof {
    /// Clear through this joint value (past the interval when the end's
    /// certificate reaches on).
    Clear(f64),
    /// Proven up to this value; the rest of the interval is left to samples.
    Open(f64),
    /// It collides at `.1`, and was proven clear up to `.0`.
    Hit(f64, f64, super::Hit),
}

impl JointContext<'_> {
    /// Proves probe `p` clear on `[a, b]` of joint `ji`: proven up to `a`,
    /// found clear at `b`, where the world is posed. `q` is the pose vector
    /// to move the joint in; the world is left posed anywhere.
    ///
    /// A surface distance or a vertex depth bounds the probe both ways from
    /// where it is measured, so a measure at `b` or at a midpoint covers the
    /// travel before it too. A sheet pair's certificate in contact bounds only
    /// the motion onward: it is measured at the start of each piece instead.
    pub(super) fn prove(
        &mut self,
        ji: usize,
        p: Probe,
        (a, b): (f64, f64),
        q: &mut [f64],
        motions: &HashMap<usize, Motion>,
        per_unit: f64,
    ) -> Proof {
        let span = (b - a).abs();
        let dir = (b - a).signum();
        let both_ways = !matches!(p.kind, ProbeKind::Sheet { .. });
        let r = self.reference[ji];
        let how = |at: f64| (motions, per_unit, (at - r) * dir > 0.0);
        // Apart at the end for the whole interval: it also covers as much past it.
        if both_ways && self.probe_clear(p, span, how(b)) {
            return Proof::Clear(b + dir * span);
        }
        let mut stack = vec![(a, b, 0u32)];
        let mut poses = 0;
        while let Some((lo, hi, level)) = stack.pop() {
            let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo).abs());
            if !both_ways {
                q[ji] = lo;
                self.world.pose_links(q);
                if self.probe_clear(p, 2.0 * half, how(lo)) {
                    continue;
                }
            }
            q[ji] = mid;
            self.world.pose_links(q);
            poses += 1;
            if let Some(hit) = self.colliding(&[p]) {
                return Proof::Hit(lo, mid, hit);
            }
            if both_ways && self.probe_clear(p, half, how(mid)) {
                continue;
            }
            if level + 1 >= PROOF_LEVELS || poses >= PROOF_POSES {
                return Proof::Open(lo);
            }
            stack.push((mid, hi, level + 1));
            stack.push((lo, mid, level + 1));
        }
        Proof::Clear(b)
    }
}

impl JointContext<'_> {
    /// Whether probe `p`, posed as the world is, certainly cannot fire while
    /// the joint travels `travel` (either way, but a sheet pair in contact:
    /// onward only, and only moving `away` from the reference).
    fn probe_clear(
        &mut self,
        p: Probe,
        travel: f64,
        (motions, per_unit, away): (&HashMap<usize, Motion>, f64, bool),
    ) -> bool {
        match p.kind {
            ProbeKind::Surfaces { a, b, .. } => {
                self.surfaces_clear((a, b), travel, motions, (per_unit, None)) > 0.0
            }
            ProbeKind::Depth { a, b, rest, .. } => self.depths_clear((a, b, rest), travel, motions),
            ProbeKind::Sheet { sheet } => {
                let bounds = super::Bounds {
                    floor: travel,
                    cap: travel,
                    per_unit,
                    away,
                    onward: None,
                };
                self.sheet_travel(sheet, travel, motions, bounds) >= travel
            }
        }
    }

    /// Whether no watched vertex of rest pair `rest` can get deeper than its
    /// rest depth plus the tolerance within `travel`: a depth inside a closed
    /// mesh (its distance to the surface, 0 outside) is 1-Lipschitz in the
    /// point, so it grows no faster than the point moves against the other
    /// link. Only with one link of the pair moving, by one joint: a turn or a
    /// slide moves a point of the other link, seen from the mover, at the speed
    /// the mover's own point there has, which the turn leaves the same.
    fn depths_clear(
        &mut self,
        (a, b, rest): (usize, usize, usize),
        travel: f64,
        motions: &HashMap<usize, Motion>,
    ) -> bool {
        let (mover, motion) = match (motions.get(&a), motions.get(&b)) {
            (Some(m), None) => (a, m),
            (None, Some(m)) => (b, m),
            _ => return false,
        };
        let (Some(then), Some(frame), [_]) = (
            self.rest[rest].rest_depths.as_ref(),
            self.world.pose64(mover),
            motion.chain.as_slice(),
        ) else {
            return false;
        };
        let to_mover = frame.inverse();
        // The f32 depths round; this keeps the bound on the safe side.
        let allowance = self.tol_w as f64 - DEPTH_ROUNDING * super::world::WORLD_SIZE;
        let mut clear = true;
        let mut seen = 0;
        self.world
            .each_vertex_depth(a, b, super::rest::DEPTH_SAMPLES, None, |i, now, v| {
                let margin = then.get(i).map_or(0.0, |t| *t as f64) + allowance - now as f64;
                seen = i + 1;
                if !clear {
                    return;
                }
                let local = if v.inner == mover {
                    v.local.as_dvec3()
                } else {
                    to_mover.transform_point3(v.world.as_dvec3())
                };
                clear = margin >= motion.point_speed(local) * travel;
            });
        clear && seen == then.len()
    }
}

/// Rounding of an f32 depth (a few ulps at the world's size), as a fraction
/// of the asset's diagonal.
const DEPTH_ROUNDING: f64 = 1e-6;

impl Probe {
    /// Why a stretch this probe could not be proven clear on is left to samples.
    pub fn too_close(&self) -> GapKind {
        match self.kind {
            ProbeKind::Depth { .. } => GapKind::VertexDepth,
            ProbeKind::Sheet { .. } => GapKind::SheetDepth,
            ProbeKind::Surfaces { .. } => GapKind::NearContact,
        }
    }
}
