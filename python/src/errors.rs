//! Library failures as Python exceptions: missing files as `FileNotFoundError`, other I/O as
//! `OSError`, bad arguments as `ValueError`, and assets that cannot be used as `LoadError`,
//! whose message starts with the diagnostic code (`articheck explain CODE` says more).

use articheck::diagnostic::Severity;
use articheck::model::Asset;
use pyo3::exceptions::{PyException, PyFileNotFoundError, PyOSError};
use pyo3::prelude::*;
use std::path::Path;

pyo3::create_exception!(
    _articheck,
    LoadError,
    PyException,
    "An asset could not be used. The message starts with the diagnostic code; `.code` holds it."
);

/// `path` could not be opened: `FileNotFoundError` (with `.filename`) when it does not exist.
pub fn io_error(path: &Path, e: &std::io::Error) -> PyErr {
    let name = path.display().to_string();
    let errno = e.raw_os_error().unwrap_or(0);
    match e.kind() {
        std::io::ErrorKind::NotFound => PyFileNotFoundError::new_err((errno, e.to_string(), name)),
        _ => PyOSError::new_err((errno, e.to_string(), name)),
    }
}

/// Fails with [`io_error`] unless `path` exists.
pub fn must_exist(path: &Path) -> PyResult<()> {
    std::fs::metadata(path)
        .map(|_| ())
        .map_err(|e| io_error(path, &e))
}

/// A `LoadError` reading `CODE: message`, with the code also in its `code` attribute.
pub fn load_error(py: Python<'_>, code: &str, message: &str) -> PyErr {
    let err = LoadError::new_err(format!("{code}: {message}"));
    // Setting an attribute on a fresh exception instance cannot fail in practice; if it did,
    // the code is still the message's first word.
    let _ = err.value(py).setattr("code", code);
    err
}

/// Why `asset` cannot be posed or swept: its first error diagnostic (code, message with the
/// location), or E000 when the checks found nothing to blame.
pub fn unusable(asset: &Asset, what: &str) -> (String, String) {
    let errors: Vec<_> = articheck::checks::run_all(asset)
        .into_iter()
        .filter(|d| d.severity == Severity::Error)
        .collect();
    match errors.first() {
        Some(d) => {
            let at = d
                .location
                .as_ref()
                .map(|l| format!(" ({l})"))
                .unwrap_or_default();
            let more = match errors.len() {
                1 => String::new(),
                n => format!(
                    " (+{} more error diagnostic(s); `articheck.check` lists them)",
                    n - 1
                ),
            };
            (
                d.code.to_string(),
                format!(
                    "{}: {what}: {} {}{at}{more}",
                    asset.path.display(),
                    d.name,
                    d.message
                ),
            )
        }
        None => ("E000".into(), format!("{}: {what}", asset.path.display())),
    }
}
