//! Every shared real asset through the dynamics stage: no panic, and the report says
//! which links got computed inertia.

mod common;

use articheck::model::{Asset, LoadOptions};
use articheck::sim::{self, inertial::Source};

#[test]
fn every_shared_asset_simulates_without_a_panic_and_names_its_computed_links() {
    let Some(root) = common::shared_assets() else {
        return;
    };
    let urdfs = articheck::pipeline::collect_urdfs(&[root]).unwrap();
    assert!(urdfs.len() >= 20, "{} URDFs", urdfs.len());
    let options = sim::SimOptions {
        settle: sim::settle::SettleOptions {
            duration: 0.25,
            rate: 240.0,
        },
        ..Default::default()
    };
    let mut computed_total = 0;
    for path in &urdfs {
        let asset = Asset::load(path, &LoadOptions::default()).unwrap();
        let d = sim::simulate(&asset, &options, None)
            .unwrap_or_else(|| panic!("{}: no dynamics", path.display()));
        let robot = asset.robot.as_ref().unwrap();
        assert_eq!(d.mass_properties.len(), robot.links.len());
        let diags = sim::rules::diagnostics(&asset, &d);
        for (m, link) in d.mass_properties.iter().zip(&robot.links) {
            let declared = link
                .inertial
                .as_ref()
                .and_then(sim::inertial::declared_props)
                .is_some();
            assert_eq!(
                m.source == Source::Declared,
                declared,
                "{}: {}",
                path.display(),
                m.link
            );
            if m.source == Source::Computed {
                computed_total += 1;
                assert!(
                    m.mass > 0.0 && m.mass.is_finite(),
                    "{}: {}",
                    path.display(),
                    m.link
                );
                let is_root = d.roots.contains(&m.link);
                let named = diags
                    .iter()
                    .any(|x| x.code == "D004" && x.message.contains(&format!("`{}`", m.link)));
                assert_eq!(named, !is_root, "{}: {}", path.display(), m.link);
            }
        }
        let s = d.settle.as_ref().unwrap();
        // Every simulated joint's drift recorded, bounded for the plots.
        assert!(!s.drift.is_empty(), "{}", path.display());
        for series in &s.drift {
            assert!(
                robot.joints.iter().any(|j| j.name == series.joint),
                "{}",
                series.joint
            );
            let p = series.series.points();
            assert!(
                p.len() > 1 && p.len() <= sim::series::Series::MAX_POINTS,
                "{}: {} {}",
                path.display(),
                series.joint,
                p.len()
            );
        }
        serde_json::to_string(&d).unwrap();
    }
    assert!(computed_total > 50, "{computed_total}");
}

/// The shared stapler and HyQ exploded in the settle test while each collision element
/// was one convex hull (the stapler's base hull sat 0.27 m into its arm, HyQ's trunk
/// hull 3.5 cm into both upper legs; neither pair touches in the sweep). With the
/// convex decomposition they settle, 2 s at 240 Hz.
#[test]
fn the_stapler_and_hyq_settle_with_decomposed_colliders() {
    let Some(root) = common::shared_assets() else {
        return;
    };
    for rel in [
        "kitchen-models/103104_stapler/mobility.urdf",
        "example-robot-data/hyq/example-robot-data/robots/hyq_description/robots/hyq_no_sensors.urdf",
    ] {
        let asset = Asset::load(&root.join(rel), &LoadOptions::default()).unwrap();
        let d = sim::simulate(&asset, &sim::SimOptions::default(), None).unwrap();
        let s = d.settle.as_ref().unwrap();
        assert!(!s.exploded && s.pairs.is_empty(), "{rel}: {s:?}");
        assert!(
            d.colliders
                .iter()
                .any(|c| c.method == "convex-decomposition"),
            "{rel}"
        );
        for c in &d.colliders {
            assert!(
                c.hausdorff.is_some_and(f64::is_finite) && c.colliders >= c.elements,
                "{rel}: {c:?}"
            );
        }
    }
}
