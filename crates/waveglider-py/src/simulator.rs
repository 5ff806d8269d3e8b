//! `waveglider.Simulator`: the core simulator with numpy outputs, the GIL released while it
//! steps.

use std::f64::consts::PI;

use nalgebra::{Vector3, Vector6};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use waveglider_sim::autopilot::HeadingHold;
use waveglider_sim::record::{self, COLUMNS};
use waveglider_sim::sim::DynamicsPath;
use waveglider_sim::{Command, DEFAULT_DT, Simulator, State};

use crate::args::{self, busy, interruptible, optional_integer};
use crate::config::{config_from_py, table_to_py};
use crate::errors::{Class, config_error, error, invalid_input, sim_error};
use crate::sea::PySea;
use crate::state::{sim_state_from_dict, sim_state_to_dict};

/// Most physics steps one `Simulator.step` call takes (10¹⁰, about four hours of work).
pub const MAX_STEPS_PER_CALL: u64 = 10_000_000_000;

/// Refuses a record that cannot be held in memory before any step is taken: the size asked
/// for is reserved (and given back) first, and `OutOfMemoryError` names it.
fn reserve_record(dt: f64, duration: f64, sample_every: f64) -> PyResult<()> {
    if !(duration.is_finite() && duration > 0.0 && sample_every.is_finite() && sample_every > 0.0) {
        return Ok(()); // the run reports the bad argument by name
    }
    let total = (duration / dt).round();
    let stride = (sample_every / dt).round().max(1.0);
    let samples = (total / stride).floor() + 1.0;
    if samples > record::MAX_SAMPLES as f64 {
        return Ok(()); // the run refuses it with the documented maximum
    }
    let values = samples as usize * COLUMNS.len();
    let mut probe: Vec<f64> = Vec::new();
    probe.try_reserve_exact(values).map_err(|_| {
        error(
            Class::OutOfMemory,
            format!(
                "cannot reserve memory for a record of {samples} samples × {} columns: {} bytes \
                 asked for (at most {} samples per run; sample less often or run in pieces)",
                COLUMNS.len(),
                values * 8,
                record::MAX_SAMPLES
            ),
        )
    })?;
    Ok(())
}

/// The WAVE glider simulator (see `waveglider/_core.pyi` for the documentation).
#[pyclass(name = "Simulator", module = "waveglider._core")]
pub struct PySimulator {
    inner: Simulator,
}

fn finite<const N: usize>(name: &str, v: [f64; N]) -> PyResult<[f64; N]> {
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        return Err(invalid_input(format!(
            "{name}[{i}] must be finite, got {}",
            v[i]
        )));
    }
    Ok(v)
}

impl PySimulator {
    fn command_for(&self, thrust: f64, limits: Option<[f64; 2]>, rudder: Option<f64>) -> Command {
        Command {
            limits: limits.unwrap_or(self.inner.command().limits),
            thrust,
            rudder: rudder.unwrap_or(self.inner.command().rudder),
        }
    }
}

#[pymethods]
impl PySimulator {
    #[new]
    #[pyo3(signature = (config=None, dt=DEFAULT_DT))]
    fn new(
        config: Option<&Bound<'_, PyAny>>,
        #[pyo3(from_py_with = args::dt)] dt: f64,
    ) -> PyResult<Self> {
        let cfg = config_from_py(config)?;
        let inner = Simulator::new(cfg, dt).map_err(config_error)?;
        Ok(PySimulator { inner })
    }

    #[pyo3(signature = (position=[0.0, 0.0, 0.05], rpy=[0.0, 0.0, PI], joints=[0.0, 0.0], velocity=None, time=0.0))]
    fn reset(
        slf: &Bound<'_, Self>,
        #[pyo3(from_py_with = args::position)] position: [f64; 3],
        #[pyo3(from_py_with = args::rpy)] rpy: [f64; 3],
        #[pyo3(from_py_with = args::joints)] joints: [f64; 2],
        #[pyo3(from_py_with = args::velocity)] velocity: Option<[f64; 8]>,
        #[pyo3(from_py_with = args::time)] time: f64,
    ) -> PyResult<()> {
        let mut this = slf.try_borrow_mut().map_err(|_| busy("Simulator"))?;
        let p = finite("position", position)?;
        let a = finite("rpy", rpy)?;
        let j = finite("joints", joints)?;
        let v = finite("velocity", velocity.unwrap_or([0.0; 8]))?;
        let t = finite("time", [time])?[0];
        let mut state = State::at_rest(
            Vector3::from(p),
            a,
            j,
            this.inner.model().physics.joint.limit,
        );
        state.time = t;
        state.twist = Vector6::from_row_slice(&v[..6]);
        state.joint_rates = [v[6], v[7]];
        this.inner.check_state(&state).map_err(sim_error)?;
        this.inner.reset(state).map_err(sim_error)
    }

    #[pyo3(signature = (n=None, thrust=0.0, limits=None, rudder=None))]
    fn step(
        slf: &Bound<'_, Self>,
        py: Python<'_>,
        n: Option<&Bound<'_, PyAny>>,
        #[pyo3(from_py_with = args::thrust)] thrust: f64,
        #[pyo3(from_py_with = args::limits)] limits: Option<[f64; 2]>,
        #[pyo3(from_py_with = args::rudder)] rudder: Option<f64>,
    ) -> PyResult<()> {
        let n = optional_integer("n", n, 0, MAX_STEPS_PER_CALL)?.unwrap_or(1) as usize;
        let mut this = slf.try_borrow_mut().map_err(|_| busy("Simulator"))?;
        let command = this.command_for(thrust, limits, rudder);
        this.inner.set_command(command).map_err(sim_error)?;
        let inner = &mut this.inner;
        interruptible(py, || inner.step(n))
    }

    #[pyo3(signature = (duration, sample_every=0.01, thrust=0.0, limits=None, rudder=None))]
    fn run<'py>(
        slf: &Bound<'py, Self>,
        py: Python<'py>,
        #[pyo3(from_py_with = args::duration)] duration: f64,
        #[pyo3(from_py_with = args::sample_every)] sample_every: f64,
        #[pyo3(from_py_with = args::thrust)] thrust: f64,
        #[pyo3(from_py_with = args::limits)] limits: Option<[f64; 2]>,
        #[pyo3(from_py_with = args::rudder)] rudder: Option<f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let mut this = slf.try_borrow_mut().map_err(|_| busy("Simulator"))?;
        let command = this.command_for(thrust, limits, rudder);
        reserve_record(this.inner.dt(), duration, sample_every)?;
        let inner = &mut this.inner;
        let traj = interruptible(py, || record::run(inner, duration, sample_every, command))?;
        let out = PyDict::new(py);
        for (name, column) in COLUMNS.iter().zip(traj.columns) {
            out.set_item(*name, PyArray1::from_vec(py, column))?;
        }
        Ok(out)
    }

    #[getter]
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        sim_state_to_dict(py, self.inner.state(), &self.inner.command())
    }

    fn set_state(slf: &Bound<'_, Self>, state: &Bound<'_, PyDict>) -> PyResult<()> {
        let mut this = slf.try_borrow_mut().map_err(|_| busy("Simulator"))?;
        let (s, command) = sim_state_from_dict(state)?;
        // The state is checked first and the command validated by `set_command` (which
        // changes nothing when it fails); a checked state cannot then be refused.
        this.inner.check_state(&s).map_err(sim_error)?;
        this.inner.set_command(command).map_err(sim_error)?;
        this.inner.set_state(s).map_err(sim_error)
    }

    #[getter]
    fn time(&self) -> f64 {
        self.inner.state().time
    }

    #[getter]
    fn dt(&self) -> f64 {
        self.inner.dt()
    }

    #[getter]
    fn dynamics(&self) -> &'static str {
        match self.inner.dynamics_path() {
            DynamicsPath::Fast => "fast",
            DynamicsPath::Algorithm1 => "algorithm1",
        }
    }

    #[setter]
    fn set_dynamics(&mut self, path: &str) -> PyResult<()> {
        let p = match path {
            "fast" => DynamicsPath::Fast,
            "algorithm1" => DynamicsPath::Algorithm1,
            other => {
                return Err(invalid_input(format!(
                    "dynamics: expected 'fast' or 'algorithm1', got {other:?}"
                )));
            }
        };
        self.inner.set_dynamics_path(p);
        Ok(())
    }

    /// The rudder command (rad) of the built-in PD heading hold toward `heading` (rad).
    #[pyo3(signature = (heading, kp=None, kd=None))]
    fn heading_hold(&self, heading: f64, kp: Option<f64>, kd: Option<f64>) -> PyResult<f64> {
        let target = finite("heading", [heading])?[0];
        let default = HeadingHold::default();
        let pd = HeadingHold {
            kp: finite("kp", [kp.unwrap_or(default.kp)])?[0],
            kd: finite("kd", [kd.unwrap_or(default.kd)])?[0],
        };
        Ok(pd.rudder_for(&self.inner, target))
    }

    fn energy(&self) -> f64 {
        self.inner.energy()
    }

    fn momentum(&self) -> ([f64; 3], [f64; 3]) {
        let (l, a) = self.inner.momentum();
        ([l.x, l.y, l.z], [a.x, a.y, a.z])
    }

    fn mass_matrix<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let m = self.inner.mass_matrix();
        let rows: Vec<Vec<f64>> = (0..8)
            .map(|i| (0..8).map(|j| m[(i, j)]).collect())
            .collect();
        PyArray2::from_vec2(py, &rows).map_err(|e| invalid_input(e.to_string()))
    }

    #[getter]
    fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        table_to_py(py, &self.inner.config().to_table())
    }

    /// The simulator's sea, as a `waveglider.Sea`.
    #[getter]
    fn sea<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let core = Bound::new(py, PySea::from_core(self.inner.sea().clone()))?;
        py.import("waveglider.sea")?
            .getattr("Sea")?
            .call_method1("_from_core", (core,))
    }

    #[getter]
    fn rpy(&self) -> (f64, f64, f64) {
        let [r, p, y] = self.inner.state().rpy();
        (r, p, y)
    }

    fn __repr__(&self) -> String {
        let s = self.inner.state();

        format!(
            "Simulator(t={:.3} s, position=({:.3}, {:.3}, {:.3}) m, dt={} s)",
            s.time,
            s.position.x,
            s.position.y,
            s.position.z,
            self.inner.dt()
        )
    }
}
