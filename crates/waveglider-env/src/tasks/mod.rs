//! The tasks (docs/tasks.md): which mission an env flies. Each is one file implementing
//! [`Task`]: its arguments and their defaults, its episode draw, its observation, its actions,
//! its reward terms, its info and reset-option schema and its main metric. [`crate::env::Env`]
//! and [`crate::batch::Batch`] run one loop over any of them (command → physics → end →
//! the task's reward and observation) and never ask which one it is.
//!
//! - [`upwave::Upwave`] (`WaveGlider-v0`, `WaveGliderWings-v0`): the paper's vehicle heading
//!   into one regular wave; unchanged since v0.
//! - [`transit::Transit`] (`WaveGlider-v1`, `WaveGliderWings-v1`): upwave transit of the
//!   `stabilised` vehicle (rudder and fin) in an irregular, directional sea with a current.
//! - [`waypoint::Waypoint`] (`WaveGliderWaypoint-v0`): a course of waypoints all around the
//!   compass relative to the mean waves.
//! - [`station::Station`] (`WaveGliderStation-v0`): holding station near a point.
//!
//! A registered id ([`ENV_IDS`]) names one task with the defaults that differ between ids of
//! it. Adding a task: its file here, one `pub mod` line and one [`ENV_IDS`] entry
//! (docs/adding-a-task.md).

pub mod sea;
pub mod station;
pub mod transit;
pub mod upwave;
pub mod waypoint;

use waveglider_sim::{Command, ConfigError, Simulator};

use crate::action::ActionEntry;
use crate::body::{Body, ConfigOf};
use crate::config::{EnvConfig, PHYSICS_DT, VehicleConfig};
use crate::core::{EnvCore, StepStart};
use crate::draw::{Episode, SeaState};
use crate::episode::Termination;
use crate::error::EnvError;
use crate::info::{InfoField, MAX_REWARD_TERMS, PRIVILEGED_LEN, ResetValue};
use crate::observation::Entry;
use crate::rng::Stream;
use crate::sensed::SensedEntry;

/// A reset option's name and accepted range.
pub type OptionRange = (&'static str, [f64; 2]);

/// The main metric of the fast ids (`WaveGlider-v2`, `WaveGliderWings-v2`,
/// `WaveGliderWaypoint-v1`, `WaveGliderStation-v1`): the episode's return, the sum of the
/// rewards, so that the metric ranks policies as the reward trains them.
pub const RETURN: Metric = Metric {
    name: "episode return",
    lower_is_better: false,
};

/// Which ids of a task: the first ones keep the reward, metric and defaults they were
/// published with; the fast ones ([`RETURN`] as the metric, harder defaults where a
/// baseline reached the ceiling) are new ids, so they may differ.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Release {
    /// `WaveGlider-v1`, `WaveGliderWings-v1`, `WaveGliderWaypoint-v0`, `WaveGliderStation-v0`.
    First,
    /// `WaveGlider-v2`, `WaveGliderWings-v2`, `WaveGliderWaypoint-v1`, `WaveGliderStation-v1`.
    Fast,
}

impl Release {
    /// `first` for the first ids, `fast` for the fast ones.
    pub fn pick<T>(self, first: T, fast: T) -> T {
        match self {
            Release::First => first,
            Release::Fast => fast,
        }
    }

    /// The main metric: the first ids' own, or [`RETURN`] on the fast ids.
    pub fn metric(self, first: Metric) -> Metric {
        self.pick(first, RETURN)
    }
}

/// A task's main metric for comparing policies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Metric {
    /// Name and unit.
    pub name: &'static str,
    /// Whether a lower value is better.
    pub lower_is_better: bool,
}

/// What a step's reward part computed.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Outcome {
    /// The reward.
    pub reward: f64,
    /// Progress during the step (m), as the task measures it.
    pub progress_m: f64,
    /// Electrical energy during the step (J).
    pub energy_j: f64,
    /// The reward terms in [`Task::reward_terms`] order (unused entries 0).
    pub terms: [f64; MAX_REWARD_TERMS],
    /// Distance to the active goal after the step (m; 0 without one).
    pub distance_m: f64,
}

/// A mission: everything that differs between tasks, and nothing the loop shares, for the
/// vehicle `B` (a task written over [`Body`] serves every vehicle).
///
/// The env calls, per episode: [`Task::reset`] then [`Task::observe`]; per step:
/// [`Task::command`], the physics, the shared termination check, [`Task::outcome`] (which may
/// end the episode, e.g. on completing a course) and [`Task::observe`].
pub trait Task<B: Body = Simulator>: Send + Sync + 'static {
    /// The task's name (`spec["task"]`).
    fn name(&self) -> &'static str;

    /// The arguments this task takes besides [`COMMON_KEYS`] (and `vehicle`).
    fn arguments(&self) -> Vec<&'static str>;

    /// The vehicle preset an env of this task starts from when `vehicle` is not given (or is
    /// a dict of overrides without a `preset`).
    fn default_vehicle(&self) -> &'static str;

    /// The task's defaults on top of the shared ones (`base`).
    fn defaults(&self, base: ConfigOf<B>) -> ConfigOf<B>;

    /// Checks the task's own arguments (the shared ones are checked by
    /// [`EnvConfig::validate_common`]).
    fn validate(&self, config: &ConfigOf<B>) -> Result<(), ConfigError>;

    /// Checks that every model the task's episodes can draw is stable (called once, when the
    /// env is built; `sim` is left unperturbed).
    fn check_model(&self, _config: &ConfigOf<B>, _sim: &mut B) -> Result<(), ConfigError> {
        Ok(())
    }

    /// The action entries for `config` (a ∈ [−1, 1] each, mapped linearly onto [low, high]).
    fn actions(&self, config: &ConfigOf<B>) -> Vec<ActionEntry>;

    /// The sensed observation's layout (empty when the task writes its own observation).
    fn sensed_layout(&self, config: &ConfigOf<B>) -> Vec<SensedEntry>;

    /// The observation's entries in order (name, unit, bounds as clipped) with each one's
    /// noise σ at `sensor_noise = 1`.
    fn observation(&self, core: &EnvCore<B>) -> Vec<(Entry, f64)>;

    /// Names of the reward terms, in the order they are summed.
    fn reward_terms(&self) -> &'static [&'static str];

    /// The step info's entries besides the reward terms and `termination`, in order.
    fn info(&self) -> &'static [InfoField];

    /// The privileged info's entries `config` asks for ([`crate::info::PRIVILEGED`] when
    /// its `privileged_info` is set and the task has them), after [`Task::info`]'s.
    fn privileged_fields(&self, _config: &ConfigOf<B>) -> &'static [InfoField] {
        &[]
    }

    /// The privileged values of the current state, in [`Task::privileged_fields`] order
    /// (only called when there are fields).
    fn privileged(&self, _core: &EnvCore<B>) -> [f64; PRIVILEGED_LEN] {
        [0.0; PRIVILEGED_LEN]
    }

    /// The reset options with their accepted ranges, in order.
    fn reset_options(&self) -> &'static [OptionRange];

    /// The main metric.
    fn metric(&self) -> Metric;

    /// What the latest reset drew, for the reset info, in order.
    fn reset_info(&self, core: &EnvCore<B>) -> Vec<(&'static str, ResetValue)>;

    /// Starts an episode: draws from `core.rng` (or takes from `options`, one value or None
    /// per [`Task::reset_options`] entry, already range-checked) the sea, the goals and the
    /// start, and installs them on the simulator. The observation follows.
    fn reset(&self, core: &mut EnvCore<B>, options: &[Option<f64>]) -> Result<(), EnvError>;

    /// Checks a saved draw before [`Task::install`] puts it back.
    fn check_saved(&self, _sea: &SeaState, _episode: &Episode) -> Result<(), EnvError> {
        Ok(())
    }

    /// Installs a drawn sea (and model factors) on the simulator.
    fn install(
        &self,
        config: &ConfigOf<B>,
        sim: &mut B,
        sea: &SeaState,
        episode: &Episode,
    ) -> Result<(), ConfigError>;

    /// The simulator command for a validated action.
    fn command(&self, core: &EnvCore<B>, action: &[f32]) -> Command;

    /// The reward of a step whose physics ran (`start`: before it). `termination` holds the
    /// shared check's verdict and may be set (e.g. to completed).
    fn outcome(
        &self,
        core: &mut EnvCore<B>,
        start: &StepStart,
        termination: &mut Termination,
    ) -> Outcome;

    /// Writes the observation of the current state into `obs`.
    fn observe(&self, core: &mut EnvCore<B>, obs: &mut [f32]);
}

/// A registered id: its task and the defaults that differ between ids of one task.
pub struct EnvId<B: Body = Simulator> {
    /// The Gymnasium id.
    pub id: &'static str,
    /// The task.
    pub task: &'static dyn Task<B>,
    /// Whether the agent commands the propeller by default.
    pub propeller: bool,
    /// The vehicle preset of this id when the task's own ([`Task::default_vehicle`]) is not
    /// it: the fast ids' vehicle carries the fast numerics.
    pub vehicle: Option<&'static str>,
    /// The physics step (s) by default.
    pub physics_dt: f64,
    /// The id's own defaults on top of its task's (another vehicle's seas), if any.
    pub tune: Option<fn(ConfigOf<B>) -> ConfigOf<B>>,
}

impl<B: Body> Clone for EnvId<B> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<B: Body> Copy for EnvId<B> {}

impl<B: Body> std::fmt::Debug for EnvId<B> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("EnvId")
            .field("id", &self.id)
            .field("task", &self.task.name())
            .field("propeller", &self.propeller)
            .field("vehicle", &self.vehicle)
            .field("physics_dt", &self.physics_dt)
            .finish()
    }
}

impl<B: Body> PartialEq for EnvId<B> {
    fn eq(&self, other: &Self) -> bool {
        self.id == other.id
    }
}

/// An id of the first physics (RK4 at [`PHYSICS_DT`], the task's own vehicle).
const fn first(id: &'static str, task: &'static dyn Task, propeller: bool) -> EnvId {
    EnvId {
        id,
        task,
        propeller,
        vehicle: None,
        physics_dt: PHYSICS_DT,
        tune: None,
    }
}

/// An id of the fast physics: the [`FAST_VEHICLE`] preset at [`FAST_PHYSICS_DT`].
const fn fast(id: &'static str, task: &'static dyn Task, propeller: bool) -> EnvId {
    EnvId {
        id,
        task,
        propeller,
        vehicle: Some(FAST_VEHICLE),
        physics_dt: FAST_PHYSICS_DT,
        tune: None,
    }
}

/// The fast ids' vehicle preset: `stabilised` on the `rk4-split` integrator with the
/// incremental sea sum.
pub const FAST_VEHICLE: &str = "stabilised-fast";

/// The fast ids' physics step (s): 25 per env step of 0.25 s.
pub const FAST_PHYSICS_DT: f64 = 0.01;

/// Every registered id.
pub const ENV_IDS: [EnvId; 10] = [
    first("WaveGlider-v0", &upwave::Upwave, true),
    first("WaveGliderWings-v0", &upwave::Upwave, false),
    first("WaveGlider-v1", &transit::V1, true),
    first("WaveGliderWings-v1", &transit::V1, false),
    first("WaveGliderWaypoint-v0", &waypoint::V0, true),
    first("WaveGliderStation-v0", &station::V0, true),
    fast("WaveGlider-v2", &transit::V2, true),
    fast("WaveGliderWings-v2", &transit::V2, false),
    fast("WaveGliderWaypoint-v1", &waypoint::V1, true),
    fast("WaveGliderStation-v1", &station::V1, true),
];

/// Arguments every task takes.
pub const COMMON_KEYS: [&str; 10] = [
    "control_dt",
    "physics_dt",
    "max_episode_steps",
    "energy_weight",
    "propeller",
    "start_noise_z_m",
    "start_noise_yaw_deg",
    "start_noise_joint_deg",
    "capsize_angle_deg",
    "max_depth_m",
];

/// A vehicle with registered ids: the lookup [`crate::env::Env::new`] makes.
pub trait Registered: Body {
    /// Its ids.
    fn ids() -> &'static [EnvId<Self>];
}

/// The paper's vehicle's ids: [`ENV_IDS`].
impl Registered for Simulator {
    fn ids() -> &'static [EnvId<Self>] {
        &ENV_IDS
    }
}

/// The id of vehicle `B` a config is for (its `id`), or an error naming it and the ids.
pub fn registered_id<B: Registered>(config: &ConfigOf<B>) -> Result<EnvId<B>, ConfigError> {
    let ids = B::ids();
    ids.iter()
        .copied()
        .find(|e| e.id == config.id)
        .ok_or_else(|| ConfigError::Parse {
            message: format!(
                "unknown env id {:?}; expected one of {}",
                config.id,
                ids.iter().map(|e| e.id).collect::<Vec<_>>().join(", ")
            ),
        })
}

/// The registered id with this name, or None.
pub fn env_id(id: &str) -> Option<EnvId> {
    ENV_IDS.iter().copied().find(|e| e.id == id)
}

/// The registered id a config is for (its `id`), or an error naming it.
pub fn env_id_of(config: &EnvConfig) -> Result<EnvId, ConfigError> {
    registered_id::<Simulator>(config)
}

/// Checks every argument of `config` for its id (see [`EnvId::validate`]).
pub fn validate(config: &EnvConfig) -> Result<(), ConfigError> {
    env_id_of(config)?.validate(config)
}

impl<B: Body> EnvId<B> {
    /// The arguments this id takes (besides `vehicle`), in order.
    pub fn keys(&self) -> Vec<&'static str> {
        let mut keys = COMMON_KEYS.to_vec();
        keys.extend(self.task.arguments());
        keys
    }

    /// The vehicle preset an env of this id starts from when `vehicle` is not given (or is
    /// a dict of overrides without a `preset`).
    pub fn default_vehicle(&self) -> &'static str {
        self.vehicle.unwrap_or(self.task.default_vehicle())
    }

    /// The default arguments (with the id's default vehicle).
    pub fn defaults(&self) -> ConfigOf<B> {
        let base = EnvConfig {
            id: self.id,
            propeller: self.propeller,
            physics_dt: self.physics_dt,
            vehicle: B::Config::preset(self.default_vehicle()).unwrap_or_default(),
            ..EnvConfig::default()
        };
        let defaults = self.task.defaults(base);
        match self.tune {
            Some(tune) => tune(defaults),
            None => defaults,
        }
    }

    /// The arguments as a TOML table of this id's keys (`config`'s values).
    pub fn table(&self, config: &ConfigOf<B>) -> toml::Table {
        let keys = self.keys();
        match toml::Value::try_from(config) {
            Ok(toml::Value::Table(mut t)) => {
                t.retain(|k, _| keys.contains(&k));
                t
            }
            _ => toml::Table::new(),
        }
    }

    /// Parses the arguments from a TOML table (keys as the field names) onto the defaults;
    /// a key the task does not take is an [`EnvError::UnknownArgument`] naming it and the
    /// keys it takes.
    pub fn config(&self, table: toml::Table, vehicle: B::Config) -> Result<ConfigOf<B>, EnvError> {
        let keys = self.keys();
        if let Some(bad) = table.keys().find(|k| !keys.contains(&k.as_str())) {
            return Err(EnvError::UnknownArgument {
                id: self.id,
                name: bad.clone(),
                expected: keys.join(", "),
            });
        }
        let defaults = self.defaults();
        let mut merged = match toml::Value::try_from(&defaults) {
            Ok(toml::Value::Table(t)) => t,
            _ => toml::Table::new(),
        };
        merged.extend(table);
        let mut config: ConfigOf<B> = serde_path_to_error::deserialize(toml::Value::Table(merged))
            .map_err(|e| {
                let field = e.path().to_string();
                ConfigError::Parse {
                    message: format!("field `{field}`: {}", e.into_inner()),
                }
            })?;
        config.id = self.id;
        config.vehicle = vehicle;
        self.validate(&config)?;
        Ok(config)
    }

    /// Checks every argument: the shared ones, then the task's.
    pub fn validate(&self, config: &ConfigOf<B>) -> Result<(), ConfigError> {
        config.validate_common()?;
        self.task.validate(config)
    }

    /// Length of the action vector for `config`.
    pub fn action_dim(&self, config: &ConfigOf<B>) -> usize {
        self.task.actions(config).len()
    }
}

/// The start noise: height (m), yaw (rad), the two joint angles (rad).
pub(crate) type StartNoise = (f64, f64, [f64; 2]);

/// The start noise, drawn in this order: height (m), yaw (rad), the two joint angles (rad).
pub(crate) fn start_noise<V: VehicleConfig>(rng: &mut Stream, c: &EnvConfig<V>) -> StartNoise {
    let dz = rng.uniform(-1.0, 1.0) * c.start_noise_z_m;
    let dyaw = rng.uniform(-1.0, 1.0) * c.start_noise_yaw_deg.to_radians();
    let joint_noise = c.start_noise_joint_deg.to_radians();
    let q1 = rng.uniform(-1.0, 1.0) * joint_noise;
    let q2 = rng.uniform(-1.0, 1.0) * joint_noise;
    (dz, dyaw, [q1, q2])
}

#[cfg(test)]
mod tests {
    use super::*;
    use waveglider_sim::Config;

    #[test]
    fn defaults_validate_and_give_125_substeps() {
        let id = ENV_IDS[0];
        let c = id.defaults();
        id.validate(&c).unwrap();
        assert_eq!(c, EnvConfig::default());
        assert_eq!(c.substeps(), 125);
        assert_eq!(id.action_dim(&c), 3);
        assert_eq!(ENV_IDS[1].action_dim(&ENV_IDS[1].defaults()), 2);
    }

    #[test]
    fn bad_fields_are_named() {
        let id = ENV_IDS[0];
        let mut t = toml::Table::new();
        t.insert("control_dt".into(), toml::Value::Float(0.2505));
        let e = id.config(t, Config::default()).unwrap_err();
        assert!(e.to_string().contains("control_dt"), "{e}");
        let mut t = toml::Table::new();
        t.insert(
            "amplitude_range_m".into(),
            toml::Value::Array(vec![toml::Value::Float(0.1), toml::Value::Float(1.5)]),
        );
        let e = id.config(t, Config::default()).unwrap_err();
        assert!(e.to_string().contains("amplitude_range_m[1]"), "{e}");
        let mut t = toml::Table::new();
        t.insert("energy_wieght".into(), toml::Value::Float(0.1));
        let e = id.config(t, Config::default()).unwrap_err();
        assert!(
            e.to_string()
                .contains("unexpected keyword argument 'energy_wieght'"),
            "{e}"
        );
        assert!(matches!(e, EnvError::UnknownArgument { .. }), "{e:?}");
    }

    #[test]
    fn every_id_is_unique_and_its_table_holds_only_its_keys() {
        for (i, a) in ENV_IDS.iter().enumerate() {
            assert!(ENV_IDS[i + 1..].iter().all(|b| b.id != a.id), "{}", a.id);
            let table = a.table(&a.defaults());
            let keys = a.keys();
            assert_eq!(table.len(), keys.len(), "{}", a.id);
            assert!(keys.iter().all(|k| table.contains_key(*k)), "{}", a.id);
            assert!(a.task.reward_terms().len() <= MAX_REWARD_TERMS);
            assert!(a.task.reset_options().len() <= crate::draw::MAX_RESET_OPTIONS);
        }
        assert!(!ENV_IDS[2].keys().contains(&"amplitude_range_m"));
        assert!(!ENV_IDS[3].keys().contains(&"station_radius_m"));
    }
}
