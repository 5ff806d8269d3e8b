//! `waveglider._core.Env` and `waveglider._core.Batch`: the task and the batch with numpy
//! buffers; the GIL is released while the physics runs. The Gymnasium and SB3 classes in
//! Python wrap these.

use numpy::{
    PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use waveglider_env::EnvConfig;
use waveglider_env::batch::MAX_ENVS;
use waveglider_env::batch::{AutoresetMode, Batch};
use waveglider_env::env::{Env, ResetOptions, StepInfo};
use waveglider_env::error::EnvError;
use waveglider_env::observation::{self, OBS_DIM};
use waveglider_sim::sea::Wave;

use crate::args::{busy, integer, optional_integer, signalled, take_pending, watching_signals};
use crate::config::{config_from_py, dict_to_table};
use crate::errors::{catch, config_error, env_error, invalid_input};
use crate::state::{env_state_from_dict, env_state_to_dict};

fn task_config(
    task: Option<&Bound<'_, PyDict>>,
    vehicle: Option<&Bound<'_, PyAny>>,
) -> PyResult<EnvConfig> {
    let vehicle = config_from_py(vehicle)?;
    let table = match task {
        Some(d) => dict_to_table(d, "")?,
        None => toml::Table::new(),
    };
    EnvConfig::from_table(table, vehicle).map_err(config_error)
}

fn reset_options(
    amplitude: Option<f64>,
    frequency: Option<f64>,
    phase: Option<f64>,
) -> ResetOptions {
    ResetOptions {
        amplitude,
        frequency,
        phase,
    }
}

fn info_dict<'py>(py: Python<'py>, info: &StepInfo, weight: f64) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("progress_m", info.progress_m)?;
    d.set_item("energy_j", info.energy_j)?;
    d.set_item("reward_progress", info.progress_m)?;
    d.set_item("reward_energy", -weight * info.energy_j)?;
    d.set_item("termination", info.termination.as_str())?;
    d.set_item("elapsed_steps", info.elapsed_steps)?;
    Ok(d)
}

/// (low, high) observation bounds of a vehicle.
fn bounds<'py>(
    py: Python<'py>,
    config: &EnvConfig,
) -> (Bound<'py, PyArray1<f32>>, Bound<'py, PyArray1<f32>>) {
    let (low, high) = observation::bounds(config.vehicle.propeller.max_thrust_n);
    (
        PyArray1::from_slice(py, &low),
        PyArray1::from_slice(py, &high),
    )
}

/// One WaveGlider environment (the Rust task; see `waveglider.WaveGliderEnv`).
#[pyclass(name = "Env", module = "waveglider._core")]
pub struct PyEnv {
    inner: Env,
    obs: [f32; OBS_DIM],
}

#[pymethods]
impl PyEnv {
    #[new]
    #[pyo3(signature = (task=None, vehicle=None))]
    fn new(task: Option<&Bound<'_, PyDict>>, vehicle: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let config = task_config(task, vehicle)?;
        let inner = Env::new(std::sync::Arc::new(config)).map_err(env_error)?;
        Ok(PyEnv {
            inner,
            obs: [0.0; OBS_DIM],
        })
    }

    #[pyo3(signature = (seed=None, amplitude=None, frequency=None, phase=None))]
    fn reset<'py>(
        slf: &Bound<'py, Self>,
        py: Python<'py>,
        seed: Option<&Bound<'py, PyAny>>,
        amplitude: Option<f64>,
        frequency: Option<f64>,
        phase: Option<f64>,
    ) -> PyResult<(Bound<'py, PyArray1<f32>>, Bound<'py, PyDict>)> {
        let seed = optional_integer("seed", seed, 0, u64::MAX)?;
        let mut this = slf.try_borrow_mut().map_err(|_| busy("environment"))?;
        let this = &mut *this;
        let options = reset_options(amplitude, frequency, phase);
        this.inner
            .reset(seed, &options, &mut this.obs)
            .map_err(env_error)?;
        let sea = this.inner.sea();
        let info = PyDict::new(py);
        info.set_item("amplitude_m", sea.amplitude)?;
        info.set_item("frequency_rad_s", sea.frequency)?;
        info.set_item("phase_rad", sea.phase)?;
        info.set_item(
            "wavenumber_rad_m",
            this.inner.simulator().sea().params().wavenumber(),
        )?;
        Ok((PyArray1::from_slice(py, &this.obs), info))
    }

    #[allow(clippy::type_complexity)]
    fn step<'py>(
        slf: &Bound<'py, Self>,
        py: Python<'py>,
        action: PyReadonlyArray1<'py, f32>,
    ) -> PyResult<(
        Bound<'py, PyArray1<f32>>,
        f64,
        bool,
        bool,
        Bound<'py, PyDict>,
    )> {
        let action = action
            .as_slice()
            .map_err(|_| invalid_input("action must be a contiguous array".into()))?
            .to_vec();
        let mut this = slf.try_borrow_mut().map_err(|_| busy("environment"))?;
        let this = &mut *this;
        let (inner, obs) = (&mut this.inner, &mut this.obs);
        // Ctrl-C during a long step (a long control period) undoes the step and raises.
        let saved = inner.state();
        let (result, interrupt) =
            py.detach(|| catch(|| watching_signals(|| inner.step(&action, obs))))?;
        if let Some(err) = interrupt {
            inner.set_state(&saved).map_err(env_error)?;
            inner.observe(obs);
            return Err(err);
        }
        let info = result.map_err(env_error)?;
        let weight = this.inner.config().energy_weight;
        Ok((
            PyArray1::from_slice(py, &this.obs),
            info.reward,
            info.terminated,
            info.truncated,
            info_dict(py, &info, weight)?,
        ))
    }

    /// (low, high) observation bounds.
    fn observation_bounds<'py>(
        &self,
        py: Python<'py>,
    ) -> (Bound<'py, PyArray1<f32>>, Bound<'py, PyArray1<f32>>) {
        bounds(py, self.inner.config())
    }

    #[getter]
    fn action_dim(&self) -> usize {
        self.inner.config().action_dim()
    }

    #[getter]
    fn energy_weight(&self) -> f64 {
        self.inner.config().energy_weight
    }

    /// The full state (simulator, random stream, sea, episode) as plain data.
    fn get_state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        env_state_to_dict(py, &self.inner.state())
    }

    /// Restores a state from `get_state`; stepping on is bitwise what it would have been.
    fn set_state(slf: &Bound<'_, Self>, state: &Bound<'_, PyDict>) -> PyResult<()> {
        let s = env_state_from_dict(state)?;
        let mut this = slf.try_borrow_mut().map_err(|_| busy("environment"))?;
        let this = &mut *this;
        this.inner.set_state(&s).map_err(env_error)?;
        this.inner.observe(&mut this.obs);
        Ok(())
    }

    /// The current observation.
    fn observe<'py>(&mut self, py: Python<'py>) -> Bound<'py, PyArray1<f32>> {
        self.inner.observe(&mut self.obs);
        PyArray1::from_slice(py, &self.obs)
    }

    /// The pose and sea, for rendering: a dict of floats and tuples; `surface` holds the
    /// sea's surface height at the points `surface_x` along the hull's y.
    #[pyo3(signature = (surface_x=None))]
    fn snapshot<'py>(
        &self,
        py: Python<'py>,
        surface_x: Option<Vec<f64>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let sim = self.inner.simulator();
        let s = sim.state();
        let m = sim.model();
        let d = PyDict::new(py);
        d.set_item("time", s.time)?;
        d.set_item("position", (s.position.x, s.position.y, s.position.z))?;
        d.set_item("rpy", s.rpy().to_vec())?;
        d.set_item("joints", s.joints.to_vec())?;
        d.set_item("limits", s.limits.to_vec())?;
        d.set_item("thrust", s.thrust)?;
        let sea = sim.sea();
        let wave = sea.regular().copied().unwrap_or(Wave::CALM);
        d.set_item("amplitude", wave.amplitude)?;
        d.set_item("frequency", wave.frequency)?;
        d.set_item("wavenumber", wave.wavenumber)?;
        d.set_item("phase", wave.phase)?;
        let surface: Vec<f64> = surface_x
            .unwrap_or_default()
            .iter()
            .map(|&x| sea.height(x, s.position.y, s.time))
            .collect();
        d.set_item("surface", surface)?;
        d.set_item(
            "semi_axes",
            m.hull.semi_axes.iter().copied().collect::<Vec<_>>(),
        )?;
        d.set_item(
            "hinge",
            m.wings[0].hinge.iter().copied().collect::<Vec<_>>(),
        )?;
        d.set_item("chord", m.config.wing.chord_m)?;
        d.set_item("hinge_chord_fraction", m.config.wing.hinge_chord_fraction)?;
        d.set_item("elapsed_steps", self.inner.elapsed_steps())?;
        Ok(d)
    }
}

/// A batch of environments stepped in parallel (see `waveglider.WaveGliderVectorEnv`).
#[pyclass(name = "Batch", module = "waveglider._core")]
pub struct PyBatch {
    inner: Batch,
    energy_weight: f64,
    /// The actions, copied here under the GIL before it is released (another Python thread
    /// could write the caller's array meanwhile); reused, so a step does not allocate.
    actions: Vec<f32>,
}

#[pymethods]
impl PyBatch {
    #[new]
    #[pyo3(signature = (num_envs, num_threads=None, same_step=false, task=None, vehicle=None))]
    fn new(
        num_envs: &Bound<'_, PyAny>,
        num_threads: Option<&Bound<'_, PyAny>>,
        same_step: bool,
        task: Option<&Bound<'_, PyDict>>,
        vehicle: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let num_envs = integer("num_envs", num_envs, 1, MAX_ENVS as u64)? as usize;
        let num_threads =
            optional_integer("num_threads", num_threads, 0, 1024)?.unwrap_or(0) as usize;
        let config = task_config(task, vehicle)?;
        let energy_weight = config.energy_weight;
        let mode = if same_step {
            AutoresetMode::SameStep
        } else {
            AutoresetMode::NextStep
        };
        let inner = Batch::new(config, num_envs, num_threads, mode).map_err(env_error)?;
        Ok(PyBatch {
            inner,
            energy_weight,
            actions: Vec::new(),
        })
    }

    #[getter]
    fn num_envs(&self) -> usize {
        self.inner.len()
    }

    #[getter]
    fn num_threads(&self) -> usize {
        self.inner.num_threads()
    }

    #[getter]
    fn action_dim(&self) -> usize {
        self.inner.action_dim()
    }

    #[getter]
    fn energy_weight(&self) -> f64 {
        self.energy_weight
    }

    /// (low, high) observation bounds of one env.
    fn observation_bounds<'py>(
        &self,
        py: Python<'py>,
    ) -> (Bound<'py, PyArray1<f32>>, Bound<'py, PyArray1<f32>>) {
        bounds(py, self.inner.envs()[0].config())
    }

    /// Resets the envs (those where `mask` is true, or all); env i gets seed + i.
    #[pyo3(signature = (seed=None, amplitude=None, frequency=None, phase=None, mask=None))]
    fn reset<'py>(
        slf: &Bound<'py, Self>,
        py: Python<'py>,
        seed: Option<&Bound<'py, PyAny>>,
        amplitude: Option<f64>,
        frequency: Option<f64>,
        phase: Option<f64>,
        mask: Option<Vec<bool>>,
    ) -> PyResult<(Bound<'py, PyArray2<f32>>, Bound<'py, PyDict>)> {
        let seed = optional_integer("seed", seed, 0, u64::MAX)?;
        let mut this = slf
            .try_borrow_mut()
            .map_err(|_| busy("vector environment"))?;
        let this = &mut *this;
        let options = reset_options(amplitude, frequency, phase);
        let inner = &mut this.inner;
        // Ctrl-C between chunks of envs undoes the reset and raises.
        match py.detach(|| {
            catch(|| inner.reset_interruptible(seed, &options, mask.as_deref(), &mut signalled))
        })? {
            Err(EnvError::Interrupted) => return Err(take_pending()),
            other => other.map_err(env_error)?,
        }
        let n = this.inner.len();
        let sea = this.inner.envs().iter().map(|e| e.sea());
        let info = PyDict::new(py);
        info.set_item(
            "amplitude_m",
            PyArray1::from_iter(py, sea.clone().map(|s| s.amplitude)),
        )?;
        info.set_item(
            "frequency_rad_s",
            PyArray1::from_iter(py, sea.clone().map(|s| s.frequency)),
        )?;
        info.set_item("phase_rad", PyArray1::from_iter(py, sea.map(|s| s.phase)))?;
        Ok((observations(py, this.inner.observations(), n)?, info))
    }

    /// Steps all envs. Returns (obs, rewards, terminated, truncated, arrays) where arrays is a
    /// dict of per-env numpy arrays. The actions are copied into a buffer the batch reuses.
    /// With `obs_out` (a writable C-contiguous float32 array of shape (num_envs, OBS_DIM)),
    /// the worker threads write the observations straight into it while the GIL is released
    /// (so no other thread may touch it during the call) and it is returned as `obs`;
    /// otherwise `obs` is a new array.
    #[allow(clippy::type_complexity)]
    #[pyo3(signature = (actions, obs_out=None))]
    fn step<'py>(
        slf: &Bound<'py, Self>,
        py: Python<'py>,
        actions: PyReadonlyArray2<'py, f32>,
        obs_out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<(
        Bound<'py, PyArray2<f32>>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<bool>>,
        Bound<'py, PyArray1<bool>>,
        Bound<'py, PyDict>,
    )> {
        let mut this = slf
            .try_borrow_mut()
            .map_err(|_| busy("vector environment"))?;
        let this = &mut *this;
        let n = this.inner.len();
        // `as_slice` also accepts Fortran order, whose memory is not row-major.
        if !actions.is_c_contiguous() {
            return Err(invalid_input("actions must be a C-contiguous array".into()));
        }
        let slice = actions
            .as_slice()
            .map_err(|_| invalid_input("actions must be a C-contiguous array".into()))?;
        this.actions.clear();
        this.actions.extend_from_slice(slice);
        let (inner, actions) = (&mut this.inner, &this.actions);
        // Ctrl-C between chunks of envs undoes the step and raises the interpreter's
        // exception; a completed step is bitwise the uninterrupted one.
        let interrupted = |r: Result<(), EnvError>| match r {
            Err(EnvError::Interrupted) => Err(take_pending()),
            other => other.map_err(env_error),
        };
        let obs = match obs_out {
            Some(out) => {
                let out = observation_buffer(out, n)?;
                let mut view = out.try_readwrite().map_err(|e| {
                    invalid_input(format!("obs_out must be writable and unshared: {e}"))
                })?;
                let buffer = view
                    .as_slice_mut()
                    .map_err(|_| invalid_input("obs_out must be a C-contiguous array".into()))?;
                interrupted(py.detach(|| {
                    catch(|| inner.step_into_interruptible(actions, buffer, &mut signalled))
                })?)?;
                drop(view);
                out
            }
            None => {
                interrupted(
                    py.detach(|| catch(|| inner.step_interruptible(actions, &mut signalled)))?,
                )?;
                observations(py, this.inner.observations(), n)?
            }
        };
        let slots = this.inner.slots();
        let w = this.energy_weight;
        let arrays = PyDict::new(py);
        let column = |f: &dyn Fn(&StepInfo) -> f64| {
            PyArray1::from_iter(py, slots.iter().map(|s| f(&s.info)))
        };
        arrays.set_item("progress_m", column(&|i| i.progress_m))?;
        arrays.set_item("energy_j", column(&|i| i.energy_j))?;
        arrays.set_item("reward_progress", column(&|i| i.progress_m))?;
        arrays.set_item("reward_energy", column(&|i| -w * i.energy_j))?;
        arrays.set_item(
            "termination_code",
            PyArray1::from_iter(py, slots.iter().map(|s| s.info.termination.code())),
        )?;
        arrays.set_item(
            "elapsed_steps",
            PyArray1::from_iter(py, slots.iter().map(|s| i64::from(s.info.elapsed_steps))),
        )?;
        arrays.set_item(
            "was_reset",
            PyArray1::from_iter(py, slots.iter().map(|s| s.was_reset)),
        )?;
        let has_final = PyArray1::from_iter(py, slots.iter().map(|s| s.has_final));
        arrays.set_item("has_final", has_final)?;
        if slots.iter().any(|s| s.has_final) {
            arrays.set_item(
                "final_obs",
                observations(py, this.inner.final_observations(), n)?,
            )?;
        }
        Ok((
            obs,
            PyArray1::from_iter(py, slots.iter().map(|s| s.info.reward)),
            PyArray1::from_iter(py, slots.iter().map(|s| s.info.terminated)),
            PyArray1::from_iter(py, slots.iter().map(|s| s.info.truncated)),
            arrays,
        ))
    }
}

/// `out` as a float32 array of shape (n, OBS_DIM), or an error naming `obs_out`.
fn observation_buffer<'py>(
    out: &Bound<'py, PyAny>,
    n: usize,
) -> PyResult<Bound<'py, PyArray2<f32>>> {
    let array = out.cast::<PyArray2<f32>>().map_err(|_| {
        invalid_input(format!(
            "obs_out must be a float32 numpy array of shape ({n}, {OBS_DIM}), got {}",
            out.repr().map(|r| r.to_string()).unwrap_or_default()
        ))
    })?;
    let shape = array.shape();
    if shape != [n, OBS_DIM] {
        return Err(invalid_input(format!(
            "obs_out must have shape ({n}, {OBS_DIM}), got {shape:?}"
        )));
    }
    if !array.is_c_contiguous() {
        return Err(invalid_input("obs_out must be a C-contiguous array".into()));
    }
    Ok(array.clone())
}

fn observations<'py>(
    py: Python<'py>,
    flat: &[f32],
    n: usize,
) -> PyResult<Bound<'py, PyArray2<f32>>> {
    PyArray1::from_slice(py, flat)
        .reshape([n, OBS_DIM])
        .map_err(|e| invalid_input(e.to_string()))
}
