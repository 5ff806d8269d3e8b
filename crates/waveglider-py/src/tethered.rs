//! `waveglider.TetheredSimulator`: the tethered glider (float, umbilical, winged sub) with
//! numpy outputs, the GIL released while it steps.

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use waveglider_sim::vehicle::tethered::{
    Command, DEFAULT_TETHERED_DT, ROWS, TetheredParams, TetheredSimulator, WaterSampling,
};

use crate::args::{busy, interruptible, optional_integer, real, reals};
use crate::config::{config_from_py, type_name};
use crate::errors::{catch, config_error, invalid_input, sim_error};
use crate::simulator::MAX_STEPS_PER_CALL;

/// The tethered glider's simulator (see `waveglider/_core.pyi`).
#[pyclass(name = "TetheredSimulator", module = "waveglider._core")]
pub struct PyTethered {
    inner: TetheredSimulator,
}

/// `params` (a dict of the table's keys) over `preset`.
fn params_from_py(preset: &str, params: Option<&Bound<'_, PyAny>>) -> PyResult<TetheredParams> {
    let mut out = TetheredParams::preset(preset).map_err(config_error)?;
    let Some(obj) = params.filter(|o| !o.is_none()) else {
        return Ok(out);
    };
    let dict = obj.cast::<PyDict>().map_err(|_| {
        invalid_input(format!(
            "params: expected None or a dict of the table's keys, got {}",
            type_name(obj)
        ))
    })?;
    for (k, v) in dict.iter() {
        let key: String = k.extract().map_err(|_| {
            invalid_input(format!("params: expected str keys, got {}", type_name(&k)))
        })?;
        let value = real(&format!("params[{key:?}]"), &v)?;
        out.set(&key, value).map_err(config_error)?;
    }
    out.validate().map_err(config_error)?;
    Ok(out)
}

fn table_row<'py>(
    py: Python<'py>,
    row: &waveglider_sim::vehicle::tethered::Row,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("key", row.key)?;
    d.set_item("symbol", row.symbol)?;
    d.set_item("unit", row.unit)?;
    d.set_item("what", row.what)?;
    d.set_item("default", row.default)?;
    d.set_item("range", (row.range.0, row.range.1))?;
    d.set_item("source", row.source)?;
    Ok(d)
}

#[pymethods]
impl PyTethered {
    #[new]
    #[pyo3(signature = (params=None, preset="sv2", sea=None, dt=None, water="points"))]
    fn new(
        params: Option<&Bound<'_, PyAny>>,
        preset: &str,
        sea: Option<&Bound<'_, PyAny>>,
        dt: Option<&Bound<'_, PyAny>>,
        water: &str,
    ) -> PyResult<Self> {
        let water = WaterSampling::from_name(water).ok_or_else(|| {
            invalid_input(format!(
                "water: expected one of {}, got {water:?}",
                WaterSampling::NAMES.map(|n| format!("{n:?}")).join(", ")
            ))
        })?;
        let params = params_from_py(preset, params)?;
        let config = config_from_py(sea)?;
        let dt = match dt.filter(|o| !o.is_none()) {
            Some(d) => real("dt", d)?,
            None => DEFAULT_TETHERED_DT,
        };
        let inner = catch(|| {
            let mut sim = TetheredSimulator::new(params, config.sea, config.current, dt)?;
            sim.set_water(water)?;
            Ok(sim)
        })?
        .map_err(config_error)?;
        Ok(PyTethered { inner })
    }

    /// The parameter table: one dict per row (key, symbol, unit, what, default, range, source).
    #[staticmethod]
    fn table(py: Python<'_>) -> PyResult<Bound<'_, PyList>> {
        let rows = ROWS
            .iter()
            .map(|r| table_row(py, r))
            .collect::<PyResult<Vec<_>>>()?;
        PyList::new(py, rows)
    }

    /// Where the derivative reads the water: `"points"` or `"local"`.
    #[getter]
    fn water(&self) -> &'static str {
        self.inner.water().name()
    }

    /// The parameters in use, by key.
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let p = &self.inner.physics().params;
        for row in ROWS {
            d.set_item(row.key, p.get(row.key).expect("every row has a field"))?;
        }
        Ok(d)
    }

    #[pyo3(signature = (n=None, limits=None, thrust=None, rudder=None))]
    fn step(
        slf: &Bound<'_, Self>,
        py: Python<'_>,
        n: Option<&Bound<'_, PyAny>>,
        limits: Option<&Bound<'_, PyAny>>,
        thrust: Option<&Bound<'_, PyAny>>,
        rudder: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let n = optional_integer("n", n, 0, MAX_STEPS_PER_CALL)?.unwrap_or(1) as usize;
        let mut this = slf
            .try_borrow_mut()
            .map_err(|_| busy("TetheredSimulator"))?;
        let held = this.inner.command();
        let command = Command {
            limits: match limits.filter(|o| !o.is_none()) {
                Some(l) => reals::<2>("limits", l)?,
                None => held.limits,
            },
            thrust: match thrust.filter(|o| !o.is_none()) {
                Some(t) => real("thrust", t)?,
                None => 0.0,
            },
            rudder: match rudder.filter(|o| !o.is_none()) {
                Some(r) => real("rudder", r)?,
                None => held.rudder,
            },
        };
        this.inner.set_command(command).map_err(sim_error)?;
        let inner = &mut this.inner;
        interruptible(py, || inner.step(n))
    }

    #[getter]
    fn time(&self) -> f64 {
        self.inner.time()
    }

    #[getter]
    fn dt(&self) -> f64 {
        self.inner.dt()
    }

    /// The float's position (NED, m).
    fn float_position<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.float_position().as_slice())
    }

    /// The float's velocity over ground (NED, m/s).
    fn float_velocity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.float_velocity().as_slice())
    }

    /// The sub's position (NED, m).
    fn sub_position<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.sub_position().as_slice())
    }

    /// The float's heading (rad, from north toward east).
    fn heading(&self) -> f64 {
        self.inner.heading()
    }

    /// The active wing pairs' angles (rad).
    fn wing_angles<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let pairs = self.inner.physics().pairs;
        PyArray1::from_slice(py, &self.inner.wing_angles()[..pairs])
    }

    /// The umbilical's tension now (N).
    fn tension(&self) -> PyResult<f64> {
        catch(|| self.inner.tension())
    }

    /// The wing pairs' hydrodynamic force along the sub's axis now (N).
    fn wing_thrust(&self) -> PyResult<f64> {
        catch(|| self.inner.outputs().wing_thrust)
    }

    /// The thruster's energy so far (J).
    fn thruster_energy(&self) -> f64 {
        self.inner.thruster_energy()
    }

    /// The mechanical energy in calm water (J).
    fn calm_energy(&self) -> f64 {
        self.inner.calm_energy()
    }

    /// The integrated coordinates (the core's layout, docs/model.md §8).
    fn coordinates<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.coordinates().as_slice())
    }

    fn __repr__(&self) -> String {
        format!(
            "TetheredSimulator(t={:.3} s, dt={} s, pairs={})",
            self.inner.time(),
            self.inner.dt(),
            self.inner.physics().pairs
        )
    }
}
