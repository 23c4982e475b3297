//! The dynamics stage against closed-form truth (`articheck gen dynamics`).

mod common;

use articheck::model::{Asset, LoadOptions};
use articheck::sim::{self, build::BuildOptions, run};
use serde_json::Value;
use std::path::{Path, PathBuf};

fn scenario(dir: &Path, name: &str) -> (Asset, Value) {
    let root = dir.join("dynamics").join(name);
    let asset = Asset::load(&root.join(format!("{name}.urdf")), &LoadOptions::default()).unwrap();
    let truth: Value =
        serde_json::from_str(&std::fs::read_to_string(root.join("truth.json")).unwrap()).unwrap();
    (asset, truth)
}

fn generated() -> (tempfile::TempDir, PathBuf) {
    let tmp = tempfile::tempdir().unwrap();
    articheck::scenario::generate("dynamics", tmp.path(), 0).unwrap();
    let p = tmp.path().to_path_buf();
    (tmp, p)
}

/// Mean time between upward crossings of `centre`, linearly interpolated.
fn period(samples: &[(f64, f64)], centre: f64) -> f64 {
    let mut ups = Vec::new();
    for w in samples.windows(2) {
        let ((t0, a), (t1, b)) = (w[0], w[1]);
        if a < centre && b >= centre {
            ups.push(t0 + (centre - a) / (b - a) * (t1 - t0));
        }
    }
    assert!(ups.len() >= 2, "fewer than two crossings: {ups:?}");
    (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64
}

fn release_pendulum(asset: &Asset, q: f64, seconds: f64) -> Vec<(f64, f64)> {
    let (mut model, _) = sim::build_at(
        asset,
        1000.0,
        &[("hinge".into(), q)],
        &BuildOptions::default(),
    )
    .unwrap();
    let ji = asset.kinematics.as_ref().unwrap().joint_index["hinge"];
    run::release(&mut model, &[ji], false, seconds, 240.0)
        .column("hinge")
        .unwrap()
}

#[test]
fn compound_pendulum_small_angle_period() {
    let (_tmp, dir) = generated();
    let (asset, truth) = scenario(&dir, "pendulum");
    let eq = truth["equilibrium"].as_f64().unwrap();
    let t0 = truth["period_small_angle"].as_f64().unwrap();
    let q = release_pendulum(&asset, eq + 0.05, 3.5 * t0);
    let got = period(&q, eq);
    let err = (got - t0).abs() / t0;
    eprintln!(
        "small-angle period {got:.5} s, closed form {t0:.5} s, error {:.3} %",
        err * 100.0
    );
    assert!(err < 0.005, "{got} vs {t0}");
}

#[test]
fn compound_pendulum_released_at_ninety_degrees_matches_the_elliptic_integral() {
    let (_tmp, dir) = generated();
    let (asset, truth) = scenario(&dir, "pendulum");
    let eq = truth["equilibrium"].as_f64().unwrap();
    let amp = truth["release_amplitude"].as_f64().unwrap();
    let t = truth["period_at_amplitude"].as_f64().unwrap();
    let q = release_pendulum(&asset, eq + amp, 2.6 * t);
    let got = period(&q, eq);
    let err = (got - t).abs() / t;
    eprintln!(
        "90° period {got:.5} s, elliptic {t:.5} s, error {:.3} %",
        err * 100.0
    );
    assert!(err < 0.01, "{got} vs {t}");
}

#[test]
fn slider_on_a_thirty_degree_incline_accelerates_at_g_sin_30() {
    let (_tmp, dir) = generated();
    let (asset, truth) = scenario(&dir, "incline");
    let want = truth["acceleration"].as_f64().unwrap();
    let (mut model, _) = sim::build_at(&asset, 1000.0, &[], &BuildOptions::default()).unwrap();
    let ji = asset.kinematics.as_ref().unwrap().joint_index["slide"];
    let q = run::release(&mut model, &[ji], false, 0.5, 240.0)
        .column("slide")
        .unwrap();
    // Least squares of q = a t²/2 + b t (b absorbs the integrator's half-step lag).
    let (mut s22, mut s21, mut s11, mut y2, mut y1) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for &(t, v) in &q {
        let (f2, f1) = (t * t / 2.0, t);
        s22 += f2 * f2;
        s21 += f2 * f1;
        s11 += f1 * f1;
        y2 += f2 * v;
        y1 += f1 * v;
    }
    let a = (y2 * s11 - y1 * s21) / (s22 * s11 - s21 * s21);
    let err = (a - want).abs() / want;
    eprintln!(
        "incline acceleration {a:.5} m/s², g sin 30° = {want:.5}, error {:.3} %",
        err * 100.0
    );
    assert!(err < 0.01, "{a} vs {want}");
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

#[test]
fn box_cylinder_and_l_prism_mass_properties_equal_the_closed_form() {
    let (_tmp, dir) = generated();
    for name in ["mass_box", "mass_cylinder", "mass_l_prism", "open_shell"] {
        let (asset, truth) = scenario(&dir, name);
        let masses = sim::inertial::link_masses(&asset, truth["density"].as_f64().unwrap());
        let m = &masses[0];
        assert_eq!(m.source, sim::inertial::Source::Computed, "{name}");
        assert_eq!(
            m.approximate,
            truth["approximate"].as_bool().unwrap(),
            "{name}"
        );
        assert!(
            rel(m.mass, truth["mass"].as_f64().unwrap()) < 1e-9,
            "{name}: {}",
            m.mass
        );
        let scale = truth["mass"].as_f64().unwrap();
        for k in 0..3 {
            let c = truth["com"][k].as_f64().unwrap();
            assert!((m.com[k] - c).abs() < 1e-9, "{name} com: {:?}", m.com);
        }
        let big = (0..3)
            .map(|i| truth["inertia"][i][i].as_f64().unwrap())
            .fold(0.0, f64::max);
        for i in 0..3 {
            for j in 0..3 {
                let want = truth["inertia"][i][j].as_f64().unwrap();
                assert!(
                    (m.inertia[i][j] - want).abs() <= 1e-9 * big,
                    "{name} I[{i}][{j}] = {} vs {want} (mass {scale})",
                    m.inertia[i][j]
                );
            }
        }
    }
}

#[test]
fn two_link_arm_hold_torques_equal_the_closed_form_at_three_poses() {
    let (_tmp, dir) = generated();
    let (asset, truth) = scenario(&dir, "two_link_arm");
    for case in truth["torques"].as_array().unwrap() {
        let pose = vec![
            (
                "shoulder".to_string(),
                case["pose"]["shoulder"].as_f64().unwrap(),
            ),
            ("elbow".to_string(), case["pose"]["elbow"].as_f64().unwrap()),
        ];
        let options = sim::SimOptions {
            pose,
            run_settle: false,
            ..Default::default()
        };
        let d = sim::simulate(&asset, &options, None).unwrap();
        for joint in ["shoulder", "elbow"] {
            let h = d.hold.iter().find(|h| h.joint == joint).unwrap();
            let want = case[joint].as_f64().unwrap();
            assert!(
                (h.required - want).abs() <= 1e-9 * want.abs().max(1.0),
                "{joint}: {} vs {want}",
                h.required
            );
            assert_eq!(h.ok, Some(want.abs() <= h.effort.unwrap()));
        }
        let diags = sim::rules::diagnostics(&asset, &d);
        let elbow_short =
            case["elbow"].as_f64().unwrap().abs() > truth["elbow_effort"].as_f64().unwrap();
        assert_eq!(diags.iter().any(|x| x.code == "D003"), elbow_short);
    }
}

#[test]
fn a_pair_interpenetrating_at_rest_explodes_and_is_named_and_separated_it_settles() {
    let (_tmp, dir) = generated();
    let options = sim::SimOptions {
        settle: sim::settle::SettleOptions {
            duration: 0.5,
            rate: 240.0,
        },
        ..Default::default()
    };
    let (asset, _) = scenario(&dir, "overlap_pair");
    let d = sim::simulate(&asset, &options, None).unwrap();
    let s = d.settle.as_ref().unwrap();
    assert!(s.exploded, "{s:?}");
    assert_eq!(s.pairs.len(), 1);
    assert_eq!(s.pairs[0].links, ["left".to_string(), "right".to_string()]);
    assert!(
        (s.pairs[0].depth - 0.04).abs() < 2e-3,
        "{}",
        s.pairs[0].depth
    );
    let diags = sim::rules::diagnostics(&asset, &d);
    let boom = diags.iter().find(|x| x.code == "D001").expect("D001");
    assert!(
        boom.message.contains("`left` and `right`"),
        "{}",
        boom.message
    );

    let (asset, _) = scenario(&dir, "separated_pair");
    let d = sim::simulate(&asset, &options, None).unwrap();
    let s = d.settle.as_ref().unwrap();
    assert!(!s.exploded && s.pairs.is_empty(), "{s:?}");
    assert!(
        s.peak_speed.linear < 1e-3 && s.max_drift.value < 1e-4,
        "{s:?}"
    );
    assert!(
        sim::rules::diagnostics(&asset, &d)
            .iter()
            .all(|x| x.code != "D001" && x.code != "D002")
    );
}

#[test]
fn the_cli_writes_a_trace_with_a_header_and_one_row_per_step() {
    let (_tmp, dir) = generated();
    let urdf = dir.join("dynamics/pendulum/pendulum.urdf");
    let trace = dir.join("q.csv");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_articheck"))
        .args([
            "simulate",
            urdf.to_str().unwrap(),
            "--release",
            "hinge=1.0",
            "--duration",
            "0.25",
        ])
        .args([
            "--trace",
            trace.to_str().unwrap(),
            "--format",
            "json",
            "--settle-seconds",
            "0.1",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = std::fs::read_to_string(&trace).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "t,hinge");
    assert_eq!(lines.len(), 1 + 61);
    assert!(lines[1].starts_with("0,1"), "{}", lines[1]);
    let doc: Value = serde_json::from_slice(&out.stdout).unwrap();
    let dyn_ = &doc["assets"][0]["dynamics"];
    assert_eq!(doc["schema"], "articheck.report/1");
    for key in [
        "peak_speed",
        "max_drift",
        "energy_growth",
        "exploded",
        "pairs",
    ] {
        assert!(!dyn_["settle"][key].is_null(), "settle.{key}");
    }
    // The whole run's time holds its load and static checks, both measured.
    let t = &doc["assets"][0]["timing_ms"];
    let (load, checks, total) = (
        t["load"].as_f64().unwrap(),
        t["checks"].as_f64().unwrap(),
        t["total"].as_f64().unwrap(),
    );
    assert!(load > 0.0 && checks > 0.0 && load + checks <= total, "{t}");
    let mp = &dyn_["mass_properties"][1];
    assert_eq!(mp["link"], "bob");
    assert_eq!(mp["source"], "declared");
    assert_eq!(mp["inertia"].as_array().unwrap().len(), 3);
}

/// The dynamics flags on `check` act only with `--simulate`: alone they are a usage error that
/// says what to add, not flags that silently do nothing.
#[test]
fn check_refuses_dynamics_flags_without_simulate() {
    let (_tmp, dir) = generated();
    let urdf = dir.join("dynamics/pendulum/pendulum.urdf");
    let check = |extra: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_articheck"))
            .args([
                "check",
                urdf.to_str().unwrap(),
                "--no-sweep",
                "--format",
                "json",
            ])
            .args(extra)
            .output()
            .unwrap()
    };
    let alone = check(&["--floating", "--rate", "120"]);
    let err = String::from_utf8_lossy(&alone.stderr);
    assert_eq!(alone.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--floating, --rate act on the dynamics stage only"),
        "{err}"
    );
    assert!(err.contains("hint: add --simulate"), "{err}");
    let with = check(&["--floating", "--simulate", "--settle-seconds", "0.1"]);
    let doc: Value = serde_json::from_slice(&with.stdout).unwrap();
    assert!(doc["assets"][0]["dynamics"].is_object(), "{doc}");
    // A flag at its default changes nothing, so it is no error.
    assert_eq!(check(&["--rate", "240"]).status.code(), Some(0));
}

/// A block resting in the hollow of a U-shaped part, 2 cm clear of it on every side:
/// the U's single convex hull fills the hollow and swallows the block, so a
/// hull-only build (what a simulator given hulls sees) overlaps at rest; the convex
/// decomposition splits the U into its base and two walls and leaves the block clear.
/// The block hangs from the root through a massless carriage (two prismatic joints),
/// so the pair is not a parent–child pair that simulators leave out.
fn u_with_a_block(dir: &Path) -> Asset {
    use articheck::scenario::builder::{AssetSpec, Cuboid, JointSpec};
    use glam::DVec3;
    let b = |lo: [f64; 3], hi: [f64; 3]| Cuboid::new(DVec3::from(lo), DVec3::from(hi));
    let mut spec = AssetSpec {
        name: "u_block".into(),
        ..Default::default()
    };
    spec.link(
        "cup",
        vec![
            // 1 mm wider than the walls, so no corner of the base is a wall's too:
            // the three boxes then form a closed surface with an exact volume.
            b([-0.001, 0.0, 0.0], [0.301, 0.1, 0.05]),
            b([0.0, 0.0, 0.05], [0.05, 0.1, 0.3]),
            b([0.25, 0.0, 0.05], [0.3, 0.1, 0.3]),
        ],
    );
    spec.link("carriage", vec![]);
    spec.link("block", vec![b([0.07, 0.02, 0.07], [0.23, 0.08, 0.25])]);
    spec.joint(
        JointSpec::new("slide_x", "prismatic", "cup", "carriage")
            .axis(DVec3::X)
            .limits(-0.5, 0.5),
    );
    spec.joint(
        JointSpec::new("slide_z", "prismatic", "carriage", "block")
            .axis(DVec3::Z)
            .limits(-0.5, 0.5),
    );
    let urdf = spec
        .write(&dir.join("u_block"), &serde_json::json!({}))
        .unwrap();
    Asset::load(&urdf, &LoadOptions::default()).unwrap()
}

#[test]
fn a_concave_part_overlaps_its_neighbour_as_a_hull_and_not_as_a_decomposition() {
    let tmp = tempfile::tempdir().unwrap();
    let asset = u_with_a_block(tmp.path());
    let run = |decompose: bool| {
        let mut options = sim::SimOptions {
            settle: sim::settle::SettleOptions {
                duration: 0.5,
                rate: 240.0,
            },
            ..Default::default()
        };
        options.build.decompose.enabled = decompose;
        sim::simulate(&asset, &options, None).unwrap()
    };
    let hull = run(false);
    let cup = hull.colliders.iter().find(|c| c.link == "cup").unwrap();
    assert_eq!((cup.method, cup.colliders), ("convex-hull", 1));
    // Solid 0.3·0.1·0.05 + 2·0.05·0.1·0.25 = 0.004 m³ in a 0.3·0.1·0.3 = 0.009 m³ hull.
    assert!(
        (cup.volume_ratio.unwrap() - 4.0 / 9.0).abs() < 2e-3,
        "{cup:?}"
    );
    // The hull's face across the top of the hollow is 0.1 m from the nearest wall's
    // and 0.25 m above the base: its centre lies 0.1 m from any matter.
    assert!((cup.excess.unwrap() - 0.1).abs() < 0.01, "{cup:?}");
    let s = hull.settle.as_ref().unwrap();
    // Overlapped 8 cm deep, the block is not thrown here (its motors hold it and
    // rapier resolves the hidden overlap gently): the finding is the overlap itself,
    // which a simulator's contact would act on as soon as the block moved.
    let pair = s.pairs.first().expect("the hull swallows the block");
    eprintln!(
        "hull: exploded {} peak {:.3} m/s, energy growth {:.4} J; pair {:?} {:.4} m",
        s.exploded, s.peak_speed.linear, s.energy_growth, pair.links, pair.depth
    );
    assert_eq!(pair.links, ["cup".to_string(), "block".to_string()]);
    assert!(pair.depth > 0.05, "{pair:?}");

    let parts = run(true);
    let cup = parts.colliders.iter().find(|c| c.link == "cup").unwrap();
    assert_eq!(cup.method, "convex-decomposition", "{cup:?}");
    assert!(cup.colliders >= 3, "{cup:?}");
    // Parts are hulls of the surface clipped to their voxels (0.3 / 64 ≈ 4.7 mm), so
    // each may reach a voxel or two into its neighbour's space: measured 0.94 and
    // 7.4 mm, well inside the 2 cm gap.
    assert!(cup.volume_ratio.unwrap() > 0.9, "{cup:?}");
    assert!(cup.hausdorff.unwrap() < 0.012, "{cup:?}");
    let block = parts.colliders.iter().find(|c| c.link == "block").unwrap();
    assert_eq!(block.method, "convex-hull");
    let s = parts.settle.as_ref().unwrap();
    assert!(
        s.pairs.is_empty() && !s.exploded,
        "{:?}",
        (&s.pairs, &s.peak_speed)
    );
    // The only motion is the motor's own sag, g/ω² = 2.5 mm at 10 Hz, reached at
    // about (g/ω)/e ≈ 0.06 m/s.
    assert!(s.peak_speed.linear < 0.1, "{:?}", s.peak_speed);
}

/// Two arms on vertical hinges (gravity does not load them), the second a mimic of
/// the first with multiplier −0.5 and offset 0.1 rad, as a gripper's fingers are.
/// Only the leader's motor is driven; the follower has none and moves through the
/// rapier DoF coupling alone.
#[test]
fn a_mimic_follower_tracks_multiplier_times_the_leader_plus_offset() {
    use articheck::scenario::builder::{AssetSpec, Cuboid, JointSpec};
    use glam::DVec3;
    let tmp = tempfile::tempdir().unwrap();
    let b = |lo: [f64; 3], hi: [f64; 3]| Cuboid::new(DVec3::from(lo), DVec3::from(hi));
    let mut spec = AssetSpec {
        name: "mimic".into(),
        ..Default::default()
    };
    spec.link("base", vec![b([-0.05, -0.05, -0.1], [0.05, 1.05, -0.05])]);
    spec.link(
        "leader_arm",
        vec![b([0.05, -0.02, -0.02], [0.3, 0.02, 0.02])],
    );
    spec.link(
        "follower_arm",
        vec![b([0.05, -0.02, -0.02], [0.3, 0.02, 0.02])],
    );
    spec.joint(
        JointSpec::new("lead", "revolute", "base", "leader_arm")
            .axis(DVec3::Z)
            .limits(-2.0, 2.0),
    );
    spec.joint(
        JointSpec::new("follow", "revolute", "base", "follower_arm")
            .at(DVec3::new(0.0, 1.0, 0.0))
            .axis(DVec3::Z)
            .limits(-2.0, 2.0)
            .mimic("lead", -0.5, 0.1),
    );
    let urdf = spec
        .write(&tmp.path().join("mimic"), &serde_json::json!({}))
        .unwrap();
    let asset = Asset::load(&urdf, &LoadOptions::default()).unwrap();
    let kin = asset.kinematics.as_ref().unwrap();
    let (lead, follow) = (kin.joint_index["lead"], kin.joint_index["follow"]);
    let (mut model, _) = sim::build_at(&asset, 1000.0, &[], &BuildOptions::default()).unwrap();
    assert!(model.joints[follow].as_ref().unwrap().follower);
    let q0 = model.joint_values();
    assert!(
        q0[lead].abs() < 1e-6 && (q0[follow] - 0.1).abs() < 1e-6,
        "{q0:?}"
    );
    for target in [0.8, -1.2] {
        model.set_motor(lead, Some(target), 10.0, 1.0);
        for _ in 0..480 {
            model.world.step();
        }
        let q = model.joint_values();
        let want = -0.5 * q[lead] + 0.1;
        eprintln!(
            "leader {:.5} (target {target}), follower {:.5}, −0.5·q + 0.1 = {want:.5}",
            q[lead], q[follow]
        );
        assert!((q[lead] - target).abs() < 1e-3, "{q:?}");
        assert!((q[follow] - want).abs() < 1e-3, "{q:?} vs {want}");
    }
}

/// A 1 kg point-like bob 0.5 m below a horizontal hinge: lifting it to horizontal
/// (the upper limit, π/2) takes m·g·l = 4.905 N·m at the end. With effort E = m g l / 2
/// the motor, saturated from the start and undamped while saturated, swings the bob
/// up to where its work equals the potential gained, E·q = m g l (1 − cos q), at
/// q* = 1.1092 rad, and back: the reach test says the effort limit stopped it short.
/// With effort 2 m g l it gets there.
fn pendulum_arm(dir: &Path, effort: f64) -> Asset {
    let urdf = format!(
        r#"<robot name="arm"><link name="base"/>
        <link name="arm">
          <inertial><origin xyz="0 0 -0.5"/><mass value="1"/>
            <inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial>
          <collision><origin xyz="0 0 -0.5"/><geometry><box size="0.05 0.05 0.05"/></geometry></collision>
        </link>
        <joint name="shoulder" type="revolute"><parent link="base"/><child link="arm"/>
          <axis xyz="0 1 0"/><limit lower="-0.1" upper="1.5707963267948966" effort="{effort}" velocity="20"/></joint>
        </robot>"#
    );
    let path = dir.join(format!("arm_{effort}.urdf"));
    std::fs::write(&path, urdf).unwrap();
    Asset::load(&path, &LoadOptions::default()).unwrap()
}

#[test]
fn reach_an_arm_too_weak_for_its_weight_stops_short_and_a_strong_one_gets_there() {
    let tmp = tempfile::tempdir().unwrap();
    let mgl = 9.81 * 0.5;
    let options = sim::SimOptions {
        settle: sim::settle::SettleOptions {
            duration: 0.25,
            rate: 240.0,
        },
        reach: Some(Default::default()),
        ..Default::default()
    };
    let upper = |effort: f64| {
        let asset = pendulum_arm(tmp.path(), effort);
        let d = sim::simulate(&asset, &options, None).unwrap();
        assert!(d.reach_skipped.is_none(), "{:?}", d.reach_skipped);
        assert_eq!(d.reach.len(), 2, "{:?}", d.reach);
        let diags = sim::rules::diagnostics(&asset, &d);
        let r = d
            .reach
            .iter()
            .find(|r| r.direction == "upper")
            .unwrap()
            .clone();
        eprintln!("effort {effort}: {r:?}");
        (r, diags)
    };
    let (weak, diags) = upper(0.5 * mgl);
    assert_eq!(
        weak.stopped_by,
        Some(sim::reach::StoppedBy::Effort),
        "{weak:?}"
    );
    // Newton on 0.5 q − 1 + cos q = 0.
    let mut stall = 1.1f64;
    for _ in 0..20 {
        stall -= (0.5 * stall - 1.0 + stall.cos()) / (0.5 - stall.sin());
    }
    assert!(
        (weak.reached - stall).abs() < 5e-3,
        "{} vs {stall}",
        weak.reached
    );
    assert!(weak.time.is_none() && weak.back.abs() < 0.02, "{weak:?}");
    let d010 = diags.iter().find(|x| x.code == "D010").expect("D010");
    assert!(d010.message.contains("effort limit"), "{}", d010.message);

    let (strong, diags) = upper(2.0 * mgl);
    assert_eq!(strong.stopped_by, None, "{strong:?}");
    assert!(
        (strong.reached - std::f64::consts::FRAC_PI_2).abs() <= strong.tolerance,
        "{strong:?}"
    );
    assert!(strong.time.is_some_and(|t| t < 2.0), "{strong:?}");
    assert!(diags.iter().all(|x| x.code != "D010"));
}

/// `calibrate --inertia`'s writer: a link without `<inertial>` gets one inserted, a
/// link with an unusable one (zero mass) gets it replaced, a declared one and an empty
/// link are left alone; the file loads, its inertials are the computed ones to the
/// twelve printed decimals, and every byte outside the written elements is as it was
/// (comments, `<gazebo>`, odd spacing included).
#[test]
fn calibrate_inertia_round_trips_and_changes_nothing_else() {
    let text = r#"<?xml version="1.0"?>
<!-- hand-written; keep me -->
<robot name="cab">
  <link name="base"/>
  <link name="body">
    <collision><origin xyz="0.1 0 0.2" rpy="0 0.3 0"/><geometry><box size="0.4 0.3 0.2"/></geometry></collision>
  </link>
  <link   name="lid" >
      <inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>
      <visual><geometry><cylinder radius="0.05" length="0.3"/></geometry></visual>
  </link>
  <link name="knob">
    <inertial> <origin xyz="0 0 0.01"/><mass value="0.02"/><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial>
    <collision><geometry><sphere radius="0.02"/></geometry></collision>
  </link>
  <joint name="fix" type="fixed"><parent link="base"/><child link="body"/></joint>
  <joint name="hinge" type="revolute"><parent link="body"/><child link="lid"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 1 0"/><limit lower="0" upper="1.5" effort="5" velocity="1"/></joint>
  <joint name="turn" type="continuous"><parent link="lid"/><child link="knob"/><origin xyz="0 0 0.2"/></joint>
  <gazebo reference="lid"><material>Gazebo/Grey</material></gazebo>
</robot>
"#;
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("cab.urdf");
    std::fs::write(&path, text).unwrap();
    let asset = Asset::load(&path, &LoadOptions::default()).unwrap();
    let density = 700.0;
    let computed = sim::inertial::link_masses(&asset, density);
    let (out, edits) = sim::inertial::write_computed(&asset, text, density).unwrap();
    let names: Vec<(&str, bool)> = edits
        .iter()
        .map(|e| (e.link.as_str(), e.replaced))
        .collect();
    assert_eq!(names, [("body", false), ("lid", true)]);

    let written = tmp.path().join("cab_inertia.urdf");
    std::fs::write(&written, &out).unwrap();
    let again = Asset::load(&written, &LoadOptions::default()).unwrap();
    let reread = sim::inertial::link_masses(&again, density);
    for (a, b) in computed.iter().zip(&reread) {
        let edited = edits.iter().any(|e| e.link == a.link);
        if !edited {
            assert_eq!(a.source, b.source, "{}", a.link);
            continue;
        }
        assert_eq!(b.source, sim::inertial::Source::Declared, "{}", a.link);
        let close = |x: f64, y: f64| (x - y).abs() <= 1e-12 + 1e-9 * y.abs();
        assert!(
            close(b.mass, a.mass),
            "{}: {} vs {}",
            a.link,
            b.mass,
            a.mass
        );
        for k in 0..3 {
            assert!(
                close(b.com[k], a.com[k]),
                "{}: {:?} vs {:?}",
                a.link,
                b.com,
                a.com
            );
            for l in 0..3 {
                assert!(
                    close(b.inertia[k][l], a.inertia[k][l]),
                    "{}: {:?} vs {:?}",
                    a.link,
                    b.inertia,
                    a.inertia
                );
            }
        }
    }
    // Every other byte: drop each written element (with the whitespace the writer put
    // after an inserted one) and the replaced zero-mass element (with its own trailing
    // whitespace, which the new element inherits): the rest must be identical.
    let strip = |s: String, start: &str| common::without_elements(s, start, "</inertial>");
    let generated = r#"<inertial><origin xyz=""#;
    let old = r#"<inertial><mass value="0"/>"#;
    assert_eq!(out.matches(generated).count(), 2);
    assert_eq!(strip(out.clone(), generated), strip(text.to_string(), old));
    assert!(
        out.contains("<!-- hand-written; keep me -->") && out.contains("<link   name=\"lid\" >")
    );
}
