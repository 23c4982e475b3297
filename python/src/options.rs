//! Keyword arguments to library options, checked as the CLI checks its flags.

use articheck::model::LoadOptions;
use articheck::model::package::PackageMap;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::collections::BTreeMap;
use std::path::PathBuf;

/// `packages={"name": "dir"}` is `--package name=dir` (sorted, so runs are reproducible);
/// `ROS_PACKAGE_PATH` is honoured as in the CLI.
pub fn load_options(
    packages: Option<BTreeMap<String, PathBuf>>,
    sandbox: bool,
    asset_root: Option<PathBuf>,
) -> LoadOptions {
    LoadOptions {
        packages: PackageMap::from_env(packages.unwrap_or_default().into_iter().collect()),
        sandbox,
        asset_root,
        ..Default::default()
    }
}

/// A length keyword (`tolerance`, `step`): absent, or positive and finite.
pub fn length(name: &str, value: Option<f64>) -> PyResult<Option<f64>> {
    match value {
        Some(v) if !(v > 0.0 && v.is_finite()) => Err(PyValueError::new_err(format!(
            "{name} must be a positive length in asset units, got {v}"
        ))),
        v => Ok(v),
    }
}

/// A count keyword (`jobs`, `states`, `points`): at least 1.
pub fn count(name: &str, value: usize) -> PyResult<usize> {
    if value == 0 {
        return Err(PyValueError::new_err(format!("{name} must be at least 1")));
    }
    Ok(value)
}

/// One of `choices`, named in the error otherwise.
pub fn choice<'a>(name: &str, value: &str, choices: &[&'a str]) -> PyResult<&'a str> {
    choices
        .iter()
        .copied()
        .find(|c| *c == value)
        .ok_or_else(|| {
            PyValueError::new_err(format!(
                "{name}={value:?}: expected one of {}",
                choices
                    .iter()
                    .map(|c| format!("{c:?}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ))
        })
}
