//! Every stage stays near-linear in the size of the kinematic tree: scene-scale
//! URDFs (generated warehouses, cable and chain models, many objects exported as one
//! robot) have thousands of links, and hostile inputs are cheap to make. Work is
//! counted (`articheck::work`: links and joints visited, tree edges followed, guide
//! columns drawn), not timed, so these hold on any machine; the times are in
//! `benches/check.rs`. Also the per-asset limits (`--max-links`, `--max-triangles`).

use articheck::model::{Limits, LoadOptions};
use articheck::pipeline::{CheckOptions, check_file};
use articheck::scenario::scale;
use articheck::work;
use std::path::Path;

fn check_counted(urdf: &Path, load: LoadOptions) -> (articheck::report::AssetReport, u64) {
    let options = CheckOptions {
        load,
        sweep: None,
        ..Default::default()
    };
    work::counted(|| {
        let report = check_file(urdf, &options);
        // The text report walks the tree too.
        let text = articheck::report::text::render(&report, Default::default(), &|_, _| None);
        assert!(!text.is_empty());
        report
    })
}

fn write(dir: &Path, kind: &str, links: usize) -> std::path::PathBuf {
    scale::write(kind, links, dir).unwrap()
}

/// 10× the links costs at most 15× the counted work (linear would be 10×, N log N
/// 13.3×). The loop and mimic-loop checks followed every link's whole ancestry
/// (cubic in practice: 56 s for a 4,000-link chain before this test existed).
#[test]
fn static_checks_and_text_report_are_near_linear_in_links() {
    let tmp = tempfile::tempdir().unwrap();
    for kind in ["chain", "star"] {
        let small = write(tmp.path(), kind, 1_000);
        let large = write(tmp.path(), kind, 10_000);
        let (rs, ws) = check_counted(&small, LoadOptions::default());
        let (rl, wl) = check_counted(&large, LoadOptions::default());
        assert_eq!(rs.links.len(), 1_000);
        assert_eq!(rl.links.len(), 10_000);
        // Nothing wrong with these trees but their size.
        for r in [&rs, &rl] {
            let errors: Vec<_> = r
                .diagnostics
                .iter()
                .filter(|d| d.severity == articheck::diagnostic::Severity::Error)
                .collect();
            assert!(errors.is_empty(), "{kind}: {errors:#?}");
        }
        assert!(ws >= 1_000, "{kind}: the counter counted nothing ({ws})");
        let ratio = wl as f64 / ws as f64;
        assert!(
            ratio <= 15.0,
            "{kind}: 10× the links took {ratio:.1}× the work ({ws} → {wl} steps)"
        );
    }
}

/// The mimic-loop check once scanned every joint for each step of each chain.
#[test]
fn mimic_chains_are_followed_once() {
    let tmp = tempfile::tempdir().unwrap();
    let mut counts = Vec::new();
    for n in [1_000usize, 10_000] {
        // Every joint but j1 mimics the one before it, and j1 mimics the last.
        let mut text = String::new();
        for line in scale::chain(n).lines() {
            text.push_str(line);
            text.push('\n');
            if let Some(rest) = line.trim_start().strip_prefix("<joint name=\"j") {
                let i: usize = rest[..rest.find('"').unwrap()].parse().unwrap();
                let leader = if i == 1 { n - 1 } else { i - 1 };
                text.push_str(&format!("    <mimic joint=\"j{leader}\"/>\n"));
            }
        }
        let urdf = tmp.path().join(format!("mimic_{n}.urdf"));
        std::fs::write(&urdf, text).unwrap();
        let (report, steps) = check_counted(&urdf, LoadOptions::default());
        let loops: Vec<_> = report
            .diagnostics
            .iter()
            .filter(|d| d.code == "J009")
            .collect();
        assert_eq!(loops.len(), 1, "one loop, reported once: {loops:#?}");
        counts.push(steps);
    }
    let ratio = counts[1] as f64 / counts[0] as f64;
    assert!(
        ratio <= 15.0,
        "10× the joints took {ratio:.1}× the work ({counts:?})"
    );
}

#[test]
fn an_asset_over_max_links_is_refused_before_its_meshes_are_read() {
    let tmp = tempfile::tempdir().unwrap();
    let urdf = write(tmp.path(), "chain", 200);
    let load = LoadOptions {
        limits: Limits {
            max_links: 100,
            ..Limits::default()
        },
        ..Default::default()
    };
    let (report, _) = check_counted(&urdf, load.clone());
    let m012: Vec<_> = report
        .diagnostics
        .iter()
        .filter(|d| d.code == "M012")
        .collect();
    assert_eq!(m012.len(), 1, "{:#?}", report.diagnostics);
    assert!(m012[0].message.contains("200 links") && m012[0].message.contains("--max-links"));
    let asset = articheck::model::Asset::load(&urdf, &load).unwrap();
    assert!(
        asset.geometry.is_empty(),
        "no geometry is read past the limit"
    );
    // At the limit exactly, the asset is checked as usual.
    let at = LoadOptions {
        limits: Limits {
            max_links: 200,
            ..Limits::default()
        },
        ..Default::default()
    };
    let (report, _) = check_counted(&urdf, at);
    assert!(report.diagnostics.iter().all(|d| d.code != "M012"));
}

#[test]
fn reading_stops_once_the_triangles_pass_max_triangles() {
    let tmp = tempfile::tempdir().unwrap();
    // 200 boxes of 12 triangles: 2,400 triangles.
    let urdf = write(tmp.path(), "chain", 200);
    for (max, refused) in [(2_400, false), (2_399, true), (100, true)] {
        let load = LoadOptions {
            limits: Limits {
                max_triangles: max,
                ..Limits::default()
            },
            ..Default::default()
        };
        let options = CheckOptions {
            load: load.clone(),
            ..Default::default()
        };
        let report = check_file(&urdf, &options);
        let m012 = report.diagnostics.iter().find(|d| d.code == "M012");
        assert_eq!(
            m012.is_some(),
            refused,
            "max {max}: {:#?}",
            report.diagnostics
        );
        if refused {
            assert!(
                report.sweep.is_none(),
                "the sweep is skipped over the limit"
            );
            let asset = articheck::model::Asset::load(&urdf, &load).unwrap();
            assert!(asset.geometry.is_empty());
            assert_eq!(asset.over_limit.as_ref().map(|o| o.what), Some("triangles"));
        }
    }
}

/// Pairs the sweep lets through its broad phase plus the narrow-phase tests it ran,
/// summed over every joint; and the wall time of the sweep alone.
fn sweep_counted(urdf: &Path, tolerance: Option<f64>) -> (u64, std::time::Duration) {
    let asset = articheck::model::Asset::load(urdf, &LoadOptions::default()).unwrap();
    let options = articheck::sweep::SweepOptions {
        tolerance,
        ..Default::default()
    };
    let t0 = std::time::Instant::now();
    let report = articheck::sweep::sweep_asset(&asset, &options).unwrap();
    let took = t0.elapsed();
    let joints = asset.kinematics.as_ref().unwrap().joints.len();
    assert_eq!(report.sweeps.len(), joints);
    for s in &report.sweeps {
        // Boxes 2 cm apart, limits of 0.1 rad: nothing touches within them.
        use articheck::sweep::Status;
        for status in [s.status.upper, s.status.lower] {
            assert!(
                matches!(status, Status::Ok | Status::FreePastLimit),
                "{}: {status:?}",
                s.joint
            );
        }
    }
    let work = report
        .sweeps
        .iter()
        .map(|s| (s.pairs + s.pair_tests) as u64)
        .sum();
    (work, took)
}

/// Each joint's moving part was once paired with every static link: cubic in a
/// chain's length (the 200-link chain took 3.4 s, 1,333,300 pairs), quadratic in a
/// star's width. With the broad phase the pairs and tests stay within a constant
/// factor of the links. The star's tolerance is fixed: by default it is a fraction of
/// the asset's size, and a star 10× wider would then have 10× the neighbours within
/// it at rest.
#[test]
fn the_sweep_is_near_linear_on_long_chains_and_wide_stars() {
    let tmp = tempfile::tempdir().unwrap();
    for (kind, n, tolerance) in [("chain", 100, None), ("star", 1_000, Some(1e-3))] {
        let small = write(tmp.path(), kind, n);
        let large = write(tmp.path(), kind, 10 * n);
        let (ws, ts) = sweep_counted(&small, tolerance);
        let (wl, tl) = sweep_counted(&large, tolerance);
        eprintln!(
            "{kind}: {n} links {ws} pairs+tests in {ts:?}; {} links {wl} in {tl:?}",
            10 * n
        );
        assert!(
            ws >= n as u64 / 2,
            "{kind}: the counter counted nothing ({ws})"
        );
        let ratio = wl as f64 / ws as f64;
        assert!(
            ratio <= 15.0,
            "{kind}: 10× the links took {ratio:.1}× the pairs and tests ({ws} → {wl})"
        );
    }
}
