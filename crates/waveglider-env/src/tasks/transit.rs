//! Upwave transit (`WaveGlider-v1`, `WaveGliderWings-v1`; docs/tasks.md): the `stabilised`
//! vehicle (rudder and fin) making way against the mean waves of an irregular, directional
//! sea with a current, the autopilot holding the course by default. The reward is the
//! distance made good along the course (−x, m) less the priced electrical energy.

use waveglider_sim::{Command, ConfigError, Simulator};

use crate::action::ActionEntry;
use crate::config::{EnvConfig, RudderMode};
use crate::core::{EnvCore, StepStart};
use crate::draw::{Episode, SeaState};
use crate::episode::Termination;
use crate::error::EnvError;
use crate::info::{ELAPSED, ENERGY, InfoField, PROGRESS, ResetValue};
use crate::observation::Entry;
use crate::sensed::SensedEntry;
use crate::tasks::{Metric, OptionRange, Outcome, Task, sea};

/// The transit task.
#[derive(Debug, Clone, Copy)]
pub struct Transit;

const INFO: [InfoField; 3] = [PROGRESS, ENERGY, ELAPSED];

impl Task for Transit {
    fn name(&self) -> &'static str {
        "TransitV1"
    }

    fn arguments(&self) -> Vec<&'static str> {
        sea::KEYS.to_vec()
    }

    fn default_vehicle(&self) -> &'static str {
        "stabilised"
    }

    fn defaults(&self, base: EnvConfig) -> EnvConfig {
        EnvConfig {
            rudder: RudderMode::Autopilot,
            ..base
        }
    }

    fn validate(&self, config: &EnvConfig) -> Result<(), ConfigError> {
        sea::validate(config)
    }

    fn check_model(&self, config: &EnvConfig, sim: &mut Simulator) -> Result<(), ConfigError> {
        sea::check_model(config, sim)
    }

    fn actions(&self, config: &EnvConfig) -> Vec<ActionEntry> {
        sea::actions(config, false)
    }

    fn sensed_layout(&self, config: &EnvConfig) -> Vec<SensedEntry> {
        sea::layout(config, false, false)
    }

    fn observation(&self, core: &EnvCore) -> Vec<(Entry, f64)> {
        sea::observation(core)
    }

    fn reward_terms(&self) -> &'static [&'static str] {
        &["reward_progress", "reward_energy"]
    }

    fn info(&self) -> &'static [InfoField] {
        &INFO
    }

    fn reset_options(&self) -> &'static [OptionRange] {
        &sea::OPTIONS
    }

    fn metric(&self) -> Metric {
        Metric {
            name: "mean speed made good (m/s)",
            lower_is_better: false,
        }
    }

    fn reset_info(&self, core: &EnvCore) -> Vec<(&'static str, ResetValue)> {
        sea::reset_info(core, false)
    }

    /// [`sea::draw_sea`], then [`sea::start`] heading −x.
    fn reset(&self, core: &mut EnvCore, options: &[Option<f64>]) -> Result<(), EnvError> {
        let (e, noise) = sea::draw_sea(core, options)?;
        sea::start(core, e, noise, std::f64::consts::PI)
    }

    fn install(
        &self,
        config: &EnvConfig,
        sim: &mut Simulator,
        _sea: &SeaState,
        episode: &Episode,
    ) -> Result<(), ConfigError> {
        sea::install(config, sim, episode)
    }

    #[inline]
    fn command(&self, core: &EnvCore, action: &[f32]) -> Command {
        sea::command(core, action)
    }

    #[inline]
    fn outcome(
        &self,
        core: &mut EnvCore,
        start: &StepStart,
        _termination: &mut Termination,
    ) -> Outcome {
        let energy_j = sea::energy(core, start);
        let energy_term = -(core.config.energy_weight * energy_j);
        // Made good along the course (−x, against the mean waves' frame).
        let progress = -(core.sim.state().position.x - start.before.position.x);
        let terms = [progress, energy_term, 0.0];
        Outcome {
            reward: terms[..2].iter().sum(),
            progress_m: progress,
            energy_j,
            terms,
            distance_m: core.goal_distance(),
        }
    }

    #[inline]
    fn observe(&self, core: &mut EnvCore, obs: &mut [f32]) {
        sea::observe(core, obs);
    }
}
