//! One WaveGlider environment: a simulator, a seeded RNG and the episode's bookkeeping.

use std::f64::consts::{PI, TAU};
use std::sync::Arc;

use nalgebra::Vector3;
use waveglider_sim::params::{SeaKind, SeaParams};
use waveglider_sim::{Command, ConfigError, Simulator, State};

use crate::action;
use crate::config::{AMPLITUDE_VALID_M, EnvConfig, FREQUENCY_VALID_RAD_S};
use crate::episode::{self, Termination};
use crate::error::EnvError;
use crate::observation::{self, OBS_DIM};
use crate::rng::{Stream, StreamPosition};

/// The sea of one episode.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SeaState {
    /// A (m).
    pub amplitude: f64,
    /// ω_w (rad/s).
    pub frequency: f64,
    /// φ₀ (rad).
    pub phase: f64,
}

/// Values that fix the sea for the next episode instead of drawing them.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ResetOptions {
    /// A (m), within [0, 1].
    pub amplitude: Option<f64>,
    /// ω_w (rad/s), within [0.5, 4].
    pub frequency: Option<f64>,
    /// φ₀ (rad), any finite value.
    pub phase: Option<f64>,
}

/// What one env step produced (besides the observation).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepInfo {
    /// The reward.
    pub reward: f64,
    /// Displacement against the wave direction during the step (m).
    pub progress_m: f64,
    /// Propeller electrical energy during the step (J).
    pub energy_j: f64,
    /// The episode ended in a terminal state.
    pub terminated: bool,
    /// The episode hit its length limit.
    pub truncated: bool,
    /// Why it terminated.
    pub termination: Termination,
    /// Env steps since the reset.
    pub elapsed_steps: u32,
}

/// A saved environment: restore it with [`Env::set_state`] for a bitwise-identical future.
#[derive(Debug, Clone, PartialEq)]
pub struct EnvState {
    /// The simulator's state.
    pub sim: State,
    /// The simulator's command.
    pub command: Command,
    /// The random stream's position.
    pub rng: StreamPosition,
    /// The episode's sea.
    pub sea: SeaState,
    /// Env steps since the reset.
    pub elapsed_steps: u32,
    /// Whether the env is between a reset and the end of its episode.
    pub ready: bool,
}

/// One environment.
#[derive(Debug, Clone)]
pub struct Env {
    config: Arc<EnvConfig>,
    sim: Simulator,
    rng: Stream,
    sea: SeaState,
    elapsed_steps: u32,
    ready: bool,
    substeps: usize,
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

impl Env {
    /// A new environment (seeded with 0 until the first seeded reset).
    pub fn new(config: Arc<EnvConfig>) -> Result<Self, EnvError> {
        config.validate()?;
        // The simulator checks the physics step against the vehicle's stiffest mode; here the
        // step is the task's `physics_dt`.
        let sim =
            Simulator::new(config.vehicle.clone(), config.physics_dt).map_err(|e| match e {
                ConfigError::OutOfRange {
                    field,
                    value,
                    range,
                } if field == "dt" => ConfigError::OutOfRange {
                    field: "physics_dt".into(),
                    value,
                    range,
                },
                other => other,
            })?;
        Ok(Env {
            substeps: config.substeps(),
            sim,
            config,
            rng: Stream::new(0),
            sea: SeaState::default(),
            elapsed_steps: 0,
            ready: false,
        })
    }

    /// Reseeds the RNG; the next unseeded reset draws from the new stream.
    pub fn seed(&mut self, seed: u64) {
        self.rng = Stream::new(seed);
    }

    /// The task configuration.
    pub fn config(&self) -> &EnvConfig {
        &self.config
    }

    /// The simulator.
    pub fn simulator(&self) -> &Simulator {
        &self.sim
    }

    /// The current episode's sea.
    pub fn sea(&self) -> SeaState {
        self.sea
    }

    /// Env steps since the last reset.
    pub fn elapsed_steps(&self) -> u32 {
        self.elapsed_steps
    }

    /// Whether the env can be stepped (reset and not yet at the end of its episode).
    pub fn is_ready(&self) -> bool {
        self.ready
    }

    /// Starts an episode: reseeds if `seed` is given, draws (or takes from `options`) the sea
    /// and the start noise, and writes the first observation into `obs`.
    ///
    /// The draws, always in this order from the env's RNG: A, ω_w, φ₀, start z, start yaw,
    /// joint 1, joint 2.
    pub fn reset(
        &mut self,
        seed: Option<u64>,
        options: &ResetOptions,
        obs: &mut [f32],
    ) -> Result<(), EnvError> {
        let amplitude = options
            .amplitude
            .map(|a| check_option("amplitude", a, AMPLITUDE_VALID_M))
            .transpose()?;
        let frequency = options
            .frequency
            .map(|w| check_option("frequency", w, FREQUENCY_VALID_RAD_S))
            .transpose()?;
        let phase = options
            .phase
            .map(|p| check_option("phase", p, [-1e6, 1e6]))
            .transpose()?;
        if let Some(s) = seed {
            self.seed(s);
        }
        let c = &self.config;
        let rng = &mut self.rng;
        let drawn_a = rng.uniform(c.amplitude_range_m[0], c.amplitude_range_m[1]);
        let drawn_w = rng.uniform(c.frequency_range_rad_s[0], c.frequency_range_rad_s[1]);
        let drawn_phase = rng.uniform(0.0, TAU);
        let dz = rng.uniform(-1.0, 1.0) * c.start_noise_z_m;
        let dyaw = rng.uniform(-1.0, 1.0) * c.start_noise_yaw_deg.to_radians();
        let joint_noise = c.start_noise_joint_deg.to_radians();
        let q1 = rng.uniform(-1.0, 1.0) * joint_noise;
        let q2 = rng.uniform(-1.0, 1.0) * joint_noise;
        self.sea = SeaState {
            amplitude: amplitude.unwrap_or(drawn_a),
            frequency: frequency.unwrap_or(drawn_w),
            phase: phase.unwrap_or(drawn_phase),
        };
        self.sim
            .set_sea(regular_sea(c, &self.sea), c.vehicle.current)?;
        let limit = self.sim.model().joint.limit;
        let start = State::at_rest(
            Vector3::new(0.0, 0.0, 0.05 + dz),
            [0.0, 0.0, PI + dyaw],
            [q1, q2],
            limit,
        );
        self.sim
            .reset(start)
            .map_err(|e| EnvError::InvalidState(e.to_string()))?;
        self.elapsed_steps = 0;
        self.ready = true;
        observation::write(&self.sim, obs);
        Ok(())
    }

    /// Applies `action` for one control period and writes the next observation into `obs`.
    pub fn step(&mut self, action: &[f32], obs: &mut [f32]) -> Result<StepInfo, EnvError> {
        if !self.ready {
            return Err(EnvError::NotReset);
        }
        action::validate(action, self.config.action_dim(), 0)?;
        Ok(self.step_validated(action, obs))
    }

    /// [`Env::step`] for an action already validated (length and finiteness).
    #[inline]
    pub(crate) fn step_validated(&mut self, action: &[f32], obs: &mut [f32]) -> StepInfo {
        let command = action::to_command(self.sim.model(), action);
        let before = *self.sim.state();
        let mut termination = match self
            .sim
            .set_command(command)
            .and_then(|()| self.sim.step(self.substeps))
        {
            Ok(()) => Termination::None,
            // The env never installs an interrupt check, so the only step error is a
            // divergence.
            Err(_) => Termination::Diverged,
        };
        if termination == Termination::None {
            termination = episode::check(&self.config, &self.sim);
        }
        // After a divergence the simulator holds the last physical state, so the step's
        // terms are those of the physics steps that completed: bounded by
        // [`Env::step_bounds`], never the blow-up's.
        let after = self.sim.state();
        let progress_m = -(after.position.x - before.position.x);
        let energy_j = after.propeller_energy - before.propeller_energy;
        self.elapsed_steps += 1;
        let terminated = termination != Termination::None;
        let truncated = !terminated && self.elapsed_steps >= self.config.max_episode_steps;
        self.ready = !(terminated || truncated);
        observation::write(&self.sim, obs);
        StepInfo {
            reward: episode::reward(&self.config, progress_m, energy_j),
            progress_m,
            energy_j,
            terminated,
            truncated,
            termination,
            elapsed_steps: self.elapsed_steps,
        }
    }

    /// (|progress| bound in m, energy bound in J) of one env step: what the vehicle can do
    /// in one control period inside the physical envelope (every accepted physics step moves
    /// the hull at most `MAX_STEP_FACTOR` × the envelope speed × dt and uses at most
    /// `MAX_STEP_FACTOR` × the propeller's power bound × dt).
    pub fn step_bounds(&self) -> (f64, f64) {
        use waveglider_sim::sim::MAX_STEP_FACTOR;
        use waveglider_sim::state::envelope::MAX_SPEED_M_S;
        let period = self.substeps as f64 * self.sim.dt();
        (
            MAX_STEP_FACTOR * MAX_SPEED_M_S * period,
            MAX_STEP_FACTOR * self.sim.max_propeller_power() * period,
        )
    }

    /// The observation of the current state.
    pub fn observe(&self, obs: &mut [f32]) {
        observation::write(&self.sim, obs);
    }

    /// A fresh observation buffer.
    pub fn observation_buffer() -> [f32; OBS_DIM] {
        [0.0; OBS_DIM]
    }

    /// Everything needed to continue bitwise identically.
    pub fn state(&self) -> EnvState {
        EnvState {
            sim: *self.sim.state(),
            command: self.sim.command(),
            rng: self.rng.position(),
            sea: self.sea,
            elapsed_steps: self.elapsed_steps,
            ready: self.ready,
        }
    }

    /// Puts back a state this env had (taken with [`Env::state`]), without the checks of
    /// [`Env::set_state`]: it was valid when taken.
    pub(crate) fn restore(&mut self, state: &EnvState) {
        // Not `set_state`: a fresh env's placeholder sea (all zeros) is no episode's sea, but
        // it is a valid simulator sea, and it must come back too.
        let c = &self.config;
        let sea = self
            .sim
            .set_sea(regular_sea(c, &state.sea), c.vehicle.current);
        let sim = self
            .sim
            .set_state(state.sim)
            .and_then(|()| self.sim.set_command(state.command));
        self.rng = Stream::at(state.rng);
        self.sea = state.sea;
        self.elapsed_steps = state.elapsed_steps;
        // Unreachable failures for a state this env had; the env then asks for a reset.
        self.ready = state.ready && sea.is_ok() && sim.is_ok();
    }

    /// Restores a saved state.
    pub fn set_state(&mut self, state: &EnvState) -> Result<(), EnvError> {
        // Checked before anything changes: a bad state leaves the env as it was.
        self.sim
            .check_state(&state.sim)
            .map_err(|e| EnvError::InvalidState(e.to_string()))?;
        let max = self.sim.model().joint.limit_max;
        let t_max = self.sim.model().propeller.max_thrust;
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
        let sea = &state.sea;
        for (name, value, [lo, hi]) in [
            ("sea[0] (amplitude, m)", sea.amplitude, AMPLITUDE_VALID_M),
            (
                "sea[1] (frequency, rad/s)",
                sea.frequency,
                FREQUENCY_VALID_RAD_S,
            ),
            ("sea[2] (phase, rad)", sea.phase, [-1e6, 1e6]),
        ] {
            if !(value.is_finite() && (lo..=hi).contains(&value)) {
                return Err(EnvError::InvalidState(format!(
                    "`state.{name}` must be in [{lo}, {hi}], got {value}"
                )));
            }
        }
        let c = &self.config;
        self.sim
            .set_sea(regular_sea(c, &state.sea), c.vehicle.current)?;
        self.sim
            .set_state(state.sim)
            .and_then(|()| self.sim.set_command(state.command))
            .map_err(|e| EnvError::InvalidState(e.to_string()))?;
        self.rng = Stream::at(state.rng);
        self.sea = state.sea;
        self.elapsed_steps = state.elapsed_steps;
        self.ready = state.ready;
        Ok(())
    }
}

/// The task's regular sea toward +x with the episode's amplitude, frequency and phase; the
/// water (density, gravity) from the vehicle's config.
fn regular_sea(config: &EnvConfig, sea: &SeaState) -> SeaParams {
    SeaParams {
        kind: SeaKind::Regular,
        amplitude_m: sea.amplitude,
        frequency_rad_s: sea.frequency,
        wavenumber_rad_m: config.wavenumber_rad_m,
        phase_rad: sea.phase,
        direction_deg: 0.0,
        ..config.vehicle.sea
    }
}
