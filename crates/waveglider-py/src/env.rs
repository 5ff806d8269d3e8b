//! `waveglider._core.Env` and `waveglider._core.Batch`: the task and the batch with numpy
//! buffers; the GIL is released while the physics runs. The Gymnasium and SB3 classes in
//! Python wrap these.

use numpy::{
    PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use waveglider_env::batch::MAX_ENVS;
use waveglider_env::batch::{AutoresetMode, Batch, Kernel};
use waveglider_env::body::{Body, ConfigOf};
use waveglider_env::env::{Env, ResetOptions, StepInfo};
use waveglider_env::episode::Termination;
use waveglider_env::error::EnvError;
use waveglider_env::info::{InfoGet, ResetValue};
use waveglider_env::tasks::{ENV_IDS, EnvId, Registered, Task};
use waveglider_env::tethered::{TETHERED_IDS, TetheredVehicle};
use waveglider_sim::sea::Wave;
use waveglider_sim::vehicle::tethered::TetheredSimulator;
use waveglider_sim::{ConfigError, Preset, Simulator};

use crate::args::{busy, integer, optional_integer, signalled, take_pending, watching_signals};
use crate::config::{config_from_py, dict_to_table};
use crate::errors::{catch, config_error, env_error, invalid_input};
use crate::state::{SimDict, env_state_from_dict, env_state_to_dict};

/// A vehicle the Python classes hold an env of: its `vehicle` argument, its state's dict
/// and its snapshot for rendering.
pub trait PyBody: Registered + Body<State: SimDict> {
    /// The vehicle of an env of `id` from the `vehicle` argument.
    fn vehicle(id: EnvId<Self>, vehicle: Option<&Bound<'_, PyAny>>) -> PyResult<Self::Config>;
    /// The pose and sea of `env` for rendering.
    fn snapshot<'py>(
        py: Python<'py>,
        env: &Env<Self>,
        surface_x: Option<Vec<f64>>,
    ) -> PyResult<Bound<'py, PyDict>>;
}

impl PyBody for Simulator {
    fn vehicle(id: EnvId, vehicle: Option<&Bound<'_, PyAny>>) -> PyResult<waveglider_sim::Config> {
        vehicle_config(id, vehicle)
    }
    fn snapshot<'py>(
        py: Python<'py>,
        env: &Env,
        surface_x: Option<Vec<f64>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        snapshot_dict(py, env, surface_x)
    }
}

/// The tethered glider's `vehicle`: None (the id's preset), a preset name (`"sv2"`,
/// `"sv3"`) or a dict of the table's keys (and `preset`, `water`).
impl PyBody for TetheredSimulator {
    fn vehicle(id: EnvId<Self>, vehicle: Option<&Bound<'_, PyAny>>) -> PyResult<TetheredVehicle> {
        use waveglider_env::config::VehicleConfig;
        let preset = id.default_vehicle();
        let Some(v) = vehicle.filter(|v| !v.is_none()) else {
            return TetheredVehicle::preset(preset).map_err(config_error);
        };
        if let Ok(dict) = v.cast::<PyDict>() {
            let mut table = dict_to_table(dict, "")?;
            table
                .entry("preset")
                .or_insert_with(|| toml::Value::String(preset.into()));
            return TetheredVehicle::from_overrides(&table).map_err(config_error);
        }
        if let Ok(name) = v.extract::<String>() {
            return TetheredVehicle::preset(&name).map_err(config_error);
        }
        Err(invalid_input(format!(
            "vehicle: expected None, a preset name (\"sv2\", \"sv3\") or a dict of the \
             tethered glider's parameters, got {}",
            crate::config::type_name(v)
        )))
    }
    fn snapshot<'py>(
        py: Python<'py>,
        env: &Env<Self>,
        surface_x: Option<Vec<f64>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        tethered_snapshot(py, env, surface_x)
    }
}

/// A registered id of either vehicle.
#[derive(Clone, Copy)]
enum AnyId {
    Paper(EnvId),
    Tethered(EnvId<TetheredSimulator>),
}

/// Every registered id, in order: the paper vehicle's, then the tethered glider's.
fn all_ids() -> impl Iterator<Item = &'static str> {
    ENV_IDS
        .iter()
        .map(|e| e.id)
        .chain(TETHERED_IDS.iter().map(|e| e.id))
}

/// The registered id `env_id`, or a `ConfigError` listing the ids.
fn env_id(env_id: &str) -> PyResult<AnyId> {
    if let Some(e) = ENV_IDS.iter().find(|e| e.id == env_id) {
        return Ok(AnyId::Paper(*e));
    }
    if let Some(e) = TETHERED_IDS.iter().find(|e| e.id == env_id) {
        return Ok(AnyId::Tethered(*e));
    }
    Err(config_error(ConfigError::Parse {
        message: format!(
            "env_id: unknown id {env_id:?}; expected one of {}",
            all_ids().collect::<Vec<_>>().join(", ")
        ),
    }))
}

/// The vehicle of an env of `id`: the task's default preset when `vehicle` is None, or
/// under a dict of overrides without a `preset`.
fn vehicle_config(
    id: EnvId,
    vehicle: Option<&Bound<'_, PyAny>>,
) -> PyResult<waveglider_sim::Config> {
    let preset = id.default_vehicle();
    match vehicle {
        None => Preset::from_name(preset)
            .map(|p| p.config())
            .map_err(config_error),
        Some(v) if v.is_none() => Preset::from_name(preset)
            .map(|p| p.config())
            .map_err(config_error),
        Some(v) => {
            if let Ok(dict) = v.cast::<PyDict>() {
                let mut table = dict_to_table(dict, "")?;
                table
                    .entry("preset")
                    .or_insert_with(|| toml::Value::String(preset.into()));
                return waveglider_sim::Config::from_overrides(&mut table).map_err(config_error);
            }
            config_from_py(Some(v))
        }
    }
}

fn task_config<B: PyBody>(
    id: EnvId<B>,
    task: Option<&Bound<'_, PyDict>>,
    vehicle: Option<&Bound<'_, PyAny>>,
) -> PyResult<ConfigOf<B>> {
    let vehicle = B::vehicle(id, vehicle)?;
    let table = match task {
        Some(d) => dict_to_table(d, "")?,
        None => toml::Table::new(),
    };
    id.config(table, vehicle).map_err(env_error)
}

/// Reset options from `options` (a dict of the task's option names to floats).
fn reset_options<B: Body>(
    task: &dyn Task<B>,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<ResetOptions> {
    let mut o = ResetOptions::default();
    let Some(options) = options else {
        return Ok(o);
    };
    let names: Vec<&'static str> = task.reset_options().iter().map(|r| r.0).collect();
    for (k, v) in options.iter() {
        let key: String = k
            .extract()
            .map_err(|_| invalid_input("reset options must have string keys".into()))?;
        let Some(name) = names.iter().copied().find(|n| *n == key) else {
            return Err(invalid_input(format!(
                "unknown reset option {key:?}; expected some of {names:?}"
            )));
        };
        let value: f64 = v.extract().map_err(|_| {
            invalid_input(format!(
                "options[{key:?}] must be a number, got {}",
                crate::config::type_name(&v)
            ))
        })?;
        o = o.with(name, value);
    }
    Ok(o)
}

/// An info entry of `info` as a Python number.
fn info_value<'py>(py: Python<'py>, get: InfoGet, info: &StepInfo) -> PyResult<Bound<'py, PyAny>> {
    Ok(match get {
        InfoGet::Float(f) => f(info).into_pyobject(py)?.into_any(),
        InfoGet::Int(f) => f(info).into_pyobject(py)?.into_any(),
    })
}

/// The step info of a single env, from the task's schema: its fields, its reward terms and
/// the termination's name.
fn info_dict<'py, B: Registered>(
    py: Python<'py>,
    env: &Env<B>,
    info: &StepInfo,
) -> PyResult<Bound<'py, PyDict>> {
    let task = env.task();
    let d = PyDict::new(py);
    for field in env.info_fields() {
        d.set_item(field.name, info_value(py, field.get, info)?)?;
    }
    for (name, value) in task.reward_terms().iter().zip(info.terms) {
        d.set_item(*name, value)?;
    }
    d.set_item("termination", info.termination.as_str())?;
    Ok(d)
}

/// What a reset drew, for `info` (the task's reset info).
fn reset_info<'py, B: Registered>(py: Python<'py>, env: &Env<B>) -> PyResult<Bound<'py, PyDict>> {
    let info = PyDict::new(py);
    for (name, value) in env.reset_info() {
        match value {
            ResetValue::Float(v) => info.set_item(name, v)?,
            ResetValue::Seed(v) => info.set_item(name, v)?,
            ResetValue::Points(points) => {
                let points: Vec<(f64, f64)> = points.iter().map(|p| (p[0], p[1])).collect();
                info.set_item(name, points)?
            }
            ResetValue::Factors(factors) => {
                let d = PyDict::new(py);
                for (k, v) in factors {
                    d.set_item(k, v)?;
                }
                info.set_item(name, d)?
            }
        }
    }
    Ok(info)
}

/// The reset infos of `envs` stacked into arrays, key by key (the keys of the first): numbers
/// as a numpy array, anything else in an object array.
fn stacked_reset_info<'py, 'a, B: Registered>(
    py: Python<'py>,
    envs: impl ExactSizeIterator<Item = &'a Env<B>>,
) -> PyResult<Bound<'py, PyDict>> {
    let n = envs.len();
    let infos: Vec<Bound<'py, PyDict>> =
        envs.map(|e| reset_info(py, e)).collect::<PyResult<_>>()?;
    let info = PyDict::new(py);
    let Some(first) = infos.first() else {
        return Ok(info);
    };
    let numpy = py.import("numpy")?;
    for key in first.keys() {
        let column: Vec<Bound<'py, PyAny>> = infos
            .iter()
            .map(|i| {
                i.get_item(&key)
                    .map(|v| v.unwrap_or_else(|| py.None().into_bound(py)))
            })
            .collect::<PyResult<_>>()?;
        let scalar = column[0].is_instance_of::<pyo3::types::PyFloat>()
            || column[0].is_instance_of::<pyo3::types::PyInt>();
        let value = if scalar {
            numpy.call_method1("asarray", (column,))?
        } else {
            let arr = numpy.call_method1("empty", (n, "object"))?;
            for (i, v) in column.into_iter().enumerate() {
                arr.set_item(i, v)?;
            }
            arr
        };
        info.set_item(key, value)?;
    }
    Ok(info)
}

/// (low, high) observation bounds of an env.
fn bounds<'py, B: Registered>(
    py: Python<'py>,
    env: &Env<B>,
) -> (Bound<'py, PyArray1<f32>>, Bound<'py, PyArray1<f32>>) {
    let (low, high) = env.bounds();
    (
        PyArray1::from_slice(py, &low),
        PyArray1::from_slice(py, &high),
    )
}

/// The layout of an env's observation: a list of dicts (name, unit, low, high, noise).
fn observation_layout<'py, B: Registered>(
    py: Python<'py>,
    env: &Env<B>,
) -> PyResult<Vec<Bound<'py, PyDict>>> {
    env.observation_entries()
        .into_iter()
        .map(|(e, noise)| {
            let d = PyDict::new(py);
            d.set_item("name", e.name)?;
            d.set_item("unit", e.unit)?;
            // As the observation space holds them (float32).
            d.set_item("low", e.low as f32)?;
            d.set_item("high", e.high as f32)?;
            d.set_item("noise", noise)?;
            Ok(d)
        })
        .collect()
}

/// Everything about an env's task, as plain data (see `waveglider.spec`).
fn spec_dict<'py, B: Registered>(
    py: Python<'py>,
    id: EnvId<B>,
    env: &Env<B>,
) -> PyResult<Bound<'py, PyDict>> {
    let c = env.config();
    let task = id.task;
    let d = PyDict::new(py);
    d.set_item("id", id.id)?;
    d.set_item("task", task.name())?;
    d.set_item("observation", observation_layout(py, env)?)?;
    let actions: Vec<Bound<'py, PyDict>> = env
        .actions()
        .iter()
        .map(|a| {
            let e = PyDict::new(py);
            e.set_item("name", a.name)?;
            e.set_item("description", a.description)?;
            e.set_item("low", a.low)?;
            e.set_item("high", a.high)?;
            e.set_item("unit", a.unit)?;
            Ok(e)
        })
        .collect::<PyResult<_>>()?;
    d.set_item("actions", actions)?;
    d.set_item("reward_terms", task.reward_terms().to_vec())?;
    let info_keys: Vec<&str> = env.info_fields().map(|f| f.name).collect();
    d.set_item("info_keys", info_keys)?;
    d.set_item("termination_names", Termination::NAMES.to_vec())?;
    let options: Vec<&str> = task.reset_options().iter().map(|o| o.0).collect();
    d.set_item("reset_options", options)?;
    let metric = task.metric();
    d.set_item("metric", metric.name)?;
    d.set_item("lower_is_better", metric.lower_is_better)?;
    d.set_item("default_vehicle", id.default_vehicle())?;
    d.set_item("control_dt", c.control_dt)?;
    d.set_item("physics_dt", c.physics_dt)?;
    d.set_item("max_episode_steps", c.max_episode_steps)?;
    d.set_item("arguments", id.keys())?;
    let defaults = id.table(&id.defaults());
    d.set_item("defaults", crate::config::table_to_py(py, &defaults)?)?;
    d.set_item("config", crate::config::table_to_py(py, &id.table(c))?)?;
    Ok(d)
}

/// The spec of a registered id with its default arguments: observation layout (names, units,
/// bounds, noise), actions, reward terms, info keys, termination names, reset options, the
/// main metric and the defaults.
#[pyfunction]
pub fn spec<'py>(py: Python<'py>, env_id: &str) -> PyResult<Bound<'py, PyDict>> {
    fn of<'py, B: PyBody>(py: Python<'py>, id: EnvId<B>) -> PyResult<Bound<'py, PyDict>> {
        let config = std::sync::Arc::new(task_config(id, None, None)?);
        let env = Env::<B>::build(config).map_err(env_error)?;
        spec_dict(py, id, &env)
    }
    match self::env_id(env_id)? {
        AnyId::Paper(id) => of(py, id),
        AnyId::Tethered(id) => of(py, id),
    }
}

/// The ids of every registered env, in order.
#[pyfunction]
pub fn env_ids() -> Vec<&'static str> {
    all_ids().collect()
}

fn snapshot_dict<'py>(
    py: Python<'py>,
    env: &Env,
    surface_x: Option<Vec<f64>>,
) -> PyResult<Bound<'py, PyDict>> {
    let sim = env.simulator();
    let s = sim.state();
    let m = sim.model();
    let d = PyDict::new(py);
    d.set_item("time", s.time)?;
    d.set_item("position", (s.position.x, s.position.y, s.position.z))?;
    d.set_item("rpy", s.rpy().to_vec())?;
    d.set_item("joints", s.joints.to_vec())?;
    d.set_item("limits", s.limits.to_vec())?;
    d.set_item("thrust", s.thrust)?;
    d.set_item("rudder", s.rudder)?;
    let sea = sim.sea();
    let wave = sea.regular().copied().unwrap_or(Wave::CALM);
    d.set_item("amplitude", wave.amplitude)?;
    d.set_item("frequency", wave.frequency)?;
    d.set_item("wavenumber", wave.wavenumber)?;
    d.set_item("phase", wave.phase)?;
    d.set_item("surface", surface(sea, surface_x, s.position.y, s.time))?;
    d.set_item(
        "semi_axes",
        m.physics.hull.semi_axes.iter().copied().collect::<Vec<_>>(),
    )?;
    d.set_item(
        "hinge",
        m.physics.wings[0].hinge.iter().copied().collect::<Vec<_>>(),
    )?;
    d.set_item("chord", m.config.wing.chord_m)?;
    d.set_item("hinge_chord_fraction", m.config.wing.hinge_chord_fraction)?;
    episode_items(&d, env)?;
    Ok(d)
}

/// The sea's surface height at `xs` (None: no points) along y, at time `t`.
fn surface(sea: &waveglider_sim::sea::Sea, xs: Option<Vec<f64>>, y: f64, t: f64) -> Vec<f64> {
    xs.unwrap_or_default()
        .iter()
        .map(|&x| sea.height(x, y, t))
        .collect()
}

/// A snapshot's episode entries: the steps, the goals, the active one and the current.
fn episode_items<B: Registered>(d: &Bound<'_, PyDict>, env: &Env<B>) -> PyResult<()> {
    d.set_item("elapsed_steps", env.elapsed_steps())?;
    let e = env.episode();
    let goals: Vec<(f64, f64)> = e.waypoints[..e.waypoint_count as usize]
        .iter()
        .map(|w| (w[0], w[1]))
        .collect();
    d.set_item("waypoints", goals)?;
    d.set_item("active_waypoint", e.active)?;
    let current = env.simulator().sea().current_params();
    d.set_item("current", (current.speed_m_s, current.direction_deg))
}

/// The float's pose, the sub's and the sea, for rendering the tethered glider.
fn tethered_snapshot<'py>(
    py: Python<'py>,
    env: &Env<TetheredSimulator>,
    surface_x: Option<Vec<f64>>,
) -> PyResult<Bound<'py, PyDict>> {
    let sim = env.simulator();
    let r = sim.reading();
    let p = &sim.physics().params;
    let d = PyDict::new(py);
    d.set_item("vehicle", "tethered")?;
    d.set_item("time", r.time)?;
    d.set_item("position", (r.position.x, r.position.y, r.position.z))?;
    d.set_item("rpy", r.rpy.to_vec())?;
    let sub = sim.sub_position();
    d.set_item("sub_position", (sub.x, sub.y, sub.z))?;
    d.set_item("sub_heading", sim.sub_heading())?;
    d.set_item("tension", sim.tension())?;
    d.set_item("joints", r.joints.to_vec())?;
    d.set_item("limits", r.limits.to_vec())?;
    d.set_item("thrust", r.thrust)?;
    d.set_item("rudder", r.rudder)?;
    d.set_item(
        "semi_axes",
        vec![
            0.5 * p.float_length,
            0.5 * p.float_beam,
            0.5 * p.float_height,
        ],
    )?;
    d.set_item("sub_length", p.sub_length)?;
    let surface = surface(Body::sea(sim), surface_x, r.position.y, r.time);
    d.set_item("surface", surface)?;
    episode_items(&d, env)?;
    Ok(d)
}

/// Either vehicle's env (held in place: a `PyEnv` holds one, so the smaller variant's
/// unused bytes cost nothing a box would save).
#[derive(Clone)]
#[allow(clippy::large_enum_variant)]
enum AnyEnv {
    Paper(Env),
    Tethered(Env<TetheredSimulator>),
}

/// `$body` with `$e` bound to the env (or batch) of whichever vehicle `$value` holds.
macro_rules! each {
    ($value:expr, $e:ident => $body:expr) => {
        match $value {
            AnyEnv::Paper($e) => $body,
            AnyEnv::Tethered($e) => $body,
        }
    };
}

/// `$body` with `$b` bound to the batch of whichever vehicle `$value` holds.
macro_rules! each_batch {
    ($value:expr, $b:ident => $body:expr) => {
        match $value {
            AnyBatch::Paper($b) => $body,
            AnyBatch::Tethered($b) => $body,
        }
    };
}

fn build_env<B: PyBody>(
    id: EnvId<B>,
    task: Option<&Bound<'_, PyDict>>,
    vehicle: Option<&Bound<'_, PyAny>>,
) -> PyResult<Env<B>> {
    let config = task_config(id, task, vehicle)?;
    Env::<B>::build(std::sync::Arc::new(config)).map_err(env_error)
}

fn reset_env<'py, B: PyBody>(
    py: Python<'py>,
    env: &mut Env<B>,
    obs: &mut [f32],
    seed: Option<u64>,
    options: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let options = reset_options(env.task(), options)?;
    env.reset(seed, &options, obs).map_err(env_error)?;
    reset_info(py, env)
}

fn step_env<'py, B: PyBody>(
    py: Python<'py>,
    env: &mut Env<B>,
    obs: &mut [f32],
    action: &[f32],
) -> PyResult<(f64, bool, bool, Bound<'py, PyDict>)> {
    // Ctrl-C during a long step (a long control period) undoes the step and raises.
    let saved = env.state();
    let (result, interrupt) = py.detach(|| catch(|| watching_signals(|| env.step(action, obs))))?;
    if let Some(err) = interrupt {
        env.set_state(&saved).map_err(env_error)?;
        env.observe(obs);
        return Err(err);
    }
    let info = result.map_err(env_error)?;
    Ok((
        info.reward,
        info.terminated,
        info.truncated,
        info_dict(py, env, &info)?,
    ))
}

fn set_env_state<B: PyBody>(
    env: &mut Env<B>,
    obs: &mut [f32],
    state: &Bound<'_, PyDict>,
) -> PyResult<()> {
    let s = env_state_from_dict::<B::State>(state)?;
    env.set_state(&s).map_err(env_error)?;
    env.observe(obs);
    Ok(())
}

/// One WaveGlider environment (the Rust task; see `waveglider.WaveGliderEnv`).
#[pyclass(name = "Env", module = "waveglider._core")]
pub struct PyEnv {
    inner: AnyEnv,
    obs: Vec<f32>,
}

#[pymethods]
impl PyEnv {
    #[new]
    #[pyo3(signature = (task=None, vehicle=None, env_id="WaveGlider-v0"))]
    fn new(
        task: Option<&Bound<'_, PyDict>>,
        vehicle: Option<&Bound<'_, PyAny>>,
        env_id: &str,
    ) -> PyResult<Self> {
        let inner = match self::env_id(env_id)? {
            AnyId::Paper(id) => AnyEnv::Paper(build_env(id, task, vehicle)?),
            AnyId::Tethered(id) => AnyEnv::Tethered(build_env(id, task, vehicle)?),
        };
        let obs = vec![0.0; each!(&inner, e => e.obs_dim())];
        Ok(PyEnv { inner, obs })
    }

    #[pyo3(signature = (seed=None, options=None))]
    fn reset<'py>(
        slf: &Bound<'py, Self>,
        py: Python<'py>,
        seed: Option<&Bound<'py, PyAny>>,
        options: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<(Bound<'py, PyArray1<f32>>, Bound<'py, PyDict>)> {
        let seed = optional_integer("seed", seed, 0, u64::MAX)?;
        let mut this = slf.try_borrow_mut().map_err(|_| busy("environment"))?;
        let PyEnv { inner, obs } = &mut *this;
        let info = each!(inner, e => reset_env(py, e, obs, seed, options))?;
        Ok((PyArray1::from_slice(py, obs), info))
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
        let PyEnv { inner, obs } = &mut *this;
        let (reward, terminated, truncated, info) =
            each!(inner, e => step_env(py, e, obs, &action))?;
        Ok((
            PyArray1::from_slice(py, obs),
            reward,
            terminated,
            truncated,
            info,
        ))
    }

    /// (low, high) observation bounds.
    fn observation_bounds<'py>(
        &self,
        py: Python<'py>,
    ) -> (Bound<'py, PyArray1<f32>>, Bound<'py, PyArray1<f32>>) {
        each!(&self.inner, e => bounds(py, e))
    }

    /// The spec of this env (its layout and arguments as configured).
    fn spec<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        each!(&self.inner, e => spec_dict(py, e.id(), e))
    }

    /// The control period (s).
    #[getter]
    fn control_dt(&self) -> f64 {
        each!(&self.inner, e => e.config().control_dt)
    }

    #[getter]
    fn action_dim(&self) -> usize {
        each!(&self.inner, e => e.action_dim())
    }

    #[getter]
    fn energy_weight(&self) -> f64 {
        each!(&self.inner, e => e.config().energy_weight)
    }

    /// The full state (simulator, random stream, sea, episode) as plain data.
    fn get_state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        each!(&self.inner, e => env_state_to_dict(py, &e.state()))
    }

    /// Restores a state from `get_state`; stepping on is bitwise what it would have been.
    fn set_state(slf: &Bound<'_, Self>, state: &Bound<'_, PyDict>) -> PyResult<()> {
        let mut this = slf.try_borrow_mut().map_err(|_| busy("environment"))?;
        let PyEnv { inner, obs } = &mut *this;
        each!(inner, e => set_env_state(e, obs, state))
    }

    /// The current observation.
    fn observe<'py>(&mut self, py: Python<'py>) -> Bound<'py, PyArray1<f32>> {
        let PyEnv { inner, obs } = self;
        each!(inner, e => e.observe(obs));
        PyArray1::from_slice(py, obs)
    }

    /// The pose and sea, for rendering: a dict of floats and tuples; `surface` holds the
    /// sea's surface height at the points `surface_x` along the hull's y.
    #[pyo3(signature = (surface_x=None))]
    fn snapshot<'py>(
        &self,
        py: Python<'py>,
        surface_x: Option<Vec<f64>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        match &self.inner {
            AnyEnv::Paper(e) => Simulator::snapshot(py, e, surface_x),
            AnyEnv::Tethered(e) => TetheredSimulator::snapshot(py, e, surface_x),
        }
    }
}

/// Either vehicle's batch.
enum AnyBatch {
    Paper(Batch),
    Tethered(Batch<TetheredSimulator>),
}

fn build_batch<B: PyBody>(
    id: EnvId<B>,
    task: Option<&Bound<'_, PyDict>>,
    vehicle: Option<&Bound<'_, PyAny>>,
    num_envs: usize,
    num_threads: usize,
    mode: AutoresetMode,
    kernel: Kernel,
) -> PyResult<(Batch<B>, f64)> {
    let config = task_config(id, task, vehicle)?;
    let energy_weight = config.energy_weight;
    let mut inner = Batch::<B>::build(config, num_envs, num_threads, mode).map_err(env_error)?;
    inner.set_kernel(kernel);
    Ok((inner, energy_weight))
}

/// Env `index` of `batch`, or an error naming the index and the range.
fn env_at<B: Registered>(batch: &Batch<B>, index: usize) -> PyResult<&Env<B>> {
    let n = batch.len();
    batch
        .envs()
        .get(index)
        .ok_or_else(|| invalid_input(format!("index must be in [0, {n}), got {index}")))
}

fn copy_into<B: Registered>(
    this: &mut Batch<B>,
    source: &Batch<B>,
    index: usize,
    lanes: Option<Vec<usize>>,
) -> PyResult<()> {
    let state = env_at(source, index)?.state();
    let (src_id, src_obs, src_act) = (source.envs()[0].id(), source.obs_dim(), source.action_dim());
    let id = this.envs()[0].id();
    if src_id.id != id.id || src_obs != this.obs_dim() || src_act != this.action_dim() {
        return Err(invalid_input(format!(
            "source: expected a batch of {} with {} observation and {} action entries, got \
             {} with {src_obs} and {src_act}",
            id.id,
            this.obs_dim(),
            this.action_dim(),
            src_id.id
        )));
    }
    let lanes = lanes.unwrap_or_else(|| (0..this.len()).collect());
    this.load_state(&state, &lanes).map_err(env_error)
}

#[allow(clippy::type_complexity)]
fn rollout_batch<'py, B: Registered>(
    py: Python<'py>,
    inner: &mut Batch<B>,
    actions: numpy::PyReadonlyArray3<'py, f32>,
) -> PyResult<(
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<i64>>,
    Bound<'py, PyArray1<bool>>,
)> {
    let n = inner.len();
    let shape = actions.shape().to_vec();
    let a = inner.action_dim();
    if shape[0] != n || shape[2] != a || shape[1] == 0 {
        return Err(invalid_input(format!(
            "actions: expected shape ({n}, horizon ≥ 1, {a}), got ({}, {}, {})",
            shape[0], shape[1], shape[2]
        )));
    }
    let flat: Vec<f32> = actions.as_array().iter().copied().collect();
    let horizon = shape[1];
    let mut returns = vec![0.0f64; n];
    let mut steps = vec![0u32; n];
    let mut ended = vec![false; n];
    let result = py.detach(|| {
        catch(|| {
            inner.rollout(
                &flat,
                horizon,
                &mut returns,
                &mut steps,
                &mut ended,
                &mut signalled,
            )
        })
    })?;
    match result {
        Err(EnvError::Interrupted) => return Err(take_pending()),
        other => other.map_err(env_error)?,
    }
    Ok((
        PyArray1::from_vec(py, returns),
        PyArray1::from_iter(py, steps.into_iter().map(i64::from)),
        PyArray1::from_vec(py, ended),
    ))
}

fn reset_batch<'py, B: Registered>(
    py: Python<'py>,
    inner: &mut Batch<B>,
    seed: Option<u64>,
    options: Option<&Bound<'py, PyDict>>,
    mask: Option<Vec<bool>>,
) -> PyResult<(Bound<'py, PyArray2<f32>>, Bound<'py, PyDict>)> {
    let options = reset_options(inner.envs()[0].task(), options)?;
    // Ctrl-C between chunks of envs undoes the reset and raises.
    match py.detach(|| {
        catch(|| inner.reset_interruptible(seed, &options, mask.as_deref(), &mut signalled))
    })? {
        Err(EnvError::Interrupted) => return Err(take_pending()),
        other => other.map_err(env_error)?,
    }
    let n = inner.len();
    let d = inner.obs_dim();
    let info = stacked_reset_info(py, inner.envs().iter())?;
    Ok((observations(py, inner.observations(), n, d)?, info))
}

#[allow(clippy::type_complexity)]
fn step_batch<'py, B: Registered>(
    py: Python<'py>,
    inner: &mut Batch<B>,
    actions: &[f32],
    obs_out: Option<&Bound<'py, PyAny>>,
) -> PyResult<(
    Bound<'py, PyArray2<f32>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<bool>>,
    Bound<'py, PyArray1<bool>>,
    Bound<'py, PyDict>,
)> {
    let n = inner.len();
    let d = inner.obs_dim();
    // Ctrl-C between chunks of envs undoes the step and raises the interpreter's
    // exception; a completed step is bitwise the uninterrupted one.
    let interrupted = |r: Result<(), EnvError>| match r {
        Err(EnvError::Interrupted) => Err(take_pending()),
        other => other.map_err(env_error),
    };
    let obs = match obs_out {
        Some(out) => {
            let out = observation_buffer(out, n, d)?;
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
            observations(py, inner.observations(), n, d)?
        }
    };
    let slots = inner.slots();
    let lead = &inner.envs()[0];
    let task = lead.task();
    let arrays = PyDict::new(py);
    for field in lead.info_fields() {
        match field.get {
            InfoGet::Float(f) => arrays.set_item(
                field.name,
                PyArray1::from_iter(py, slots.iter().map(|s| f(&s.info))),
            )?,
            InfoGet::Int(f) => arrays.set_item(
                field.name,
                PyArray1::from_iter(py, slots.iter().map(|s| f(&s.info))),
            )?,
        }
    }
    for (k, name) in task.reward_terms().iter().enumerate() {
        arrays.set_item(
            *name,
            PyArray1::from_iter(py, slots.iter().map(|s| s.info.terms[k])),
        )?;
    }
    arrays.set_item(
        "termination_code",
        PyArray1::from_iter(py, slots.iter().map(|s| s.info.termination.code())),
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
            observations(py, inner.final_observations(), n, d)?,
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

/// A batch of environments stepped in parallel (see `waveglider.WaveGliderVectorEnv`).
#[pyclass(name = "Batch", module = "waveglider._core")]
pub struct PyBatch {
    inner: AnyBatch,
    energy_weight: f64,
    /// The actions, copied here under the GIL before it is released (another Python thread
    /// could write the caller's array meanwhile); reused, so a step does not allocate.
    actions: Vec<f32>,
}

#[pymethods]
impl PyBatch {
    #[new]
    #[pyo3(signature = (num_envs, num_threads=None, same_step=false, task=None, vehicle=None, env_id="WaveGlider-v0", kernel=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        num_envs: &Bound<'_, PyAny>,
        num_threads: Option<&Bound<'_, PyAny>>,
        same_step: bool,
        task: Option<&Bound<'_, PyDict>>,
        vehicle: Option<&Bound<'_, PyAny>>,
        env_id: &str,
        kernel: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let kernel = kernel_arg(kernel)?;
        let num_envs = integer("num_envs", num_envs, 1, MAX_ENVS as u64)? as usize;
        let num_threads =
            optional_integer("num_threads", num_threads, 0, 1024)?.unwrap_or(0) as usize;
        let mode = if same_step {
            AutoresetMode::SameStep
        } else {
            AutoresetMode::NextStep
        };
        let (inner, energy_weight) = match self::env_id(env_id)? {
            AnyId::Paper(id) => {
                let (b, w) = build_batch(id, task, vehicle, num_envs, num_threads, mode, kernel)?;
                (AnyBatch::Paper(b), w)
            }
            AnyId::Tethered(id) => {
                let (b, w) = build_batch(id, task, vehicle, num_envs, num_threads, mode, kernel)?;
                (AnyBatch::Tethered(b), w)
            }
        };
        Ok(PyBatch {
            inner,
            energy_weight,
            actions: Vec::new(),
        })
    }

    #[getter]
    fn num_envs(&self) -> usize {
        each_batch!(&self.inner, b => b.len())
    }

    #[getter]
    fn num_threads(&self) -> usize {
        each_batch!(&self.inner, b => b.num_threads())
    }

    /// The kernel asked for (`"auto"` or `"scalar"`).
    #[getter]
    fn kernel(&self) -> &'static str {
        each_batch!(&self.inner, b => b.kernel().name())
    }

    /// What the kernel runs on this machine (`"scalar"`, `"avx2 x4"`, `"portable x4"`).
    #[getter]
    fn kernel_resolved(&self) -> String {
        each_batch!(&self.inner, b => b.kernel_resolved())
    }

    #[getter]
    fn action_dim(&self) -> usize {
        each_batch!(&self.inner, b => b.action_dim())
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
        each_batch!(&self.inner, b => bounds(py, &b.envs()[0]))
    }

    /// The spec of the batch's envs (their layout and arguments as configured).
    fn spec<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        each_batch!(&self.inner, b => spec_dict(py, b.envs()[0].id(), &b.envs()[0]))
    }

    /// Observation length per env.
    #[getter]
    fn obs_dim(&self) -> usize {
        each_batch!(&self.inner, b => b.obs_dim())
    }

    /// The control period (s).
    #[getter]
    fn control_dt(&self) -> f64 {
        each_batch!(&self.inner, b => b.envs()[0].config().control_dt)
    }

    /// The full state of env `index` (as `Env.get_state`).
    fn get_state<'py>(&self, py: Python<'py>, index: usize) -> PyResult<Bound<'py, PyDict>> {
        each_batch!(&self.inner, b => env_state_to_dict(py, &env_at(b, index)?.state()))
    }

    /// Restores env `index` from a state of `get_state`.
    fn set_state(slf: &Bound<'_, Self>, index: usize, state: &Bound<'_, PyDict>) -> PyResult<()> {
        let mut this = slf
            .try_borrow_mut()
            .map_err(|_| busy("vector environment"))?;
        match &mut this.inner {
            AnyBatch::Paper(b) => b
                .set_env_state(index, &env_state_from_dict(state)?)
                .map_err(env_error),
            AnyBatch::Tethered(b) => b
                .set_env_state(index, &env_state_from_dict(state)?)
                .map_err(env_error),
        }
    }

    /// Copies env `index` of `source` (this batch or another of the same id and arguments)
    /// into the envs `lanes` of this one (default: every env), in the core: bitwise
    /// `set_state(l, source.get_state(index))` on each lane, without the dict.
    #[pyo3(signature = (source, index, lanes=None))]
    fn copy_state(
        slf: &Bound<'_, Self>,
        source: &Bound<'_, PyBatch>,
        index: usize,
        lanes: Option<Vec<usize>>,
    ) -> PyResult<()> {
        if source.is(slf) {
            let mut this = slf
                .try_borrow_mut()
                .map_err(|_| busy("vector environment"))?;
            return each_batch!(&mut this.inner, b => {
                let state = env_at(b, index)?.state();
                let lanes = lanes.unwrap_or_else(|| (0..b.len()).collect());
                b.load_state(&state, &lanes).map_err(env_error)
            });
        }
        let src = source
            .try_borrow()
            .map_err(|_| busy("vector environment"))?;
        let mut this = slf
            .try_borrow_mut()
            .map_err(|_| busy("vector environment"))?;
        match (&mut this.inner, &src.inner) {
            (AnyBatch::Paper(b), AnyBatch::Paper(s)) => copy_into(b, s, index, lanes),
            (AnyBatch::Tethered(b), AnyBatch::Tethered(s)) => copy_into(b, s, index, lanes),
            (b, s) => {
                let id = each_batch!(b, b => b.envs()[0].id().id);
                let sid = each_batch!(s, s => s.envs()[0].id().id);
                Err(invalid_input(format!(
                    "source: expected a batch of {id}, got a batch of {sid}"
                )))
            }
        }
    }

    /// Steps every env `horizon` times with its own actions (N, horizon, action_dim) float32
    /// in one call, without Python between the steps: (returns (N,) float64, the sum of each
    /// env's rewards up to the end of its episode; steps (N,) int64 counted; ended (N,) bool).
    #[allow(clippy::type_complexity)]
    fn rollout<'py>(
        slf: &Bound<'py, Self>,
        py: Python<'py>,
        actions: numpy::PyReadonlyArray3<'py, f32>,
    ) -> PyResult<(
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<i64>>,
        Bound<'py, PyArray1<bool>>,
    )> {
        let mut this = slf
            .try_borrow_mut()
            .map_err(|_| busy("vector environment"))?;
        each_batch!(&mut this.inner, b => rollout_batch(py, b, actions))
    }

    /// The current observations (N × obs_dim), a new array.
    fn observations<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        each_batch!(&self.inner, b => observations(py, b.observations(), b.len(), b.obs_dim()))
    }

    /// The pose and sea of env `index`, for rendering (as `Env.snapshot`).
    #[pyo3(signature = (index, surface_x=None))]
    fn snapshot<'py>(
        &self,
        py: Python<'py>,
        index: usize,
        surface_x: Option<Vec<f64>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        match &self.inner {
            AnyBatch::Paper(b) => Simulator::snapshot(py, env_at(b, index)?, surface_x),
            AnyBatch::Tethered(b) => TetheredSimulator::snapshot(py, env_at(b, index)?, surface_x),
        }
    }

    /// Resets the envs (those where `mask` is true, or all); env i gets seed + i.
    #[pyo3(signature = (seed=None, options=None, mask=None))]
    fn reset<'py>(
        slf: &Bound<'py, Self>,
        py: Python<'py>,
        seed: Option<&Bound<'py, PyAny>>,
        options: Option<&Bound<'py, PyDict>>,
        mask: Option<Vec<bool>>,
    ) -> PyResult<(Bound<'py, PyArray2<f32>>, Bound<'py, PyDict>)> {
        let seed = optional_integer("seed", seed, 0, u64::MAX)?;
        let mut this = slf
            .try_borrow_mut()
            .map_err(|_| busy("vector environment"))?;
        each_batch!(&mut this.inner, b => reset_batch(py, b, seed, options, mask))
    }

    /// The reset infos of the envs at `indices` (in that order), stacked as `reset` stacks
    /// them: what the latest reset of each drew, an autoreset's included. Reads only.
    fn reset_infos<'py>(
        &self,
        py: Python<'py>,
        indices: Vec<usize>,
    ) -> PyResult<Bound<'py, PyDict>> {
        each_batch!(&self.inner, b => {
            let envs = indices
                .iter()
                .map(|&i| env_at(b, i))
                .collect::<PyResult<Vec<_>>>()?;
            stacked_reset_info(py, envs.into_iter())
        })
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
        // `as_slice` also accepts Fortran order, whose memory is not row-major.
        if !actions.is_c_contiguous() {
            return Err(invalid_input("actions must be a C-contiguous array".into()));
        }
        let slice = actions
            .as_slice()
            .map_err(|_| invalid_input("actions must be a C-contiguous array".into()))?;
        this.actions.clear();
        this.actions.extend_from_slice(slice);
        let PyBatch { inner, actions, .. } = this;
        each_batch!(inner, b => step_batch(py, b, actions, obs_out))
    }
}

/// `out` as a float32 array of shape (n, d), or an error naming `obs_out`.
fn observation_buffer<'py>(
    out: &Bound<'py, PyAny>,
    n: usize,
    d: usize,
) -> PyResult<Bound<'py, PyArray2<f32>>> {
    let array = out.cast::<PyArray2<f32>>().map_err(|_| {
        invalid_input(format!(
            "obs_out must be a float32 numpy array of shape ({n}, {d}), got {}",
            out.repr().map(|r| r.to_string()).unwrap_or_default()
        ))
    })?;
    let shape = array.shape();
    if shape != [n, d] {
        return Err(invalid_input(format!(
            "obs_out must have shape ({n}, {d}), got {shape:?}"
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
    d: usize,
) -> PyResult<Bound<'py, PyArray2<f32>>> {
    PyArray1::from_slice(py, flat)
        .reshape([n, d])
        .map_err(|e| invalid_input(e.to_string()))
}

/// The `kernel` argument: None or one of [`Kernel::NAMES`].
fn kernel_arg(kernel: Option<&Bound<'_, PyAny>>) -> PyResult<Kernel> {
    let Some(obj) = kernel else {
        return Ok(Kernel::Auto);
    };
    let expected = Kernel::NAMES
        .iter()
        .map(|n| format!("'{n}'"))
        .collect::<Vec<_>>()
        .join(" or ");
    let name: String = obj.extract().map_err(|_| {
        invalid_input(format!(
            "kernel must be {expected}, got {}",
            obj.repr().map(|r| r.to_string()).unwrap_or_default()
        ))
    })?;
    Kernel::from_name(&name)
        .ok_or_else(|| invalid_input(format!("kernel must be {expected}, got '{name}'")))
}
