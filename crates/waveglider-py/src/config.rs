//! Python config arguments (None, a preset name, a TOML path, a dict) to a core `Config`, and
//! a `Config` back to a dict.

use std::path::PathBuf;

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use waveglider_sim::{Config, ConfigError, Preset};

use crate::errors::{config_error, invalid_input};

/// Turns the `config` argument into a `Config`.
pub fn config_from_py(config: Option<&Bound<'_, PyAny>>) -> PyResult<Config> {
    let Some(obj) = config else {
        return Ok(Config::default());
    };
    if obj.is_none() {
        return Ok(Config::default());
    }
    if let Ok(dict) = obj.cast::<PyDict>() {
        let mut table = dict_to_table(dict, "")?;
        return Config::from_overrides(&mut table).map_err(config_error);
    }
    if let Ok(name) = obj.extract::<String>() {
        if Preset::NAMES.contains(&name.as_str()) {
            return Ok(Preset::from_name(&name).map_err(config_error)?.config());
        }
        if !name.to_ascii_lowercase().ends_with(".toml") && !PathBuf::from(&name).exists() {
            return Err(config_error(ConfigError::UnknownPreset {
                name,
                known: format!("{} (or a path to a .toml file)", Preset::NAMES.join(", ")),
            }));
        }
    }
    let path: PathBuf = obj.extract().map_err(|_| {
        invalid_input(format!(
            "config: expected None, a preset name, a TOML path or a dict, got {}",
            type_name(obj)
        ))
    })?;
    let text = std::fs::read_to_string(&path).map_err(|e| {
        config_error(ConfigError::Parse {
            message: format!("cannot read {}: {e}", path.display()),
        })
    })?;
    Config::from_toml_str(&text).map_err(config_error)
}

pub fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".into())
}

pub fn dict_to_table(dict: &Bound<'_, PyDict>, prefix: &str) -> PyResult<toml::Table> {
    let mut table = toml::Table::new();
    for (k, v) in dict.iter() {
        let key: String = k.extract().map_err(|_| {
            config_error(ConfigError::InvalidType {
                field: format!("{prefix}<key>"),
                expected: "string keys".into(),
                got: type_name(&k),
            })
        })?;
        let path = format!("{prefix}{key}");
        table.insert(key, py_to_toml(&v, &path)?);
    }
    Ok(table)
}

fn py_to_toml(v: &Bound<'_, PyAny>, path: &str) -> PyResult<toml::Value> {
    // numpy scalars and arrays (np.int64, np.float32, np.bool_, np.str_, ndarray): their
    // Python values (`tolist` gives a scalar for a scalar, nested lists for an array).
    let builtin = v.is_instance_of::<PyBool>()
        || v.is_instance_of::<PyInt>()
        || v.is_instance_of::<PyFloat>()
        || v.is_instance_of::<PyString>();
    if !builtin && v.hasattr("dtype")? && v.hasattr("tolist")? {
        return py_to_toml(&v.call_method0("tolist")?, path);
    }
    if v.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(v.extract()?));
    }
    if v.is_instance_of::<PyInt>() {
        return Ok(toml::Value::Integer(v.extract().map_err(|_| {
            config_error(ConfigError::InvalidType {
                field: path.into(),
                expected: "a 64-bit integer".into(),
                got: "an integer out of range".into(),
            })
        })?));
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(v.extract()?));
    }
    if v.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(v.extract()?));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        return Ok(toml::Value::Table(dict_to_table(d, &format!("{path}."))?));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let mut items = Vec::new();
        for (i, item) in v.try_iter()?.enumerate() {
            items.push(py_to_toml(&item?, &format!("{path}[{i}]"))?);
        }
        return Ok(toml::Value::Array(items));
    }
    // numpy scalars and other numbers.
    if let Ok(f) = v.extract::<f64>() {
        return Ok(toml::Value::Float(f));
    }
    Err(config_error(ConfigError::InvalidType {
        field: path.into(),
        expected: "a number, string, bool, list or dict".into(),
        got: type_name(v),
    }))
}

/// A TOML value as a Python object.
pub fn toml_to_py<'py>(py: Python<'py>, v: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        toml::Value::String(s) => PyString::new(py, s).into_any(),
        toml::Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        toml::Value::Float(f) => PyFloat::new(py, *f).into_any(),
        toml::Value::Boolean(b) => PyBool::new(py, *b).to_owned().into_any(),
        toml::Value::Datetime(d) => PyString::new(py, &d.to_string()).into_any(),
        toml::Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(toml_to_py(py, item)?)?;
            }
            list.into_any()
        }
        toml::Value::Table(t) => table_to_py(py, t)?.into_any(),
    })
}

/// A TOML table as a dict.
pub fn table_to_py<'py>(py: Python<'py>, t: &toml::Table) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in t {
        d.set_item(k, toml_to_py(py, v)?)?;
    }
    Ok(d)
}

/// config_ranges() -> dict
///
/// Every numeric config field (array elements as `name[i]`) with the range the core checks,
/// read from the core's field table (`Config::ranges`):
/// `{"low", "high", "low_inclusive", "integer"}` (the high end is always included).
#[pyfunction]
pub fn config_ranges<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    for (name, range) in Config::ranges() {
        let d = PyDict::new(py);
        d.set_item("low", range.low)?;
        d.set_item("high", range.high)?;
        d.set_item("low_inclusive", !range.low_open)?;
        d.set_item("integer", range.integer)?;
        out.set_item(name, d)?;
    }
    Ok(out)
}

/// The names of the built-in presets.
#[pyfunction]
pub fn preset_names() -> Vec<&'static str> {
    Preset::NAMES.to_vec()
}

/// resolve_config(config=None) -> dict
///
/// The effective parameters for a `config` argument, validated.
#[pyfunction]
#[pyo3(signature = (config=None))]
pub fn resolve_config<'py>(
    py: Python<'py>,
    config: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    table_to_py(py, &config_from_py(config)?.to_table())
}
