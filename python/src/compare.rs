//! `compare`: `articheck compare --format json` as a call.

use crate::errors::{load_error, must_exist};
use crate::options;
use articheck::compare::{Align, CompareOptions, Normalize, batch, compare_assets, report};
use articheck::model::Asset;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::collections::BTreeMap;
use std::path::PathBuf;

/// The point clouds of each protocol state, `(pred, gt)` float32 arrays of shape (N, 3).
type Clouds<'py> = Vec<(Bound<'py, PyAny>, Bound<'py, PyAny>)>;

/// Compares `pred` with `gt` (two URDFs, or two directories paired by relative path) and
/// returns the CLI's JSON (`articheck.compare/1`, or `articheck.compare-batch/1`), and with
/// `point_clouds` the sampled whole-asset points of each protocol state.
#[pyfunction]
#[pyo3(signature = (
    pred, gt, *, states = 6, points = 100_000, part_points = None, threshold = 0.05,
    align = "none", normalize = "gt", seed = 0, packages = None, point_clouds = false
))]
#[allow(clippy::too_many_arguments)] // one per CLI flag, as keyword-only Python arguments
pub fn compare<'py>(
    py: Python<'py>,
    pred: PathBuf,
    gt: PathBuf,
    states: usize,
    points: usize,
    part_points: Option<usize>,
    threshold: f64,
    align: &str,
    normalize: &str,
    seed: u64,
    packages: Option<BTreeMap<String, PathBuf>>,
    point_clouds: bool,
) -> PyResult<(String, Option<Clouds<'py>>)> {
    must_exist(&pred)?;
    must_exist(&gt)?;
    let options = CompareOptions {
        states: options::count("states", states)?,
        points: options::count("points", points)?,
        part_points: options::count("part_points", part_points.unwrap_or(points.min(20_000)))?,
        threshold: match threshold {
            t if t.is_finite() && t > 0.0 => t,
            t => {
                return Err(PyValueError::new_err(format!(
                    "threshold must be a positive number, got {t}"
                )));
            }
        },
        align: match options::choice("align", align, &["none", "rigid"])? {
            "rigid" => Align::Rigid,
            _ => Align::None,
        },
        normalize: match options::choice("normalize", normalize, &["gt", "per-asset", "none"])? {
            "gt" => Normalize::Gt,
            "per-asset" => Normalize::PerAsset,
            _ => Normalize::None,
        },
        seed,
        keep_points: point_clouds,
    };
    if point_clouds && (pred.is_dir() || gt.is_dir()) {
        return Err(PyValueError::new_err(
            "point_clouds=True needs two URDF files, not directories",
        ));
    }
    let load = options::load_options(packages, false, None);
    type Kept = Vec<[Vec<glam::Vec3>; 2]>;
    let result = py.detach(|| -> Result<(serde_json::Value, Kept), (String, String)> {
        match (pred.is_dir(), gt.is_dir()) {
            (true, true) => batch::compare_dirs(&pred, &gt, &load, &options)
                .map(|b| (batch::to_json(&b, &options), Vec::new()))
                .map_err(|e| ("E000".into(), e.to_string())),
            (false, false) => {
                let read = |p: &PathBuf| {
                    Asset::load(p, &load).map_err(|e| ("E000".to_string(), e.to_string()))
                };
                let (a, b) = (read(&pred)?, read(&gt)?);
                compare_assets(&a, &b, &options)
                    .map(|mut c| {
                        let kept = c.states.iter_mut().filter_map(|s| s.points.take()).collect();
                        (report::to_json(&c, &pred, &gt), kept)
                    })
                    .map_err(|e| {
                        (
                            "E000".into(),
                            format!(
                                "cannot compare {} with {}: {e} (articheck.check diagnoses an asset)",
                                pred.display(),
                                gt.display()
                            ),
                        )
                    })
            }
            _ => Err((
                String::new(),
                "pred and gt must both be URDF files or both be directories".into(),
            )),
        }
    });
    match result {
        Ok((v, kept)) => {
            let clouds = point_clouds
                .then(|| {
                    kept.iter()
                        .map(|[p, g]| Ok((cloud(py, p)?, cloud(py, g)?)))
                        .collect::<PyResult<Clouds<'py>>>()
                })
                .transpose()?;
            Ok((v.to_string(), clouds))
        }
        Err((code, message)) if code.is_empty() => Err(PyValueError::new_err(message)),
        Err((code, message)) => Err(load_error(py, &code, &message)),
    }
}

fn cloud<'py>(py: Python<'py>, points: &[glam::Vec3]) -> PyResult<Bound<'py, PyAny>> {
    let flat: Vec<f32> = points.iter().flat_map(|p| p.to_array()).collect();
    crate::arrays::array(py, &flat, &[points.len(), 3])
}
