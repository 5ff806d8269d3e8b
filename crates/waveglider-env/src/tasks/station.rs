//! Station keeping (`WaveGliderStation-v0`; docs/tasks.md): holding station near a point in
//! an irregular sea with a weak current. The reward is minus the distance from the station
//! in station radii per second, less the priced electrical energy.

use waveglider_sim::{Command, ConfigError, Simulator};

use crate::action::ActionEntry;
use crate::config::{EnvConfig, RudderMode, check};
use crate::core::{EnvCore, StepStart};
use crate::draw::{Episode, SeaState};
use crate::episode::Termination;
use crate::error::EnvError;
use crate::info::{DISTANCE, ELAPSED, ENERGY, InfoField, PROGRESS, ResetValue};
use crate::observation::Entry;
use crate::sensed::SensedEntry;
use crate::tasks::{Metric, OptionRange, Outcome, Task, sea};

/// The station-keeping task.
#[derive(Debug, Clone, Copy)]
pub struct Station;

/// The arguments of this task besides the irregular sea's.
const KEYS: [&str; 1] = ["station_radius_m"];

const INFO: [InfoField; 4] = [PROGRESS, ENERGY, ELAPSED, DISTANCE];

impl Task for Station {
    fn name(&self) -> &'static str {
        "StationV0"
    }

    fn arguments(&self) -> Vec<&'static str> {
        [&sea::KEYS[..], &KEYS[..]].concat()
    }

    fn default_vehicle(&self) -> &'static str {
        "stabilised"
    }

    fn defaults(&self, base: EnvConfig) -> EnvConfig {
        EnvConfig {
            rudder: RudderMode::Action,
            max_episode_steps: 960,
            current_speed_range_m_s: [0.0, 0.1],
            ..base
        }
    }

    fn validate(&self, c: &EnvConfig) -> Result<(), ConfigError> {
        sea::validate(c)?;
        check("station_radius_m", c.station_radius_m, 0.1, 1e4)
    }

    fn check_model(&self, config: &EnvConfig, sim: &mut Simulator) -> Result<(), ConfigError> {
        sea::check_model(config, sim)
    }

    fn actions(&self, config: &EnvConfig) -> Vec<ActionEntry> {
        sea::actions(config, true)
    }

    fn sensed_layout(&self, config: &EnvConfig) -> Vec<SensedEntry> {
        sea::layout(config, true, false)
    }

    fn observation(&self, core: &EnvCore) -> Vec<(Entry, f64)> {
        sea::observation(core)
    }

    fn reward_terms(&self) -> &'static [&'static str] {
        &["reward_distance", "reward_energy"]
    }

    fn info(&self) -> &'static [InfoField] {
        &INFO
    }

    fn reset_options(&self) -> &'static [OptionRange] {
        &sea::OPTIONS
    }

    fn metric(&self) -> Metric {
        Metric {
            name: "mean distance from the station (m)",
            lower_is_better: true,
        }
    }

    fn reset_info(&self, core: &EnvCore) -> Vec<(&'static str, ResetValue)> {
        sea::reset_info(core, true)
    }

    /// [`sea::draw_sea`]; the station at the start point; [`sea::start`] heading upwave.
    fn reset(&self, core: &mut EnvCore, options: &[Option<f64>]) -> Result<(), EnvError> {
        let (mut e, noise) = sea::draw_sea(core, options)?;
        e.waypoint_count = 1;
        let heading = sea::upwave(&e);
        sea::start(core, e, noise, heading)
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
        let distance_after = core.goal_distance();
        let distance_term = -(core.period() * distance_after / core.config.station_radius_m);
        let terms = [distance_term, energy_term, 0.0];
        Outcome {
            reward: terms[..2].iter().sum(),
            progress_m: start.distance_before - distance_after,
            energy_j,
            terms,
            distance_m: distance_after,
        }
    }

    #[inline]
    fn observe(&self, core: &mut EnvCore, obs: &mut [f32]) {
        sea::observe(core, obs);
    }
}
