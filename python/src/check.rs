//! `check`: the CLI's batch runner, so every asset is checked, hashed, fingerprinted,
//! isolated (a panic becomes a `status: error` report) and serialised exactly as
//! `articheck check --format json` does it.

use crate::errors::must_exist;
use crate::options;
use articheck::batch::{isolate, listing, record::Record, runner};
use articheck::diagnostic::Severity;
use articheck::pipeline::CheckOptions;
use articheck::report::{AssetReport, Gate};
use articheck::sweep::SweepOptions;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Duration;

/// Checks `paths` (files, or directories searched for `*.urdf`) and returns one JSON object
/// per asset, in input order: the `assets[i]` objects of `articheck check --format json`.
#[pyfunction]
#[pyo3(signature = (
    paths, *, sweep = true, tolerance = None, step = None, skip_adjacent = false, depth = false,
    certify = false, jobs = None, deny = None, timeout = None, packages = None, sandbox = false,
    asset_root = None
))]
#[allow(clippy::too_many_arguments)] // one per CLI flag, as keyword-only Python arguments
pub fn check(
    py: Python<'_>,
    paths: Vec<PathBuf>,
    sweep: bool,
    tolerance: Option<f64>,
    step: Option<f64>,
    skip_adjacent: bool,
    depth: bool,
    certify: bool,
    jobs: Option<usize>,
    deny: Option<String>,
    timeout: Option<f64>,
    packages: Option<BTreeMap<String, PathBuf>>,
    sandbox: bool,
    asset_root: Option<PathBuf>,
) -> PyResult<Vec<String>> {
    for p in &paths {
        must_exist(p)?;
    }
    let items = listing::collect(&paths).map_err(PyValueError::new_err)?;
    if items.is_empty() && !paths.is_empty() {
        return Err(PyValueError::new_err(format!(
            "no .urdf files found under {}",
            paths
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    let fail_at = match deny.as_deref() {
        None => Severity::Error,
        Some(d) => {
            options::choice("deny", d, &["warnings"])?;
            Severity::Warning
        }
    };
    let timeout = match timeout {
        None => None,
        Some(t) if t > 0.0 && t.is_finite() => Some(Duration::from_secs_f64(t)),
        Some(t) => {
            return Err(PyValueError::new_err(format!(
                "timeout must be a positive number of seconds, got {t}"
            )));
        }
    };
    let check_options = CheckOptions {
        load: options::load_options(packages, sandbox, asset_root),
        gate: Gate { fail_at },
        sweep: sweep.then_some(SweepOptions {
            tolerance: options::length("tolerance", tolerance)?,
            step: options::length("step", step)?,
            skip_adjacent,
            depth,
            certify,
            ..Default::default()
        }),
        ..Default::default()
    };
    let mut batch = runner::BatchOptions::new(check_options);
    if let Some(j) = jobs {
        batch.jobs = options::count("jobs", j)?;
    }
    batch.timeout = timeout;
    let checker = isolate::default_checker();
    let no_text = |_: &Record, _: Option<&AssetReport>| String::new();
    Ok(py.detach(|| {
        let mut lines = vec![String::new(); items.len()];
        runner::run(&items, &batch, &checker, &no_text, |o| {
            lines[o.index] = o.record.line();
        });
        lines
    }))
}

/// The documentation of a rule (`articheck explain CODE`), by code or name; without a code,
/// one line per rule (`articheck explain`).
#[pyfunction]
#[pyo3(signature = (code = None))]
pub fn explain(code: Option<&str>) -> PyResult<String> {
    let Some(code) = code else {
        return Ok(articheck::rules::all_rules()
            .into_iter()
            .map(|r| {
                format!(
                    "{}  {:<34} {:<8} {}\n",
                    r.code,
                    r.name,
                    r.severity.name(),
                    r.summary
                )
            })
            .collect());
    };
    articheck::rules::find_rule(code)
        .map(|r| r.explain())
        .ok_or_else(|| {
            PyValueError::new_err(format!(
                "no rule `{code}` (articheck.explain() without a code lists them)"
            ))
        })
}
