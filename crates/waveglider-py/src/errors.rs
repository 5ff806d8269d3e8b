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
