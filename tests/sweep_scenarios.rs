//! Every analytic sweep scenario against its truth.json: first contacts within
//! 1e-4 rad (or 1e-5 of the asset's diagonal for prismatic joints), the right
//! statuses, the expected diagnostics and none of the forbidden ones. Truths
//! that ask for `--depth` (`options.depth`, the open-shell family) are checked
//! with it, and also on their depths, classes and rest pairs.

mod common;

use articheck::pipeline::{CheckOptions, check_file};
use articheck::sweep::{CLASSIFY_SLACK, SweepOptions};
use serde_json::Value;
use std::path::Path;

fn status_name(s: articheck::sweep::Status) -> String {
    serde_json::to_value(s)
        .unwrap()
        .as_str()
        .unwrap()
        .to_string()
}

/// `step_fraction`: the sampling step as a fraction of the tolerance (`None`: the default);
/// `tolerance_fraction`: the tolerance as a fraction of the diagonal (`None`: the default).
fn check_scenario(
    urdf: &Path,
    step_fraction: Option<f64>,
    tolerance_fraction: Option<f64>,
) -> Vec<String> {
    check_scenario_with(urdf, step_fraction, tolerance_fraction, false)
}

/// [`check_scenario`], with the stretches between samples proven (`certify`).
fn check_scenario_with(
    urdf: &Path,
    step_fraction: Option<f64>,
    tolerance_fraction: Option<f64>,
    certify: bool,
) -> Vec<String> {
    let truth: Value = serde_json::from_str(
        &std::fs::read_to_string(urdf.parent().unwrap().join("truth.json")).unwrap(),
    )
    .unwrap();
    let tolerance = tolerance_fraction.unwrap_or(articheck::sweep::DEFAULT_TOLERANCE)
        * truth["diagonal"].as_f64().unwrap();
    let options = CheckOptions {
        sweep: Some(SweepOptions {
            tolerance: tolerance_fraction.map(|_| tolerance),
            step: step_fraction.map(|f| f * tolerance),
            depth: truth["options"]["depth"].as_bool().unwrap_or(false),
            certify,
            ..SweepOptions::default()
        }),
        ..Default::default()
    };
    let report = check_file(urdf, &options);
    let mut problems = Vec::new();
    let name = urdf.file_stem().unwrap().to_string_lossy().into_owned();
    let codes: Vec<&str> = report.diagnostics.iter().map(|d| d.code).collect();
    for c in truth["expect_codes"].as_array().into_iter().flatten() {
        if !codes.contains(&c.as_str().unwrap()) {
            problems.push(format!("{name}: expected code {c}, got {codes:?}"));
        }
    }
    for c in truth["forbid_codes"].as_array().into_iter().flatten() {
        if codes.contains(&c.as_str().unwrap()) {
            let d: Vec<_> = report
                .diagnostics
                .iter()
                .filter(|d| d.code == c.as_str().unwrap())
                .map(|d| d.message.clone())
                .collect();
            problems.push(format!("{name}: forbidden code {c}: {d:?}"));
        }
    }
    let sweep = report.sweep.as_ref().expect("sweep ran");
    let diagonal = truth["diagonal"].as_f64().unwrap();
    for (joint, expect) in truth["joints"].as_object().unwrap() {
        let Some(s) = sweep.sweeps.iter().find(|s| &s.joint == joint) else {
            problems.push(format!("{name}: no sweep for {joint}"));
            continue;
        };
        let bound = if s.kind == "prismatic" {
            1e-5 * diagonal
        } else {
            1e-4
        };
        for (dir, got_status, got_contact) in [
            ("upper", s.status.upper, &s.first_contact.upper),
            ("lower", s.status.lower, &s.first_contact.lower),
        ] {
            let want = &expect["status"][dir];
            let got = status_name(got_status);
            let ok = match want {
                Value::String(w) => *w == got,
                Value::Array(ws) => ws.iter().any(|w| w.as_str() == Some(got.as_str())),
                _ => true,
            };
            if !ok {
                problems.push(format!(
                    "{name}/{joint}/{dir}: status {got}, expected {want}"
                ));
            }
            let q = got_contact.as_ref().map(|c| c.q);
            match (&expect["first_contact"][dir], q) {
                (Value::Null, None) | (Value::Null, Some(_))
                    if expect.get("first_contact").is_none() => {}
                (Value::Null, Some(q)) => problems.push(format!(
                    "{name}/{joint}/{dir}: contact at {q}, expected none"
                )),
                (Value::Number(w), Some(q)) if (w.as_f64().unwrap() - q).abs() <= bound => {}
                (Value::Number(w), q) => problems.push(format!(
                    "{name}/{joint}/{dir}: contact {q:?}, expected {w} ± {bound:e}"
                )),
                (Value::String(t), Some(q)) if t == "tolerance" => {
                    let within = CLASSIFY_SLACK * s.tolerance_q + 1e-4;
                    if (q - s.reference).abs() > within {
                        problems.push(format!(
                            "{name}/{joint}/{dir}: contact {q}, expected within {within:e} of {}",
                            s.reference
                        ));
                    }
                }
                (Value::String(t), None) if t == "tolerance" || t == "any" => {
                    problems.push(format!("{name}/{joint}/{dir}: no contact, expected one"))
                }
                _ => {}
            }
            if let (Some(c), Some(links)) = (got_contact, expect["contact_links"].as_array())
                && expect["first_contact"][dir].is_number()
            {
                let want: Vec<&str> = links.iter().map(|l| l.as_str().unwrap()).collect();
                if c.links[0] != want[0] || c.links[1] != want[1] {
                    problems.push(format!(
                        "{name}/{joint}/{dir}: contact links {:?}, expected {want:?}",
                        c.links
                    ));
                }
            }
            if let Some(want) = expect.get("depth").and_then(|d| d.get(dir)) {
                problems.extend(check_depth(
                    &format!("{name}/{joint}/{dir}"),
                    s,
                    dir,
                    want,
                    sweep.sweep_setup.tolerance,
                ));
            }
        }
    }
    for pair in truth["rest_pairs"].as_array().into_iter().flatten() {
        let want: Vec<&str> = pair["links"]
            .as_array()
            .unwrap()
            .iter()
            .map(|l| l.as_str().unwrap())
            .collect();
        let found = sweep.rest_contacts.iter().find(|r| {
            (r.links[0] == want[0] && r.links[1] == want[1])
                || (r.links[0] == want[1] && r.links[1] == want[0])
        });
        match found {
            None => problems.push(format!("{name}: {want:?} is not a rest pair")),
            // Measured by one means or another; which one is the sweep's choice.
            Some(r) if r.measure == "none" || !r.tracked => problems.push(format!(
                "{name}: rest pair {want:?} is not measured ({}, tracked {})",
                r.measure, r.tracked
            )),
            Some(_) => {}
        }
    }
    problems
}

/// A direction's depth against its closed form: `max_depth` and `depth_at_limit` within
/// the tolerance (the depth below which contact is touching), `q_at_max` within 1e-4
/// rad (null: no depth before the limit), and the class.
fn check_depth(
    at: &str,
    s: &articheck::sweep::JointSweep,
    dir: &str,
    want: &Value,
    tolerance: f64,
) -> Vec<String> {
    let mut problems = Vec::new();
    let (Some(pen), Some(class)) = (&s.penetration, &s.contact_class) else {
        return vec![format!("{at}: no depth measured")];
    };
    let (pen, class) = match dir {
        "upper" => (&pen.upper, class.upper),
        _ => (&pen.lower, class.lower),
    };
    let got_class = serde_json::to_value(class).unwrap();
    if want["class"] != got_class {
        problems.push(format!(
            "{at}: class {got_class}, expected {}",
            want["class"]
        ));
    }
    for (field, got) in [
        ("max_depth", pen.max_depth),
        ("depth_at_limit", pen.depth_at_limit),
    ] {
        let w = want[field].as_f64().unwrap();
        if (got - w).abs() > tolerance {
            problems.push(format!("{at}: {field} {got}, expected {w} ± {tolerance:e}"));
        }
    }
    match (want["q_at_max"].as_f64(), pen.q_at_max) {
        (None, None) => {}
        (Some(w), Some(q)) if (w - q).abs() <= 1e-4 => {}
        (w, q) => problems.push(format!("{at}: q_at_max {q:?}, expected {w:?}")),
    }
    problems
}

fn all_scenarios_match(step_fraction: Option<f64>, tolerance_fraction: Option<f64>) {
    kind_matches(
        "defaults",
        15,
        (step_fraction, tolerance_fraction, false),
        |_| true,
    );
}

/// Every scenario of `kind` (at least `least` of them) against its truth, but for the
/// problems `keep` leaves out.
fn kind_matches(
    kind: &str,
    least: usize,
    (step_fraction, tolerance_fraction, certify): (Option<f64>, Option<f64>, bool),
    keep: impl Fn(&str) -> bool,
) {
    let dir = tempfile::tempdir().unwrap();
    let urdfs = articheck::scenario::generate(kind, dir.path(), 0).unwrap();
    assert!(urdfs.len() >= least, "{urdfs:?}");
    assert_no_problems(
        urdfs
            .iter()
            .flat_map(|u| check_scenario_with(u, step_fraction, tolerance_fraction, certify))
            .filter(|p| keep(p))
            .collect(),
    );
}

fn assert_no_problems(problems: Vec<String>) {
    assert!(
        problems.is_empty(),
        "{} problem(s):\n{}",
        problems.len(),
        problems.join("\n")
    );
}

#[test]
fn every_analytic_scenario_matches_its_truth() {
    all_scenarios_match(None, None);
}

/// A tolerance 50 times tighter (1e-5 of the diagonal: 11 µm on the cabinet)
/// changes no first contact beyond the bound and no status: rest pairs at
/// distance 0 stay rest pairs, and nothing that was clear becomes a contact.
#[test]
fn every_analytic_scenario_matches_its_truth_at_a_tolerance_of_1e_5_diagonal() {
    all_scenarios_match(None, Some(1e-5));
}

/// At 1e-6 of the diagonal the sampling step is 2e-6 of it: 10 of the 16 ran out of
/// samples (C010) while a part resting on another, its pair a hair apart, was proven
/// clear only as far as the gap at its fastest point's speed. A certificate for the way
/// the sweep goes (a door opening away from the frame it rests on) covers them now. The
/// hinge pin still gives up (C010, "not swept"): its pin's vertices lie on the knuckles'
/// faces, and the certificate for vertex depths ([`articheck::sweep::held`]) keeps a margin
/// for the f32 rounding of the meshes as large as so small a tolerance.
#[test]
fn every_analytic_scenario_but_the_hinge_pin_matches_its_truth_at_a_tolerance_of_1e_6_diagonal() {
    kind_matches("defaults", 15, (None, Some(1e-6), false), |p| {
        !p.starts_with("hinge_pin")
    });
}

/// The bundled hinge pin's pin overlaps its knuckles and turns in them: a rest pair
/// measured by vertex depth, whose vertices were measured at every sample (27,606
/// samples at 1e-5 of the diagonal, 55,173 at 5e-6: the cost grew with 1/tolerance).
/// Certified vertex by vertex along the turn, it needs a few hundred at each, so a
/// sample limit of 3,000 is enough for its whole range and its contact with the stop.
#[test]
fn the_hinge_pin_costs_what_its_certificates_fail_not_one_over_the_tolerance() {
    let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/hinge_pin/hinge_pin.urdf");
    let truth: Value = serde_json::from_str(
        &std::fs::read_to_string(urdf.parent().unwrap().join("truth.json")).unwrap(),
    )
    .unwrap();
    let upper = truth["joints"]["door_hinge"]["first_contact"]["upper"]
        .as_f64()
        .unwrap();
    for fraction in [1e-5, 5e-6] {
        let tolerance = fraction * truth["diagonal"].as_f64().unwrap();
        let options = CheckOptions {
            sweep: Some(SweepOptions {
                tolerance: Some(tolerance),
                max_samples: 3_000,
                ..SweepOptions::default()
            }),
            ..Default::default()
        };
        let report = check_file(&urdf, &options);
        let s = &report.sweep.as_ref().unwrap().sweeps[0];
        assert_eq!(
            status_name(s.status.upper),
            "free-past-limit",
            "{fraction}: {s:?}"
        );
        let q = s.first_contact.upper.as_ref().unwrap().q;
        assert!((q - upper).abs() < 1e-6, "{fraction}: {q} against {upper}");
        assert!(s.samples < 3_000, "{fraction}: {} samples", s.samples);
    }
}

/// The generated arm's six pins overlap their parents and turn in them: their
/// vertices go deeper as the faceted pins turn, yet stay on the pins' own rest
/// surfaces, so they never count. Certified so, each direction needs under
/// 1,000 samples; measured at every sample it took about 3,100, and a limit of
/// 2,000 left every joint not swept.
#[test]
fn the_generated_arm_s_pins_are_certified_by_their_own_rest_surfaces() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = articheck::scenario::generate("arm", dir.path(), 0)
        .unwrap()
        .remove(0);
    let options = CheckOptions {
        sweep: Some(SweepOptions {
            max_samples: 2_000,
            ..SweepOptions::default()
        }),
        ..Default::default()
    };
    let report = check_file(&urdf, &options);
    let sweeps = &report.sweep.as_ref().unwrap().sweeps;
    assert_eq!(sweeps.len(), 6);
    for s in sweeps {
        for status in [s.status.upper, s.status.lower] {
            assert_ne!(status_name(status), "not-swept", "{s:?}");
        }
    }
}

/// Proving the stretches between samples (`--certify`) changes no verdict of
/// the analytic scenarios or of the open-shell family: none of their contacts
/// hides between samples, and the proof finds none that is not there.
#[test]
fn every_analytic_scenario_matches_its_truth_under_certify() {
    kind_matches("defaults", 15, (None, None, true), |_| true);
    kind_matches("open_shells", 6, (None, None, true), |p| !known_defect(p));
}

/// The default step (twice the tolerance) is not a lucky one: sampling eight
/// times finer finds the same contacts.
#[test]
fn every_analytic_scenario_matches_its_truth_with_an_eight_times_finer_step() {
    all_scenarios_match(Some(0.25), None);
}

/// Problems of the open-shell scenario `dir` (`articheck gen open_shells`) against its truth,
/// at the tolerance `tolerance_fraction` of the diagonal (`None`: the default).
fn open_shell(dir: &str, tolerance_fraction: Option<f64>) -> Vec<String> {
    let tmp = tempfile::tempdir().unwrap();
    check_scenario(&open_shell_urdf(tmp.path(), dir), None, tolerance_fraction)
}

/// Writes the open-shell family under `root` and returns scenario `dir`'s URDF.
fn open_shell_urdf(root: &Path, dir: &str) -> std::path::PathBuf {
    let urdfs = articheck::scenario::generate("open_shells", root, 0).unwrap();
    urdfs
        .into_iter()
        .find(|u| u.parent().unwrap().ends_with(dir))
        .unwrap_or_else(|| panic!("no scenario {dir}"))
}

/// Depths the sweep is known to get wrong, each pinned by an ignored test below: every
/// other line of those scenarios' truths (first contacts, statuses, classes, codes, rest
/// pairs) still holds, and is checked here.
const KNOWN_DEPTH_DEFECTS: [&str; 2] = [
    "sheet_door_resting_on_sheet_frame/door_hinge/lower: max_depth",
    "sheet_hinge_offset_through/hinge/upper: max_depth",
];

fn known_defect(problem: &str) -> bool {
    KNOWN_DEPTH_DEFECTS.iter().any(|k| {
        let (at, field) = k.split_once(": ").unwrap();
        problem.starts_with(at)
            && [field, "depth_at_limit", "q_at_max"]
                .iter()
                .any(|f| problem[at.len()..].starts_with(&format!(": {f} ")))
    })
}

fn open_shells_match(tolerance_fraction: Option<f64>) {
    kind_matches("open_shells", 6, (None, tolerance_fraction, false), |p| {
        !known_defect(p)
    });
}

/// The open-shell family under `--depth`: a single-sheet door closing into a frame of
/// single sheets, a door resting on its frame at distance 0, a hinge offset on sheets
/// (graze and pass-through), and a bucket handle through its rim or clear of its wall.
/// Closed forms in `src/scenario/open_shells.rs`, values in each truth.json.
#[test]
fn every_open_shell_scenario_matches_its_truth_under_depth() {
    open_shells_match(None);
}

/// The same at a tolerance of 1e-5 of the diagonal: the door resting on its frame stays a
/// measured rest pair, and no depth moves by more than that tolerance.
#[test]
fn every_open_shell_scenario_matches_its_truth_under_depth_at_a_tolerance_of_1e_5_diagonal() {
    open_shells_match(Some(1e-5));
}

fn assert_whole_truth(dir: &str) {
    assert_no_problems(
        [None, Some(1e-5)]
            .into_iter()
            .flat_map(|t| open_shell(dir, t))
            .collect(),
    );
}

/// Closing inward by Θ = 0.3 rad, the single-sheet door's plane has swept past the
/// carcass's front edge at (W, g) = (0.6, 0.02) m: that edge lies ρ sin(Θ − atan(g/W)),
/// ρ = √(W² + g²), = 0.1582 m behind it. The depth is measured with sides taken just
/// before the first contact, when that edge touches the door, and the door is flat in its
/// own plane: the edge takes the side of its own part (the carcass, behind the door).
/// When a flat part's centroid was required off the plane too, the edge was dropped and
/// the row of samples 1.2 cm behind it read 0.1464.
#[test]
fn a_single_sheet_door_closed_into_its_sheet_frame_is_as_deep_as_the_frame_edge_behind_it() {
    assert_whole_truth("sheet_door_into_sheet_frame");
}

/// The door resting at distance 0 on the carcass's front edges, closed inward by Θ = 0.3:
/// the right sheet's front edge (x = W = 0.6 m), which it rests on, is W sin Θ = 0.1773 m
/// behind the door's plane. The pair touches at rest and is measured by erosion, so its
/// first contact comes once the edge is a tolerance through; its depth takes its sides at
/// rest. Sides taken just before that contact, as for a pair apart at rest, put the edge
/// a hair more than the tolerance on the far side (0.974 mm against 0.945 mm): it counted
/// as having always been there, and the sweep read 0.1646, the sample row 1.3 cm behind.
#[test]
fn a_door_resting_on_its_sheet_frame_closed_inward_is_as_deep_as_the_edge_it_rested_on() {
    assert_whole_truth("sheet_door_resting_on_sheet_frame");
}

/// The 4 cm offset hinge on sheets folded to π/2: the door lies in the plane x = −e,
/// parallel to the wall and e = 4 cm behind it over the wall's extent, so both measures
/// give e there. Faces are looked for 2·graze + tolerance (2.6 cm) past each point, and
/// farther along the profile as the depth found before grows; when the reach stayed put
/// until a depth of half of it was found, the sweep read 0 at the limit (every crossing
/// point 4 cm past) and 0.0380 at its deepest (q = 1.522).
#[test]
fn a_sheet_door_hinged_4_cm_behind_the_wall_is_4_cm_deep_folded_to_the_wall() {
    assert_whole_truth("sheet_hinge_offset_through");
}

/// The flat-sheet door of the refrigerator case without a handle (W sin Θ = 0.1773
/// closed form): 0.1455 while a flat door also gave resting points no side, 0.1646 while
/// the touching pair took its sides just before its first contact.
#[test]
fn a_flat_sheet_door_resting_on_its_frame_closed_inward_is_as_deep_as_the_edge_it_rested_on() {
    let (spec, truth) = articheck::scenario::open_shells::flat_sheet_door_resting_on_sheet_frame();
    let tmp = tempfile::tempdir().unwrap();
    let urdf = spec.write(tmp.path(), &truth).unwrap();
    assert_no_problems(
        [None, Some(1e-5)]
            .into_iter()
            .flat_map(|t| check_scenario(&urdf, None, t))
            .collect(),
    );
}

/// The 4 cm offset sheet hinge: at θ the wall's points just in front of the door's hinge
/// edge are e·tan(θ/2) behind the door's plane (and the edge itself e(1 − cos θ) into the
/// wall), so a sweep that finds every point deeper than a tolerance reports the contact
/// by 2·atan(2·tol/e) (0.078 rad at the default tolerance, leaving a tolerance for the
/// sampling). It reports it at 0.334 rad, when the wall is already e·tan(0.167) = 6.7 mm
/// (8.6 tolerances) behind the door: each side is capped at 1024 points, so the wall is
/// sampled on a 2.6 cm grid, not the step (1.6 mm), and its row nearest the door's plane
/// lies ζ = 1.3 cm above it, a tolerance behind the door once tan θ = (ζ + tol)/e: 0.332.
#[test]
#[ignore = "src/sweep/depth.rs sample_points(): MAX_POINTS spaces the samples of a large sheet centimetres apart, wider than the step, so a sheet rest pair's first contact comes 8.6 tolerances deep (0.334 rad, closed form at most 0.078)"]
fn a_sheet_door_hinged_behind_the_wall_touches_it_once_it_is_a_tolerance_deep() {
    let tmp = tempfile::tempdir().unwrap();
    let urdf = &open_shell_urdf(tmp.path(), "sheet_hinge_offset_through");
    let options = CheckOptions {
        sweep: Some(SweepOptions {
            depth: true,
            ..Default::default()
        }),
        ..Default::default()
    };
    let report = check_file(urdf, &options);
    let sweep = report.sweep.as_ref().unwrap();
    let tol = sweep.sweep_setup.tolerance;
    let truth: Value = serde_json::from_str(
        &std::fs::read_to_string(urdf.parent().unwrap().join("truth.json")).unwrap(),
    )
    .unwrap();
    // The offset is the closed-form depth at the limit.
    let e = truth["joints"]["hinge"]["depth"]["upper"]["max_depth"]
        .as_f64()
        .unwrap();
    let first = sweep.sweeps[0].first_contact.upper.as_ref().unwrap().q;
    let bound = 2.0 * (2.0 * tol / e).atan();
    assert!(
        first <= bound,
        "first contact {first}, closed form at most {bound}"
    );
}

/// A door resting flush against a wall, its hinge axis `e` outside its edge (inside the wall):
/// opening by θ sinks the door's front edge e·(1 − cos θ) into the wall, so the deepest point
/// at the limit π/2 is exactly `e` deep. `--depth` must measure that depth and class it against
/// the graze depth (1 % of the door's diagonal): a 2 mm offset grazes, a 4 cm one passes through.
#[test]
fn a_hinge_axis_offset_into_the_wall_digs_the_door_edge_in_as_deep_as_the_offset() {
    use articheck::scenario::builder::{AssetSpec, Cuboid, JointSpec};
    use articheck::sweep::ContactClass;
    use glam::DVec3;
    let (w, t, h) = (0.8f64, 0.04f64, 1.0f64);
    // The asset's diagonal at rest (wall and door), which the default tolerance scales with.
    let diag = DVec3::new(w + 0.2, h, t + 0.6).length();
    let tmp = tempfile::tempdir().unwrap();
    for (e, class) in [
        (0.002, ContactClass::Graze),
        (0.04, ContactClass::PassesThrough),
    ] {
        let mut spec = AssetSpec {
            name: "offset_hinge".into(),
            ..Default::default()
        };
        // The wall beside the door's hinge edge (x < 0), reaching well in front of it.
        spec.link(
            "wall",
            vec![Cuboid::new(
                DVec3::new(-0.2, 0.0, -0.3),
                DVec3::new(0.0, h, t + 0.3),
            )],
        );
        // The door (x from 0 to w, z from 0 to t) in the frame of its axis at x = −e on its
        // front face; it opens towards +z.
        spec.link(
            "door",
            vec![Cuboid::new(
                DVec3::new(e, 0.0, -t),
                DVec3::new(w + e, h, 0.0),
            )],
        );
        spec.joint(
            JointSpec::new("hinge", "revolute", "wall", "door")
                .at(DVec3::new(-e, 0.0, t))
                .axis(DVec3::new(0.0, -1.0, 0.0))
                .limits(0.0, std::f64::consts::FRAC_PI_2),
        );
        let urdf = spec
            .write(&tmp.path().join(format!("e{e}")), &serde_json::json!({}))
            .unwrap();
        let options = CheckOptions {
            sweep: Some(SweepOptions {
                depth: true,
                ..Default::default()
            }),
            ..Default::default()
        };
        let report = check_file(&urdf, &options);
        let sweep = report.sweep.as_ref().expect("swept");
        let s = sweep.sweeps.iter().find(|s| s.joint == "hinge").unwrap();
        let pen = &s.penetration.as_ref().expect("depth measured").upper;
        let class_got = s.contact_class.as_ref().unwrap().upper;
        assert_eq!(class_got, class, "e = {e}: {pen:?}");
        // The tolerance (5e-4 of the diagonal) is what a contact must exceed; the depth
        // itself is the corner's, sampled on the door's corners.
        let tol = articheck::sweep::DEFAULT_TOLERANCE * diag;
        assert!(
            (pen.max_depth - e).abs() <= tol,
            "e = {e}: max depth {} (tolerance {tol})",
            pen.max_depth
        );
        assert!((pen.depth_at_limit - e).abs() <= tol, "{pen:?}");
        let q_at_max = pen.q_at_max.unwrap();
        assert!(
            (q_at_max - std::f64::consts::FRAC_PI_2).abs() < 1e-6,
            "{q_at_max}"
        );
        // The contact is reported once the edge is deeper than the tolerance, and within
        // another tolerance of it (the resting pair is tested on a copy eroded by the
        // tolerance along the corner's normals, not on the corner itself).
        let first = s.first_contact.upper.as_ref().expect("a contact").q;
        let depth_there = e * (1.0 - first.cos());
        assert!(
            depth_there >= tol * 0.999 && depth_there <= 2.0 * tol,
            "e = {e}: first contact at {first}, {depth_there} deep (tolerance {tol})"
        );
    }
}

/// A drawer (front at z = 0, x from a to a + w) behind a door hinged at x = 0, its back face
/// g in front of the drawer. Closed, the door stops the drawer after g; opened by θ, the
/// door's back face over the drawer's near edge x = a is at z = g + a·tan θ, so the drawer
/// reaches its limit s once θ ≥ atan((s − g) / a). The sweep names the door's joint and finds
/// that angle.
#[test]
fn a_drawer_behind_a_door_opens_once_the_door_is_past_the_closed_form_angle() {
    use articheck::scenario::builder::{AssetSpec, Cuboid, JointSpec};
    use articheck::sweep::Status;
    use glam::DVec3;
    let (a, w, depth, g, s, h) = (0.1, 0.6, 0.5, 0.01, 0.3, 1.0);
    let mut spec = AssetSpec {
        name: "drawer_behind_door".into(),
        ..Default::default()
    };
    spec.link(
        "floor",
        vec![Cuboid::new(
            DVec3::new(-0.5, -0.1, -1.0),
            DVec3::new(1.5, -0.02, 1.5),
        )],
    );
    spec.link(
        "door",
        vec![Cuboid::new(DVec3::ZERO, DVec3::new(1.0, h, 0.04))],
    );
    spec.link(
        "drawer",
        vec![Cuboid::new(
            DVec3::new(a, 0.1, -depth),
            DVec3::new(a + w, h - 0.1, 0.0),
        )],
    );
    spec.joint(
        JointSpec::new("hinge", "revolute", "floor", "door")
            .at(DVec3::new(0.0, 0.0, g))
            .axis(DVec3::new(0.0, -1.0, 0.0))
            .limits(0.0, std::f64::consts::FRAC_PI_2),
    );
    spec.joint(
        JointSpec::new("slide", "prismatic", "floor", "drawer")
            .axis(DVec3::Z)
            .limits(0.0, s),
    );
    let tmp = tempfile::tempdir().unwrap();
    let urdf = spec.write(tmp.path(), &serde_json::json!({})).unwrap();
    let report = check_file(
        &urdf,
        &CheckOptions {
            sweep: Some(SweepOptions::default()),
            ..Default::default()
        },
    );
    let sweeps = &report.sweep.as_ref().expect("swept").sweeps;
    let slide = sweeps.iter().find(|x| x.joint == "slide").unwrap();
    assert_eq!(slide.status.upper, Status::LimitPastContact);
    let first = slide.first_contact.upper.as_ref().unwrap();
    assert!(
        (first.q - g).abs() < 1e-6,
        "the closed door stops it at {}",
        first.q
    );
    let b = slide
        .blocked_by
        .upper
        .as_ref()
        .expect("blocked by the door's joint");
    assert_eq!(b.joint, "hinge");
    let want = ((s - g) / a).atan();
    let got = b.clear_from.expect("some door angle clears it");
    assert!(
        (got - want).abs() < 1e-4,
        "clears from {got}, closed form {want}"
    );
    assert!(slide.blocked_by.lower.is_none());
    // The door is stopped by nothing another joint moves.
    let hinge = sweeps.iter().find(|x| x.joint == "hinge").unwrap();
    assert!(hinge.blocked_by.upper.is_none() && hinge.blocked_by.lower.is_none());
    let c001 = report
        .diagnostics
        .iter()
        .find(|d| d.code == "C001")
        .expect("C001 for the drawer");
    assert!(
        c001.message.contains(&format!("once `hinge` ≥ {got:.4}")),
        "{}",
        c001.message
    );
    // Narrowing the drawer's limit to the closed door is not the only fix: the hint
    // says the limit holds if the door is to be opened first.
    let hint = c001.hint.as_deref().unwrap_or("");
    assert!(
        hint.contains("if `hinge` is meant to be moved out of the way first, the limit is right"),
        "{hint}"
    );
}

/// A 0.2 mm blade on a slide passes a 0.2 mm bar 20.45 mm ahead of it: they
/// overlap over 0.4 mm of travel, less than the 2 mm step of a 1 mm
/// tolerance, and the samples land on either side of the overlap. Samples
/// alone step over it, and say the direction rests on samples
/// (`certified: false`); `certify` proves the stretches between them, and
/// finds the contact inside one at its closed-form value.
#[test]
fn a_blade_thinner_than_the_step_passes_a_bar_unseen_by_samples_and_caught_by_the_proof() {
    use articheck::scenario::builder::{AssetSpec, Cuboid, JointSpec};
    use articheck::sweep::Status;
    use articheck::sweep::proof::GapKind;
    use glam::DVec3;
    let (w, gap) = (2e-4, 20.45e-3);
    let mut spec = AssetSpec {
        name: "blade_and_bar".into(),
        ..Default::default()
    };
    spec.link(
        "frame",
        vec![Cuboid::new(
            DVec3::new(gap, -0.05, 0.045),
            DVec3::new(gap + w, 0.05, 0.055),
        )],
    );
    spec.link(
        "blade",
        vec![Cuboid::new(
            DVec3::new(-w, -0.002, 0.03),
            DVec3::new(0.0, 0.002, 0.07),
        )],
    );
    spec.joint(
        JointSpec::new("slide", "prismatic", "frame", "blade")
            .axis(DVec3::X)
            .limits(0.0, 0.05),
    );
    let tmp = tempfile::tempdir().unwrap();
    let urdf = spec.write(tmp.path(), &serde_json::json!({})).unwrap();
    let sweep = |certify| {
        let report = check_file(
            &urdf,
            &CheckOptions {
                sweep: Some(SweepOptions {
                    tolerance: Some(1e-3),
                    certify,
                    ..SweepOptions::default()
                }),
                ..Default::default()
            },
        );
        let sweeps = report.sweep.expect("swept").sweeps;
        sweeps.into_iter().find(|s| s.joint == "slide").unwrap()
    };
    let sampled = sweep(false);
    assert!(
        sampled.first_contact.upper.is_none(),
        "the premise: samples step over the bar ({:?})",
        sampled.first_contact.upper
    );
    assert!(!sampled.certified.upper);
    let why = sampled.uncertified.upper.as_ref().unwrap();
    assert_eq!(why.reason, GapKind::Sampled);
    assert_eq!(why.links, Some(["blade".to_string(), "frame".to_string()]));
    let proven = sweep(true);
    let first = proven
        .first_contact
        .upper
        .as_ref()
        .expect("the proof finds it");
    assert!(
        (first.q - gap).abs() < 1e-6,
        "the blade meets the bar at {}, closed form {gap}",
        first.q
    );
    assert_eq!(proven.status.upper, Status::LimitPastContact);
    assert!(proven.certified.upper, "{:?}", proven.uncertified.upper);
    assert!(
        proven.certified.lower,
        "nothing to sweep below the reference"
    );
}

/// A direction that runs out of samples says so: `not-swept`, `free` ending
/// where it stopped (not at the end of the search, which it never reached),
/// the warning C010 for that direction, and `sample-limit` as the reason it
/// is not certified. Before, it read `free-past-limit` to the end of its range
/// (info C006): at 1e-6 of the diagonal the cabinet door, which hits its
/// carcass at 1.62 rad, passed a gate as free to 2.5 rad.
#[test]
fn a_direction_out_of_samples_is_not_swept_from_where_it_stopped() {
    use articheck::sweep::Status;
    use articheck::sweep::proof::GapKind;
    let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/hinge_pin/hinge_pin.urdf");
    let report = check_file(
        &urdf,
        &CheckOptions {
            sweep: Some(SweepOptions {
                max_samples: 20,
                ..SweepOptions::default()
            }),
            ..Default::default()
        },
    );
    let s = &report.sweep.as_ref().unwrap().sweeps[0];
    assert_eq!(s.status.upper, Status::NotSwept, "{s:?}");
    let [_, stopped] = s.free.unwrap();
    let [_, end] = s.searched.unwrap();
    let [_, limit] = s.declared.unwrap();
    assert!(
        stopped > s.reference && stopped < limit && limit < end,
        "{s:?}"
    );
    let why = s.uncertified.upper.as_ref().unwrap();
    assert_eq!(why.reason, GapKind::SampleLimit);
    assert_eq!(why.stretch, Some([stopped, end]));
    let c010: Vec<_> = report
        .diagnostics
        .iter()
        .filter(|d| d.code == "C010")
        .collect();
    assert_eq!(c010.len(), 1, "{:?}", report.diagnostics);
    assert!(
        c010[0]
            .message
            .contains("upper: the sweep ran out of samples at q = "),
        "{}",
        c010[0].message
    );
    assert_eq!(c010[0].severity, articheck::diagnostic::Severity::Warning);
    assert!(report.diagnostics.iter().all(|d| d.code != "C006"));
}

/// The joints are swept on rayon's threads, each on a world of its own: what a
/// user gets, sample counts included, must not depend on how many there are.
#[test]
fn every_scenario_reports_the_same_on_one_thread_as_on_three() {
    let dir = tempfile::tempdir().unwrap();
    let mut urdfs = articheck::scenario::generate("defaults", dir.path(), 0).unwrap();
    urdfs.extend(articheck::scenario::generate("open_shells", dir.path(), 0).unwrap());
    for urdf in &urdfs {
        for depth in [false, true] {
            common::assert_same_on_one_and_three_threads(urdf, depth);
        }
    }
}

/// Pins turning about their own axes inside their parents (the arm stand-in of
/// `articheck gen arm`, three links): each pin's vertices go deeper into its
/// parent as it turns, since the parent is not round about the pin, but the pin
/// stays where it was and so does the overlap. Closed form: no contact in
/// either direction of either continuous joint, and both rest pairs measured by
/// vertex depth. Before the overlap was asked to grow into new space, both
/// joints read `limit-past-contact` within 0.03 rad.
#[test]
fn pins_turning_in_their_parents_are_free_all_round() {
    let dir = tempfile::tempdir().unwrap();
    let arm = articheck::scenario::arm::Arm {
        links: 3,
        segments: 48,
    };
    let urdf = arm.write(dir.path()).unwrap();
    let report = check_file(
        &urdf,
        &CheckOptions {
            sweep: Some(SweepOptions::default()),
            ..Default::default()
        },
    );
    let sweep = report.sweep.as_ref().unwrap();
    let measures: Vec<&str> = sweep.rest_contacts.iter().map(|r| r.measure).collect();
    assert_eq!(measures, ["vertex-depth"; 2]);
    assert_eq!(sweep.sweeps.len(), 2);
    for s in &sweep.sweeps {
        assert!(
            s.first_contact.upper.is_none() && s.first_contact.lower.is_none(),
            "{}: {:?}",
            s.joint,
            s.first_contact
        );
    }
    let codes: Vec<&str> = report.diagnostics.iter().map(|d| d.code).collect();
    assert!(!codes.iter().any(|c| c.starts_with('C')), "{codes:?}");
}
