//! numpy arrays without the numpy crate: the values are copied once into a `bytearray` that
//! `numpy.frombuffer` wraps (writable, owned by the array).
//!
//! Why not rust-numpy: it enables `std` on num-complex / num-traits, and cargo's feature
//! unification then rebuilds nalgebra, parry and rapier for this crate instead of reusing what
//! `cargo test` built, which would add minutes to every CI run.

use pyo3::prelude::*;
use pyo3::types::PyByteArray;

/// An element type numpy knows by a dtype string.
pub trait Element: Copy {
    const DTYPE: &'static str;
    fn extend_bytes(values: &[Self], out: &mut Vec<u8>);
}

macro_rules! element {
    ($t:ty, $dtype:literal) => {
        impl Element for $t {
            const DTYPE: &'static str = $dtype;
            fn extend_bytes(values: &[Self], out: &mut Vec<u8>) {
                out.reserve(values.len() * size_of::<$t>());
                for v in values {
                    out.extend_from_slice(&v.to_ne_bytes());
                }
            }
        }
    };
}

element!(f64, "=f8");
element!(f32, "=f4");
element!(i64, "=i8");
element!(u8, "|u1");

/// `values` (row-major, `shape.iter().product()` of them) as a numpy array of `shape`.
pub fn array<'py, T: Element>(
    py: Python<'py>,
    values: &[T],
    shape: &[usize],
) -> PyResult<Bound<'py, PyAny>> {
    debug_assert_eq!(values.len(), shape.iter().product::<usize>());
    let mut bytes = Vec::new();
    T::extend_bytes(values, &mut bytes);
    let buffer = PyByteArray::new(py, &bytes);
    let numpy = py.import("numpy")?;
    numpy
        .call_method1("frombuffer", (buffer, T::DTYPE))?
        .call_method1("reshape", (shape.to_vec(),))
}
