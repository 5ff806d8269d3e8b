//! Simulator and environment states as plain Python dicts, and back.

use nalgebra::{Quaternion, Vector3, Vector6};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use waveglider_env::draw::{Episode, SeaState};
use waveglider_env::env::EnvState;
use waveglider_env::rng::StreamPosition;
use waveglider_env::sensed::{MAX_HISTORY, MOTION_LEN, MotionHistory};
use waveglider_sim::state::CommandKeys;
use waveglider_sim::state::envelope::QUATERNION_NORM_TOLERANCE;
use waveglider_sim::vehicle::tethered::Carried;
use waveglider_sim::vehicle::tethered::physics::{COUNT, Coordinates};
use waveglider_sim::{Command, State};

use crate::config::type_name;
use crate::errors::invalid_input;

/// `d[key]` converted, or an `InvalidInputError` naming the key.
pub fn get<T: for<'a, 'py> FromPyObject<'a, 'py>>(d: &Bound<'_, PyDict>, key: &str) -> PyResult<T> {
    let item = d
        .get_item(key)?
        .ok_or_else(|| invalid_input(format!("state: missing key `{key}`")))?;
    item.extract::<T>().map_err(|_| {
        invalid_input(format!(
            "state[`{key}`]: cannot convert a {} to the expected type",
            type_name(&item)
        ))
    })
}

/// `d[key]`, or `default` when the key is absent (states saved before the key existed).
fn get_or<T: for<'a, 'py> FromPyObject<'a, 'py>>(
    d: &Bound<'_, PyDict>,
    key: &str,
    default: T,
) -> PyResult<T> {
    if d.contains(key)? {
        get(d, key)
    } else {
        Ok(default)
    }
}

/// A simulator state and command as a dict, keyed by [`State::KEYS`] and
/// [`CommandKeys::KEYS`] (and `rpy`, derived, for reading only).
pub fn sim_state_to_dict<'py>(
    py: Python<'py>,
    s: &State,
    c: &Command,
) -> PyResult<Bound<'py, PyDict>> {
    let (k, ck) = (State::KEYS, CommandKeys::KEYS);
    let d = PyDict::new(py);
    let q = &s.attitude;
    d.set_item(k.time, s.time)?;
    d.set_item(k.position, (s.position.x, s.position.y, s.position.z))?;
    d.set_item(k.attitude, (q.w, q.i, q.j, q.k))?;
    d.set_item("rpy", s.rpy().to_vec())?;
    d.set_item(k.joints, s.joints.to_vec())?;
    d.set_item(k.twist, s.twist.iter().copied().collect::<Vec<_>>())?;
    d.set_item(k.joint_rates, s.joint_rates.to_vec())?;
    d.set_item(k.limits, s.limits.to_vec())?;
    d.set_item(k.thrust, s.thrust)?;
    d.set_item(k.propeller_energy, s.propeller_energy)?;
    d.set_item(ck.limits, c.limits.to_vec())?;
    d.set_item(ck.thrust, c.thrust)?;
    d.set_item(k.rudder, s.rudder)?;
    d.set_item(k.rudder_energy, s.rudder_energy)?;
    d.set_item(ck.rudder, c.rudder)?;
    Ok(d)
}

/// A simulator state and command from a dict made by [`sim_state_to_dict`] (`rpy` ignored).
pub fn sim_state_from_dict(d: &Bound<'_, PyDict>) -> PyResult<(State, Command)> {
    let (k, ck) = (State::KEYS, CommandKeys::KEYS);
    let position: [f64; 3] = get(d, k.position)?;
    let q: [f64; 4] = get(d, k.attitude)?;
    let twist: [f64; 6] = get(d, k.twist)?;
    let s = State {
        time: get(d, k.time)?,
        position: Vector3::from(position),
        attitude: Quaternion::new(q[0], q[1], q[2], q[3]),
        joints: get(d, k.joints)?,
        twist: Vector6::from_row_slice(&twist),
        joint_rates: get(d, k.joint_rates)?,
        limits: get(d, k.limits)?,
        thrust: get(d, k.thrust)?,
        propeller_energy: get(d, k.propeller_energy)?,
        rudder: get_or(d, k.rudder, 0.0)?,
        rudder_energy: get_or(d, k.rudder_energy, 0.0)?,
    };
    let norm = s.attitude.norm();
    let unit = (norm - 1.0).abs() <= QUATERNION_NORM_TOLERANCE; // false for NaN too
    if !unit {
        return Err(invalid_input(format!(
            "state[`{}`] must be a unit quaternion, got norm {norm}",
            k.attitude
        )));
    }
    let command = Command {
        limits: get(d, ck.limits)?,
        thrust: get(d, ck.thrust)?,
        rudder: get_or(d, ck.rudder, 0.0)?,
    };
    Ok((s, command))
}

/// A vehicle's simulator state with its command as a dict, and back.
pub trait SimDict: Sized {
    /// The dict.
    fn to_dict<'py>(&self, py: Python<'py>, command: &Command) -> PyResult<Bound<'py, PyDict>>;
    /// From a dict made by [`SimDict::to_dict`], or an `InvalidInputError` naming the key.
    fn from_dict(d: &Bound<'_, PyDict>) -> PyResult<(Self, Command)>;
}

/// The paper's vehicle: [`sim_state_to_dict`].
impl SimDict for State {
    fn to_dict<'py>(&self, py: Python<'py>, command: &Command) -> PyResult<Bound<'py, PyDict>> {
        sim_state_to_dict(py, self, command)
    }
    fn from_dict(d: &Bound<'_, PyDict>) -> PyResult<(Self, Command)> {
        sim_state_from_dict(d)
    }
}

/// The tethered glider: `time`, `coordinates` (its integrated coordinates, docs/model.md
/// §9's layout), `limits`, `rudder` and the command's keys.
impl SimDict for Carried {
    fn to_dict<'py>(&self, py: Python<'py>, c: &Command) -> PyResult<Bound<'py, PyDict>> {
        let ck = CommandKeys::KEYS;
        let d = PyDict::new(py);
        d.set_item("time", self.time)?;
        d.set_item("coordinates", self.y.iter().copied().collect::<Vec<_>>())?;
        d.set_item("limits", self.limits.to_vec())?;
        d.set_item("rudder", self.rudder)?;
        d.set_item(ck.limits, c.limits.to_vec())?;
        d.set_item(ck.thrust, c.thrust)?;
        d.set_item(ck.rudder, c.rudder)?;
        Ok(d)
    }
    fn from_dict(d: &Bound<'_, PyDict>) -> PyResult<(Self, Command)> {
        let ck = CommandKeys::KEYS;
        let y: Vec<f64> = get(d, "coordinates")?;
        if y.len() != COUNT {
            return Err(invalid_input(format!(
                "state[`coordinates`] must hold {COUNT} floats, got {}",
                y.len()
            )));
        }
        let carried = Carried {
            y: Coordinates::from_column_slice(&y),
            time: get(d, "time")?,
            limits: get(d, "limits")?,
            rudder: get(d, "rudder")?,
        };
        let command = Command {
            limits: get(d, ck.limits)?,
            thrust: get(d, ck.thrust)?,
            rudder: get(d, ck.rudder)?,
        };
        Ok((carried, command))
    }
}

/// An environment state as a dict: the simulator's, plus the random stream, the sea and the
/// episode's bookkeeping.
pub fn env_state_to_dict<'py, S: SimDict>(
    py: Python<'py>,
    s: &EnvState<S>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("sim", s.sim.to_dict(py, &s.command)?)?;
    d.set_item("rng_seed", s.rng.seed)?;
    d.set_item("rng_draws", s.rng.draws)?;
    d.set_item("sea", (s.sea.amplitude, s.sea.frequency, s.sea.phase))?;
    d.set_item("episode", s.episode.to_array().to_vec())?;
    d.set_item("noise_seed", s.noise.seed)?;
    d.set_item("noise_draws", s.noise.draws)?;
    d.set_item("elapsed_steps", s.elapsed_steps)?;
    d.set_item("ready", s.ready)?;
    d.set_item("history", s.history.to_vec())?;
    d.set_item("history_filled", s.history.filled)?;
    Ok(d)
}

/// An environment state from a dict made by [`env_state_to_dict`].
pub fn env_state_from_dict<S: SimDict>(d: &Bound<'_, PyDict>) -> PyResult<EnvState<S>> {
    let sim = d
        .get_item("sim")?
        .ok_or_else(|| invalid_input("state: missing key `sim`".into()))?;
    let sim = sim
        .cast::<PyDict>()
        .map_err(|_| invalid_input("state[`sim`] must be a dict".into()))?;
    let (sim, command) = S::from_dict(sim)?;
    let (amplitude, frequency, phase): (f64, f64, f64) = get(d, "sea")?;
    Ok(EnvState {
        sim,
        command,
        rng: StreamPosition {
            seed: get(d, "rng_seed")?,
            draws: get(d, "rng_draws")?,
        },
        sea: SeaState {
            amplitude,
            frequency,
            phase,
        },
        // States saved before the irregular-sea tasks existed have no episode: the default.
        episode: match d.get_item("episode")? {
            Some(e) => {
                let values: Vec<f64> = e.extract().map_err(|_| {
                    invalid_input("state[`episode`] must be a list of floats".into())
                })?;
                Episode::from_array(&values).map_err(invalid_input)?
            }
            None => Episode::default(),
        },
        noise: StreamPosition {
            seed: get_or(d, "noise_seed", 0)?,
            draws: get_or(d, "noise_draws", 0)?,
        },
        elapsed_steps: get(d, "elapsed_steps")?,
        ready: get(d, "ready")?,
        // States saved before the motion history existed have none: an empty one.
        history: match d.get_item("history")? {
            Some(h) => {
                let values: Vec<f32> = h.extract().map_err(|_| {
                    invalid_input("state[`history`] must be a list of floats".into())
                })?;
                MotionHistory::from_slice(&values, get_or(d, "history_filled", false)?).ok_or_else(
                    || {
                        invalid_input(format!(
                            "state[`history`] must hold {} floats, got {}",
                            MOTION_LEN * (MAX_HISTORY + 1),
                            values.len()
                        ))
                    },
                )?
            }
            None => MotionHistory::default(),
        },
    })
}
