//! PyO3 bindings of waveglider: conversion, error mapping and GIL release only. The physics
//! lives in `waveglider-sim`; one binding file per core module.

mod config;
mod env;
mod errors;
mod hydrostatics;
mod sea;
mod simulator;
mod state;

use pyo3::prelude::*;

/// The compiled core of the `waveglider` Python package.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<simulator::PySimulator>()?;
    m.add_class::<sea::PySea>()?;
    m.add_class::<env::PyEnv>()?;
    m.add_class::<env::PyBatch>()?;
    m.add_function(wrap_pyfunction!(hydrostatics::hydrostatics, m)?)?;
    m.add_function(wrap_pyfunction!(config::preset_names, m)?)?;
    m.add_function(wrap_pyfunction!(errors::_panic_for_tests, m)?)?;
    m.add_function(wrap_pyfunction!(config::resolve_config, m)?)?;
    m.add_function(wrap_pyfunction!(config::config_ranges, m)?)?;
    m.add("DEFAULT_DT", waveglider_sim::DEFAULT_DT)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
