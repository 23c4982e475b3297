//! One asset from path to report: load, diagnose, (sweep), report.

use crate::checks;
use crate::model::{Asset, LoadOptions};
use crate::report::{AssetReport, Gate, Timing};
use crate::sweep::{self, SweepOptions};
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Clone, Debug, Default)]
pub struct CheckOptions {
    pub load: LoadOptions,
    pub gate: Gate,
    /// `None` skips the collision sweep (`--no-sweep`).
    pub sweep: Option<SweepOptions>,
    /// Thresholds and view of the axis snap's measurements (`joints[].alignment`).
    pub snap: crate::snap::SnapOptions,
    /// `Some` runs the dynamics stage (`--simulate`).
    pub simulate: Option<crate::sim::SimOptions>,
}

/// Checks one URDF. Never fails: an unreadable file becomes an `error` report.
pub fn check_file(path: &Path, options: &CheckOptions) -> AssetReport {
    check_file_keep(path, options).0
}

/// [`check_file`], also handing back the loaded asset (for pictures); `None` when the file
/// could not be read.
pub fn check_file_keep(path: &Path, options: &CheckOptions) -> (AssetReport, Option<Asset>) {
    let t0 = Instant::now();
    let asset = match Asset::load(path, &options.load) {
        Ok(a) => a,
        Err(e) => {
            let r = AssetReport::error(
                path.to_path_buf(),
                format!("cannot read the URDF: {}", e.reason),
            );
            return (r, None);
        }
    };
    let t_load = t0.elapsed();
    // The static checks and the snap need nothing of the sweep: they run beside it, on
    // the cores its serial setup leaves idle. Each stage's time is its own.
    let ((mut diagnostics, alignments, t_checks), (sweep, t_sweep)) = rayon::join(
        || {
            let t = Instant::now();
            let diagnostics = checks::run_all(&asset);
            // Measured with the sweep only: each joint's moving part is its whole
            // subtree, so on long chains this is quadratic, and `--no-sweep` promises
            // the linear static checks (tests/scale.rs).
            let alignments = match &options.sweep {
                Some(_) => crate::snap::align_asset(&asset, &options.snap),
                None => Vec::new(),
            };
            (diagnostics, alignments, t.elapsed())
        },
        || {
            let t = Instant::now();
            let sweep = options
                .sweep
                .as_ref()
                .filter(|_| asset.over_limit.is_none())
                .and_then(|o| sweep::sweep_asset(&asset, o));
            (sweep, t.elapsed())
        },
    );
    let t_rules = Instant::now();
    if let Some(s) = &sweep {
        diagnostics.extend(sweep::rules::diagnostics(&asset, s));
    }
    diagnostics.extend(crate::snap::rules::diagnostics(
        &asset,
        &alignments,
        sweep.as_ref(),
        &options.snap,
    ));
    let t_sweep = t_sweep + t_rules.elapsed();
    let dynamics = options.simulate.as_ref().and_then(|o| {
        let facts = sweep.as_ref().map(|s| crate::sim::SweepFacts {
            rest_contacts: s.rest_contacts.iter().map(|r| r.links.clone()).collect(),
            free: s
                .sweeps
                .iter()
                .filter_map(|j| Some((j.joint.clone(), j.free?)))
                .collect(),
        });
        crate::sim::simulate(&asset, o, facts.as_ref())
    });
    if let Some(d) = &dynamics {
        diagnostics.extend(crate::sim::rules::diagnostics(&asset, d));
    }
    let timing = Timing {
        load: ms(t_load),
        checks: ms(t_checks),
        sweep: ms(t_sweep),
        total: ms(t0.elapsed()),
    };
    let mut report = AssetReport::new(&asset, diagnostics, options.gate, timing);
    report.sweep = sweep;
    for a in alignments {
        if let Some(j) = report.joints.get_mut(a.joint_index) {
            j.alignment = Some(a);
        }
    }
    report.dynamics = dynamics;
    (report, Some(asset))
}

pub(crate) fn ms(d: std::time::Duration) -> f64 {
    (d.as_secs_f64() * 1e6).round() / 1e3
}

/// Expands the command line's paths: files as given, directories searched
/// recursively for `*.urdf` (any case), sorted so reports are reproducible.
/// Symlinked directories are not followed, so links cannot loop.
pub fn collect_urdfs(paths: &[PathBuf]) -> Result<Vec<PathBuf>, String> {
    let mut out = Vec::new();
    for p in paths {
        let meta = std::fs::metadata(p).map_err(|e| format!("{}: {e}", p.display()))?;
        if meta.is_dir() {
            let before = out.len();
            walk(p, &mut out);
            out[before..].sort();
        } else {
            out.push(p.clone());
        }
    }
    Ok(out)
}

fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let Ok(ft) = e.file_type() else { continue };
        let path = e.path();
        if ft.is_dir() {
            walk(&path, out);
        } else if path
            .extension()
            .is_some_and(|x| x.eq_ignore_ascii_case("urdf"))
        {
            out.push(path);
        }
    }
}
