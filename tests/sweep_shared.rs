//! The sweep on the real assets in ../shared/assets: every asset sweeps without
//! error, and what it reports matches what a person sees (checked by hand and
//! recorded here).

mod common;

use articheck::pipeline::{CheckOptions, check_file};
use articheck::report::{AssetReport, Status as AssetStatus};
use articheck::sweep::{JointSweep, Status, SweepOptions};
use std::path::{Path, PathBuf};

fn sweep(path: &Path) -> AssetReport {
    sweep_with(path, SweepOptions::default())
}

fn sweep_with(path: &Path, options: SweepOptions) -> AssetReport {
    check_file(
        path,
        &CheckOptions {
            sweep: Some(options),
            ..Default::default()
        },
    )
}

fn joint<'a>(r: &'a AssetReport, name: &str) -> &'a JointSweep {
    r.sweep
        .as_ref()
        .unwrap()
        .sweeps
        .iter()
        .find(|s| s.joint == name)
        .unwrap_or_else(|| panic!("no sweep for {name}"))
}

fn urdfs(root: &Path) -> Vec<PathBuf> {
    articheck::pipeline::collect_urdfs(&[root.to_path_buf()]).unwrap()
}

#[test]
fn every_shared_asset_sweeps_without_error() {
    let Some(root) = common::shared_assets() else {
        return;
    };
    let files = urdfs(&root);
    assert!(files.len() >= 22, "{files:?}");
    let reports: Vec<AssetReport> = on_two_threads(&files, sweep);
    for r in &reports {
        assert_ne!(
            r.status,
            AssetStatus::Error,
            "{}: {:?}",
            r.asset.display(),
            r.diagnostics
        );
        let sweep = r
            .sweep
            .as_ref()
            .unwrap_or_else(|| panic!("{}: no sweep", r.asset.display()));
        // A rest pair the sweep cannot measure is never silently dropped.
        for rc in sweep
            .rest_contacts
            .iter()
            .filter(|c| !c.tracked && !c.contained)
        {
            assert!(
                r.diagnostics.iter().any(|d| d.code == "C008"
                    && d.message.contains(&format!("`{}`", rc.links[0]))
                    && d.message.contains(&format!("`{}`", rc.links[1]))),
                "{}: untracked rest pair {:?} without C008",
                r.asset.display(),
                rc.links
            );
        }
        for s in &sweep.sweeps {
            for c in [&s.first_contact.upper, &s.first_contact.lower]
                .into_iter()
                .flatten()
            {
                assert!(
                    c.q.is_finite() && c.point.iter().all(|p| p.is_finite()),
                    "{}: {s:?}",
                    r.asset.display()
                );
                // A contact lies inside the searched range, on the side it was found.
                let [lo, hi] = s.searched.unwrap();
                assert!(
                    c.q >= lo - 1e-9 && c.q <= hi + 1e-9,
                    "{}: {s:?}",
                    r.asset.display()
                );
            }
            if let Some([lo, hi]) = s.free {
                assert!(
                    lo <= s.reference && s.reference <= hi,
                    "{}: free {lo}..{hi} excludes the reference, {s:?}",
                    r.asset.display()
                );
            }
        }
    }
}

/// Runs `f` on every file, on two threads (the machines have two cores), each
/// taking the next file when done with one: a few assets (the box with
/// resting flaps, PR2) cost more than all the others.
fn on_two_threads<T: Send>(files: &[PathBuf], f: impl Fn(&Path) -> T + Sync) -> Vec<T> {
    use std::sync::Mutex;
    use std::sync::atomic::{AtomicUsize, Ordering};
    let next = AtomicUsize::new(0);
    let out: Mutex<Vec<Option<T>>> = Mutex::new((0..files.len()).map(|_| None).collect());
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(file) = files.get(i) else { break };
                    let r = f(file);
                    out.lock().unwrap()[i] = Some(r);
                }
            });
        }
    });
    out.into_inner()
        .unwrap()
        .into_iter()
        .map(|r| r.expect("every file run"))
        .collect()
}

/// The sampling argument and the proof, checked against each other on real
/// assets: sampling eight times finer than the default (a step of a
/// tolerance / 8) finds every first contact the default finds, within 1e-6,
/// and no other; under `certify` every direction says whether it is proven,
/// and why not when it is not, with the stretch it left to samples inside
/// the searched range. The proof must hold on a good share of the corpus:
/// 107 of its 242 directions when this was written (the rest are mostly
/// flush open-shell parts sliding on each other, and robot links overlapping
/// around their joints).
#[test]
fn an_eighth_of_the_tolerance_step_finds_the_default_first_contacts_and_certify_says_why_not() {
    let Some(root) = common::shared_assets() else {
        return;
    };
    let files = urdfs(&root);
    let runs = on_two_threads(&files, |f| {
        let proven = sweep_with(
            f,
            SweepOptions {
                certify: true,
                ..Default::default()
            },
        );
        let tol = proven.sweep.as_ref().unwrap().sweep_setup.tolerance;
        let fine = sweep_with(
            f,
            SweepOptions {
                step: Some(tol / 8.0),
                ..Default::default()
            },
        );
        (proven, fine)
    });
    let mut certified = 0;
    for (proven, fine) in &runs {
        let name = proven.asset.display();
        let (a, b) = (proven.sweep.as_ref().unwrap(), fine.sweep.as_ref().unwrap());
        for (s, t) in a.sweeps.iter().zip(&b.sweeps) {
            for (d, c, f) in [
                ("upper", &s.first_contact.upper, &t.first_contact.upper),
                ("lower", &s.first_contact.lower, &t.first_contact.lower),
            ] {
                match (c, f) {
                    (None, None) => {}
                    (Some(c), Some(f)) => assert!(
                        (c.q - f.q).abs() < 1e-6,
                        "{name} {} {d}: {} at the default step, {} at tolerance / 8",
                        s.joint,
                        c.q,
                        f.q
                    ),
                    _ => panic!("{name} {} {d}: {c:?} against {f:?}", s.joint),
                }
            }
            for (d, ok, why) in [
                ("upper", s.certified.upper, &s.uncertified.upper),
                ("lower", s.certified.lower, &s.uncertified.lower),
            ] {
                assert_eq!(ok, why.is_none(), "{name} {} {d}: {why:?}", s.joint);
                certified += usize::from(ok);
                let Some(why) = why else { continue };
                assert_eq!(
                    why.stretch.is_none(),
                    s.reason.is_some(),
                    "{name} {} {d}: {why:?}",
                    s.joint
                );
                if let (Some([from, to]), Some([lo, hi])) = (why.stretch, s.searched) {
                    for q in [from, to] {
                        assert!(
                            q >= lo - 1e-9 && q <= hi + 1e-9,
                            "{name} {} {d}: {why:?} outside {lo}..{hi}",
                            s.joint
                        );
                    }
                }
            }
        }
    }
    // 91 of 242 since vertex depths use the winding number (89 at e03b7f8). A vertex-depth
    // rest pair's contact comes only once its overlap grows into new space, later than
    // before on the robots' joints, and its margins prove no such stretch (117 when their
    // first contacts came at 0.02 rad).
    assert!(certified >= 89, "{certified} directions certified");
}

fn depth_options() -> SweepOptions {
    SweepOptions {
        depth: true,
        ..Default::default()
    }
}

/// By default every rest pair of every shared asset is measured and tested:
/// no C008, every pair has a measure, and some sweep of a joint that moves one
/// of its links relative to the other tests it (the broad phase leaves a pair
/// out only when its links cannot come near each other). Before, 16 of the 22
/// assets left the pair that matters most, a door or drawer against its own
/// body, out of every sweep.
#[test]
fn by_default_every_rest_pair_on_every_shared_asset_is_measured_and_tested() {
    let Some(root) = common::shared_assets() else {
        return;
    };
    let files = urdfs(&root);
    let reports: Vec<AssetReport> = on_two_threads(&files, sweep);
    let mut pairs = 0;
    for r in &reports {
        let name = r.asset.display();
        assert!(
            r.diagnostics.iter().all(|d| d.code != "C008"),
            "{name}: {:?}",
            r.diagnostics
        );
        let sweep = r
            .sweep
            .as_ref()
            .unwrap_or_else(|| panic!("{name}: no sweep"));
        for rc in &sweep.rest_contacts {
            assert!(
                (rc.tracked && rc.measure != "none") || rc.contained,
                "{name}: rest pair {:?} not measured ({})",
                rc.links,
                rc.measure
            );
            let (a, b) = rc.index;
            // Swept (a mimic follower moves with its leader's sweep), moving one
            // of the two (or both, a follower turning one against the other).
            let moves = |s: &&JointSweep| {
                s.samples > 0 && rc.links.iter().any(|l| s.moving_links.contains(l))
            };
            if !sweep.sweeps.iter().any(|s| moves(&s)) {
                continue;
            }
            let tested = sweep.sweeps.iter().filter(moves).any(|s| {
                s.tested
                    .iter()
                    .any(|&[x, y]| (x, y) == (a, b) || (y, x) == (a, b))
            });
            assert!(
                tested,
                "{name}: rest pair {:?} is tested by none of its sweeps",
                rc.links
            );
            pairs += 1;
        }
    }
    assert!(pairs >= 110, "{pairs} rest pairs tested");
}

/// Under `--depth` every contact before a limit has its depth profile, and
/// every depth reported is a finite number at a finite point.
#[test]
fn under_depth_every_contact_before_a_limit_has_a_finite_depth() {
    let Some(root) = common::shared_assets() else {
        return;
    };
    let files = urdfs(&root);
    let reports: Vec<AssetReport> = on_two_threads(&files, |f| sweep_with(f, depth_options()));
    for r in &reports {
        let name = r.asset.display();
        let sweep = r
            .sweep
            .as_ref()
            .unwrap_or_else(|| panic!("{name}: no sweep"));
        for s in &sweep.sweeps {
            // Every contact before a limit has its depth (mimic followers, swept
            // with their leaders, have no sweep of their own).
            let before_limit = [s.status.upper, s.status.lower]
                .iter()
                .any(|st| matches!(st, Status::LimitPastContact | Status::BlockedAtReference));
            let Some(pen) = &s.penetration else {
                assert!(!before_limit, "{name}: {} has no depth: {s:?}", s.joint);
                continue;
            };
            for p in [&pen.upper, &pen.lower] {
                assert!(
                    p.max_depth.is_finite() && p.max_depth >= 0.0,
                    "{name}: {p:?}"
                );
                assert!(p.point.is_none_or(|x| x.iter().all(|c| c.is_finite())));
                assert_eq!(p.point.is_some(), p.max_depth > 0.0, "{name}: {p:?}");
            }
        }
    }
}

/// The shared refrigerator's doors hang on hinge axes that lie inside the body:
/// `joint_0` at x = 0.324, z = 0.217 in the body's frame, 2.6 cm in from the
/// side wall (x = 0.35) and 2.5 cm behind the front (z = 0.242). The door's
/// hinge-side edge, 3 cm from the axis, swings on a 4 cm circle that runs behind
/// the front and, from about 1.6 rad on, through the side wall: sections at
/// y = −0.3 show the door lying along the wall at 1.6 rad and 3 cm inside it at
/// 2.3 rad. python-fcl, which ignores pairs touching at rest, only sees the
/// handle meeting the body at 2.489 rad. articheck measures the door against
/// the body it rests on: it passes through, deeper than the graze depth before
/// fcl's contact, deepest in the body's front corner beside the hinge, and
/// more than 3 cm deep all the way from 1.6 rad to π. The default sweep says
/// the same: its first contact is that corner, a few degrees open. The two
/// doors hang on one hinge line and meet in one plane (the lower door's top at
/// y = −0.5416 in the door frame, the upper door's bottom there too): turning
/// either slides it along the other, which no sweep may count as a contact.
/// It did, at 1.9°, while the parts of rest pairs away from their contact
/// counted touching in a plane as meeting.
#[test]
fn the_refrigerator_door_swings_its_hinge_edge_through_the_body_corner() {
    let Some(root) = common::shared_assets() else {
        return;
    };
    let path = root.join("kitchen-models/12036_refrigerator/mobility.urdf");
    let r = sweep_with(&path, depth_options());
    let s = joint(&r, "joint_0");
    assert_eq!(
        s.contact_class.as_ref().unwrap().upper,
        articheck::sweep::ContactClass::PassesThrough,
        "{s:?}"
    );
    let pen = &s.penetration.as_ref().unwrap().upper;
    assert!(pen.q_beyond_graze.is_some_and(|q| q < 2.489), "{pen:?}");
    assert_eq!(pen.links.as_ref().unwrap()[1], "link_2", "{pen:?}");
    // The body hangs from the root by joint_2 (rpy π/2, 0, −π/2): a point (x, y, z)
    // of the asset is (−y, z, −x) in the body's frame.
    let [x, y, _] = pen.point.unwrap();
    let (xb, zb) = (-y, -x);
    assert!(
        (xb - 0.35).abs() < 0.06 && zb < 0.242,
        "deepest at {:?} (body x {xb}, z {zb})",
        pen.point
    );
    // Past 1.6 rad the door lies along the side wall and then inside it (3 cm at
    // 2.3 rad by section), to its limit at π: the depth never falls back to 0 there.
    // It did past 2.9 rad while faces were looked for only 2·graze + tolerance past
    // each point until a depth of half that was found.
    let inside: Vec<&[f64; 2]> = pen.profile.iter().filter(|p| p[0] > 1.6).collect();
    assert!(inside.len() > 10, "{:?}", pen.profile);
    assert!(inside.iter().all(|p| p[1] > 0.03), "{:?}", pen.profile);
    assert!(pen.depth_at_limit > 0.03, "{pen:?}");
    // The default sweep stops the door at the same corner, long before the handle.
    let default = sweep(&path);
    let d = joint(&default, "joint_0");
    let fc = d.first_contact.upper.as_ref().unwrap();
    assert_eq!(fc.links, ["link_0", "link_2"], "{fc:?}");
    assert!(fc.q < 0.1, "{fc:?}");
    assert_eq!(
        d.contact_class.as_ref().unwrap().upper,
        articheck::sweep::ContactClass::PassesThrough
    );
    for r in [&default, &r] {
        for s in &r.sweep.as_ref().unwrap().sweeps {
            for c in [&s.first_contact.upper, &s.first_contact.lower] {
                let doors = c.as_ref().is_some_and(|c| {
                    c.links.contains(&"link_0".to_string())
                        && c.links.contains(&"link_1".to_string())
                });
                assert!(!doors, "{}: the doors slide on each other: {c:?}", s.joint);
            }
        }
    }
}

/// Flush parts that slide free, checked by picture: the table's drawers slide out
/// clean (each front flush against the one above; a point on the rim of the
/// neighbour's split front once counted as through the half next to it, a 4 mm
/// graze), and the dishwasher's push knobs sink into sockets in its panel (a
/// render of a knob at its pushed-in limit shows the socket's wall around it).
/// Under `--depth` none of them meets anything up to its limit.
#[test]
fn under_depth_the_table_drawers_slide_out_clean_and_the_dishwasher_knobs_sink_into_their_sockets()
{
    let Some(root) = common::shared_assets() else {
        return;
    };
    let cases = [
        (
            "kitchen-models/32052_table/mobility.urdf",
            ["joint_1", "joint_2", "joint_3", "joint_5"],
        ),
        (
            "kitchen-models/12428_dishwasher/mobility.urdf",
            ["joint_0", "joint_1", "joint_2", "joint_3"],
        ),
    ];
    for (file, joints) in cases {
        let r = sweep_with(&root.join(file), depth_options());
        for name in joints {
            let s = joint(&r, name);
            assert!(
                s.first_contact.upper.is_none() && s.status.upper == Status::FreePastLimit,
                "{file} {name}: {:?} {:?}",
                s.status.upper,
                s.first_contact.upper
            );
        }
    }
}

/// The same PartNet dishwasher with two joint conventions: kitchen-models (door
/// origin rpy −π/2, limits [0, π/2]: closed at q = 0) and GenSim2 (no rpy,
/// limits [−π/2, 0]: open at q = 0), so q_gensim2 = q_kitchen − π/2. Each
/// sweeps the door against the body it rests on from its own reference, and
/// what lies in contact there is the rest the door is measured from. Closed,
/// the door's hinge edge sits clear of the body's front lip; opening, it dips
/// into the lip and, open, lies about 4 cm in it (`--depth`: 3.9 cm at 88°):
/// the kitchen door passes through. GenSim2 takes that open pose as its rest,
/// and closing from it the lip dips at most about 6 mm into the door's hinge
/// edge (measured by hand: posed with trimesh, rays from the lip point), under
/// the 10.4 mm graze depth: a graze. The racks, far from the door, are free in
/// both.
#[test]
fn the_two_dishwasher_conventions_measure_the_door_from_their_own_rest() {
    let Some(root) = common::shared_assets() else {
        return;
    };
    let k = sweep(&root.join("kitchen-models/12428_dishwasher/mobility.urdf"));
    let g = sweep(&root.join("gensim2/12428_dishwasher_gensim2/mobility.urdf"));
    let (dk, dg) = (joint(&k, "joint_4"), joint(&g, "joint_4"));
    use articheck::sweep::ContactClass;
    for (s, up) in [(dk, true), (dg, false)] {
        let c = if up {
            &s.first_contact.upper
        } else {
            &s.first_contact.lower
        };
        let c = c.as_ref().unwrap_or_else(|| panic!("{s:?}"));
        assert_eq!(c.links, ["link_4", "link_5"], "{c:?}");
    }
    let (ck, cg) = (
        dk.contact_class.as_ref().unwrap(),
        dg.contact_class.as_ref().unwrap(),
    );
    assert_eq!(
        (ck.upper, cg.lower),
        (ContactClass::PassesThrough, ContactClass::Graze)
    );
    for r in [&k, &g] {
        assert!(
            !r.diagnostics.iter().any(|d| d.code == "C008"),
            "{:?}",
            r.diagnostics
        );
    }
}

/// Recorded by hand from renders and the meshes.
#[test]
fn hand_checked_expectations_on_shared_assets() {
    let Some(root) = common::shared_assets() else {
        return;
    };
    // The refrigerator's two doors touch at rest (MANIFEST): a rest contact, and
    // the doors still open.
    let fridge = sweep(&root.join("kitchen-models/12036_refrigerator/mobility.urdf"));
    let rest = &fridge.sweep.as_ref().unwrap().rest_contacts;
    assert!(
        rest.iter()
            .any(|r| r.links.contains(&"link_0".to_string())
                && r.links.contains(&"link_1".to_string())),
        "{rest:?}"
    );
    // The lower door (`joint_0`) rests on the body (`link_2`) a hair apart:
    // fcl reports them in contact at q = 0. A pair within the tolerance is a
    // rest pair, so the door is not blocked at its reference; measured from
    // there, its hinge edge first cuts into the body's front corner a few
    // degrees open (see the refrigerator test below), long before its handle
    // meets the body at 2.489 rad, where the python-fcl peer (which ignores
    // rest pairs) puts the first contact.
    let fridge_sweep = fridge.sweep.as_ref().unwrap();
    assert!(
        rest.iter()
            .any(|r| r.links.contains(&"link_0".to_string())
                && r.links.contains(&"link_2".to_string())),
        "{rest:?}"
    );
    let door = fridge_sweep
        .sweeps
        .iter()
        .find(|s| s.joint == "joint_0")
        .unwrap();
    assert_ne!(door.status.upper, Status::BlockedAtReference, "{door:?}");
    let up = door
        .first_contact
        .upper
        .as_ref()
        .expect("the door meets the body");
    assert_eq!(up.links, ["link_0".to_string(), "link_2".to_string()]);
    assert!(up.q > 0.01 && up.q < 0.1, "{up:?}");
    // The bottle cap's limits exclude 0: the reference is clamped to -0.008.
    let bottle = sweep(&root.join("genesis/3763_bottle/mobility.urdf"));
    let setup = &bottle.sweep.as_ref().unwrap().sweep_setup;
    assert!(!setup.clamped.is_empty(), "{setup:?}");
    let cap = bottle
        .sweep
        .as_ref()
        .unwrap()
        .sweeps
        .iter()
        .find(|s| s.kind == "prismatic")
        .unwrap();
    assert!((cap.reference + 0.008).abs() < 1e-12, "{cap:?}");
    // The microwave's open-shell door cuts through the body's front at rest; the
    // pair is measured by how far each one's points cross the other's sheets
    // (it was left out, C008, before), and the door meets the body as it opens.
    let microwave = sweep(&root.join("kitchen-models/7167_microwave/mobility.urdf"));
    assert!(
        !microwave.diagnostics.iter().any(|d| d.code == "C008"),
        "{:?}",
        microwave.diagnostics
    );
    let door = joint(&microwave, "joint_0");
    let hit = door
        .first_contact
        .upper
        .as_ref()
        .expect("the door meets the body");
    assert_eq!(hit.links, ["link_0", "link_3"], "{hit:?}");
    // The continuous pendulum joints are swept a full turn each way.
    let pendulum = sweep(&root.join("example-robot-data/double_pendulum_continuous/example-robot-data/robots/double_pendulum_description/urdf/double_pendulum_continuous.urdf"));
    for s in &pendulum.sweep.as_ref().unwrap().sweeps {
        let [lo, hi] = s.searched.unwrap();
        assert!(
            (hi - lo - 2.0 * std::f64::consts::TAU).abs() < 1e-9,
            "{s:?}"
        );
        assert_ne!(s.status.upper, Status::NotSwept);
    }
    // The second link swings round into the first; its `<limit lower="0"
    // upper="0">` is ignored (J010), so the message names the turn, not a limit 0.
    let c001: Vec<&str> = pendulum
        .diagnostics
        .iter()
        .filter(|d| d.code == "C001")
        .map(|d| d.message.as_str())
        .collect();
    assert_eq!(c001.len(), 2, "{c001:?}");
    for m in c001 {
        assert!(m.contains("full turn passes through geometry"), "{m}");
        assert!(!m.contains("limit 0"), "{m}");
    }
}

/// PR2 with MoveIt's adjacent pairs left out (`--skip-adjacent`), checked against
/// the robot's own symmetry and its build.
#[test]
fn pr2_without_adjacent_pairs_keeps_the_real_collisions() {
    let Some(root) = common::shared_assets() else {
        return;
    };
    let urdf =
        root.join("example-robot-data/pr2/example-robot-data/robots/pr2_description/urdf/pr2.urdf");
    let all = sweep(&urdf);
    let skip = sweep_with(
        &urdf,
        SweepOptions {
            skip_adjacent: true,
            ..SweepOptions::default()
        },
    );
    // By default the elbow's hull grows into the upper arm's as soon as it bends
    // (neighbouring hulls overlap around the joint); MoveIt would not test that pair.
    let elbow = joint(&all, "r_elbow_flex_joint");
    assert_eq!(elbow.status.lower, Status::LimitPastContact, "{elbow:?}");
    let c = elbow.first_contact.lower.as_ref().unwrap();
    assert_eq!(c.links, ["r_elbow_flex_link", "r_upper_arm_link"]);
    assert_ne!(
        joint(&skip, "r_elbow_flex_joint").status.lower,
        Status::LimitPastContact
    );
    let setup = &skip.sweep.as_ref().unwrap().sweep_setup;
    assert!(
        setup
            .skipped_adjacent
            .contains(&["r_elbow_flex_link".into(), "r_upper_arm_link".into()]),
        "{:?}",
        setup.skipped_adjacent
    );
    // At the reference both arms point forward, grippers side by side: panning
    // either shoulder inwards brings the two grippers' fingers together, at
    // mirrored angles (the robot is left-right symmetric).
    let right = joint(&skip, "r_shoulder_pan_joint");
    let left = joint(&skip, "l_shoulder_pan_joint");
    let (r, l) = (
        right.first_contact.upper.as_ref().unwrap(),
        left.first_contact.lower.as_ref().unwrap(),
    );
    assert_eq!(right.status.upper, Status::LimitPastContact);
    assert_eq!(left.status.lower, Status::LimitPastContact);
    assert!(
        r.links[0].starts_with("r_gripper") && r.links[1].starts_with("l_gripper"),
        "{r:?}"
    );
    assert!(
        l.links[0].starts_with("l_gripper") && l.links[1].starts_with("r_gripper"),
        "{l:?}"
    );
    assert!(
        (r.q + l.q).abs() < 1e-3 && r.q > 0.2 && r.q < 0.4,
        "right {} left {}",
        r.q,
        l.q
    );
    // The moving gripper reaches the other one where it stands, on the other
    // side of the mid-plane, and the two contacts mirror each other.
    assert!(
        r.point[1] > 0.05 && (r.point[1] + l.point[1]).abs() < 0.01,
        "{r:?} {l:?}"
    );
}

/// HyQ's legs swing through their whole declared ranges without touching the
/// trunk or each other, whether adjacent pairs are tested or not.
#[test]
fn hyq_legs_are_free_through_their_ranges() {
    let Some(root) = common::shared_assets() else {
        return;
    };
    let urdf = root.join("example-robot-data/hyq/example-robot-data/robots/hyq_description/robots/hyq_no_sensors.urdf");
    let report = sweep(&urdf);
    let sweeps = &report.sweep.as_ref().unwrap().sweeps;
    assert_eq!(sweeps.len(), 12);
    for s in sweeps {
        assert_eq!(
            (s.status.lower, s.status.upper),
            (Status::FreePastLimit, Status::FreePastLimit),
            "{s:?}"
        );
    }
}

/// The joints are swept on rayon's threads: on real assets too, the report
/// (sample counts included) does not depend on how many. The storage
/// furniture's drawers are blocked by its door, whose range the search for
/// `blocked_by` moves and puts back; HyQ has twelve joints to share out.
#[test]
fn shared_assets_report_the_same_on_one_thread_as_on_three() {
    let Some(root) = common::shared_assets() else {
        return;
    };
    for (asset, depth) in [
        ("kitchen-models/45213_storagefurniture/mobility.urdf", true),
        (
            "example-robot-data/hyq/example-robot-data/robots/hyq_description/robots/hyq_no_sensors.urdf",
            false,
        ),
    ] {
        common::assert_same_on_one_and_three_threads(&root.join(asset), depth);
    }
}
