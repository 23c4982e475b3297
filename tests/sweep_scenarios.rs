//! Every analytic sweep scenario against its truth.json: first contacts within
//! 1e-4 rad (or 1e-5 of the asset's diagonal for prismatic joints), the right
//! statuses, the expected diagnostics and none of the forbidden ones.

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
        }
    }
    problems
}

fn all_scenarios_match(step_fraction: Option<f64>, tolerance_fraction: Option<f64>) {
    let dir = tempfile::tempdir().unwrap();
    let urdfs = articheck::scenario::generate("defaults", dir.path(), 0).unwrap();
    assert!(urdfs.len() >= 15, "{urdfs:?}");
    let problems: Vec<String> = urdfs
        .iter()
        .flat_map(|u| check_scenario(u, step_fraction, tolerance_fraction))
        .collect();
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

/// The default step (twice the tolerance) is not a lucky one: sampling eight
/// times finer finds the same contacts.
#[test]
fn every_analytic_scenario_matches_its_truth_with_an_eight_times_finer_step() {
    all_scenarios_match(Some(0.25), None);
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
}
