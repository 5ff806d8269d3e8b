//! `waveglider._core.Sea`: the core's sea, sampled over flat numpy arrays with the GIL
//! released (the Python `waveglider.Sea` broadcasts and reshapes around it).

use nalgebra::Vector3;
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use waveglider_sim::Sea;

use crate::config::{config_from_py, toml_to_py};
use crate::errors::{config_error, invalid_input};

/// A sea and its current (see `waveglider/sea.py` for the documentation).
#[pyclass(name = "Sea", module = "waveglider._core", frozen)]
pub struct PySea {
    inner: Sea,
}

impl PySea {
    /// Wraps a core sea.
    pub fn from_core(inner: Sea) -> Self {
        PySea { inner }
    }
}

fn slices<'a, const N: usize>(
    names: [&str; N],
    arrays: &'a [PyReadonlyArray1<'_, f64>; N],
) -> PyResult<[&'a [f64]; N]> {
    let mut out: [&[f64]; N] = [&[]; N];
    for (i, a) in arrays.iter().enumerate() {
        out[i] = a
            .as_slice()
            .map_err(|_| invalid_input(format!("{}: expected a contiguous array", names[i])))?;
        if out[i].len() != out[0].len() {
            return Err(invalid_input(format!(
                "{}: expected length {} (like {}), got {}",
                names[i],
                out[0].len(),
                names[0],
                out[i].len()
            )));
        }
    }
    Ok(out)
}

#[pymethods]
impl PySea {
    #[new]
    #[pyo3(signature = (config=None))]
    fn new(config: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let cfg = config_from_py(config)?;
        let inner = Sea::new(&cfg.sea, &cfg.current).map_err(config_error)?;
        Ok(PySea { inner })
    }

    /// Surface heights h(x, y, t) (m, NED) over equal-length 1-D arrays.
    fn elevation<'py>(
        &self,
        py: Python<'py>,
        x: PyReadonlyArray1<'py, f64>,
        y: PyReadonlyArray1<'py, f64>,
        t: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let arrays = [x, y, t];
        let [x, y, t] = slices(["x", "y", "t"], &arrays)?;
        let sea = &self.inner;
        let out = py.detach(|| {
            (0..x.len())
                .map(|i| sea.height(x[i], y[i], t[i]))
                .collect::<Vec<f64>>()
        });
        Ok(PyArray1::from_vec(py, out))
    }

    /// Water velocities (m/s, inertial NED, current included) at (x, y, z, t), shape (n, 3).
    fn velocity<'py>(
        &self,
        py: Python<'py>,
        x: PyReadonlyArray1<'py, f64>,
        y: PyReadonlyArray1<'py, f64>,
        z: PyReadonlyArray1<'py, f64>,
        t: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let arrays = [x, y, z, t];
        let [x, y, z, t] = slices(["x", "y", "z", "t"], &arrays)?;
        let sea = &self.inner;
        let n = x.len();
        let flat = py.detach(|| {
            let mut out = Vec::with_capacity(3 * n);
            for i in 0..n {
                let v = sea.sample(&Vector3::new(x[i], y[i], z[i]), t[i]).velocity;
                out.extend_from_slice(&[v.x, v.y, v.z]);
            }
            out
        });
        PyArray1::from_vec(py, flat).reshape([n, 3])
    }

    /// The components of a spectral sea (empty arrays for a regular one).
    #[getter]
    fn components<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let c = self.inner.components();
        let d = PyDict::new(py);
        for (name, column) in [
            ("frequency", &c.frequency),
            ("wavenumber", &c.wavenumber),
            ("direction", &c.direction),
            ("amplitude", &c.amplitude),
            ("phase", &c.phase),
        ] {
            d.set_item(name, PyArray1::from_slice(py, column))?;
        }
        Ok(d)
    }

    /// {"sea": {...}, "current": {...}}: the parameters this sea was built from.
    #[getter]
    fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let sea = toml::Value::try_from(self.inner.params())
            .map_err(|e| invalid_input(format!("sea: {e}")))?;
        let current = toml::Value::try_from(self.inner.current_params())
            .map_err(|e| invalid_input(format!("current: {e}")))?;
        d.set_item("sea", toml_to_py(py, &sea)?)?;
        d.set_item("current", toml_to_py(py, &current)?)?;
        Ok(d)
    }

    /// The current's velocity (m/s, inertial NED).
    #[getter]
    fn current(&self) -> (f64, f64, f64) {
        let v = self.inner.current().velocity;
        (v.x, v.y, v.z)
    }

    /// "regular", "jonswap" or "pierson_moskowitz".
    #[getter]
    fn kind(&self) -> &'static str {
        self.inner.kind().as_str()
    }
}
