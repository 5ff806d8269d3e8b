//! Waypoints (`WaveGliderWaypoint-v0`; docs/tasks.md): a course of waypoints all around the
//! compass relative to the mean waves of an irregular sea with a current. The reward is the
//! distance closed on the active waypoint (m) less the priced electrical energy, plus a bonus
//! on reaching each; the episode completes at the last.

use std::f64::consts::PI;

use waveglider_sim::{Command, ConfigError, Simulator};

use crate::action::ActionEntry;
use crate::config::{EnvConfig, MAX_WAYPOINTS, RudderMode, check, check_interval};
use crate::core::{EnvCore, StepStart};
use crate::draw::{Episode, SeaState};
use crate::episode::Termination;
use crate::error::EnvError;
use crate::info::{DISTANCE, ELAPSED, ENERGY, InfoField, PROGRESS, ResetValue, WAYPOINT};
use crate::observation::Entry;
use crate::sensed::SensedEntry;
use crate::tasks::{Metric, OptionRange, Outcome, Task, sea};

/// The waypoint task.
#[derive(Debug, Clone, Copy)]
pub struct Waypoint;

/// The arguments of this task besides the irregular sea's.
const KEYS: [&str; 4] = [
    "waypoint_count",
    "leg_length_range_m",
    "arrival_radius_m",
    "arrival_bonus",
];

const INFO: [InfoField; 5] = [PROGRESS, ENERGY, ELAPSED, DISTANCE, WAYPOINT];

impl Task for Waypoint {
    fn name(&self) -> &'static str {
        "WaypointV0"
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
            // 600 s: four legs of up to 30 m at 0.2 m/s made good.
            max_episode_steps: 2400,
            ..base
        }
    }

    fn validate(&self, c: &EnvConfig) -> Result<(), ConfigError> {
        sea::validate(c)?;
        check(
            "waypoint_count",
            c.waypoint_count as f64,
            1.0,
            MAX_WAYPOINTS as f64,
        )?;
        check_interval("leg_length_range_m", c.leg_length_range_m, [1.0, 1e4])?;
        check("arrival_radius_m", c.arrival_radius_m, 0.1, 1e3)?;
        check("arrival_bonus", c.arrival_bonus, 0.0, 1e6)
    }

    fn check_model(&self, config: &EnvConfig, sim: &mut Simulator) -> Result<(), ConfigError> {
        sea::check_model(config, sim)
    }

    fn actions(&self, config: &EnvConfig) -> Vec<ActionEntry> {
        sea::actions(config, true)
    }

    fn sensed_layout(&self, config: &EnvConfig) -> Vec<SensedEntry> {
        sea::layout(config, true, true)
    }

    fn observation(&self, core: &EnvCore) -> Vec<(Entry, f64)> {
        sea::observation(core)
    }

    fn reward_terms(&self) -> &'static [&'static str] {
        &["reward_progress", "reward_energy", "reward_arrival"]
    }

    fn info(&self) -> &'static [InfoField] {
        &INFO
    }

    fn reset_options(&self) -> &'static [OptionRange] {
        &sea::OPTIONS
    }

    fn metric(&self) -> Metric {
        Metric {
            name: "waypoints reached (fraction)",
            lower_is_better: false,
        }
    }

    fn reset_info(&self, core: &EnvCore) -> Vec<(&'static str, ResetValue)> {
        sea::reset_info(core, true)
    }

    /// [`sea::draw_sea`]; the course (three draws shuffling the four quadrants around the
    /// upwave direction, then per leg a bearing jitter and a length); [`sea::start`] heading
    /// for the first waypoint.
    fn reset(&self, core: &mut EnvCore, options: &[Option<f64>]) -> Result<(), EnvError> {
        let (mut e, noise) = sea::draw_sea(core, options)?;
        let c = &*core.config;
        let rng = &mut core.rng;
        let upwave = sea::upwave(&e);
        let mut quadrants = [0.0, 0.5 * PI, PI, 1.5 * PI];
        for k in (1..4).rev() {
            let j = ((rng.uniform(0.0, 1.0) * (k + 1) as f64) as usize).min(k);
            quadrants.swap(k, j);
        }
        let mut at = [0.0f64, 0.0];
        let [l0, l1] = c.leg_length_range_m;
        for k in 0..c.waypoint_count {
            let jitter = rng.uniform(-1.0, 1.0) * 15f64.to_radians();
            let length = rng.uniform(l0, l1);
            let bearing = upwave + quadrants[k % 4] + jitter;
            at = [
                at[0] + length * bearing.cos(),
                at[1] + length * bearing.sin(),
            ];
            e.waypoints[k] = at;
        }
        e.waypoint_count = c.waypoint_count as u32;
        let heading = e.waypoints[0][1].atan2(e.waypoints[0][0]);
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
        termination: &mut Termination,
    ) -> Outcome {
        let energy_j = sea::energy(core, start);
        let c = &*core.config;
        let energy_term = -(c.energy_weight * energy_j);
        let distance_after = core.goal_distance();
        let mut distance_m = distance_after;
        let progress = start.distance_before - distance_after;
        let mut bonus = 0.0;
        if distance_after <= c.arrival_radius_m && core.episode.goal().is_some() {
            bonus = c.arrival_bonus;
            core.episode.active += 1;
            distance_m = core.goal_distance();
            if core.episode.goal().is_none() && *termination == Termination::None {
                *termination = Termination::Completed;
            }
        }
        let terms = [progress, energy_term, bonus];
        Outcome {
            reward: terms.iter().sum(),
            progress_m: progress,
            energy_j,
            terms,
            distance_m,
        }
    }

    #[inline]
    fn observe(&self, core: &mut EnvCore, obs: &mut [f32]) {
        sea::observe(core, obs);
    }
}
