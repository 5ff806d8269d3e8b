//! Maps the core's typed errors onto the exception classes of `waveglider.errors`.

use pyo3::prelude::*;
use pyo3::types::PyString;
use waveglider_sim::{ConfigError, SimError};

/// Builds `waveglider.errors.<class_name>(message)`.
fn raise(py: Python<'_>, class_name: &str, message: String) -> PyErr {
    let made = py
        .import("waveglider.errors")
        .and_then(|m| m.getattr(class_name))
        .and_then(|cls| cls.call1((PyString::new(py, &message),)));
    match made {
        Ok(exc) => PyErr::from_value(exc),
        Err(e) => e,
    }
}

/// `waveglider.errors.<class_name>(message)` as a `PyErr`.
pub fn raise_class(class_name: &str, message: String) -> PyErr {
    Python::attach(|py| raise(py, class_name, message))
}

/// A configuration error as `waveglider.ConfigError` (a `ValueError`).
pub fn config_error(err: ConfigError) -> PyErr {
    Python::attach(|py| raise(py, "ConfigError", err.to_string()))
}

/// A simulation error: bad input as `waveglider.InvalidInputError` (a `ValueError`), a
/// diverged state as `waveglider.DivergedError` (a `RuntimeError`).
pub fn sim_error(err: SimError) -> PyErr {
    let class = match err {
        SimError::Diverged { .. } => "DivergedError",
        SimError::NotFinite { .. } | SimError::OutOfRange { .. } => "InvalidInputError",
    };
    Python::attach(|py| raise(py, class, err.to_string()))
}

/// Bad input detected in the binding itself (a shape, a missing key).
pub fn invalid_input(message: String) -> PyErr {
    Python::attach(|py| raise(py, "InvalidInputError", message))
}

/// Runs `f`, turning a Rust panic into `waveglider.InternalError` instead of letting it reach
/// the interpreter. The object that panicked should be discarded.
pub fn catch<T>(f: impl FnOnce() -> T) -> PyResult<T> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).map_err(|payload| {
        let message = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".into());
        raise_class(
            "InternalError",
            format!("internal error in the Rust core (please report it): {message}"),
        )
    })
}

/// Panics inside [`catch`], for the tests of the panic boundary.
#[pyfunction]
pub fn _panic_for_tests() -> PyResult<()> {
    catch(|| panic!("deliberate panic for the tests"))
}
