//! Waypoints (`WaveGliderWaypoint-v0`; on the fast physics `WaveGliderWaypoint-v1`;
//! docs/tasks.md): a course of waypoints all around the compass relative to the mean waves of
//! an irregular sea with a current. The reward is the distance closed on the active waypoint
//! (m) less the priced electrical energy, plus a bonus on reaching each; the episode
//! completes at the last. The first id's main metric is the fraction of waypoints reached
//! (a plain law saturates it); the fast id's is the episode return, on a course of longer
//! legs than its horizon lets a baseline finish, in currents comparable to the glider's speed.

use std::f64::consts::PI;

use waveglider_sim::ConfigError;

use crate::body::Body;
use crate::config::{EnvConfig, MAX_WAYPOINTS, RudderMode, VehicleConfig, check, check_interval};
use crate::core::{EnvCore, StepStart};
use crate::draw::Episode;
use crate::episode::Termination;
use crate::info::{DISTANCE, ELAPSED, ENERGY, InfoField, PROGRESS, WAYPOINT};
use crate::tasks::sea::{self, SeaTask};
use crate::tasks::{Metric, Outcome, Release};

/// The waypoint task.
#[derive(Debug, Clone, Copy)]
pub struct Waypoint {
    release: Release,
}

/// `WaveGliderWaypoint-v0`.
pub const V0: Waypoint = Waypoint {
    release: Release::First,
};

/// `WaveGliderWaypoint-v1`.
pub const V1: Waypoint = Waypoint {
    release: Release::Fast,
};

const INFO: [InfoField; 5] = [PROGRESS, ENERGY, ELAPSED, DISTANCE, WAYPOINT];

impl<B: Body> SeaTask<B> for Waypoint {
    fn name(&self) -> &'static str {
        self.release.pick("WaypointV0", "WaypointV1")
    }

    fn own_arguments(&self) -> &'static [&'static str] {
        &[
            "waypoint_count",
            "leg_length_range_m",
            "arrival_radius_m",
            "arrival_bonus",
        ]
    }

    fn defaults<V: VehicleConfig>(&self, base: EnvConfig<V>) -> EnvConfig<V> {
        match self.release {
            Release::First => EnvConfig {
                rudder: RudderMode::Action,
                // 600 s: four legs of up to 30 m at 0.2 m/s made good.
                max_episode_steps: 2400,
                ..base
            },
            // 1200 s for eight legs of 40–100 m (560 m on average): at 0.3 m/s made good a
            // vehicle covers 360 m, so the return keeps ranking policies that all arrive
            // somewhere; currents up to 0.3 m/s, the glider's own speed.
            Release::Fast => EnvConfig {
                rudder: RudderMode::Action,
                max_episode_steps: 4800,
                waypoint_count: MAX_WAYPOINTS,
                leg_length_range_m: [40.0, 100.0],
                current_speed_range_m_s: [0.0, 0.3],
                ..base
            },
        }
    }

    fn validate_own<V: VehicleConfig>(&self, c: &EnvConfig<V>) -> Result<(), ConfigError> {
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

    fn has_goal(&self) -> bool {
        true
    }

    fn counts_waypoints(&self) -> bool {
        true
    }

    fn reward_terms(&self) -> &'static [&'static str] {
        &["reward_progress", "reward_energy", "reward_arrival"]
    }

    fn info(&self) -> &'static [InfoField] {
        &INFO
    }

    fn metric(&self) -> Metric {
        self.release.metric(Metric {
            name: "waypoints reached (fraction)",
            lower_is_better: false,
        })
    }

    /// The course: three draws shuffling the four quadrants around the upwave direction,
    /// then per leg a bearing jitter and a length; the start heading is toward the first
    /// waypoint.
    fn draw_goals(&self, core: &mut EnvCore<B>, e: &mut Episode) -> f64 {
        let c = &*core.config;
        let rng = &mut core.rng;
        let upwave = sea::upwave(e);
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
        e.waypoints[0][1].atan2(e.waypoints[0][0])
    }

    #[inline]
    fn outcome(
        &self,
        core: &mut EnvCore<B>,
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
}
