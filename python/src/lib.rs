//! articheck's Python extension module, `articheck._articheck`.
//!
//! A thin layer: each function parses its arguments as the CLI does, releases the GIL while
//! the library works (`Python::detach`), and hands back plain values. Reports come back as
//! the JSON text the CLI writes for the same asset (so the Python `Report.to_dict()` equals
//! the CLI's report by construction); geometry and pictures come back as numpy arrays.
//! The public, documented API is the Python package around this module (`articheck/`).

mod arrays;
mod asset;
mod calibrate;
mod check;
mod compare;
mod errors;
mod options;
mod render;

use pyo3::prelude::*;

#[pymodule]
fn _articheck(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("LoadError", m.py().get_type::<errors::LoadError>())?;
    m.add_function(wrap_pyfunction!(check::check, m)?)?;
    m.add_function(wrap_pyfunction!(check::explain, m)?)?;
    m.add_function(wrap_pyfunction!(calibrate::calibrate, m)?)?;
    m.add_function(wrap_pyfunction!(compare::compare, m)?)?;
    m.add_function(wrap_pyfunction!(asset::load, m)?)?;
    m.add_function(wrap_pyfunction!(render::render, m)?)?;
    m.add_class::<asset::NativeAsset>()?;
    Ok(())
}
