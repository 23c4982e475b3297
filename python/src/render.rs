//! `render`: `articheck render` as a call, returning the picture (and maps) as arrays.

use crate::arrays::array;
use crate::errors::{load_error, must_exist};
use crate::options;
use articheck::model::Asset;
use articheck::render::asset::{Framing, RenderJob, render_asset};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::collections::BTreeMap;
use std::path::PathBuf;

type Pictures<'py> = (
    Bound<'py, PyAny>,
    Option<Bound<'py, PyAny>>,
    Option<Bound<'py, PyAny>>,
);

/// Renders `path` with `joints` over the reference pose; returns the H×W×3 uint8 picture and,
/// when asked, the depth map (H×W float32, metres from the eye along the view axis, 0 where
/// nothing was hit) and the camera-frame normal map (H×W×3 float32).
#[pyfunction]
#[pyo3(signature = (
    path, *, joints = None, camera = Some("iso"), size = (512, 512), frame = "whole", ao = 0,
    depth = false, normals = false, packages = None
))]
#[allow(clippy::too_many_arguments)] // one per CLI flag, as keyword-only Python arguments
pub fn render<'py>(
    py: Python<'py>,
    path: PathBuf,
    joints: Option<BTreeMap<String, f64>>,
    camera: Option<&str>,
    size: (u32, u32),
    frame: &str,
    ao: u32,
    depth: bool,
    normals: bool,
    packages: Option<BTreeMap<String, PathBuf>>,
) -> PyResult<Pictures<'py>> {
    must_exist(&path)?;
    let (width, height) = size;
    if !(1..=16384).contains(&width) || !(1..=16384).contains(&height) {
        return Err(PyValueError::new_err(format!(
            "size {size:?}: width and height must be 1..=16384"
        )));
    }
    let view = camera
        .map(|c| c.parse::<articheck::render::ViewSpec>())
        .transpose()
        .map_err(|e| PyValueError::new_err(format!("camera={camera:?}: {e}")))?;
    let framing: Framing = frame
        .parse()
        .map_err(|e: String| PyValueError::new_err(e))?;
    let job = RenderJob {
        joints: joints.unwrap_or_default().into_iter().collect(),
        width,
        height,
        view,
        framing,
        marks: Vec::new(),
        ao_samples: ao,
    };
    let load = options::load_options(packages, false, None);
    let result = py.detach(|| {
        let asset = Asset::load(&path, &load).map_err(|e| (true, e.to_string()))?;
        let r = render_asset(&asset, &job).map_err(|e| (false, e))?;
        let d = depth.then(|| r.depth().data);
        let n = normals.then(|| {
            r.normals()
                .data
                .iter()
                .flat_map(|v| v.to_array())
                .collect::<Vec<f32>>()
        });
        Ok((r.image.data, d, n))
    });
    let (image, d, n) = match result {
        Ok(x) => x,
        Err((true, message)) => return Err(load_error(py, "E000", &message)),
        // Bad joint names or values, or nothing to draw: the caller's arguments.
        Err((false, message)) => {
            return Err(PyValueError::new_err(format!(
                "{}: {message}",
                path.display()
            )));
        }
    };
    let (h, w) = (height as usize, width as usize);
    Ok((
        array(py, &image, &[h, w, 3])?,
        d.map(|d| array(py, &d, &[h, w])).transpose()?,
        n.map(|n| array(py, &n, &[h, w, 3])).transpose()?,
    ))
}
