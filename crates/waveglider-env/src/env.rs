//! One WaveGlider environment: a task, a simulator, seeded streams and the episode's
//! bookkeeping. The loop is the same for every task: command → physics → the shared
//! termination check → the task's reward → the task's observation.

use std::sync::Arc;

use waveglider_sim::{Command, autopilot::HeadingHold};
use waveglider_sim::{ConfigError, SimError, Simulator, State};

use crate::action;
use crate::body::ConfigOf;
use crate::config::EnvConfig;
use crate::core::{EnvCore, StepStart};
use crate::draw::{Episode, MAX_RESET_OPTIONS, SeaState};
use crate::episode::{self, Termination};
use crate::error::EnvError;
use crate::info::{InfoField, PRIVILEGED_LEN};
use crate::observation::{Entry, OBS_DIM};
use crate::rng::{Stream, StreamPosition};
use crate::sensed::{self, MotionHistory, SensedEntry};
use crate::tasks::{self, EnvId, OptionRange, Registered, Task};

pub use crate::draw::ResetOptions;
pub use crate::info::StepInfo;

/// A saved environment: restore it with [`Env::set_state`] for a bitwise-identical future
/// (`S`: its vehicle's [`Body::State`](crate::body::Body::State)).
#[derive(Debug, Clone, PartialEq)]
pub struct EnvState<S = State> {
    /// The simulator's state.
    pub sim: S,
    /// The simulator's command.
    pub command: Command,
    /// The random stream's position.
    pub rng: StreamPosition,
    /// The episode's sea (v0 tasks).
    pub sea: SeaState,
    /// The episode (irregular-sea tasks).
    pub episode: Episode,
    /// The sensor-noise stream's position before the latest observation's draws.
    pub noise: StreamPosition,
    /// Env steps since the reset.
    pub elapsed_steps: u32,
    /// Whether the env is between a reset and the end of its episode.
    pub ready: bool,
    /// The motion history the latest observation was written with.
    pub history: MotionHistory,
}

/// One environment of the vehicle `B`.
#[derive(Clone)]
pub struct Env<B: Registered = Simulator> {
    id: EnvId<B>,
    core: EnvCore<B>,
    obs_dim: usize,
    action_dim: usize,
    elapsed_steps: u32,
    ready: bool,
    /// The sea and draw the last [`Env::install`] put on the simulator (None after a reset's
    /// own draw, or a failed install): a restore of a state with the same ones skips the
    /// install, whose result it would be bitwise (the planner's copies into lanes).
    installed: Option<(SeaState, Episode)>,
}

impl<B: Registered> std::fmt::Debug for Env<B> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Env")
            .field("id", &self.id)
            .field("core", &self.core)
            .field("elapsed_steps", &self.elapsed_steps)
            .field("ready", &self.ready)
            .finish()
    }
}

/// What a step keeps between its command and its physics ([`Env::begin_step`]).
#[derive(Debug, Clone)]
pub(crate) struct Pending {
    start: StepStart,
    /// Whether the simulator accepted the command; the physics runs only if it did.
    pub(crate) commanded: Result<(), SimError>,
}

fn check_option(name: &'static str, value: f64, range: [f64; 2]) -> Result<f64, EnvError> {
    if value.is_finite() && value >= range[0] && value <= range[1] {
        Ok(value)
    } else {
        Err(EnvError::ResetOption {
            name,
            value,
            range: format!("[{}, {}]", range[0], range[1]),
        })
    }
}

/// The values of `options` in the order of the task's `table`, each checked against its
/// range; an option the task does not take is refused, naming the ones it takes.
fn checked_options(
    table: &'static [OptionRange],
    options: &ResetOptions,
) -> Result<[Option<f64>; MAX_RESET_OPTIONS], EnvError> {
    if let Some((name, value)) = options
        .iter()
        .find(|(n, _)| !table.iter().any(|(t, _)| t == n))
    {
        let names: Vec<&str> = table.iter().map(|o| o.0).collect();
        return Err(EnvError::ResetOption {
            name,
            value,
            range: format!("none: this task's options are {}", names.join(", ")),
        });
    }
    let mut values = [None; MAX_RESET_OPTIONS];
    for (slot, (name, range)) in values.iter_mut().zip(table) {
        *slot = options
            .get(name)
            .map(|v| check_option(name, v, *range))
            .transpose()?;
    }
    Ok(values)
}

impl Env {
    /// A new environment of the paper vehicle's id `config.id` (seeded with 0 until the
    /// first seeded reset): [`Env::build`] for [`Simulator`].
    pub fn new(config: Arc<EnvConfig>) -> Result<Self, EnvError> {
        Self::build(config)
    }
}

impl<B: Registered> Env<B> {
    /// A new environment of vehicle `B`'s id `config.id` (seeded with 0 until the first
    /// seeded reset).
    pub fn build(config: Arc<ConfigOf<B>>) -> Result<Self, EnvError> {
        let id = tasks::registered_id::<B>(&config)?;
        id.validate(&config)?;
        let task = id.task;
        let mut sim = B::build(&config)?;
        task.check_model(&config, &mut sim)?;
        let core = EnvCore {
            substeps: config.substeps(),
            autopilot: HeadingHold {
                kp: config.autopilot_kp,
                kd: config.autopilot_kd,
            },
            layout: task.sensed_layout(&config),
            sim,
            config,
            rng: Stream::new(0),
            sea: SeaState::default(),
            episode: Episode::default(),
            noise: Stream::new(0),
            noise_mark: StreamPosition::default(),
            history: MotionHistory::default(),
            fresh: false,
        };
        let obs_dim = task.observation(&core).len();
        let action_dim = id.action_dim(&core.config);
        Ok(Env {
            id,
            core,
            obs_dim,
            action_dim,
            elapsed_steps: 0,
            ready: false,
            installed: None,
        })
    }

    /// The registered id.
    pub fn id(&self) -> EnvId<B> {
        self.id
    }

    /// The step info's entries: the task's ([`Task::info`]), then the privileged ones the
    /// env's arguments ask for ([`Task::privileged_fields`]).
    pub fn info_fields(&self) -> impl Iterator<Item = &'static InfoField> + use<B> {
        let task = self.task();
        task.info()
            .iter()
            .chain(task.privileged_fields(&self.core.config))
    }

    /// The task.
    #[inline]
    pub fn task(&self) -> &'static dyn Task<B> {
        self.id.task
    }

    /// Length of the observation.
    pub fn obs_dim(&self) -> usize {
        self.obs_dim
    }

    /// Length of the action.
    pub fn action_dim(&self) -> usize {
        self.action_dim
    }

    /// The sensed layout (empty on a task whose observation is its own, like upwave's
    /// [`crate::observation::LAYOUT`]).
    pub fn sensed_layout(&self) -> &[SensedEntry] {
        &self.core.layout
    }

    /// The observation's entries in order (name, unit, bounds as clipped) with each one's
    /// noise σ at `sensor_noise = 1`.
    pub fn observation_entries(&self) -> Vec<(Entry, f64)> {
        self.task().observation(&self.core)
    }

    /// (low, high) observation bounds.
    pub fn bounds(&self) -> (Vec<f32>, Vec<f32>) {
        self.observation_entries()
            .iter()
            .map(|(e, _)| (e.low as f32, e.high as f32))
            .unzip()
    }

    /// The names of the observation entries, in order.
    pub fn observation_names(&self) -> Vec<&'static str> {
        self.observation_entries()
            .iter()
            .map(|(e, _)| e.name)
            .collect()
    }

    /// The action entries.
    pub fn actions(&self) -> Vec<action::ActionEntry> {
        self.task().actions(&self.core.config)
    }

    /// What the latest reset drew, for the reset info.
    pub fn reset_info(&self) -> Vec<(&'static str, crate::info::ResetValue)> {
        self.task().reset_info(&self.core)
    }

    /// The current episode (irregular-sea tasks).
    pub fn episode(&self) -> &Episode {
        &self.core.episode
    }

    /// Reseeds the RNG; the next unseeded reset draws from the new stream.
    pub fn seed(&mut self, seed: u64) {
        self.core.rng = Stream::new(seed);
    }

    /// The task configuration.
    pub fn config(&self) -> &ConfigOf<B> {
        &self.core.config
    }

    /// The simulator.
    pub fn simulator(&self) -> &B {
        &self.core.sim
    }

    /// The current episode's sea.
    pub fn sea(&self) -> SeaState {
        self.core.sea
    }

    /// Env steps since the last reset.
    pub fn elapsed_steps(&self) -> u32 {
        self.elapsed_steps
    }

    /// Whether the env can be stepped (reset and not yet at the end of its episode).
    pub fn is_ready(&self) -> bool {
        self.ready
    }

    /// Starts an episode: reseeds if `seed` is given, lets the task draw (or take from
    /// `options`) the episode (see each task's `reset` for the order of its draws), and
    /// writes the first observation into `obs`.
    pub fn reset(
        &mut self,
        seed: Option<u64>,
        options: &ResetOptions,
        obs: &mut [f32],
    ) -> Result<(), EnvError> {
        let task = self.task();
        let table = task.reset_options();
        let values = checked_options(table, options)?;
        if let Some(s) = seed {
            self.seed(s);
        }
        self.installed = None;
        task.reset(&mut self.core, &values[..table.len()])?;
        self.elapsed_steps = 0;
        self.ready = true;
        self.core.history = MotionHistory::default();
        self.core.fresh = true;
        task.observe(&mut self.core, obs);
        Ok(())
    }

    /// Applies `action` for one control period and writes the next observation into `obs`.
    pub fn step(&mut self, action: &[f32], obs: &mut [f32]) -> Result<StepInfo, EnvError> {
        if !self.ready {
            return Err(EnvError::NotReset);
        }
        action::validate(action, self.action_dim, 0)?;
        Ok(self.step_validated(action, obs))
    }

    /// [`Env::step`] for an action already validated (length and finiteness).
    #[inline]
    pub(crate) fn step_validated(&mut self, action: &[f32], obs: &mut [f32]) -> StepInfo {
        let pending = self.begin_step(action);
        let physics = pending
            .commanded
            .clone()
            .and_then(|()| self.core.sim.step(self.core.substeps));
        self.finish_step(pending, physics, obs)
    }

    /// The first part of a step (action validated): the task's command set on the simulator.
    /// The physics ([`Simulator::step`] of [`Env::substeps`], only when the command was
    /// accepted) and [`Env::finish_step`] follow; a batch runs the physics of several envs in
    /// one pack.
    #[inline]
    pub(crate) fn begin_step(&mut self, action: &[f32]) -> Pending {
        let command = self.task().command(&self.core, action);
        let sim = &self.core.sim;
        let start = StepStart {
            position: sim.position(),
            propeller_energy: sim.propeller_energy(),
            rudder_energy: sim.rudder_energy(),
            distance_before: self.core.goal_distance(),
        };
        let commanded = self.core.sim.set_command(command);
        Pending { start, commanded }
    }

    /// The last part of a step: termination, the task's reward and the next observation,
    /// from the physics' result.
    #[inline]
    pub(crate) fn finish_step(
        &mut self,
        pending: Pending,
        physics: Result<(), SimError>,
        obs: &mut [f32],
    ) -> StepInfo {
        let mut termination = match physics {
            Ok(()) => Termination::None,
            // The env never installs an interrupt check, so the only step error is a
            // divergence.
            Err(_) => Termination::Diverged,
        };
        if termination == Termination::None {
            termination = episode::check(&self.core.config, &self.core.sim);
        }
        let task = self.task();
        let outcome = task.outcome(&mut self.core, &pending.start, &mut termination);
        self.elapsed_steps += 1;
        let terminated = termination != Termination::None;
        let truncated = !terminated && self.elapsed_steps >= self.core.config.max_episode_steps;
        self.ready = !(terminated || truncated);
        self.core.fresh = true;
        task.observe(&mut self.core, obs);
        let mut privileged = [0.0; PRIVILEGED_LEN];
        if !task.privileged_fields(&self.core.config).is_empty() {
            privileged = task.privileged(&self.core);
        }
        StepInfo {
            reward: outcome.reward,
            progress_m: outcome.progress_m,
            energy_j: outcome.energy_j,
            terms: outcome.terms,
            distance_m: outcome.distance_m,
            waypoint: self.core.episode.active,
            terminated,
            truncated,
            termination,
            elapsed_steps: self.elapsed_steps,
            privileged,
        }
    }

    /// Physics steps per env step.
    #[inline]
    pub(crate) fn substeps(&self) -> usize {
        self.core.substeps
    }

    /// The simulator, for a batch's pack step between [`Env::begin_step`] and
    /// [`Env::finish_step`].
    #[inline]
    pub(crate) fn simulator_mut(&mut self) -> &mut B {
        &mut self.core.sim
    }

    /// (|progress| bound in m, energy bound in J) of one env step: what the vehicle can do
    /// in one control period inside the physical envelope (every accepted physics step moves
    /// the surface body at most [`step_factor`] × [`max_speed`] × dt and uses at most
    /// [`step_factor`] × [`max_propeller_power`] × dt).
    ///
    /// [`step_factor`]: crate::body::Body::step_factor
    /// [`max_speed`]: crate::body::Body::max_speed
    /// [`max_propeller_power`]: crate::body::Body::max_propeller_power
    pub fn step_bounds(&self) -> (f64, f64) {
        let sim = &self.core.sim;
        let period = self.core.period();
        (
            sim.step_factor() * sim.max_speed() * period,
            sim.step_factor() * sim.max_propeller_power() * period,
        )
    }

    /// The latest observation again, bitwise (its noise is replayed, not drawn anew).
    pub fn observe(&mut self, obs: &mut [f32]) {
        self.core.noise = Stream::at(self.core.noise_mark);
        self.task().observe(&mut self.core, obs);
    }

    /// Puts the noise stream where it was after the latest observation (from the mark).
    fn resync_noise(&mut self, mark: StreamPosition) {
        self.core.noise = Stream::at(mark);
        let mut scratch = [0.0f32; sensed::MAX_OBS_DIM];
        let n = self.obs_dim;
        self.task().observe(&mut self.core, &mut scratch[..n]);
    }

    /// A fresh observation buffer.
    pub fn observation_buffer() -> [f32; OBS_DIM] {
        [0.0; OBS_DIM]
    }

    /// Everything needed to continue bitwise identically.
    pub fn state(&self) -> EnvState<B::State> {
        let core = &self.core;
        EnvState {
            sim: core.sim.state(),
            command: core.sim.command(),
            rng: core.rng.position(),
            sea: core.sea,
            episode: core.episode,
            noise: core.noise_mark,
            elapsed_steps: self.elapsed_steps,
            ready: self.ready,
            history: core.history,
        }
    }

    /// Puts back a state this env had (taken with [`Env::state`]), without the checks of
    /// [`Env::set_state`]: it was valid when taken.
    pub(crate) fn restore(&mut self, state: &EnvState<B::State>) {
        // Not `set_state`: a fresh env's placeholder sea (all zeros) is no episode's sea, but
        // it is a valid simulator sea, and it must come back too. A sea this env's last
        // install already put there is not built again (the simulator's state, set below,
        // starts the incremental sum over either way).
        let sea = if self.installed == Some((state.sea, state.episode)) {
            Ok(())
        } else {
            self.install(&state.sea, &state.episode)
        };
        let sim = self
            .core
            .sim
            .set_state(state.sim)
            .and_then(|()| self.core.sim.set_command(state.command));
        self.put_back(state);
        // Unreachable failures for a state this env had; the env then asks for a reset.
        self.ready = state.ready && sea.is_ok() && sim.is_ok();
    }

    /// Restores a saved state.
    pub fn set_state(&mut self, state: &EnvState<B::State>) -> Result<(), EnvError> {
        // Checked before anything changes: a bad state leaves the env as it was.
        let sim = &self.core.sim;
        sim.check_state(&state.sim)
            .map_err(|e| EnvError::InvalidState(e.to_string()))?;
        let actuation = sim.actuation();
        let (max, t_max) = (actuation.stop_max, actuation.thrust_max);
        for (name, value, hi) in [
            ("command_limits[0]", state.command.limits[0], max),
            ("command_limits[1]", state.command.limits[1], max),
            ("command_thrust", state.command.thrust, t_max),
        ] {
            if !(value.is_finite() && (0.0..=hi).contains(&value)) {
                return Err(EnvError::InvalidState(format!(
                    "`state.{name}` must be in [0, {hi}], got {value}"
                )));
            }
        }
        let max_rudder = actuation.rudder_max;
        if !(state.command.rudder.is_finite() && state.command.rudder.abs() <= max_rudder) {
            return Err(EnvError::InvalidState(format!(
                "`state.command_rudder` must be in [-{max_rudder}, {max_rudder}], got {}",
                state.command.rudder
            )));
        }
        self.task().check_saved(&state.sea, &state.episode)?;
        // The sea (and model factors) first: an invalid one is refused before the rest
        // changes; then put back what was there if the state itself is refused.
        let (old_sea, old_episode) = (self.core.sea, self.core.episode);
        self.install(&state.sea, &state.episode)
            .map_err(|e| EnvError::InvalidState(format!("`state.episode`: {e}")))?;
        if let Err(e) = self
            .core
            .sim
            .set_state(state.sim)
            .and_then(|()| self.core.sim.set_command(state.command))
        {
            let _ = self.install(&old_sea, &old_episode);
            return Err(EnvError::InvalidState(e.to_string()));
        }
        self.put_back(state);
        self.ready = state.ready;
        Ok(())
    }

    /// The task's installation of a drawn sea (and model factors) on the simulator.
    fn install(&mut self, sea: &SeaState, episode: &Episode) -> Result<(), ConfigError> {
        let core = &mut self.core;
        let result = self
            .id
            .task
            .install(&core.config, &mut core.sim, sea, episode);
        self.installed = result.is_ok().then_some((*sea, *episode));
        result
    }

    /// The streams, the draw and the step count of `state` (the simulator already put back).
    fn put_back(&mut self, state: &EnvState<B::State>) {
        self.core.rng = Stream::at(state.rng);
        self.core.sea = state.sea;
        self.core.episode = state.episode;
        self.core.history = state.history;
        self.resync_noise(state.noise);
        self.elapsed_steps = state.elapsed_steps;
    }
}
