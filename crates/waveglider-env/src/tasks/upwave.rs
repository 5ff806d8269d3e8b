//! Upwave in a regular sea (`WaveGlider-v0`, `WaveGliderWings-v0`; docs/tasks.md): the
//! paper's vehicle heading into one regular wave drawn per episode. The reward is the
//! progress against the waves (m) less the priced propeller energy; the observation is the
//! fixed 22-entry layout of [`crate::observation`], wave phase included. Unchanged since v0.

use std::f64::consts::{PI, TAU};

use nalgebra::Vector3;
use waveglider_sim::params::{SeaKind, SeaParams, Wavenumber};
use waveglider_sim::{Command, ConfigError, Simulator, State};

use crate::action::{self, ActionEntry};
use crate::body::Body;
use crate::config::{
    AMPLITUDE_VALID_M, EnvConfig, FREQUENCY_VALID_RAD_S, PHASE_VALID_RAD, check, check_interval,
};
use crate::core::{EnvCore, StepStart};
use crate::draw::{Episode, SeaState};
use crate::episode::Termination;
use crate::error::EnvError;
use crate::info::{ELAPSED, ENERGY, InfoField, PROGRESS, ResetValue};
use crate::observation::{self, Entry};
use crate::sensed::SensedEntry;
use crate::tasks::{Metric, OptionRange, Outcome, Task};

/// The upwave task.
#[derive(Debug, Clone, Copy)]
pub struct Upwave;

/// The arguments of this task.
const KEYS: [&str; 3] = [
    "amplitude_range_m",
    "frequency_range_rad_s",
    "wavenumber_rad_m",
];

/// The reset options with their ranges, in order.
const OPTIONS: [OptionRange; 3] = [
    ("amplitude", AMPLITUDE_VALID_M),
    ("frequency", FREQUENCY_VALID_RAD_S),
    ("phase", PHASE_VALID_RAD),
];

const INFO: [InfoField; 3] = [PROGRESS, ENERGY, ELAPSED];

impl Task<Simulator> for Upwave {
    fn name(&self) -> &'static str {
        "UpwaveV0"
    }

    fn arguments(&self) -> Vec<&'static str> {
        KEYS.to_vec()
    }

    fn default_vehicle(&self) -> &'static str {
        "default"
    }

    fn defaults(&self, base: EnvConfig) -> EnvConfig {
        base
    }

    fn validate(&self, c: &EnvConfig) -> Result<(), ConfigError> {
        check_interval("amplitude_range_m", c.amplitude_range_m, AMPLITUDE_VALID_M)?;
        check_interval(
            "frequency_range_rad_s",
            c.frequency_range_rad_s,
            FREQUENCY_VALID_RAD_S,
        )?;
        if let Wavenumber::Explicit(k) = c.wavenumber_rad_m {
            check("wavenumber_rad_m", k, 1e-6, 10.0)?;
        }
        Ok(())
    }

    fn actions(&self, config: &EnvConfig) -> Vec<ActionEntry> {
        action::stops_and_thrust(config)
    }

    fn sensed_layout(&self, _config: &EnvConfig) -> Vec<SensedEntry> {
        Vec::new()
    }

    fn observation(&self, core: &EnvCore) -> Vec<(Entry, f64)> {
        let (_, high) = observation::bounds(core.config.vehicle.propeller.max_thrust_n);
        observation::LAYOUT
            .iter()
            .zip(high)
            .map(|(e, hi)| {
                let entry = Entry {
                    high: f64::from(hi),
                    ..*e
                };
                (entry, 0.0)
            })
            .collect()
    }

    fn reward_terms(&self) -> &'static [&'static str] {
        &["reward_progress", "reward_energy"]
    }

    fn info(&self) -> &'static [InfoField] {
        &INFO
    }

    fn reset_options(&self) -> &'static [OptionRange] {
        &OPTIONS
    }

    fn metric(&self) -> Metric {
        Metric {
            name: "mean speed made good (m/s)",
            lower_is_better: false,
        }
    }

    fn reset_info(&self, core: &EnvCore) -> Vec<(&'static str, ResetValue)> {
        let sea = core.sea;
        vec![
            ("amplitude_m", ResetValue::Float(sea.amplitude)),
            ("frequency_rad_s", ResetValue::Float(sea.frequency)),
            ("phase_rad", ResetValue::Float(sea.phase)),
            (
                "wavenumber_rad_m",
                ResetValue::Float(core.sim.sea().params().wavenumber()),
            ),
        ]
    }

    /// The draws, always in this order from the env's stream: A, ω_w, φ₀, start z, start
    /// yaw, joint 1, joint 2.
    fn reset(&self, core: &mut EnvCore, options: &[Option<f64>]) -> Result<(), EnvError> {
        let &[amplitude, frequency, phase] = options else {
            unreachable!("one value per option")
        };
        let c = &*core.config;
        let rng = &mut core.rng;
        let drawn_a = rng.uniform(c.amplitude_range_m[0], c.amplitude_range_m[1]);
        let drawn_w = rng.uniform(c.frequency_range_rad_s[0], c.frequency_range_rad_s[1]);
        let drawn_phase = rng.uniform(0.0, TAU);
        let (dz, dyaw, [q1, q2]) = super::start_noise(rng, c);
        core.sea = SeaState {
            amplitude: amplitude.unwrap_or(drawn_a),
            frequency: frequency.unwrap_or(drawn_w),
            phase: phase.unwrap_or(drawn_phase),
        };
        core.sim
            .set_sea(regular_sea(c, &core.sea), c.vehicle.current)?;
        let limit = core.sim.model().physics.joint.limit;
        let start = State::at_rest(
            Vector3::new(0.0, 0.0, 0.05 + dz),
            [0.0, 0.0, PI + dyaw],
            [q1, q2],
            limit,
        );
        core.sim
            .reset(start)
            .map_err(|e| EnvError::InvalidState(e.to_string()))
    }

    fn check_saved(&self, sea: &SeaState, _episode: &Episode) -> Result<(), EnvError> {
        for (name, value, [lo, hi]) in [
            ("sea[0] (amplitude, m)", sea.amplitude, AMPLITUDE_VALID_M),
            (
                "sea[1] (frequency, rad/s)",
                sea.frequency,
                FREQUENCY_VALID_RAD_S,
            ),
            ("sea[2] (phase, rad)", sea.phase, PHASE_VALID_RAD),
        ] {
            if !(value.is_finite() && (lo..=hi).contains(&value)) {
                return Err(EnvError::InvalidState(format!(
                    "`state.{name}` must be in [{lo}, {hi}], got {value}"
                )));
            }
        }
        Ok(())
    }

    fn install(
        &self,
        config: &EnvConfig,
        sim: &mut Simulator,
        sea: &SeaState,
        _episode: &Episode,
    ) -> Result<(), ConfigError> {
        sim.set_sea(regular_sea(config, sea), config.vehicle.current)
    }

    #[inline]
    fn command(&self, core: &EnvCore, action: &[f32]) -> Command {
        action::to_command(&core.sim.actuation(), action, core.config.propeller)
    }

    #[inline]
    fn outcome(
        &self,
        core: &mut EnvCore,
        start: &StepStart,
        _termination: &mut Termination,
    ) -> Outcome {
        // After a divergence the simulator holds the last physical state, so the step's
        // terms are those of the physics steps that completed: bounded by
        // [`crate::env::Env::step_bounds`], never the blow-up's.
        let after = core.sim.state();
        let progress_m = -(after.position.x - start.position.x);
        let energy_j = after.propeller_energy - start.propeller_energy;
        let w = core.config.energy_weight;
        Outcome {
            reward: progress_m - w * energy_j,
            progress_m,
            energy_j,
            terms: [progress_m, -(w * energy_j), 0.0],
            distance_m: 0.0,
        }
    }

    #[inline]
    fn observe(&self, core: &mut EnvCore, obs: &mut [f32]) {
        observation::write(&core.sim, obs);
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
