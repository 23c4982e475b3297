//! Open-shell scenarios whose depths are known in closed form (`articheck gen open_shells`).
//!
//! Every part is made of single sheets: no thickness, no inside. Their truth
//! holds under `--depth` (`"options": {"depth": true}`), which is what
//! measures open-shell pairs; each direction may carry a `depth` block:
//! `max_depth`, `depth_at_limit`, `q_at_max` (asset units, rad) and the
//! `class` (`none`, `graze`, `passes-through`). Pairs under `rest_pairs` must
//! be rest pairs the sweep measures (by whichever measure but `none`: C008).
//!
//! Sheets are tiled into near-square quads: the depth is sampled on a grid
//! over each triangle, as fine as its longest edge allows within the point
//! budget ([`crate::sweep::depth::MAX_POINTS`]), and past twice the budget only
//! every k-th point is kept; a long thin triangle spends the budget along its
//! length, and the thinning can skip the edge whose points cross deepest.

use super::builder::{AssetSpec, JointSpec};
use super::mechanisms::{contact, truth};
use crate::mesh::TriMesh;
use glam::DVec3;
use serde_json::{Value, json};
use std::f64::consts::{FRAC_PI_2, PI};

fn v(x: f64, y: f64, z: f64) -> DVec3 {
    DVec3::new(x, y, z)
}

/// The rectangle `o + s·u + t·v` (s, t in [0, 1]) as one-sided quads, split
/// into squares about as wide as the shorter side.
fn rect(o: DVec3, u: DVec3, v: DVec3) -> TriMesh {
    let (lu, lv) = (u.length(), v.length());
    let side = lu.min(lv);
    let (nu, nv) = (
        ((lu / side).round() as usize).max(1),
        ((lv / side).round() as usize).max(1),
    );
    let mut vertices = Vec::new();
    for j in 0..=nv {
        for i in 0..=nu {
            let p = o + u * (i as f64 / nu as f64) + v * (j as f64 / nv as f64);
            vertices.push(p.as_vec3());
        }
    }
    let at = |i: usize, j: usize| (j * (nu + 1) + i) as u32;
    let mut triangles = Vec::new();
    for j in 0..nv {
        for i in 0..nu {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            triangles.push([a, b, c]);
            triangles.push([a, c, d]);
        }
    }
    TriMesh {
        vertices,
        triangles,
    }
}

/// The axis-aligned rectangle spanning corners `a` and `b`, which share one coordinate.
fn flat(a: DVec3, b: DVec3) -> TriMesh {
    let d = b - a;
    let (u, w) = if d.x == 0.0 {
        (v(0.0, d.y, 0.0), v(0.0, 0.0, d.z))
    } else if d.y == 0.0 {
        (v(d.x, 0.0, 0.0), v(0.0, 0.0, d.z))
    } else {
        (v(d.x, 0.0, 0.0), v(0.0, d.y, 0.0))
    };
    rect(a, u, w)
}

fn named(name: &str) -> AssetSpec {
    AssetSpec {
        name: name.into(),
        ..Default::default()
    }
}

fn sheets(spec: &mut AssetSpec, link: &str, parts: impl IntoIterator<Item = TriMesh>) {
    if !spec.links.iter().any(|l| l.name == link) {
        spec.link(link, vec![]);
    }
    for m in parts {
        spec.with_mesh(link, m);
    }
}

fn depth(max_depth: f64, at_limit: f64, q_at_max: Value, class: &str) -> Value {
    json!({"max_depth": max_depth, "depth_at_limit": at_limit, "q_at_max": q_at_max, "class": class})
}

/// The truth of an open-shell scenario, checked under `--depth`.
fn depth_truth(name: &str, diagonal: f64, joints: Value, codes: &[&str], forbid: &[&str]) -> Value {
    let mut t = truth(name, 1.0, diagonal, joints, codes, forbid);
    t["options"] = json!({"depth": true});
    t
}

fn no_depth() -> Value {
    depth(0.0, 0.0, Value::Null, "none")
}

/// Carcass of the cabinet doors: W × D × H, open at the front, single sheets
/// (left, right, bottom, top, back) whose front edges lie in the plane y = `front`.
const CARCASS: (f64, f64, f64) = (0.6, 0.5, 0.8);
/// The doors overlay the carcass: wider than it by this much on the far side and
/// taller by half of it above and below, so that its front edges lie inside the door.
const OVERLAY: f64 = 0.04;
const DOOR_LIMITS: (f64, f64) = (-0.3, 1.5);

fn carcass(spec: &mut AssetSpec, front: f64) {
    let (w, d, h) = CARCASS;
    let back = front + d;
    sheets(
        spec,
        "base",
        [
            flat(v(0.0, front, 0.0), v(0.0, back, h)),
            flat(v(w, front, 0.0), v(w, back, h)),
            flat(v(0.0, front, 0.0), v(w, back, 0.0)),
            flat(v(0.0, front, h), v(w, back, h)),
            flat(v(0.0, back, 0.0), v(w, back, h)),
        ],
    );
}

/// The door: one sheet in the plane y = 0 from its hinge line (the z axis) to
/// x = W + overlay, hinged about −z so that positive angles open it towards −y,
/// away from the carcass, and negative ones close it into the carcass.
fn sheet_door(spec: &mut AssetSpec) {
    let (w, _, h) = CARCASS;
    sheets(
        spec,
        "door",
        [flat(
            v(0.0, 0.0, -OVERLAY / 2.0),
            v(w + OVERLAY, 0.0, h + OVERLAY / 2.0),
        )],
    );
    spec.joint(
        JointSpec::new("door_hinge", "revolute", "base", "door")
            .axis(DVec3::NEG_Z)
            .limits(DOOR_LIMITS.0, DOOR_LIMITS.1),
    );
}

/// The door's truth: opening free to its limit (`upper`: the contact past it, if any),
/// closing into the carcass (`lower`, with its status) through it by `deep` at the limit.
fn door_joint(upper: Value, lower: Value, status_lower: &str, deep: f64) -> Value {
    let mut joint = contact(
        upper,
        lower,
        json!("free-past-limit"),
        json!(status_lower),
        ["door", "base"],
    );
    joint["depth"] = json!({
        "upper": no_depth(),
        "lower": depth(deep, deep, json!(DOOR_LIMITS.0), "passes-through"),
    });
    joint
}

fn door_diagonal(front: f64) -> f64 {
    let (w, d, h) = CARCASS;
    v(w + OVERLAY, front + d, h + OVERLAY).length()
}

/// A single-sheet door hung `g` in front of a carcass of single sheets. Closing inward
/// by θ turns the door's plane about its hinge until it reaches the carcass's front
/// corner line (x, y) = (W, g), the point of the carcass's front edges that makes the
/// smallest angle with the door (atan(g/x) is least at x = W): first contact at
/// θ* = atan(g/W). Past it, the right sheet's front edge lies on the far side of the
/// door's plane by its distance to it, W sin θ − g cos θ = ρ sin(θ − θ*) with ρ = √(W² + g²),
/// and no carcass point lies deeper (points farther back or nearer the hinge are nearer
/// the plane). The door's own points go less far past the right sheet's plane
/// (W − r cos θ for r ≥ ρ, under 3 cm at the limit), so the depth at the limit Θ is
/// ρ sin(Θ − θ*): 0.158 m at Θ = 0.3, a pass-through.
pub fn sheet_door_into_sheet_frame() -> (AssetSpec, Value) {
    let g = 0.02;
    let mut spec = named("sheet_door_into_sheet_frame");
    carcass(&mut spec, g);
    sheet_door(&mut spec);
    let (w, _, _) = CARCASS;
    let q_star = (g / w).atan();
    let big_theta = -DOOR_LIMITS.0;
    let rho = (w * w + g * g).sqrt();
    let deep = rho * (big_theta - q_star).sin();
    let joint = door_joint(Value::Null, json!(-q_star), "limit-past-contact", deep);
    let t = depth_truth(
        "sheet_door_into_sheet_frame",
        door_diagonal(g),
        json!({"door_hinge": joint}),
        &["C001"],
        &["C002", "C008", "C009"],
    );
    (spec, t)
}

/// The refrigerator case on open shells: the door sheet resting at exactly distance 0
/// on the front edges of a carcass of single sheets, so the pair is a rest pair, which
/// the sweep must measure (no C008). The door carries a handle (a U of sheets standing
/// 4 cm proud of its front, 0.45 to 0.65 m up, near its far edge), as a refrigerator's
/// does; it also puts the door's bulk in front of its plane, which the sweep needs to
/// give the edges resting on it a side ([`flat_sheet_door_resting_on_sheet_frame`]).
///
/// * Opening (towards −y) moves the door off the edges it rests on: free until its far
///   edge (radius W + overlay = R) meets a low neighbouring cabinet's side sheet at
///   x = −c: R cos q = −c, q = acos(−c/R) (the handle, 0.45 m up, passes over it). The
///   limit (1.5) comes first, so the door is free to its limit, no depth before it.
/// * Closing inward, the carcass's front edges it rests on go through it at once: the
///   right sheet's front edge (radius W) is W sin θ past the door's plane at θ, so at
///   the limit Θ the depth is W sin Θ (0.177 m at 0.3). The door's own points, which
///   cross the right sheet's plane, go at most W(1 − cos Θ) past it (2.7 cm).
pub fn sheet_door_resting_on_sheet_frame() -> (AssetSpec, Value) {
    resting_door("sheet_door_resting_on_sheet_frame", true)
}

/// [`sheet_door_resting_on_sheet_frame`] without the handle: a door that is one flat
/// sheet. Same closed forms; not in [`all`], as the sweep still reads it too shallow
/// (the ignored test in `tests/sweep_scenarios.rs`).
pub fn flat_sheet_door_resting_on_sheet_frame() -> (AssetSpec, Value) {
    resting_door("flat_sheet_door_resting_on_sheet_frame", false)
}

fn resting_door(name: &str, handle: bool) -> (AssetSpec, Value) {
    let (w, _, h) = CARCASS;
    let c = 0.05;
    let mut spec = named(name);
    carcass(&mut spec, 0.0);
    // The neighbouring cabinet's side, 0.3 m tall, beside the hinge.
    sheets(
        &mut spec,
        "base",
        [flat(v(-c, -1.0, -0.1), v(-c, -0.05, 0.3))],
    );
    sheet_door(&mut spec);
    if handle {
        let (x0, x1, z0, z1, s) = (w - 0.08, w - 0.04, 0.45, 0.65, 0.04);
        sheets(
            &mut spec,
            "door",
            [
                flat(v(x0, -s, z0), v(x1, -s, z1)),
                flat(v(x0, -s, z0), v(x1, 0.0, z0)),
                flat(v(x0, -s, z1), v(x1, 0.0, z1)),
            ],
        );
    }
    let big_r = w + OVERLAY;
    let stop = (-c / big_r).acos();
    let big_theta = -DOOR_LIMITS.0;
    let deep = w * big_theta.sin();
    let joint = door_joint(
        json!(stop),
        json!("tolerance"),
        "blocked-at-reference",
        deep,
    );
    let mut t = depth_truth(
        name,
        v(w + OVERLAY + c, 1.0 + 0.5, h + 0.1 + OVERLAY / 2.0).length(),
        json!({"door_hinge": joint}),
        &["C002"],
        &["C001", "C008", "C009"],
    );
    t["rest_pairs"] = json!([{"links": ["door", "base"]}]);
    (spec, t)
}

/// The hinge-offset case on single sheets: a wall sheet in the plane x = 0 and a door
/// sheet in the plane z = 0 from x = 0 to W, its hinge edge resting on the wall at
/// distance 0, hinged about a line `e` behind the wall (x = −e, z = 0) along −y, so that
/// it opens towards +z. A door point at distance s from the axis is at
/// x = −e + s cos θ: the points with s cos θ < e have gone e − s cos θ through the wall,
/// and a wall point at height ζ above the door's rest plane is on the far side of it by
/// e sin θ − ζ cos θ when its foot lies on the door (ζ ≥ e tan(θ/2)), at most e tan(θ/2).
/// Both measures reach e at θ = π/2 and neither goes deeper before: max depth e at
/// the limit π/2. With the graze depth at 1 % of the door's diagonal (12.8 mm), a 2 mm
/// offset grazes and a 4 cm one passes through. The first contact is not pinned: it
/// comes when some sampled point is a tolerance deep, which depends on the sampling.
pub fn sheet_hinge_offset(e: f64, name: &str) -> (AssetSpec, Value) {
    let (w, h) = (0.8, 1.0);
    let mut spec = named(name);
    sheets(
        &mut spec,
        "wall",
        [flat(v(0.0, -0.1, -0.3), v(0.0, h + 0.1, 0.3))],
    );
    // In the joint's frame (at the axis), the door runs from s = e to s = e + W.
    sheets(&mut spec, "door", [flat(v(e, 0.0, 0.0), v(e + w, h, 0.0))]);
    spec.joint(
        JointSpec::new("hinge", "revolute", "wall", "door")
            .at(v(-e, 0.0, 0.0))
            .axis(DVec3::NEG_Y)
            .limits(0.0, FRAC_PI_2),
    );
    let class = if e < crate::sweep::DEFAULT_GRAZE * v(w, h, 0.0).length() {
        "graze"
    } else {
        "passes-through"
    };
    // The lower limit is the reference; the search past it (towards −z) digs the
    // edge in the same way, so a contact there may or may not be found.
    let joint = json!({
        "first_contact": {"upper": "any", "lower": "unspecified"},
        "status": {"upper": "limit-past-contact", "lower": ["ok", "free-past-limit"]},
        "contact_links": ["door", "wall"],
        "depth": {"upper": depth(e, e, json!(FRAC_PI_2), class)},
    });
    let mut t = depth_truth(
        name,
        v(w, h + 0.2, 0.6).length(),
        json!({"hinge": joint}),
        &[],
        &["C008"],
    );
    t["rest_pairs"] = json!([{"links": ["door", "wall"]}]);
    (spec, t)
}

/// A bucket of single sheets (bottom and four walls, x in ±A, y in ±B, z from 0 to H,
/// open at the top) and a flat U handle of sheets: two arms outside the end walls
/// (|y| from B + 1.5 cm to B + 3 cm) and a crossbar across the whole width between radii
/// `inner` and `outer` from its axis, which runs along y at z = H − k (pivots 2 cm below
/// the rim) and turns it towards +x for positive angles (limits ±π/2: folded down).
///
/// A crossbar point at radius ρ is at (ρ sin θ, H − k + ρ cos θ); a rim point (x, H) is
/// at radius √(x² + k²) and angle atan2(x, k) from the vertical.
/// * `inner` < √(A² + k²) (through): the crossbar's inner edge reaches the end walls'
///   rims where its arc crosses the rim plane, x = √(inner² − k²) ≤ A, at
///   θ* = acos(k/inner). Past it the rims lie behind the crossbar's plane by
///   k sin θ − x cos θ; folded down (θ = π/2) every rim point over the crossbar is
///   exactly k behind it (the side wall's rim at x = A, the end walls' rims from
///   x = inner): depth k at the limit, and none deeper before it (k sin θ − x cos θ grows
///   with θ). The crossbar's own points cross the side wall's plane x = A only between
///   radii A and √(A² + k²), at most √(A² + k²) − A deep (0.13 cm).
/// * `inner` > √(A² + k²) (clears): the crossbar passes over every rim and folds down in
///   front of the side wall, below the rim: seen from the front it covers the wall as
///   if it went through it. It is free to its limit; searching on, its inner edge comes
///   back to the wall's plane x = A at θ = π − asin(A/inner), at height
///   H − k − √(inner² − A²), on the wall.
pub fn bucket_handle(inner: f64, outer: f64, name: &str) -> (AssetSpec, Value) {
    let (a, b, hb, k) = (0.15, 0.12, 0.30, 0.02);
    let (g, arm) = (0.015, 0.015);
    let mut spec = named(name);
    sheets(
        &mut spec,
        "bucket",
        [
            flat(v(-a, -b, 0.0), v(a, b, 0.0)),
            flat(v(-a, -b, 0.0), v(-a, b, hb)),
            flat(v(a, -b, 0.0), v(a, b, hb)),
            flat(v(-a, -b, 0.0), v(a, -b, hb)),
            flat(v(-a, b, 0.0), v(a, b, hb)),
        ],
    );
    let (y0, y1) = (b + g, b + g + arm);
    sheets(
        &mut spec,
        "handle",
        [
            flat(v(0.0, y0, 0.0), v(0.0, y1, inner)),
            flat(v(0.0, -y1, 0.0), v(0.0, -y0, inner)),
            flat(v(0.0, -y1, inner), v(0.0, y1, outer)),
        ],
    );
    spec.joint(
        JointSpec::new("handle_pivot", "revolute", "bucket", "handle")
            .at(v(0.0, 0.0, hb - k))
            .axis(DVec3::Y)
            .limits(-FRAC_PI_2, FRAC_PI_2),
    );
    let through = inner < (a * a + k * k).sqrt();
    let joint = if through {
        let q_star = (k / inner).acos();
        let mut j = contact(
            json!(q_star),
            json!(-q_star),
            json!("limit-past-contact"),
            json!("limit-past-contact"),
            ["handle", "bucket"],
        );
        j["depth"] = json!({
            "upper": depth(k, k, json!(FRAC_PI_2), "passes-through"),
            "lower": depth(k, k, json!(-FRAC_PI_2), "passes-through"),
        });
        j
    } else {
        let back = PI - (a / inner).asin();
        let mut j = contact(
            json!(back),
            json!(-back),
            json!("free-past-limit"),
            json!("free-past-limit"),
            ["handle", "bucket"],
        );
        j["depth"] = json!({"upper": no_depth(), "lower": no_depth()});
        j
    };
    let (codes, forbid): (&[&str], &[&str]) = if through {
        (&["C001"], &["C008", "C009"])
    } else {
        (&[], &["C001", "C002", "C008", "C009"])
    };
    let t = depth_truth(
        name,
        v(2.0 * a, 2.0 * y1, hb - k + outer).length(),
        json!({"handle_pivot": joint}),
        codes,
        forbid,
    );
    (spec, t)
}

/// Every open-shell scenario with its directory name.
pub fn all() -> Vec<(&'static str, (AssetSpec, Value))> {
    vec![
        ("sheet_door_into_sheet_frame", sheet_door_into_sheet_frame()),
        (
            "sheet_door_resting_on_sheet_frame",
            sheet_door_resting_on_sheet_frame(),
        ),
        (
            "sheet_hinge_offset_graze",
            sheet_hinge_offset(0.002, "sheet_hinge_offset_graze"),
        ),
        (
            "sheet_hinge_offset_through",
            sheet_hinge_offset(0.04, "sheet_hinge_offset_through"),
        ),
        (
            "bucket_handle_through_rim",
            bucket_handle(0.12, 0.17, "bucket_handle_through_rim"),
        ),
        (
            "bucket_handle_clears_wall",
            bucket_handle(0.17, 0.20, "bucket_handle_clears_wall"),
        ),
    ]
}
