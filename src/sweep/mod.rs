//! Collision sweeps: every movable joint is swept from the reference pose to each
//! limit (and past it, to see whether the limit could be wider), and the first
//! contact in each direction is located by sampling then bisection.
//!
//! Sampling is dense enough that no surface point moves more than the step length
//! between two samples, so thin panels are not tunnelled through. Tests that a
//! clearance certificate shows cannot fire are skipped (conservative
//! advancement, [`clearance`]); when all are, the sweep jumps ahead.

pub mod adjacency;
pub mod broad;
pub mod calibrate;
pub mod clearance;
pub mod depth;
pub mod exact;
pub mod held;
pub mod inside;
pub mod limit_continuous;
pub mod material;
pub mod parallel;
pub mod proof;
pub mod rest;
pub mod rules;
pub mod speed;
pub mod topology;
pub mod wave;
pub mod world;

use crate::model::Asset;
use crate::model::kinematics::{KinJoint, Kinematics};
use crate::model::urdf::JointType;
use clearance::Motion;
use glam::{DAffine3, DVec3};
use rapier3d::parry::bounding_volume::{Aabb, BoundingVolume};
use rest::RestContact;
use serde::Serialize;
use std::collections::{HashMap, HashSet};
use std::time::Instant;
use world::{Variant, World};

#[derive(Clone, Debug)]
pub struct SweepOptions {
    /// Penetration (asset units) below which contact counts as touching; default
    /// [`DEFAULT_TOLERANCE`] × the asset's diagonal.
    pub tolerance: Option<f64>,
    /// Largest surface displacement between samples (asset units); default twice
    /// the tolerance: two 1 mm panels passing each other overlap during 2 mm of
    /// relative travel, so no sample pair can straddle the overlap.
    pub step: Option<f64>,
    /// Samples per direction before giving up on it: its status is then
    /// `not-swept`, `free` ends where it stopped, C010 says so.
    pub max_samples: usize,
    /// Leave out pairs of adjacent links (MoveIt's "Adjacent": joined by a joint,
    /// bridging links without geometry), whose hulls robot descriptions let
    /// overlap around the joint.
    pub skip_adjacent: bool,
    /// Depth (asset units) up to which a contact is a graze, not a pass-through;
    /// default [`DEFAULT_GRAZE`] × the moving part's bounding-box diagonal.
    /// 0: every contact passes through.
    pub graze: Option<f64>,
    /// Report depth (`--depth`): every contact's depth profile to the end of
    /// its search, past the limit too. Without it a contact is measured only
    /// as far as its class (graze or passes-through) needs.
    pub depth: bool,
    /// Prove the stretches between samples that no clearance certificate
    /// covers ([`proof`]); without it they are reported as sampled.
    pub certify: bool,
    /// Test every pair whose relative pose changes, without the broad phase
    /// ([`broad`]): the same results, slower; for checking the broad phase.
    pub every_pair: bool,
}

impl Default for SweepOptions {
    fn default() -> Self {
        SweepOptions {
            tolerance: None,
            step: None,
            max_samples: 200_000,
            skip_adjacent: false,
            graze: None,
            depth: false,
            certify: false,
            every_pair: false,
        }
    }
}

/// Default tolerance as a fraction of the asset's bounding-box diagonal (0.5 mm
/// on a 1 m cabinet, 25 µm on a 5 cm stapler).
pub const DEFAULT_TOLERANCE: f64 = 5e-4;

/// Contacts within this many tolerance-travels of a limit or of the reference count
/// as at it: a rest pair reports growth once its overlap exceeds the tolerance,
/// which at an eroded corner takes up to √3 tolerances of travel.
pub const CLASSIFY_SLACK: f64 = 2.0;

/// Least search past a declared limit, in tolerance travels.
pub const PAST_LIMIT_TOLERANCES: f64 = 20.0;

/// Bisection stops when the bracket is narrower than this (rad, or asset units).
pub const RESOLUTION: f64 = 1e-9;

/// The default step, in tolerances ([`SweepOptions::step`]).
const DEFAULT_STEP: f64 = 2.0;

/// How many grazes of other pairs the search for a deeper contact past a
/// grazing first contact passes over before it stops looking.
const GRAZES_PASSED: usize = 4;

/// Default graze depth as a fraction of the moving part's bounding-box
/// diagonal (1 cm on a 1 m door): a hinge axis a little off digs this deep.
pub const DEFAULT_GRAZE: f64 = 0.01;

/// Depth samples from a first contact to the end of the search.
pub const PROFILE_SAMPLES: usize = 48;

/// How deep a direction's contact goes, from the first contact on (asset units).
#[derive(Clone, Debug, Default, Serialize)]
pub struct Penetration {
    /// Largest excess depth between the reference and the declared limit.
    pub max_depth: f64,
    pub q_at_max: Option<f64>,
    /// `[moving link, other link]` at the deepest point.
    pub links: Option<[String; 2]>,
    /// The deepest point at `q_at_max`, in the asset's frame (the reference
    /// frame of the root, as contact points are).
    pub point: Option<[f64; 3]>,
    /// Excess depth at the declared limit.
    pub depth_at_limit: f64,
    /// Largest excess depth searched past the declared limit.
    pub max_depth_past_limit: f64,
    /// First value at which the excess depth exceeds the graze depth (where
    /// `calibrate` stops the limit); null when it never does within the search.
    pub q_beyond_graze: Option<f64>,
    /// `[q, depth]` samples from the first contact to the end of the search.
    pub profile: Vec<[f64; 2]>,
}

/// How far along a direction its depth profile is sampled.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Extent {
    /// To the end of the search (`--depth`).
    Search,
    /// To the limit, and only until the contact is deeper than the graze depth:
    /// as far as it takes to class it.
    UntilClassed,
}

/// Severity of a direction's contact before its limit.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ContactClass {
    /// No contact before the limit.
    None,
    /// Shallower than the graze depth all the way to the limit.
    Graze,
    /// Deeper than the graze depth before the limit.
    PassesThrough,
}

/// The joint that moves the part a direction is stopped by, and from which of its values
/// that direction is clear to its limit.
#[derive(Clone, Debug, Serialize)]
pub struct BlockedBy {
    pub joint: String,
    /// The value of `joint` nearest its reference from which the direction reaches its limit
    /// without contact (rad or m); `null` when no value in `joint`'s range clears it.
    pub clear_from: Option<f64>,
}

/// Values of the blocking joint tried on each side of its reference before bisecting.
pub const BLOCKER_SAMPLES: usize = 8;

/// `clear_from` is bisected to this fraction of the blocking joint's range.
pub const BLOCKER_RESOLUTION: f64 = 1e-5;

#[derive(Clone, Debug, Serialize)]
pub struct Contact {
    pub q: f64,
    /// `[moving link, other link]`.
    pub links: [String; 2],
    /// Where they meet, in the asset (root link) frame.
    pub point: [f64; 3],
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Status {
    Ok,
    LimitPastContact,
    FreePastLimit,
    BlockedAtReference,
    NotSwept,
}

#[derive(Clone, Debug, Serialize)]
pub struct Directions<T> {
    pub upper: T,
    pub lower: T,
}

/// Index of the upper direction in a sweep's per-direction arrays (`free`).
const UPPER: usize = 1;
/// Index of the lower direction.
const LOWER: usize = 0;

impl<T> From<[T; 2]> for Directions<T> {
    /// A per-direction array, indexed by [`LOWER`] and [`UPPER`].
    fn from([lower, upper]: [T; 2]) -> Directions<T> {
        Directions { upper, lower }
    }
}

impl JointSweep {
    /// Where a direction's contact first gets deeper than the graze depth:
    /// another pair's contact past a grazing first contact, or, measured with
    /// `--depth`, the first contact's own pair. The limit `calibrate` sets
    /// and the one C001's hint names stop there.
    pub fn deeper_than_graze_at(&self, upper: bool) -> Option<f64> {
        let (other, own) = match (upper, &self.penetration) {
            (true, p) => (&self.deep_contact.upper, p.as_ref().map(|p| &p.upper)),
            (false, p) => (&self.deep_contact.lower, p.as_ref().map(|p| &p.lower)),
        };
        other.as_ref().map(|c| c.q).or_else(|| own?.q_beyond_graze)
    }

    /// The declared limits that hold: none for a continuous joint, whose
    /// `<limit>` values are ignored (J010).
    pub fn limits(&self) -> Option<[f64; 2]> {
        self.declared.filter(|_| self.kind != "continuous")
    }

    /// This sweep of the upper direction with the lower direction of `lower`, a
    /// sweep of the same joint: samples, pair tests and time add up.
    fn with_lower_of(mut self, lower: JointSweep) -> JointSweep {
        if let (Some(f), Some(g)) = (&mut self.free, lower.free) {
            f[LOWER] = g[LOWER];
        }
        self.first_contact.lower = lower.first_contact.lower;
        self.deep_contact.lower = lower.deep_contact.lower;
        self.status.lower = lower.status.lower;
        if let (Some(p), Some(l)) = (&mut self.penetration, lower.penetration) {
            p.lower = l.lower;
        }
        if let (Some(c), Some(l)) = (&mut self.contact_class, lower.contact_class) {
            c.lower = l.lower;
        }
        self.blocked_by.lower = lower.blocked_by.lower;
        self.certified.lower = lower.certified.lower;
        self.uncertified.lower = lower.uncertified.lower;
        self.samples += lower.samples;
        self.pair_tests += lower.pair_tests;
        self.time_ms += lower.time_ms;
        self
    }

    /// A joint not swept yet: nothing found, nothing measured.
    pub fn blank(
        joint: &str,
        kind: &str,
        reference: f64,
        declared: Option<[f64; 2]>,
    ) -> JointSweep {
        JointSweep {
            joint: joint.to_string(),
            kind: kind.to_string(),
            declared,
            reference,
            free: None,
            searched: None,
            first_contact: Directions {
                upper: None,
                lower: None,
            },
            deep_contact: Directions {
                upper: None,
                lower: None,
            },
            status: Directions {
                upper: Status::NotSwept,
                lower: Status::NotSwept,
            },
            penetration: None,
            contact_class: None,
            graze: None,
            blocked_by: Directions {
                upper: None,
                lower: None,
            },
            certified: Directions {
                upper: false,
                lower: false,
            },
            uncertified: Directions {
                upper: Some(not_swept()),
                lower: Some(not_swept()),
            },
            reason: None,
            moving_links: Vec::new(),
            tolerance_q: 0.0,
            pairs: 0,
            samples: 0,
            pair_tests: 0,
            time_ms: 0.0,
            tested: Vec::new(),
        }
    }
}

fn not_swept() -> proof::Uncertified {
    proof::Uncertified {
        reason: proof::GapKind::NotSwept,
        links: None,
        stretch: None,
        intervals: 0,
    }
}

#[derive(Clone, Debug, Serialize)]
pub struct JointSweep {
    pub joint: String,
    #[serde(rename = "type")]
    pub kind: String,
    pub declared: Option<[f64; 2]>,
    pub reference: f64,
    /// The collision-free interval around the reference, within `searched`.
    pub free: Option<[f64; 2]>,
    /// How far each direction was searched (past the declared limits, to tell
    /// `free-past-limit`; one full turn for rotations).
    pub searched: Option<[f64; 2]>,
    pub first_contact: Directions<Option<Contact>>,
    /// Where another pair first passes through (deeper than the graze depth
    /// before the limit) when the first contact only grazes: a finger tip
    /// grazing its finger before the finger meets the palm.
    pub deep_contact: Directions<Option<Contact>>,
    pub status: Directions<Status>,
    /// Depth along the sweep after each first contact (with `--depth`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub penetration: Option<Directions<Penetration>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contact_class: Option<Directions<ContactClass>>,
    /// The graze depth used (asset units; with `--depth`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub graze: Option<f64>,
    /// Per direction stopped before its limit by a part another joint moves (not an
    /// ancestor of this one): that joint, and from which value it lets this one reach its
    /// limit. `null` for a direction stopped by anything else, or not stopped.
    pub blocked_by: Directions<Option<BlockedBy>>,
    /// Per direction, whether every stretch up to its first contact (or its
    /// end) was proven clear of every tested pair, not only seen clear at
    /// the samples ([`proof`]).
    pub certified: Directions<bool>,
    /// Per direction not certified, the first stretch left to samples and why.
    pub uncertified: Directions<Option<proof::Uncertified>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    pub moving_links: Vec<String>,
    /// Joint travel equivalent to the tolerance at the part's farthest point.
    pub tolerance_q: f64,
    pub pairs: usize,
    pub samples: usize,
    pub pair_tests: usize,
    pub time_ms: f64,
    /// The link pairs tested (`[a, b]`, a moving), for checking the broad phase.
    #[serde(skip)]
    pub tested: Vec<[usize; 2]>,
}

/// How the sweep was set up, for reading its numbers.
#[derive(Clone, Debug, Serialize)]
pub struct SweepSetup {
    /// Penetration below which contact counts as touching (asset units).
    pub tolerance: f64,
    /// Bounding-box diagonal at the reference pose (asset units).
    pub diagonal: f64,
    /// Joint values of the reference pose: 0 clamped into the limits.
    pub reference: Vec<(String, f64)>,
    /// Joints whose 0 was outside their limits.
    pub clamped: Vec<String>,
    /// Links checked with their visual geometry (they have no collision elements).
    pub visual_geometry: Vec<String>,
    /// Links whose meshes are open shells: no containment test for them.
    pub open_meshes: Vec<String>,
    /// Adjacent link pairs left out of every sweep (`--skip-adjacent`).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub skipped_adjacent: Vec<[String; 2]>,
    /// World building, rest contacts and copies, before the first joint is swept.
    pub time_ms: f64,
}

#[derive(Clone, Debug, Serialize)]
pub struct SweepReport {
    pub sweep_setup: SweepSetup,
    pub rest_contacts: Vec<RestContact>,
    /// Parts whose geometry is duplicated in or fused with another link.
    pub copies: Vec<CopyFinding>,
    pub sweeps: Vec<JointSweep>,
}

#[derive(Clone, Debug, Serialize)]
pub struct CopyFinding {
    /// `[moving link, other link]`.
    pub links: [String; 2],
    /// `ghost` (the other link holds a copy of the moving part) or `fused`.
    pub kind: &'static str,
    /// Fractions of each link's surface lying on the other's: `[moving on other, other on moving]`.
    pub coverage: [f64; 2],
    pub reason: String,
}

pub fn sweep_asset(asset: &Asset, options: &SweepOptions) -> Option<SweepReport> {
    let t0 = Instant::now();
    let kin = asset.kinematics.as_ref()?;
    let (reference, clamped) = kin.reference();
    // Every joint's sweep starts from these: computed once, not per joint.
    let reference_poses = kin.link_poses(&reference);
    let diagonal = asset_diagonal(asset, &reference_poses)?;
    let tolerance = options.tolerance.unwrap_or(DEFAULT_TOLERANCE * diagonal);
    let mut world = World::build(asset, diagonal)?;
    let tol_w = (tolerance * world.scale) as f32;
    let step_w = options.step.unwrap_or(DEFAULT_STEP * tolerance) * world.scale;
    world.contain_margin = tol_w;
    world.set_configuration(&reference);
    let rigid = rigid_groups(kin);
    let skipped = if options.skip_adjacent {
        adjacency::adjacent_pairs(kin, &|l| world.has_shape(l))
    } else {
        HashSet::new()
    };
    let boxes = broad::RestBoxes::new(&world, &reference_poses);
    let near_at_rest = match options.every_pair {
        true => None,
        false => Some(boxes.pairs_within(tol_w)),
    };
    let rest_contacts = find_rest_contacts(
        &mut world,
        kin,
        (&rigid, &skipped),
        near_at_rest.as_deref(),
        tol_w,
    );
    world.watch_sheet_pairs();
    let links = kin.link_names.len();
    let neighbours = |pairs: &mut dyn Iterator<Item = (usize, usize)>| {
        let mut by_link = vec![Vec::new(); links];
        for (a, b) in pairs {
            by_link[a].push(b);
            by_link[b].push(a);
        }
        for partners in &mut by_link {
            partners.sort_unstable();
            partners.dedup();
        }
        by_link
    };
    let rest_partners = neighbours(&mut rest_contacts.iter().map(|r| r.index));
    let skipped_partners = neighbours(&mut skipped.iter().copied());
    let shaped = (0..links).filter(|&l| world.has_shape(l)).count();
    let copies = find_copies(&world, &rest_contacts, tol_w);
    let rest_index: HashMap<(usize, usize), usize> = rest_contacts
        .iter()
        .enumerate()
        .map(|(i, r)| (key(r.index.0, r.index.1), i))
        .collect();
    let setup_ms = t0.elapsed().as_secs_f64() * 1e3;
    let swept: Vec<(usize, &KinJoint)> = (kin.joints.iter().enumerate())
        .filter_map(|(ji, j)| Some((ji, j.as_ref()?)))
        .filter(|(_, j)| j.kind != JointType::Fixed)
        .collect();
    // Each direction is a work item of its own: one joint's two directions can be
    // most of an asset's sweep (the box's flap, the double pendulum's lower arm).
    let items: Vec<(usize, &KinJoint, usize)> = swept
        .iter()
        .flat_map(|&(ji, j)| [(ji, j, UPPER), (ji, j, LOWER)])
        .collect();
    let halves = parallel::on_forks(&mut world, &items, |world, &(ji, j, d)| {
        let mut reference = reference.clone();
        let mut ctx = JointContext {
            world,
            kin,
            reference: &mut reference,
            reference_poses: &reference_poses,
            rest: &rest_contacts,
            rest_index: &rest_index,
            skipped: &skipped,
            boxes: &boxes,
            rest_partners: &rest_partners,
            skipped_partners: &skipped_partners,
            shaped,
            tol_w,
            step_w,
            options,
            memos: HashMap::new(),
            last_search: None,
        };
        ctx.sweep(ji, j, d)
    });
    let mut halves = halves.into_iter();
    let sweeps: Vec<JointSweep> = std::iter::from_fn(|| {
        let upper = halves.next()?;
        Some(upper.with_lower_of(halves.next()?))
    })
    .collect();
    let names = |f: &dyn Fn(&world::LinkShape) -> bool| -> Vec<String> {
        world
            .shapes
            .iter()
            .enumerate()
            .filter(|(_, s)| s.as_ref().is_some_and(f))
            .map(|(i, _)| kin.link_names[i].clone())
            .collect()
    };
    let sweep_setup = SweepSetup {
        tolerance,
        diagonal,
        reference: kin
            .order
            .iter()
            .filter_map(|&ji| {
                kin.joints[ji]
                    .as_ref()
                    .filter(|j| j.kind != JointType::Fixed)
                    .map(|j| (j.name.clone(), reference[ji]))
            })
            .collect(),
        clamped: clamped
            .iter()
            .map(|&ji| {
                kin.joints[ji]
                    .as_ref()
                    .map(|j| j.name.clone())
                    .unwrap_or_default()
            })
            .collect(),
        visual_geometry: names(&|s| s.from_visual),
        open_meshes: names(&|s| !s.closed),
        skipped_adjacent: {
            let mut v: Vec<[String; 2]> = skipped
                .iter()
                .map(|&(a, b)| {
                    // Alphabetical within each pair, as in an SRDF.
                    let mut pair = [kin.link_names[a].clone(), kin.link_names[b].clone()];
                    pair.sort();
                    pair
                })
                .collect();
            v.sort();
            v
        },
        time_ms: setup_ms,
    };
    let mut copies = copies;
    copies.extend(stuck_parts(&sweeps, &rest_contacts, &copies));
    Some(SweepReport {
        sweep_setup,
        rest_contacts,
        copies,
        sweeps,
    })
}

/// A part welded to its body: blocked at the reference in both directions its
/// limits allow, by a link it already overlaps at rest (and not already reported
/// as a copy).
fn stuck_parts(
    sweeps: &[JointSweep],
    rest: &[RestContact],
    known: &[CopyFinding],
) -> Vec<CopyFinding> {
    let mut out = Vec::new();
    for s in sweeps {
        let blocked = |st: Status| st == Status::BlockedAtReference;
        let (Some(up), Some(lo)) = (&s.first_contact.upper, &s.first_contact.lower) else {
            continue;
        };
        if !(blocked(s.status.upper) && blocked(s.status.lower)) {
            continue;
        }
        for c in [up, lo] {
            let pair =
                |r: &&RestContact| r.links.contains(&c.links[0]) && r.links.contains(&c.links[1]);
            let already = known.iter().chain(&out).any(|k: &CopyFinding| {
                k.links.contains(&c.links[0]) && k.links.contains(&c.links[1])
            });
            if rest.iter().any(|r| pair(&r)) && !already {
                out.push(CopyFinding {
                    links: c.links.clone(),
                    kind: "fused",
                    coverage: [0.0, 0.0],
                    reason: format!("joint `{}` cannot move either way from its reference: the overlap grows at once in both directions", s.joint),
                });
            }
        }
    }
    out
}

fn key(a: usize, b: usize) -> (usize, usize) {
    (a.min(b), a.max(b))
}

/// Diagonal of the asset's bounding box with its links at `poses`.
fn asset_diagonal(asset: &Asset, poses: &[Option<DAffine3>]) -> Option<f64> {
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    for (link, pose) in poses.iter().enumerate() {
        let Some(pose) = pose else { continue };
        let (mesh, _) = asset.collision_mesh(link);
        for v in mesh.vertices.iter().filter(|v| v.is_finite()) {
            let p = pose.transform_point3(v.as_dvec3());
            lo = lo.min(p);
            hi = hi.max(p);
        }
    }
    let d = (hi - lo).length();
    (d.is_finite() && d > 0.0).then_some(d)
}

/// Links that can never move relative to each other (joined by fixed joints, or
/// joints the sweep holds still) share a group.
fn rigid_groups(kin: &Kinematics) -> Vec<usize> {
    let mut group: Vec<usize> = (0..kin.link_names.len()).collect();
    fn find(g: &mut [usize], i: usize) -> usize {
        let mut r = i;
        while g[r] != r {
            r = g[r];
        }
        g[i] = r;
        r
    }
    for j in kin.joints.iter().flatten() {
        let moves = j.kind.is_single_dof() && j.axis.is_some();
        if !moves {
            let (a, b) = (find(&mut group, j.parent), find(&mut group, j.child));
            group[a] = b;
        }
    }
    (0..group.len()).map(|i| find(&mut group, i)).collect()
}

/// Joint travel per unit of the path (radians of a turn, world units of a
/// slide) by which links `a` and `b` move relative to each other when only
/// one of them moves, by one joint at unit gain: the motion is then one turn
/// or one slide.
fn one_turn_or_slide(motions: &HashMap<usize, Motion>, a: usize, b: usize) -> Option<f64> {
    let movers: Vec<&Motion> = [a, b].iter().filter_map(|l| motions.get(l)).collect();
    let [mover] = movers.as_slice() else {
        return None;
    };
    let [joint] = mover.chain.as_slice() else {
        return None;
    };
    (joint.gain == 1.0).then(|| match joint.rotational {
        true => 1.0,
        false => 1.0 / mover.unit,
    })
}

/// `close` lists the pairs whose boxes come within `tol_w` ([`broad::RestBoxes::pairs_within`]):
/// no other pair can touch, overlap or hold the other; `None` asks every pair.
fn find_rest_contacts(
    world: &mut World,
    kin: &Kinematics,
    (rigid, skipped): (&[usize], &HashSet<(usize, usize)>),
    close: Option<&[(usize, usize)]>,
    tol_w: f32,
) -> Vec<RestContact> {
    let candidates = world.candidates();
    let touching: HashSet<(usize, usize)> = candidates
        .iter()
        .copied()
        .filter(|((a, va), (b, vb))| *va == Variant::Plain && *vb == Variant::Plain && a < b)
        .map(|((a, _), (b, _))| (a, b))
        .filter(|&(a, b)| world.intersects(a, Variant::Plain, b, Variant::Plain))
        .collect();
    let links: Vec<usize> = (0..kin.link_names.len())
        .filter(|&l| world.has_shape(l))
        .collect();
    let every: Vec<(usize, usize)>;
    let close = match close {
        Some(close) => close,
        None => {
            every = links
                .iter()
                .enumerate()
                .flat_map(|(i, &a)| links[i + 1..].iter().map(move |&b| (a, b)))
                .collect();
            &every
        }
    };
    let depth = |mut l: usize| {
        let mut d = 0;
        while let Some(j) = kin.parent_joint[l].and_then(|j| kin.joints[j].as_ref()) {
            l = j.parent;
            d += 1;
            if d > kin.link_names.len() {
                break;
            }
        }
        d
    };
    let mut out = Vec::new();
    for &(a, b) in close {
        if rigid[a] == rigid[b] || skipped.contains(&key(a, b)) {
            continue;
        }
        let overlapping = candidates.contains(&((a, Variant::Plain), (b, Variant::Plain)));
        let contained = overlapping && world.contains(a, b);
        // Closer than the tolerance is touching, distance 0 included: the
        // exact test alone classes a door 10 µm above its body as separated,
        // and then reports its first µrad of travel as a collision.
        let near = touching.contains(&key(a, b)) || world.within(a, b, tol_w as f64);
        if !near && !contained {
            continue;
        }
        // Erode the deeper link: usually the moving part resting against its body.
        let (x, y) = if depth(a) > depth(b) || (depth(a) == depth(b) && a > b) {
            (a, b)
        } else {
            (b, a)
        };
        let mut rc = rest::measure(world, x, y, tol_w, contained);
        if contained {
            rc.overlap = None;
        }
        out.push(rc);
    }
    out
}

/// Samples per link when measuring how much of one surface lies on another.
const COVERAGE_SAMPLES: usize = 512;

fn find_copies(world: &World, rest: &[RestContact], tol_w: f32) -> Vec<CopyFinding> {
    let mut out = Vec::new();
    for r in rest {
        let (a, b) = r.index;
        let cov = [
            rest::coverage(world, a, b, tol_w, COVERAGE_SAMPLES),
            rest::coverage(world, b, a, tol_w, COVERAGE_SAMPLES),
        ];
        let copy = rules::COPY_COVERAGE;
        let (kind, reason) = match (cov[0] >= copy, cov[1] >= copy) {
            (true, true) => ("fused", "both links hold the same geometry".to_string()),
            (true, false) => ("ghost", format!("`{}` holds a copy of it", r.links[1])),
            (false, true) => (
                "fused",
                format!("its mesh also carries `{}`'s geometry", r.links[1]),
            ),
            _ => continue,
        };
        out.push(CopyFinding {
            links: r.links.clone(),
            kind,
            coverage: cov,
            reason,
        });
    }
    out
}

struct JointContext<'a> {
    world: &'a mut World,
    kin: &'a Kinematics,
    /// Every joint's reference value; [`JointContext::blocked_by`] moves another joint's
    /// for a while and puts it back.
    reference: &'a mut [f64],
    /// Link poses at `reference`.
    reference_poses: &'a [Option<DAffine3>],
    rest: &'a [RestContact],
    rest_index: &'a HashMap<(usize, usize), usize>,
    /// Pairs left out of every sweep (`skip_adjacent`).
    skipped: &'a HashSet<(usize, usize)>,
    /// The broad phase's boxes at the reference.
    boxes: &'a broad::RestBoxes,
    /// Per link, the links it forms a rest contact with, and those it is never
    /// tested against (`skipped`).
    rest_partners: &'a [Vec<usize>],
    skipped_partners: &'a [Vec<usize>],
    /// How many links have geometry.
    shaped: usize,
    tol_w: f32,
    step_w: f64,
    options: &'a SweepOptions,
    /// Per vertex-depth rest pair (by rest index), how far its vertices are
    /// from counting.
    memos: HashMap<usize, world::DepthMemo>,
    /// The last search [`JointContext::first_hit`] made.
    last_search: Option<LastSearch>,
}

/// What [`JointContext::first_hit`] searched (pairs, stretch, every joint's reference)
/// and found.
struct LastSearch {
    pairs: Vec<PairTest>,
    stretch: (f64, f64),
    reference: Vec<f64>,
    hit: Option<(f64, Hit)>,
}

/// How a pair is tested during one joint's sweep.
#[derive(Clone, Copy, PartialEq)]
enum PairTest {
    /// Surfaces or containment of the plain meshes; `.0` is the moving link.
    Plain(usize, usize),
    /// A rest pair: the eroded copy of `.0` against `.1`.
    Eroded(usize, usize),
    /// A rest pair whose overlap cannot be measured (reported as C008). Its probe
    /// asks for `.1`'s triangles away from the rest contact, but that copy is only
    /// built for measured pairs, so it never fires: the pair is not tested, and a
    /// joint whose only partner it is reads free rather than not swept.
    AwayFromRest(usize, usize),
    /// A rest pair no erosion separates: some vertex deeper than at rest by more
    /// than the tolerance (depths in the rest contact `.2`), or the rest of `.1`
    /// crossed exactly.
    Depth(usize, usize, usize),
    /// An open-shell rest pair measured by depth (sheet pair `.2` of the world):
    /// some point crossed the other's band deeper than its allowance plus the
    /// tolerance, or the triangles outside the two bands meet exactly.
    Sheet(usize, usize, usize),
}

impl PairTest {
    fn links(self) -> (usize, usize) {
        match self {
            PairTest::Plain(a, b)
            | PairTest::Eroded(a, b)
            | PairTest::AwayFromRest(a, b)
            | PairTest::Depth(a, b, _)
            | PairTest::Sheet(a, b, _) => (a, b),
        }
    }
}

/// One query of a pair test. Each has its own clearance certificate: a rest
/// pair's eroded copy stays a tolerance from its body all sweep long, while the
/// rest of the same two links may be far apart and need no test for a while.
#[derive(Clone, Copy)]
struct Probe {
    pair: PairTest,
    kind: ProbeKind,
}

#[derive(Clone, Copy, PartialEq)]
enum ProbeKind {
    /// The surfaces of two copies meet; with `containment`, also one closed
    /// mesh holding the other (containment implies overlapping boxes too).
    Surfaces {
        a: (usize, Variant),
        b: (usize, Variant),
        containment: bool,
    },
    /// Some sampled vertex of rest pair `rest` lies deeper than at rest by more
    /// than the tolerance, where `mover` (the one link of the two that moves,
    /// when only one does) did not reach at rest ([`JointContext::depth_grew`]).
    Depth {
        a: usize,
        b: usize,
        rest: usize,
        mover: Option<usize>,
    },
    /// Some point of sheet pair `sheet` crossed the other link's band deeper
    /// than its allowance plus the tolerance.
    Sheet { sheet: usize },
}

impl PairTest {
    /// The queries of this test; `moves(l)`: link `l` moves in this sweep.
    fn probes(self, moves: impl Fn(usize) -> bool) -> Vec<Probe> {
        let surfaces = |a, b, containment| ProbeKind::Surfaces { a, b, containment };
        let (plain, eroded, rest, other) = (
            Variant::Plain,
            Variant::ErodedFor,
            Variant::RestPartFor,
            Variant::OtherPartFor,
        );
        let kinds = match self {
            PairTest::Plain(a, b) => vec![surfaces((a, plain), (b, plain), true)],
            PairTest::Eroded(a, b) => vec![
                surfaces((a, eroded(b)), (b, rest(a)), false),
                surfaces((a, plain), (b, other(a)), false),
            ],
            PairTest::AwayFromRest(a, b) => vec![surfaces((a, plain), (b, other(a)), false)],
            PairTest::Depth(a, b, r) => vec![
                surfaces((a, plain), (b, other(a)), false),
                ProbeKind::Depth {
                    a,
                    b,
                    rest: r,
                    mover: match (moves(a), moves(b)) {
                        (true, false) => Some(a),
                        (false, true) => Some(b),
                        _ => None,
                    },
                },
            ],
            PairTest::Sheet(a, b, k) => vec![
                surfaces((a, plain), (b, other(a)), false),
                surfaces((a, other(b)), (b, rest(a)), false),
                ProbeKind::Sheet { sheet: k },
            ],
        };
        kinds
            .into_iter()
            .map(|kind| Probe { pair: self, kind })
            .collect()
    }
}

/// How far a joint's moving part can go: what the broad phase bounds it by.
struct Reach<'c> {
    /// Per moving link, the joints above it that move with the swept one.
    chains: &'c HashMap<usize, Vec<speed::ChainJoint>>,
    /// The joint's whole searched range, and its farthest travel from the reference.
    span: f64,
    travel: f64,
}

#[derive(Clone, Copy)]
struct Hit {
    test: PairTest,
    /// The probe that found it.
    kind: ProbeKind,
}

impl Hit {
    /// Found by a sheet pair's own depth probe (not its exact test outside the bands).
    fn by_sheet_depth(&self) -> bool {
        matches!(self.kind, ProbeKind::Sheet { .. })
    }
}

/// What one search along a direction found: the first contact, and what of
/// the way there rests on samples alone.
struct Search {
    hit: Option<(f64, Hit)>,
    gaps: proof::Gaps,
    /// Where the search gave up, out of samples, short of its end.
    gave_up: Option<f64>,
}

/// A contact located by bisection: colliding at `q`, all clear at `free`.
struct Bracket {
    q: f64,
    free: f64,
    hit: Hit,
}

/// Per probe of one search: its clearance certificate, how far the sweep is
/// shown clear of it by certificates and proofs, and how long a probe found
/// as good as touching is left to samples before its proof is tried again
/// (doubling while it stays so: two parts sliding on each other would
/// otherwise cost every split of every interval).
struct SearchState {
    dir: f64,
    certificates: Vec<Certificate>,
    proven: Vec<f64>,
    open_wait: Vec<(usize, usize)>,
    gaps: proof::Gaps,
}

impl SearchState {
    fn new(probes: usize, from: f64, dir: f64, target: f64) -> SearchState {
        let start = Certificate {
            q: from,
            travel: 0.0,
            target,
            wait: 1,
            due: 0,
        };
        SearchState {
            dir,
            certificates: vec![start; probes],
            proven: vec![from; probes],
            open_wait: vec![(1, 0); probes],
            gaps: proof::Gaps::default(),
        }
    }

    /// Whether `x` is at or past `y` in the search's direction.
    fn beyond(&self, x: f64, y: f64) -> bool {
        (x - y) * self.dir >= 0.0
    }

    /// The farther of `x` and `y` in the search's direction.
    fn farther(&self, x: f64, y: f64) -> f64 {
        if self.beyond(x, y) { x } else { y }
    }

    fn prove_to(&mut self, i: usize, q: f64) {
        if self.beyond(q, self.proven[i]) {
            self.proven[i] = q;
        }
    }
}

/// Where a probe was last measured, and how far the joint may travel from
/// there (either way) before the probe could fire.
#[derive(Clone, Copy)]
struct Certificate {
    q: f64,
    travel: f64,
    /// The travel to try to prove next time: doubled after a success,
    /// quartered after a failure.
    target: f64,
    /// A probe found too close to be worth skipping is measured again only after
    /// this many samples (doubling each time it stays close, up to
    /// [`MAX_REMEASURE_WAIT`]): measuring costs more than the test it would save.
    wait: usize,
    due: usize,
}

/// Longest wait, in samples, before re-measuring a probe that keeps being close.
const MAX_REMEASURE_WAIT: usize = 32;

/// A certificate shorter than this many sampling steps is not worth having.
const USEFUL_CLEARANCE_STEPS: f64 = 2.0;

/// The first travel tried for a probe, in sampling steps.
const INITIAL_TARGET_STEPS: f64 = 16.0;

impl Certificate {
    /// Joint travel past `at` over which the probe still cannot fire (may be negative).
    fn remaining(&self, at: f64) -> f64 {
        self.travel - (at - self.q).abs()
    }
}

/// Limits of one measure, in joint travel: shorter than `floor` is useless, and
/// nothing past `cap` is needed; `per_unit` converts world units to travel at
/// the fastest surface speed.
#[derive(Clone, Copy)]
pub(crate) struct Bounds {
    floor: f64,
    cap: f64,
    per_unit: f64,
    /// The sweep moves away from the reference from here.
    away: bool,
    /// The sign of the joint's motion when a measure need only hold that way
    /// (the search onward; none when followers turn with it, whose turns can
    /// have either sign).
    onward: Option<f64>,
}

impl JointContext<'_> {
    /// Joint `ji`'s sweep in direction `only` ([`UPPER`] or [`LOWER`]); the other
    /// direction's fields stay as [`JointSweep::blank`] and the search range's end.
    fn sweep(&mut self, ji: usize, j: &KinJoint, only: usize) -> JointSweep {
        let t0 = Instant::now();
        let (q0, t0_tests) = (self.world.pose_queries, self.world.pair_tests);
        let moving: Vec<usize> = self.kin.moving_links(ji);
        let mut out = JointSweep::blank(
            &j.name,
            j.kind.name(),
            self.reference[ji],
            j.limits.map(|(l, u)| [l, u]),
        );
        out.moving_links = moving
            .iter()
            .map(|&l| self.kin.link_names[l].clone())
            .collect();
        let reason = self.unsweepable(j);
        if let Some(r) = reason {
            out.reason = Some(r);
            return out;
        }
        let r = self.reference[ji];
        // The search range depends on the tolerance in joint units, which depends
        // on the speed bound, which needs the range for prismatic followers: the
        // leader's own bound gives the widest range, so it bounds the travel.
        let (_, widest) = self.search_ranges(j, r, self.tol_w as f64 / self.lever(j, &moving));
        let chains = self.chains(ji, &moving);
        let reach = Reach {
            chains: &chains,
            span: widest.1 - widest.0,
            travel: (widest.0 - r).abs().max((widest.1 - r).abs()),
        };
        let (pairs, any) = self.pairs(ji, &moving, Some(&reach), &[]);
        out.pairs = pairs.len();
        out.tested = pairs.iter().map(|p| p.links().into()).collect();
        if !any {
            out.reason = Some("the moving links have no geometry to collide with anything".into());
            return out;
        }
        let speed = self.surface_speed(&chains, &moving, widest.1 - widest.0);
        // Joint travel that moves the fastest surface point by one world unit.
        let per_unit = 1.0 / speed.max(1e-9);
        out.tolerance_q = self.tol_w as f64 * per_unit;
        let (limits, ends) = self.search_ranges(j, r, out.tolerance_q);
        out.searched = Some([ends.0, ends.1]);
        let motions = self.motions(&chains, widest.1 - widest.0);
        let mut free = [ends.0, ends.1];
        let mut contacts: [Option<Contact>; 2] = [None, None];
        let mut status = [Status::Ok, Status::Ok];
        let mut depths = [Penetration::default(), Penetration::default()];
        let mut classes = [ContactClass::None, ContactClass::None];
        let mut blocked: [Option<BlockedBy>; 2] = [None, None];
        let mut deep_contacts: [Option<Contact>; 2] = [None, None];
        let mut uncertified: [Option<proof::Uncertified>; 2] = [None, None];
        let graze = self
            .options
            .graze
            .unwrap_or_else(|| DEFAULT_GRAZE * self.moving_diagonal(&moving) / self.world.scale);
        out.graze = Some(graze);
        let d = only;
        let (limit, end) = match d {
            UPPER => (limits.1, ends.1),
            _ => (limits.0, ends.0),
        };
        'direction: {
            if (end - r).abs() <= f64::EPSILON * r.abs().max(1.0) {
                free[d] = r;
                break 'direction;
            }
            let search = self.first_contact(ji, &pairs, &motions, r, end, per_unit);
            uncertified[d] = search.gaps.first.map(|g| proof::Uncertified {
                reason: g.kind,
                links: g.links.map(|(a, b)| self.moving_first(ji, a, b)),
                stretch: Some([g.from, g.to]),
                intervals: search.gaps.intervals,
            });
            if let Some(stopped) = search.gave_up {
                free[d] = stopped;
                status[d] = Status::NotSwept;
                break 'direction;
            }
            match search.hit {
                None => {
                    status[d] = if (end - limit).abs() > CLASSIFY_SLACK * out.tolerance_q {
                        Status::FreePastLimit
                    } else {
                        Status::Ok
                    };
                }
                Some((q, hit)) => {
                    free[d] = q;
                    let travel = (q - r).abs();
                    let allowed = (limit - r).abs();
                    let slack = CLASSIFY_SLACK * out.tolerance_q;
                    status[d] = if travel <= slack && allowed > slack {
                        Status::BlockedAtReference
                    } else if travel < allowed - slack {
                        Status::LimitPastContact
                    } else if travel > allowed + slack {
                        Status::FreePastLimit
                    } else {
                        Status::Ok
                    };
                    contacts[d] = Some(self.describe(ji, q, &hit));
                    let before_limit = matches!(
                        status[d],
                        Status::LimitPastContact | Status::BlockedAtReference
                    );
                    if before_limit {
                        let (a, b) = hit.test.links();
                        let stopper = if moving.contains(&a) { b } else { a };
                        blocked[d] = self.blocked_by(
                            ji,
                            stopper,
                            (&pairs, &moving, &reach),
                            &motions,
                            (r, free[d], limit),
                            per_unit,
                        );
                    }
                    // Without `--depth` a contact past the limit needs no class, and
                    // one before it only as much of its profile as classes it.
                    let extent = match (self.options.depth, before_limit) {
                        (true, _) => Extent::Search,
                        (false, true) => Extent::UntilClassed,
                        (false, false) => break 'direction,
                    };
                    depths[d] = self.penetration(
                        ji,
                        &pairs,
                        (r, limit, end),
                        (q, &hit),
                        (graze, per_unit),
                        extent,
                    );
                    classes[d] = match before_limit {
                        false => ContactClass::None,
                        true if self.passes_through(&depths[d], extent, hit.test, graze) => {
                            ContactClass::PassesThrough
                        }
                        true => ContactClass::Graze,
                    };
                    if classes[d] == ContactClass::Graze {
                        deep_contacts[d] = self.deep_past_graze(
                            ji,
                            (&pairs, hit.test),
                            &motions,
                            (r, free[d], limit, end),
                            (graze, per_unit),
                        );
                        if deep_contacts[d].is_some() {
                            classes[d] = ContactClass::PassesThrough;
                        }
                    }
                }
            }
        }
        if self.options.depth {
            out.penetration = Some(depths.into());
        }
        out.contact_class = Some(classes.into());
        out.certified = [uncertified[LOWER].is_none(), uncertified[UPPER].is_none()].into();
        out.uncertified = uncertified.into();
        out.blocked_by = blocked.into();
        out.deep_contact = deep_contacts.into();
        out.free = Some(free);
        out.first_contact = contacts.into();
        out.status = status.into();
        out.samples = self.world.pose_queries - q0;
        out.pair_tests = self.world.pair_tests - t0_tests;
        out.time_ms = t0.elapsed().as_secs_f64() * 1e3;
        out
    }

    /// When `stopper` (static in joint `ji`'s sweep) is moved by another joint that is not
    /// an ancestor of `ji`, searches that joint's range for the value nearest its reference
    /// from which `ji` runs from `r` to `limit` without contact: a drawer behind a door opens
    /// once the door is open far enough.
    fn blocked_by(
        &mut self,
        ji: usize,
        stopper: usize,
        (pairs, moving, reach): (&[PairTest], &[usize], &Reach),
        motions: &HashMap<usize, Motion>,
        (r, free, limit): (f64, f64, f64),
        per_unit: f64,
    ) -> Option<BlockedBy> {
        let k = self.mover(ji, stopper)?;
        let kin = self.kin;
        let kj = kin.joints[k].as_ref()?;
        let rk = self.reference[k];
        let (lo, hi) = match (&kj.kind, kj.limits) {
            (JointType::Continuous, _) => (rk - std::f64::consts::PI, rk + std::f64::consts::PI),
            (_, Some(l)) => l,
            _ => (rk, rk),
        };
        let verdict = |clear_from| {
            Some(BlockedBy {
                joint: kj.name.clone(),
                clear_from,
            })
        };
        let carried = kin.moving_links(k);
        // Moving `k` brings what it carries into reach: the broad phase's pairs were
        // chosen with everything else at its reference.
        let pairs = &self.blocker_pairs(ji, (k, lo, hi), &carried, (pairs, moving, reach));
        // Something `k` does not move stops it as well: no value of `k` clears it (one
        // sweep, where searching `k`'s range would cost dozens).
        let (theirs, others): (Vec<PairTest>, Vec<PairTest>) = pairs.iter().partition(|p| {
            let (x, y) = p.links();
            carried.contains(&x) || carried.contains(&y)
        });
        // From the first contact on: the sweep found every pair clear before it. The
        // search past a graze asks the same of the same pairs when only the stopper's
        // pair involves `k`.
        if self
            .first_hit(ji, &others, motions, (free, limit), per_unit)
            .is_some()
        {
            return verdict(None);
        }
        // The others are clear whatever `k`'s value (`k` moves neither of their links:
        // it is no ancestor of `ji`), so each trial value tests only the pairs it moves.
        let clear = |this: &mut Self, v: f64| {
            this.reference[k] = v;
            let hit = this
                .first_contact(ji, &theirs, motions, r, limit, per_unit)
                .hit;
            this.reference[k] = rk;
            hit.is_none()
        };
        // Nearest first on both sides of the reference, then bisect the first bracket.
        let mut found: Option<(f64, f64)> = None;
        for i in 1..=BLOCKER_SAMPLES {
            let f = i as f64 / BLOCKER_SAMPLES as f64;
            for end in [hi, lo] {
                let v = rk + (end - rk) * f;
                if (end - rk).abs() <= f64::EPSILON {
                    continue;
                }
                let prev = rk + (end - rk) * (f - 1.0 / BLOCKER_SAMPLES as f64);
                let nearer = found.is_none_or(|(_, c)| (v - rk).abs() < (c - rk).abs());
                if nearer && clear(self, v) {
                    found = Some((prev, v));
                }
            }
            if found.is_some() {
                break;
            }
        }
        let clear_from = found.map(|(mut blocked, mut open)| {
            // To 1e-5 of the range (an eighth of it halved 14 times).
            while (open - blocked).abs() > BLOCKER_RESOLUTION * (hi - lo) {
                let mid = 0.5 * (blocked + open);
                if clear(self, mid) {
                    open = mid;
                } else {
                    blocked = mid;
                }
            }
            open
        });
        self.world.pose_links(self.reference);
        verdict(clear_from)
    }

    /// The movable joint nearest `link` on its path to the root that does not also move
    /// joint `ji` (its ancestors move both together).
    fn mover(&self, ji: usize, link: usize) -> Option<usize> {
        let mut ancestors = HashSet::new();
        let mut up = self.kin.joints[ji].as_ref().map(|j| j.parent);
        while let Some(l) = up {
            let Some(j) = self.kin.parent_joint[l] else {
                break;
            };
            ancestors.insert(j);
            up = self.kin.joints[j].as_ref().map(|j| j.parent);
        }
        let mut at = link;
        while let Some(j) = self.kin.parent_joint[at] {
            let kj = self.kin.joints[j].as_ref()?;
            if ancestors.contains(&j) {
                return None;
            }
            if kj.kind.is_single_dof() && kj.mimic.is_none() && j != ji {
                return Some(j);
            }
            at = kj.parent;
        }
        None
    }

    /// Bounding-box diagonal of the moving links at the reference (world units).
    fn moving_diagonal(&self, moving: &[usize]) -> f64 {
        let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        self.for_each_moving_vertex(moving, |_, p| {
            lo = lo.min(p);
            hi = hi.max(p);
        });
        let d = (hi - lo).length();
        if d.is_finite() { d } else { 0.0 }
    }

    /// The excess depth (world units) at joint value `q` of every sheet pair
    /// of the sweep and of `extra` (sides taken just before the first contact,
    /// counted only past `extra_from`), with the deepest pair. `trails`: one
    /// per sheet pair and one for `extra`, from the sample before, when every
    /// point is to be followed rather than looked for `reach` past the faces.
    fn depth_at(
        &mut self,
        ji: usize,
        q: f64,
        (sheets, extra): (&[usize], Option<&(depth::SheetPair, f64, f64)>),
        [reach, floor]: [f64; 2],
        mut trails: Option<&mut [[depth::Trail; 2]]>,
    ) -> (f64, Option<(usize, usize, glam::DVec3)>) {
        let mut qs = self.reference.to_vec();
        qs[ji] = q;
        self.world.pose_links(&qs);
        let tol = self.tol_w as f64;
        let mut best = (floor, None);
        for (n, &k) in sheets.iter().enumerate() {
            // Bands farther apart than any point can be past a face. Followed
            // points have no such bound, and are followed at every sample.
            let trail = trails.as_deref_mut().map(|t| &mut t[n]);
            if trail.is_none() && self.world.sheet_clearance(k, reach) > tol {
                continue;
            }
            if let Some(d) = self.world.sheet_depth(k, [tol, reach], best.0, trail)
                && d.excess > best.0
            {
                let sp = &self.world.sheet_pairs[k];
                best = (d.excess, Some((sp.a, sp.b, d.at)));
            }
        }
        let trail = trails.and_then(|t| t.last_mut());
        if let Some((sp, from, dir)) = extra
            && (q - from) * dir > 0.0
            && let Some(d) = self
                .world
                .loose_sheet_depth(sp, [tol, reach], best.0, trail)
            && d.excess > best.0
        {
            best = (d.excess, Some((sp.a, sp.b, d.at)));
        }
        best
    }

    /// After a first contact `grazed` that only grazes up to the limit, the
    /// first contact of the other pairs (searched on from `free`, the last
    /// value clear of them all) that gets deeper than the graze depth before
    /// the limit; grazes on the way are passed over in turn, up to
    /// [`GRAZES_PASSED`] of them.
    fn deep_past_graze(
        &mut self,
        ji: usize,
        (pairs, grazed): (&[PairTest], PairTest),
        motions: &HashMap<usize, Motion>,
        (r, free, limit, end): (f64, f64, f64, f64),
        (graze, per_unit): (f64, f64),
    ) -> Option<Contact> {
        let mut passed = vec![grazed];
        let mut from = free;
        for _ in 0..GRAZES_PASSED {
            let others: Vec<PairTest> = pairs
                .iter()
                .copied()
                .filter(|p| !passed.contains(p))
                .collect();
            let (q, hit) = self.first_hit(ji, &others, motions, (from, limit), per_unit)?;
            let slack = CLASSIFY_SLACK * self.tol_w as f64 * per_unit;
            if (limit - q).abs() <= slack {
                return None;
            }
            let extent = Extent::UntilClassed;
            let depth = self.penetration(
                ji,
                &others,
                (r, limit, end),
                (q, &hit),
                (graze, per_unit),
                extent,
            );
            if self.passes_through(&depth, extent, hit.test, graze) {
                return Some(self.describe(ji, q, &hit));
            }
            passed.push(hit.test);
            from = q;
        }
        None
    }

    /// Whether a contact of pair test `test`, measured as `depth` (to `extent`),
    /// passes through rather than grazes: deeper than the graze depth before the
    /// limit (classing stops at the limit, so any depth it found is), or any
    /// contact with `--graze 0`, or one of a pair one of whose links lies inside
    /// the other at rest.
    fn passes_through(
        &mut self,
        depth: &Penetration,
        extent: Extent,
        test: PairTest,
        graze: f64,
    ) -> bool {
        let deep = match extent {
            Extent::Search => depth.max_depth > graze,
            Extent::UntilClassed => depth.q_beyond_graze.is_some(),
        };
        // `--graze 0`: every contact counts, flush ones too.
        graze <= 0.0 || deep || self.contained_at_rest(test)
    }

    /// Whether one link of `test`'s pair lies wholly inside the other's closed
    /// mesh at the reference (C005). Its points sit inside the other, and the
    /// depth measure counts them only coming in, never going out: a block
    /// sliding out through the wall of the crate it lies in reads 0 deep.
    fn contained_at_rest(&mut self, test: PairTest) -> bool {
        let (a, b) = test.links();
        if let Some(&i) = self.rest_index.get(&key(a, b)) {
            return self.rest[i].contained;
        }
        if !matches!(test, PairTest::Plain(..)) {
            return false;
        }
        self.world.pose_links(self.reference);
        self.world.contains(a, b)
    }

    /// Depth along one direction from its first contact `(qc, hit)` to the
    /// end of the search: sampled at [`PROFILE_SAMPLES`] values and the limit,
    /// and the value where it first exceeds `graze` refined by bisection (to an
    /// eighth of the tolerance travel; `per_unit`: joint travel per world unit
    /// of the fastest surface point's motion). The
    /// pair that made the first contact is measured with sides taken just
    /// before it, unless it touched at rest (then from rest, as the open-shell
    /// rest pairs are). Points are looked for past the faces they crossed up to
    /// twice the graze depth, or as far as the last sample's depth plus the
    /// travel since, whichever is more.
    fn penetration(
        &mut self,
        ji: usize,
        pairs: &[PairTest],
        (r, limit, end): (f64, f64, f64),
        (qc, hit): (f64, &Hit),
        (graze, per_unit): (f64, f64),
        extent: Extent,
    ) -> Penetration {
        let (test, by_sheet_depth) = (hit.test, hit.by_sheet_depth());
        let dir = (end - r).signum();
        let scale = self.world.scale;
        let graze_w = graze * scale;
        let tol = self.tol_w as f64;
        let reach = 2.0 * graze_w + tol;
        let sheets: Vec<usize> = pairs
            .iter()
            .filter_map(|p| match p {
                PairTest::Sheet(_, _, k) => Some(*k),
                _ => None,
            })
            .collect();
        let q_free = qc - dir * 2.0 * RESOLUTION;
        let mut qs = self.reference.to_vec();
        qs[ji] = q_free;
        self.world.pose_links(&qs);
        let (a, b) = test.links();
        let near = (2.0 * graze_w).max(2.0 * tol) as f32;
        // A pair touching at rest (a door on its frame) first collides once the faces
        // it rests on are a tolerance through: sides taken then would count those as
        // always crossed. Links overlapping at rest (a robot's hulls around a joint)
        // keep the sides from just before: from rest, every point turning into the
        // other hull would count, where the overlap only moves.
        let touching = match test {
            PairTest::Eroded(a, b) => self
                .rest_index
                .get(&key(a, b))
                .is_some_and(|&i| self.rest[i].kind == rest::RestKind::Touching),
            _ => false,
        };
        let sides = touching.then(|| self.reference.to_vec());
        // A contact the rest pair's own depth found is measured by it up to the
        // limit; its points can leave its view past a sheet's rim (a lid folded
        // back past its limit), so the sides from just before take over past the
        // limit only. Before it they would count a point that went in through one
        // face of a soup and out through another as still in (a dishwasher's lip
        // against its door's hinge edge: 1.9 cm where it dips 6 mm).
        let from = match (by_sheet_depth, touching) {
            (true, _) => limit,
            (false, true) => r,
            (false, false) => q_free,
        };
        let extra = if by_sheet_depth && extent == Extent::UntilClassed {
            None
        } else {
            self.world
                .sheet_pair_here(a, b, near, tol, 2.0 * tol, sides.as_deref())
                .map(|sp| (sp, from, dir))
        };
        let tol_q = tol * per_unit;
        let moving = self.kin.moving_links(ji);
        let mut out = Penetration::default();
        let past = |q: f64| (q - limit) * dir > 0.0;
        let mut samples: Vec<f64> = (0..=PROFILE_SAMPLES)
            .map(|i| qc + (end - qc) * i as f64 / PROFILE_SAMPLES as f64)
            .collect();
        if (limit - qc) * dir > 0.0 {
            samples.push(limit);
        }
        samples.sort_by(|x, y| ((x - qc) * dir).total_cmp(&((y - qc) * dir)));
        let mut prev: Option<(f64, f64)> = None;
        // A depth that fills half the first reach is measured again farther out, so
        // that a part passing through reads its true depth (up to the moving part's
        // size), not the reach.
        let deepest = self.moving_diagonal(&moving).max(reach);
        // Classing asks only whether some point gets deeper than the graze depth.
        let floor = match extent {
            Extent::Search => 0.0,
            Extent::UntilClassed => graze_w,
        };
        // Each point followed from sample to sample, looked for as far behind the faces
        // it went through as it can have got since ([`depth::Trail`]; the samples lie
        // well under half a turn apart).
        let mut trails: Vec<[depth::Trail; 2]> = std::iter::repeat_with(Default::default)
            .take(sheets.len() + 1)
            .collect();
        for q in samples {
            if extent == Extent::UntilClassed && (past(q) || out.q_beyond_graze.is_some()) {
                break;
            }
            let mut r = reach;
            let (mut d, mut pair) = self.depth_at(
                ji,
                q,
                (&sheets, extra.as_ref()),
                [r, floor],
                Some(&mut trails),
            );
            // The first sample looks `reach` past each face, and farther while a point
            // fills half of it (a part folded flat 4 cm through a wall is 4 cm past every
            // face); the samples after follow each point.
            while prev.is_none() && d >= 0.5 * r && r < deepest {
                r = (4.0 * r).min(deepest);
                trails.iter_mut().for_each(|t| *t = Default::default());
                (d, pair) = self.depth_at(
                    ji,
                    q,
                    (&sheets, extra.as_ref()),
                    [r, floor],
                    Some(&mut trails),
                );
            }
            if pair.is_none() {
                // Nothing deeper than the floor: as deep as it, for the reach onward.
                d = floor;
            }
            let depth = d / scale;
            out.profile.push([q, depth]);
            if q == limit {
                out.depth_at_limit = depth;
            }
            if past(q) {
                out.max_depth_past_limit = out.max_depth_past_limit.max(depth);
            } else if depth > out.max_depth {
                out.max_depth = depth;
                out.q_at_max = Some(q);
                out.point = pair.map(|(.., at)| (at / scale).to_array());
                out.links = pair.map(|(x, y, _)| self.moving_first(ji, x, y));
            }
            if extent == Extent::UntilClassed && d > graze_w {
                // Classed: where exactly it got that deep is for `--depth` to say.
                out.q_beyond_graze = Some(q);
            }
            if out.q_beyond_graze.is_none() && d > graze_w {
                // Refine between the last shallow sample and this one, to an eighth of
                // the tolerance travel (a limit calibrated from it keeps a margin of two).
                let (mut lo, mut hi) = (prev.map_or(qc, |p| p.0), q);
                for _ in 0..30 {
                    if (hi - lo).abs() <= tol_q / 8.0 {
                        break;
                    }
                    let mid = 0.5 * (lo + hi);
                    if self
                        .depth_at(ji, mid, (&sheets, extra.as_ref()), [reach, 0.0], None)
                        .0
                        > graze_w
                    {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                out.q_beyond_graze = Some(if graze_w <= 0.0 { qc } else { hi });
            }
            prev = Some((q, d));
        }
        if graze_w <= 0.0 {
            out.q_beyond_graze = Some(qc);
        }
        out
    }

    fn unsweepable(&self, j: &KinJoint) -> Option<String> {
        if j.mimic.is_some() {
            return Some("mimic follower: it moves with its leader's sweep".into());
        }
        if !j.kind.is_single_dof() {
            return Some(format!(
                "{} joints have no single range to sweep",
                j.kind.name()
            ));
        }
        if j.axis.is_none() {
            return Some("zero or non-finite axis".into());
        }
        if j.kind != JointType::Continuous && j.limits.is_none() {
            return Some("no usable limits (missing, inverted or non-finite)".into());
        }
        None
    }

    /// Every pair whose relative pose changes when joint `ji` moves, in a fixed order
    /// (moving links as listed, each with its partners by index, then pairs inside the
    /// moving set), and whether there is any. With `reach`, only those the broad phase
    /// lets through: a static partner of a moving link is one whose reference box meets
    /// the link's swept box, one it rests against, or one of `also` (links with the
    /// boxes they can be anywhere in) whose box meets it.
    fn pairs(
        &self,
        ji: usize,
        moving: &[usize],
        reach: Option<&Reach>,
        also: &[(usize, Aabb)],
    ) -> (Vec<PairTest>, bool) {
        let reach = reach.filter(|_| !self.options.every_pair);
        let n = self.kin.link_names.len();
        let mut is_moving = vec![false; n];
        moving.iter().for_each(|&m| is_moving[m] = true);
        let is_static = |o: usize| !is_moving[o] && self.world.has_shape(o);
        let shaped_moving = moving.iter().filter(|m| self.world.has_shape(**m)).count();
        let shaped_static = self.shaped - shaped_moving;
        let mut any = false;
        let mut candidates: Vec<(usize, usize)> = Vec::new();
        let mut partners = Vec::new();
        // One box test spares a tree query for the links that pass nowhere near the
        // static ones (most of a long chain, below the joint swept).
        // Worth its pass over every link only when many links move.
        let statics = (reach.is_some() && shaped_moving * 32 >= n)
            .then(|| self.boxes.union((0..n).filter(|&o| is_static(o))));
        let worth_asking = |swept: &Aabb| match statics {
            None => true,
            Some(None) => false,
            Some(Some(b)) => b.intersects(swept),
        };
        for &m in moving.iter().filter(|m| self.world.has_shape(**m)) {
            let skipped = self.skipped_partners[m].iter().filter(|&&o| is_static(o));
            any |= shaped_static > skipped.count();
            let Some(reach) = reach else {
                candidates.extend((0..n).filter(|&o| is_static(o)).map(|o| (m, o)));
                continue;
            };
            partners.clear();
            partners.extend(self.rest_partners[m].iter().copied());
            if let Some(swept) = self.swept_box(m, reach) {
                if worth_asking(&swept) {
                    partners.extend(self.boxes.meeting(&swept));
                }
                partners.extend(
                    also.iter()
                        .filter(|(_, b)| b.intersects(&swept))
                        .map(|(o, _)| *o),
                );
            }
            partners.retain(|&o| is_static(o));
            partners.sort_unstable();
            partners.dedup();
            candidates.extend(partners.iter().map(|&o| (m, o)));
        }
        // Inside the moving set, links driven by different joints (a mimic
        // gripper's fingers) move relative to each other; without followers the
        // moving set turns as one body.
        if !self.kin.followers(ji).is_empty() {
            let probe = {
                let mut q = self.reference.to_vec();
                q[ji] += 0.37;
                self.kin.link_poses(&q)
            };
            let rest = self.reference_poses;
            let inner: Vec<usize> = moving
                .iter()
                .copied()
                .filter(|m| self.world.has_shape(*m))
                .collect();
            for (i, &a) in inner.iter().enumerate() {
                for &b in &inner[i + 1..] {
                    if let (Some(ra), Some(rb), Some(pa), Some(pb)) =
                        (rest[a], rest[b], probe[a], probe[b])
                    {
                        let before = ra.inverse() * rb;
                        let after = pa.inverse() * pb;
                        if !affine_close(&before, &after) {
                            any |= !self.skipped.contains(&key(a, b));
                            candidates.push((a, b));
                        }
                    }
                }
            }
        }
        let pairs = candidates
            .into_iter()
            .filter(|&(a, b)| !self.skipped.contains(&key(a, b)))
            .map(|(a, b)| match self.rest_index.get(&key(a, b)) {
                None => PairTest::Plain(a, b),
                Some(&i) => {
                    let rc = &self.rest[i];
                    match (rc.erosion, &rc.rest_depths, rc.sheet) {
                        (Some(_), _, _) => PairTest::Eroded(rc.index.0, rc.index.1),
                        (None, Some(_), _) => PairTest::Depth(rc.index.0, rc.index.1, i),
                        (None, None, Some(k)) => PairTest::Sheet(rc.index.0, rc.index.1, k),
                        (None, None, None) => PairTest::AwayFromRest(rc.index.0, rc.index.1),
                    }
                }
            })
            .collect();
        (pairs, any)
    }

    /// A box holding everywhere moving link `m` can be during the sweep.
    fn swept_box(&self, m: usize, reach: &Reach) -> Option<Aabb> {
        let chain = reach.chains.get(&m)?;
        self.boxes
            .swept(m, chain, self.world.scale, reach.span, reach.travel)
    }

    /// The pairs [`JointContext::blocked_by`] tests while joint `k` (range `lo..hi`) holds
    /// other values than its reference, moving the links it `carried`: the sweep's `pairs`
    /// and those the carried links can come into.
    fn blocker_pairs(
        &self,
        ji: usize,
        (k, lo, hi): (usize, f64, f64),
        carried: &[usize],
        (pairs, moving, reach): (&[PairTest], &[usize], &Reach),
    ) -> Vec<PairTest> {
        // A part both joints move: its swept box under the two together is not bounded
        // here, so every pair is tested.
        if carried.iter().any(|l| moving.contains(l)) {
            return self.pairs(ji, moving, None, &[]).0;
        }
        if self.options.every_pair {
            return pairs.to_vec();
        }
        let chains = self.chains(k, carried);
        let rk = self.reference[k];
        let theirs = Reach {
            chains: &chains,
            span: hi - lo,
            travel: (lo - rk).abs().max((hi - rk).abs()),
        };
        let also: Vec<(usize, Aabb)> = carried
            .iter()
            .filter_map(|&c| Some((c, self.swept_box(c, &theirs)?)))
            .collect();
        self.pairs(ji, moving, Some(reach), &also).0
    }

    /// World units a moving point travels per unit of `j` through `j` alone: its
    /// farthest vertex's distance from a revolute axis, one asset unit for a slide.
    fn lever(&self, j: &KinJoint, moving: &[usize]) -> f64 {
        if !j.kind.is_rotational() {
            return self.world.scale;
        }
        let chain = [self.chain_joint(j, 1.0)];
        let mut arm: f64 = 1e-9;
        self.for_each_moving_vertex(moving, |_, p| {
            arm = arm.max(speed::point_speed(&chain, p, self.world.scale, 0.0));
        });
        arm
    }

    /// For every moving link, the joints above it that move with joint `ji`
    /// (itself and its mimic followers), root first, at the reference pose in
    /// world units.
    fn chains(&self, ji: usize, moving: &[usize]) -> HashMap<usize, Vec<speed::ChainJoint>> {
        let followers = self.kin.followers(ji);
        let gain = |s: usize| -> Option<f64> {
            let j = self.kin.joints[s].as_ref()?;
            if s == ji {
                Some(1.0)
            } else if followers.contains(&s) {
                j.mimic.map(|(_, m, _)| m.abs())
            } else {
                None
            }
        };
        // Root-first chains of the links walked so far: each is its parent's and
        // its own joint's, so a long chain's links are not walked to the root each.
        let mut known: HashMap<usize, Vec<speed::ChainJoint>> = HashMap::new();
        let mut chains = HashMap::new();
        let mut path = Vec::new();
        for &m in moving {
            path.clear();
            let mut link = m;
            let mut chain = Vec::new();
            // Bounded walk: a malformed tree must not loop.
            for _ in 0..=self.kin.joints.len() {
                if let Some(c) = known.get(&link) {
                    chain = c.clone();
                    break;
                }
                let Some(j) = self.kin.parent_joint[link]
                    .and_then(|s| Some((s, self.kin.joints[s].as_ref()?)))
                else {
                    known.insert(link, Vec::new());
                    break;
                };
                path.push(j);
                link = j.1.parent;
            }
            for &(s, j) in path.iter().rev() {
                if let Some(g) = gain(s) {
                    chain.push(self.chain_joint(j, g));
                }
                known.insert(j.child, chain.clone());
            }
            chains.insert(m, chain);
        }
        chains
    }

    /// Bound (world units per unit of the swept joint) on the speed of every
    /// moving surface point; `span` bounds the joint's travel.
    fn surface_speed(
        &self,
        chains: &HashMap<usize, Vec<speed::ChainJoint>>,
        moving: &[usize],
        span: f64,
    ) -> f64 {
        let mut fastest: f64 = 0.0;
        self.for_each_moving_vertex(moving, |m, p| {
            let chain = &chains[&m];
            fastest = fastest.max(speed::point_speed(chain, p, self.world.scale, span));
        });
        fastest
    }

    /// Each moving link's chain carried into the link's own frame, where its
    /// meshes (and their BVH boxes) live.
    fn motions(
        &self,
        chains: &HashMap<usize, Vec<speed::ChainJoint>>,
        span: f64,
    ) -> HashMap<usize, Motion> {
        chains
            .iter()
            .filter_map(|(&m, chain)| {
                let to_local = self.reference_pose(m)?.inverse();
                let chain = chain
                    .iter()
                    .map(|j| speed::ChainJoint {
                        origin: to_local.transform_point3(j.origin),
                        axis: to_local.transform_vector3(j.axis).normalize_or_zero(),
                        ..*j
                    })
                    .collect();
                Some((
                    m,
                    Motion {
                        chain,
                        unit: self.world.scale,
                        span,
                    },
                ))
            })
            .collect()
    }

    fn chain_joint(&self, j: &KinJoint, gain: f64) -> speed::ChainJoint {
        let frame = self.reference_poses[j.parent].unwrap_or(DAffine3::IDENTITY) * j.origin;
        speed::ChainJoint {
            origin: frame.translation * self.world.scale,
            axis: frame
                .transform_vector3(j.axis.unwrap_or(DVec3::X))
                .normalize_or_zero(),
            rotational: j.kind.is_rotational(),
            gain,
        }
    }

    /// Link `l`'s pose at the reference, in world units.
    fn reference_pose(&self, l: usize) -> Option<DAffine3> {
        let p = self.reference_poses[l]?;
        Some(DAffine3::from_mat3_translation(
            p.matrix3,
            p.translation * self.world.scale,
        ))
    }

    /// Every vertex of the moving links at the reference pose, in world units.
    fn for_each_moving_vertex(&self, moving: &[usize], mut f: impl FnMut(usize, DVec3)) {
        for &m in moving {
            let (Some(s), Some(p)) = (&self.world.shapes[m], self.reference_pose(m)) else {
                continue;
            };
            for v in &s.vertices {
                f(m, p.transform_point3(v.as_dvec3()));
            }
        }
    }

    /// Declared limits and how far to search in each direction: a quarter of the
    /// range past each limit (at least [`PAST_LIMIT_TOLERANCES`] tolerance
    /// travels), enough to tell `free-past-limit` from a limit set at the stop;
    /// continuous joints one full turn each way.
    fn search_ranges(&self, j: &KinJoint, r: f64, tolerance_q: f64) -> ((f64, f64), (f64, f64)) {
        let turn = std::f64::consts::TAU;
        match (&j.kind, j.limits) {
            (JointType::Continuous, _) => ((r - turn, r + turn), (r - turn, r + turn)),
            (kind, Some((lo, hi))) => {
                let extra = (0.25 * (hi - lo)).max(PAST_LIMIT_TOLERANCES * tolerance_q);
                let (mut a, mut b) = (lo - extra, hi + extra);
                if kind.is_rotational() {
                    a = a.max(r - turn);
                    b = b.min(r + turn);
                }
                ((lo, hi), (a.min(lo), b.max(hi)))
            }
            (_, None) => ((r, r), (r, r)),
        }
    }

    /// The first colliding value between `from` (collision-free) and `to`, to
    /// [`RESOLUTION`], with the pair that collides there.
    ///
    /// Conservative advancement per probe: a probe shown unable to meet within
    /// some joint travel is neither tested nor re-measured until the joint has
    /// moved that far; when every probe is certified the sweep jumps to the
    /// nearest horizon. Otherwise samples are one step apart, and no surface
    /// point moves more than the step length between them.
    fn first_contact(
        &mut self,
        ji: usize,
        pairs: &[PairTest],
        motions: &HashMap<usize, Motion>,
        from: f64,
        to: f64,
        per_unit: f64,
    ) -> Search {
        let dir = (to - from).signum();
        let probes: Vec<Probe> = pairs
            .iter()
            .flat_map(|p| p.probes(|l| motions.contains_key(&l)))
            .collect();
        let step = self.step_w * per_unit;
        let mut q = self.reference.to_vec();
        let mut last_free = from;
        let mut samples = 0;
        let mut st = SearchState::new(probes.len(), from, dir, INITIAL_TARGET_STEPS * step);
        if let Some(p) = pairs
            .iter()
            .find(|p| matches!(p, PairTest::AwayFromRest(..)))
        {
            let untested = proof::GapKind::UntestedRestPair;
            st.gaps.note(untested, Some(p.links()), from, to);
            st.gaps.end_interval();
        }
        let mut active: Vec<usize> = Vec::with_capacity(probes.len());
        let mut active_probes: Vec<Probe> = Vec::with_capacity(probes.len());
        q[ji] = from;
        self.world.pose_links(&q);
        loop {
            let left = (to - last_free).abs();
            let mut horizon = f64::INFINITY;
            for (i, &p) in probes.iter().enumerate() {
                let c = st.certificates[i];
                if c.remaining(last_free) < step && samples >= c.due {
                    // Measured at `last_free`, where the world is posed.
                    let bounds = Bounds {
                        floor: USEFUL_CLEARANCE_STEPS * step,
                        cap: left,
                        per_unit,
                        away: (last_free - self.reference[ji]) * dir > 0.0,
                        onward: self.kin.followers(ji).is_empty().then_some(dir),
                    };
                    let c = self.certify(p, &c, last_free, samples, motions, bounds);
                    if c.travel > 0.0 {
                        st.prove_to(i, c.q + dir * c.travel);
                    }
                    st.certificates[i] = c;
                }
                horizon = horizon.min(st.certificates[i].remaining(last_free));
            }
            let advance = horizon.max(step).min(left);
            // Clamped, so the last sample lands on `to` exactly.
            let next = if dir > 0.0 {
                (last_free + advance).min(to)
            } else {
                (last_free - advance).max(to)
            };
            active.clear();
            active.extend(
                (0..probes.len()).filter(|&i| st.certificates[i].remaining(last_free) <= advance),
            );
            active_probes.clear();
            active_probes.extend(active.iter().map(|&i| probes[i]));
            q[ji] = next;
            self.world.pose_links(&q);
            // Probes certified through `next` are clear on the whole bracket.
            let found = match self.colliding(&active_probes) {
                Some(hit) => Some(self.bisect(ji, &active_probes, last_free, next, hit)),
                // Clear at both ends: prove what no certificate covered in between.
                None => self
                    .prove_active(
                        ji,
                        (&probes, &active),
                        (last_free, next),
                        &mut st,
                        samples,
                        motions,
                        per_unit,
                    )
                    .map(|(lo, at, hit)| self.bisect(ji, &active_probes, lo, at, hit)),
            };
            if let Some(mut found) = found {
                // Nothing before the contact may rest on samples either: a brief
                // contact inside the bracket would come first. Proven up to a
                // tolerance travel before it: the surfaces meeting there close
                // to 0 apart, which no finite split separates, and a contact
                // that much earlier reads the same (`CLASSIFY_SLACK`).
                let tol_q = self.tol_w as f64 * per_unit;
                while let Some((lo, at, hit)) = self.prove_active(
                    ji,
                    (&probes, &active),
                    (last_free, found.free - dir * tol_q),
                    &mut st,
                    samples,
                    motions,
                    per_unit,
                ) {
                    found = self.bisect(ji, &active_probes, lo, at, hit);
                }
                return Search {
                    hit: Some((found.q, found.hit)),
                    gaps: st.gaps,
                    gave_up: None,
                };
            }
            samples += 1;
            if next == to {
                return Search {
                    hit: None,
                    gaps: st.gaps,
                    gave_up: None,
                };
            }
            if samples >= self.options.max_samples {
                // What the search did not reach matters more than what it
                // left to samples on the way.
                st.gaps.first = None;
                st.gaps.note(proof::GapKind::SampleLimit, None, next, to);
                st.gaps.end_interval();
                return Search {
                    hit: None,
                    gaps: st.gaps,
                    gave_up: Some(next),
                };
            }
            last_free = next;
        }
    }

    /// The first contact of `pairs` from `stretch.0` to `stretch.1`, remembered: a
    /// direction's blocker search and its search past a graze can ask the same.
    fn first_hit(
        &mut self,
        ji: usize,
        pairs: &[PairTest],
        motions: &HashMap<usize, Motion>,
        stretch: (f64, f64),
        per_unit: f64,
    ) -> Option<(f64, Hit)> {
        if let Some(last) = &self.last_search
            && last.pairs == pairs
            && last.stretch == stretch
            && last.reference == *self.reference
        {
            return last.hit;
        }
        let hit = self
            .first_contact(ji, pairs, motions, stretch.0, stretch.1, per_unit)
            .hit;
        self.last_search = Some(LastSearch {
            pairs: pairs.to_vec(),
            stretch,
            reference: self.reference.to_vec(),
            hit,
        });
        hit
    }

    /// Proves the `active` probes clear from where each is proven up to `b`
    /// (the end of the interval that starts at `from`), all of them found
    /// clear at `b`; without `--certify`, notes what only samples saw. The
    /// earliest contact a proof finds inside, as `(proven up to, colliding
    /// at, hit)`. A proof moves the world; it is left posed at `b` again.
    #[allow(clippy::too_many_arguments)]
    fn prove_active(
        &mut self,
        ji: usize,
        (probes, active): (&[Probe], &[usize]),
        (from, b): (f64, f64),
        st: &mut SearchState,
        samples: usize,
        motions: &HashMap<usize, Motion>,
        per_unit: f64,
    ) -> Option<(f64, f64, Hit)> {
        let mut q = self.reference.to_vec();
        let mut missed: Option<(f64, f64, Hit)> = None;
        // The caller need not have posed the world at `b` (the stretch before
        // a contact ends short of any sample).
        let mut moved = true;
        let mut proved = false;
        for &i in active {
            if st.beyond(st.proven[i], b) {
                continue;
            }
            let p = probes[i];
            if matches!(p.pair, PairTest::AwayFromRest(..)) {
                // Never tested: the whole direction is already noted as such.
                continue;
            }
            let unproven = if !self.options.certify {
                Some(proof::GapKind::Sampled)
            } else if samples < st.open_wait[i].1 {
                Some(p.too_close())
            } else {
                None
            };
            if let Some(kind) = unproven {
                let start = st.farther(from, st.proven[i]);
                st.gaps.note(kind, Some(p.pair.links()), start, b);
                st.proven[i] = b;
                continue;
            }
            if moved {
                q[ji] = b;
                self.world.pose_links(&q);
            }
            let proof = self.prove(ji, p, (st.proven[i], b), &mut q, motions, per_unit);
            moved = true;
            proved = true;
            let wait = st.open_wait[i].0;
            match proof {
                proof::Proof::Clear(through) => {
                    if st.beyond(through, b) && through != b {
                        let c = &mut st.certificates[i];
                        (c.q, c.travel) = (b, (through - b).abs());
                    }
                    st.prove_to(i, through);
                    st.open_wait[i] = (1, samples);
                }
                proof::Proof::Open(at) => {
                    st.open_wait[i] = ((2 * wait).min(MAX_REMEASURE_WAIT), samples + wait);
                    st.gaps.note(p.too_close(), Some(p.pair.links()), at, b);
                    st.proven[i] = b;
                }
                proof::Proof::Hit(lo, at, hit) => {
                    if missed.as_ref().is_none_or(|m| st.beyond(m.1, at)) {
                        missed = Some((lo, at, hit));
                    }
                }
            }
        }
        if proved {
            q[ji] = b;
            self.world.pose_links(&q);
        }
        st.gaps.end_interval();
        missed
    }

    fn bisect(
        &mut self,
        ji: usize,
        probes: &[Probe],
        mut free: f64,
        mut hit_q: f64,
        mut hit: Hit,
    ) -> Bracket {
        let mut q = self.reference.to_vec();
        // The probe that fired last is asked first: it mostly fires again, and a
        // colliding value then costs one probe instead of all before it.
        let mut order = probes.to_vec();
        while (hit_q - free).abs() > RESOLUTION {
            let mid = 0.5 * (free + hit_q);
            if mid == free || mid == hit_q {
                break;
            }
            q[ji] = mid;
            self.world.pose_links(&q);
            match self.colliding(&order) {
                Some(h) => {
                    hit_q = mid;
                    if let Some(i) = order
                        .iter()
                        .position(|p| p.pair == h.test && p.kind == h.kind)
                    {
                        order[..=i].rotate_right(1);
                    }
                    hit = h;
                }
                None => free = mid,
            }
        }
        Bracket {
            q: hit_q,
            free,
            hit,
        }
    }

    /// Measures, at the current pose (sample `sample`, joint value `q`), how far
    /// the joint can travel before the probe could fire, trying the travel the
    /// last measure suggested.
    fn certify(
        &mut self,
        p: Probe,
        c: &Certificate,
        q: f64,
        sample: usize,
        motions: &HashMap<usize, Motion>,
        bounds: Bounds,
    ) -> Certificate {
        let target = c.target.min(bounds.cap).max(bounds.floor);
        let travel = match p.kind {
            ProbeKind::Surfaces { a, b, .. } => {
                self.surfaces_clear((a, b), target, motions, (bounds.per_unit, bounds.onward))
            }
            ProbeKind::Depth { a, b, rest, mover } => {
                self.depth_travel((a, b, rest, mover), target, motions, bounds)
            }
            // No point can cross a band deeper than the reach before the bands
            // come that close.
            ProbeKind::Sheet { sheet } => self.sheet_travel(sheet, target, motions, bounds),
        };
        if travel > 0.0 {
            return Certificate {
                q,
                travel,
                target: 2.0 * target,
                wait: 1,
                due: sample,
            };
        }
        // Too close to prove the floor: wait longer each time before trying again.
        let wait = if target <= bounds.floor {
            (c.wait * 2).min(MAX_REMEASURE_WAIT)
        } else {
            1
        };
        Certificate {
            q,
            travel: 0.0,
            target: 0.25 * target,
            wait,
            due: sample + wait,
        }
    }

    /// `target`, when no vertex of vertex-depth rest pair `rest` (links `a`, `b`)
    /// can get deeper than its limit over that much travel onward, else 0: only
    /// when one link of the two moves, through the swept joint alone, the search
    /// going one way, and once the pair has been measured ([`World::depth_holds`]).
    fn depth_travel(
        &mut self,
        (a, b, rest, mover): (usize, usize, usize, Option<usize>),
        target: f64,
        motions: &HashMap<usize, Motion>,
        bounds: Bounds,
    ) -> f64 {
        let (Some(m), Some(dir)) = (mover, bounds.onward) else {
            return 0.0;
        };
        let Some(rest_m) = self.reference_pose(m) else {
            return 0.0;
        };
        let (Some(motion), Some(memo)) = (motions.get(&m), self.memos.get_mut(&rest)) else {
            return 0.0;
        };
        let held = self.world.depth_holds(
            (a, b),
            rest::DEPTH_SAMPLES,
            memo,
            (m, motion, dir),
            &rest_m,
            self.tol_w as f64,
            target,
        );
        if held { target } else { 0.0 }
    }

    /// Joint travel (at least `target`, or 0) over which copies `a` and `b`,
    /// posed as the world is, certainly stay apart (either way, or `onward` only).
    fn surfaces_clear(
        &mut self,
        (a, b): ((usize, Variant), (usize, Variant)),
        target: f64,
        motions: &HashMap<usize, Motion>,
        (per_unit, onward): (f64, Option<f64>),
    ) -> f64 {
        let motion = [motions.get(&a.0), motions.get(&b.0)];
        // Plain pairs far apart: their boxes' gap at the fastest speed is
        // already a certificate, and costs no traversal.
        let boxes = if a.1 == Variant::Plain && b.1 == Variant::Plain {
            let movers = motion.iter().filter(|m| m.is_some()).count() as f64;
            self.world.aabb_gap(a.0, b.0) * per_unit / movers.max(1.0)
        } else {
            0.0
        };
        if boxes >= target || self.world.apart(a, b, target, motion, onward) {
            boxes.max(target)
        } else {
            0.0
        }
    }

    /// Joint travel (at least `bounds.floor`, or 0) over which sheet pair
    /// `sheet`, posed as the world is, cannot fire, trying to prove `target`:
    /// its bands' gap, or, in contact, its points' motion along the faces.
    fn sheet_travel(
        &self,
        sheet: usize,
        target: f64,
        motions: &HashMap<usize, Motion>,
        bounds: Bounds,
    ) -> f64 {
        let sp = &self.world.sheet_pairs[sheet];
        let movers = [sp.a, sp.b]
            .iter()
            .filter(|l| motions.contains_key(l))
            .count() as f64;
        let gap = self.world.sheet_clearance(sheet, self.sheet_reach());
        let travel = gap * bounds.per_unit / movers.max(1.0);
        let travel = if travel >= bounds.floor {
            travel
        } else {
            self.sheet_onward(sheet, target, motions, bounds)
        };
        if travel >= bounds.floor {
            travel.min(bounds.cap.max(bounds.floor))
        } else {
            0.0
        }
    }

    /// Joint travel over which sheet pair `sheet`, in contact, cannot fire as
    /// its points go on moving the way they move now (sliding along the faces
    /// they rest on costs no depth), trying to prove `target`. Only while the
    /// sweep moves away from the reference, with one link of the pair moved
    /// by the swept joint alone: the motion is then one turn or one slide.
    fn sheet_onward(
        &self,
        sheet: usize,
        target: f64,
        motions: &HashMap<usize, Motion>,
        bounds: Bounds,
    ) -> f64 {
        if !bounds.away {
            return 0.0;
        }
        let sp = &self.world.sheet_pairs[sheet];
        let Some(per_path_unit) = one_turn_or_slide(motions, sp.a, sp.b) else {
            return 0.0;
        };
        let reach = self.sheet_reach();
        let tol = self.tol_w as f64;
        // The whole stretch in closed form first; failing that, as far as the
        // points' speeds along the faces' normals allow.
        if self
            .world
            .sheet_clear_along(sheet, [tol, reach], target / per_path_unit)
        {
            return target;
        }
        // A little past the target, which the rounding slack would otherwise eat,
        // and the tolerance the faces are looked for past it: without it a
        // failed target, quartered to the floor, could never be proved again.
        let radius = 1.01 * target / bounds.per_unit + 2.0 * tol;
        let need = bounds.floor / per_path_unit;
        self.world
            .sheet_certified(sheet, tol, reach, [radius, need])
            * per_path_unit
    }

    /// How far past its allowance a watched point is looked for: a point can
    /// move at most a step between samples, so a crossing is seen before it
    /// gets deeper than the tolerance plus a step. Never less than at the
    /// default step: the reach is part of what the measure counts (a face
    /// farther than it is not looked at), and a finer step is to sample the
    /// same measure more closely, not to measure less.
    fn sheet_reach(&self) -> f64 {
        let tol = self.tol_w as f64;
        tol + 2.0 * self.step_w.max(DEFAULT_STEP * tol)
    }

    fn colliding(&mut self, probes: &[Probe]) -> Option<Hit> {
        let tol = self.tol_w;
        let reach = self.sheet_reach();
        for p in probes {
            let hit = match p.kind {
                ProbeKind::Surfaces { a, b, containment } => {
                    self.world.boxes_overlap(a.0, a.1, b.0, b.1)
                        && (self.world.intersects(a.0, a.1, b.0, b.1)
                            || (containment && self.world.contains(a.0, b.0)))
                }
                ProbeKind::Depth { a, b, rest, mover } => self.depth_grew(a, b, rest, mover),
                ProbeKind::Sheet { sheet } => self
                    .world
                    .sheet_depth(sheet, [tol as f64, reach], tol as f64, None)
                    .is_some(),
            };
            if hit {
                return Some(Hit {
                    test: p.pair,
                    kind: p.kind,
                });
            }
        }
        None
    }

    /// Whether a sampled vertex of rest pair `rest` (`a`, `b`) lies deeper than
    /// at rest by more than the tolerance, at a place its own link did not fill
    /// at rest, as seen from the other link: the overlap grows only into new
    /// space. A vertex of a pin turning in its bore, or of a motor housing sunk
    /// into its parent and turning about its own axis, goes deeper as it turns
    /// (the parent is not round about that axis), yet stays on the pin's rest
    /// surface: the overlap is what it was. A door's corner swinging into a
    /// wall leaves the door's rest volume, and a wall's corner that the door
    /// swings over, carried the other way round the hinge as the door sees it,
    /// leaves the wall's: both count. Only when one link of the two moves
    /// (`mover`); otherwise every deeper vertex counts.
    fn depth_grew(&mut self, a: usize, b: usize, rest: usize, mover: Option<usize>) -> bool {
        let Some(then) = &self.rest[rest].rest_depths else {
            return false;
        };
        let tol = self.tol_w;
        let memo = self
            .memos
            .entry(rest)
            .or_insert_with(|| world::DepthMemo::new(then.iter().map(|t| t + tol).collect()));
        let mut deeper = Vec::new();
        self.world
            .each_vertex_depth(a, b, rest::DEPTH_SAMPLES, Some(memo), |i, now, v| {
                if then.get(i).is_some_and(|t| now > t + tol) {
                    deeper.push((v.world, v.inner));
                }
            });
        let Some((m, rest_m, now_m)) =
            mover.and_then(|m| Some((m, self.reference_pose(m)?, self.world.pose64(m)?)))
        else {
            return !deeper.is_empty();
        };
        // Seen from the mover, the other link moved: this carries its points back.
        let back = rest_m * now_m.inverse();
        deeper.iter().any(|&(p, inner)| {
            // The other link is where this sweep holds it (another joint's search
            // for `blocked_by` may have moved it from the reference).
            let (at, frame) = match inner == m {
                true => (p, rest_m),
                false => match self.world.pose64(inner) {
                    Some(f) => (back.transform_point3(p.as_dvec3()).as_vec3(), f),
                    None => return true,
                },
            };
            self.world.outside(inner, &frame, at) > tol
        })
    }

    fn describe(&mut self, ji: usize, q_hit: f64, hit: &Hit) -> Contact {
        let mut q = self.reference.to_vec();
        q[ji] = q_hit;
        self.world.pose_links(&q);
        let (a, b) = hit.test.links();
        let point = match hit.test {
            PairTest::Plain(..) => self
                .world
                .contact_point(a, Variant::Plain, b, Variant::Plain),
            PairTest::Sheet(_, _, k) => {
                let reach = self.sheet_reach();
                let tol = self.tol_w as f64;
                match self.world.sheet_depth(k, [tol, reach], tol, None) {
                    Some(d) => {
                        let s = self.world.scale;
                        Some([d.at.x / s, d.at.y / s, d.at.z / s])
                    }
                    _ => self
                        .world
                        .contact_point(a, Variant::Plain, b, Variant::OtherPartFor(a))
                        .or_else(|| {
                            self.world.contact_point(
                                a,
                                Variant::OtherPartFor(b),
                                b,
                                Variant::RestPartFor(a),
                            )
                        }),
                }
            }
            PairTest::Depth(..) | PairTest::AwayFromRest(..) => self
                .world
                .contact_point(a, Variant::Plain, b, Variant::OtherPartFor(a))
                .or_else(|| {
                    self.world
                        .contact_point(a, Variant::Plain, b, Variant::Plain)
                }),
            PairTest::Eroded(..) => self
                .world
                .contact_point(a, Variant::Plain, b, Variant::OtherPartFor(a))
                .or_else(|| {
                    self.world
                        .contact_point(a, Variant::ErodedFor(b), b, Variant::RestPartFor(a))
                }),
        }
        .unwrap_or_else(|| self.world.overlap_midpoint(a, b));
        Contact {
            q: q_hit,
            links: self.moving_first(ji, a, b),
            point,
        }
    }

    /// The names of `a` and `b`, the one joint `ji` moves first.
    fn moving_first(&self, ji: usize, a: usize, b: usize) -> [String; 2] {
        let moving = self.kin.moving_links(ji);
        let (m, o) = if moving.contains(&a) { (a, b) } else { (b, a) };
        [
            self.kin.link_names[m].clone(),
            self.kin.link_names[o].clone(),
        ]
    }
}

fn affine_close(a: &DAffine3, b: &DAffine3) -> bool {
    (a.translation - b.translation).length() < 1e-9
        && (a.matrix3 - b.matrix3)
            .to_cols_array()
            .iter()
            .all(|v| v.abs() < 1e-9)
}
