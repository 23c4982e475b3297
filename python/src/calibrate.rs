//! `calibrate`: `articheck calibrate` as a call, returning the limit changes it made.

use crate::errors::{io_error, load_error, must_exist, unusable};
use crate::options;
use articheck::model::Asset;
use articheck::sweep::{SweepOptions, calibrate as plan};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::collections::BTreeMap;
use std::path::PathBuf;

/// Sweeps `path`, writes the URDF with the corrected limits to `out` (or over `path` with
/// `in_place`) and returns the changes as JSON (`[{joint, bound, old, new, status}]`). With
/// `inertia`, also writes computed `<inertial>` elements at `density` (`calibrate --inertia`).
#[pyfunction]
#[pyo3(signature = (
    path, out = None, *, margin = None, in_place = false, tolerance = None, step = None,
    skip_adjacent = false, packages = None, inertia = false,
    density = articheck::sim::inertial::DEFAULT_DENSITY
))]
#[allow(clippy::too_many_arguments)] // one per CLI flag, as keyword-only Python arguments
pub fn calibrate(
    py: Python<'_>,
    path: PathBuf,
    out: Option<PathBuf>,
    margin: Option<f64>,
    in_place: bool,
    tolerance: Option<f64>,
    step: Option<f64>,
    skip_adjacent: bool,
    packages: Option<BTreeMap<String, PathBuf>>,
    inertia: bool,
    density: f64,
) -> PyResult<String> {
    must_exist(&path)?;
    if !(density.is_finite() && density > 0.0) {
        return Err(PyValueError::new_err(format!(
            "density must be a positive number (kg/m³), got {density}"
        )));
    }
    let out = match (out, in_place) {
        (Some(o), false) => o,
        (None, true) => path.clone(),
        _ => return Err(PyValueError::new_err("give either out or in_place=True")),
    };
    let same_file = match (path.canonicalize(), out.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    };
    if !in_place && same_file {
        return Err(PyValueError::new_err(format!(
            "out={} is the input file: pass in_place=True to overwrite it",
            out.display()
        )));
    }
    if let Some(m) = margin.filter(|m| !(m.is_finite() && *m >= 0.0)) {
        return Err(PyValueError::new_err(format!(
            "margin must be a non-negative number (rad or m), got {m}"
        )));
    }
    let sweep = SweepOptions {
        tolerance: options::length("tolerance", tolerance)?,
        step: options::length("step", step)?,
        skip_adjacent,
        ..Default::default()
    };
    let text = std::fs::read_to_string(&path).map_err(|e| io_error(&path, &e))?;
    let load = options::load_options(packages, false, None);
    enum Outcome {
        Done(Vec<plan::LimitEdit>),
        Unusable(String, String),
        Unwritable(std::io::Error),
    }
    let outcome = py.detach(|| {
        let asset = Asset::from_bytes(&path, text.as_bytes(), &load);
        let (mut patched, edits) = match plan::calibrate_text(&asset, &text, &sweep, margin, false)
        {
            Ok(c) => (c.text, c.edits),
            Err(e) => {
                let (c, m) = unusable(&asset, &e.to_string());
                return Outcome::Unusable(c, m);
            }
        };
        if inertia {
            // From the calibrated text, as the CLI does.
            let calibrated = Asset::from_bytes(&path, patched.as_bytes(), &load);
            match articheck::sim::inertial::write_computed(&calibrated, &patched, density) {
                Ok((text, _)) => patched = text,
                Err(e) => {
                    let (c, m) = unusable(&calibrated, &e.to_string());
                    return Outcome::Unusable(c, m);
                }
            }
        }
        match articheck::fsutil::write_atomic(&out, patched.as_bytes()) {
            Ok(()) => Outcome::Done(edits),
            Err(e) => Outcome::Unwritable(e),
        }
    });
    match outcome {
        Outcome::Done(edits) => Ok(serde_json::to_string(&edits).expect("edits serialise")),
        Outcome::Unusable(code, message) => Err(load_error(py, &code, &message)),
        Outcome::Unwritable(e) => Err(io_error(&out, &e)),
    }
}
