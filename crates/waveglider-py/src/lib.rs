//! PyO3 bindings of waveglider: conversion, error mapping and GIL release only. The physics
//! lives in `waveglider-sim`; one binding file per core module.

mod args;
mod config;
mod env;
mod errors;
mod hydrostatics;
mod mlp;
mod sea;
mod simulator;
mod state;
mod tethered;
mod trig;

use pyo3::prelude::*;

/// The compiled core of the `waveglider` Python package.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    m.add_class::<simulator::PySimulator>()?;
    m.add_class::<sea::PySea>()?;
    m.add_class::<env::PyEnv>()?;
    m.add_class::<env::PyBatch>()?;
    m.add_class::<mlp::PyMlp>()?;
    m.add_class::<tethered::PyTethered>()?;
    m.add_function(wrap_pyfunction!(trig::atan2, m)?)?;
    m.add_function(wrap_pyfunction!(trig::sin_cos, m)?)?;
    m.add_function(wrap_pyfunction!(hydrostatics::hydrostatics, m)?)?;
    m.add_function(wrap_pyfunction!(config::preset_names, m)?)?;
    m.add_function(wrap_pyfunction!(errors::_panic_for_tests, m)?)?;
    m.add_function(wrap_pyfunction!(config::resolve_config, m)?)?;
    m.add_function(wrap_pyfunction!(config::config_ranges, m)?)?;
    m.add_function(wrap_pyfunction!(env::spec, m)?)?;
    m.add_function(wrap_pyfunction!(env::env_ids, m)?)?;
    m.add("DEFAULT_DT", waveglider_sim::DEFAULT_DT)?;
    let envelope = pyo3::types::PyDict::new(m.py());
    for (name, value) in waveglider_sim::state::envelope::BOUNDS {
        envelope.set_item(name, value)?;
    }
    m.add("ENVELOPE", envelope)?;
    m.add("MAX_ENVS", waveglider_env::batch::MAX_ENVS)?;
    m.add("MAX_SAMPLES", waveglider_sim::record::MAX_SAMPLES)?;
    m.add("MAX_STEPS_PER_CALL", simulator::MAX_STEPS_PER_CALL)?;
    m.add(
        "BYTES_PER_ENV",
        <waveglider_env::batch::Batch>::bytes_per_env(),
    )?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
